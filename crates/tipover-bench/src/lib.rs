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

/// The conventional tractor with its front axle on a pivot (stops at 10
/// degrees), from `vehicles/examples/`.
pub fn conventional_pivot() -> Vehicle {
    parse_vehicle(include_str!(
        "../../../vehicles/examples/conventional-pivot.toml"
    ))
    .expect("shipped vehicle file is valid")
    .vehicle
}
