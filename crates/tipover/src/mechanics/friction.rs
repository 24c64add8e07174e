//! Joints held by friction (MODEL section 10): a free joint whose wheels
//! are braked on both sides of it is held by their grip alone, and where
//! it carries a moment there is no friction-free answer.

use glam::DVec3;

use super::config::{Config, Frames};
use super::energy::evaluate;
use super::linalg::{split, Rows, Vec7};
use super::model::{Model, Rigidity, Wheels};

use super::solver::Equilibrium;
use crate::ground::Ground;

/// True when the vehicle's joint can act only through friction: in the
/// reference configuration on level ground, with any one tyre lifted, the
/// other three tyres' normal conditions and the braked ones' grip leave no
/// motion that turns the joint. A pivoting axle on braked wheels, or a roll
/// joint between two braked axles, is held so. (A rolling wheel's sideways
/// grip is not counted: it lets a joint swing as its tyre gives a little,
/// where a braked wheel's does not.)
pub fn joint_held_by_friction(model: &Model) -> bool {
    if model.joint.is_none() {
        return false;
    }
    let f = Frames::new(model, &Config::REFERENCE);
    for released in 0..4 {
        let mut rows = Rows::EMPTY;
        for (i, t) in model.tyres.iter().enumerate() {
            if i == released {
                continue;
            }
            let p = f.point(t.body, t.centre_m());
            rows.push(p.along(DVec3::Z));
            if t.wheels == Wheels::Braked {
                rows.push(p.along(t.lateral));
                rows.push(p.along(t.forward));
            }
        }
        let s = split(rows.as_slice(), model.dof());
        if s.null[..s.nullity].iter().any(|v: &Vec7| v[6].abs() > 1e-6) {
            return false;
        }
    }
    true
}

/// The moment about the joint's axis that the weight and the tyres'
/// springs exert on the front body at `eq` (the generalised force of the
/// joint's angle), N m; `None` without a joint. Where a joint held by
/// friction carries one, only the braked wheels' grip holds it.
pub fn joint_moment_nm<G: Ground + ?Sized>(
    model: &Model,
    ground: &G,
    rigidity: Rigidity,
    eq: &Equilibrium,
    g: DVec3,
) -> Option<f64> {
    model.joint?;
    let e = evaluate(model, ground, rigidity, &eq.state.config, g).ok()?;
    Some(-e.grad[6])
}

/// The friction coefficient the tyres must supply at an equilibrium, under
/// their tangential conditions ([`demand`] with the equilibrium's loads,
/// the support's normal and the rear body's heading).
pub fn friction_demand(model: &Model, eq: &Equilibrium, g: DVec3) -> f64 {
    let mut nsum = DVec3::ZERO;
    for i in 0..4 {
        nsum += (eq.end_normals[i][0] + eq.end_normals[i][1]) * eq.loads_n[i].max(0.0);
    }
    let n = nsum.try_normalize().unwrap_or(DVec3::Z);
    let wheels = [model.tyres[0].wheels, model.tyres[2].wheels];
    demand(
        &eq.loads_n,
        wheels,
        n,
        eq.body_rotation[0].x_axis,
        g * model.mass_kg,
    )
}

/// The friction coefficient that loads `loads_n` (rear left, rear right,
/// front left, front right) must supply on a support of normal `n` under
/// the weight `w` (N, a vector), the rear body heading `x`, with the rear
/// and front axles' `wheels`: the tangential part of the weight split along
/// and across the heading; the lateral part shared by every loaded tyre in
/// proportion to its load, the longitudinal part by the tyres that can
/// carry it (braked ones, and a differential's two wheels equally, so
/// twice the lighter one's load). It is the demand of that one
/// distribution, so it is at least the least demand: a sliding angle from
/// it errs on the safe side.
pub fn demand(loads_n: &[f64; 4], wheels: [Wheels; 2], n: DVec3, x: DVec3, w: DVec3) -> f64 {
    let tangential = w - n * w.dot(n);
    let x = (x - n * x.dot(n)).normalize();
    let y = n.cross(x);
    let (tx, ty) = (tangential.dot(x).abs(), tangential.dot(y).abs());
    let total: f64 = loads_n.iter().map(|l| l.max(0.0)).sum();
    let mut long = 0.0;
    for axle in 0..2 {
        let (l, r) = (loads_n[2 * axle].max(0.0), loads_n[2 * axle + 1].max(0.0));
        long += match wheels[axle] {
            Wheels::Braked => l + r,
            Wheels::Differential => 2.0 * l.min(r),
            Wheels::Rolling => 0.0,
        };
    }
    let mu_y = if total > 0.0 {
        ty / total
    } else {
        f64::INFINITY
    };
    let mu_x = if tx <= 1e-12 * w.length() {
        0.0
    } else if long > 0.0 {
        tx / long
    } else {
        f64::INFINITY
    };
    libm::sqrt(mu_x * mu_x + mu_y * mu_y)
}
