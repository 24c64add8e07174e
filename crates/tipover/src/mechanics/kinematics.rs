//! The contact constraints linearised about a configuration: rows of the
//! velocity conditions, their null spaces (the mechanisms the vehicle can
//! move in) and the test for a joint held by friction alone.

use glam::DVec3;

use super::equilibrium::{body_rotation, world, Config};
use super::linalg::{add_outer, null_space, Mat7, Vec7, N};
use super::model::{Model, Wheels};

/// Relative size below which a Gram matrix's eigenvalue is taken as zero.
pub(crate) const NULL_TOL: f64 = 1e-10;

/// The row of `dir . v(p)` for a point `p` (world) of body `body`, in the
/// scaled coordinates of the solver (rotations times the length `l`).
pub(crate) fn row(model: &Model, c: &Config, body: usize, p: DVec3, dir: DVec3) -> Vec7 {
    let l = model.length_m;
    let m = (p - c.position_m).cross(dir) / l;
    let mut r = [dir.x, dir.y, dir.z, m.x, m.y, m.z, 0.0];
    if body == 1 {
        if let Some(j) = &model.joint {
            let jw = c.rotation * j.point_m + c.position_m;
            let aw = c.rotation * j.axis;
            r[6] = aw.cross(p - jw).dot(dir) / l;
        }
    }
    r
}

/// Gram matrix of the rows that hold tyre `i`'s point `p` on flat ground
/// (normal `n`): the normal condition and the tangential condition of its
/// wheels. A differential adds its rolling condition separately.
pub(crate) fn add_contact(g: &mut Mat7, model: &Model, c: &Config, i: usize, p: DVec3, n: DVec3) {
    let t = &model.tyres[i];
    add_outer(g, &row(model, c, t.body, p, n), 1.0);
    let rot = body_rotation(model, c, t.body);
    let lat = rot * t.lateral;
    let lat = (lat - n * lat.dot(n)).normalize();
    match t.wheels {
        Wheels::Braked => {
            let fwd = n.cross(lat);
            add_outer(g, &row(model, c, t.body, p, lat), 1.0);
            add_outer(g, &row(model, c, t.body, p, fwd), 1.0);
        }
        Wheels::Rolling | Wheels::Differential => {
            add_outer(g, &row(model, c, t.body, p, lat), 1.0);
        }
    }
}

/// A differential's condition: the rolling of its two wheels (at `pl`,
/// `pr`) sums to zero.
pub(crate) fn add_differential(
    g: &mut Mat7,
    model: &Model,
    c: &Config,
    axle: usize,
    pts: [DVec3; 2],
    n: DVec3,
) {
    let mut r = [0.0; N];
    for (k, p) in pts.into_iter().enumerate() {
        let t = &model.tyres[2 * axle + k];
        let fwd = n
            .cross(body_rotation(model, c, t.body) * t.lateral)
            .normalize();
        let rk = row(model, c, t.body, p, fwd);
        for (x, y) in r.iter_mut().zip(rk) {
            *x += y;
        }
    }
    add_outer(g, &r, 1.0);
}

/// True when the vehicle's joint can act only through friction: in the
/// reference configuration on level ground, with any one tyre lifted, the
/// other three tyres' normal conditions and the braked ones' grip (at their
/// contact centres) leave no motion that turns the joint. A pivoting axle on braked
/// wheels, or a roll joint between two braked axles, is held so: friction
/// decides the answer and there is no friction-free one.
pub fn joint_held_by_friction(model: &Model) -> bool {
    let Some(_) = model.joint else {
        return false;
    };
    let c = Config::REFERENCE;
    let n = DVec3::Z;
    let dof = model.dof();
    for released in 0..4 {
        let mut g: Mat7 = [[0.0; N]; N];
        for i in 0..4 {
            if i == released {
                continue;
            }
            let t = &model.tyres[i];
            let p = world(model, &c, t.body, t.centre_m());
            // Only a braked wheel's grip counts as friction holding the
            // joint; a rolling or differential wheel lets it move (a steered
            // wheel's sideways grip gives way as the tyre deflects).
            if t.wheels == Wheels::Braked {
                add_contact(&mut g, model, &c, i, p, n);
            } else {
                add_outer(&mut g, &row(model, &c, t.body, p, n), 1.0);
            }
        }
        let (basis, count) = null_space(&g, dof, NULL_TOL);
        if basis[..count].iter().any(|v| v[6].abs() > 1e-6) {
            return false;
        }
    }
    true
}
