//! Real terrain for tipover: elevation models read from GeoTIFF and ESRI
//! ASCII grids, a tractor placed on them at a position and heading, and the
//! two studies built on that: the analysis of a path and the risk map.
//!
//! The physics is the core's (`tipover`): this crate turns a raster into a
//! [`tipover::ground::Ground`] in the vehicle's model frame, hands it to the
//! core's equilibrium solver and reads the loads and measures the core gives.
//! It depends on the core, never the reverse; the core stays `no_std` and
//! free of file formats.
//!
//! Units are SI inside (m, rad, s); degrees only in what the CLI prints.
//!
//! - [`dem`]: the elevation model in memory (heights, georeferencing, nodata,
//!   metres per cell, every size bounded).
//! - [`geodesy`]: metres per degree on the WGS84 ellipsoid, and the UTM
//!   projection.
//! - [`iso8601`]: GPX times.
//! - [`geotiff`], [`asc`]: readers; [`geotiff_write`]: the risk map's writer.
//! - [`surface`]: the raster as a ground in a frame laid on the terrain
//!   under the vehicle.
//! - [`placement`]: a vehicle at (x, y, heading) on a DEM: its equilibrium
//!   and its measures from the core.
//! - [`path`]: path files (CSV, GPX), curvature and speed, danger intervals.
//! - [`riskmap`]: the smallest margin over headings per cell, in tiles.

#![deny(missing_docs)]

pub mod asc;
pub mod dem;
pub mod geodesy;
pub mod geotiff;
pub mod geotiff_write;
pub mod iso8601;
pub mod path;
pub mod placement;
pub mod riskmap;
pub mod surface;

pub use dem::{Crs, Dem, DemError, Georef};

/// Read an elevation model: an ESRI ASCII grid when the name ends in
/// `.asc`, a GeoTIFF otherwise.
pub fn read_dem(path: &std::path::Path, options: geotiff::ReadOptions) -> Result<Dem, DemError> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("asc"))
    {
        asc::read(path, options)
    } else {
        geotiff::read(path, options)
    }
}

/// Hillshade of cell (col, row), 0 (dark) to 1 (lit): light from the
/// north-west, 45 degrees up (the cartographic convention); 0.5 where the
/// neighbours are nodata.
pub fn hillshade(dem: &Dem, col: usize, row: usize) -> f32 {
    let (mx, my) = dem.metres_per_cell(row as f64);
    let h = |c: usize, r: usize| dem.height_m(c, r);
    let (c0, c1) = (col.saturating_sub(1), (col + 1).min(dem.cols() - 1));
    let (r0, r1) = (row.saturating_sub(1), (row + 1).min(dem.rows() - 1));
    let (Some(w), Some(e), Some(n), Some(s)) = (h(c0, row), h(c1, row), h(col, r0), h(col, r1))
    else {
        return 0.5;
    };
    let dzdx = (e - w) / ((c1 - c0).max(1) as f64 * mx);
    // Rows run along my (negative when they run south): d/dnorth.
    let dzdy = (s - n) / ((r1 - r0).max(1) as f64 * my);
    let normal = glam::DVec3::new(-dzdx, -dzdy, 1.0).normalize();
    let light = glam::DVec3::new(-1.0, 1.0, 2f64.sqrt()).normalize();
    normal.dot(light).clamp(0.0, 1.0) as f32
}
