//! `tipover riskmap`: for every cell of an elevation model, the tractor
//! placed there at each of N headings; the smallest tilt margin over the
//! headings, the heading where it occurs and the smallest SI, written as a
//! GeoTIFF with the input's georeferencing, and a PNG picture.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use tipover_plot::{RiskCell, RiskMapPicture, MAX_PICTURE_CELLS};
use tipover_terrain::dem::Dem;
use tipover_terrain::geotiff_write::{write_bands, WriteError, NODATA};
use tipover_terrain::placement::TerrainVehicle;
use tipover_terrain::riskmap::{run as run_map, CellRisk, CellStatus, RiskOptions, BAND_ROWS};

use tipover_app::terrain::{bearing_deg, scale_deg, RiskmapRequest};

use crate::args::{refused, VehicleArg};
use crate::progress::Progress;
use crate::terrain::{load_dem, load_vehicle};

/// A rollover-risk map of a DEM for a tractor.
///
/// For each cell the vehicle's rear axle centre is put at the cell's
/// centre and its nose toward each of --headings directions (evenly spaced,
/// seen from above); its equilibrium on the terrain and its measures come
/// from the statics core (for a rigid vehicle where the ground under the
/// tyres is a plane, the closed forms). With --speed and --turn-radius the
/// vehicle also turns both ways at that speed (centripetal acceleration).
///
/// The GeoTIFF (--output) has the input's georeferencing and four f32
/// bands: 1 min_margin_deg (the smallest tilt margin, roll or pitch, over
/// the headings), 2 bearing_deg (where it occurs, clockwise from grid
/// north), 3 min_si_pct (the smallest SI_roll or SI_pitch), 4 status (0
/// stands at every heading, 1 cannot stand: tips or rolls away at some
/// heading, or a negative margin; 2 no data under the vehicle at some
/// heading or off the raster; 3 held by friction: no friction-free
/// answer; 4 no answer from the core: an equilibrium without a tipping
/// mode of some class, or a measure that is not a number). Bands 1-3 are nodata (-9999)
/// where the status is 2, 3 or 4, and where the core finds no equilibrium.
///
/// Memory: the DEM (4 bytes a cell), one band of 64 rows of results (16
/// bytes a cell) and the picture (at most 2000 x 2000 cells, each the
/// worst of its block of cells). Cells are computed in parallel on every
/// core; a progress bar shows on a terminal.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// Elevation model: GeoTIFF (single band) or ESRI ASCII grid (.asc), at most 500 M cells.
    #[arg(long)]
    dem: PathBuf,
    /// The GeoTIFF to write (four bands, see above).
    #[arg(long)]
    output: PathBuf,
    /// Headings per cell, 1 to 360.
    #[arg(long, default_value_t = 24)]
    headings: usize,
    /// Speed, m/s (0 to 30); needs --turn-radius.
    #[arg(long, default_value_t = 0.0)]
    speed: f64,
    /// Turning radius with --speed, m (1 to 10000).
    #[arg(long)]
    turn_radius: Option<f64>,
    /// The picture (PNG). Default: the output's name with .png.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Top of the picture's colour scale, degrees of margin (1 to 90).
    #[arg(long, default_value_t = 30.0)]
    scale_deg: f64,
}

/// The picture's accumulator: each picture cell keeps the worst of its block.
struct Preview {
    step: usize,
    cols: usize,
    rows: usize,
    cells: Vec<RiskCell>,
}

impl Preview {
    /// A preview of `dem`, at most [`MAX_PICTURE_CELLS`] a side.
    fn new(dem: &Dem) -> Self {
        let step = dem
            .cols()
            .max(dem.rows())
            .div_ceil(MAX_PICTURE_CELLS)
            .max(1);
        let (cols, rows) = (dem.cols().div_ceil(step), dem.rows().div_ceil(step));
        Self {
            step,
            cols,
            rows,
            cells: vec![RiskCell::NoData(0.5); cols * rows],
        }
    }

    fn rank(c: &RiskCell) -> (u8, f32) {
        match c {
            RiskCell::CannotStand => (3, 0.0),
            RiskCell::HeldByFriction => (2, 0.0),
            RiskCell::Margin(m, _) => (1, -m),
            RiskCell::NoData(_) => (0, 0.0),
        }
    }

    /// Take a band of cells starting at `row0`.
    fn add(&mut self, dem: &Dem, row0: usize, band: &[CellRisk]) {
        let cols = dem.cols();
        for (k, c) in band.iter().enumerate() {
            let (col, row) = (k % cols, row0 + k / cols);
            let shade = tipover_terrain::hillshade(dem, col, row);
            let cell = match c.status {
                CellStatus::Stands => RiskCell::Margin(c.margin_rad.to_degrees(), shade),
                CellStatus::CannotStand => RiskCell::CannotStand,
                CellStatus::HeldByFriction | CellStatus::NoAnswer => RiskCell::HeldByFriction,
                CellStatus::NoData => RiskCell::NoData(shade),
            };
            let slot = &mut self.cells[(row / self.step) * self.cols + col / self.step];
            let first_of_block = col % self.step == 0 && row % self.step == 0;
            if first_of_block || Self::rank(&cell) > Self::rank(slot) {
                *slot = cell;
            }
        }
    }

    /// The picture.
    fn picture(self, title: String, dem: &Dem, scale_deg: f64) -> Result<RiskMapPicture> {
        let (mx, _) = dem.metres_per_cell(dem.rows() as f64 / 2.0);
        Ok(RiskMapPicture::new(
            title,
            self.cols,
            self.rows,
            self.cells,
            mx.abs() * self.step as f64,
            scale_deg,
        )?)
    }
}

/// Counts of the statuses and the lowest margin.
#[derive(Debug, Default)]
struct Summary {
    counts: [u64; 5],
    lowest: Option<(f32, usize, usize, f32)>,
}

impl Summary {
    fn add(&mut self, cols: usize, row0: usize, band: &[CellRisk]) {
        for (k, c) in band.iter().enumerate() {
            self.counts[c.status as usize] += 1;
            if c.status == CellStatus::Stands && self.lowest.is_none_or(|l| c.margin_rad < l.0) {
                self.lowest = Some((c.margin_rad, k % cols, row0 + k / cols, c.yaw_rad));
            }
        }
    }
}

/// Run the map of `dem` into `output` (and the picture).
fn make(
    dem: &Dem,
    tv: &TerrainVehicle,
    options: &RiskOptions,
    output: Option<&Path>,
    title: String,
    scale_deg: f64,
) -> Result<(Summary, RiskMapPicture)> {
    options.check().context("risk map options")?;
    let total = (dem.cols() * dem.rows()) as u64;
    let mut progress = Progress::stderr("riskmap", total);
    let mut preview = Preview::new(dem);
    let mut summary = Summary::default();
    let cols = dem.cols();
    let mut band_of = |row0: usize, band: &[CellRisk]| {
        preview.add(dem, row0, band);
        summary.add(cols, row0, band);
        let mut s = Vec::with_capacity(band.len() * 4);
        for c in band {
            let nd = |x: f32| if x.is_finite() { x } else { NODATA };
            let yaw = c.yaw_rad;
            s.extend([
                nd(c.margin_rad.to_degrees()),
                nd(if yaw.is_finite() {
                    bearing_deg(yaw as f64) as f32
                } else {
                    f32::NAN
                }),
                nd(c.si_min),
                c.status as u8 as f32,
            ]);
        }
        s
    };
    match output {
        Some(out) => {
            write_bands(
                out,
                dem,
                &["min_margin_deg", "bearing_deg", "min_si_pct", "status"],
                BAND_ROWS,
                |emit| {
                    let mut last = 0;
                    run_map(
                        dem,
                        tv,
                        options,
                        BAND_ROWS,
                        |r0, band| emit(&band_of(r0, band)),
                        |d| {
                            progress.advance(d - last);
                            last = d;
                        },
                    )
                },
            )
            .map_err(|e: WriteError| anyhow::anyhow!(e))?;
        }
        None => {
            run_map::<WriteError>(
                dem,
                tv,
                options,
                BAND_ROWS,
                |r0, band| {
                    band_of(r0, band);
                    Ok(())
                },
                |_| {},
            )
            .map_err(|e| anyhow::anyhow!(e))?;
        }
    }
    progress.finish();
    let picture = preview.picture(title, dem, scale_deg)?;
    Ok((summary, picture))
}

pub fn run(args: &Args) -> Result<()> {
    scale_deg(args.scale_deg).map_err(refused)?;
    let options = RiskmapRequest::new(args.headings, args.speed, args.turn_radius)
        .map_err(refused)?
        .options;
    let (file, tv) = load_vehicle(&args.vehicle.vehicle)?;
    let dem = load_dem(&args.dem)?;
    let title = format!(
        "{}: smallest tilt margin over {} headings",
        file.name, args.headings
    );
    let (summary, picture) = make(
        &dem,
        &tv,
        &options,
        Some(&args.output),
        title,
        args.scale_deg,
    )?;
    let png = args
        .png
        .clone()
        .unwrap_or_else(|| args.output.with_extension("png"));
    let bytes = tipover_plot::render_png(&picture, tipover_plot::Size::MAP)
        .with_context(|| format!("drawing {}", png.display()))?;
    std::fs::write(&png, bytes).with_context(|| format!("cannot write {}", png.display()))?;
    let mut out = crate::output::open(None)?;
    writeln!(
        out,
        "{}: {} x {} cells; {}",
        dem.source,
        dem.cols(),
        dem.rows(),
        dem.scale_note()
    )?;
    writeln!(
        out,
        "cells: {} stand at every heading, {} cannot stand, {} no data under the vehicle, {} held by friction, {} no answer from the core (no tipping mode)",
        summary.counts[0], summary.counts[1], summary.counts[2], summary.counts[3], summary.counts[4]
    )?;
    if let Some((m, c, r, yaw)) = summary.lowest {
        let (x, y) = dem.grid_to_crs(c as f64, r as f64);
        writeln!(
            out,
            "lowest margin where it stands: {:.2} deg at ({x}, {y}), heading {:.0} deg from grid north",
            m.to_degrees(),
            bearing_deg(yaw as f64)
        )?;
    }
    writeln!(out, "wrote {} and {}", args.output.display(), png.display())?;
    out.flush()?;
    Ok(())
}
