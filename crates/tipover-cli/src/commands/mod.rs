//! One module a subcommand.

pub mod circle;
pub mod paper;
pub mod plot;
pub mod report;
pub mod tilt;
