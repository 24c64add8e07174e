//! Integration tests of the tipover library, one binary for fast linking.

mod batch;
mod beyond;
mod checks;
mod closed_forms;
mod common;
mod core;
mod dynamics;
mod finite_results;
mod input_limits;
mod invariants;
mod joint_statics;
mod layers;
mod modes;
mod paper_index;
mod pivot_phase;
mod properties;
mod reference;
mod tanks;
mod vehicle_files;
