//! Wheel loads and the first lift of vehicles with a joint, against
//! small-displacement linear statics written here, apart from the library.
//!
//! The model here has two rigid bodies: the rear one, with six degrees of
//! freedom, and the front one, which turns relative to it about the joint's
//! axis. There is one degree of freedom more for that turn. Each tyre is a
//! point at its contact centre with a normal spring. Where its wheels hold
//! it, it also has tangential springs of the same stiffness:
//! - braked: both directions;
//! - rolling: sideways;
//! - differential: sideways, and the sum of the axle's two fore-aft
//!   displacements.
//!
//! Until a wheel lifts, the loads are linear in the gravity. The first lift
//! is where one of them first reaches zero. A joint passes sideways forces,
//! and the tyres' sideways forces act below its axis, so the loads depend on
//! how that force is shared. Equal springs decide the share, as the core's
//! equal stiffnesses do.

use glam::DVec3;
use tipover::mechanics::{ContactSpec, EventKind, Wheels};
use tipover::scenarios::tilt::{tilt, tilted_gravity};
use tipover::vehicle::Vehicle;

use crate::common::shipped;

/// A vehicle for the linear statics: contact centres (rear left, rear right,
/// front left, front right, on the ground), the joint's point and axis, the
/// masses of each body (kg, at m), and each axle's tangential condition.
struct Linear {
    contacts: [DVec3; 4],
    joint_point: DVec3,
    joint_axis: DVec3,
    masses: Vec<(usize, f64, DVec3)>,
    wheels: [Wheels; 2],
}

/// Solve a x = b (Gaussian elimination with partial pivoting).
fn gauss(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        let pivot_row = a[c].clone();
        for r in c + 1..n {
            let f = a[r][c] / pivot_row[c];
            for (x, p) in a[r].iter_mut().zip(&pivot_row).skip(c) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for c in (0..n).rev() {
        let s: f64 = b[c] - (c + 1..n).map(|k| a[c][k] * x[k]).sum::<f64>();
        x[c] = s / a[c][c];
    }
    x
}

impl Linear {
    /// The displacement of point `r` of body `body` along `d` per degree of
    /// freedom (translation, rotation of the rear body, joint turn).
    fn row(&self, body: usize, r: DVec3, d: DVec3) -> Vec<f64> {
        let rc = r.cross(d);
        let turn = if body == 1 {
            self.joint_axis.cross(r - self.joint_point).dot(d)
        } else {
            0.0
        };
        vec![d.x, d.y, d.z, rc.x, rc.y, rc.z, turn]
    }

    /// Normal loads under the effective gravity `g` (m/s^2), N.
    fn loads(&self, g: DVec3) -> [f64; 4] {
        // Springs: (tyre if normal, row).
        let mut springs: Vec<(Option<usize>, Vec<f64>)> = Vec::new();
        for (i, &c) in self.contacts.iter().enumerate() {
            let body = i / 2;
            springs.push((Some(i), self.row(body, c, DVec3::Z)));
            springs.push((None, self.row(body, c, DVec3::Y)));
            if self.wheels[body] == Wheels::Braked {
                springs.push((None, self.row(body, c, DVec3::X)));
            }
        }
        for axle in 0..2 {
            if self.wheels[axle] == Wheels::Differential {
                let l = self.row(axle, self.contacts[2 * axle], DVec3::X);
                let r = self.row(axle, self.contacts[2 * axle + 1], DVec3::X);
                springs.push((None, l.iter().zip(&r).map(|(a, b)| a + b).collect()));
            }
        }
        let mut k = vec![vec![0.0; 7]; 7];
        for (_, j) in &springs {
            for a in 0..7 {
                for b in 0..7 {
                    k[a][b] += j[a] * j[b];
                }
            }
        }
        let mut f = vec![0.0; 7];
        for &(body, m, at) in &self.masses {
            let weight = g * m;
            let j: Vec<Vec<f64>> = [DVec3::X, DVec3::Y, DVec3::Z]
                .iter()
                .map(|&d| self.row(body, at, d))
                .collect();
            for (dof, fi) in f.iter_mut().enumerate() {
                *fi += j[0][dof] * weight.x + j[1][dof] * weight.y + j[2][dof] * weight.z;
            }
        }
        let q = gauss(k, f);
        let mut n = [0.0; 4];
        for (tyre, j) in &springs {
            if let Some(i) = tyre {
                n[*i] = -j.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>();
            }
        }
        n
    }

    /// The first lift along the tilt at `heading` (rad): angle and tyre.
    fn first_lift(&self, heading: f64) -> Option<(f64, usize)> {
        let path = tilted_gravity(glam::DVec2::X, heading);
        let pulls = |a: f64| self.loads(path(a)).iter().any(|&x| x < 0.0);
        let (mut lo, mut hi) = (0.0, 80f64.to_radians());
        if !pulls(hi) {
            return None;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if pulls(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let n = self.loads(path(hi));
        Some((lo, (0..4).find(|&i| n[i] < 0.0).unwrap()))
    }
}

/// The core's first lift against the linear statics at `headings` (deg).
fn check(v: &Vehicle, linear: &Linear, headings: &[f64]) {
    let contacts = ContactSpec::defaults(v);
    for &heading_deg in headings {
        let h = heading_deg.to_radians();
        let Some((want, which)) = linear.first_lift(h) else {
            continue;
        };
        let o = tilt(v, &contacts, h, None).unwrap();
        let lift = o
            .overturn
            .first(|k| matches!(k, EventKind::Lift(_)))
            .unwrap_or_else(|| panic!("heading {heading_deg}: no lift"));
        assert_eq!(lift.kind, EventKind::Lift(which), "heading {heading_deg}");
        assert!(
            (lift.angle_rad - want).abs() < 0.01f64.to_radians(),
            "heading {heading_deg}: first lift {} against {}",
            lift.angle_rad.to_degrees(),
            want.to_degrees()
        );
    }
}

/// The pivoting front axle (vehicles/examples/conventional-pivot.toml): the
/// chassis carries the whole mass; the axle, nearly massless, turns about
/// the longitudinal pivot 0.45 m up; braked rear, rolling front wheels.
/// (Not 180: nose down, both rear wheels lift together, and it tips.)
#[test]
fn the_first_lift_of_a_pivoting_axle_is_where_the_springs_say() {
    let v = shipped("examples/conventional-pivot.toml");
    let linear = Linear {
        contacts: [
            DVec3::new(0.0, 0.4, 0.0),
            DVec3::new(0.0, -0.4, 0.0),
            DVec3::new(1.2, 0.3, 0.0),
            DVec3::new(1.2, -0.3, 0.0),
        ],
        joint_point: DVec3::new(1.2, 0.0, 0.45),
        joint_axis: DVec3::X,
        masses: vec![(0, 950.0, DVec3::new(0.8, 0.0, 0.6))],
        wheels: [Wheels::Braked, Wheels::Rolling],
    };
    check(
        &v,
        &linear,
        &[60.0, 90.0, 120.0, 135.0, 240.0, 270.0, 300.0],
    );
}

/// The oscillating joint (vehicles/examples/articulated-oscillating.toml):
/// rear and front halves, the front one with its mulcher, rolling on each
/// other about the rear half's longitudinal axis 0.30 m up at the steering
/// joint; differentials on both axles.
#[test]
fn the_first_lift_of_an_oscillating_joint_is_where_the_springs_say() {
    let v = shipped("examples/articulated-oscillating.toml");
    let linear = Linear {
        contacts: [
            DVec3::new(0.0, 0.35, 0.0),
            DVec3::new(0.0, -0.35, 0.0),
            DVec3::new(1.2, 0.35, 0.0),
            DVec3::new(1.2, -0.35, 0.0),
        ],
        joint_point: DVec3::new(0.6, 0.0, 0.30),
        joint_axis: DVec3::X,
        masses: vec![
            (0, 380.0, DVec3::new(0.0, 0.0, 0.35)),
            (1, 570.0, DVec3::new(1.2, 0.0, 0.35)),
            (1, 120.0, DVec3::new(1.65, 0.0, 0.45)),
        ],
        wheels: [Wheels::Differential, Wheels::Differential],
    };
    check(
        &v,
        &linear,
        &[45.0, 60.0, 90.0, 120.0, 135.0, 150.0, 225.0, 270.0, 315.0],
    );
}
