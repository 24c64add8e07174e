//! Scenarios: the reference circle on a slope ([`circle`]), the stability
//! map of a vehicle on a tilting plane ([`tilt`]) and a tilting-platform
//! test with plates ([`platform`]).

pub mod batch;
pub mod circle;
pub mod platform;
pub(crate) mod rigid_tilt;
pub mod tilt;
