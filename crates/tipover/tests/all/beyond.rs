//! Physics beyond the publication (MODEL section 9): added masses, speed.

use std::f64::consts::{FRAC_PI_2, TAU};

use glam::DVec3;
use proptest::prelude::*;
use tipover::file::parse_vehicle;
use tipover::scenarios::circle::{CircleSetup, Motion};
use tipover::support::overturn::static_overturn;
use tipover::support::stability::{evaluate, EdgeSide};
use tipover::vehicle::{AddedMass, Body, CgSpec, Vehicle};
use tipover::STANDARD_GRAVITY_M_S2 as G;

use crate::common::{shipped, vehicle};

/// Same physics along two paths: rounding only (see properties.rs).
const TOL: f64 = 1e-9;

fn model_size(c: &CircleSetup) -> f64 {
    let s = c.body_stance();
    s.contacts
        .iter()
        .map(|q| q.a.length().max(q.b.length()))
        .fold(0.0, f64::max)
}

fn body_of(v: &Vehicle) -> Body {
    match v {
        Vehicle::Conventional(_) => Body::Chassis,
        Vehicle::Articulated(_) => Body::Rear,
    }
}

#[test]
fn symmetric_tractor_on_level_ground_has_no_load_transfer() {
    let v = shipped("mazzetto2013-articulated.toml");
    let contacts = tipover::mechanics::ContactSpec {
        stiffness_n_m: [Some(2e5); 4],
        ..tipover::mechanics::ContactSpec::defaults(&v)
    };
    let e = tipover::measures::evaluator::Evaluator::new(&v, v.straight(), &contacts).unwrap();
    let l = e.wheel_loads(DVec3::new(0.0, 0.0, -G)).unwrap();
    assert!(l.ltr.abs() < 1e-9, "{}", l.ltr);
    // Front half 570 kg over its axle, rear 380 kg over its: the lever rule.
    let front = l.normal_n[2] + l.normal_n[3];
    assert!(
        (front - 570.0 * G).abs() < 1e-4 * 950.0 * G,
        "{front} vs {}",
        570.0 * G
    );
    assert!(l.friction_demand.abs() < 1e-12);
}

#[test]
fn operator_on_the_seat_moves_the_cg_to_the_composite() {
    let v = shipped("mazzetto2013-conventional.toml");
    let op = AddedMass {
        mass_kg: 75.0,
        body: Body::Chassis,
        at: CgSpec {
            forward_m: 0.4,
            left_m: 0.1,
            height_m: 1.2,
        },
    };
    let with = v.with_added_masses(&[op]).unwrap();
    let Vehicle::Conventional(c) = with else {
        unreachable!()
    };
    let s = c.spec();
    assert!((s.mass_kg - 1025.0).abs() < TOL);
    assert!((s.cg.forward_m - (950.0 * 0.8 + 75.0 * 0.4) / 1025.0).abs() < TOL);
    assert!((s.cg.left_m - 75.0 * 0.1 / 1025.0).abs() < TOL);
    assert!((s.cg.height_m - (950.0 * 0.6 + 75.0 * 1.2) / 1025.0).abs() < TOL);
}

#[test]
fn no_added_masses_is_the_bare_vehicle() {
    for name in [
        "mazzetto2013-conventional.toml",
        "mazzetto2013-articulated.toml",
    ] {
        let v = shipped(name);
        assert_eq!(v.with_added_masses(&[]).unwrap(), v);
    }
}

#[test]
fn bad_added_masses_are_refused_with_their_index() {
    let v = shipped("mazzetto2013-articulated.toml");
    let ok = AddedMass {
        mass_kg: 10.0,
        body: Body::Front,
        at: CgSpec {
            forward_m: 0.0,
            left_m: 0.0,
            height_m: 0.5,
        },
    };
    let e = v
        .with_added_masses(&[
            ok,
            AddedMass {
                mass_kg: -1.0,
                ..ok
            },
        ])
        .unwrap_err();
    assert_eq!((e.index, e.error.field), (1, "mass_kg"));
    let e = v
        .with_added_masses(&[AddedMass {
            body: Body::Chassis,
            ..ok
        }])
        .unwrap_err();
    assert_eq!(e.error.field, "body");
    // A heavy load far ahead of the front axle tips the tractor on level ground.
    let e = v
        .with_added_masses(&[AddedMass {
            mass_kg: 5000.0,
            at: CgSpec {
                forward_m: 3.0,
                ..ok.at
            },
            ..ok
        }])
        .unwrap_err();
    assert!(e.to_string().contains("outside the support polygon"), "{e}");
}

#[test]
fn added_masses_from_a_file_and_their_errors() {
    let base = std::fs::read_to_string(
        crate::common::workspace().join("vehicles/mazzetto2013-articulated.toml"),
    )
    .unwrap();
    let ok = format!("{base}\n[[mass]]\nname = \"operator\"\nbody = \"rear\"\nmass_kg = 75\nforward_m = 0.2\nleft_m = 0\nheight_m = 1.0\n");
    let f = parse_vehicle(&ok).unwrap();
    assert_eq!(f.added_masses.len(), 1);
    assert!((f.vehicle.mass_kg() - 1025.0).abs() < TOL);
    assert!((f.bare.mass_kg() - 950.0).abs() < TOL);
    let bad = ok.replace("mass_kg = 75", "mass_kg = -75");
    let e = parse_vehicle(&bad).unwrap_err().to_string();
    assert!(
        e.contains("mass[0].mass_kg") && e.contains("operator") && e.contains("greater than zero"),
        "{e}"
    );
    let bad = ok.replace("body = \"rear\"", "body = \"boot\"");
    let e = parse_vehicle(&bad).unwrap_err().to_string();
    assert!(e.contains("mass[0].body") && e.contains("boot"), "{e}");
    let bad = ok.replace("body = \"rear\"\n", "");
    assert!(parse_vehicle(&bad)
        .unwrap_err()
        .to_string()
        .contains("mass[0].body"));
    let bad = ok.replace("height_m = 1.0", "hieght_m = 1.0");
    assert!(parse_vehicle(&bad)
        .unwrap_err()
        .to_string()
        .contains("hieght_m"));
}

/// On level ground a symmetric rigid vehicle with a lateral acceleration
/// a_y tips when a_y / g = a / h: SI_roll = 100 (1 - (a_y / g) h / a).
#[test]
fn lateral_acceleration_closed_form() {
    let v = shipped("mazzetto2013-articulated.toml"); // straight: rigid, symmetric
    let stance = v.stance_straight();
    let (a, h) = (0.45, 0.35);
    for ratio in [0.0, 0.3, 0.9, a / h] {
        // Centripetal acceleration toward the left: effective gravity leans right.
        let g_eff = DVec3::new(0.0, -ratio * G, -G);
        let r = evaluate(&stance, g_eff).unwrap();
        assert_eq!(r.roll_edge, EdgeSide::Right);
        assert!(
            (r.si_roll - 100.0 * (1.0 - ratio * h / a)).abs() < TOL,
            "{ratio}: {}",
            r.si_roll
        );
    }
}

/// On the circle, level ground: the speed at which SI_roll reaches zero
/// satisfies v_cg^2 / (g R_cg) = a / h where R_cg is the centre of gravity's
/// radius and a its distance to the outer edge along the radius. For the
/// articulated tractor on a large circle the steering is small and the
/// polygon nearly rectangular, so this holds to the steering's order, l / R.
#[test]
fn overturn_speed_on_level_ground_is_sqrt_g_r_a_over_h() {
    let v = shipped("mazzetto2013-articulated.toml");
    let r = 200.0;
    let c = CircleSetup::new(&v, r).unwrap();
    let (a, h) = (0.45, 0.35);
    let si = |speed: f64| {
        c.evaluate_moving(
            0.0,
            1.0,
            Motion {
                speed_m_s: speed,
                accel_m_s2: 0.0,
            },
        )
        .unwrap()
        .si_roll
    };
    // Bisection for SI_roll = 0.
    let (mut lo, mut hi) = (0.0, 200.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if si(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let cg = c.support().cg_m();
    let r_cg = (cg.truncate() - glam::DVec2::new(0.0, r)).length();
    let v_cg = lo * r_cg / r;
    let ratio = v_cg * v_cg / (G * r_cg);
    assert!(
        (ratio - a / h).abs() < 0.6 / r * (a / h),
        "v^2/(gR) = {ratio} vs a/h = {}",
        a / h
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Wheel loads of the core's equilibrium balance the normal force, and
    /// their resultant passes through P (the centre of gravity projected
    /// along the effective gravity), wherever the contact ends carry them.
    #[test]
    fn wheel_loads_balance(v in vehicle(false), f in 1.0..10.0f64, slope_deg in 0.0..30.0f64, phi in 0.0..TAU) {
        let c = CircleSetup::new(&v, v.min_turn_radius_m() * f).unwrap();
        let g = c.effective_gravity_m_s2(slope_deg.to_radians(), phi, Motion::STILL).unwrap();
        let Ok(eq) = c.evaluator().equilibrium(g) else { return Ok(()) };
        let model = c.evaluator().model();
        let n = v.mass_kg() * -g.z;
        let total: f64 = eq.loads_n.iter().sum();
        // The contacts' smooth onset (about 1e-6 of the load) shifts it.
        prop_assert!((total - n).abs() < 1e-5 * n, "{total} vs {n}");
        prop_assert!(eq.loads_n.iter().all(|x| *x >= 0.0));
        let mut moment = glam::DVec2::ZERO;
        for i in 0..4 {
            for e in 0..2 {
                moment += eq.end_m(model, i, e).truncate() * eq.end_loads_n[i][e];
            }
        }
        let p = moment / total;
        let cg = eq.cg_m;
        let want = cg.truncate() + g.truncate() * (cg.z / -g.z);
        // Penalty contacts and the solver's tolerance put the resultant
        // within about 1e-5 of the vehicle's size of P (3e-5 seen once, on
        // an articulated tractor at full articulation: not explained yet).
        prop_assert!((p - want).length() < 1e-4 * model_size(&c), "{p} vs {want}");
    }

    /// Zero speed and acceleration give exactly the static result.
    #[test]
    fn zero_speed_is_static(v in vehicle(false), f in 1.0..10.0f64, slope_deg in 0.0..40.0f64, phi in 0.0..TAU) {
        let c = CircleSetup::new(&v, v.min_turn_radius_m() * f).unwrap();
        let a = c.evaluate(slope_deg.to_radians(), phi).unwrap();
        let b = c.evaluate_moving(slope_deg.to_radians(), phi, Motion::STILL).unwrap();
        prop_assert_eq!(a, b);
    }

    /// Faster round the circle never raises the outer-side stability on level ground.
    #[test]
    fn speed_lowers_si_roll_on_level_ground(v in vehicle(true), f in 1.0..10.0f64, s1 in 0.0..8.0f64, s2 in 0.0..8.0f64) {
        let (lo, hi) = if s1 < s2 { (s1, s2) } else { (s2, s1) };
        let c = CircleSetup::new(&v, v.min_turn_radius_m() * f).unwrap();
        let at = |s: f64| c.evaluate_moving(0.0, 0.0, Motion { speed_m_s: s, accel_m_s2: 0.0 }).unwrap().si_roll;
        prop_assert!(at(hi) <= at(lo) + TOL);
    }

    /// Adding a mass straight above the centre of gravity never raises an
    /// overturn angle.
    #[test]
    fn mass_above_the_cg_never_raises_an_overturn_angle(
        v in vehicle(false), extra in 1.0..2000.0f64, above in 0.01..2.0f64, heading in 0.0..TAU,
    ) {
        let st = v.stance_straight();
        // Place the mass over the system centre of gravity, in the body frame
        // of the body that carries it (rear axle centre frame at pose ORIGIN).
        let body = body_of(&v);
        let at = CgSpec { forward_m: st.cg_m.x, left_m: st.cg_m.y, height_m: st.cg_m.z + above };
        // A mass high enough can put the centre of gravity outside the
        // support at full articulation: no such vehicle.
        let heavier = v.with_added_masses(&[AddedMass { mass_kg: extra, body, at }]);
        prop_assume!(heavier.is_ok());
        let heavier = heavier.unwrap();
        let a = static_overturn(&st, heading).unwrap().angle_rad;
        let b = static_overturn(&heavier.stance_straight(), heading).unwrap().angle_rad;
        prop_assert!(b <= a + TOL, "{b} > {a}");
        let lateral = static_overturn(&heavier.stance_straight(), FRAC_PI_2).unwrap();
        prop_assert!(lateral.angle_rad <= static_overturn(&st, FRAC_PI_2).unwrap().angle_rad + TOL);
    }
}
