//! Scenarios on the statics core: the stability map of a vehicle on a
//! tilting plane ([`tilt`]) and a tilting-platform test with plates
//! ([`platform`]). (The reference circle is [`crate::circle`].)

pub mod platform;
pub mod tilt;
