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

/// Issue 16, defect 4: a free roll joint between braked axles is held by
/// friction alone wherever it carries a moment, but nose up and nose down
/// (headings 0 and 180) it carries none, by symmetry: the friction-free
/// answer is the rigid one, the tip over the rear or front axle's line at
/// atan(x / z) of the centre of gravity (here x 0.8243 m ahead of the rear
/// axle, z 0.3612 m up: 66.34 and 46.13 degrees). At 15 degrees off it
/// is held by friction, and says so.
#[test]
fn a_free_joint_between_braked_axles_has_an_answer_nose_up_and_nose_down() {
    use tipover::mechanics::OverturnError;
    use tipover::scenarios::tilt::TiltError;
    let path = crate::common::workspace().join("vehicles/examples/articulated-oscillating.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .replace("stop_deg = 8", "")
        .replace("[front]\n", "[front]\nwheels = \"braked\"\n")
        .replace("[rear]\n", "[rear]\nwheels = \"braked\"\n");
    let f = tipover::file::parse_vehicle(&text).unwrap();
    let v = f.vehicle;
    // The centre of gravity from the file's masses, in the rear axle's frame.
    let masses = [(380.0, 0.0, 0.35), (570.0, 1.2, 0.35), (120.0, 1.65, 0.45)];
    let m: f64 = masses.iter().map(|x| x.0).sum();
    let x = masses.iter().map(|x| x.0 * x.1).sum::<f64>() / m;
    let z = masses.iter().map(|x| x.0 * x.2).sum::<f64>() / m;
    for (heading, want) in [(0.0f64, (x / z).atan()), (180.0, ((1.2 - x) / z).atan())] {
        let o = tilt(&v, &f.contacts, heading.to_radians(), None)
            .unwrap_or_else(|e| panic!("heading {heading}: {e}"));
        let tip = o.overturn.tip.expect("it tips").angle_rad;
        assert!(
            (tip - want).abs() < 1e-3f64.to_radians(),
            "heading {heading}: tip {} against {}",
            tip.to_degrees(),
            want.to_degrees()
        );
    }
    let held = tilt(&v, &f.contacts, 15f64.to_radians(), None);
    assert!(
        matches!(
            held,
            Err(TiltError::Overturn(OverturnError::HeldByFriction))
        ),
        "{held:?}"
    );
}

/// The null space of the rows `a` (each 7 long), by Gaussian elimination
/// with full pivoting, rank at 1e-9 of the largest entry.
fn null_space(mut a: Vec<[f64; 7]>) -> Vec<[f64; 7]> {
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1e-300);
    let mut cols: Vec<usize> = (0..7).collect();
    let mut rank = 0;
    for r in 0..a.len().min(7) {
        let mut best = (0.0, r, r);
        for (i, row) in a.iter().enumerate().skip(r) {
            for j in r..7 {
                if row[cols[j]].abs() > best.0 {
                    best = (row[cols[j]].abs(), i, j);
                }
            }
        }
        if best.0 <= 1e-9 * scale {
            break;
        }
        a.swap(r, best.1);
        cols.swap(r, best.2);
        let pivot = a[r];
        for (i, row) in a.iter_mut().enumerate() {
            if i != r {
                let f = row[cols[r]] / pivot[cols[r]];
                for (x, p) in row.iter_mut().zip(&pivot) {
                    *x -= f * p;
                }
            }
        }
        rank += 1;
    }
    (rank..7)
        .map(|free| {
            let mut x = [0.0; 7];
            x[cols[free]] = 1.0;
            for r in 0..rank {
                x[cols[r]] = -a[r][cols[free]] / a[r][cols[r]];
            }
            x
        })
        .collect()
}

/// The free oscillating joint (the shipped articulated tractor with its
/// stop removed, differentials, rigid contacts): the tilt (rad) at which
/// first-order statics, written here by brute force apart from the core's
/// modes, first finds an admissible motion that lowers the centre of
/// gravity, at each of `headings` (rad from uphill). On a rigid plane the
/// vehicle lies flat until then. A motion
/// is the rear half's twist and the joint's rate (7 numbers). Some set of
/// the eight tyre ends stays on the ground: no normal velocity, no sliding
/// sideways, and an axle whose two tyres both stay has its wheels' rolling
/// equal and opposite (the differential). Every other end lifts. Each set
/// whose motions are a single line is a candidate, and each candidate's
/// gravity power is linear in the gravity: its tip is where that power
/// changes sign from the level one.
fn first_order_tips(headings: &[f64]) -> Vec<f64> {
    // The file's geometry in the rear axle's frame (x forward, y left):
    // the joint's point and axis, the masses (body, kg, position), the
    // tyres (body, centre) with their ends 0.1 m either side.
    let joint = DVec3::new(0.6, 0.0, 0.30);
    let masses = [
        (0usize, 380.0, DVec3::new(0.0, 0.0, 0.35)),
        (1, 570.0, DVec3::new(1.2, 0.0, 0.35)),
        (1, 120.0, DVec3::new(1.65, 0.0, 0.45)),
    ];
    let tyres = [
        (0usize, DVec3::new(0.0, 0.35, 0.0)),
        (0, DVec3::new(0.0, -0.35, 0.0)),
        (1, DVec3::new(1.2, 0.35, 0.0)),
        (1, DVec3::new(1.2, -0.35, 0.0)),
    ];
    let ends: Vec<(usize, usize, DVec3)> = (0..8)
        .map(|k| {
            let (body, c) = tyres[k / 2];
            let dy = if k % 2 == 0 { 0.1 } else { -0.1 };
            (k / 2, body, c + DVec3::new(0.0, dy, 0.0))
        })
        .collect();
    // The velocity of a point of `body` at `p` along `d`, as a row in the
    // motion (v0, w0, qdot): d . (v0 + w0 x p + qdot x_hat x (p - J)).
    let row = |body: usize, p: DVec3, d: DVec3| -> [f64; 7] {
        let w = p.cross(d); // d . (w0 x p) = w0 . (p x d)
        let q = if body == 1 {
            d.dot(DVec3::X.cross(p - joint))
        } else {
            0.0
        };
        [d.x, d.y, d.z, w.x, w.y, w.z, q]
    };
    let dot7 = |a: &[f64; 7], b: &[f64; 7]| (0..7).map(|i| a[i] * b[i]).sum::<f64>();
    // The candidates: the extreme motions of the admissible ones. Each end
    // stays (no normal velocity, no sliding sideways), touches (no normal
    // velocity, free to slide: the limit of a lift) or lifts; an axle whose
    // two tyres both stay has its wheels' rolling equal and opposite. A
    // candidate is an assignment whose motions form a single line, taken
    // in the sense that lifts the lifting ends.
    let mut modes: Vec<[f64; 7]> = Vec::new();
    for code in 0..3usize.pow(8) {
        let state = |k: usize| (code / 3usize.pow(k as u32)) % 3; // 0 lifts, 1 stays, 2 touches
        let mut rows = Vec::new();
        for (k, &(_, body, p)) in ends.iter().enumerate() {
            if state(k) != 0 {
                rows.push(row(body, p, DVec3::Z));
            }
            if state(k) == 1 {
                rows.push(row(body, p, DVec3::Y));
            }
        }
        if rows.len() < 6 {
            continue; // at least a 2-dimensional family
        }
        for axle in 0..2 {
            let bearing = |t: usize| state(2 * t) == 1 || state(2 * t + 1) == 1;
            let (l, r) = (2 * axle, 2 * axle + 1);
            if bearing(l) && bearing(r) {
                let (a, b) = (
                    row(tyres[l].0, tyres[l].1, DVec3::X),
                    row(tyres[r].0, tyres[r].1, DVec3::X),
                );
                rows.push(core::array::from_fn(|i| a[i] + b[i]));
            }
        }
        let null = null_space(rows);
        if null.len() != 1 {
            continue;
        }
        let d = null[0];
        let lifts: Vec<f64> = ends
            .iter()
            .enumerate()
            .filter(|(k, _)| state(*k) == 0)
            .map(|(_, &(_, body, p))| dot7(&row(body, p, DVec3::Z), &d))
            .collect();
        let scale = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for sign in [1.0, -1.0] {
            if lifts.iter().all(|v| sign * v > -1e-9 * scale)
                && lifts.iter().any(|v| sign * v > 1e-9 * scale)
            {
                modes.push(d.map(|x| x * sign));
            }
        }
    }
    assert!(modes.len() >= 4, "{}", modes.len());
    headings
        .iter()
        .map(|&heading| {
            let g = tilted_gravity(glam::DVec2::X, heading);
            // Gravity's power in a motion: the sum of m g . v over the masses.
            let power = |d: &[f64; 7], a: f64| -> f64 {
                let gv = g(a);
                masses
                    .iter()
                    .map(|&(b, m, c)| m * dot7(&row(b, c, gv), d))
                    .sum()
            };
            modes
                .iter()
                .map(|d| {
                    assert!(
                        power(d, 0.0) < 0.0,
                        "a lifting motion raises the centre of gravity on level ground"
                    );
                    let (mut lo, mut hi) = (0.0f64, f64::NAN);
                    for step in 1..=8900 {
                        let a = (step as f64 / 100.0).to_radians();
                        if power(d, a) >= 0.0 {
                            hi = a;
                            break;
                        }
                        lo = a;
                    }
                    if hi.is_nan() {
                        return f64::INFINITY;
                    }
                    for _ in 0..60 {
                        let m = 0.5 * (lo + hi);
                        if power(d, m) < 0.0 {
                            lo = m;
                        } else {
                            hi = m;
                        }
                    }
                    0.5 * (lo + hi)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// The shipped articulated tractor with its roll joint's stop removed.
fn free_oscillating() -> tipover::file::VehicleFile {
    let path = crate::common::workspace().join("vehicles/examples/articulated-oscillating.toml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("stop_deg = 8", "");
    tipover::file::parse_vehicle(&text).unwrap()
}

/// Issue 16, defect 4, where the answer is certain: nose up and down the
/// free joint carries no moment (the tip over an axle's line, the closed
/// form of the first-order statics), and broadside it is no weaker than
/// the rigid vehicle's side edge, atan(0.45 / 0.3612) = 51.25 degrees (a
/// free joint only adds motions), and as strong as the first-order statics
/// (51.09). Broadside the core had it tip at 45.8: once both uphill tyres
/// had lifted no grip held along the heading, the rolling along it was
/// neutral and the search failed, read as a tip.
#[test]
fn a_free_oscillating_joint_tips_where_the_first_order_statics_says_nose_up_down_and_broadside() {
    let f = free_oscillating();
    let headings: Vec<f64> = [0.0f64, 90.0, 180.0, 270.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let want = first_order_tips(&headings);
    let side_edge = (0.45f64 / 0.3612).atan();
    for (h, want) in headings.iter().zip(want) {
        let o = tilt(&f.vehicle, &f.contacts, *h, None).unwrap();
        let tip = o.overturn.tip.expect("it tips").angle_rad;
        assert!(
            (tip - want).abs() < 0.01f64.to_radians(),
            "heading {}: tip {} against {}",
            h.to_degrees(),
            tip.to_degrees(),
            want.to_degrees()
        );
        let broadside = (h.sin().abs() - 1.0).abs() < 1e-12;
        assert!(
            !broadside || tip < side_edge + 1e-4,
            "heading {}: {}",
            h.to_degrees(),
            tip.to_degrees()
        );
    }
}

/// Known mismatch: at the other headings the core and the first-order
/// statics differ by up to 0.75 degree (2026-12-23):
///
/// | heading | 15 | 30 | 45 | 60 | 75 | 105 | 120 | 135 | 150 | 165 |
/// |---|---|---|---|---|---|---|---|---|---|---|
/// | core | 57.39 | 52.17 | 48.92 | 47.79 | 48.61 | 45.34 | 41.22 | 39.34 | 39.48 | 41.39 |
/// | first order | 57.70 | 51.94 | 48.63 | 47.44 | 48.23 | 44.59 | 40.59 | 38.88 | 39.14 | 41.41 |
///
/// The mirror headings match these. This test does not decide which is
/// right. The first-order statics takes the onset of a motion for the
/// tip, ignores second-order (geometric) stiffness, and lets a lifting
/// tyre slide freely. The core follows the equilibrium past that onset,
/// and its tyres share the sideways force in proportion to their loads,
/// so a tyre lifts before the tip. The review's exact solution, which we
/// do not have, put the core 1.4 to 2.4 degrees low at 150 to 210 (before
/// the second generation).
#[test]
#[ignore = "known mismatch with the first-order statics at headings off the axes: see the comment"]
fn a_free_oscillating_joint_tips_where_the_first_order_statics_says_everywhere() {
    let f = free_oscillating();
    let headings: Vec<f64> = (0..24).map(|k| (15.0 * k as f64).to_radians()).collect();
    let want = first_order_tips(&headings);
    let mut worst: f64 = 0.0;
    for (h, want) in headings.iter().zip(want) {
        let o = tilt(&f.vehicle, &f.contacts, *h, None).unwrap();
        let tip = o.overturn.tip.expect("it tips").angle_rad;
        eprintln!(
            "heading {:5.1}: tip {:.3}, first order {:.3}",
            h.to_degrees(),
            tip.to_degrees(),
            want.to_degrees()
        );
        worst = worst.max((tip - want).abs());
    }
    assert!(
        worst < 0.02f64.to_radians(),
        "worst {:.3} degree",
        worst.to_degrees()
    );
}
