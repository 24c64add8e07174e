//! Measures from one equilibrium of the statics core (SPEC section 10): the
//! tipping modes of the support in force and, per mode, the index and the
//! force-angle margin; wheel loads, load transfer and friction demand; and
//! the evaluator that gives them for a vehicle under any effective gravity.

pub mod evaluator;
pub mod loads;
pub mod modes;
