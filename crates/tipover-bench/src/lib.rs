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

/// The pivoting-axle tractor with its dynamic parameters (issue 17's
/// reference case), from `vehicles/examples/`: the vehicle and its dynamic
/// model.
pub fn conventional_pivot_dynamic() -> (Vehicle, tipover::dynamics::DynamicModel) {
    let text = include_str!("../../../vehicles/examples/conventional-pivot-dynamic.toml");
    let file = parse_vehicle(text).expect("shipped vehicle file is valid");
    let dynamics = tipover::file::parse_dynamics(text, &file).expect("shipped dynamics are valid");
    let model = tipover::dynamics::DynamicModel::new(&file.vehicle, &dynamics.spec)
        .expect("shipped dynamics are valid");
    (file.vehicle, model)
}
