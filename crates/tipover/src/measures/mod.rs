//! Measures from one equilibrium of the statics core (SPEC section 10): the
//! tipping modes of the support in force and, per mode, the index and the
//! force-angle margin; wheel loads and load transfer.

pub mod modes;
