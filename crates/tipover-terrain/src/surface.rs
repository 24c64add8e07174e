//! The raster as a [`Ground`] around a site (MODEL section 12).
//!
//! The frame is a local metric one at the site: x east, y north, z up,
//! metres, the site at x = y = 0, and heights relative to the site's
//! (so that the same terrain at any altitude gives the same numbers).
//! Between cell centres the surface is Catmull-Rom cubic convolution in
//! each direction (bicubic, through every height, its gradient continuous
//! across cell borders: no crease at the nodes, and a quadratic terrain is
//! reproduced exactly). A vehicle much smaller than a cell therefore stands
//! on a locally smooth surface, and on cells comparable to it sees the
//! creases the terrain's heights have, not ones the interpolation made.
//!
//! The plane fitted under a placement's contact ends gives the vehicle its
//! start (its rim plane laid on it) and the frame in which slopes are
//! reported.

use glam::{DMat3, DVec2, DVec3};
use tipover::ground::{bicubic, bicubic_height};
use tipover::ground::{Ground, Plane, Surface};
use tipover::mechanics::Config;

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
    /// The stored height the site's heights are relative to, m.
    rel_site: f64,
}

impl Site {
    /// The site at fractional cell (col, row) of `dem`, with the metres per
    /// cell at that row (for a geographic DEM, at its latitude; within a
    /// vehicle's footprint the change of scale with latitude is below a
    /// part in a million and is left out). `None` where the site's nearest
    /// cell is nodata.
    pub fn new(dem: &Dem, col: f64, row: f64) -> Option<Self> {
        let (m_per_col, m_per_row) = dem.metres_per_cell(row);
        let (c0, r0) = (col.floor(), row.floor());
        let rel_site = dem.rel_height_m(col.round() as i64, row.round() as i64)?;
        Some(Self {
            col,
            row,
            m_per_col,
            m_per_row,
            cell: (c0 as i64, r0 as i64),
            frac: (col - c0, row - r0),
            rel_site,
        })
    }

    /// The surface at `xy` (m east and north of the site), heights relative
    /// to the site's.
    #[inline]
    pub fn surface(&self, dem: &Dem, xy: DVec2) -> Option<Surface> {
        let c = self.cell_at(dem, xy)?;
        Some(bicubic(
            &c.rel_m,
            c.fx,
            c.fy,
            DVec2::new(self.m_per_col, self.m_per_row),
        ))
    }

    /// The height alone of [`Self::surface`], m.
    pub fn height_m(&self, dem: &Dem, xy: DVec2) -> Option<f64> {
        let c = self.cell_at(dem, xy)?;
        Some(bicubic_height(&c.rel_m, c.fx, c.fy))
    }

    /// The 4 x 4 nodes around `xy` and its place in their middle cell.
    fn cell_at(&self, dem: &Dem, xy: DVec2) -> Option<crate::dem::CubicCell> {
        dem.cubic_near(
            self.cell.0,
            self.cell.1,
            self.frac.0 + xy.x / self.m_per_col,
            self.frac.1 + xy.y / self.m_per_row,
            self.rel_site,
        )
    }
}

/// The DEM around a site as a [`Ground`].
#[derive(Clone, Copy, Debug)]
pub struct TerrainGround<'a> {
    dem: &'a Dem,
    site: Site,
}

impl<'a> TerrainGround<'a> {
    /// The DEM around `site`.
    pub fn new(dem: &'a Dem, site: Site) -> Self {
        Self { dem, site }
    }
}

impl Ground for TerrainGround<'_> {
    #[inline]
    fn surface(&self, xy: DVec2) -> Option<Surface> {
        self.site.surface(self.dem, xy)
    }
    fn height_m(&self, xy: DVec2) -> Option<f64> {
        self.site.height_m(self.dem, xy)
    }
}

/// The largest distance of the terrain from the plane fitted under a rigid
/// vehicle's contact ends below which that ground is taken as the plane
/// (the closed forms apply), m: 10 um, above the rounding of heights
/// stored as f32 over a relief of tens of metres.
pub const PLANAR_TOL_M: f64 = 1e-5;

/// The plane fitted under the contact ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FittedPlane {
    /// Height at the site (relative to the site's), m.
    pub height_m: f64,
    /// Gradient (dz/dx east, dz/dy north).
    pub gradient: DVec2,
    /// Largest distance of the terrain at the points from the plane, m.
    pub residual_m: f64,
}

/// Fit a plane z = h + g . xy by least squares to the terrain at world
/// points `xy` (at least three, not on a line). `None` when a point has no
/// height (nodata or off the raster) or the points are degenerate.
pub fn fit_plane(ground: &TerrainGround<'_>, xy: &[DVec2]) -> Option<FittedPlane> {
    let mut zs = [0.0; 16];
    if xy.len() < 3 || xy.len() > zs.len() {
        return None;
    }
    let mean = xy.iter().copied().sum::<DVec2>() / xy.len() as f64;
    let mut a = DMat3::ZERO;
    let mut b = DVec3::ZERO;
    for (k, p) in xy.iter().enumerate() {
        let z = ground.height_m(*p)?;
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

impl FittedPlane {
    /// The plane as the whole ground, in the site's frame: for where the
    /// terrain under a vehicle is this plane (within [`PLANAR_TOL_M`]).
    /// On it rigid contacts are rigid, as on any plane (MODEL section 10:
    /// only on uneven ground do they get the stiff default).
    pub fn ground(&self) -> PlanarGround {
        PlanarGround {
            height_m: self.height_m,
            gradient: self.gradient,
        }
    }
}

/// A plane as a [`Ground`] that says it is one ([`Ground::plane`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarGround {
    height_m: f64,
    gradient: DVec2,
}

impl Ground for PlanarGround {
    #[inline]
    fn surface(&self, xy: DVec2) -> Option<Surface> {
        Some(Surface::planar(
            self.height_m + self.gradient.dot(xy),
            self.gradient,
        ))
    }
    fn plane(&self) -> Option<Plane> {
        Some(Plane {
            height_m: self.height_m,
            gradient: self.gradient,
        })
    }
}

/// The frame on the fitted plane: origin, and the local axes in world.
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
        let c = tipover::mechanics::placement::plane_config(
            plane.height_m,
            plane.gradient,
            DVec2::new(yaw_rad.cos(), yaw_rad.sin()),
        );
        Self {
            origin_m: c.position_m,
            axes: c.rotation,
        }
    }

    /// A configuration of the vehicle relative to this frame (its rear
    /// body's pose in the frame's axes, from the frame's origin).
    pub fn relative(&self, c: &Config) -> Config {
        let t = self.axes.transpose();
        Config {
            position_m: t * (c.position_m - self.origin_m),
            rotation: t * c.rotation,
            joint_rad: c.joint_rad,
        }
    }

    /// A configuration relative to this frame ([`Self::relative`]) in world.
    pub fn from_relative(&self, c: &Config) -> Config {
        Config {
            position_m: self.origin_m + self.axes * c.position_m,
            rotation: self.axes * c.rotation,
            joint_rad: c.joint_rad,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::{Crs, Georef};

    fn dem_of(cols: usize, rows: usize, cell: f64, f: impl Fn(f64, f64) -> f64) -> Dem {
        let h: Vec<f64> = (0..cols * rows)
            .map(|k| {
                let (c, r) = ((k % cols) as f64, (k / cols) as f64);
                // Rows run south: north = -row.
                f(c * cell, -r * cell)
            })
            .collect();
        let g = Georef {
            x0: 0.0,
            y0: 0.0,
            dx: cell,
            dy: -cell,
            crs: Crs::UnknownMetres,
            geokeys: None,
        };
        Dem::from_heights("test", cols, rows, &h, g).unwrap()
    }

    #[test]
    fn on_a_plane_the_fitted_plane_is_the_plane() {
        let dem = dem_of(11, 11, 1.0, |x, y| 10.0 + 0.3 * x - 0.2 * y);
        let site = Site::new(&dem, 5.0, 5.0).unwrap();
        let ground = TerrainGround::new(&dem, site);
        let pts = [
            DVec2::new(1.0, 1.0),
            DVec2::new(-1.0, 1.0),
            DVec2::new(1.0, -1.0),
            DVec2::new(-1.0, -1.2),
        ];
        let plane = fit_plane(&ground, &pts).unwrap();
        assert!((plane.gradient - DVec2::new(0.3, -0.2)).length() < 1e-6);
        assert!(plane.residual_m < 1e-5);
        assert!(plane.height_m.abs() < 1e-5);
        // The heading is the frame's x, seen from above.
        let frame = LocalFrame::new(&plane, 0.7);
        let x = frame.axes.x_axis.truncate().normalize();
        assert!((x - DVec2::new(0.7f64.cos(), 0.7f64.sin())).length() < 1e-12);
    }

    /// Heights are relative to the site: the same terrain 4000 m higher
    /// gives the same surface, bit for bit.
    #[test]
    fn a_raised_terrain_is_the_same_ground() {
        let f = |x: f64, y: f64| 0.1 * (0.3 * x).sin() + 0.05 * y;
        let low = dem_of(21, 21, 2.0, f);
        let high = dem_of(21, 21, 2.0, |x, y| 4000.0 + f(x, y));
        let (a, b) = (
            Site::new(&low, 10.3, 9.7).unwrap(),
            Site::new(&high, 10.3, 9.7).unwrap(),
        );
        for p in [DVec2::new(0.4, -1.3), DVec2::new(-2.5, 3.0)] {
            assert_eq!(a.surface(&low, p), b.surface(&high, p));
        }
    }
}
