//! Fixtures shared by the benchmarks: the shipped vehicles.

use tipover::file::parse_vehicle;
use tipover::vehicle::Vehicle;

/// The publication's articulated tractor, from `vehicles/`.
pub fn articulated() -> Vehicle {
    parse_vehicle(include_str!(
        "../../../vehicles/mazzetto2013-articulated.toml"
    ))
    .expect("shipped vehicle file is valid")
    .vehicle
}

/// The publication's conventional tractor, from `vehicles/`.
pub fn conventional() -> Vehicle {
    parse_vehicle(include_str!(
        "../../../vehicles/mazzetto2013-conventional.toml"
    ))
    .expect("shipped vehicle file is valid")
    .vehicle
}
