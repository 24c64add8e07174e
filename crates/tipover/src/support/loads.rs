//! Wheel loads of one rigid body on rigid contacts on a plane, in closed
//! form (MODEL section 10): the rigid limit of equal stiff springs.
//!
//! The normal loads balance the effective weight: their sum is its normal
//! part, and their resultant is at P, where the line of the effective
//! gravity through the centre of gravity meets the plane (the tangential
//! forces act in the plane and move neither). Four contacts over-determine
//! a rigid body; equal springs decide, the least sum of load^2 that
//! balances. Each contact segment is taken as two equal springs at its
//! ends: while both ends of every tyre bear this is exactly equal springs
//! at the contact centres; as P moves out, the ends that would pull let
//! go (an active set, at most eight passes), and the outer ends carry the
//! load up to the edge of the support polygon. No Newton iterations.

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
    let mut on = [true; 8];
    let mut n = [0.0; 8];
    for _ in 0..16 {
        let Some(mu) = solve(&q, &on) else {
            return Err(RigidLoadError::Tips);
        };
        // The loads of the set, and the pull the others would have.
        let mut worst: Option<(usize, f64)> = None;
        let mut back: Option<(usize, f64)> = None;
        for k in 0..8 {
            let v = w * (mu[0] + mu[1] * q[k].x + mu[2] * q[k].y);
            if on[k] {
                n[k] = v;
                if v < 0.0 && worst.is_none_or(|(_, x)| v < x) {
                    worst = Some((k, v));
                }
            } else {
                n[k] = 0.0;
                if v > 1e-12 * w && back.is_none_or(|(_, x)| v > x) {
                    back = Some((k, v));
                }
            }
        }
        match (worst, back) {
            (Some((k, _)), _) => on[k] = false,
            (None, Some((k, _))) => on[k] = true,
            (None, None) => {
                let end_n: [[f64; 2]; 4] = core::array::from_fn(|i| [n[2 * i], n[2 * i + 1]]);
                let normal_n = end_n.map(|e| e[0] + e[1]);
                return Ok(RigidLoads {
                    normal_n,
                    end_n,
                    lifted: normal_n.map(|x| !(x > 0.0)),
                });
            }
        }
    }
    Err(RigidLoadError::Tips)
}

/// The multipliers of the least sum of squares of loads (over the ends
/// `on`, at `q` from P) with sum 1 and first moments zero: the loads are
/// mu0 + mu1 x + mu2 y. `None` when the ends left cannot carry a resultant
/// at P (fewer than three not on a line, or P outside them).
fn solve(q: &[DVec2; 8], on: &[bool; 8]) -> Option<[f64; 3]> {
    let mut m = [[0.0; 3]; 3];
    let mut count = 0;
    for (k, v) in q.iter().enumerate() {
        if !on[k] {
            continue;
        }
        count += 1;
        let r = [1.0, v.x, v.y];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += r[a] * r[b];
            }
        }
    }
    if count < 3 {
        return None;
    }
    // (A A^T) mu = (1, 0, 0).
    let mm = glam::DMat3::from_cols(
        DVec3::from_array(m[0]),
        DVec3::from_array(m[1]),
        DVec3::from_array(m[2]),
    );
    let det = mm.determinant();
    let scale = m[0][0] * m[1][1].max(m[2][2]) * m[1][1].min(m[2][2]).max(1e-300);
    if !(det.abs() > 1e-12 * scale) {
        return None;
    }
    let mu = mm.inverse() * DVec3::X;
    Some([mu.x, mu.y, mu.z])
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
            assert!((l.normal_n[i] - want).abs() < 1e-9 * w, "{i}: {}", l.normal_n[i]);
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
