//! Terrain: the risk map of a block of heights given as a numpy array: the per-cell
//! evaluation of `tipover riskmap` (tipover-terrain's `evaluate_cell`), so
//! that a map larger than one machine can be computed tile by tile (with
//! `dask.array.map_overlap`, see examples/python/riskmap_dask.py).

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use tipover_app::terrain::{self, RiskmapRequest, MAX_BLOCK_CELLS};
use tipover_terrain::dem::DemBuilder;
use tipover_terrain::placement::TerrainVehicle;
use tipover_terrain::riskmap::{evaluate_cell, Warm};
use tipover_terrain::{Crs, Georef};

use crate::{real, real_array, refused, value_error, Real, Vehicle};

fn terrain_vehicle(vehicle: &Vehicle) -> PyResult<TerrainVehicle> {
    tipover_app::terrain::terrain_vehicle(&vehicle.file)
        .map(|(tv, _)| tv)
        .map_err(|e| value_error(format!("vehicle: {e}")))
}

/// How many cells a block needs around it so that every cell's vehicle
/// (at all headings) stands on heights inside the block: the depth for
/// `dask.array.map_overlap`. cell_size in m.
#[pyfunction]
pub(crate) fn riskmap_depth(vehicle: &Vehicle, cell_size: Real) -> PyResult<usize> {
    let cell_size = terrain::cell_size(cell_size.0).map_err(refused)?;
    Ok(terrain::block_depth(&terrain_vehicle(vehicle)?, cell_size))
}

/// The risk map of a block of a projected elevation model: `heights` is a
/// 2-D array (rows, columns; row 0 north; m; NaN nodata) on square cells of
/// `cell_size` m. The vehicle's rear axle centre is put at each cell's
/// centre, at `headings` headings from east anticlockwise, and optionally
/// driving a turn of `turn_radius` m at `speed` m/s either way.
///
/// Returns a dict of arrays shaped like `heights`: `margin_deg` (the
/// smallest tilt margin over the headings, float64, deg), `bearing_deg`
/// (the heading where it occurs, anticlockwise from east), `si_min` (the
/// smallest SI, percent) and `status` (int8: 0 stands, 1 cannot stand,
/// 2 no data, 3 held by friction, 4 no answer from the statics core), as
/// the bands of `tipover riskmap`. A cell's numbers depend only on the
/// heights within `riskmap_depth` cells of it, bit for bit, so a map
/// computed block by block with that overlap equals the whole one.
#[pyfunction]
#[pyo3(signature = (vehicle, heights, cell_size, headings = 24, speed = Real(0.0), turn_radius = None))]
pub(crate) fn riskmap_block<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    heights: &Bound<'py, PyAny>,
    cell_size: Real,
    headings: usize,
    speed: Real,
    turn_radius: Option<Real>,
) -> PyResult<Bound<'py, PyDict>> {
    let cell_size = terrain::cell_size(cell_size.0).map_err(refused)?;
    let options = RiskmapRequest::new(headings, speed.0, real(turn_radius))
        .map_err(refused)?
        .options;
    let arr = real_array(heights, "heights")?;
    if arr.ndim() != 2 {
        return Err(value_error(format!(
            "heights: a 2-D array (rows, columns) is needed, this has {} dimensions",
            arr.ndim()
        )));
    }
    let (rows, cols) = (arr.shape()[0], arr.shape()[1]);
    if rows < 2 || cols < 2 || rows.saturating_mul(cols) > MAX_BLOCK_CELLS {
        return Err(value_error(format!(
            "heights: {rows} x {cols} cells; a block needs 2 x 2 to {MAX_BLOCK_CELLS} cells"
        )));
    }
    let values: Vec<f64> = arr.readonly().as_slice()?.to_vec();
    let tv = terrain_vehicle(vehicle)?;
    let cells: Vec<[f64; 4]> = py.detach(|| {
        // Heights stored relative to 0 m, so that every block of a raster
        // stores the same numbers.
        let mut b = DemBuilder::new(cols, rows, 1.0).with_base(0.0);
        for (k, &h) in values.iter().enumerate() {
            b.set(k % cols, k / cols, Some(h));
        }
        let georef = Georef {
            x0: 0.0,
            y0: 0.0,
            dx: cell_size,
            dy: -cell_size,
            crs: Crs::UnknownMetres,
            geokeys: None,
        };
        let Ok(dem) = b.finish("heights", georef, None) else {
            return vec![[f64::NAN, f64::NAN, f64::NAN, 2.0]; rows * cols];
        };
        (0..rows * cols)
            .into_par_iter()
            .map(|k| {
                let c = evaluate_cell(
                    &dem,
                    &tv,
                    k % cols,
                    k / cols,
                    &options,
                    &mut Warm::new(&options),
                );
                [
                    (c.margin_rad as f64).to_degrees(),
                    (c.yaw_rad as f64).to_degrees(),
                    c.si_min as f64,
                    c.status as u8 as f64,
                ]
            })
            .collect()
    });
    let band = |i: usize| {
        Array2::from_shape_fn((rows, cols), |(r, c)| cells[r * cols + c][i]).into_pyarray(py)
    };
    let d = PyDict::new(py);
    d.set_item("margin_deg", band(0))?;
    d.set_item("bearing_deg", band(1))?;
    d.set_item("si_min", band(2))?;
    d.set_item(
        "status",
        Array2::from_shape_fn((rows, cols), |(r, c)| cells[r * cols + c][3] as i8).into_pyarray(py),
    )?;
    Ok(d)
}

/// Names of the bands of [`riskmap_block`].
const BANDS: [&str; 4] = ["margin_deg", "bearing_deg", "si_min", "status"];

fn check_band(band: &str) -> PyResult<()> {
    if BANDS.contains(&band) {
        Ok(())
    } else {
        Err(value_error(format!(
            "band = {band:?}: must be one of {}",
            BANDS.join(", ")
        )))
    }
}

/// One band of [`riskmap_block`] (`band`: margin_deg, bearing_deg, si_min
/// or status): the function that `riskmap_dask` maps over the blocks.
#[pyfunction]
#[pyo3(signature = (vehicle, heights, cell_size, headings = 24, speed = Real(0.0), turn_radius = None, band = "margin_deg"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn riskmap_band<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    heights: &Bound<'py, PyAny>,
    cell_size: Real,
    headings: usize,
    speed: Real,
    turn_radius: Option<Real>,
    band: &str,
) -> PyResult<Bound<'py, PyAny>> {
    check_band(band)?;
    let d = riskmap_block(
        py,
        vehicle,
        heights,
        cell_size,
        headings,
        speed,
        turn_radius,
    )?;
    Ok(d.get_item(band)?.expect("every band is set"))
}

/// One band of the risk map of a `dask.array` of heights (rows, columns;
/// row 0 north; m; NaN nodata; square cells of `cell_size` m), computed
/// block by block with `dask.array.map_overlap`, each block with
/// [`riskmap_depth`] cells of its neighbours around it (nothing beyond
/// the raster's edges, where the surface extends as on the whole map). Lazy: call `.compute()`, on a `dask.distributed` cluster if one
/// is running. The result equals `riskmap_block` on the whole array, bit for
/// bit.
#[pyfunction]
#[pyo3(signature = (vehicle, heights, cell_size, headings = 24, speed = Real(0.0), turn_radius = None, band = "margin_deg"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn riskmap_dask<'py>(
    py: Python<'py>,
    vehicle: Bound<'py, Vehicle>,
    heights: &Bound<'py, PyAny>,
    cell_size: Real,
    headings: usize,
    speed: Real,
    turn_radius: Option<Real>,
    band: &str,
) -> PyResult<Bound<'py, PyAny>> {
    check_band(band)?;
    RiskmapRequest::new(headings, speed.0, real(turn_radius)).map_err(refused)?;
    let depth = riskmap_depth(&vehicle.borrow(), cell_size)?;
    let da = py.import("dask.array").map_err(|e| {
        value_error(format!(
            "riskmap_dask needs dask (pip install 'dask[array]'): {e}"
        ))
    })?;
    // The module's own function, so that workers in other processes find
    // it by name when it is pickled.
    let f = py.import("tipover")?.getattr("riskmap_band")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("cell_size", cell_size.0)?;
    kwargs.set_item("headings", headings)?;
    kwargs.set_item("speed", speed.0)?;
    kwargs.set_item("turn_radius", real(turn_radius))?;
    kwargs.set_item("band", band)?;
    let part = py
        .import("functools")?
        .getattr("partial")?
        .call((f, vehicle), Some(&kwargs))?;
    let np = py.import("numpy")?;
    let dtype = if band == "status" { "int8" } else { "float64" };
    let mkw = PyDict::new(py);
    mkw.set_item("depth", depth)?;
    // No padding beyond the raster: an edge block ends where the raster
    // does, whose surface extends past it as the whole map's does.
    mkw.set_item("boundary", "none")?;
    mkw.set_item("trim", true)?;
    mkw.set_item("dtype", np.getattr(dtype)?)?;
    let heights = da.call_method1("asarray", (heights,))?;
    let heights = heights.call_method1("astype", ("float64",))?;
    da.call_method("map_overlap", (part, heights), Some(&mkw))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(riskmap_block, m)?)?;
    m.add_function(wrap_pyfunction!(riskmap_depth, m)?)?;
    m.add_function(wrap_pyfunction!(riskmap_band, m)?)?;
    m.add_function(wrap_pyfunction!(riskmap_dask, m)?)?;
    Ok(())
}
