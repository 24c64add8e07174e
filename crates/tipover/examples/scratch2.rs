use tipover::file::parse_vehicle;
use tipover::mechanics::*;
use tipover::scenarios::tilt::tilted_gravity;

fn main() {
    let name = std::env::args().nth(1).unwrap();
    let h: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let t = std::fs::read_to_string(format!("/work/wt-core2/vehicles/{name}")).unwrap();
    let f = parse_vehicle(&t).unwrap();
    let model = Model::new(&f.vehicle, f.vehicle.straight(), &f.contacts).unwrap();
    let path = tilted_gravity(model.longitudinal2(), h.to_radians());
    let r = overturn(&model, &tipover::ground::Flat, &path, None, |a, eq| {
        let m = Modes::new(&model, eq, path(a)).measures();
        if let Some(r) = m.roll {
            println!(
                "   roll mode si {:.2} m {:.3} axis {:?} caught {}",
                r.si,
                r.margin_rad.to_degrees(),
                r.axis,
                r.caught
            );
        }
        println!(
            "{:8.4} loads {:?} q {:.4} stop {} it {} stab {:.3e} margin {:.3} tip {:.3}",
            a.to_degrees(),
            eq.loads_n.map(|x| x.round()),
            eq.joint_rad.to_degrees(),
            eq.at_stop,
            eq.iterations,
            eq.stability,
            m.margin_rad().to_degrees(),
            m.tip_margin_rad.to_degrees()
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
}
