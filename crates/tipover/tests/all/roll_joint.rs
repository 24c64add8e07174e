//! The articulated tractor's passive roll (oscillating) joint: each half
//! stands on its own two wheels and the joint and tips under its own weight.

use std::f64::consts::{FRAC_PI_2, TAU};

use tipover::ground::GroundPlane;
use tipover::overturn::static_overturn;
use tipover::stability::{evaluate, EdgeSide, RollPart};
use tipover::vehicle::{ArticulatedSpec, PivotSpec, Vehicle};

use crate::common::shipped;

const TOL: f64 = 1e-9;

/// The shipped articulated tractor with its halves' centres of gravity moved
/// toward the joint (rear 0.2 m ahead of its axle, front 0.15 m behind its),
/// the front one `front_h` high, and a roll joint `z_j` high with `stop`.
fn tractor(front_h: f64, z_j: f64, stop_deg: Option<f64>) -> (Vehicle, ArticulatedSpec) {
    let Vehicle::Articulated(a) = shipped("mazzetto2013-articulated.toml") else {
        unreachable!()
    };
    let mut s = *a.spec();
    s.rear.cg.forward_m = 0.2;
    s.front.cg.forward_m = -0.15;
    s.front.cg.height_m = front_h;
    s.roll_joint = Some(PivotSpec {
        height_m: z_j,
        stop_rad: stop_deg.map(f64::to_radians),
    });
    (Vehicle::articulated(s).unwrap(), s)
}

/// A half tips sideways about the line from its outer contact (half-width a,
/// on its axle) to the joint (l from the axle, z_j high); with its centre of
/// gravity x toward the joint and h high: tan = a (l - x) / (l h - z_j x).
fn half_closed_form(a: f64, l: f64, x: f64, h: f64, z_j: f64) -> f64 {
    (a * (l - x) / (l * h - z_j * x)).atan()
}

#[test]
fn each_half_tips_at_its_own_closed_form_and_the_lower_one_first() {
    let z_j = 0.3;
    for front_h in [0.30, 0.35, 0.45] {
        let (v, s) = tractor(front_h, z_j, None);
        let a = s.rear.track_m / 2.0 + s.rear.tyre_width_m / 2.0;
        let rear = half_closed_form(
            a,
            s.rear.joint_to_axle_m,
            s.rear.cg.forward_m,
            s.rear.cg.height_m,
            z_j,
        );
        let front = half_closed_form(
            a,
            s.front.joint_to_axle_m,
            -s.front.cg.forward_m,
            s.front.cg.height_m,
            z_j,
        );
        let o = static_overturn(&v.stance_straight(), FRAC_PI_2).unwrap();
        let (expected, part) = if rear < front {
            (rear, RollPart::Rear)
        } else {
            (front, RollPart::Front)
        };
        assert!(
            (o.angle_rad - expected).abs() < TOL,
            "front h {front_h}: {} vs {}",
            o.angle_rad.to_degrees(),
            expected.to_degrees()
        );
        assert_eq!(
            o.part, part,
            "front h {front_h}: rear {rear}, front {front}"
        );
        assert_eq!(o.edge, EdgeSide::Left);
        // The index agrees: zero at that slope, for that half.
        let r = evaluate(
            &v.stance_straight(),
            GroundPlane::new(expected, FRAC_PI_2)
                .unwrap()
                .gravity_m_s2(),
        )
        .unwrap();
        assert!(r.si_roll.abs() < 1e-7, "{}", r.si_roll);
        assert_eq!(r.roll_part, part);
    }
}

#[test]
fn without_the_joint_the_tractor_is_the_core_one() {
    let v = shipped("mazzetto2013-articulated.toml");
    let Vehicle::Articulated(a) = v else {
        unreachable!()
    };
    assert_eq!(a.spec().roll_joint, None);
    let o = static_overturn(&v.stance_straight(), FRAC_PI_2).unwrap();
    assert_eq!(o.part, RollPart::Whole);
    assert!((o.angle_rad - (0.45f64 / 0.35).atan()).abs() < TOL);
}

#[test]
fn a_free_joint_never_beats_the_rigid_tractor_and_stops_sit_between() {
    let (free, s) = tractor(0.4, 0.3, None);
    let (stopped, _) = tractor(0.4, 0.3, Some(8.0));
    let rigid = Vehicle::articulated(ArticulatedSpec {
        roll_joint: None,
        ..s
    })
    .unwrap();
    for i in 0..72 {
        let h = i as f64 * TAU / 72.0;
        let a = static_overturn(&free.stance_straight(), h)
            .unwrap()
            .angle_rad;
        let b = static_overturn(&stopped.stance_straight(), h)
            .unwrap()
            .angle_rad;
        let c = static_overturn(&rigid.stance_straight(), h)
            .unwrap()
            .angle_rad;
        assert!(
            a <= b + TOL && b <= c + TOL,
            "heading {}: free {a}, stopped {b}, rigid {c}",
            h.to_degrees()
        );
    }
}

#[test]
fn roll_joint_fields_in_a_vehicle_file() {
    let base = std::fs::read_to_string(
        crate::common::workspace().join("vehicles/mazzetto2013-articulated.toml"),
    )
    .unwrap();
    let text = base.replace(
        "[front]\n",
        "[roll_joint]\nheight_m = 0.3\nstop_deg = 8\n\n[front]\n",
    );
    let f = tipover::file::parse_vehicle(&text).unwrap();
    let Vehicle::Articulated(a) = f.vehicle else {
        unreachable!()
    };
    assert_eq!(
        a.spec().roll_joint,
        Some(PivotSpec {
            height_m: 0.3,
            stop_rad: Some(8f64.to_radians())
        })
    );
    let bad = text.replace("stop_deg = 8", "stop_deg = 0");
    let e = tipover::file::parse_vehicle(&bad).unwrap_err().to_string();
    assert!(e.contains("roll_joint.stop_deg"), "{e}");
}
