use tipover::mechanics::ContactSpec;
use tipover::scenarios::tilt::tilt;
fn main() {
    let name = std::env::args().nth(1).unwrap();
    let h: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let t = std::fs::read_to_string(format!("/work/wt-core2/vehicles/{name}")).unwrap();
    let f = tipover::file::parse_vehicle(&t).unwrap();
    let r = tilt(
        &f.vehicle,
        &ContactSpec::defaults(&f.vehicle),
        h.to_radians(),
        None,
    )
    .unwrap();
    for e in r.overturn.events().iter().flatten() {
        println!(
            "{:?} {:.4} loaded {:?}",
            e.kind,
            e.angle_rad.to_degrees(),
            e.loaded
        );
    }
}
