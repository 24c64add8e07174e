//! The parts of the `tipover` command line that tests and fuzz targets call
//! directly: the bounded CSV reader of `tipover monitor`.

pub mod stream;
