use tipover::file::parse_vehicle;
use tipover::mechanics::*;
use tipover::scenarios::platform::platform_test;
use tipover::scenarios::tilt::{tilt, tilted_gravity};

fn load(name: &str) -> tipover::file::VehicleFile {
    let t = std::fs::read_to_string(format!("/work/wt-core2/vehicles/{name}")).unwrap();
    parse_vehicle(&t).unwrap()
}

fn main() {
    let f = load("mazzetto2013-conventional.toml");
    let v = f.vehicle;
    for h in [0.0f64, 45.0, 90.0, 180.0] {
        let r = tilt(&v, &f.contacts, h.to_radians(), None);
        match r {
            Ok(r) => {
                let ev: Vec<String> =
                    r.overturn
                        .events()
                        .iter()
                        .flatten()
                        .map(|e| format!("{}@{:.3}", e.kind.name(), e.angle_rad.to_degrees()))
                        .chain(r.overturn.tip.map(|t| {
                            format!("cause {:?} m {:.4}", t.cause, t.margin_rad.to_degrees())
                        }))
                        .collect();
                println!("rigid h {h}: {:?}", ev);
            }
            Err(e) => println!("rigid h {h}: err {e}"),
        }
    }
    // sprung, braked, platform rotation 90
    let c = ContactSpec {
        stiffness_n_m: [Some(6e4); 4],
        rear: Wheels::Braked,
        front: Wheels::Braked,
        ..f.contacts
    };
    let mut steps = Vec::new();
    let r = platform_test(&v, &c, 90f64.to_radians(), [0.0; 4], None, |s| {
        steps.push(s)
    });
    println!(
        "platform: {:?}",
        r.as_ref().map(|r| r
            .overturn
            .events()
            .iter()
            .flatten()
            .map(|e| format!("{}@{:.3}", e.kind.name(), e.angle_rad.to_degrees()))
            .collect::<Vec<_>>())
    );
    for s in &steps {
        println!(
            "  {:6.2} loads {:?} ",
            s.tilt_rad.to_degrees(),
            s.loads_n.map(|x| (x * 10.0).round() / 10.0)
        );
    }
    let p = load("examples/conventional-pivot.toml");
    for h in [
        0.0f64, 90.0, 120.0, 135.0, 150.0, 165.0, 180.0, 240.0, 270.0, 300.0,
    ] {
        let t0 = std::time::Instant::now();
        let r = tilt(&p.vehicle, &p.contacts, h.to_radians(), None);
        match r {
            Ok(r) => {
                let ev: Vec<String> =
                    r.overturn
                        .events()
                        .iter()
                        .flatten()
                        .map(|e| format!("{}@{:.3}", e.kind.name(), e.angle_rad.to_degrees()))
                        .chain(r.overturn.tip.map(|t| {
                            format!("cause {:?} m {:.4}", t.cause, t.margin_rad.to_degrees())
                        }))
                        .collect();
                println!("pivot h {h}: {:?} {:?}", ev, t0.elapsed());
            }
            Err(e) => println!("pivot h {h}: err {e}"),
        }
    }
    let _ = tilted_gravity;
}
