//! The raster as a [`Ground`] in a frame laid on the terrain under the
//! vehicle.
//!
//! The statics core places the vehicle in its model frame (rear axle
//! centre at the origin on the ground, x forward) and its measures take the
//! frame's z axis as the ground's normal. So a placement at a site of the
//! DEM with a heading gets a frame of its own: a plane is fitted by least
//! squares to the terrain under the ends of the tyres' contact segments
//! (where the core's contacts are), its normal is the frame's z, the
//! heading projected onto it is x, and the origin is the plane's point
//! under the site. The terrain's height in that frame at (u, v) is where the
//! line through (u, v) along z meets the bilinear surface (within a cell
//! a quadratic along the line, solved exactly; across cells Newton's
//! method on that line);
//! the normal is the surface's, turned into the frame. Gravity is turned
//! into the frame the same way, so on a plane DEM this is exactly the
//! tilted plane of `tilt`.
//!
//! World here is a local metric frame at the site: x east, y north, z up,
//! metres, the site at x = y = 0 and z the DEM's height.

use glam::{DMat3, DVec2, DVec3};
use tipover::ground::Ground;

use crate::dem::Dem;

/// A place on the DEM: a fractional cell (centres at whole numbers) and the
/// metres per column and per row there (per row negative where rows run
/// south).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Fractional column.
    pub col: f64,
    /// Fractional row.
    pub row: f64,
    /// Metres east per column.
    pub m_per_col: f64,
    /// Metres north per row.
    pub m_per_row: f64,
    /// The site's cell (`col`, `row` rounded down) and the fraction within
    /// it, kept: every lookup of the terrain around the site starts there.
    cell: (i64, i64),
    frac: (f64, f64),
}

impl Site {
    /// The site at fractional cell (col, row) of `dem`, with the metres per
    /// cell at that row (for a geographic DEM, at its latitude; within a
    /// vehicle's footprint the change of scale with latitude is below a
    /// part in a million and is left out).
    pub fn new(dem: &Dem, col: f64, row: f64) -> Self {
        let (m_per_col, m_per_row) = dem.metres_per_cell(row);
        let (c0, r0) = (col.floor(), row.floor());
        Self {
            col,
            row,
            m_per_col,
            m_per_row,
            cell: (c0 as i64, r0 as i64),
            frac: (col - c0, row - r0),
        }
    }

    /// Height and gradient (dz/dx east, dz/dy north) at world `xy`, m.
    #[inline]
    pub fn height_and_gradient(&self, dem: &Dem, xy: DVec2) -> Option<(f64, DVec2)> {
        // Offsets from the site's cell, so that the numbers do not depend on
        // where the raster begins.
        let (h, dc, dr) = dem.bilinear_near(
            self.cell.0,
            self.cell.1,
            self.frac.0 + xy.x / self.m_per_col,
            self.frac.1 + xy.y / self.m_per_row,
        )?;
        Some((h, DVec2::new(dc / self.m_per_col, dr / self.m_per_row)))
    }
}

/// Largest distance of the terrain from the fitted plane at the contact
/// ends below which the ground under the tyres is a plane, m: 10 um, a few
/// times the deflection of the core's rigid contacts (a millionth of the
/// vehicle's size) and above the rounding of heights stored as f32 over a
/// relief of tens of metres. It must be that small: a rigid contact
/// segment on a crease of any depth rests on one end, which moves a
/// tipping line by half a tyre width.
pub const PLANAR_TOL_M: f64 = 1e-5;

/// The plane fitted under the contact ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FittedPlane {
    /// Height at the site, m.
    pub height_m: f64,
    /// Gradient (dz/dx east, dz/dy north).
    pub gradient: DVec2,
    /// Largest distance of the terrain at the points from the plane, m.
    pub residual_m: f64,
}

/// Fit a plane z = h + g . xy by least squares to the terrain at world
/// points `xy` (at least three, not on a line). `None` when a point has no
/// height (nodata or off the raster) or the points are degenerate.
pub fn fit_plane(dem: &Dem, site: &Site, xy: &[DVec2]) -> Option<FittedPlane> {
    let mut zs = [0.0; 16];
    if xy.len() < 3 || xy.len() > zs.len() {
        return None;
    }
    // Normal equations in (1, x, y), centred on the points' mean.
    let mean = xy.iter().copied().sum::<DVec2>() / xy.len() as f64;
    let mut a = DMat3::ZERO;
    let mut b = DVec3::ZERO;
    for (k, p) in xy.iter().enumerate() {
        let (z, _) = site.height_and_gradient(dem, *p)?;
        zs[k] = z;
        let q = *p - mean;
        let r = DVec3::new(1.0, q.x, q.y);
        a += DMat3::from_cols(r * r.x, r * r.y, r * r.z);
        b += r * z;
    }
    let det = a.determinant();
    if !(det.abs() > 1e-12 * a.x_axis.x.powi(3).max(1e-300)) {
        return None;
    }
    let c = a.inverse() * b;
    let gradient = DVec2::new(c.y, c.z);
    let height_m = c.x - gradient.dot(mean);
    let residual_m = xy
        .iter()
        .zip(zs.iter())
        .map(|(p, z)| (z - (height_m + gradient.dot(*p))).abs())
        .fold(0.0, f64::max);
    Some(FittedPlane {
        height_m,
        gradient,
        residual_m,
    })
}

/// The frame on the terrain: origin, and the local axes in world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    /// Origin in world (the plane's point at the site), m.
    pub origin_m: DVec3,
    /// Local axes as columns: x (heading along the plane), y (left), z
    /// (the plane's normal, up).
    pub axes: DMat3,
}

impl LocalFrame {
    /// The frame of `plane` with the vehicle's nose toward world yaw
    /// `yaw_rad` (anticlockwise from east, seen from above).
    pub fn new(plane: &FittedPlane, yaw_rad: f64) -> Self {
        let n = DVec3::new(-plane.gradient.x, -plane.gradient.y, 1.0).normalize();
        // The nose points along `yaw_rad` seen from above: x is the plane's
        // vector over that horizontal direction.
        let (s, c) = yaw_rad.sin_cos();
        let x = DVec3::new(c, s, plane.gradient.dot(DVec2::new(c, s))).normalize();
        let y = n.cross(x);
        Self {
            origin_m: DVec3::new(0.0, 0.0, plane.height_m),
            axes: DMat3::from_cols(x, y, n),
        }
    }

    /// A world vector in local axes.
    pub fn to_local(&self, v: DVec3) -> DVec3 {
        self.axes.transpose() * v
    }

    /// A local vector in world axes.
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        self.axes * v
    }
}

/// The DEM as a ground in a [`LocalFrame`].
#[derive(Clone, Copy, Debug)]
pub struct LocalGround<'a> {
    dem: &'a Dem,
    site: Site,
    frame: LocalFrame,
}

/// Newton steps along the frame's z before a height is given up.
const MAX_NEWTON: usize = 32;
/// Converged when the point is this close to the surface, m.
const HEIGHT_TOL_M: f64 = 1e-10;
/// Below this rise of the surface's gap along the frame's z per metre the
/// line runs nearly along the surface (over 87 degrees from its normal):
/// no height.
const MIN_SLOPE: f64 = 0.05;

impl<'a> LocalGround<'a> {
    /// The DEM around `site` in `frame`.
    pub fn new(dem: &'a Dem, site: Site, frame: LocalFrame) -> Self {
        Self { dem, site, frame }
    }

    /// Where the line through local (u, v) along z meets the terrain: the
    /// local height and the world gradient there.
    fn hit(&self, xy: DVec2) -> Option<(f64, DVec2)> {
        let ax = &self.frame.axes;
        let base = self.frame.origin_m + ax.x_axis * xy.x + ax.y_axis * xy.y;
        let z = ax.z_axis;
        self.hit_in_cell(base, z)
            .or_else(|| self.hit_by_newton(base, z))
    }

    /// [`LocalGround::hit`] by Newton's method along the line from `base`
    /// along `z`, across cells.
    fn hit_by_newton(&self, base: DVec3, z: DVec3) -> Option<(f64, DVec2)> {
        let mut t = 0.0;
        for _ in 0..MAX_NEWTON {
            let p = base + z * t;
            let (h, g) = self.site.height_and_gradient(self.dem, p.truncate())?;
            let f = p.z - h;
            let slope = z.z - g.dot(z.truncate());
            if !(slope > MIN_SLOPE) {
                // The line runs nearly along the surface (over 87 degrees
                // from the frame's normal): no height.
                return None;
            }
            let step = f / slope;
            t -= step;
            if step.abs() < HEIGHT_TOL_M {
                return Some((t, g));
            }
        }
        None
    }
}

impl LocalGround<'_> {
    /// [`LocalGround::hit`] where the line meets the surface within the
    /// cell under `base`: along the line the bilinear surface is a
    /// quadratic in t, solved exactly. `None` where the meeting point is in
    /// another cell, or the line runs nearly along the surface (then
    /// Newton's method across cells decides).
    #[inline]
    fn hit_in_cell(&self, base: DVec3, z: DVec3) -> Option<(f64, DVec2)> {
        let site = &self.site;
        let u0 = site.frac.0 + base.x / site.m_per_col;
        let v0 = site.frac.1 + base.y / site.m_per_row;
        let cell = self.dem.cell_near(site.cell.0, site.cell.1, u0, v0)?;
        let [h00, h10, h01, h11] = cell.rel_m;
        // h = base + h00 + a fx + b fy + c fx fy, with fx and fy linear in t.
        let (a, b, c) = (h10 - h00, h01 - h00, h00 - h10 - h01 + h11);
        let (du, dv) = (z.x / site.m_per_col, z.y / site.m_per_row);
        let (fx0, fy0) = (cell.fx, cell.fy);
        let h0 = cell.base_m + (h00 + a * fx0 + b * fy0 + c * fx0 * fy0);
        // f(t) = line's z - surface's = q0 + q1 t + q2 t^2, rising (q1 is
        // the slope Newton's method asks for).
        let q0 = base.z - h0;
        let q1 = z.z - (a + c * fy0) * du - (b + c * fx0) * dv;
        let q2 = -c * du * dv;
        let disc = q1 * q1 - 4.0 * q2 * q0;
        if !(q1 > MIN_SLOPE && disc >= 0.0) {
            return None;
        }
        // The root nearer the start, without cancellation.
        let t = -2.0 * q0 / (q1 + disc.sqrt());
        let (fx, fy) = (fx0 + du * t, fy0 + dv * t);
        if !((0.0..=1.0).contains(&fx) && (0.0..=1.0).contains(&fy)) {
            return None;
        }
        let g = DVec2::new((a + c * fy) / site.m_per_col, (b + c * fx) / site.m_per_row);
        (z.z - g.dot(z.truncate()) > MIN_SLOPE).then_some((t, g))
    }
}

impl Ground for LocalGround<'_> {
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        self.hit(xy).map(|(t, _)| t)
    }
    fn normal(&self, xy: DVec2) -> Option<DVec3> {
        self.height_and_normal(xy).map(|(_, n)| n)
    }
    fn height_and_normal(&self, xy: DVec2) -> Option<(f64, DVec3)> {
        let (t, g) = self.hit(xy)?;
        let n = DVec3::new(-g.x, -g.y, 1.0).normalize();
        Some((t, self.frame.to_local(n)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::{Crs, Georef};

    fn plane_dem(gx: f64, gy: f64) -> Dem {
        let (cols, rows) = (11, 11);
        let h: Vec<f64> = (0..cols * rows)
            .map(|k| {
                let (c, r) = ((k % cols) as f64, (k / cols) as f64);
                // Rows run south: north = -row.
                10.0 + gx * c - gy * r
            })
            .collect();
        let g = Georef {
            x0: 0.0,
            y0: 0.0,
            dx: 1.0,
            dy: -1.0,
            crs: Crs::UnknownMetres,
            geokeys: None,
        };
        Dem::from_heights("plane", cols, rows, &h, g).unwrap()
    }

    #[test]
    fn on_a_plane_the_local_ground_is_flat_and_level() {
        let dem = plane_dem(0.3, -0.2);
        let site = Site::new(&dem, 5.0, 5.0);
        let pts = [
            DVec2::new(1.0, 1.0),
            DVec2::new(-1.0, 1.0),
            DVec2::new(1.0, -1.0),
            DVec2::new(-1.0, -1.2),
        ];
        let plane = fit_plane(&dem, &site, &pts).unwrap();
        assert!((plane.gradient - DVec2::new(0.3, -0.2)).length() < 1e-6);
        assert!(plane.residual_m < 1e-5);
        let frame = LocalFrame::new(&plane, 0.7);
        let g = LocalGround::new(&dem, site, frame);
        for p in [DVec2::new(0.5, 0.2), DVec2::new(-1.5, 2.0)] {
            assert!(g.height_m(p).unwrap().abs() < 1e-5);
            assert!((g.normal(p).unwrap() - DVec3::Z).length() < 1e-6);
        }
        // The heading is the frame's x, seen from above.
        let x = frame.axes.x_axis.truncate().normalize();
        assert!((x - DVec2::new(0.7f64.cos(), 0.7f64.sin())).length() < 1e-12);
    }

    /// Within a cell the line meets the bilinear surface where Newton's
    /// method (an independent route: the surface's height and gradient
    /// looked up point by point) finds it, and the gradient there is the
    /// surface's. A rough surface (cells of 0.5 m with 10 cm bumps) under
    /// a frame tilted 0.3 rad, at a grid of points, most of them within a
    /// cell and some across cell borders.
    #[test]
    fn the_line_meets_a_cell_where_newton_finds_it() {
        let (cols, rows) = (21, 21);
        let h: Vec<f64> = (0..cols * rows)
            .map(|k| {
                let (c, r) = ((k % cols) as f64, (k / cols) as f64);
                0.2 * c + 0.1 * ((1.7 * c).sin() * (2.3 * r).cos())
            })
            .collect();
        let g = Georef {
            x0: 0.0,
            y0: 0.0,
            dx: 0.5,
            dy: -0.5,
            crs: Crs::UnknownMetres,
            geokeys: None,
        };
        let dem = Dem::from_heights("bumps", cols, rows, &h, g).unwrap();
        let site = Site::new(&dem, 10.3, 9.6);
        let plane = FittedPlane {
            height_m: dem.bilinear(10.3, 9.6).unwrap().0,
            gradient: DVec2::new(0.3, 0.1),
            residual_m: 0.0,
        };
        let ground = LocalGround::new(&dem, site, LocalFrame::new(&plane, 0.4));
        let (mut in_cell, mut across) = (0, 0);
        for i in -8..=8 {
            for j in -8..=8 {
                let xy = DVec2::new(0.37 * i as f64, 0.29 * j as f64);
                let ax = &ground.frame.axes;
                let base = ground.frame.origin_m + ax.x_axis * xy.x + ax.y_axis * xy.y;
                let newton = ground.hit_by_newton(base, ax.z_axis).unwrap();
                match ground.hit_in_cell(base, ax.z_axis) {
                    Some((t, grad)) => {
                        in_cell += 1;
                        // Newton stops within 1e-10 m; its gradient is the
                        // one before its last step (of 1e-10 m or less).
                        assert!((t - newton.0).abs() < 1e-9, "{xy}: {t} {}", newton.0);
                        assert!((grad - newton.1).length() < 1e-8, "{xy}");
                        // On the surface, with its gradient there.
                        let p = base + ax.z_axis * t;
                        let (hh, gg) = site.height_and_gradient(&dem, p.truncate()).unwrap();
                        assert!((p.z - hh).abs() < 1e-12, "{xy}");
                        assert!((grad - gg).length() < 1e-12, "{xy}");
                    }
                    None => across += 1,
                }
                assert_eq!(
                    ground.hit(xy),
                    ground.hit_in_cell(base, ax.z_axis).or(Some(newton))
                );
            }
        }
        assert!(in_cell > 200 && across > 10, "{in_cell} {across}");
    }
}
