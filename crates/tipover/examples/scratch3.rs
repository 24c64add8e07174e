use glam::DVec2;
use tipover::mechanics::*;
use tipover::scenarios::tilt::tilted_gravity;
use tipover::vehicle::*;

fn main() {
    let t =
        std::fs::read_to_string("/work/wt-core2/vehicles/mazzetto2013-conventional.toml").unwrap();
    let f = tipover::file::parse_vehicle(&t).unwrap();
    let Vehicle::Conventional(c) = f.vehicle else {
        unreachable!()
    };
    let mut s = *c.spec();
    s.front_axle.pivot = Some(PivotSpec {
        height_m: 0.45,
        stop_rad: Some(10f64.to_radians()),
    });
    let v = Vehicle::conventional(s).unwrap();
    let contacts = ContactSpec {
        stiffness_n_m: [Some(3e5); 4],
        ..ContactSpec::defaults(&v)
    };
    let m = Model::new(&v, v.straight(), &contacts).unwrap();
    let path = tilted_gravity(DVec2::X, 1.2);
    let r = overturn(&m, &tipover::ground::Flat, &path, None, |a, eq| {
        if (a.to_degrees() - 20.0).abs() < 0.6 {
            println!("{:?}", eq.state.config)
        };
        println!(
            "{:8.4} loads {:?} q {:.4} stop {} it {}",
            a.to_degrees(),
            eq.loads_n.map(|x| x.round()),
            eq.joint_rad.to_degrees(),
            eq.at_stop,
            eq.iterations
        );
    });
    println!(
        "{:?}",
        r.map(|r| r
            .events()
            .iter()
            .flatten()
            .map(|e| (e.kind, e.angle_rad.to_degrees(), e.cause))
            .collect::<Vec<_>>())
    );
    let g = path(20f64.to_radians());
    let r = placement::settle(&m, &tipover::ground::Flat, DVec2::X, g);
    println!(
        "{:?}",
        r.map(|x| (
            x.0.loads_n,
            x.0.joint_rad.to_degrees(),
            x.0.at_stop,
            x.0.stability
        ))
    );
}
