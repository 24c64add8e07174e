//! The tilt of a single rigid body on rigid contacts on a plane, in closed
//! form (MODEL sections 5, 6 and 10): what [`super::tilt::tilt_on`] reports
//! for it, in place of the continuation.
//!
//! - Loads: equal springs at the contact centres
//!   ([`crate::support::loads::rigid_loads`]); a wheel lifts where its load
//!   reaches zero (a grid of a quarter degree, then bisection).
//! - Tip: where the line of gravity through the centre of gravity reaches
//!   the support polygon's edge ([`crate::support::overturn::static_overturn`]).
//! - Sliding: the tangential forces that hold the body in the plane are
//!   shared as the core shares them, the least sum of force^2 / load over
//!   the loaded tyres' conditions (sideways at each; along the wheel at a
//!   braked one; equal at an open differential's two wheels); it slides
//!   where a tyre's force reaches mu times its load. With every wheel
//!   braked each tyre's demand is tan(alpha), and it slides at atan(mu).
//! - Rolling away: the tangential conditions of the loaded wheels (each
//!   tyre's grip across its wheel; braked wheels along it; an open
//!   differential's two wheels turning opposite while both bear) leave the
//!   body a motion in the plane, and gravity does work along it. A lift can
//!   free one (a wheel of each differential axle off the ground). Gravity's
//!   direction in the plane does not change as the tilt rises, so a motion
//!   broadside to it stays neutral.

use glam::{DVec2, DVec3};

use super::tilt::{TiltResult, TiltStep};
use crate::mechanics::continuation::{Event, EventKind, Overturn, MAX_TILT_RAD};
use crate::mechanics::{Model, State, Wheels};
use crate::support::loads::{rigid_loads, RigidLoads};
use crate::support::overturn::static_overturn;
use crate::support::stability::{evaluate, RollPart};
use crate::vehicle::stance::Stance;

/// Steps reported to the caller, rad.
const STEP_RAD: f64 = 0.5 * core::f64::consts::PI / 180.0;
/// The grid on which a lift is looked for, rad.
const LIFT_GRID_RAD: f64 = 0.25 * core::f64::consts::PI / 180.0;
/// Gravity's work along a free motion below this fraction of its size
/// (per unit of the motion) is neutral: a motion broadside to it.
const NEUTRAL: f64 = 1e-9;

/// The tilt of the rigid `model` (its straight `stance`) along `path` at
/// `heading_rad`, with `friction` for the sliding event; `on_step` sees
/// the loads every half degree up to the end.
pub(crate) fn rigid_tilt(
    model: &Model,
    stance: &Stance,
    path: &impl Fn(f64) -> DVec3,
    heading_rad: f64,
    friction: Option<f64>,
    mut on_step: impl FnMut(TiltStep),
) -> TiltResult {
    let mass = model.mass_kg();
    let exact = static_overturn(stance, heading_rad).ok();
    let tip = exact.map_or(MAX_TILT_RAD, |e| e.angle_rad);
    let loads_at = |a: f64| rigid_loads(stance, mass, path(a)).ok();
    // The lifts, in order, before the tip.
    let mut lifts = [(f64::INFINITY, 0usize); 4];
    let mut n_lifts = 0;
    for i in 0..4 {
        if let Some(a) = lift_angle(&loads_at, i, tip) {
            lifts[n_lifts] = (a, i);
            n_lifts += 1;
        }
    }
    let lifts = &mut lifts[..n_lifts];
    lifts.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    let mut out = Overturn::EMPTY;
    let mut loaded = [true; 4];
    let event = |kind, angle_rad, loaded: [bool; 4]| Event {
        kind,
        angle_rad,
        loaded,
        joint_rad: 0.0,
        part: RollPart::Whole,
        cause: (kind == EventKind::Tip).then_some(crate::mechanics::TipCause::Edge),
        margin_rad: evaluate(stance, path(angle_rad))
            .map_or(0.0, |s| s.roll_margin_rad().min(s.pitch_margin_rad())),
        state: State::REFERENCE,
    };
    let slide = friction.and_then(|mu| {
        let demand = |a: f64| {
            loads_at(a).map_or(f64::INFINITY, |l| {
                friction_demand(model, stance, &l.normal_n, path(a))
            })
        };
        first_where(|a| demand(a) >= mu, tip)
    });
    let mut end = tip;
    let mut rolled = rolls_away(model, stance, &loaded, path(tip.min(0.1))).then_some(0.0);
    let mut slide_pending = slide;
    for &(a, i) in lifts.iter() {
        if rolled.is_some() {
            break;
        }
        if let Some(s) = slide_pending.filter(|&s| s <= a) {
            out.push(event(EventKind::Slide, s, loaded));
            slide_pending = None;
        }
        out.push(event(EventKind::Lift(i), a, loaded));
        loaded[i] = false;
        if rolls_away(model, stance, &loaded, path(a)) {
            rolled = Some(a);
        }
    }
    if let Some(s) = slide_pending.filter(|&s| rolled.is_none_or(|r| s <= r)) {
        out.push(event(EventKind::Slide, s, loaded));
    }
    match rolled {
        Some(a) => {
            out.push(event(EventKind::RollsAway, a, loaded));
            end = a;
        }
        None if exact.is_some() => out.push(event(EventKind::Tip, tip, loaded)),
        None => {}
    }
    // The steps, up to the end.
    let mut a = 0.0;
    while a < end {
        if let Some(l) = loads_at(a) {
            on_step(TiltStep {
                tilt_rad: a,
                loads_n: l.normal_n,
                joint_rad: 0.0,
                lifted: l.lifted,
            });
        }
        a += STEP_RAD;
    }
    TiltResult {
        overturn: out,
        tip_side: exact.filter(|_| rolled.is_none()).map(|e| e.edge),
        tip_part: RollPart::Whole,
    }
}

/// The first tilt below `tip` at which tyre `i`'s load is zero.
fn lift_angle(loads_at: &impl Fn(f64) -> Option<RigidLoads>, i: usize, tip: f64) -> Option<f64> {
    first_where(|a| loads_at(a).is_none_or(|l| l.lifted[i]), tip)
}

/// The first tilt below `tip` where `reached` turns true: a grid of a
/// quarter degree, then bisection.
fn first_where(reached: impl Fn(f64) -> bool, tip: f64) -> Option<f64> {
    let mut lo = 0.0;
    while lo + LIFT_GRID_RAD < tip && !reached(lo + LIFT_GRID_RAD) {
        lo += LIFT_GRID_RAD;
    }
    let mut hi = (lo + LIFT_GRID_RAD).min(tip);
    if hi >= tip || !reached(hi) {
        return None;
    }
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if reached(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// The largest ratio of tangential force to load over the loaded tyres,
/// the forces shared as the least sum of force^2 / load that holds the
/// in-plane part of the weight (forces and the moment about the vertical)
/// under the loaded wheels' conditions; infinite where they cannot.
/// A tangential unknown of [`friction_demand`]: its column (force x, y and
/// moment about the vertical), its cost weight, the tyres and directions it
/// acts at, and how many of them.
type Column = ([f64; 3], f64, [(usize, DVec2); 2], usize);

fn friction_demand(model: &Model, stance: &Stance, loads: &[f64; 4], g: DVec3) -> f64 {
    let m = model.mass_kg();
    let c = stance.cg_m.truncate();
    // The reactions must carry -m g_t at the centre of gravity.
    let need = [-m * g.x, -m * g.y, -m * (c.x * g.y - c.y * g.x)];
    // Unknowns: a force along `dir` at tyre `at` (or two, equal, at an
    // open differential's wheels), with its cost weight.
    // At most a sideways and an along column per tyre and a pair per axle.
    let mut cols = [([0.0; 3], 0.0, [(0, DVec2::ZERO); 2], 0); 10];
    let mut n_cols = 0;
    let mut push = |c: Column| {
        cols[n_cols] = c;
        n_cols += 1;
    };
    let col = |p: DVec2, d: DVec2| [d.x, d.y, p.x * d.y - p.y * d.x];
    for (i, t) in model.tyres.iter().enumerate() {
        if !(loads[i] > 0.0) {
            continue;
        }
        let p = t.centre_m().truncate();
        let lat = t.lateral.truncate().normalize();
        push((col(p, lat), 1.0 / loads[i], [(i, lat), (i, DVec2::ZERO)], 1));
        if t.wheels == Wheels::Braked {
            let fwd = t.forward.truncate().normalize();
            push((col(p, fwd), 1.0 / loads[i], [(i, fwd), (i, DVec2::ZERO)], 1));
        }
    }
    for axle in 0..2 {
        let (l, r) = (2 * axle, 2 * axle + 1);
        let (a, b) = (&model.tyres[l], &model.tyres[r]);
        if a.wheels == Wheels::Differential && loads[l] > 0.0 && loads[r] > 0.0 {
            let (fa, fb) = (
                a.forward.truncate().normalize(),
                b.forward.truncate().normalize(),
            );
            let (ca, cb) = (
                col(a.centre_m().truncate(), fa),
                col(b.centre_m().truncate(), fb),
            );
            push((
                [ca[0] + cb[0], ca[1] + cb[1], ca[2] + cb[2]],
                1.0 / loads[l] + 1.0 / loads[r],
                [(l, fa), (r, fb)],
                2,
            ));
        }
    }
    // u = W^-1 A^T (A W^-1 A^T)^-1 need, W the weights.
    let cols = &cols[..n_cols];
    let mut mm = [[0.0; 3]; 3];
    for (a, w, _, _) in cols {
        for x in 0..3 {
            for y in 0..3 {
                mm[x][y] += a[x] * a[y] / w;
            }
        }
    }
    let mat = glam::DMat3::from_cols_array_2d(&mm);
    if !(mat.determinant().abs()
        > 1e-12 * {
            let s = mat.x_axis.x.abs().max(1e-300);
            s * s * s
        })
    {
        return f64::INFINITY;
    }
    let mu = mat.inverse() * DVec3::from_array(need);
    let mut force = [DVec2::ZERO; 4];
    for (a, w, at, n) in cols {
        let u = (a[0] * mu.x + a[1] * mu.y + a[2] * mu.z) / w;
        for &(i, d) in &at[..*n] {
            force[i] += d * u;
        }
    }
    (0..4)
        .filter(|&i| loads[i] > 0.0)
        .map(|i| force[i].length() / loads[i])
        .fold(0.0, f64::max)
}

/// True when the loaded wheels' conditions leave the body a motion in the
/// plane along which gravity `g` does work.
fn rolls_away(model: &Model, stance: &Stance, loaded: &[bool; 4], g: DVec3) -> bool {
    let l = model.length_m();
    // Rows on (vx, vy, w l): a point p moves at (vx - w y, vy + w x).
    let row = |p: DVec2, d: DVec2| [d.x, d.y, (d.y * p.x - d.x * p.y) / l];
    // At most a sideways and an along row per tyre and a pair per axle.
    let mut rows = [[0.0; 3]; 10];
    let mut n_rows = 0;
    let mut push = |r: [f64; 3]| {
        rows[n_rows] = r;
        n_rows += 1;
    };
    for (i, t) in model.tyres.iter().enumerate() {
        if !loaded[i] {
            continue;
        }
        let p = t.centre_m().truncate();
        push(row(p, t.lateral.truncate().normalize()));
        if t.wheels == Wheels::Braked {
            push(row(p, t.forward.truncate().normalize()));
        }
    }
    for axle in 0..2 {
        let (a, b) = (&model.tyres[2 * axle], &model.tyres[2 * axle + 1]);
        if a.wheels == Wheels::Differential && loaded[2 * axle] && loaded[2 * axle + 1] {
            let ra = row(a.centre_m().truncate(), a.forward.truncate().normalize());
            let rb = row(b.centre_m().truncate(), b.forward.truncate().normalize());
            push([ra[0] + rb[0], ra[1] + rb[1], ra[2] + rb[2]]);
        }
    }
    // The motions no row resists: the null space of the rows' Gram matrix.
    let mut gram = [[0.0; 7]; 7];
    for r in &rows[..n_rows] {
        for a in 0..3 {
            for b in 0..3 {
                gram[a][b] += r[a] * r[b];
            }
        }
    }
    let (vals, vecs) = crate::mechanics::linalg::eigen_sym(&gram, 3);
    let top = vals[..3]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1.0);
    let c = stance.cg_m.truncate();
    let gt = g.truncate();
    (0..3).any(|k| {
        if vals[k].abs() > 1e-9 * top {
            return false;
        }
        let v = vecs[k];
        let w = v[2] / l;
        let at_cg = DVec2::new(v[0] - w * c.y, v[1] + w * c.x);
        gt.dot(at_cg).abs() > NEUTRAL * g.length() * (libm::hypot(v[0], v[1]) + v[2].abs())
    })
}
