//! Measures of a vehicle under any effective gravity (MODEL section 10):
//! the evaluator that gives the indices, margins, wheel loads and energy
//! margin from the closed forms for a rigid body on a plane and from the
//! statics core's equilibrium otherwise; the wheel loads, load transfer and
//! friction demand of an equilibrium.

pub mod evaluator;
pub mod loads;
