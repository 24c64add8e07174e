use crate::common::shipped;
use glam::DVec3;
use tipover::ground::Flat;
use tipover::mechanics::{overturn, ContactSpec, Model};

fn path(model: &Model, heading: f64) -> impl Fn(f64) -> DVec3 {
    let l = model_long(model);
    let c = heading.cos();
    let s = heading.sin();
    // uphill = longitudinal turned by -heading
    let up = glam::DVec2::new(l.x * c + l.y * s, -l.x * s + l.y * c);
    move |a: f64| {
        let g = 9.80665;
        DVec3::new(-up.x * g * a.sin(), -up.y * g * a.sin(), -g * a.cos())
    }
}
fn model_long(_m: &Model) -> glam::DVec2 {
    glam::DVec2::X
}

#[test]
fn scratch() {
    for name in [
        "mazzetto2013-conventional.toml",
        "examples/conventional-pivot.toml",
        "mazzetto2013-articulated.toml",
        "examples/articulated-oscillating.toml",
    ] {
        let v = shipped(name);
        let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
        for hd in [0.0f64, 45.0, 90.0, 120.0, 135.0, 180.0, 270.0, 300.0] {
            let t = std::time::Instant::now();
            let r = overturn(&m, &Flat, &path(&m, hd.to_radians()), None, |_, _| {});
            let closed = tipover::overturn::static_overturn(&v.stance_straight(), hd.to_radians())
                .map(|o| o.angle_rad.to_degrees());
            match r {
                Ok(o) => {
                    let ev: Vec<String> = o
                        .events()
                        .iter()
                        .flatten()
                        .map(|e| format!("{}@{:.3}", e.kind.name(), e.angle_rad.to_degrees()))
                        .collect();
                    println!(
                        "{name} h={hd}: tip {:?} part {:?} closed {:?} events {:?} ({:?})",
                        o.tip.map(|e| e.angle_rad.to_degrees()),
                        o.tip.map(|e| e.part),
                        closed,
                        ev,
                        t.elapsed()
                    );
                }
                Err(e) => println!("{name} h={hd}: {e}"),
            }
        }
    }
}

#[test]
fn scratch2() {
    use tipover::mechanics::equilibrium::State;
    use tipover::mechanics::Solver;
    let v = shipped("mazzetto2013-conventional.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
    let p = path(&m, 90f64.to_radians());
    let solver = Solver::new(&m, &Flat);
    let mut s = State::REFERENCE;
    for a in [0.0f64, 1.0, 2.0, 5.0, 10.0, 15.0, 16.0, 17.0] {
        let r = solver.solve(&mut s, p(a.to_radians()));
        match r {
            Ok(eq) => println!(
                "a={a} ok it={} loads {:?} pos {:?} stop {}",
                eq.iterations, eq.loads_n, eq.state.config.position_m, eq.at_stop
            ),
            Err(e) => {
                println!("a={a} err {e:?} pos {:?}", s.config.position_m);
                break;
            }
        }
    }
}

#[test]
fn scratch3() {
    use tipover::mechanics::equilibrium::State;
    use tipover::mechanics::Solver;
    let v = shipped("examples/conventional-pivot.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
    let p = path(&m, 270f64.to_radians());
    let solver = Solver::new(&m, &Flat);
    let mut s = State::REFERENCE;
    let mut a = 0.0f64;
    while a < 24.0 {
        let r = solver.solve(&mut s, p(a.to_radians()));
        match r {
            Ok(eq) => println!(
                "a={a} ok it={} loads {:?} q {:.5} stop {}",
                eq.iterations,
                eq.loads_n,
                eq.joint_rad.to_degrees(),
                eq.at_stop
            ),
            Err(e) => {
                println!("a={a} err {e:?} q {:?}", s.config.joint_rad);
                break;
            }
        }
        a += if a < 20.0 { 5.0 } else { 0.5 };
    }
}

#[test]
fn scratch4() {
    use tipover::mechanics::equilibrium::State;
    use tipover::mechanics::Solver;
    let v = shipped("mazzetto2013-articulated.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
    println!("{:?}", m.tyres());
    println!("{:?}", m.bodies());
    let p = path(&m, 90f64.to_radians());
    let solver = Solver::new(&m, &Flat);
    let mut s = State::REFERENCE;
    for a in [
        0.0f64, 10.0, 20.0, 30.0, 40.0, 43.0, 44.0, 45.0, 46.0, 46.5, 46.6, 46.7, 47.0, 48.0, 50.0,
    ] {
        let r = solver.solve(&mut s, p(a.to_radians()));
        match r {
            Ok(eq) => println!(
                "a={a} ok it={} loads {:?} ends {:?} pos {:?}",
                eq.iterations, eq.loads_n, eq.end_loads_n, eq.state.config.position_m
            ),
            Err(e) => {
                println!("a={a} err {e:?} {:?}", s.config);
                break;
            }
        }
    }
}

#[test]
fn scratch5() {
    let v = shipped("examples/conventional-pivot.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
    for hd in [300.0f64] {
        let r =
            tipover::mechanics::overturn(&m, &Flat, &path(&m, hd.to_radians()), None, |a, e| {
                if a.to_degrees() > 33.0 {
                    println!(
                        "  a={:.2} ends {:?} q={:.5} stop {}",
                        a.to_degrees(),
                        e.end_loads_n.map(|x| x.map(|y| y.round())),
                        e.joint_rad.to_degrees(),
                        e.at_stop
                    );
                }
            })
            .unwrap();
        for e in r.events().iter().flatten() {
            println!(
                "h={hd} {:?} at {:.3} loaded {:?} q {:.3}",
                e.kind,
                e.angle_rad.to_degrees(),
                e.loaded,
                e.joint_rad.to_degrees()
            );
        }
    }
}

#[test]
fn scratch6() {
    let v = shipped("mazzetto2013-conventional.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
    let r =
        tipover::mechanics::overturn(&m, &Flat, &path(&m, 135f64.to_radians()), None, |a, e| {
            if a.to_degrees() > 38.0 {
                let c = e.state.config;
                let ends: Vec<String> = (0..4)
                    .map(|i| {
                        let p = e.end_m(&m, i, 0);
                        let q = e.end_m(&m, i, 1);
                        format!(
                            "[{:.4},{:.4},{:.2e} | {:.4},{:.4},{:.2e}]",
                            p.x, p.y, p.z, q.x, q.y, q.z
                        )
                    })
                    .collect();
                println!(
                    "  a={:.2} loads {:?} pos {:?} ends {:?} zaxis {:?} xaxis {:?}",
                    a.to_degrees(),
                    e.loads_n.map(|x| x.round()),
                    c.position_m,
                    ends,
                    c.rotation.z_axis,
                    c.rotation.x_axis
                );
            }
        })
        .unwrap();
    for e in r.events().iter().flatten() {
        println!(
            "{:?} at {:.3} loaded {:?}",
            e.kind,
            e.angle_rad.to_degrees(),
            e.loaded
        );
    }
}

#[test]
fn scratch7() {
    let v = shipped("mazzetto2013-articulated.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
    let r = tipover::mechanics::overturn(&m, &Flat, &path(&m, 90f64.to_radians()), None, |a, e| {
        if a.to_degrees() > 44.0 {
            let c = e.state.config;
            println!(
                "  a={:.2} ends {:?} pos {:?} cop",
                a.to_degrees(),
                e.end_loads_n.map(|x| x.map(|y| y.round())),
                c.position_m
            );
        }
    })
    .unwrap();
    for e in r.events().iter().flatten() {
        println!(
            "{:?} at {:.3} loaded {:?}",
            e.kind,
            e.angle_rad.to_degrees(),
            e.loaded
        );
    }
}

#[test]
fn scratch8() {
    use tipover::mechanics::equilibrium::State;
    use tipover::mechanics::Solver;
    let v = shipped("examples/conventional-pivot.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
    let p = path(&m, 135f64.to_radians());
    let solver = Solver::new(&m, &Flat);
    let mut s = State::REFERENCE;
    let mut a = 0.0;
    while a < 45.0 {
        let before = s.config;
        let r = solver.solve(&mut s, p(f64::to_radians(a)));
        match r {
            Ok(eq) => {
                if a > 28.0 {
                    println!(
                        "a={a:.2} ok it={} ends {:?} dpos {:?} z {:?}",
                        eq.iterations,
                        eq.end_loads_n.map(|x| x.map(|y| y.round())),
                        s.config.position_m - before.position_m,
                        s.config.rotation.z_axis
                    );
                }
            }
            Err(e) => {
                println!("a={a} err {e:?} {:?}", s.config.position_m);
                break;
            }
        }
        a += if a < 28.0 { 2.0 } else { 0.1 };
    }
}

#[test]
fn scratch9() {
    use tipover::mechanics::Solver;
    for name in [
        "mazzetto2013-conventional.toml",
        "mazzetto2013-articulated.toml",
        "examples/conventional-pivot.toml",
        "examples/articulated-oscillating.toml",
    ] {
        let v = shipped(name);
        let m = Model::new(&v, v.straight(), &ContactSpec::defaults(&v)).unwrap();
        let solver = Solver::new(&m, &Flat);
        for (hd, a) in [
            (90.0f64, 20.0f64),
            (45.0, 30.0),
            (200.0, 10.0),
            (300.0, 25.0),
        ] {
            let g = path(&m, hd.to_radians())(a.to_radians());
            let eq = solver.settle(g).unwrap();
            let t = std::time::Instant::now();
            let mm = tipover::measures::modes::modes(&m, &eq, g);
            let el = t.elapsed();
            let rigid = tipover::stability::evaluate(&v.stance_straight(), g).unwrap();
            println!("{name} h={hd} a={a}: modes roll {:.4} {:?} pitch {:.4} margins {:.4} {:.4} | rigid {:.4} {:.4} margins {:.4} {:.4} ({el:?})",
            mm.roll.map_or(f64::NAN, |r| r.si), mm.roll.map(|r| (r.side, r.part)), mm.pitch.map_or(f64::NAN, |r| r.si), mm.roll_margin_rad.to_degrees(), mm.pitch_margin_rad.to_degrees(),
            rigid.si_roll, rigid.si_pitch, rigid.roll_margin_rad().to_degrees(), rigid.pitch_margin_rad().to_degrees());
        }
    }
}
