//! The contact constraints linearised about a configuration: rows of the
//! velocity conditions, their null spaces (the mechanisms the vehicle can
//! move in) and the test for a joint held by friction alone.

use glam::DVec3;

use super::equilibrium::{body_rotation, world, Config};
use super::linalg::{null_basis, Rows, Vec7, N};
use super::model::{Model, Wheels};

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

/// The tangential rows of tyre `i` gripping at `p` on ground of normal
/// `n`: sideways, and for a braked wheel along its rolling direction too.
/// A differential adds its rolling condition separately
/// ([`differential_row`]).
pub(crate) fn grip_rows(
    model: &Model,
    c: &Config,
    i: usize,
    p: DVec3,
    n: DVec3,
) -> ([Vec7; 2], usize) {
    let t = &model.tyres[i];
    let rot = body_rotation(model, c, t.body);
    let lat = rot * t.lateral;
    let lat = (lat - n * lat.dot(n)).normalize();
    let side = row(model, c, t.body, p, lat);
    match t.wheels {
        Wheels::Braked => ([side, row(model, c, t.body, p, n.cross(lat))], 2),
        Wheels::Rolling | Wheels::Differential => ([side, [0.0; N]], 1),
    }
}

/// A differential's condition: the rolling of its two wheels (at `pts`)
/// sums to zero.
pub(crate) fn differential_row(
    model: &Model,
    c: &Config,
    axle: usize,
    pts: [DVec3; 2],
    n: DVec3,
) -> Vec7 {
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
    r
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
        let mut rows = Rows::EMPTY;
        for i in 0..4 {
            if i == released {
                continue;
            }
            let t = &model.tyres[i];
            let p = world(model, &c, t.body, t.centre_m());
            // Only a braked wheel's grip counts as friction holding the
            // joint; a rolling or differential wheel lets it move (a steered
            // wheel's sideways grip gives way as the tyre deflects).
            rows.push(row(model, &c, t.body, p, n));
            if t.wheels == Wheels::Braked {
                let (grip, k) = grip_rows(model, &c, i, p, n);
                for r in &grip[..k] {
                    rows.push(*r);
                }
            }
        }
        let (basis, count) = null_basis(rows.as_slice(), dof);
        if basis[..count].iter().any(|v| v[6].abs() > 1e-6) {
            return false;
        }
    }
    true
}
