//! What the terrain commands (`path`, `riskmap`, `report --dem`) share: the
//! elevation model and the vehicle read with their names in errors, a
//! path's analysis and its profile figure.

use std::path::Path;

use anyhow::{Context, Result};
use tipover::file::VehicleFile;
use tipover_app::terrain::{terrain_vehicle, PathRequest};
use tipover_terrain::dem::Dem;
use tipover_terrain::path::{analyse, PathInput, PathResult};
use tipover_terrain::placement::{PlaceError, TerrainVehicle};

/// The DEM in `path`, with its name in errors.
pub fn load_dem(path: &Path) -> Result<Dem> {
    Ok(tipover_terrain::read_dem(
        path,
        tipover_terrain::geotiff::ReadOptions::DEFAULT,
    )?)
}

/// The vehicle ready for terrain, with the file named in errors and a
/// note on stderr when its rigid tyres get the stiff default on uneven
/// ground.
pub fn load_vehicle(path: &Path) -> Result<(VehicleFile, TerrainVehicle)> {
    let file = tipover_app::vehicle::load(path)?;
    let (tv, note) = terrain_vehicle(&file).with_context(|| {
        format!(
            "{}: the vehicle cannot be placed on terrain",
            path.display()
        )
    })?;
    if let Some(n) = note {
        eprintln!("note: {}: {n}", path.display());
    }
    Ok((file, tv))
}

/// Read the path in `path` and analyse it.
pub fn analysed(
    dem: &Dem,
    tv: &TerrainVehicle,
    path: &Path,
    request: &PathRequest,
) -> Result<(PathInput, PathResult)> {
    let input = tipover_terrain::path::read(path)?;
    let res = analyse(dem, tv, &input, &request.options)?;
    Ok((input, res))
}

/// The profile figure of a path.
pub fn profile(title: &str, res: &PathResult, danger_si: f64) -> Result<tipover_plot::PathProfile> {
    let d: Vec<f64> = res.samples.iter().map(|s| s.distance_m).collect();
    let roll = res
        .samples
        .iter()
        .map(|s| s.result.as_ref().ok().map(|st| st.si_roll))
        .collect();
    let pitch = res
        .samples
        .iter()
        .map(|s| s.result.as_ref().ok().map(|st| st.si_pitch))
        .collect();
    let tips = res
        .samples
        .iter()
        .filter(|s| matches!(s.result, Err(PlaceError::NoEquilibrium { .. })))
        .map(|s| s.distance_m)
        .collect();
    let intervals = res.intervals.iter().map(|i| (i.start_m, i.end_m)).collect();
    Ok(tipover_plot::PathProfile::new(
        title, d, roll, pitch, tips, intervals, danger_si,
    )?)
}
