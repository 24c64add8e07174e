//! The ground surfaces: a flat plane, a tilting platform with plates, a
//! height field (bicubic, continuously differentiable), an obstacle on a
//! base ground.

use glam::DVec2;

use super::{Ground, Plane, Surface};

/// The plane z = 0 of its own frame. A sloped plane is this plane under a
/// tilted gravity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Flat;

impl Ground for Flat {
    #[inline]
    fn surface(&self, _xy: DVec2) -> Option<Surface> {
        Some(Surface::planar(0.0, DVec2::ZERO))
    }
    fn plane(&self) -> Option<Plane> {
        Some(Plane {
            height_m: 0.0,
            gradient: DVec2::ZERO,
        })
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
    fn surface(&self, xy: DVec2) -> Option<Surface> {
        Some(Surface::planar(
            self.plates_m[self.quadrant(xy)],
            DVec2::ZERO,
        ))
    }
    /// Plates all of one height are a plane at that height.
    fn plane(&self) -> Option<Plane> {
        let h = self.plates_m[0];
        self.plates_m
            .iter()
            .all(|p| p.to_bits() == h.to_bits())
            .then_some(Plane {
                height_m: h,
                gradient: DVec2::ZERO,
            })
    }
}

/// A regular grid of heights, interpolated by Catmull-Rom cubic
/// convolution in each direction (Keys 1981, a = -1/2): the surface passes
/// through every node, its gradient is continuous across cell borders (no
/// crease at the nodes), and a quadratic surface is reproduced exactly.
/// Node (i, j) is at `origin_m + (i dx, j dy)`; heights are row-major with
/// i fastest. Beyond the outer nodes the grid is extended linearly.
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

/// Catmull-Rom weights of the four nodes around a fraction `t` of a cell
/// (nodes -1, 0, 1, 2), with their first, second and third derivatives in
/// `t`.
pub fn catmull_rom(t: f64) -> [[f64; 4]; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        [
            0.5 * (-t + 2.0 * t2 - t3),
            0.5 * (2.0 - 5.0 * t2 + 3.0 * t3),
            0.5 * (t + 4.0 * t2 - 3.0 * t3),
            0.5 * (-t2 + t3),
        ],
        [
            0.5 * (-1.0 + 4.0 * t - 3.0 * t2),
            0.5 * (-10.0 * t + 9.0 * t2),
            0.5 * (1.0 + 8.0 * t - 9.0 * t2),
            0.5 * (-2.0 * t + 3.0 * t2),
        ],
        [
            0.5 * (4.0 - 6.0 * t),
            0.5 * (-10.0 + 18.0 * t),
            0.5 * (8.0 - 18.0 * t),
            0.5 * (-2.0 + 6.0 * t),
        ],
        [-3.0, 9.0, -9.0, 3.0],
    ]
}

/// The Catmull-Rom surface over a 4 x 4 block of heights `h[j][i]`
/// (nodes -1..=2 of a cell in each direction) at fractions `fx`, `fy` of
/// the cell, for cells of `cell_m`: height, gradient and curvature.
pub fn bicubic(h: &[[f64; 4]; 4], fx: f64, fy: f64, cell_m: DVec2) -> Surface {
    let (wx, wy) = (catmull_rom(fx), catmull_rom(fy));
    // Heights relative to the cell's first node, so that the slopes and
    // curvatures do not carry the rounding of the altitude.
    let base = h[1][1];
    // Along x first: each row's value and its derivatives in x.
    let mut r = [[0.0; 4]; 4];
    for (j, row) in h.iter().enumerate() {
        for d in 0..4 {
            r[d][j] = (0..4).map(|i| wx[d][i] * (row[i] - base)).sum();
        }
    }
    let along_y = |v: &[f64; 4], d: usize| (0..4).map(|j| wy[d][j] * v[j]).sum::<f64>();
    let (ix, iy) = (1.0 / cell_m.x, 1.0 / cell_m.y);
    Surface {
        height_m: base + along_y(&r[0], 0),
        gradient: DVec2::new(along_y(&r[1], 0) * ix, along_y(&r[0], 1) * iy),
        curvature: [
            along_y(&r[2], 0) * ix * ix,
            along_y(&r[1], 1) * ix * iy,
            along_y(&r[0], 2) * iy * iy,
        ],
        third: [
            along_y(&r[3], 0) * ix * ix * ix,
            along_y(&r[2], 1) * ix * ix * iy,
            along_y(&r[1], 2) * ix * iy * iy,
            along_y(&r[0], 3) * iy * iy * iy,
        ],
    }
}

/// The height alone of [`bicubic`]'s surface (a fifth of its work).
pub fn bicubic_height(h: &[[f64; 4]; 4], fx: f64, fy: f64) -> f64 {
    // The weights of the values alone (catmull_rom's first row).
    let weights = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        [
            0.5 * (-t + 2.0 * t2 - t3),
            0.5 * (2.0 - 5.0 * t2 + 3.0 * t3),
            0.5 * (t + 4.0 * t2 - 3.0 * t3),
            0.5 * (-t2 + t3),
        ]
    };
    let (wx, wy) = (weights(fx), weights(fy));
    let base = h[1][1];
    let mut z = 0.0;
    for (row, w) in h.iter().zip(wy) {
        let r: f64 = row.iter().zip(wx).map(|(v, a)| a * (v - base)).sum();
        z += w * r;
    }
    base + z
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

    /// The height of node (i, j), the grid extended linearly by one node
    /// beyond its edges.
    fn node(&self, i: isize, j: isize) -> f64 {
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let at = |i: isize, j: isize| self.heights_m[(j * nx + i) as usize];
        let clamp = |i: isize, n: isize| i.clamp(0, n - 1);
        let (ci, cj) = (clamp(i, nx), clamp(j, ny));
        let mut h = at(ci, cj);
        if i != ci {
            let inner = if i < 0 { 1 } else { nx - 2 };
            h += h - at(inner, cj);
        }
        if j != cj {
            let inner = if j < 0 { 1 } else { ny - 2 };
            h += at(clamp(i, nx), cj) - at(clamp(i, nx), inner);
        }
        h
    }
}

impl Ground for HeightField<'_> {
    fn surface(&self, xy: DVec2) -> Option<Surface> {
        let (i, j, fx, fy) = self.locate(xy)?;
        let mut h = [[0.0; 4]; 4];
        for (b, row) in h.iter_mut().enumerate() {
            for (a, v) in row.iter_mut().enumerate() {
                *v = self.node(i as isize + a as isize - 1, j as isize + b as isize - 1);
            }
        }
        Some(bicubic(&h, fx, fy, self.cell_m))
    }
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        let (i, j, fx, fy) = self.locate(xy)?;
        let mut h = [[0.0; 4]; 4];
        for (b, row) in h.iter_mut().enumerate() {
            for (a, v) in row.iter_mut().enumerate() {
                *v = self.node(i as isize + a as isize - 1, j as isize + b as isize - 1);
            }
        }
        Some(bicubic_height(&h, fx, fy))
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
    /// Height added at `xy`, its gradient and curvature.
    fn rise(&self, xy: DVec2) -> Surface {
        let d = (xy - self.centre_m) / self.half_size_m;
        if !(d.x.abs() <= 1.0 && d.y.abs() <= 1.0) {
            return Surface::planar(0.0, DVec2::ZERO);
        }
        match self.shape {
            ObstacleShape::Block => Surface::planar(self.height_m, DVec2::ZERO),
            ObstacleShape::Bump => {
                let pi = core::f64::consts::PI;
                let (hx, hy) = (self.half_size_m.x, self.half_size_m.y);
                let (sx, cx) = libm::sincos(pi * d.x);
                let (sy, cy) = libm::sincos(pi * d.y);
                // Each factor 0.5 (1 + cos(pi u)) and its derivatives.
                let (fx, fy) = (0.5 * (1.0 + cx), 0.5 * (1.0 + cy));
                let (dfx, dfy) = (-0.5 * pi * sx / hx, -0.5 * pi * sy / hy);
                let (ddfx, ddfy) = (
                    -0.5 * pi * pi * cx / (hx * hx),
                    -0.5 * pi * pi * cy / (hy * hy),
                );
                let (d3x, d3y) = (
                    0.5 * pi * pi * pi * sx / (hx * hx * hx),
                    0.5 * pi * pi * pi * sy / (hy * hy * hy),
                );
                let h = self.height_m;
                Surface {
                    height_m: h * fx * fy,
                    gradient: DVec2::new(h * dfx * fy, h * fx * dfy),
                    curvature: [h * ddfx * fy, h * dfx * dfy, h * fx * ddfy],
                    third: [h * d3x * fy, h * ddfx * dfy, h * dfx * ddfy, h * fx * d3y],
                }
            }
        }
    }
}

impl<G: Ground> Ground for Obstacle<G> {
    fn surface(&self, xy: DVec2) -> Option<Surface> {
        let b = self.base.surface(xy)?;
        let r = self.rise(xy);
        Some(Surface {
            height_m: b.height_m + r.height_m,
            gradient: b.gradient + r.gradient,
            curvature: core::array::from_fn(|k| b.curvature[k] + r.curvature[k]),
            third: core::array::from_fn(|k| b.third[k] + r.third[k]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// z = 0.1 x - 0.2 y + 0.03 x^2 - 0.02 x y + 0.05 y^2 on 2 m cells:
    /// cubic convolution reproduces a quadratic exactly (away from the
    /// edges, where the grid is extended linearly), gradient and
    /// curvature included.
    #[test]
    fn the_height_field_reproduces_a_quadratic_surface() {
        let q = |x: f64, y: f64| 0.1 * x - 0.2 * y + 0.03 * x * x - 0.02 * x * y + 0.05 * y * y;
        let n = 9;
        let h: Vec<f64> = (0..n * n)
            .map(|k| q(2.0 * (k % n) as f64, 2.0 * (k / n) as f64))
            .collect();
        let f = HeightField::new(DVec2::ZERO, DVec2::splat(2.0), n, n, &h).unwrap();
        for p in [
            DVec2::new(5.3, 6.7),
            DVec2::new(8.0, 8.0),
            DVec2::new(3.99, 10.01),
        ] {
            let s = f.surface(p).unwrap();
            assert!((s.height_m - q(p.x, p.y)).abs() < 1e-12, "{p}");
            let g = DVec2::new(0.1 + 0.06 * p.x - 0.02 * p.y, -0.2 - 0.02 * p.x + 0.1 * p.y);
            assert!((s.gradient - g).length() < 1e-12, "{p}");
            let c = [0.06, -0.02, 0.1];
            for (k, (got, want)) in s.curvature.iter().zip(c).enumerate() {
                assert!((got - want).abs() < 1e-12, "{p} {k}");
            }
        }
        assert!(f.height_m(DVec2::new(-0.1, 0.0)).is_none());
        assert!(f.height_m(DVec2::new(16.0, 16.0)).is_some());
    }

    /// On rough heights the surface and its gradient are continuous across
    /// a cell border (no crease), and the gradient and curvature are the
    /// derivatives of the height.
    #[test]
    fn the_height_field_is_smooth_across_cells() {
        let n = 8;
        let h: Vec<f64> = (0..n * n)
            .map(|k| ((k * 7919) % 13) as f64 * 0.1 - ((k * 104729) % 7) as f64 * 0.05)
            .collect();
        let f = HeightField::new(DVec2::ZERO, DVec2::splat(1.5), n, n, &h).unwrap();
        let border = 3.0 * 1.5;
        for y in [2.2, 4.9, 7.1] {
            let (a, b) = (
                f.surface(DVec2::new(border - 1e-9, y)).unwrap(),
                f.surface(DVec2::new(border + 1e-9, y)).unwrap(),
            );
            assert!((a.height_m - b.height_m).abs() < 1e-8);
            assert!((a.gradient - b.gradient).length() < 1e-7, "{y}");
        }
        let p = DVec2::new(4.1, 5.3);
        let e = 1e-5;
        let s = f.surface(p).unwrap();
        let sx = |d: f64| f.surface(p + DVec2::X * d).unwrap();
        let sy = |d: f64| f.surface(p + DVec2::Y * d).unwrap();
        let gx = (sx(e).height_m - sx(-e).height_m) / (2.0 * e);
        let gy = (sy(e).height_m - sy(-e).height_m) / (2.0 * e);
        assert!((s.gradient - DVec2::new(gx, gy)).length() < 1e-7);
        let cxx = (sx(e).gradient.x - sx(-e).gradient.x) / (2.0 * e);
        let cxy = (sy(e).gradient.x - sy(-e).gradient.x) / (2.0 * e);
        let cyy = (sy(e).gradient.y - sy(-e).gradient.y) / (2.0 * e);
        for (got, want) in s.curvature.iter().zip([cxx, cxy, cyy]) {
            assert!((got - want).abs() < 1e-6, "{got} {want}");
        }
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
    fn the_height_alone_is_the_surface_s() {
        let h = [
            [0.3, 1.2, -0.4, 2.0],
            [4000.1, 4000.7, 3999.2, 4001.0],
            [-1.0, 0.0, 1.0, 2.5],
            [0.2, 0.1, 0.9, -0.6],
        ];
        for (fx, fy) in [(0.0, 0.0), (0.3, 0.8), (1.0, 0.5), (0.77, 0.01)] {
            let full = bicubic(&h, fx, fy, DVec2::new(2.0, 3.0)).height_m;
            let alone = bicubic_height(&h, fx, fy);
            assert!(
                (full - alone).abs() <= 1e-12 * full.abs().max(1.0),
                "{fx} {fy}"
            );
        }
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
        assert!((n - glam::DVec3::new(-dx, -dy, 1.0).normalize()).length() < 1e-8);
        assert!((b.height_m(DVec2::ZERO).unwrap() - 0.1).abs() < 1e-15);
    }
}
