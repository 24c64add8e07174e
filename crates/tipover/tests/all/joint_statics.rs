//! Wheel loads and the first lift of vehicles with a joint, against
//! small-displacement linear statics written here, apart from the library.
//!
//! The model here has two rigid bodies: the rear one, with six degrees of
//! freedom, and the front one, which turns relative to it about the joint's
//! axis. There is one degree of freedom more for that turn. The compliances
//! are those MODEL section 10 declares for rigid contacts (a rigid vehicle
//! on four contacts is not determinate: they decide):
//! - normal: each tyre two springs at its segment's ends, k / 2 each, k
//!   deflecting `RIGID_DEFLECTION` of the vehicle's size under a quarter of
//!   the weight;
//! - the grips, springs of the tyre's static load over the give (1e-4 of
//!   the size sideways, a tenth of that along): sideways at each tyre;
//!   along a braked one; on the sum of an open differential's two wheels'
//!   motions along, a quarter of the two tyres' together;
//! - the forces along the wheels act where the tyres bear, at their
//!   centres of pressure;
//! - a tyre off the ground holds nothing.
//!
//! The centres of pressure come from the loads: solved to a fixed point.
//!
//! Until a wheel lifts, the loads follow from the gravity. The first lift
//! is where one of them first reaches zero. A joint passes sideways forces,
//! and the tyres' sideways forces act below its axis, so the loads depend on
//! how that force is shared: the sideways springs decide it.

use glam::DVec3;
use tipover::mechanics::{ContactSpec, EventKind, Wheels, ALONG_GIVE, LATERAL_GIVE};

/// The grips' give along over across.
const ALONG_RATIO: f64 = ALONG_GIVE / LATERAL_GIVE;
use tipover::scenarios::tilt::{tilt, tilted_gravity};
use tipover::vehicle::Vehicle;

use crate::common::shipped;

/// A vehicle for the linear statics: contact centres (rear left, rear right,
/// front left, front right, on the ground), the joint's point and axis, the
/// masses of each body (kg, at m), and each axle's tangential condition.
struct Linear {
    contacts: [DVec3; 4],
    /// Each tyre's width (its segment across the wheel, along y).
    widths: [f64; 4],
    /// The sideways springs' give (the core's [`LATERAL_GIVE`]).
    give: f64,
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

    /// The size the compliances are scaled by: the larger side of the box
    /// around the contact segments, m.
    fn size(&self) -> f64 {
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for (c, w) in self.contacts.iter().zip(self.widths) {
            for s in [-0.5, 0.5] {
                let p = *c + DVec3::Y * (s * w);
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (hi.x - lo.x).max(hi.y - lo.y)
    }

    /// Normal loads under the effective gravity `g` (m/s^2), N.
    fn loads(&self, g: DVec3) -> [f64; 4] {
        self.loads_from(g, [0.0; 4]).0
    }

    /// Normal loads under `g`, N, and the tyres' centres of pressure (y
    /// from each one's centre), starting from the centres `cop`: the static
    /// loads first (for the grips), then, damped, each pass moving the
    /// centres half way to the new ones, to a fixed point.
    fn loads_from(&self, g: DVec3, cop: [f64; 4]) -> ([f64; 4], [f64; 4]) {
        let weight: f64 =
            self.masses.iter().map(|m| m.1).sum::<f64>() * tipover::STANDARD_GRAVITY_M_S2;
        let level = self
            .solve(
                DVec3::new(0.0, 0.0, -tipover::STANDARD_GRAVITY_M_S2),
                [weight / 4.0; 4],
                [0.0; 4],
            )
            .0;
        let (mut n, mut cop) = (level, cop);
        for _ in 0..200 {
            let (next, ends) = self.solve(g, level, cop);
            if next.iter().any(|x| x.is_nan()) {
                return (next, cop);
            }
            let change = next
                .iter()
                .zip(&n)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let new_cop: [f64; 4] = core::array::from_fn(|i| {
                let (a, b) = (ends[2 * i], ends[2 * i + 1]);
                if a + b > 0.0 {
                    0.5 * self.widths[i] * (b - a) / (a + b)
                } else {
                    0.0
                }
            });
            let moved = new_cop
                .iter()
                .zip(&cop)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            if change < 1e-9 * weight && moved < 1e-12 {
                return (next, new_cop);
            }
            n = next;
            cop = core::array::from_fn(|i| 0.5 * (cop[i] + new_cop[i]));
        }
        ([f64::NAN; 4], cop)
    }

    /// One solve: grips from the `static_n` loads, forces along the wheels
    /// at `cop` (y from each tyre's centre); each end spring bears only
    /// while pressed (an active set over the ends). The loads and the ends'
    /// loads.
    fn solve(&self, g: DVec3, static_n: [f64; 4], cop: [f64; 4]) -> ([f64; 4], [f64; 8]) {
        let mut bearing = [true; 8];
        for _ in 0..64 {
            let (loads, ends) = self.solve_with(g, static_n, cop, &bearing);
            let weight: f64 =
                self.masses.iter().map(|m| m.1).sum::<f64>() * tipover::STANDARD_GRAVITY_M_S2;
            let k_half =
                weight / 4.0 / (tipover::mechanics::model::RIGID_DEFLECTION * self.size()) / 2.0;
            // One end at a time: the most stretched of those bearing lets
            // go; else the most pressed of those off bears.
            let worst = (0..8)
                .filter(|&e| bearing[e] && ends[e] < 0.0)
                .min_by(|&a, &b| ends[a].total_cmp(&ends[b]));
            let back = (0..8)
                .filter(|&e| !bearing[e] && ends[e] > 0.0)
                .max_by(|&a, &b| ends[a].total_cmp(&ends[b]));
            match (worst, back) {
                (Some(e), _) => bearing[e] = false,
                (None, Some(e)) => bearing[e] = true,
                (None, None) => {
                    return (
                        loads,
                        core::array::from_fn(|e| {
                            if bearing[e] {
                                k_half * ends[e].max(0.0)
                            } else {
                                0.0
                            }
                        }),
                    );
                }
            }
        }
        // No set of bearing ends is consistent: no equilibrium here (the
        // vehicle rocks between two).
        ([f64::NAN; 4], [f64::NAN; 8])
    }

    /// One linear solve with the end springs `bearing`: the tyres' loads
    /// and each end's compression (of those off it too), N and m.
    fn solve_with(
        &self,
        g: DVec3,
        static_n: [f64; 4],
        cop: [f64; 4],
        bearing: &[bool; 8],
    ) -> ([f64; 4], [f64; 8]) {
        let weight: f64 =
            self.masses.iter().map(|m| m.1).sum::<f64>() * tipover::STANDARD_GRAVITY_M_S2;
        let l = self.size();
        let k_normal = weight / 4.0 / (tipover::mechanics::model::RIGID_DEFLECTION * l);
        // Springs: (end if normal, stiffness, row).
        let mut springs: Vec<(Option<usize>, f64, Vec<f64>)> = Vec::new();
        for (i, &c) in self.contacts.iter().enumerate() {
            let body = i / 2;
            for (e, s) in [-0.5, 0.5].into_iter().enumerate() {
                let end = c + DVec3::Y * (s * self.widths[i]);
                let k = if bearing[2 * i + e] {
                    k_normal / 2.0
                } else {
                    0.0
                };
                springs.push((Some(2 * i + e), k, self.row(body, end, DVec3::Z)));
            }
            // A tyre off the ground holds nothing.
            if !(bearing[2 * i] || bearing[2 * i + 1]) {
                continue;
            }
            springs.push((
                None,
                static_n[i] / (self.give * l),
                self.row(body, c, DVec3::Y),
            ));
            if self.wheels[body] == Wheels::Braked {
                let at = c + DVec3::Y * cop[i];
                springs.push((
                    None,
                    static_n[i] / (self.give * ALONG_RATIO * l),
                    self.row(body, at, DVec3::X),
                ));
            }
        }
        for axle in 0..2 {
            let bears = |i: usize| bearing[2 * i] || bearing[2 * i + 1];
            if self.wheels[axle] == Wheels::Differential && bears(2 * axle) && bears(2 * axle + 1) {
                let at = |i: usize| self.contacts[i] + DVec3::Y * cop[i];
                let a = self.row(axle, at(2 * axle), DVec3::X);
                let b = self.row(axle, at(2 * axle + 1), DVec3::X);
                let k = 0.25 * (static_n[2 * axle] + static_n[2 * axle + 1])
                    / (self.give * ALONG_RATIO * l);
                springs.push((None, k, a.iter().zip(&b).map(|(x, y)| x + y).collect()));
            }
        }
        let mut k = vec![vec![0.0; 7]; 7];
        for (_, kk, j) in &springs {
            for a in 0..7 {
                for b in 0..7 {
                    k[a][b] += kk * j[a] * j[b];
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
        let mut ends = [0.0; 8];
        for (end, kk, j) in &springs {
            if let Some(e) = end {
                // Compression: the end moving down.
                ends[*e] = -j.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>();
                n[e / 2] += kk * ends[*e];
            }
        }
        (n, ends)
    }

    /// Where tyre `i` lifts along the tilt at `heading` (rad), bracketed:
    /// the last tilt with its load above zero and the first with it zero
    /// (the others bear or not as their ends say), followed in steps of a
    /// twentieth of a degree, each starting from the last one's centres of
    /// pressure. Where no set of bearing ends is consistent (the vehicle
    /// rocks: a tyre lets go and the vehicle falls back onto it) the tilt
    /// tells nothing: the bracket spans it.
    fn lift(&self, heading: f64, i: usize) -> Option<(f64, f64)> {
        let path = tilted_gravity(glam::DVec2::X, heading);
        let step = 0.05f64.to_radians();
        let (mut last, mut cop) = (0.0, [0.0; 4]);
        let mut a = 0.0;
        while a <= 80f64.to_radians() {
            let (l, c) = self.loads_from(path(a), cop);
            if l[i] <= 0.0 {
                return Some((last, a));
            }
            if l[i] > 0.0 {
                last = a;
                cop = c;
            }
            a += step;
        }
        None
    }
}

/// How far the two computations' first lifts may be apart, rad. On rigid
/// tyres a joint's share of the sideways load rests on the ratio of the
/// tyres' sideways give to their normal deflection (100 in the core): the
/// linear statics here move the pivoting axle's first lift by 0.05 degree
/// from 100 to 10 000 (24.67 to 24.72 degrees broadside), and where the
/// sideways springs are that stiff relative to the normal ones the two
/// computations differ by as much (0.055 degree broadside, 0.004 with ten
/// times the give).
const GIVE_TOL: f64 = 0.06 * std::f64::consts::PI / 180.0;

/// The core's first lift against the linear statics at `headings` (deg):
/// where a tyre first lets go (within the bracket here, widened by
/// [`GIVE_TOL`]), and which. At some headings the vehicle rocks there (a
/// pivoting axle's outer front tyre lets go, and the vehicle rocks onto it
/// again as the rear one on the same side lifts): the two tyres are near
/// zero together, and either may be named; the core's must be one of those
/// here within 2 % of the weight at either end of the bracket.
fn check(v: &Vehicle, linear: &Linear, headings: &[f64]) {
    let contacts = ContactSpec::defaults(v);
    let weight: f64 =
        linear.masses.iter().map(|m| m.1).sum::<f64>() * tipover::STANDARD_GRAVITY_M_S2;
    for &heading_deg in headings {
        let h = heading_deg.to_radians();
        let lifts: Vec<Option<(f64, f64)>> = (0..4).map(|i| linear.lift(h, i)).collect();
        let Some((lo, hi)) = lifts
            .iter()
            .flatten()
            .copied()
            .min_by(|x, y| x.1.total_cmp(&y.1))
        else {
            continue;
        };
        let path = tilted_gravity(glam::DVec2::X, h);
        let (before, after) = (linear.loads(path(lo)), linear.loads(path(hi)));
        let near: Vec<usize> = (0..4)
            .filter(|&i| before[i] < 0.02 * weight || !(after[i] > 0.02 * weight))
            .collect();
        let o = tilt(v, &contacts, h, None).unwrap();
        let lift = o
            .overturn
            .first(|k| matches!(k, EventKind::Lift(_)))
            .unwrap_or_else(|| panic!("heading {heading_deg}: no lift"));
        let EventKind::Lift(which) = lift.kind else {
            unreachable!()
        };
        assert!(
            near.contains(&which),
            "heading {heading_deg}: the core lifts tyre {which} first; here {near:?} are near zero between {} and {}",
            lo.to_degrees(),
            hi.to_degrees()
        );
        assert!(
            lift.angle_rad > lo - GIVE_TOL && lift.angle_rad < hi + GIVE_TOL,
            "heading {heading_deg}: first lift {} against {} to {}",
            lift.angle_rad.to_degrees(),
            lo.to_degrees(),
            hi.to_degrees()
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
        widths: [0.2, 0.2, 0.26, 0.26],
        give: LATERAL_GIVE,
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
        widths: [0.2; 4],
        give: LATERAL_GIVE,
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
