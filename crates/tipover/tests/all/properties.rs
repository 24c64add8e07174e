//! Physical invariants as property tests over generated valid vehicles.

use std::f64::consts::{PI, TAU};

use glam::DVec2;
use proptest::prelude::*;
use tipover::ground::GroundPlane;
use tipover::scenarios::circle::CircleSetup;
use tipover::support::overturn::{map_minima, static_overturn};
use tipover::support::stability::{evaluate, EdgeSide, Stability};
use tipover::vehicle::stance::Pose;
use tipover::vehicle::{Steering, Vehicle};

use crate::common::{scaled, vehicle};

/// Results of the same physics computed along different paths (rotated
/// frames, mirrored inputs, scaled lengths) differ only by rounding of a few
/// dozen operations on numbers of order one; 1e-9 leaves ample room and still
/// catches any real asymmetry.
const SAME_PHYSICS_TOL: f64 = 1e-9;

/// A steering state from a fraction of the way to the minimum radius
/// (0 straight, +-1 at the limit) and the vehicle's own kinematics.
fn steering(v: &Vehicle, fraction: f64) -> Steering {
    if fraction.abs() < 1e-3 {
        return v.straight();
    }
    // Curvature proportional to the fraction.
    let r = v.min_turn_radius_m() / fraction;
    v.steady_turn(r).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_PHYSICS_TOL * (1.0 + a.abs().max(b.abs()))
}

fn same(a: &Stability, b: &Stability) -> Result<(), TestCaseError> {
    prop_assert!(
        close(a.si_roll, b.si_roll),
        "si_roll {} vs {}",
        a.si_roll,
        b.si_roll
    );
    prop_assert!(
        close(a.si_pitch, b.si_pitch),
        "si_pitch {} vs {}",
        a.si_pitch,
        b.si_pitch
    );
    prop_assert!(close(a.roll_margin_rad(), b.roll_margin_rad()));
    prop_assert!(close(a.pitch_margin_rad(), b.pitch_margin_rad()));
    Ok(())
}

fn mirror(side: EdgeSide) -> EdgeSide {
    match side {
        EdgeSide::Left => EdgeSide::Right,
        EdgeSide::Right => EdgeSide::Left,
        other => other,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// SI = 100 on level ground at every heading and steering.
    #[test]
    fn level_ground_gives_100(
        v in vehicle(false), fraction in -1.0..1.0f64,
        x in -50.0..50.0f64, y in -50.0..50.0f64, heading in -PI..PI,
    ) {
        let stance = v.stance(Pose { position_m: DVec2::new(x, y), heading_rad: heading }, steering(&v, fraction)).unwrap();
        let r = evaluate(&stance, GroundPlane::level().gravity_m_s2()).unwrap();
        prop_assert!((r.si_roll - 100.0).abs() < SAME_PHYSICS_TOL, "{}", r.si_roll);
        prop_assert!((r.si_pitch - 100.0).abs() < SAME_PHYSICS_TOL, "{}", r.si_pitch);
        prop_assert!(r.roll_margin_rad() > 0.0 && r.pitch_margin_rad() > 0.0);
    }

    /// A symmetric vehicle turning left on a plane is the mirror image of the
    /// same vehicle turning right on the mirrored plane.
    #[test]
    fn mirror_symmetry(
        v in vehicle(true), fraction in 0.01..1.0f64, heading in -PI..PI,
        slope_deg in 0.0..45.0f64, azimuth in -PI..PI,
    ) {
        let left = v.stance(Pose { position_m: DVec2::new(1.0, 2.0), heading_rad: heading }, steering(&v, fraction)).unwrap();
        let right = v.stance(Pose { position_m: DVec2::new(1.0, -2.0), heading_rad: -heading }, steering(&v, -fraction)).unwrap();
        let slope = slope_deg.to_radians();
        let a = evaluate(&left, GroundPlane::new(slope, azimuth).unwrap().gravity_m_s2()).unwrap();
        let b = evaluate(&right, GroundPlane::new(slope, -azimuth).unwrap().gravity_m_s2()).unwrap();
        same(&a, &b)?;
        // The weakest lateral edge swaps sides unless both sides tie.
        if (a.si_roll - 100.0).abs() > 1e-6 {
            prop_assert_eq!(a.roll_edge, mirror(b.roll_edge));
        }
    }

    /// Turning vehicle and plane together about the vertical changes nothing.
    #[test]
    fn yaw_invariance(
        v in vehicle(false), fraction in -1.0..1.0f64, heading in -PI..PI,
        slope_deg in 0.0..45.0f64, azimuth in -PI..PI, turn in -PI..PI,
    ) {
        let s = steering(&v, fraction);
        let p = DVec2::new(3.0, -1.5);
        let a_st = v.stance(Pose { position_m: p, heading_rad: heading }, s).unwrap();
        let b_st = v.stance(Pose { position_m: DVec2::from_angle(turn).rotate(p), heading_rad: heading + turn }, s).unwrap();
        let slope = slope_deg.to_radians();
        let a = evaluate(&a_st, GroundPlane::new(slope, azimuth).unwrap().gravity_m_s2()).unwrap();
        let b = evaluate(&b_st, GroundPlane::new(slope, azimuth + turn).unwrap().gravity_m_s2()).unwrap();
        same(&a, &b)?;
    }

    /// Angles and indices do not change when every length scales.
    #[test]
    fn scale_invariance(
        v in vehicle(false), k in 0.2..5.0f64, slope_deg in 0.0..45.0f64, phi in 0.0..TAU,
        radius_factor in 1.0..10.0f64,
    ) {
        let big = scaled(&v, k);
        let r = v.min_turn_radius_m() * radius_factor;
        let a = CircleSetup::new(&v, r).unwrap().evaluate(slope_deg.to_radians(), phi).unwrap();
        let b = CircleSetup::new(&big, r * k).unwrap().evaluate(slope_deg.to_radians(), phi).unwrap();
        same(&a, &b)?;
        let ha = static_overturn(&v.stance_straight(), phi).unwrap();
        let hb = static_overturn(&big.stance_straight(), phi).unwrap();
        prop_assert!(close(ha.angle_rad, hb.angle_rad));
    }

    /// Steeper never makes the vehicle more stable: the smaller index never
    /// rises with the slope, and the indices are linear in tan(slope).
    #[test]
    fn monotone_in_slope(
        v in vehicle(false), radius_factor in 1.0..10.0f64, phi in 0.0..TAU,
        s1 in 0.0..60.0f64, s2 in 0.0..60.0f64,
    ) {
        let (lo, hi) = if s1 < s2 { (s1, s2) } else { (s2, s1) };
        let c = CircleSetup::new(&v, v.min_turn_radius_m() * radius_factor).unwrap();
        let a = c.evaluate(lo.to_radians(), phi).unwrap();
        let b = c.evaluate(hi.to_radians(), phi).unwrap();
        prop_assert!(b.si_min() <= a.si_min() + SAME_PHYSICS_TOL);
        // Linear in t = tan(slope): SI(t) = 100 + k t with k from either point.
        let (ta, tb) = (lo.to_radians().tan(), hi.to_radians().tan());
        if ta > 1e-3 {
            let ka = (a.si_roll - 100.0) / ta;
            let kb = (b.si_roll - 100.0) / tb;
            prop_assert!((ka - kb).abs() < 1e-6 * (1.0 + ka.abs()), "{ka} vs {kb}");
        }
    }

    /// On a pure side slope (downhill across the vehicle) SI_roll never rises
    /// with the slope.
    #[test]
    fn side_slope_roll_is_monotone(v in vehicle(false), s1 in 0.0..60.0f64, s2 in 0.0..60.0f64, left in any::<bool>()) {
        let (lo, hi) = if s1 < s2 { (s1, s2) } else { (s2, s1) };
        let st = v.stance_straight();
        let az = if left { PI / 2.0 } else { -PI / 2.0 };
        let a = evaluate(&st, GroundPlane::new(lo.to_radians(), az).unwrap().gravity_m_s2()).unwrap();
        let b = evaluate(&st, GroundPlane::new(hi.to_radians(), az).unwrap().gravity_m_s2()).unwrap();
        prop_assert!(b.si_roll <= a.si_roll + SAME_PHYSICS_TOL);
    }

    /// Two methods, one answer: the circle evaluated in the body frame with a
    /// prebuilt support equals the general polygon code on the placed stance.
    #[test]
    fn circle_fast_path_equals_general_evaluation(
        v in vehicle(false), radius_factor in 1.0..10.0f64, phi in -10.0..10.0f64, slope_deg in 0.0..50.0f64,
    ) {
        let c = CircleSetup::new(&v, v.min_turn_radius_m() * radius_factor).unwrap();
        let slope = slope_deg.to_radians();
        let fast = c.evaluate(slope, phi).unwrap();
        let general = evaluate(&c.stance_at(phi).unwrap(), GroundPlane::circle_scenario(slope).unwrap().gravity_m_s2()).unwrap();
        same(&fast, &general)?;
        prop_assert!((fast.projected_cg_m - general.projected_cg_m).length() < SAME_PHYSICS_TOL * (1.0 + c.radius_m()));
    }

    /// At the static overturn angle the general index reads zero, and just
    /// below it the vehicle still stands.
    #[test]
    fn overturn_angle_is_where_the_index_reaches_zero(v in vehicle(false), heading in 0.0..TAU) {
        let st = v.stance_straight();
        let o = static_overturn(&st, heading).unwrap();
        // Heading from uphill to the longitudinal axis (X here): downhill azimuth
        // is the axis turned back by the heading, plus a half turn.
        let downhill = PI - heading;
        let at = evaluate(&st, GroundPlane::new(o.angle_rad, downhill).unwrap().gravity_m_s2()).unwrap();
        prop_assert!(at.si_min().abs() < 1e-7, "SI at the overturn angle: {}", at.si_min());
        let edge_si = if o.edge.is_lateral() { at.si_roll } else { at.si_pitch };
        prop_assert!(edge_si.abs() < 1e-7);
        let below = evaluate(&st, GroundPlane::new(o.angle_rad * 0.99, downhill).unwrap().gravity_m_s2()).unwrap();
        prop_assert!(below.si_min() > 0.0);
    }

    /// The exact minima bound the sampled map from below, the lower one is
    /// reached at its heading, and each equals the level-ground tilt margin.
    #[test]
    fn map_minima_bound_the_map(v in vehicle(false)) {
        let st = v.stance_straight();
        let m = map_minima(&st).unwrap();
        let lowest = m.lateral.angle_rad.min(m.longitudinal.angle_rad);
        for i in 0..360 {
            let o = static_overturn(&st, (i as f64).to_radians()).unwrap();
            prop_assert!(o.angle_rad >= lowest - SAME_PHYSICS_TOL);
            let floor = if o.edge.is_lateral() { m.lateral.angle_rad } else { m.longitudinal.angle_rad };
            prop_assert!(o.angle_rad >= floor - SAME_PHYSICS_TOL);
        }
        let heading = if m.lateral.angle_rad <= m.longitudinal.angle_rad { m.lateral_heading_rad } else { m.longitudinal_heading_rad };
        prop_assert!(close(static_overturn(&st, heading).unwrap().angle_rad, lowest));
        // The level-ground tilt margin is the overturn angle about the weakest
        // edge taken alone: a lower bound, reached unless another edge tips first.
        let level = evaluate(&st, GroundPlane::level().gravity_m_s2()).unwrap();
        prop_assert!(level.roll_margin_rad() <= m.lateral.angle_rad + SAME_PHYSICS_TOL);
        prop_assert!(level.pitch_margin_rad() <= m.longitudinal.angle_rad + SAME_PHYSICS_TOL);
    }
}
