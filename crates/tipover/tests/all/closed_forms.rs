//! Closed forms: a symmetric rigid vehicle on a pure side slope.

use std::f64::consts::FRAC_PI_2;

use proptest::prelude::*;
use tipover::ground::GroundPlane;
use tipover::support::overturn::{map_minima, static_overturn};
use tipover::support::stability::{evaluate, EdgeSide};
use tipover::vehicle::{ArticulatedSpec, ConventionalSpec, Vehicle};

use crate::common::{articulated_spec, conventional_spec};

/// Closed form and polygon code compute the same few products and ratios;
/// 1e-9 (percent or radians) is far above their rounding and far below any
/// modelling difference.
const CLOSED_FORM_TOL: f64 = 1e-9;

/// A conventional tractor made symmetric and rigid-rectangular: equal tracks
/// and tyres front and rear, centre of gravity on the centre line.
fn rectangular_conventional(mut s: ConventionalSpec) -> (Vehicle, f64, f64) {
    s.rear_axle.track_m = s.front_axle.track_m;
    s.rear_axle.tyre_width_m = s.front_axle.tyre_width_m;
    s.front_axle.kingpin_offset_m = 0.0;
    s.cg.left_m = 0.0;
    let a = s.front_axle.track_m / 2.0 + s.front_axle.tyre_width_m / 2.0;
    (Vehicle::conventional(s).unwrap(), a, s.cg.height_m)
}

/// An articulated tractor, straight, with equal tracks and tyres on both
/// halves and centres of gravity on the centre line: rigid when straight.
fn straight_articulated(mut s: ArticulatedSpec) -> Option<(Vehicle, f64, f64)> {
    s.rear.track_m = s.front.track_m;
    s.rear.tyre_width_m = s.front.tyre_width_m;
    s.front.cg.left_m = 0.0;
    s.rear.cg.left_m = 0.0;
    let a = s.front.track_m / 2.0 + s.front.tyre_width_m / 2.0;
    let m = s.front.mass_kg + s.rear.mass_kg;
    let h = (s.front.cg.height_m * s.front.mass_kg + s.rear.cg.height_m * s.rear.mass_kg) / m;
    Some((Vehicle::articulated(s).ok()?, a, h))
}

/// The vehicle straight at the origin heading along X on a plane falling
/// toward +Y, its left: a pure side slope with the left edge downhill.
fn check_side_slope(v: &Vehicle, a: f64, h: f64, slope: f64) -> Result<(), TestCaseError> {
    let stance = v.stance_straight();
    let plane = GroundPlane::new(slope, FRAC_PI_2).unwrap();
    let r = evaluate(&stance, plane.gravity_m_s2()).unwrap();
    let expected = 100.0 * (1.0 - h * slope.tan() / a);
    prop_assert!(
        (r.si_roll - expected).abs() < CLOSED_FORM_TOL,
        "SI_roll {} vs {expected}",
        r.si_roll
    );
    if slope > 0.0 {
        prop_assert_eq!(r.roll_edge, EdgeSide::Left); // at 0 both sides tie
    }
    // The gravity leans by the slope angle in the plane across the edge.
    let margin = (a / h).atan() - slope;
    prop_assert!((r.roll_margin_rad() - margin).abs() < CLOSED_FORM_TOL);
    // Energy: the centre of gravity, at rho = sqrt(a^2 + h^2) from the edge,
    // must turn through the tilt margin to stand above it.
    let rho = a.hypot(h);
    let e = tipover::support::stability::Support::new(&stance)
        .unwrap()
        .energy_margin(plane.gravity_m_s2())
        .unwrap();
    // Past the edge (negative margin) the margin is reported negative.
    let expected = margin.signum() * rho * (1.0 - margin.cos());
    prop_assert!(
        (e.roll_m - expected).abs() < CLOSED_FORM_TOL,
        "{} vs {expected}",
        e.roll_m
    );
    // Heading 90 degrees from uphill puts the left side downhill: tan = a / h.
    let o = static_overturn(&stance, FRAC_PI_2).unwrap();
    prop_assert!((o.angle_rad - (a / h).atan()).abs() < CLOSED_FORM_TOL);
    prop_assert_eq!(o.edge, EdgeSide::Left);
    let m = map_minima(&stance).unwrap();
    prop_assert!((m.lateral.angle_rad - (a / h).atan()).abs() < CLOSED_FORM_TOL);
    let level = evaluate(&stance, GroundPlane::level().gravity_m_s2()).unwrap();
    prop_assert!((level.roll_margin_rad() - m.lateral.angle_rad).abs() < CLOSED_FORM_TOL);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn conventional_on_a_side_slope(spec in conventional_spec(true), slope_deg in 0.0..60.0f64) {
        let (v, a, h) = rectangular_conventional(spec);
        check_side_slope(&v, a, h, slope_deg.to_radians())?;
    }

    #[test]
    fn articulated_straight_on_a_side_slope(spec in articulated_spec(true), slope_deg in 0.0..60.0f64) {
        if let Some((v, a, h)) = straight_articulated(spec) {
            check_side_slope(&v, a, h, slope_deg.to_radians())?;
        }
    }
}

#[test]
fn the_shipped_articulated_tractor_tips_sideways_at_atan_a_over_h() {
    // Mazzetto 2013 articulated: a = 0.70 / 2 + 0.20 / 2 = 0.45 m, h = 0.35 m.
    let v = crate::common::shipped("mazzetto2013-articulated.toml");
    let o = static_overturn(&v.stance_straight(), FRAC_PI_2).unwrap();
    assert!((o.angle_rad - (0.45f64 / 0.35).atan()).abs() < CLOSED_FORM_TOL);
    assert!((o.angle_rad.to_degrees() - 52.125).abs() < 1e-3);
}
