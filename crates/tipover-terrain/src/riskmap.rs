//! The risk map: for every cell of a DEM, the vehicle placed there at a
//! number of headings; the smallest tilt margin over the headings, the
//! heading where it occurs, and the smallest SI.
//!
//! Cells are computed a band of rows at a time, the band's cells in
//! parallel (rayon), and each band is handed to a sink (the GeoTIFF writer,
//! the preview) and dropped: memory is the DEM, one band of results and
//! whatever the sink keeps, whatever the raster's size.
//!
//! [`evaluate_cell`] is the one place a cell is computed; a faster core
//! slots in under it.

use glam::DVec3;
use rayon::prelude::*;

use tipover::mechanics::State;

use crate::dem::Dem;
use crate::placement::{place_from, PlaceError, Placement, TerrainVehicle};

/// Most headings per cell.
pub const MAX_HEADINGS: usize = 360;
/// Largest speed, m/s (a tractor's top speed is about 15 m/s).
pub const MAX_SPEED_M_S: f64 = 30.0;
/// Smallest turning radius for the speed, m.
pub const MIN_TURN_RADIUS_M: f64 = 1.0;
/// Largest turning radius, m.
pub const MAX_TURN_RADIUS_M: f64 = 10_000.0;

/// What is asked of each cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiskOptions {
    /// Headings, evenly spaced from east anticlockwise, 1 to [`MAX_HEADINGS`].
    pub headings: usize,
    /// Speed, m/s, with `turn_radius_m`: driving a turn of that radius
    /// either way (the centripetal acceleration v^2 / r toward the inside,
    /// the worse side kept). Straight at constant speed adds nothing.
    pub speed_m_s: f64,
    /// Turning radius for the speed, m.
    pub turn_radius_m: Option<f64>,
}

/// Why options are refused.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum OptionsError {
    /// Headings out of range.
    #[error("headings {0}: must be 1 to {MAX_HEADINGS}")]
    Headings(usize),
    /// Speed out of range.
    #[error("speed {0} m/s: must be finite, 0 to {MAX_SPEED_M_S} m/s")]
    Speed(f64),
    /// A speed without a turn, or a radius out of range.
    #[error("a speed needs a turning radius of {MIN_TURN_RADIUS_M} to {MAX_TURN_RADIUS_M} m (driving straight at constant speed adds no acceleration)")]
    Radius,
}

impl RiskOptions {
    /// Check the options.
    pub fn check(&self) -> Result<(), OptionsError> {
        if !(1..=MAX_HEADINGS).contains(&self.headings) {
            return Err(OptionsError::Headings(self.headings));
        }
        if !(self.speed_m_s.is_finite() && (0.0..=MAX_SPEED_M_S).contains(&self.speed_m_s)) {
            return Err(OptionsError::Speed(self.speed_m_s));
        }
        if self.speed_m_s > 0.0
            && !self
                .turn_radius_m
                .is_some_and(|r| (MIN_TURN_RADIUS_M..=MAX_TURN_RADIUS_M).contains(&r))
        {
            return Err(OptionsError::Radius);
        }
        Ok(())
    }
}

/// What a cell's vehicle does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum CellStatus {
    /// It stands at every heading: the margin and SI are given.
    Stands = 0,
    /// At some heading it has no equilibrium (tips over or rolls away), or
    /// a negative margin.
    CannotStand = 1,
    /// A tyre at some heading is over nodata or off the raster.
    NoData = 2,
    /// A free joint held by friction alone: no friction-free answer.
    HeldByFriction = 3,
    /// The core found an equilibrium but no tipping mode of some class,
    /// or a measure that is not a finite number: no answer.
    NoAnswer = 4,
}

/// One cell of the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellRisk {
    /// Smallest tilt margin over the headings (roll and pitch), rad; NaN
    /// where there is no data or no equilibrium (negative where the closed
    /// forms of a rigid vehicle on a plane give it past a tipping line).
    pub margin_rad: f32,
    /// Heading of that margin, anticlockwise from east, rad; NaN unless it stands.
    pub yaw_rad: f32,
    /// Smallest SI over the headings, percent; NaN unless it stands.
    pub si_min: f32,
    /// What the vehicle does.
    pub status: CellStatus,
}

impl CellRisk {
    const fn only(status: CellStatus) -> Self {
        Self {
            margin_rad: f32::NAN,
            yaw_rad: f32::NAN,
            si_min: f32::NAN,
            status,
        }
    }
}

/// Warm starts for [`evaluate_cell`]: the last state reached at each
/// heading and turn (a neighbouring cell's).
#[derive(Clone, Debug)]
pub struct Warm {
    states: Vec<Option<State>>,
}

impl Warm {
    /// No warm starts yet, for `options`' headings and turns.
    pub fn new(options: &RiskOptions) -> Self {
        Self {
            states: vec![None; options.headings * 2],
        }
    }
}

/// The one function that computes a cell: the vehicle's rear axle centre
/// at the cell's centre, at each heading (and with a speed in a turn
/// either way), each placement started from `warm`'s state at that
/// heading (a neighbouring cell's) and leaving its own there. Everything a
/// risk map computes goes through here.
pub fn evaluate_cell(
    dem: &Dem,
    tv: &TerrainVehicle,
    col: usize,
    row: usize,
    options: &RiskOptions,
    warm: &mut Warm,
) -> CellRisk {
    if dem.height_m(col, row).is_none() {
        return CellRisk::only(CellStatus::NoData);
    }
    let mut best = CellRisk {
        margin_rad: f32::INFINITY,
        yaw_rad: f32::NAN,
        si_min: f32::INFINITY,
        status: CellStatus::Stands,
    };
    let a = match options.turn_radius_m {
        Some(r) if options.speed_m_s > 0.0 => options.speed_m_s * options.speed_m_s / r,
        _ => 0.0,
    };
    let turns: &[f64] = if a > 0.0 { &[1.0, -1.0] } else { &[0.0] };
    if warm.states.len() < options.headings * 2 {
        *warm = Warm::new(options);
    }
    for k in 0..options.headings {
        let yaw = std::f64::consts::TAU * k as f64 / options.headings as f64;
        let (s, c) = yaw.sin_cos();
        for (t, &side) in turns.iter().enumerate() {
            // Toward the inside of the turn: left (+) or right (-) of the heading.
            let accel = DVec3::new(-s, c, 0.0) * (a * side);
            let p = Placement {
                col: col as f64,
                row: row as f64,
                yaw_rad: yaw,
                accel_m_s2: accel,
            };
            let slot = &mut warm.states[2 * k + t];
            let (r, reached) = place_from(dem, tv, &p, false, slot.as_ref());
            *slot = reached;
            match r {
                Ok(st) => {
                    let m = st.margin_rad();
                    if (m as f32) < best.margin_rad {
                        best.margin_rad = m as f32;
                        best.yaw_rad = yaw as f32;
                    }
                    best.si_min = best.si_min.min(st.si_min() as f32);
                }
                Err(PlaceError::NoGround) => return CellRisk::only(CellStatus::NoData),
                Err(PlaceError::HeldByFriction) => {
                    return CellRisk::only(CellStatus::HeldByFriction)
                }
                Err(PlaceError::NoMode(_)) => return CellRisk::only(CellStatus::NoAnswer),
                Err(_) => return CellRisk::only(CellStatus::CannotStand),
            }
        }
    }
    if best.margin_rad < 0.0 {
        // Past a tipping line (the closed forms give the negative margin;
        // the core has no equilibrium there at all).
        best.status = CellStatus::CannotStand;
    }
    best
}

/// Rows per band by default: a band of a 20000-column raster is then
/// 64 x 20000 cells of 16 bytes, 20 MB.
pub const BAND_ROWS: usize = 64;

/// The map of `dem`, a band of `band_rows` rows at a time: each band's
/// rows in parallel (each row's cells in order, each from its
/// neighbour's equilibrium), then `sink(first_row, cells)` (row-major, the
/// band's rows), then `progress(cells done so far)`. Stops at the first
/// error of the sink.
pub fn run<E>(
    dem: &Dem,
    tv: &TerrainVehicle,
    options: &RiskOptions,
    band_rows: usize,
    mut sink: impl FnMut(usize, &[CellRisk]) -> Result<(), E>,
    mut progress: impl FnMut(u64),
) -> Result<(), E> {
    let (cols, rows) = (dem.cols(), dem.rows());
    let band_rows = band_rows.max(1);
    let mut band = Vec::with_capacity(band_rows * cols);
    let mut done = 0u64;
    for r0 in (0..rows).step_by(band_rows) {
        let r1 = (r0 + band_rows).min(rows);
        band.clear();
        let rows_done: Vec<Vec<CellRisk>> = (r0..r1)
            .into_par_iter()
            .map(|r| {
                let mut warm = Warm::new(options);
                (0..cols)
                    .map(|c| evaluate_cell(dem, tv, c, r, options, &mut warm))
                    .collect()
            })
            .collect();
        for row in rows_done {
            band.extend(row);
        }
        sink(r0, &band)?;
        done += band.len() as u64;
        progress(done);
    }
    Ok(())
}

/// The map at every `stride`-th cell of every `stride`-th row (a coarse
/// view of a large DEM, each cell computed exactly as [`run`] does):
/// (columns, rows, cells row-major).
pub fn sample(
    dem: &Dem,
    tv: &TerrainVehicle,
    options: &RiskOptions,
    stride: usize,
) -> (usize, usize, Vec<CellRisk>) {
    let stride = stride.max(1);
    let (cols, rows) = (dem.cols().div_ceil(stride), dem.rows().div_ceil(stride));
    let cells = (0..cols * rows)
        .into_par_iter()
        .map(|k| {
            let mut warm = Warm::new(options);
            evaluate_cell(
                dem,
                tv,
                (k % cols) * stride,
                (k / cols) * stride,
                options,
                &mut warm,
            )
        })
        .collect();
    (cols, rows, cells)
}
