//! Invariants of the statics core that hold whatever its formulation: every
//! reported equilibrium balances the forces and moments on the vehicle and
//! on each body about its joint; the answers do not move when the solver's
//! tolerance is scaled, when the ground is raised by 4000 m, or between a
//! warm and a cold start; a tip at an edge is where the weakest margin
//! reaches zero, a tip by a fold is where the stiffness does, before it;
//! and the two tyre laws agree as a tyre gets narrow.

use std::f64::consts::FRAC_PI_2;

use glam::{DVec2, DVec3};
use tipover::ground::{Flat, Ground, HeightField};
use tipover::mechanics::placement::settle;
use tipover::mechanics::{
    overturn, overturn_with, ContactSpec, Equilibrium, EventKind, Model, Modes, Solver, TipCause,
    TyreContact,
};
use tipover::scenarios::tilt::tilted_gravity;
use tipover::vehicle::Vehicle;

use crate::common::shipped;

/// The vehicles and contacts the invariants are checked on: rigid and
/// sprung, both laws, a free pivot with stops, an oscillating joint.
fn cases() -> Vec<(&'static str, Vehicle, ContactSpec)> {
    let mut out = Vec::new();
    for name in [
        "mazzetto2013-conventional.toml",
        "examples/conventional-pivot.toml",
        "examples/articulated-oscillating.toml",
    ] {
        let v = shipped(name);
        let rigid = ContactSpec::defaults(&v);
        let bed = ContactSpec {
            stiffness_n_m: [Some(2e5), Some(2e5), Some(3e5), Some(3e5)],
            ..rigid
        };
        let ends = ContactSpec {
            tyre_contact: [TyreContact::Ends; 2],
            ..bed
        };
        out.push((name, v, rigid));
        out.push((name, v, bed));
        out.push((name, v, ends));
    }
    out
}

/// The weight, N, and the vehicle's length for moments, m.
fn scale(model: &Model) -> (f64, f64) {
    (
        model.mass_kg() * tipover::STANDARD_GRAVITY_M_S2,
        model.length_m(),
    )
}

/// The out-of-balance force (over the weight), moment (over the weight
/// times the length) on the whole vehicle, and moment about the joint's
/// axis on the front body (the same), of `eq` under `g`: every tyre's
/// ground force with its moment, each body's weight at its centre of
/// gravity, the stop's moment on the front body about the joint.
fn imbalance(model: &Model, eq: &Equilibrium, g: DVec3) -> [f64; 3] {
    let (w, l) = scale(model);
    let mut f = DVec3::ZERO;
    let mut m = DVec3::ZERO;
    for i in 0..4 {
        f += eq.ground_force_n[i];
        m += eq.ground_moment_nm[i];
    }
    let bodies = model.bodies();
    for (b, body) in bodies.iter().enumerate() {
        let weight = g * body.total_mass_kg();
        f += weight;
        m += eq.body_cg_m[b].cross(weight);
    }
    let joint = model.joint().map_or(0.0, |j| {
        let p = eq.point_m(model, 0, j.point_m);
        let a = eq.body_rotation[0] * j.axis;
        let mut about = 0.0;
        for i in 0..4 {
            if model.tyres()[i].body == 1 {
                about += a.dot(eq.ground_moment_nm[i] - p.cross(eq.ground_force_n[i]));
            }
        }
        let weight = g * bodies[1].total_mass_kg();
        about += a.dot((eq.body_cg_m[1] - p).cross(weight));
        (about + eq.joint_torque_nm).abs() / (w * l)
    });
    [f.length() / w, m.length() / (w * l), joint]
}

/// Every equilibrium of the continuation, on a plane at several headings,
/// balances to 1e-6 of the weight (and of the weight times the length).
#[test]
fn every_equilibrium_balances_its_forces_and_moments() {
    let mut checked = 0;
    for (name, v, c) in cases() {
        let m = Model::new(&v, v.straight(), &c).unwrap();
        for heading_deg in [0.0f64, 60.0, 135.0, 225.0, 300.0] {
            let path = tilted_gravity(DVec2::X, heading_deg.to_radians());
            let _ = overturn(&m, &Flat, &path, None, |a, eq| {
                let b = imbalance(&m, eq, path(a));
                assert!(
                    b.iter().all(|x| *x < 1e-6),
                    "{name} {c:?} heading {heading_deg} tilt {}: imbalance {b:?}",
                    a.to_degrees()
                );
                checked += 1;
            });
        }
    }
    assert!(checked > 500, "{checked}");
}

/// Waves over a slope, 0.25 m cells: a rough field.
fn waves(amplitude_m: f64) -> Vec<f64> {
    let n = 65;
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64 * 0.25 - 8.0, (k / n) as f64 * 0.25 - 8.0);
            0.12 * i + amplitude_m * (1.3 * i).sin() * (0.9 * j).cos()
        })
        .collect()
}

/// On uneven ground the equilibria of a placement balance too, and do not
/// move when the whole field is raised by 4000 m: status, loads within
/// 1e-4 of the weight, margins within 0.01 degree.
#[test]
fn on_uneven_ground_placements_balance_and_do_not_depend_on_the_altitude() {
    let g = DVec3::new(0.0, 0.0, -tipover::STANDARD_GRAVITY_M_S2);
    let low = waves(0.05);
    let high: Vec<f64> = low.iter().map(|h| h + 4000.0).collect();
    let f0 = HeightField::new(DVec2::splat(-8.0), DVec2::splat(0.25), 65, 65, &low).unwrap();
    let f1 = HeightField::new(DVec2::splat(-8.0), DVec2::splat(0.25), 65, 65, &high).unwrap();
    for (name, v, c) in cases() {
        let m = Model::new(&v, v.straight(), &c).unwrap();
        let (w, _) = scale(&m);
        for k in 0..8 {
            let yaw = std::f64::consts::TAU * k as f64 / 8.0;
            let heading = DVec2::new(yaw.cos(), yaw.sin());
            let a = settle(&m, &f0, heading, g);
            let b = settle(&m, &f1, heading, g);
            let (Ok((a, _)), Ok((b, _))) = (a, b) else {
                assert_eq!(a.is_ok(), b.is_ok(), "{name} {c:?} yaw {k}: {a:?} / {b:?}");
                continue;
            };
            let i = imbalance(&m, &a, g);
            assert!(i.iter().all(|x| *x < 1e-6), "{name} {c:?} yaw {k}: {i:?}");
            for t in 0..4 {
                assert!(
                    (a.loads_n[t] - b.loads_n[t]).abs() < 1e-4 * w,
                    "{name} {c:?} yaw {k} tyre {t}: {} at 0 m, {} at 4000 m",
                    a.loads_n[t],
                    b.loads_n[t]
                );
            }
            let (ma, mb) = (
                Modes::new(&m, &a, g).measures(),
                Modes::new(&m, &b, g).measures(),
            );
            assert!(
                (ma.margin_rad() - mb.margin_rad()).abs() < 0.01f64.to_radians()
                    || ma.margin_rad().to_bits() == mb.margin_rad().to_bits(),
                "{name} {c:?} yaw {k}: margin {} at 0 m, {} at 4000 m; loads {:?} / {:?}; ends {:?} / {:?}; {ma:?} / {mb:?}",
                ma.margin_rad().to_degrees(),
                mb.margin_rad().to_degrees(),
                a.loads_n,
                b.loads_n,
                a.end_loads_n,
                b.end_loads_n
            );
        }
    }
}

/// The overturn does not move when the solver's tolerance is ten times
/// larger or smaller: the same events, at angles within 0.01 degree.
#[test]
fn the_answers_do_not_depend_on_the_solver_tolerance() {
    for (name, v, c) in cases() {
        let m = Model::new(&v, v.straight(), &c).unwrap();
        for heading_deg in [60.0f64, 135.0, 300.0] {
            let path = tilted_gravity(DVec2::X, heading_deg.to_radians());
            let run = |factor: f64| {
                let solver = Solver::new(&m, &Flat).with_tolerance_factor(factor);
                overturn_with(solver, &path, None, |_, _| {}).map(|o| {
                    o.events()
                        .iter()
                        .flatten()
                        .map(|e| (e.kind, e.angle_rad))
                        .collect::<Vec<_>>()
                })
            };
            let base = run(1.0);
            for factor in [10.0, 0.1] {
                let other = run(factor);
                match (&base, &other) {
                    (Ok(a), Ok(b)) => {
                        let kinds =
                            |x: &[(EventKind, f64)]| x.iter().map(|e| e.0).collect::<Vec<_>>();
                        assert_eq!(
                            kinds(a),
                            kinds(b),
                            "{name} {c:?} heading {heading_deg} x{factor}"
                        );
                        for (p, q) in a.iter().zip(b) {
                            assert!(
                                (p.1 - q.1).abs() < 0.01f64.to_radians(),
                                "{name} {c:?} heading {heading_deg} x{factor}: {:?} at {} against {}",
                                p.0,
                                q.1.to_degrees(),
                                p.1.to_degrees()
                            );
                        }
                    }
                    (a, b) => assert_eq!(a.is_ok(), b.is_ok(), "{name} {c:?}: {a:?} / {b:?}"),
                }
            }
        }
    }
}

/// A placement started cold (from the plane fitted under the vehicle) and
/// one started warm (from the equilibrium of a site a quarter of a metre
/// away, moved here, as a risk map starts a cell from its neighbour's)
/// reach the same equilibrium: loads within 1e-4 of the weight, margins
/// within 0.01 degree. The grips take hold where the vehicle set down at
/// the site would touch, whatever the start.
#[test]
fn a_warm_and_a_cold_start_reach_the_same_equilibrium() {
    warm_and_cold(false);
}

/// Known failure: a vehicle with a free joint on uneven ground carries the
/// joint's share of the sideways load on its tyres' grips, and the loads
/// of the tyres on the joint's body follow that share (its roll balances it
/// about the joint), which the grips' history decides, as friction would.
/// The grips' start is set from the set-down pose only to first order in
/// the start's distance from it. On these waves a warm and a cold start's
/// loads are apart by 4.5e-4 of the weight on tyre springs; on rigid tyres
/// a warm start can keep a pivoting axle on one front tyre where the cold
/// one has both down (loads apart by up to 6 % of the weight, margins by up
/// to 10 degrees).
#[test]
#[ignore = "known: a free joint on uneven ground rests on its grips' history (see the comment)"]
fn a_free_joint_does_not_depend_on_the_start() {
    warm_and_cold(true);
}

fn warm_and_cold(free_on_rigid: bool) {
    // `free_on_rigid`: the vehicles with a free joint.
    let g = DVec3::new(0.0, 0.0, -tipover::STANDARD_GRAVITY_M_S2);
    let heights = waves(0.04);
    let f = HeightField::new(DVec2::splat(-8.0), DVec2::splat(0.25), 65, 65, &heights).unwrap();
    for (name, v, c) in cases() {
        let m = Model::new(&v, v.straight(), &c).unwrap();
        if m.joint().is_some() != free_on_rigid {
            continue;
        }
        let (w, _) = scale(&m);
        let solver = Solver::new(&m, &f);
        for k in 0..6 {
            let yaw = std::f64::consts::TAU * k as f64 / 6.0;
            let heading = DVec2::new(yaw.cos(), yaw.sin());
            let Ok((cold, _)) = settle(&m, &f, heading, g) else {
                continue;
            };
            let hold = |x: f64| tipover::mechanics::Placement {
                site_m: DVec3::new(x, 0.0, 0.0),
                up: DVec3::Z,
                heading: DVec3::new(heading.x, heading.y, 0.0),
            };
            let mut near = tipover::mechanics::placement::set_down_heading(&m, &f, heading);
            if solver.place(&hold(0.25), &mut near, g).is_err() {
                continue;
            }
            let dz = f.height_m(DVec2::ZERO).unwrap() - f.height_m(DVec2::new(0.25, 0.0)).unwrap();
            near.config.position_m += DVec3::new(-0.25, 0.0, dz);
            let warm = solver.place(&hold(0.0), &mut near, g);
            let warm = warm.unwrap_or_else(|e| panic!("{name} {c:?} yaw {k}: warm {e:?}"));
            let (mw, mc) = (
                Modes::new(&m, &warm, g).measures().margin_rad(),
                Modes::new(&m, &cold, g).measures().margin_rad(),
            );
            assert!(
                (mw - mc).abs() < 0.01f64.to_radians(),
                "{name} {c:?} yaw {k}: margin warm {} cold {}",
                mw.to_degrees(),
                mc.to_degrees()
            );
            for t in 0..4 {
                assert!(
                    (warm.loads_n[t] - cold.loads_n[t]).abs() < 1e-4 * w,
                    "{name} {c:?} yaw {k} tyre {t}: warm {:?}, cold {:?}",
                    warm.loads_n,
                    cold.loads_n
                );
            }
        }
    }
}

/// A tip at an edge is where the weakest mode's margin reaches zero; a tip
/// by a fold (soft tyres) is where the stiffness does, the margin still
/// open. Within 0.01 degree.
#[test]
fn a_tip_is_where_its_measure_reaches_zero() {
    for (name, v, c) in cases() {
        let m = Model::new(&v, v.straight(), &c).unwrap();
        for heading_deg in [0.0f64, 90.0, 150.0, 240.0] {
            let path = tilted_gravity(DVec2::X, heading_deg.to_radians());
            let Ok(o) = overturn(&m, &Flat, &path, None, |_, _| {}) else {
                continue;
            };
            let Some(tip) = o.tip else {
                continue;
            };
            match tip.cause {
                // The margin at the last equilibrium before the tip: within
                // the shortest step (1e-4 rad) and the event's bracket.
                Some(TipCause::Edge) => assert!(
                    tip.margin_rad.abs() < 0.01f64.to_radians() + 1e-4,
                    "{name} {c:?} heading {heading_deg}: the edge tip at {} leaves a margin of {}",
                    tip.angle_rad.to_degrees(),
                    tip.margin_rad.to_degrees()
                ),
                Some(TipCause::Fold) => assert!(
                    tip.margin_rad > 0.0,
                    "{name} {c:?} heading {heading_deg}: a fold past the edge ({})",
                    tip.margin_rad.to_degrees()
                ),
                None => panic!("{name}: a tip without a cause"),
            }
        }
    }
}

/// As a tyre gets narrow, the bed and the two end springs become the same
/// spring at its centre: the overturn angles of the two laws approach each
/// other (broadside, stiff tyres).
#[test]
fn bed_and_ends_agree_as_the_tyre_gets_narrow() {
    let Vehicle::Conventional(c) = shipped("mazzetto2013-conventional.toml") else {
        unreachable!()
    };
    let mut last = f64::INFINITY;
    for width in [0.2, 0.05, 0.0125] {
        let mut s = *c.spec();
        s.front_axle.tyre_width_m = width;
        s.rear_axle.tyre_width_m = width;
        let v = Vehicle::conventional(s).unwrap();
        let tip = |law: TyreContact| {
            let c = ContactSpec {
                stiffness_n_m: [Some(1e6); 4],
                tyre_contact: [law; 2],
                ..ContactSpec::braked()
            };
            let m = Model::new(&v, v.straight(), &c).unwrap();
            let path = tilted_gravity(DVec2::X, FRAC_PI_2);
            overturn(&m, &Flat, &path, None, |_, _| {})
                .unwrap()
                .loss()
                .unwrap()
                .angle_rad
        };
        let gap = (tip(TyreContact::Bed) - tip(TyreContact::Ends)).abs();
        eprintln!("width {width}: bed - ends {} deg", gap.to_degrees());
        assert!(
            gap < last,
            "width {width}: {} not smaller",
            gap.to_degrees()
        );
        last = gap;
    }
    assert!(last < 0.05f64.to_radians(), "{}", last.to_degrees());
}

/// Issue 16, defect 1: on a platform turned broadside, the loads of a
/// tractor on 60 kN/m tyres, every wheel braked, carry the moment of the
/// weight's part along the deck (m g sin a h: about 970 N m at 10
/// degrees), as the rigid tractor's do. The rigid loads carry exactly it.
/// The sprung body sits lower by its tyres' compression (the centre of
/// gravity at h - c, c their mean compression) and sways downhill on their
/// roll stiffness K (each tyre k y^2 about the centre line and k w^2 / 12
/// of its own width), which adds m g h cos a phi: its loads carry between
/// m g sin a (h - c) and the inverted pendulum's K phi with phi =
/// m g h sin a / (K - m g h cos a), the body at full height. The defective
/// core had level ground's loads at 5 and 10 degrees (2 N m of the 970).
#[test]
fn sprung_wheel_loads_carry_the_tilt_s_moment() {
    use tipover::mechanics::Wheels;
    use tipover::scenarios::platform::{platform_test, step_at};
    let v = crate::common::shipped("mazzetto2013-conventional.toml");
    let stance = v.stance_straight();
    let w = v.mass_kg() * tipover::STANDARD_GRAVITY_M_S2;
    let h = stance.cg_m.z;
    let y: Vec<f64> = stance
        .contacts
        .iter()
        .map(|c| 0.5 * (c.a.y + c.b.y) - stance.cg_m.y)
        .collect();
    let k = 60_000.0;
    let roll_k: f64 = stance
        .contacts
        .iter()
        .zip(&y)
        .map(|(c, y)| k * (y * y + (c.b - c.a).length_squared() / 12.0))
        .sum();
    for rigid in [true, false] {
        let mut c = ContactSpec::defaults(&v);
        c.rear = Wheels::Braked;
        c.front = Wheels::Braked;
        if !rigid {
            c.stiffness_n_m = [Some(k); 4];
        }
        let mut steps = Vec::new();
        platform_test(&v, &c, FRAC_PI_2, [0.0; 4], None, |s| steps.push(s)).unwrap();
        for deg in [5.0f64, 10.0] {
            let a = deg.to_radians();
            let s = step_at(&steps, a).unwrap();
            let carried: f64 = (0..4).map(|i| s.loads_n[i] * y[i]).sum::<f64>().abs();
            let (lo, hi) = if rigid {
                let m = w * a.sin() * h;
                (m * (1.0 - 1e-3), m * (1.0 + 1e-3))
            } else {
                let c = w * a.cos() / (4.0 * k);
                let pendulum = w * a.sin() * h * roll_k / (roll_k - w * h * a.cos());
                (w * a.sin() * (h - c), pendulum)
            };
            assert!(
                carried >= lo && carried <= hi,
                "rigid {rigid}, {deg} degrees: the loads carry {carried:.1} N m, not within \
                 [{lo:.1}, {hi:.1}] (loads {:?})",
                s.loads_n
            );
            let total: f64 = s.loads_n.iter().sum();
            assert!((total / (w * a.cos()) - 1.0).abs() < 1e-3, "{total}");
        }
    }
}
