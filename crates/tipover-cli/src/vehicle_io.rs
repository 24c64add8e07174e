//! Reading vehicle files, with the file's name in every error.

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use tipover::file::{parse_vehicle, VehicleFile};

/// Read and check the vehicle in `path`.
pub fn load(path: &Path) -> Result<VehicleFile> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read vehicle file {}", path.display()))?;
    parse(&path.display().to_string(), &text)
}

/// Check the vehicle in `text`, naming it `origin` in errors.
pub fn parse(origin: &str, text: &str) -> Result<VehicleFile> {
    parse_vehicle(text).map_err(|e| anyhow!("{origin}: {e}"))
}
