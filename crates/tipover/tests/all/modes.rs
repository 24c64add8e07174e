//! The tipping modes of an equilibrium on uneven ground against the tipping
//! axes written out from the geometry alone (MODEL section 10: "lines
//! through loaded contacts and through joints"), with the force-angle
//! margin about each (Papadopoulos and Rey) computed here:
//! - a rigid tractor on a wavy height field: the axes are the lines through
//!   two loaded contact ends with every other loaded end on one side, seen
//!   from above (the edges of the support polygon of the loaded points);
//! - the pivoting-axle tractor on a tilted plane, its axle free: the lines
//!   from a loaded rear end to the pivot (the body turning, the axle
//!   following on its wheels) and the rear axle's lines;
//! - the same tractor on tyre springs on the wavy field, where the mode
//!   search used to miss the front and rear modes (the axle's free wobble
//!   was taken as the tip): every pose has both, the rear one exactly over
//!   the rear axle and the lateral one near the line to the pivot.

use core::f64::consts::{FRAC_1_SQRT_2, TAU};

use glam::{DVec2, DVec3};
use tipover::ground::HeightField;
use tipover::measures::evaluator::Evaluator;
use tipover::mechanics::modes::Modes;
use tipover::mechanics::placement::settle;
use tipover::mechanics::{ContactSpec, Equilibrium, Model};
use tipover::scenarios::tilt::tilted_gravity;
use tipover::STANDARD_GRAVITY_M_S2 as G;

use crate::common::shipped;

/// The ground under a pose: the mean of the ground's normals under the
/// loaded ends, and the vehicle's longitudinal direction across it.
#[derive(Clone, Copy)]
struct Support {
    n: DVec3,
    long: DVec3,
}

impl Support {
    fn of(eq: &Equilibrium) -> Self {
        let mut sum = DVec3::ZERO;
        for (i, e) in (0..4).flat_map(|i| [(i, 0), (i, 1)]) {
            if eq.end_loads_n[i][e] > 0.0 {
                sum += eq.end_normals[i][e];
            }
        }
        let n = sum.normalize();
        let x = eq.body_rotation[0].x_axis;
        Self {
            n,
            long: (x - n * x.dot(n)).normalize(),
        }
    }
}

/// The force-angle margin about the line from `a` to `b`, turning the way
/// that lifts every point of `others` (none pressing down, seen along the
/// support's normal), and whether the axis is lateral (within 45 degrees
/// of the vehicle's longitudinal direction); `None` if the line is no
/// tipping axis (points on both sides) or the turn does not raise the
/// centre of gravity `cg`.
fn force_angle(
    a: DVec3,
    b: DVec3,
    others: &[DVec3],
    cg: DVec3,
    g: DVec3,
    support: Support,
) -> Option<(f64, bool)> {
    let Support { n, long } = support;
    let rises = |e: DVec3, x: DVec3| e.cross(x - a).dot(n);
    let lifts = |e: DVec3| {
        others.iter().all(|&x| rises(e, x) >= -1e-9) && others.iter().any(|&x| rises(e, x) > 1e-9)
    };
    let mut e = (b - a).normalize();
    if !lifts(e) {
        e = -e;
        if !lifts(e) {
            return None;
        }
    }
    let r = cg - a;
    let l = r - e * e.dot(r);
    let v = e.cross(l);
    if !(v.dot(n) > 1e-3 * v.length()) {
        return None;
    }
    let margin = (-g.dot(v.normalize())).atan2(-g.dot(l.normalize()));
    Some((margin, e.dot(long).abs() >= FRAC_1_SQRT_2))
}

/// The loaded contact ends of `eq`: (tyre, position).
fn loaded(model: &Model, eq: &Equilibrium) -> Vec<(usize, DVec3)> {
    let mut out = Vec::new();
    for i in 0..4 {
        for e in 0..2 {
            if eq.end_loads_n[i][e] > 0.0 {
                out.push((i, eq.end_m(model, i, e)));
            }
        }
    }
    out
}

/// The smallest lateral and longitudinal margins over `axes`.
fn smallest(axes: impl Iterator<Item = (f64, bool)>) -> (f64, f64) {
    axes.fold((f64::INFINITY, f64::INFINITY), |(r, p), (m, lateral)| {
        if lateral {
            (r.min(m), p)
        } else {
            (r, p.min(m))
        }
    })
}

/// The force-angle margins about the lines through two loaded ends of one
/// axle (`axle`), the axle's other ends and every end of `rest` lifting:
/// the vehicle tipping over that axle, its joint held.
fn over_axle(
    axle: &[DVec3],
    rest: &[DVec3],
    cg: DVec3,
    g: DVec3,
    support: Support,
) -> Vec<(f64, bool)> {
    let mut out = Vec::new();
    for i in 0..axle.len() {
        for j in i + 1..axle.len() {
            let mut others: Vec<DVec3> = (0..axle.len())
                .filter(|&o| o != i && o != j)
                .map(|o| axle[o])
                .collect();
            others.extend(rest);
            out.extend(force_angle(axle[i], axle[j], &others, cg, g, support));
        }
    }
    out
}

/// The loaded ends of the rear axle's tyres and of the front axle's.
fn by_axle(ends: &[(usize, DVec3)]) -> (Vec<DVec3>, Vec<DVec3>) {
    let rear = ends.iter().filter(|e| e.0 < 2).map(|e| e.1).collect();
    let front = ends.iter().filter(|e| e.0 >= 2).map(|e| e.1).collect();
    (rear, front)
}

/// A 15 % slope rising north with a wave on it, 0.25 m cells over 16 m.
fn wavy(amplitude_m: f64) -> Vec<f64> {
    let n = 65;
    (0..n * n)
        .map(|k| {
            let (x, y) = ((k % n) as f64 * 0.25 - 8.0, (k / n) as f64 * 0.25 - 8.0);
            0.15 * y + amplitude_m * (1.3 * x).sin() * (0.9 * y).cos()
        })
        .collect()
}

/// The vehicle turned to `yaw` about the origin, laid on the slope under
/// the waves and lowered onto `field` (as a placement on terrain does: its
/// lowest end just above the highest ground under an end, set down with its
/// brakes on, then its grips relaxed once down, and settled with its
/// wheels' own conditions).
fn lowered(model: &Model, field: &HeightField, yaw: f64) -> Option<Equilibrium> {
    let g = DVec3::new(0.0, 0.0, -G);
    settle(model, field, DVec2::new(yaw.cos(), yaw.sin()), g)
        .ok()
        .map(|(eq, _)| eq)
}

#[test]
fn a_rigid_tractor_on_uneven_ground_tips_about_its_loaded_ends() {
    let v = shipped("mazzetto2013-conventional.toml");
    let c = ContactSpec::defaults(&v);
    let model = Model::new(&v, v.straight(), &c).unwrap();
    let heights = wavy(0.04);
    let field = HeightField::new(DVec2::splat(-8.0), DVec2::splat(0.25), 65, 65, &heights).unwrap();
    let g = DVec3::new(0.0, 0.0, -G);
    let mut checked = 0;
    for k in 0..16 {
        let yaw = TAU * k as f64 / 16.0;
        let eq = lowered(&model, &field, yaw).expect("stands on the gentle waves");
        let m = Modes::new(&model, &eq, g).measures();
        let ends = loaded(&model, &eq);
        let support = Support::of(&eq);
        let axes = (0..ends.len()).flat_map(|i| (i + 1..ends.len()).map(move |j| (i, j)));
        let (roll, pitch) = smallest(axes.filter_map(|(i, j)| {
            let others: Vec<DVec3> = (0..ends.len())
                .filter(|&o| o != i && o != j)
                .map(|o| ends[o].1)
                .collect();
            force_angle(ends[i].1, ends[j].1, &others, eq.cg_m, g, support)
        }));
        assert!(
            (m.roll_margin_rad - roll).abs() < 1e-9,
            "heading {k}: roll {} against {roll}",
            m.roll_margin_rad
        );
        assert!(
            (m.pitch_margin_rad - pitch).abs() < 1e-9,
            "heading {k}: pitch {} against {pitch}",
            m.pitch_margin_rad
        );
        checked += 1;
    }
    assert_eq!(checked, 16);
}

#[test]
fn a_free_pivoting_axle_tips_about_the_lines_from_the_rear_contacts_to_the_pivot() {
    let v = shipped("examples/conventional-pivot.toml");
    let c = ContactSpec::defaults(&v);
    let ev = Evaluator::new(&v, v.straight(), &c).unwrap();
    let model = ev.model();
    let pivot = model.joint().unwrap().point_m;
    for k in 0..12 {
        let heading = TAU * (k as f64 + 0.5) / 12.0;
        let g = tilted_gravity(ev.stance().longitudinal, heading)(8f64.to_radians());
        let eq = ev.equilibrium(g).unwrap();
        assert_eq!(eq.at_stop, 0, "heading {k}: the axle is free at 8 degrees");
        let m = Modes::new(model, &eq, g).measures();
        let ends = loaded(model, &eq);
        let (rear, front) = by_axle(&ends);
        let p = eq.point_m(model, 0, pivot);
        let support = Support::of(&eq);
        let others = |skip: &[usize]| -> Vec<DVec3> {
            (0..rear.len())
                .filter(|o| !skip.contains(o))
                .map(|o| rear[o])
                .collect()
        };
        // The body turns about a rear end and the pivot: the other rear
        // ends lift (the axle follows on its wheels).
        let to_pivot = (0..rear.len())
            .filter_map(|i| force_angle(rear[i], p, &others(&[i]), eq.cg_m, g, support));
        // Over the rear axle (the front lifts) and over the front axle (the
        // rear lifts, the chassis turning with the axle about it).
        let over_rear = over_axle(&rear, &front, eq.cg_m, g, support);
        let over_front = over_axle(&front, &rear, eq.cg_m, g, support);
        let (roll, pitch) = smallest(to_pivot.chain(over_rear).chain(over_front));
        assert!(
            (m.roll_margin_rad - roll).abs() < 1e-6,
            "heading {k}: roll {} against {roll}",
            m.roll_margin_rad
        );
        assert!(
            (m.pitch_margin_rad - pitch).abs() < 1e-6,
            "heading {k}: pitch {} against {pitch}",
            m.pitch_margin_rad
        );
    }
}

#[test]
fn a_pivoting_axle_on_tyre_springs_has_its_modes_on_uneven_ground() {
    let v = shipped("examples/conventional-pivot.toml");
    let c = ContactSpec {
        stiffness_n_m: [Some(2e5); 4],
        ..ContactSpec::defaults(&v)
    };
    let model = Model::new(&v, v.straight(), &c).unwrap();
    let heights = wavy(0.05);
    let field = HeightField::new(DVec2::splat(-8.0), DVec2::splat(0.25), 65, 65, &heights).unwrap();
    let g = DVec3::new(0.0, 0.0, -G);
    for k in 0..24 {
        let yaw = TAU * k as f64 / 24.0;
        let eq = lowered(&model, &field, yaw).expect("stands on the gentle waves");
        let m = Modes::new(&model, &eq, g).measures();
        assert!(m.roll.is_some() && m.pitch.is_some(), "heading {k}: {m:?}");
        assert!(
            m.roll_margin_rad > 0.0 && m.pitch_margin_rad > 0.0,
            "heading {k}: {m:?}"
        );
        // The pitch: over the rear axle (the front lifts, the massless axle
        // wobbling as it may) or over the front axle (the rear lifts),
        // exactly.
        let ends = loaded(&model, &eq);
        let support = Support::of(&eq);
        let (rear, front) = by_axle(&ends);
        let others = |skip: &[usize]| -> Vec<DVec3> {
            (0..rear.len())
                .filter(|o| !skip.contains(o))
                .map(|o| rear[o])
                .collect()
        };
        let over_rear = over_axle(&rear, &front, eq.cg_m, g, support);
        let over_front = over_axle(&front, &rear, eq.cg_m, g, support);
        let (_, pitch) = smallest(over_rear.into_iter().chain(over_front));
        assert!(
            (m.pitch_margin_rad - pitch).abs() < 1e-9,
            "heading {k}: pitch {} against {pitch}",
            m.pitch_margin_rad
        );
        // The roll: about a line from a rear end to the pivot, as on a
        // plane, only nearly: that line holds where the axle can follow with
        // both front tyres down, and on the waves (the ground under them
        // off the support's plane) the mode keeps one front tyre and lifts
        // the other, which tilts the axis a little (here by up to 2.3e-3
        // rad, where the waves slope by up to 0.065).
        let p = eq.point_m(&model, 0, model.joint().unwrap().point_m);
        let (roll, _) = smallest(
            (0..rear.len())
                .filter_map(|i| force_angle(rear[i], p, &others(&[i]), eq.cg_m, g, support)),
        );
        assert!(
            (m.roll_margin_rad - roll).abs() < 5e-3,
            "heading {k}: roll {} against the line to the pivot {roll}",
            m.roll_margin_rad
        );
    }
}

/// An articulated tractor on an oscillating joint tips forward or back
/// over an axle, the other half lifting whole and turning with it, its
/// joint held (MODEL section 10: an axis is a line through contacts). The
/// mode search used to pass such a set over (the lifted half's own roll on
/// the joint is a second motion that moves mass) and gave a longitudinal
/// margin about some other line instead: 92 to 110 degrees on a 10 degree
/// plane where the axles give 36 to 56, and none at all at 40 % of the
/// sample path's points. On a tilted plane (the joint free) and on tyre
/// springs on the wavy field, the front or rear margin is the smallest
/// force-angle about the axles' lines, computed here from the loaded ends.
#[test]
fn an_oscillating_articulated_tractor_tips_over_its_axles() {
    let v = shipped("examples/articulated-oscillating.toml");
    let rigid = ContactSpec::defaults(&v);
    let ev = Evaluator::new(&v, v.straight(), &rigid).unwrap();
    let check = |model: &Model, eq: &Equilibrium, g: DVec3, tol: f64, what: &str| {
        let m = Modes::new(model, eq, g).measures();
        assert!(m.roll.is_some() && m.pitch.is_some(), "{what}: {m:?}");
        assert!(m.roll_margin_rad > 0.0, "{what}: {m:?}");
        let (rear, front) = by_axle(&loaded(model, eq));
        let support = Support::of(eq);
        let over_rear = over_axle(&rear, &front, eq.cg_m, g, support);
        let over_front = over_axle(&front, &rear, eq.cg_m, g, support);
        let (_, pitch) = smallest(over_rear.into_iter().chain(over_front));
        assert!(
            (m.pitch_margin_rad - pitch).abs() < tol,
            "{what}: pitch {} against the axles' {pitch}",
            m.pitch_margin_rad
        );
    };
    for k in 0..12 {
        let heading = TAU * (k as f64 + 0.5) / 12.0;
        let g = tilted_gravity(ev.stance().longitudinal, heading)(8f64.to_radians());
        let eq = ev.equilibrium(g).unwrap();
        assert_eq!(eq.at_stop, 0, "heading {k}: the joint is free on a plane");
        check(ev.model(), &eq, g, 1e-6, &format!("plane, heading {k}"));
    }
    let sprung = ContactSpec {
        stiffness_n_m: [Some(2e5); 4],
        ..ContactSpec::defaults(&v)
    };
    let model = Model::new(&v, v.straight(), &sprung).unwrap();
    let heights = wavy(0.05);
    let field = HeightField::new(DVec2::splat(-8.0), DVec2::splat(0.25), 65, 65, &heights).unwrap();
    let g = DVec3::new(0.0, 0.0, -G);
    for k in 0..24 {
        let yaw = TAU * k as f64 / 24.0;
        let eq = lowered(&model, &field, yaw).expect("stands on the gentle waves");
        check(&model, &eq, g, 1e-9, &format!("waves, heading {k}"));
    }
}
