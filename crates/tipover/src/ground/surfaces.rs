//! The ground surfaces: a flat plane, a tilting platform with plates, a
//! height field (bilinear), an obstacle on a base ground.

use glam::{DVec2, DVec3};

use super::Ground;
use crate::geometry::math::sqrt;

/// The plane z = 0 of its own frame. A sloped plane is this plane under a
/// tilted gravity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Flat;

impl Ground for Flat {
    #[inline]
    fn height_m(&self, _xy: DVec2) -> Option<f64> {
        Some(0.0)
    }
    #[inline]
    fn normal(&self, _xy: DVec2) -> Option<DVec3> {
        Some(DVec3::Z)
    }
    fn is_flat(&self) -> bool {
        true
    }
}

/// A tilting test platform in its own frame (z up from its deck), with four
/// plates, one under each wheel: the deck is divided into quadrants about
/// `centre_m` along the vehicle's axes (`forward`, unit), and each quadrant
/// is raised by its plate's offset. The tilt itself is the gravity turned
/// in this frame (see [`crate::scenarios::platform`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Platform {
    centre_m: DVec2,
    forward: DVec2,
    /// Plate heights, m: rear left, rear right, front left, front right.
    plates_m: [f64; 4],
}

/// A platform that cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PlatformError {
    /// A plate offset is not finite or beyond the limit.
    #[error("plate {index} offset {offset_m} m must be finite and within +-{limit_m} m")]
    PlateOutOfRange {
        /// Which plate (rear left, rear right, front left, front right: 0..4).
        index: usize,
        /// The offset given, m.
        offset_m: f64,
        /// The limit, m.
        limit_m: f64,
    },
    /// The centre or direction is not finite, or the direction is zero.
    #[error("the platform's centre and forward direction must be finite, the direction non-zero")]
    BadFrame,
}

/// Largest plate offset, m: a test plate is a block under a wheel.
pub const MAX_PLATE_OFFSET_M: f64 = 1.0;

impl Platform {
    /// A platform with plates `plates_m` (rear left, rear right, front
    /// left, front right) about `centre_m`, quadrants along `forward`.
    pub fn new(centre_m: DVec2, forward: DVec2, plates_m: [f64; 4]) -> Result<Self, PlatformError> {
        if !(centre_m.is_finite() && forward.is_finite() && forward.length() > 0.0) {
            return Err(PlatformError::BadFrame);
        }
        for (index, &offset_m) in plates_m.iter().enumerate() {
            if !(offset_m.is_finite() && offset_m.abs() <= MAX_PLATE_OFFSET_M) {
                return Err(PlatformError::PlateOutOfRange {
                    index,
                    offset_m,
                    limit_m: MAX_PLATE_OFFSET_M,
                });
            }
        }
        Ok(Self {
            centre_m,
            forward: forward.normalize(),
            plates_m,
        })
    }

    fn quadrant(&self, xy: DVec2) -> usize {
        let d = xy - self.centre_m;
        let ahead = d.dot(self.forward) >= 0.0;
        let left = crate::geometry::math::cross(self.forward, d) >= 0.0;
        match (ahead, left) {
            (false, true) => 0,
            (false, false) => 1,
            (true, true) => 2,
            (true, false) => 3,
        }
    }
}

impl Ground for Platform {
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        Some(self.plates_m[self.quadrant(xy)])
    }
    fn normal(&self, _xy: DVec2) -> Option<DVec3> {
        Some(DVec3::Z)
    }
    fn is_flat(&self) -> bool {
        self.plates_m.iter().all(|p| *p == 0.0)
    }
}

/// A regular grid of heights, bilinear between the nodes. Node (i, j) is at
/// `origin_m + (i dx, j dy)`; heights are row-major with i fastest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightField<'a> {
    origin_m: DVec2,
    cell_m: DVec2,
    nx: usize,
    ny: usize,
    heights_m: &'a [f64],
}

/// A height field that cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum HeightFieldError {
    /// Fewer than 2 x 2 nodes, or a length that does not match.
    #[error("a height field needs at least 2 x 2 nodes and nx * ny heights (nx {nx}, ny {ny}, {len} heights)")]
    Size {
        /// Nodes along x.
        nx: usize,
        /// Nodes along y.
        ny: usize,
        /// Heights given.
        len: usize,
    },
    /// Cell sizes not finite and positive, or origin not finite.
    #[error("the cell sizes must be positive and finite and the origin finite")]
    Cell,
    /// A height that is not finite.
    #[error("height {index} is not finite: nodata must be kept out of the field")]
    Height {
        /// Index of the height.
        index: usize,
    },
}

impl<'a> HeightField<'a> {
    /// A field of `nx` by `ny` nodes.
    pub fn new(
        origin_m: DVec2,
        cell_m: DVec2,
        nx: usize,
        ny: usize,
        heights_m: &'a [f64],
    ) -> Result<Self, HeightFieldError> {
        if nx < 2 || ny < 2 || nx.checked_mul(ny) != Some(heights_m.len()) {
            return Err(HeightFieldError::Size {
                nx,
                ny,
                len: heights_m.len(),
            });
        }
        if !(origin_m.is_finite() && cell_m.is_finite() && cell_m.x > 0.0 && cell_m.y > 0.0) {
            return Err(HeightFieldError::Cell);
        }
        if let Some(index) = heights_m.iter().position(|h| !h.is_finite()) {
            return Err(HeightFieldError::Height { index });
        }
        Ok(Self {
            origin_m,
            cell_m,
            nx,
            ny,
            heights_m,
        })
    }

    /// Cell, fractions within it; `None` outside the field.
    fn locate(&self, xy: DVec2) -> Option<(usize, usize, f64, f64)> {
        let u = (xy - self.origin_m) / self.cell_m;
        let (mx, my) = ((self.nx - 1) as f64, (self.ny - 1) as f64);
        if !(u.x >= 0.0 && u.y >= 0.0 && u.x <= mx && u.y <= my) {
            return None;
        }
        let i = (libm::floor(u.x) as usize).min(self.nx - 2);
        let j = (libm::floor(u.y) as usize).min(self.ny - 2);
        Some((i, j, u.x - i as f64, u.y - j as f64))
    }

    fn node(&self, i: usize, j: usize) -> f64 {
        self.heights_m[j * self.nx + i]
    }

    /// Height and its gradient (dz/dx, dz/dy) at `xy`.
    pub fn height_and_gradient(&self, xy: DVec2) -> Option<(f64, DVec2)> {
        let (i, j, fx, fy) = self.locate(xy)?;
        let (h00, h10, h01, h11) = (
            self.node(i, j),
            self.node(i + 1, j),
            self.node(i, j + 1),
            self.node(i + 1, j + 1),
        );
        let h = h00 * (1.0 - fx) * (1.0 - fy)
            + h10 * fx * (1.0 - fy)
            + h01 * (1.0 - fx) * fy
            + h11 * fx * fy;
        let dx = ((h10 - h00) * (1.0 - fy) + (h11 - h01) * fy) / self.cell_m.x;
        let dy = ((h01 - h00) * (1.0 - fx) + (h11 - h10) * fx) / self.cell_m.y;
        Some((h, DVec2::new(dx, dy)))
    }
}

fn normal_of_gradient(g: DVec2) -> DVec3 {
    let n = DVec3::new(-g.x, -g.y, 1.0);
    n / sqrt(n.length_squared())
}

impl Ground for HeightField<'_> {
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        self.height_and_gradient(xy).map(|(h, _)| h)
    }
    fn normal(&self, xy: DVec2) -> Option<DVec3> {
        self.height_and_gradient(xy)
            .map(|(_, g)| normal_of_gradient(g))
    }
    fn height_and_normal(&self, xy: DVec2) -> Option<(f64, DVec3)> {
        self.height_and_gradient(xy)
            .map(|(h, g)| (h, normal_of_gradient(g)))
    }
}

/// The shape of an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObstacleShape {
    /// A block with vertical sides and a flat top (a step where it is long).
    Block,
    /// A smooth bump: a raised cosine in both directions, its top at the centre.
    Bump,
}

/// An obstacle on a base ground: a rectangle (centre, half sizes along x
/// and y of the ground's frame) raised by `height_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle<G> {
    /// The ground underneath.
    pub base: G,
    /// Centre of the obstacle, m.
    pub centre_m: DVec2,
    /// Half its length along x and y, m.
    pub half_size_m: DVec2,
    /// Its height above the base, m.
    pub height_m: f64,
    /// Block or bump.
    pub shape: ObstacleShape,
}

impl<G: Ground> Obstacle<G> {
    /// Height added at `xy` and its gradient.
    fn rise(&self, xy: DVec2) -> (f64, DVec2) {
        let d = (xy - self.centre_m) / self.half_size_m;
        if !(d.x.abs() <= 1.0 && d.y.abs() <= 1.0) {
            return (0.0, DVec2::ZERO);
        }
        match self.shape {
            ObstacleShape::Block => (self.height_m, DVec2::ZERO),
            ObstacleShape::Bump => {
                let pi = core::f64::consts::PI;
                let (cx, cy) = (
                    0.5 * (1.0 + libm::cos(pi * d.x)),
                    0.5 * (1.0 + libm::cos(pi * d.y)),
                );
                let (dcx, dcy) = (
                    -0.5 * pi * libm::sin(pi * d.x) / self.half_size_m.x,
                    -0.5 * pi * libm::sin(pi * d.y) / self.half_size_m.y,
                );
                (
                    self.height_m * cx * cy,
                    DVec2::new(self.height_m * dcx * cy, self.height_m * cx * dcy),
                )
            }
        }
    }
}

impl<G: Ground> Ground for Obstacle<G> {
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        Some(self.base.height_m(xy)? + self.rise(xy).0)
    }
    fn normal(&self, xy: DVec2) -> Option<DVec3> {
        let n = self.base.normal(xy)?;
        let (_, g) = self.rise(xy);
        if g == DVec2::ZERO {
            return Some(n);
        }
        // Gradient of the base from its normal, plus the obstacle's.
        let base = DVec2::new(-n.x / n.z, -n.y / n.z);
        Some(normal_of_gradient(base + g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_field_reproduces_a_plane_and_its_normal() {
        // z = 0.1 x - 0.2 y on a 3 x 3 grid of 2 m cells.
        let mut h = [0.0; 9];
        for j in 0..3 {
            for i in 0..3 {
                h[j * 3 + i] = 0.1 * (2.0 * i as f64) - 0.2 * (2.0 * j as f64);
            }
        }
        let f = HeightField::new(DVec2::ZERO, DVec2::splat(2.0), 3, 3, &h).unwrap();
        let p = DVec2::new(1.3, 2.7);
        assert!((f.height_m(p).unwrap() - (0.13 - 0.54)).abs() < 1e-12);
        let n = f.normal(p).unwrap();
        let want = DVec3::new(-0.1, 0.2, 1.0).normalize();
        assert!((n - want).length() < 1e-12);
        assert!(f.height_m(DVec2::new(-0.1, 0.0)).is_none());
        assert!(f.height_m(DVec2::new(4.0, 4.0)).is_some());
    }

    #[test]
    fn bad_fields_are_errors() {
        let h = [0.0; 4];
        assert!(HeightField::new(DVec2::ZERO, DVec2::ONE, 2, 3, &h).is_err());
        assert!(HeightField::new(DVec2::ZERO, DVec2::ZERO, 2, 2, &h).is_err());
        let nan = [0.0, f64::NAN, 0.0, 0.0];
        assert!(HeightField::new(DVec2::ZERO, DVec2::ONE, 2, 2, &nan).is_err());
    }

    #[test]
    fn platform_plates_are_quadrants_about_the_centre() {
        let p = Platform::new(DVec2::new(0.6, 0.0), DVec2::X, [0.01, 0.02, 0.03, 0.04]).unwrap();
        assert_eq!(p.height_m(DVec2::new(0.0, 0.4)), Some(0.01));
        assert_eq!(p.height_m(DVec2::new(0.0, -0.4)), Some(0.02));
        assert_eq!(p.height_m(DVec2::new(1.2, 0.3)), Some(0.03));
        assert_eq!(p.height_m(DVec2::new(1.2, -0.3)), Some(0.04));
        assert!(Platform::new(DVec2::ZERO, DVec2::X, [2.0, 0.0, 0.0, 0.0]).is_err());
    }

    #[test]
    fn bump_normal_matches_the_slope_of_its_height() {
        let b = Obstacle {
            base: Flat,
            centre_m: DVec2::ZERO,
            half_size_m: DVec2::new(0.5, 1.0),
            height_m: 0.1,
            shape: ObstacleShape::Bump,
        };
        let p = DVec2::new(0.2, -0.3);
        let e = 1e-6;
        let dx = (b.height_m(p + DVec2::X * e).unwrap() - b.height_m(p - DVec2::X * e).unwrap())
            / (2.0 * e);
        let dy = (b.height_m(p + DVec2::Y * e).unwrap() - b.height_m(p - DVec2::Y * e).unwrap())
            / (2.0 * e);
        let n = b.normal(p).unwrap();
        assert!((n - DVec3::new(-dx, -dy, 1.0).normalize()).length() < 1e-8);
        assert!((b.height_m(DVec2::ZERO).unwrap() - 0.1).abs() < 1e-15);
    }
}
