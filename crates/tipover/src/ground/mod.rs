//! Ground: what the vehicle stands on (MODEL section 10).
//!
//! [`Ground`] is anything that gives a height and an upward normal at a
//! point (x, y) of its own frame: a [`Flat`] plane, a tilting [`Platform`]
//! with plates, a [`HeightField`], an [`Obstacle`] on a base ground. The
//! statics core takes the ground in its own frame and the effective gravity
//! in that frame, so tilting a plane or a platform is turning the gravity.
//!
//! [`GroundPlane`] is the sloped plane of the circle scenario and the
//! stability map: a slope and a downhill azimuth, giving gravity in plane
//! coordinates.

mod plane;
mod surfaces;

pub use plane::{GroundError, GroundPlane};
pub use surfaces::{
    bicubic, bicubic_height, catmull_rom, Flat, HeightField, HeightFieldError, Obstacle,
    ObstacleShape, Platform, PlatformError,
};

use glam::{DVec2, DVec3};

/// The ground's surface at a point: height, slope and curvature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Height above the frame's origin, m.
    pub height_m: f64,
    /// Gradient (dz/dx, dz/dy).
    pub gradient: DVec2,
    /// Second derivatives (d2z/dx2, d2z/dxdy, d2z/dy2), 1/m.
    pub curvature: [f64; 3],
    /// Third derivatives (d3z/dx3, d3z/dx2dy, d3z/dxdy2, d3z/dy3), 1/m^2.
    pub third: [f64; 4],
}

impl Surface {
    /// A surface point of a plane: height and gradient, no curvature.
    pub fn planar(height_m: f64, gradient: DVec2) -> Self {
        Self {
            height_m,
            gradient,
            curvature: [0.0; 3],
            third: [0.0; 4],
        }
    }

    /// Unit upward normal.
    pub fn normal(&self) -> DVec3 {
        DVec3::new(-self.gradient.x, -self.gradient.y, 1.0).normalize()
    }
}

/// A plane: its height at the frame's origin and its gradient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Height at x = y = 0, m.
    pub height_m: f64,
    /// Gradient (dz/dx, dz/dy).
    pub gradient: DVec2,
}

/// A ground surface, in its own frame: height, slope and curvature at a
/// point (x, y).
///
/// `None` where the ground has no height (outside a height field): a
/// vehicle there cannot be placed. The statics core differentiates the
/// energy of the tyres on it twice, so a ground gives its curvature where
/// it has one (zero on planes and plates).
pub trait Ground {
    /// The surface at `xy`.
    fn surface(&self, xy: DVec2) -> Option<Surface>;
    /// Height of the surface above the frame's origin at `xy`, m.
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        self.surface(xy).map(|s| s.height_m)
    }
    /// Unit normal of the surface at `xy`, pointing up (z > 0).
    fn normal(&self, xy: DVec2) -> Option<DVec3> {
        self.surface(xy).map(|s| s.normal())
    }
    /// Height and normal at `xy` together.
    fn height_and_normal(&self, xy: DVec2) -> Option<(f64, DVec3)> {
        self.surface(xy).map(|s| (s.height_m, s.normal()))
    }
    /// The plane that is the whole ground, if it is one (the rigid-plane
    /// closed forms apply on it).
    fn plane(&self) -> Option<Plane> {
        None
    }
}

impl<G: Ground + ?Sized> Ground for &G {
    fn surface(&self, xy: DVec2) -> Option<Surface> {
        (**self).surface(xy)
    }
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        (**self).height_m(xy)
    }
    fn plane(&self) -> Option<Plane> {
        (**self).plane()
    }
}
