//! Integration tests of tipover-terrain (one binary).

mod common;
mod core_defects;
mod gdal;
mod hill;
mod hostile;
mod paths;
mod placement;
mod ridge;
mod riskmap;
mod slope_rank;
