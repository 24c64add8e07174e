//! Roll joints (SPEC section 9): the pivoting front axle of a conventional
//! tractor and the passive roll (oscillating) joint of an articulated one.
//! Both are a longitudinal joint at a height between two parts, each on its
//! own pair of wheels: the pivot axle is a massless front part; an
//! articulated tractor's halves both carry weight.
//!
//! Each part tips sideways about the 3-D line from one of its outer contacts
//! to the joint, under its own weight alone: the forces the joint passes have
//! no moment about a line through it. So each half of an articulated tractor
//! has its own lateral margin, and the smaller says which half tips first.
//!
//! While the axle is free on its longitudinal pivot, the body stands on the
//! two rear contacts and the pivot: it tips sideways about the 3-D line from a
//! rear contact to the pivot point, which is above the ground. Projected
//! along the effective gravity, that line meets the ground on the line from
//! the rear contact to the pivot's projection along gravity (not its foot), so
//! the support in force is bounded by the rear axle line, the two
//! rear-contact-to-pivot lines and, for nose-down headings, the front axle
//! line. The four-wheel polygon's lateral edges bound it too (body and axle
//! tipping together, the uphill front wheel lifting), which matters only for
//! a pivot high enough for its axes to lean inward past the centre of
//! gravity's section; so a free axle is never more stable than a locked one.
//! When the body has rolled far enough for the axle to reach its stop,
//! body and axle are one rigid piece standing on the downhill rear wheel and
//! both front wheels: the second phase of a two-phase overturn. Likewise a
//! half that rolls to its joint's stop locks to the other half, and the
//! tractor rests on that half's downhill wheel and the other half's two.

use glam::{DVec2, DVec3};

use crate::math::perp;
use crate::stability::{
    margin_vectors, project, Best, EdgeSide, GroundEdges, RollPart, Stability, StabilityError,
    SupportPhase,
};
use crate::stance::{Pivot, Stance};
use crate::support_polygon::{Segment, SupportPolygon};

/// A tipping axis through the pivot, from a rear contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct InclinedAxis {
    /// Outer end of the rear tyre contact, on the ground.
    pub(crate) a: DVec3,
    /// The pivot point, above the ground.
    pub(crate) b: DVec3,
    pub(crate) side: EdgeSide,
    /// The part whose weight tips about this axis, and its centre of gravity.
    pub(crate) part: RollPart,
    pub(crate) cg: DVec3,
    /// Distance of the centre of gravity's foot from the line a-b seen from
    /// above (the axis projected along the plane's normal), m.
    pub(crate) d0_m: f64,
    /// Orientation of perp(b - a) that points inside: +1 or -1.
    sign: f64,
    /// Inward and upward unit vectors across the axis.
    w: DVec3,
    z: DVec3,
    /// The centre of gravity in those coordinates.
    rw: f64,
    rz: f64,
}

impl InclinedAxis {
    /// The axis from rear contact `a` to pivot `b` on `side`: whatever its
    /// angle to the longitudinal axis, it is a roll axis.
    fn new(
        a: DVec3,
        b: DVec3,
        cg: DVec3,
        side: EdgeSide,
        part: RollPart,
    ) -> Result<Self, StabilityError> {
        let p0 = cg.truncate();
        let dir = (b - a).truncate().normalize();
        let mut n = perp(dir);
        let mut sign = 1.0;
        if (p0 - a.truncate()).dot(n) < 0.0 {
            n = -n;
            sign = -1.0;
        }
        let d0_m = (p0 - a.truncate()).dot(n);
        if !(d0_m > 0.0) {
            return Err(StabilityError::CgOutsideSupport { outside_m: -d0_m });
        }
        let u = (b - a).normalize();
        let z = (DVec3::Z - u * u.z).normalize();
        let mut w = u.cross(z);
        let r = cg - a;
        if r.dot(w) < 0.0 {
            w = -w;
        }
        Ok(Self {
            a,
            b,
            side,
            part,
            cg,
            d0_m,
            sign,
            w,
            z,
            rw: r.dot(w),
            rz: r.dot(z),
        })
    }

    /// Distance from `p` to the axis projected along `g` onto the ground,
    /// positive inside, m.
    #[inline]
    pub(crate) fn distance_m(&self, p: DVec2, g: DVec3) -> f64 {
        let bg = self.b.truncate() + g.truncate() * (self.b.z / -g.z);
        let dir = bg - self.a.truncate();
        (p - self.a.truncate()).dot(perp(dir)) * (self.sign / dir.length())
    }

    /// tan of the slope at which the centre of gravity, at `cg`, reaches the
    /// vertical plane through the axis, for a plane falling along `downhill`
    /// (unit, in the stance's frame); `None` if it never does below 90 degrees.
    pub(crate) fn overturn_tan(&self, downhill: DVec2) -> Option<f64> {
        let u = self.b - self.a;
        let ur = u.cross(self.cg - self.a);
        // Tipping when the axis, the centre of gravity and gravity are
        // coplanar: sin(a) det[u, r, D] = cos(a) det[u, r, N].
        let num = ur.z;
        let den = ur.dot(DVec3::new(downhill.x, downhill.y, 0.0));
        let t = num / den;
        (den != 0.0 && t > 0.0 && t.is_finite()).then_some(t)
    }
}

/// The rigid configuration with the axle against its stop on one side.
///
/// The vehicle then rests on three contacts, so its body is rolled relative
/// to the ground. Its support is expressed in a ground frame of that
/// configuration: origin at the downhill rear contact, x along the body's
/// longitudinal axis projected on the ground, z the ground's normal. The
/// ground, and so gravity relative to it, is the same plane as before: a
/// gravity given in the stance's ground frame (x along `longitudinal`) is
/// the same vector in this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AtStop {
    side: EdgeSide,
    /// The downhill rear contact, which stays where it was on the ground.
    origin: DVec2,
    /// The stance's longitudinal axis, along which this frame's x lies.
    longitudinal: DVec2,
    /// The support there, in that frame; `None` when the centre of gravity
    /// is already outside it, so that reaching the stop means tipping over.
    pub(crate) ground: Option<GroundEdges>,
}

impl AtStop {
    /// Gravity in this configuration's frame, from the stance's ground frame.
    #[inline]
    pub(crate) fn gravity(&self, g: DVec3) -> DVec3 {
        let xy = g.truncate();
        DVec3::new(
            xy.dot(self.longitudinal),
            xy.dot(perp(self.longitudinal)),
            g.z,
        )
    }
}

/// The free-axle tipping axes and the configurations at the stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PivotSupport {
    axes: [InclinedAxis; 4],
    count: usize,
    pub(crate) stops: Option<[AtStop; 4]>,
}

/// End of a contact segment farthest along `dir` (from `from`).
fn outer(s: &Segment, dir: DVec2) -> DVec2 {
    if s.a.dot(dir) >= s.b.dot(dir) {
        s.a
    } else {
        s.b
    }
}

fn lift(p: DVec2) -> DVec3 {
    DVec3::new(p.x, p.y, 0.0)
}

impl PivotSupport {
    pub(crate) fn new(stance: &Stance, pivot: &Pivot) -> Result<Self, StabilityError> {
        if !pivot.point_m.is_finite() || !(pivot.point_m.z > 0.0) {
            return Err(StabilityError::NotFinite(
                "pivot point (it must be above the ground)",
            ));
        }
        let l = stance.longitudinal;
        let left = perp(l);
        let c = &stance.contacts;
        let rear = [lift(outer(&c[0], left)), lift(outer(&c[1], -left))];
        let front = [lift(outer(&c[2], left)), lift(outer(&c[3], -left))];
        // The part behind the joint carries what the front part does not.
        let total = pivot.total_mass_kg;
        let (m_f, cg_f) = (pivot.front.mass_kg, pivot.front.cg_m);
        let m_r = total - m_f;
        if !(m_r > 0.0 && m_f >= 0.0 && total.is_finite()) {
            return Err(StabilityError::NotFinite("mass split at the roll joint"));
        }
        let cg_r = (stance.cg_m * total - cg_f * m_f) / m_r;
        let rear_part = if m_f > 0.0 {
            RollPart::Rear
        } else {
            RollPart::Whole
        };
        let j = pivot.point_m;
        let blank = InclinedAxis::new(rear[0], j, cg_r, EdgeSide::Left, rear_part)?;
        let mut axes = [blank; 4];
        axes[1] = InclinedAxis::new(rear[1], j, cg_r, EdgeSide::Right, rear_part)?;
        let mut count = 2;
        if m_f > 0.0 {
            axes[2] = InclinedAxis::new(front[0], j, cg_f, EdgeSide::Left, RollPart::Front)?;
            axes[3] = InclinedAxis::new(front[1], j, cg_f, EdgeSide::Right, RollPart::Front)?;
            count = 4;
        }
        let stops = pivot.stop_rad.map(|stop| {
            let axis3 = DVec3::new(pivot.axis.x, pivot.axis.y, 0.0);
            let rear_set = Part3 {
                contacts: rear,
                mass_kg: m_r,
                cg_m: cg_r,
            };
            let front_set = Part3 {
                contacts: front,
                mass_kg: m_f,
                cg_m: cg_f,
            };
            let at = |k: usize| {
                // Axes 0, 1: the rear part tips, left or right; 2, 3: the front part.
                let (tipping, other) = if k < 2 {
                    (&rear_set, &front_set)
                } else {
                    (&front_set, &rear_set)
                };
                at_stop(stance, j, axis3, stop, k % 2, tipping, other)
            };
            [at(0), at(1), at(2), at(3)]
        });
        Ok(Self { axes, count, stops })
    }

    /// The axes in use.
    pub(crate) fn axes(&self) -> &[InclinedAxis] {
        &self.axes[..self.count]
    }

    /// Offer the axes through the joint to the lateral minimum. Each part
    /// tips about its own axes under its own weight: forces at the joint
    /// have no moment about an axis through it.
    #[inline]
    pub(crate) fn scan(&self, g: DVec3, roll: &mut Best) {
        for (i, ax) in self.axes().iter().enumerate() {
            let p = project(ax.cg, g);
            let margin = margin_vectors(ax.rw, ax.rz, g.dot(ax.w), g.dot(ax.z));
            roll.offer(ax.distance_m(p, g), ax.d0_m, ax.side, Some(i), margin);
        }
    }

    /// The measures with the joint at its stop after axis `axis` gave way,
    /// if there is a stop and the vehicle can rest against it.
    pub(crate) fn at_stop(
        &self,
        axis: usize,
        g: DVec3,
    ) -> Option<Result<Stability, StabilityError>> {
        let stop = &self.stops.as_ref()?[axis];
        let ground = stop.ground.as_ref()?;
        let mut r = match ground.evaluate(stop.gravity(g), SupportPhase::AxleAtStop(stop.side)) {
            Ok(r) => r,
            Err(e) => return Some(Err(e)),
        };
        r.roll_part = self.axes[axis].part;
        let p = r.projected_cg_m;
        let l = stop.longitudinal;
        r.projected_cg_m = stop.origin + l * p.x + perp(l) * p.y;
        Some(Ok(r))
    }
}

/// One part on either side of the joint: its outer contacts (left, right),
/// mass and centre of gravity.
struct Part3 {
    contacts: [DVec3; 2],
    mass_kg: f64,
    cg_m: DVec3,
}

/// The configuration with the joint at its stop: the `tipping` part has
/// rolled toward side `i` (0 left, 1 right) relative to the `other` by the
/// stop angle about the joint axis; the vehicle, now rigid, rests on the
/// tipping part's downhill contact and both of the other part's contacts.
fn at_stop(
    stance: &Stance,
    j: DVec3,
    axis: DVec3,
    stop_rad: f64,
    i: usize,
    tipping: &Part3,
    other: &Part3,
) -> AtStop {
    // Rolling toward the left lowers the left side: a negative turn about
    // the forward axis (a positive one raises +y).
    let theta = if i == 0 { -stop_rad } else { stop_rad };
    let (s, c) = libm::sincos(theta);
    let rot =
        |v: DVec3| j + (v - j) * c + axis.cross(v - j) * s + axis * (axis.dot(v - j) * (1.0 - c));
    let a = rot(tipping.contacts[i]);
    let near = other.contacts[i];
    let far = other.contacts[1 - i];
    let m = tipping.mass_kg + other.mass_kg;
    let cg3 = (rot(tipping.cg_m) * tipping.mass_kg + other.cg_m * other.mass_kg) / m;
    let mut z = (near - a).cross(far - a).normalize();
    if z.z < 0.0 {
        z = -z;
    }
    let l3 = DVec3::new(stance.longitudinal.x, stance.longitudinal.y, 0.0);
    let x = (l3 - z * l3.dot(z)).normalize();
    let y = z.cross(x);
    let side = if i == 0 {
        EdgeSide::Left
    } else {
        EdgeSide::Right
    };
    let to = |q: DVec3| {
        let d = q - a;
        DVec3::new(d.dot(x), d.dot(y), d.dot(z))
    };
    let pt = |q: DVec3| {
        let p = to(q).truncate();
        Segment { a: p, b: p }
    };
    let cg = to(cg3);
    let ground = SupportPolygon::from_contacts(&[pt(a), pt(a), pt(near), pt(far)])
        .ok()
        .filter(|_| cg.z > 0.0)
        .and_then(|poly| GroundEdges::new(&poly, cg, DVec2::X, |_| true).ok());
    AtStop {
        side,
        origin: a.truncate(),
        longitudinal: stance.longitudinal,
        ground,
    }
}
