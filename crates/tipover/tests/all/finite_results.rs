//! Issue 9: no public evaluation returns NaN or infinity for any finite
//! input that the file checks accept. Vehicle files are generated over the
//! whole accepted range (lengths 1 mm to 100 m, masses 1 g to 1000 t, limit
//! angles 0.1 to 89.9 degrees, with pivots, roll joints, added masses and
//! tanks, the bounds themselves included) and go through `parse_vehicle`;
//! whatever it accepts is evaluated on slopes in [0, 90) degrees, at speeds
//! and accelerations within the command line's limits (50 m/s, 50 m/s^2),
//! on radii from the minimum to 10 km. Every number of every `Ok` is finite.

use std::f64::consts::TAU;

use glam::DVec3;
use proptest::prelude::*;
use tipover::file::parse_vehicle;
use tipover::ground::GroundPlane;
use tipover::publication::paper_index::PaperSetup;
use tipover::scenarios::circle::{CircleSetup, Motion};
use tipover::support::overturn::{map_minima, static_overturn, Overturn};
use tipover::support::stability::{evaluate, Stability};
use tipover::vehicle::{
    MAX_LENGTH_M, MAX_LIMIT_ANGLE_RAD, MAX_MASS_KG, MIN_LENGTH_M, MIN_LIMIT_ANGLE_RAD, MIN_MASS_KG,
    MIN_STOP_ANGLE_RAD,
};

/// Log-uniform in [lo, hi], the bounds themselves now and then.
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(lo),
        1 => Just(hi),
        8 => (lo.ln()..=hi.ln()).prop_map(f64::exp),
    ]
    .prop_map(move |x| x.clamp(lo, hi))
}

fn length() -> impl Strategy<Value = f64> {
    log_range(MIN_LENGTH_M, MAX_LENGTH_M)
}

fn mass() -> impl Strategy<Value = f64> {
    log_range(MIN_MASS_KG, MAX_MASS_KG)
}

/// A fraction in [0, 1], the ends included.
fn fraction() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 1 => Just(1.0), 8 => 0.0..=1.0f64]
}

fn limit_deg() -> impl Strategy<Value = f64> {
    log_range(
        MIN_LIMIT_ANGLE_RAD.to_degrees(),
        MAX_LIMIT_ANGLE_RAD.to_degrees(),
    )
}

fn stop_deg() -> impl Strategy<Value = Option<f64>> {
    prop::option::of(log_range(
        MIN_STOP_ANGLE_RAD.to_degrees(),
        MAX_LIMIT_ANGLE_RAD.to_degrees(),
    ))
}

/// A number as TOML (f64's Debug form is valid TOML: `0.001`, `1e-7`, `100.0`).
fn t(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// `[[mass]]` and `[[tank]]` tables on `body` (None: the chassis default).
fn extras(body: Option<&'static str>) -> impl Strategy<Value = String> {
    let body_line = move || body.map_or(String::new(), |b| format!("body = \"{b}\"\n"));
    let mass_table = (mass(), -1.0..1.0f64, -0.3..0.3f64, length()).prop_map(
        move |(m, x, y, h)| {
            format!(
                "\n[[mass]]\nname = \"m\"\n{}mass_kg = {}\nforward_m = {}\nleft_m = {}\nheight_m = {}\n",
                body_line(),
                t(m),
                t(x),
                t(y),
                t(h)
            )
        },
    );
    let tank_table = (
        any::<bool>(),
        (-1.0..1.0f64, -0.3..0.3f64, length()),
        (length(), length(), length()),
        fraction(),
        log_range(1.0, 25_000.0),
    )
        .prop_map(move |(cyl, (x, y, floor), (l, w, h), fill, rho)| {
            let size = if cyl {
                format!("shape = \"cylinder\"\nlength_m = {}\ndiameter_m = {}\n", t(l), t(w))
            } else {
                format!(
                    "length_m = {}\nwidth_m = {}\nheight_m = {}\n",
                    t(l),
                    t(w),
                    t(h)
                )
            };
            format!(
                "\n[[tank]]\nname = \"t\"\n{}forward_m = {}\nleft_m = {}\nfloor_m = {}\n{size}fill = {}\ndensity_kg_m3 = {}\n",
                body_line(),
                t(x),
                t(y),
                t(floor),
                t(fill),
                t(rho)
            )
        });
    (
        prop::collection::vec(mass_table, 0..=2),
        prop::collection::vec(tank_table, 0..=2),
    )
        .prop_map(|(m, t)| m.concat() + &t.concat())
}

/// A conventional tractor's file: sizes over the whole accepted range, the
/// centre of gravity placed as a fraction of the wheelbase and track so that
/// a fair share passes the support check.
fn conventional() -> impl Strategy<Value = String> {
    (
        (mass(), length(), limit_deg()),
        (0.0..1.0f64, -0.5..0.5f64, length()),
        (length(), 0.0..1.0f64, 0.0..1.0f64),
        (length(), 0.0..1.0f64),
        prop::option::of((length(), stop_deg())),
        extras(None),
    )
        .prop_map(
            |((m, wb, steer), (fx, fy, h), (tf, pf, ko), (tr, pr), pivot, extras)| {
                let pivot = pivot.map_or(String::new(), |(ph, stop)| {
                    format!(
                        "\n[front_axle.pivot]\nheight_m = {}\n{}",
                        t(ph),
                        stop.map_or(String::new(), |s| format!("stop_deg = {}\n", t(s)))
                    )
                });
                format!(
                    "kind = \"conventional\"\nname = \"p\"\nmass_kg = {}\nwheelbase_m = {}\nmax_steer_deg = {}\n\n[cg]\nforward_m = {}\nleft_m = {}\nheight_m = {}\n\n[front_axle]\ntrack_m = {}\ntyre_width_m = {}\nkingpin_offset_m = {}\n{pivot}\n[rear_axle]\ntrack_m = {}\ntyre_width_m = {}\n{extras}",
                    t(m),
                    t(wb),
                    t(steer),
                    t(fx * wb),
                    t(fy * tf.min(tr)),
                    t(h),
                    t(tf),
                    t((pf * tf).max(MIN_LENGTH_M)),
                    t(ko * tf / 2.0 * 0.99),
                    t(tr),
                    t((pr * tr).max(MIN_LENGTH_M)),
                )
            },
        )
}

fn half(name: &'static str) -> impl Strategy<Value = String> {
    (
        (mass(), length(), length(), 0.0..1.0f64),
        (-0.5..0.5f64, -0.5..0.5f64, length()),
    )
        .prop_map(move |((m, l, track, p), (fx, fy, h))| {
            format!(
                "\n[{name}]\nmass_kg = {}\njoint_to_axle_m = {}\ntrack_m = {}\ntyre_width_m = {}\n\n[{name}.cg]\nforward_m = {}\nleft_m = {}\nheight_m = {}\n",
                t(m),
                t(l),
                t(track),
                t((p * track).max(MIN_LENGTH_M)),
                t(fx * l),
                t(fy * track),
                t(h)
            )
        })
}

fn articulated() -> impl Strategy<Value = String> {
    (
        limit_deg(),
        prop::option::of((length(), stop_deg())),
        half("front"),
        half("rear"),
        prop_oneof![Just("front"), Just("rear")].prop_flat_map(|b| extras(Some(b))),
    )
        .prop_map(|(lim, joint, front, rear, extras)| {
            let joint = joint.map_or(String::new(), |(jh, stop)| {
                format!(
                    "\n[roll_joint]\nheight_m = {}\n{}",
                    t(jh),
                    stop.map_or(String::new(), |s| format!("stop_deg = {}\n", t(s)))
                )
            });
            format!(
                "kind = \"articulated\"\nname = \"p\"\nmax_articulation_deg = {}\n{joint}{front}{rear}{extras}",
                t(lim)
            )
        })
}

fn finite(what: &str, x: f64) -> Result<(), TestCaseError> {
    prop_assert!(x.is_finite(), "{what} = {x}");
    Ok(())
}

fn stability_finite(what: &str, s: &Stability) -> Result<(), TestCaseError> {
    finite(&format!("{what}: si_roll"), s.si_roll)?;
    finite(&format!("{what}: si_pitch"), s.si_pitch)?;
    finite(&format!("{what}: roll margin"), s.roll_margin_rad())?;
    finite(&format!("{what}: pitch margin"), s.pitch_margin_rad())?;
    finite(&format!("{what}: P.x"), s.projected_cg_m.x)?;
    finite(&format!("{what}: P.y"), s.projected_cg_m.y)
}

fn overturn_finite(what: &str, o: &Overturn) -> Result<(), TestCaseError> {
    finite(what, o.angle_rad)
}

proptest! {
    #![proptest_config(ProptestConfig {
        // About a quarter of the generated files pass the checks; 32 cases
        // keep the debug test run short. PROPTEST_CASES=1000 for a long run.
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|c| c.parse().ok())
            .unwrap_or(32),
        max_shrink_iters: 256,
        ..ProptestConfig::default()
    })]

    #[test]
    fn no_public_evaluation_returns_nan_or_infinity(
        text in prop_oneof![conventional(), articulated()],
        slope in 0.0..90.0f64,
        phi in 0.0..TAU,
        heading in 0.0..TAU,
        radius_factor in log_range(1.0, 1e4),
        speed in -50.0..=50.0f64,
        accel in -50.0..=50.0f64,
        stiffness in prop::array::uniform4(log_range(1e3, 1e9)),
    ) {
        let Ok(file) = parse_vehicle(&text) else {
            return Ok(());
        };
        let v = file.vehicle;
        let slope_rad = slope.to_radians();
        let stance = v.stance_straight();
        let plane = GroundPlane::new(slope_rad, 0.0).unwrap();
        if let Ok(s) = evaluate(&stance, plane.gravity_m_s2()) {
            stability_finite("evaluate", &s)?;
        }
        if let Ok(o) = static_overturn(&stance, heading) {
            overturn_finite("static_overturn", &o)?;
        }
        if let Ok(m) = map_minima(&stance) {
            overturn_finite("lateral minimum", &m.lateral)?;
            overturn_finite("longitudinal minimum", &m.longitudinal)?;
            finite("lateral heading", m.lateral_heading_rad)?;
            finite("longitudinal heading", m.longitudinal_heading_rad)?;
        }
        let r_min = v.min_turn_radius_m();
        finite("min_turn_radius_m", r_min)?;
        let radius = (r_min * radius_factor).min(r_min.max(1e4));
        let motion = Motion { speed_m_s: speed, accel_m_s2: accel };
        let contacts = tipover::mechanics::ContactSpec {
            stiffness_n_m: stiffness.map(Some),
            ..file.contacts
        };
        let circle = v
            .steady_turn(radius)
            .ok()
            .and_then(|s| CircleSetup::with_contacts(&v, radius, s, &contacts).ok());
        if let Some(c) = circle {
            for m in [Motion::STILL, motion] {
                if let Ok(s) = c.evaluate_moving(slope_rad, phi, m) {
                    stability_finite("circle", &s)?;
                }
                if let Ok(e) = c.energy_margin(slope_rad, phi, m) {
                    finite("energy roll", e.roll_m)?;
                    finite("energy pitch", e.pitch_m)?;
                }
                if let Ok(g) = c.effective_gravity_m_s2(slope_rad, phi, m) {
                    prop_assert!(g.is_finite(), "effective gravity {g}");
                }
                if let Ok(Ok(l)) = c.wheel_loads(slope_rad, phi, m) {
                    for (i, n) in l.normal_n.iter().enumerate() {
                        finite(&format!("load {i}"), *n)?;
                    }
                    finite("ltr", l.ltr)?;
                    finite("friction demand", l.friction_demand)?;
                }
            }
        }
        if let Ok(p) = PaperSetup::new(&v, radius) {
            if let Ok(i) = p.evaluate(slope_rad, phi) {
                finite("paper si_roll", i.si_roll)?;
                finite("paper si_pitch", i.si_pitch)?;
            }
        }
        // Level ground: the indices are 100 by construction, never a surprise.
        if let Ok(s) = evaluate(&stance, DVec3::new(0.0, 0.0, -9.80665)) {
            stability_finite("level", &s)?;
        }
    }
}
