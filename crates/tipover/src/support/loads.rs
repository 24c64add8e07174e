//! Wheel loads of one rigid body on rigid contacts on a plane, in closed
//! form (MODEL section 10): the rigid limit of equal stiff springs at the
//! contact centres.
//!
//! The normal loads balance the effective weight: their sum is its normal
//! part, and their resultant is at P, where the line of the effective
//! gravity through the centre of gravity meets the plane (the tangential
//! forces act in the plane and move neither). Four contacts over-determine
//! a rigid body; equal springs at the contact centres decide, the least
//! sum of load^2 that balances, and a tyre whose spring would pull lifts.
//! Where P is beyond what three centres can carry (between the triangle of
//! their centres and the edge of the support polygon) the loads must move
//! toward the tyres' outer ends: they move as little as balance needs.
//!
//! Two stages, no Newton iterations:
//! - the centres: the least squares over the tyres' centres with an active
//!   set (a tyre that would pull lifts; one that would push again bears);
//! - where three bearing centres no longer carry P (fewer than three left,
//!   or P beyond them), their ends: each tyre's end loads (a, b) cost
//!   (a + b)^2 + C (b - a)^2, its load squared and, with the large weight
//!   C, its moment about its centre, with an active set over the ends.
//!   With C = 1 this would be eight equal end springs, which share the
//!   weight's moment through each tyre's own width too (a few percent of
//!   the load transfer on a tractor, and a first lift a degree or two
//!   later); with C large the moments are the least that balance needs.

use glam::{DVec2, DVec3};

use crate::vehicle::stance::Stance;

/// The loads of a rigid body on a plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidLoads {
    /// Normal load on each tyre, N: rear left, rear right, front left, front right.
    pub normal_n: [f64; 4],
    /// Each tyre's two ends, N.
    pub end_n: [[f64; 2]; 4],
    /// Which tyres carry no load.
    pub lifted: [bool; 4],
}

/// Why no loads exist.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RigidLoadError {
    /// The effective gravity does not press the body onto the plane, or
    /// is not finite.
    #[error("the effective gravity must be finite and press the vehicle onto the ground")]
    Gravity,
    /// P is outside the support polygon (or on its edge): the body tips.
    #[error("the line of the effective gravity leaves the support polygon: the vehicle tips")]
    Tips,
}

/// The loads of the rigid `stance` (plane coordinates, z the plane's
/// normal) of mass `mass_kg` under the effective gravity `g` (m/s^2, same
/// frame).
pub fn rigid_loads(stance: &Stance, mass_kg: f64, g: DVec3) -> Result<RigidLoads, RigidLoadError> {
    if !(g.is_finite() && g.z < 0.0 && mass_kg > 0.0) {
        return Err(RigidLoadError::Gravity);
    }
    let w = -mass_kg * g.z;
    let c = stance.cg_m;
    let p = DVec2::new(c.x, c.y) + DVec2::new(g.x, g.y) * (c.z / -g.z);
    let mut pts = [DVec2::ZERO; 8];
    for (i, s) in stance.contacts.iter().enumerate() {
        pts[2 * i] = s.a;
        pts[2 * i + 1] = s.b;
    }
    // Centred on P for conditioning: the resultant is then at the origin.
    let q: [DVec2; 8] = core::array::from_fn(|k| pts[k] - p);
    let centres: [DVec2; 4] = core::array::from_fn(|i| 0.5 * (q[2 * i] + q[2 * i + 1]));
    let done = |n: [f64; 8]| {
        let end_n: [[f64; 2]; 4] = core::array::from_fn(|i| [w * n[2 * i], w * n[2 * i + 1]]);
        let normal_n = end_n.map(|e| e[0] + e[1]);
        RigidLoads {
            normal_n,
            end_n,
            lifted: normal_n.map(|x| !(x > 0.0)),
        }
    };
    // Equal springs at the centres, those that would pull let go.
    let mut bearing = [true; 4];
    for _ in 0..8 {
        let Some(n) = centre_springs(&centres, &bearing) else {
            break;
        };
        let worst = (0..4)
            .filter(|&i| bearing[i] && n[i] < 0.0)
            .min_by(|&a, &b| n[a].total_cmp(&n[b]));
        let back = (0..4)
            .filter(|&i| !bearing[i] && n[i] > 1e-12)
            .max_by(|&a, &b| n[a].total_cmp(&n[b]));
        match (worst, back) {
            (Some(i), _) => bearing[i] = false,
            (None, Some(i)) => bearing[i] = true,
            (None, None) => {
                return Ok(done(core::array::from_fn(|k| {
                    if bearing[k / 2] {
                        0.5 * n[k / 2]
                    } else {
                        0.0
                    }
                })))
            }
        }
    }
    // P is beyond what the bearing tyres' centres carry: their ends.
    let mut on: [bool; 8] = core::array::from_fn(|k| bearing[k / 2]);
    for _ in 0..24 {
        let Some((mu, n)) = solve(&q, &on) else {
            return Err(RigidLoadError::Tips);
        };
        // An end of the set that pulls lets go; one off it (of a bearing
        // tyre) whose hold would lower the cost (its multiplier's test)
        // takes hold.
        let mut worst: Option<(usize, f64)> = None;
        let mut back: Option<(usize, f64)> = None;
        for k in 0..8 {
            if on[k] {
                if n[k] < 0.0 && worst.is_none_or(|(_, x)| n[k] < x) {
                    worst = Some((k, n[k]));
                }
            } else if bearing[k / 2] {
                let other = k ^ 1;
                let pull = dot3(mu, q[k]) - (1.0 - MOMENT_WEIGHT) * n[other];
                if pull > 1e-12 && back.is_none_or(|(_, x)| pull > x) {
                    back = Some((k, pull));
                }
            }
        }
        match (worst, back) {
            (Some((k, _)), _) => on[k] = false,
            (None, Some((k, _))) => on[k] = true,
            (None, None) => return Ok(done(n)),
        }
    }
    Err(RigidLoadError::Tips)
}

/// Equal springs at the `bearing` tyres' centres `c` (from P): the least
/// sum of load^2 with sum 1 and first moments zero, loads mu0 + mu1 x +
/// mu2 y (for the others, the load their spring would take: the test of
/// whether it bears again); `None` when fewer than three bear or they are
/// on a line.
fn centre_springs(c: &[DVec2; 4], bearing: &[bool; 4]) -> Option<[f64; 4]> {
    let mut m = [[0.0; 3]; 3];
    let mut count = 0;
    for i in (0..4).filter(|&i| bearing[i]) {
        count += 1;
        let r = [1.0, c[i].x, c[i].y];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += r[a] * r[b];
            }
        }
    }
    if count < 3 {
        return None;
    }
    let det = glam::DMat3::from_cols_array_2d(&m).determinant();
    let scale = m[0][0] * m[1][1].max(m[2][2]) * m[1][1].min(m[2][2]).max(1e-300);
    if !(det.abs() > 1e-12 * scale) {
        return None;
    }
    let mu = solve3(m, [1.0, 0.0, 0.0])?;
    Some(core::array::from_fn(|i| dot3(mu, c[i])))
}

/// The weight C on a tyre's moment about its centre (see the module's
/// notes): loads within 1e-6 of equal springs at the centres, and the
/// weighted system conditioned within 1e6, its balance within 1e-10.
const MOMENT_WEIGHT: f64 = 1e6;

fn dot3(mu: [f64; 3], q: DVec2) -> f64 {
    mu[0] + mu[1] * q.x + mu[2] * q.y
}

/// Gaussian elimination with partial pivoting, 3 x 3; `None` if singular.
fn solve3(mut m: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for c in 0..3 {
        let p = (c..3).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))?;
        m.swap(c, p);
        b.swap(c, p);
        if m[c][c] == 0.0 {
            return None;
        }
        for r in c + 1..3 {
            let f = m[r][c] / m[c][c];
            let pivot = m[c];
            for (x, p) in m[r][c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| m[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / m[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The least cost of the ends `on` (at `q` from P) whose loads sum to 1
/// with first moments zero: the multipliers mu (an end's load gradient is
/// mu0 + mu1 x + mu2 y) and the ends' loads (per unit of the normal
/// weight). `None` when the ends left cannot carry a resultant at P.
///
/// With each tyre's cost n^T Q n, Q = [[1 + C, 1 - C], [1 - C, 1 + C]]
/// over its ends on the set, the loads are n = Q^-1 A^T mu, A's rows
/// (1, x, y) per end, and mu solves (A Q^-1 A^T) mu = (1, 0, 0).
fn solve(q: &[DVec2; 8], on: &[bool; 8]) -> Option<([f64; 3], [f64; 8])> {
    let c = MOMENT_WEIGHT;
    // Q^-1 per tyre over its ends on the set.
    let inv: [[[f64; 2]; 2]; 4] = core::array::from_fn(|i| match (on[2 * i], on[2 * i + 1]) {
        (true, true) => {
            let d = 4.0 * c;
            [
                [(1.0 + c) / d, (c - 1.0) / d],
                [(c - 1.0) / d, (1.0 + c) / d],
            ]
        }
        (true, false) => [[1.0 / (1.0 + c), 0.0], [0.0, 0.0]],
        (false, true) => [[0.0, 0.0], [0.0, 1.0 / (1.0 + c)]],
        (false, false) => [[0.0; 2]; 2],
    });
    let r = |k: usize| [1.0, q[k].x, q[k].y];
    // The ends left must span the plane (three not on a line): the
    // unweighted moments' determinant, on the scale of their spread.
    let mut plain = [[0.0; 3]; 3];
    for k in (0..8).filter(|&k| on[k]) {
        let rk = r(k);
        for x in 0..3 {
            for y in 0..3 {
                plain[x][y] += rk[x] * rk[y];
            }
        }
    }
    let det = glam::DMat3::from_cols(
        DVec3::from_array(plain[0]),
        DVec3::from_array(plain[1]),
        DVec3::from_array(plain[2]),
    )
    .determinant();
    let scale =
        plain[0][0] * plain[1][1].max(plain[2][2]) * plain[1][1].min(plain[2][2]).max(1e-300);
    if !(det.abs() > 1e-12 * scale) {
        return None;
    }
    // The weighted system: its condition is about C where fewer than three
    // tyres bear on both ends, well within double precision.
    let mut m = [[0.0; 3]; 3];
    for (i, b) in inv.iter().enumerate() {
        for (e, be) in b.iter().enumerate() {
            for (f, bef) in be.iter().enumerate() {
                let (re, rf) = (r(2 * i + e), r(2 * i + f));
                for x in 0..3 {
                    for y in 0..3 {
                        m[x][y] += bef * re[x] * rf[y];
                    }
                }
            }
        }
    }
    let mu = solve3(m, [1.0, 0.0, 0.0])?;
    let mut n = [0.0; 8];
    for (i, b) in inv.iter().enumerate() {
        for e in 0..2 {
            n[2 * i + e] = (0..2).map(|f| b[e][f] * dot3(mu, q[2 * i + f])).sum();
        }
    }
    Some((mu, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::support_polygon::Segment;

    fn stance() -> Stance {
        let seg = |x: f64, y: f64, w: f64| Segment {
            a: DVec2::new(x, y + w / 2.0),
            b: DVec2::new(x, y - w / 2.0),
        };
        Stance {
            contacts: [
                seg(0.0, 0.4, 0.2),
                seg(0.0, -0.4, 0.2),
                seg(1.2, 0.3, 0.26),
                seg(1.2, -0.3, 0.26),
            ],
            cg_m: DVec3::new(0.8, 0.0, 0.6),
            longitudinal: DVec2::X,
        }
    }

    /// Level: equal springs at the centres put a third of the weight on
    /// the rear axle and two thirds on the front (the centre of gravity at
    /// two thirds of the wheelbase), split evenly.
    #[test]
    fn level_loads_are_those_of_springs_at_the_centres() {
        let g = DVec3::new(0.0, 0.0, -9.80665);
        let l = rigid_loads(&stance(), 950.0, g).unwrap();
        let w = 950.0 * 9.80665;
        for (i, want) in [w / 6.0, w / 6.0, w / 3.0, w / 3.0].iter().enumerate() {
            assert!(
                (l.normal_n[i] - want).abs() < 1e-9 * w,
                "{i}: {}",
                l.normal_n[i]
            );
        }
    }

    /// A side slope: the loads balance the weight's moment (sum and first
    /// moments), and as P nears the edge the uphill tyres lift and the
    /// downhill ones' outer ends carry everything; past it the body tips.
    #[test]
    fn a_side_slope_shifts_the_load_downhill_until_the_edge() {
        let s = stance();
        let w = 950.0 * 9.80665;
        for deg in [10.0f64, 20.0, 30.0, 36.0] {
            let a = deg.to_radians();
            let g = DVec3::new(0.0, -9.80665 * a.sin(), -9.80665 * a.cos());
            let l = rigid_loads(&s, 950.0, g).unwrap();
            let wn = -950.0 * g.z;
            let sum: f64 = l.normal_n.iter().sum();
            assert!((sum - wn).abs() < 1e-9 * w);
            // Resultant at P.
            let p = DVec2::new(0.8, 0.0) + DVec2::new(g.x, g.y) * (0.6 / -g.z);
            let mut m = DVec2::ZERO;
            for (i, c) in s.contacts.iter().enumerate() {
                m += c.a * l.end_n[i][0] + c.b * l.end_n[i][1];
            }
            assert!((m / wn - p).length() < 1e-9, "{deg}");
            assert!(l.normal_n[1] > l.normal_n[0] && l.normal_n[3] > l.normal_n[2]);
        }
        // The lateral edge at x = 0.8 is at y = -0.4533: tan = 0.4533 / 0.6.
        let edge: f64 = (0.5 - 0.07 * 0.8 / 1.2) / 0.6;
        let over = (edge.atan() + 1e-6).tan();
        let g = DVec3::new(0.0, -over, -1.0).normalize() * 9.80665;
        assert_eq!(rigid_loads(&s, 950.0, g), Err(RigidLoadError::Tips));
        let under = (edge.atan() - 1e-3).tan();
        let g = DVec3::new(0.0, -under, -1.0).normalize() * 9.80665;
        let l = rigid_loads(&s, 950.0, g).unwrap();
        assert!(l.lifted[0] && l.lifted[2] && !l.lifted[1] && !l.lifted[3]);
    }
}
