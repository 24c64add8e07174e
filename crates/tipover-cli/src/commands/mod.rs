//! One module a subcommand.

pub mod check;
pub mod circle;
pub mod dynamic;
pub mod imu_sim;
pub mod monitor;
pub mod paper;
pub mod path;
pub mod platform;
pub mod plot;
pub mod report;
pub mod riskmap;
pub mod tilt;
