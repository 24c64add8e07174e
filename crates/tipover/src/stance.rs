//! A vehicle standing on the ground plane: what the stability measures need.

use glam::{DVec2, DVec3};

use crate::math::unit;
use crate::support_polygon::Segment;

/// Where a vehicle stands on the plane: its reference point (the rear axle
/// centre) and the heading of its rear body, in plane coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rear axle centre, plane coordinates, m.
    pub position_m: DVec2,
    /// Heading of the (rear) body's x axis, anticlockwise from the plane's X axis, rad.
    pub heading_rad: f64,
}

impl Pose {
    /// At the origin, heading along X.
    pub const ORIGIN: Pose = Pose {
        position_m: DVec2::ZERO,
        heading_rad: 0.0,
    };

    /// Body-frame point (x forward, y left) to plane coordinates.
    #[inline]
    pub(crate) fn frame(&self) -> Frame2 {
        Frame2 {
            origin: self.position_m,
            x: unit(self.heading_rad),
        }
    }
}

/// A 2-D frame: origin and unit x axis (y is x turned anticlockwise).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame2 {
    pub origin: DVec2,
    pub x: DVec2,
}

impl Frame2 {
    #[inline]
    pub fn y(&self) -> DVec2 {
        crate::math::perp(self.x)
    }
    #[inline]
    pub fn point(&self, x: f64, y: f64) -> DVec2 {
        self.origin + self.x * x + self.y() * y
    }
}

/// Tyre contacts, system centre of gravity and longitudinal axis of a vehicle
/// placed on the plane, all in plane coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stance {
    /// Tyre contact segments: rear left, rear right, front left, front right.
    pub contacts: [Segment; 4],
    /// System centre of gravity; `z` is its height above the plane, m.
    pub cg_m: DVec3,
    /// Unit vector along the vehicle's longitudinal axis, forward: the body x
    /// axis of a conventional tractor, the chord from rear to front axle centre
    /// of an articulated one. Edges within 45 degrees of it are lateral.
    pub longitudinal: DVec2,
    /// A front axle on a longitudinal pivot, if the vehicle has one.
    pub pivot: Option<Pivot>,
    /// Liquid in tanks, if any: its centre of gravity follows the effective
    /// gravity, and `cg_m` is then the system's with the liquid at rest.
    pub liquid: Option<crate::vehicle::Liquid>,
}

/// A longitudinal roll joint between the part on the rear wheels and the
/// part on the front wheels (SPEC section 9), placed: a pivoting front axle
/// (a massless front part) or an articulated tractor's oscillating joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pivot {
    /// A point of the joint axis: plane coordinates, `z` its height above
    /// the plane, m.
    pub point_m: DVec3,
    /// Unit direction of the joint axis in the plane (the axis is parallel
    /// to the ground).
    pub axis: DVec2,
    /// The stop: the largest roll of one part relative to the other either
    /// way, rad; `None` for a joint free to any angle.
    pub stop_rad: Option<f64>,
    /// The part on the front wheels: its mass (0 for an axle) and centre of
    /// gravity. The rear part carries the rest of the stance's mass.
    pub front: Part,
    /// The stance's total mass, kg.
    pub total_mass_kg: f64,
}

/// A mass and its centre of gravity, plane coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Part {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity, m (`z` its height).
    pub cg_m: DVec3,
}
