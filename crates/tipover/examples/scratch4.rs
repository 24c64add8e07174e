use tipover::mechanics::*;
use tipover::scenarios::circle::{CircleSetup, Motion};
fn main() {
    let ks: f64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let t =
        std::fs::read_to_string("/work/wt-core2/vehicles/mazzetto2013-conventional.toml").unwrap();
    let v = tipover::file::parse_vehicle(&t).unwrap().vehicle;
    let contacts = ContactSpec {
        stiffness_n_m: [Some(ks); 4],
        ..ContactSpec::defaults(&v)
    };
    let steer = v.steady_turn(5.0).unwrap();
    let c = CircleSetup::with_contacts(&v, 5.0, steer, &contacts).unwrap();
    let (slope, phi) = (30f64.to_radians(), 30f64.to_radians());
    println!("{:?}", c.wheel_loads(slope, phi, Motion::STILL));
}
