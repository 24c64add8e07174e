//! The closed forms of one rigid body on rigid contacts on a plane (MODEL
//! sections 5-6): the support polygon's indices and force-angle margins
//! ([`stability`]), the static overturn angle and the map's minima
//! ([`overturn`]), the energy margin ([`energy`]) and the wheel loads of
//! equal springs at the contact centres ([`loads`]). They are the statics
//! core's special case, kept as its fast path.

pub mod energy;
pub mod loads;
pub mod overturn;
pub mod stability;
