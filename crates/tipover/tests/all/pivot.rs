//! The pivoting front axle: closed forms for the free, stopped and locked
//! axle, and the invariants between them.

use std::f64::consts::{FRAC_PI_2, TAU};

use glam::DVec3;
use proptest::prelude::*;
use tipover::ground::GroundPlane;
use tipover::overturn::{map_minima, static_overturn};
use tipover::stability::{evaluate, EdgeSide, SupportPhase};
use tipover::vehicle::{ConventionalSpec, PivotSpec, Vehicle};

use crate::common::{conventional_spec, shipped};

/// Closed form against the general code: rounding only.
const TOL: f64 = 1e-9;

fn with_pivot(v: &Vehicle, height_m: f64, stop_deg: Option<f64>) -> Option<Vehicle> {
    let Vehicle::Conventional(c) = v else {
        return None;
    };
    let mut s: ConventionalSpec = *c.spec();
    s.front_axle.pivot = Some(PivotSpec {
        height_m,
        stop_rad: stop_deg.map(f64::to_radians),
    });
    Vehicle::conventional(s).ok()
}

/// The shipped conventional tractor, its front axle on a pivot 0.45 m above
/// the ground at the front axle centre (the case the issue asks for).
fn shipped_with_pivot(stop_deg: Option<f64>) -> Vehicle {
    with_pivot(&shipped("mazzetto2013-conventional.toml"), 0.45, stop_deg).unwrap()
}

/// Free axle on a pure side slope: the body tips about the line from the
/// downhill rear contact (half-width a_r, on the ground) to the pivot (at
/// the front axle, height z_p). In the cross-section through the centre of
/// gravity (x_g forward, h high) that line is a_r (1 - x_g / l) to the side
/// and z_p x_g / l high, so tan(alpha) = a_r (l - x_g) / (l h - z_p x_g).
fn free_side_slope_closed_form(s: &ConventionalSpec, z_p: f64) -> f64 {
    let a_r = s.rear_axle.track_m / 2.0 + s.rear_axle.tyre_width_m / 2.0;
    let (l, x, h) = (s.wheelbase_m, s.cg.forward_m, s.cg.height_m);
    (a_r * (l - x) / (l * h - z_p * x)).atan()
}

#[test]
fn shipped_tractor_free_axle_side_slope_closed_form() {
    let v = shipped_with_pivot(None);
    let o = static_overturn(&v.stance_straight(), FRAC_PI_2).unwrap();
    // a_r = 0.5, l = 1.2, x_g = 0.8, h = 0.6, z_p = 0.45: tan = 0.2 / 0.36.
    let expected = (0.5f64 * 0.4 / (1.2 * 0.6 - 0.45 * 0.8)).atan();
    assert!(
        (o.angle_rad - expected).abs() < TOL,
        "{} vs {expected}",
        o.angle_rad.to_degrees()
    );
    assert_eq!(o.edge, EdgeSide::Left);
    assert_eq!(o.axle_free_rad, None);
    assert!((o.angle_rad.to_degrees() - 29.0546).abs() < 1e-3);
}

/// The stopped axle, closed form in the body frame: with the axle rolled by
/// the stop about the pivot axis, the vehicle rests on the downhill rear
/// contact A and both front contacts C, D; on a side slope it tips about A-C
/// when det[C - A, G - A, g] = 0, with g = sin(a) y2 - cos(a) n2 for the
/// ground normal n2 of that stance and its downhill direction y2.
#[test]
fn shipped_tractor_stopped_axle_side_slope_closed_form() {
    let stop = 10f64.to_radians();
    let (a_r, a_f, l, z_p) = (0.5, 0.3 + 0.13, 1.2, 0.45);
    let a = DVec3::new(0.0, a_r, 0.0);
    let b = DVec3::new(l, 0.0, z_p);
    // Left side down: relative to the body the axle's left end rises.
    let rot = |v: DVec3| {
        DVec3::new(
            v.x,
            v.y * stop.cos() - v.z * stop.sin(),
            v.y * stop.sin() + v.z * stop.cos(),
        )
    };
    let c = b + rot(DVec3::new(l, a_f, 0.0) - b);
    let d = b + rot(DVec3::new(l, -a_f, 0.0) - b);
    let n2 = (c - a).cross(d - a).normalize();
    let n2 = if n2.z < 0.0 { -n2 } else { n2 };
    let x2 = (DVec3::X - n2 * n2.x).normalize();
    let y2 = n2.cross(x2); // the left in that stance: downhill
    let g = DVec3::new(0.8, 0.0, 0.6);
    let (u, r) = (c - a, g - a);
    let ur = u.cross(r);
    let alpha2 = (ur.dot(n2) / ur.dot(y2)).atan();
    let v = shipped_with_pivot(Some(10.0));
    let o = static_overturn(&v.stance_straight(), FRAC_PI_2).unwrap();
    assert!(
        (o.angle_rad - alpha2).abs() < TOL,
        "{} vs {}",
        o.angle_rad.to_degrees(),
        alpha2.to_degrees()
    );
    assert_eq!(o.edge, EdgeSide::Left);
    let free = static_overturn(&shipped_with_pivot(None).stance_straight(), FRAC_PI_2).unwrap();
    assert!((o.axle_free_rad.unwrap() - free.angle_rad).abs() < TOL);
    // The rear wheel on the uphill side is off the ground at the stop.
    let rear_right = DVec3::new(0.0, -a_r, 0.0);
    assert!((rear_right - a).dot(n2) > 0.01);
}

#[test]
fn locked_axle_is_the_rigid_tractor() {
    let v = shipped("mazzetto2013-conventional.toml");
    let o = static_overturn(&v.stance_straight(), FRAC_PI_2).unwrap();
    // The rear-to-front lateral edge from (0, 0.5) to (1.2, 0.43), 0.8 m ahead.
    let (x0, y0, x1, y1) = (0.0f64, 0.5f64, 1.2f64, 0.43f64);
    let dist = ((x1 - x0) * (y0 - 0.0) - (y1 - y0) * (x0 - 0.8)) / (x1 - x0).hypot(y1 - y0);
    // Heading 90: downhill along +y, so k is the normal's y component.
    let k = (x1 - x0) / (x1 - x0).hypot(y1 - y0);
    assert!((o.angle_rad - (dist / (0.6 * k)).atan()).abs() < TOL);
}

#[test]
fn evaluate_follows_the_support_in_force() {
    let v = shipped_with_pivot(Some(10.0));
    let st = v.stance_straight();
    let free = static_overturn(&shipped_with_pivot(None).stance_straight(), FRAC_PI_2).unwrap();
    let over = static_overturn(&st, FRAC_PI_2).unwrap();
    let at = |deg: f64| {
        evaluate(
            &st,
            GroundPlane::new(deg.to_radians(), FRAC_PI_2)
                .unwrap()
                .gravity_m_s2(),
        )
        .unwrap()
    };
    let below = at(free.angle_rad.to_degrees() - 0.5);
    assert_eq!(below.phase, SupportPhase::AxleFree);
    assert!(below.si_roll > 0.0);
    let between = at(0.5 * (free.angle_rad + over.angle_rad).to_degrees());
    assert_eq!(between.phase, SupportPhase::AxleAtStop(EdgeSide::Left));
    assert!(between.si_roll > 0.0);
    // At the final overturn angle the stopped support's index reads zero.
    let end = evaluate(
        &st,
        GroundPlane::new(over.angle_rad, FRAC_PI_2)
            .unwrap()
            .gravity_m_s2(),
    )
    .unwrap();
    assert_eq!(end.phase, SupportPhase::AxleAtStop(EdgeSide::Left));
    assert!(end.si_roll.abs() < 1e-7, "{}", end.si_roll);
    // Free axle without stops: past the axis it has gone over.
    let no_stop = shipped_with_pivot(None).stance_straight();
    let r = evaluate(
        &no_stop,
        GroundPlane::new(free.angle_rad + 0.01, FRAC_PI_2)
            .unwrap()
            .gravity_m_s2(),
    )
    .unwrap();
    assert_eq!(r.phase, SupportPhase::AxleFree);
    assert!(r.si_roll < 0.0);
    let r = evaluate(
        &no_stop,
        GroundPlane::new(free.angle_rad, FRAC_PI_2)
            .unwrap()
            .gravity_m_s2(),
    )
    .unwrap();
    assert!(r.si_roll.abs() < 1e-7);
}

#[test]
fn a_tiny_stop_is_the_locked_axle() {
    let locked = static_overturn(
        &shipped("mazzetto2013-conventional.toml").stance_straight(),
        FRAC_PI_2,
    )
    .unwrap();
    let tiny =
        static_overturn(&shipped_with_pivot(Some(1e-7)).stance_straight(), FRAC_PI_2).unwrap();
    assert!(
        (tiny.angle_rad - locked.angle_rad).abs() < 1e-6,
        "{} vs {}",
        tiny.angle_rad,
        locked.angle_rad
    );
}

#[test]
fn pivot_fields_in_a_vehicle_file() {
    let base = std::fs::read_to_string(
        crate::common::workspace().join("vehicles/mazzetto2013-conventional.toml"),
    )
    .unwrap();
    let text = base.replace(
        "[rear_axle]",
        "[front_axle.pivot]\nheight_m = 0.45\nstop_deg = 10\n\n[rear_axle]",
    );
    let f = tipover::file::parse_vehicle(&text).unwrap();
    assert_eq!(f.vehicle, shipped_with_pivot(Some(10.0)));
    let bad = text.replace("stop_deg = 10", "stop_deg = 100");
    let e = tipover::file::parse_vehicle(&bad).unwrap_err().to_string();
    assert!(
        e.contains("front_axle.pivot.stop_deg") && e.contains("between 0 and 90"),
        "{e}"
    );
    let bad = text.replace("height_m = 0.45", "height_m = -0.45");
    let e = tipover::file::parse_vehicle(&bad).unwrap_err().to_string();
    assert!(e.contains("front_axle.pivot.height_m"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The free-axle closed form on a side slope, for generated tractors.
    #[test]
    fn free_axle_side_slope(spec in conventional_spec(true), zp_frac in 0.1..0.9f64) {
        let v0 = Vehicle::conventional(spec);
        prop_assume!(v0.is_ok());
        let v0 = v0.unwrap();
        // A pivot below the tipping line's reach: z_p x_g < l h.
        let z_p = zp_frac * spec.cg.height_m * spec.wheelbase_m / spec.cg.forward_m.max(1e-6) * 0.9;
        let z_p = z_p.min(spec.cg.height_m * 0.95);
        let Some(v) = with_pivot(&v0, z_p, None) else { return Ok(()) };
        let o = static_overturn(&v.stance_straight(), FRAC_PI_2).unwrap();
        // Unless the pivot is so high that body and axle tip together about
        // the four-wheel edge first (then the locked value binds).
        let locked = static_overturn(&v0.stance_straight(), FRAC_PI_2).unwrap().angle_rad;
        let expected = free_side_slope_closed_form(&spec, z_p).min(locked);
        prop_assert!((o.angle_rad - expected).abs() < TOL);
    }

    /// A free pivot never makes the vehicle more stable than a locked axle,
    /// and stops put the final overturn between the two.
    #[test]
    fn free_le_stopped_le_locked(
        spec in conventional_spec(false), zp_frac in 0.1..0.9f64, stop_deg in 1.0..30.0f64, heading in 0.0..TAU,
    ) {
        let v0 = Vehicle::conventional(spec);
        prop_assume!(v0.is_ok());
        let v0 = v0.unwrap();
        let z_p = zp_frac * spec.cg.height_m;
        let (Some(free), Some(stopped)) = (with_pivot(&v0, z_p, None), with_pivot(&v0, z_p, Some(stop_deg))) else {
            return Ok(());
        };
        let a_free = static_overturn(&free.stance_straight(), heading).unwrap().angle_rad;
        let a_stop = static_overturn(&stopped.stance_straight(), heading).unwrap().angle_rad;
        let a_lock = static_overturn(&v0.stance_straight(), heading).unwrap().angle_rad;
        prop_assert!(a_free <= a_lock + TOL, "free {a_free} > locked {a_lock}");
        prop_assert!(a_free <= a_stop + TOL, "free {a_free} > stopped {a_stop}");
        prop_assert!(a_stop <= a_lock + TOL, "stopped {a_stop} > locked {a_lock}");
        // Minima keep the order too.
        let m_free = map_minima(&free.stance_straight()).unwrap();
        let m_lock = map_minima(&v0.stance_straight()).unwrap();
        prop_assert!(m_free.lateral.angle_rad <= m_lock.lateral.angle_rad + 1e-6);
    }
}

/// With a free axle the loads are determinate. The axle balances about its
/// pivot: a_f (F_left - F_right) + z_p t_y (F_left + F_right) = 0 with
/// t_y = -tan(slope) the tangential force per unit load, so the downhill front
/// wheel carries F_front z_p tan(slope) / a_f more than the uphill one.
#[test]
fn free_axle_wheel_loads_balance_the_axle_about_its_pivot() {
    let v = shipped_with_pivot(None);
    let st = v.stance_straight();
    for slope_deg in [0.0f64, 10.0, 20.0] {
        let slope = slope_deg.to_radians();
        let g = GroundPlane::new(slope, FRAC_PI_2).unwrap().gravity_m_s2();
        let l = tipover::loads::wheel_loads(&st, g, v.mass_kg(), [1.0; 4]).unwrap();
        let n = v.mass_kg() * -g.z;
        assert!((l.normal_n.iter().sum::<f64>() - n).abs() < 1e-9 * n);
        let (fl, fr) = (l.normal_n[2], l.normal_n[3]);
        let a_f = 0.3; // contact centres at half the front track
        let expected = (fl + fr) * 0.45 * slope.tan() / a_f;
        assert!(
            ((fl - fr) - expected).abs() < 1e-6 * n,
            "slope {slope_deg}: {} vs {expected}",
            fl - fr
        );
        // Front axle share by the lever rule along the wheelbase: P is 0.8 m
        // ahead of the rear axle on a side slope (no longitudinal shift).
        assert!(((fl + fr) - n * 0.8 / 1.2).abs() < 1e-6 * n);
    }
}
