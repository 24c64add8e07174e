//! Integration tests of the tipover library, one binary for fast linking.

mod beyond;
mod closed_forms;
mod common;
mod golden;
mod pivot;
mod pivot_phase;
mod properties;
mod roll_joint;
mod tanks;
mod vehicle_files;
