//! Tipping modes of an equilibrium and the measures per mode (MODEL
//! section 10).
//!
//! A tipping mode is a motion the vehicle can start from its equilibrium
//! that keeps some of its loaded contacts on the ground and lifts every
//! other one. The candidates are geometric, and each is checked:
//! - the whole vehicle turning about an edge of the support: a line
//!   through two loaded contact ends that is an edge of their convex hull
//!   seen along the support's normal, the joint held (a body with no end
//!   on the line lifts whole with the rest, so this is also the tip over
//!   an axle);
//! - with a free joint, one body turning about the line from one of its
//!   outer loaded ends through the joint's point, the other body swinging
//!   on the joint so as to keep its own contacts down as nearly as it can
//!   (the line from a rear contact to a pivoting axle's pivot).
//!
//! A candidate is a tip only if it lifts every loaded end off its axis
//! (rocking onto another contact, which a turn about a line through two
//! contacts of uneven ground can do, is not an overturn) and raises the
//! centre of gravity against the normal part of gravity.
//!
//! Per mode, with v the velocity of the system centre of gravity: the
//! index is 100 (g . v) / (g0 . v), g0 the part of g along the support's
//! normal (on a plane with rigid contacts d(P) / d(P0) of MODEL section
//! 6, exactly); the margin is the force-angle about the mode's axis (the
//! mass-weighted angular velocity), the angle through which g must turn
//! for g . v to vanish; the energy margin the rise of the centre of
//! gravity over that axis.

use glam::{DVec2, DVec3};

use super::config::Frames;
use super::model::Model;
use super::solver::Equilibrium;
use crate::support::stability::{EdgeSide, RollPart};

/// One tipping mode's measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// Index, percent.
    pub si: f64,
    /// Force-angle margin, rad.
    pub margin_rad: f64,
    /// Which side it tips toward.
    pub side: EdgeSide,
    /// The part that turns most.
    pub part: RollPart,
    /// A point of the tipping axis and its direction.
    pub axis: (DVec3, DVec3),
    /// Energy margin: the rise of the centre of gravity over the axis, m.
    pub energy_m: f64,
    /// A body swinging on a joint with stops: the stop catches it, and the
    /// motion, though it lifts a tyre, is not an overturn.
    pub caught: bool,
}

/// The smallest index and margin over the lateral and the longitudinal
/// modes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeMeasures {
    /// The lateral mode with the smallest index.
    pub roll: Option<Mode>,
    /// The front or rear mode with the smallest index.
    pub pitch: Option<Mode>,
    /// Smallest margin over lateral modes, rad.
    pub roll_margin_rad: f64,
    /// Smallest margin over longitudinal modes, rad.
    pub pitch_margin_rad: f64,
    /// Smallest energy margin over lateral modes, m.
    pub roll_energy_m: f64,
    /// Smallest energy margin over longitudinal modes, m.
    pub pitch_energy_m: f64,
    /// Smallest margin over the modes that end in an overturn (all but
    /// a joint's swing that its stop catches), rad.
    pub tip_margin_rad: f64,
}

impl ModeMeasures {
    const NONE: ModeMeasures = ModeMeasures {
        roll: None,
        pitch: None,
        roll_margin_rad: f64::INFINITY,
        pitch_margin_rad: f64::INFINITY,
        roll_energy_m: f64::INFINITY,
        pitch_energy_m: f64::INFINITY,
        tip_margin_rad: f64::INFINITY,
    };

    /// The smallest margin over both classes, rad.
    pub fn margin_rad(&self) -> f64 {
        self.roll_margin_rad.min(self.pitch_margin_rad)
    }

    /// The mode of the smallest margin over both classes.
    pub fn weakest(&self) -> Option<Mode> {
        match (self.roll, self.pitch) {
            (Some(r), Some(p)) => Some(if self.roll_margin_rad <= self.pitch_margin_rad {
                r
            } else {
                p
            }),
            (r, p) => r.or(p),
        }
    }
}

/// Most loaded ends (two per tyre).
const ENDS: usize = 8;
/// A loaded end whose velocity along its normal in a unit mode (m per
/// radian over the vehicle's length) is above minus this lifts or stays:
/// ten times the rigid contacts' deflection over the vehicle's size, by
/// which the ends of a support that would be a plane are off it.
const STILL: f64 = 1e-5;
/// Indices this close (relative) are equal: rounding apart.
const SI_TIE: f64 = 1e-9;
/// An end that stays in touch in a unit mode and moves across its wheel
/// faster than this (m per radian over the vehicle's length) would slide:
/// the motion is not a tipping mode.
const SLIDE: f64 = 1e-3;

/// A loaded contact end: its body, where it is, the ground's normal under
/// it, its wheel's direction across (and, braked, along) the ground.
#[derive(Clone, Copy, Debug)]
struct End {
    body: usize,
    p: DVec3,
    n: DVec3,
    across: DVec3,
    along: Option<DVec3>,
}

/// The tipping modes of one equilibrium.
#[derive(Clone, Copy, Debug)]
pub struct Modes<'a> {
    model: &'a Model,
    frames: Frames,
    ends: [End; ENDS],
    count: usize,
    /// The support's normal: the load-weighted mean of the ground's
    /// normals under the loaded ends.
    normal: DVec3,
    g: DVec3,
    /// Positions are taken from the system's centre of gravity (`origin`,
    /// world), so that the same support at any altitude gives the same
    /// numbers: `cg` is zero, the ends', the bodies' and the joint's are
    /// from it.
    origin: DVec3,
    cg: DVec3,
    body_cg: [DVec3; 2],
    joint: DVec3,
    masses: [f64; 2],
    joint_free: bool,
    /// Unit longitudinal axis and left, in the support's plane.
    long: DVec3,
    left: DVec3,
}

impl<'a> Modes<'a> {
    /// The modes of `eq`, an equilibrium of `model` under `g`.
    pub fn new(model: &'a Model, eq: &Equilibrium, g: DVec3) -> Self {
        let frames = Frames::new(model, &eq.state.config);
        let mut ends = [End {
            body: 0,
            p: DVec3::ZERO,
            n: DVec3::Z,
            across: DVec3::Y,
            along: None,
        }; ENDS];
        let mut count = 0;
        let mut sum = DVec3::ZERO;
        for (i, t) in model.tyres.iter().enumerate() {
            for e in 0..2 {
                if eq.compression_m[i][e] > 0.0 && eq.end_loads_n[i][e] > 0.0 {
                    let body = if model.joint.is_some() { t.body } else { 0 };
                    let rot = frames.rot[body];
                    ends[count] = End {
                        body,
                        p: frames.world(t.body, t.ends_m[e]) - eq.cg_m,
                        n: eq.end_normals[i][e],
                        across: rot * t.lateral,
                        along: (t.wheels == super::model::Wheels::Braked).then(|| rot * t.forward),
                    };
                    sum += eq.end_normals[i][e] * eq.end_loads_n[i][e];
                    count += 1;
                }
            }
        }
        let normal = sum.try_normalize().unwrap_or(DVec3::Z);
        let x = frames.rot[0] * model.longitudinal;
        let long = (x - normal * x.dot(normal)).normalize();
        let masses = [
            model.bodies[0].total_mass_kg(),
            if model.joint.is_some() {
                model.bodies[1].total_mass_kg()
            } else {
                0.0
            },
        ];
        Self {
            model,
            frames,
            ends,
            count,
            normal,
            g,
            origin: eq.cg_m,
            cg: DVec3::ZERO,
            body_cg: eq.body_cg_m.map(|c| c - eq.cg_m),
            joint: frames.joint - eq.cg_m,
            masses,
            joint_free: model.joint.is_some() && eq.at_stop == 0,
            long,
            left: normal.cross(long),
        }
    }

    /// The support's normal.
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// The weakest modes of each class.
    pub fn measures(&self) -> ModeMeasures {
        let mut out = ModeMeasures::NONE;
        let hull = self.hull();
        for k in 0..hull.1 {
            let (a, b) = (hull.0[k], hull.0[(k + 1) % hull.1]);
            if let Some(m) = self.rigid(a, b) {
                record(&mut out, m, self.is_lateral(&m));
            }
        }
        if self.joint_free {
            for body in 0..2 {
                for &e in self.outer_ends(body, &hull).iter().flatten() {
                    if let Some(m) = self.mechanism(body, e) {
                        record(&mut out, m, self.is_lateral(&m));
                    }
                }
            }
        }
        out
    }

    fn is_lateral(&self, m: &Mode) -> bool {
        m.side.is_lateral()
    }

    /// The loaded ends' convex hull seen along the support's normal: the
    /// ends' indices, anticlockwise, and their number (0 when the ends
    /// span no area).
    ///
    /// Gift wrapping from the end farthest from their centroid (always a
    /// corner): no sort, so ends that rounding puts a nanometre out of line
    /// (an axle's four, on a curved ground) cannot reorder the hull. An end
    /// within rounding of a hull edge is on it and not a corner.
    fn hull(&self) -> ([usize; ENDS], usize) {
        let (u, v) = (self.long, self.left);
        let n = self.count;
        let mut pts = [DVec2::ZERO; ENDS];
        let mut centre = DVec2::ZERO;
        for (k, p) in pts[..n].iter_mut().enumerate() {
            *p = DVec2::new(self.ends[k].p.dot(u), self.ends[k].p.dot(v));
            centre += *p;
        }
        let mut out = [0usize; ENDS];
        if n < 3 {
            return (out, 0);
        }
        centre /= n as f64;
        let start = (0..n)
            .max_by(|&a, &b| {
                let (da, db) = ((pts[a] - centre).length(), (pts[b] - centre).length());
                da.total_cmp(&db)
            })
            .unwrap_or(0);
        let tol = 1e-9;
        let mut len = 0;
        let mut p = start;
        loop {
            out[len] = p;
            len += 1;
            let mut q = if p == 0 { 1 } else { 0 };
            for r in 0..n {
                if r == p || r == q {
                    continue;
                }
                let (a, b) = (pts[q] - pts[p], pts[r] - pts[p]);
                let c = crate::geometry::math::cross(a, b);
                let scale = tol * a.length() * b.length();
                if c < -scale || (c.abs() <= scale && a.dot(b) > 0.0 && b.length() > a.length()) {
                    q = r;
                }
            }
            if q == start {
                break;
            }
            if len == n {
                return (out, 0); // no closed wrap: degenerate
            }
            p = q;
        }
        (out, if len >= 3 { len } else { 0 })
    }

    /// The outer loaded ends of `body`: its hull vertices among the whole
    /// support's, or the two extreme ends of its own when it has none there.
    fn outer_ends(&self, body: usize, hull: &([usize; ENDS], usize)) -> [Option<usize>; 4] {
        let mut out = [None; 4];
        let mut m = 0;
        for &k in &hull.0[..hull.1] {
            if self.ends[k].body == body && m < 4 {
                out[m] = Some(k);
                m += 1;
            }
        }
        out
    }

    /// The velocity of a point of `body` at `p` under a motion of the rear
    /// body (angular velocity `w0` about the point `o`) with the joint
    /// turning at `qdot`.
    fn velocity(&self, body: usize, p: DVec3, w0: DVec3, o: DVec3, qdot: f64) -> DVec3 {
        let mut v = w0.cross(p - o);
        if body == 1 && self.frames.n == 7 {
            v += (self.frames.axis * qdot).cross(p - self.joint);
        }
        v
    }

    /// The whole vehicle turning about the line from end `a` to end `b`.
    fn rigid(&self, a: usize, b: usize) -> Option<Mode> {
        let (pa, pb) = (self.ends[a].p, self.ends[b].p);
        let e = (pb - pa).try_normalize()?;
        // The sense of the turn that lifts the rest of the support.
        for sign in [1.0, -1.0] {
            let w = e * sign;
            if !self.lifts(|body, p| self.velocity(body, p, w, pa, 0.0), &[a, b]) {
                continue;
            }
            let v = self.cg_velocity(w, pa, 0.0);
            return self.measure(v, w, RollPart::Whole);
        }
        None
    }

    /// Body `body` turning about the line from its end `k` through the
    /// joint's point, the other body swinging on the joint to keep its
    /// ends down as nearly as it can.
    fn mechanism(&self, body: usize, k: usize) -> Option<Mode> {
        let j = self.joint;
        let pk = self.ends[k].p;
        let e = (j - pk).try_normalize()?;
        let axis = self.frames.axis;
        for sign in [1.0, -1.0] {
            // The angular velocity of `body` is sign e; the rear body's is
            // that less the joint's turn for the front body.
            let wb = e * sign;
            // The other body's ends: n . ((w0 + qdot A) x (p - j)) for the
            // front, n . (w0 x (p - j)) with w0 = wb - qdot A for the rear.
            let (mut num, mut den) = (0.0, 0.0);
            let mut lo = f64::NEG_INFINITY;
            let mut hi = f64::INFINITY;
            for (i, end) in self.ends[..self.count].iter().enumerate() {
                if end.body == body || i == k {
                    continue;
                }
                let r = end.p - j;
                let alpha = end.n.dot(wb.cross(r));
                // Its change with qdot: + for the front body, - for the rear
                // (w0 = wb - qdot A) seen from `body` = 1.
                let beta = end.n.dot(axis.cross(r)) * if body == 0 { 1.0 } else { -1.0 };
                num += alpha * beta;
                den += beta * beta;
                // alpha + qdot beta >= -STILL l (it lifts or stays).
                let tol = STILL * self.model.length_m;
                if beta > 0.0 {
                    lo = lo.max((-tol - alpha) / beta);
                } else if beta < 0.0 {
                    hi = hi.min((-tol - alpha) / beta);
                } else if alpha < -tol {
                    lo = f64::INFINITY;
                }
            }
            // No swing keeps every end of the other body up: on uneven ground
            // it keeps one tyre and lifts the other, its axis tilted from
            // the line to the joint by about the ground's slope there. The
            // least-squares swing stands for it where the ends it presses
            // in go down at a tenth of the rate the lifting ones rise.
            let exact = lo <= hi;
            let qdot = if den > 0.0 {
                if exact {
                    (-num / den).clamp(lo, hi)
                } else {
                    -num / den
                }
            } else {
                0.0
            };
            let w0 = if body == 0 { wb } else { wb - axis * qdot };
            // The joint's point stays where it is: both bodies turn about it.
            let vel = |b: usize, p: DVec3| self.velocity(b, p, w0, j, qdot);
            let slack = if exact {
                0.0
            } else {
                let rise = self.ends[..self.count]
                    .iter()
                    .filter(|e| e.body == body)
                    .map(|e| e.n.dot(vel(body, e.p)))
                    .fold(0.0f64, f64::max);
                0.1 * rise
            };
            if !self.lifts_within(vel, &[k], 1 - body, slack) {
                continue;
            }
            // Body `body` must lift its own other ends: a real tip of it.
            let own_lift = self.ends[..self.count]
                .iter()
                .enumerate()
                .any(|(i, end)| i != k && end.body == body && end.n.dot(vel(body, end.p)) > STILL);
            if !own_lift {
                continue;
            }
            let v = self.cg_velocity(w0, j, qdot);
            let part = if self.masses[1] <= 0.0 {
                RollPart::Whole
            } else if body == 0 {
                RollPart::Rear
            } else {
                RollPart::Front
            };
            let wmean = (w0 * self.masses[0] + (w0 + axis * qdot) * self.masses[1])
                / (self.masses[0] + self.masses[1]);
            let caught = self.model.joint.is_some_and(|j| j.stop_rad.is_some());
            return self.measure(v, wmean, part).map(|m| Mode { caught, ..m });
        }
        None
    }

    /// True when every loaded end but `kept` lifts or stays under the
    /// motion `vel` (and at least one lifts), and one that stays does not
    /// slide across its wheel (nor along a braked one).
    fn lifts(&self, vel: impl Fn(usize, DVec3) -> DVec3, kept: &[usize]) -> bool {
        self.lifts_within(vel, kept, 0, 0.0)
    }

    /// [`Self::lifts`], the ends of body `other` allowed to go down at up
    /// to `slack` (and then neither lifting nor held to not sliding).
    fn lifts_within(
        &self,
        vel: impl Fn(usize, DVec3) -> DVec3,
        kept: &[usize],
        other: usize,
        slack: f64,
    ) -> bool {
        let tol = STILL * self.model.length_m;
        let mut any = false;
        for (i, end) in self.ends[..self.count].iter().enumerate() {
            if kept.contains(&i) {
                continue;
            }
            let v = vel(end.body, end.p);
            let vn = end.n.dot(v);
            if slack > 0.0 && end.body == other && vn < tol && vn > -slack {
                continue;
            }
            if vn < -tol {
                return false;
            }
            if vn > tol {
                any = true;
            } else if v.dot(end.across).abs() > SLIDE * self.model.length_m
                || end
                    .along
                    .is_some_and(|a| v.dot(a).abs() > SLIDE * self.model.length_m)
            {
                return false;
            }
        }
        any
    }

    /// The velocity of the system centre of gravity under the rear body's
    /// angular velocity `w0` about `o` and the joint's rate `qdot`.
    fn cg_velocity(&self, w0: DVec3, o: DVec3, qdot: f64) -> DVec3 {
        let mut v = DVec3::ZERO;
        let mut m = 0.0;
        for b in 0..2 {
            if self.masses[b] > 0.0 {
                v += self.velocity(b, self.body_cg[b], w0, o, qdot) * self.masses[b];
                m += self.masses[b];
            }
        }
        v / m
    }

    /// The measures of a motion with centre-of-gravity velocity `v` and
    /// (mass-weighted) angular velocity `w`.
    fn measure(&self, v: DVec3, w: DVec3, part: RollPart) -> Option<Mode> {
        let g = self.g;
        let g0 = self.normal * g.dot(self.normal);
        let g0v = g0.dot(v);
        // A tip raises the centre of gravity against the normal part of
        // gravity.
        if !(g0v < -1e-3 * g0.length() * v.length()) {
            return None;
        }
        let vh = v.normalize();
        let e = (w - vh * w.dot(vh)).try_normalize()?;
        let si = 100.0 * g.dot(v) / g0v;
        // In (-pi/2, 3pi/2): a centre of gravity hanging below its axis
        // (a swing, not a tip) is about pi from tipping either way, and
        // must not read as past it where atan2 wraps from pi to -pi.
        let mut margin = libm::atan2(-g.dot(vh), g.dot(e.cross(vh)));
        if margin < -core::f64::consts::FRAC_PI_2 {
            margin += core::f64::consts::TAU;
        }
        // The axis: the line along e nearest the centre of gravity whose
        // turn gives it v (v = w x (cg - a)).
        let wl = w.length_squared().max(1e-300);
        let a = self.cg + w.cross(v) / wl;
        let r = self.cg - a;
        let r_perp = r - e * r.dot(e);
        let up = -g.normalize();
        let up_perp = up - e * up.dot(e);
        let energy = r_perp.length() * up_perp.length() - r_perp.dot(up_perp);
        let energy = if g.dot(v) < 0.0 { energy } else { -energy };
        let lateral = e.dot(self.long).abs() >= core::f64::consts::FRAC_1_SQRT_2;
        let side = if lateral {
            if v.dot(self.left) > 0.0 {
                EdgeSide::Left
            } else {
                EdgeSide::Right
            }
        } else if v.dot(self.long) > 0.0 {
            EdgeSide::Front
        } else {
            EdgeSide::Rear
        };
        Some(Mode {
            si,
            margin_rad: margin,
            side,
            part,
            axis: (a + self.origin, e),
            energy_m: energy,
            caught: false,
        })
    }
}

/// Keep `mode` if it is the weakest of its class so far.
fn record(out: &mut ModeMeasures, mode: Mode, lateral: bool) {
    let (slot, m_slot, e_slot) = if lateral {
        (
            &mut out.roll,
            &mut out.roll_margin_rad,
            &mut out.roll_energy_m,
        )
    } else {
        (
            &mut out.pitch,
            &mut out.pitch_margin_rad,
            &mut out.pitch_energy_m,
        )
    };
    // Equal indices (on a support whose normal is gravity's every mode's
    // is 100) leave the choice to the margin, so that the mode given is
    // the one of the class's smallest margin rather than rounding's pick.
    let weaker = |s: &Mode| {
        if (mode.si - s.si).abs() <= SI_TIE * s.si.abs().max(1.0) {
            mode.margin_rad < s.margin_rad
        } else {
            mode.si < s.si
        }
    };
    if slot.as_ref().is_none_or(weaker) {
        *slot = Some(mode);
    }
    *m_slot = m_slot.min(mode.margin_rad);
    *e_slot = e_slot.min(mode.energy_m);
    if !mode.caught {
        out.tip_margin_rad = out.tip_margin_rad.min(mode.margin_rad);
    }
}
