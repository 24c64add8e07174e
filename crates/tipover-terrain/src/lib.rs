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
//! - [`geodesy`]: metres per degree on the WGS84 ellipsoid.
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
pub mod path;
pub mod placement;
pub mod riskmap;
pub mod surface;

pub use dem::{Crs, Dem, DemError, Georef};
