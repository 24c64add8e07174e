//! Integration tests of tipover-terrain (one binary).

mod common;
mod gdal;
mod hostile;
mod paths;
mod placement;
mod riskmap;
