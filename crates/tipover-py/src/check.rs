//! The test-station procedures (`tipover check`, MODEL section 14):
//! `check_cog`, `check_ballast`, `check_lateral` and `check_rolling`, thin
//! bindings over `tipover_app::check`. Each returns the report as a
//! dictionary with the CLI's JSON keys (angles in degrees; numbers
//! unrounded, where the CLI rounds them to its decimals). Bad input is a
//! ValueError naming the argument, or the vehicle file's field and the
//! procedure.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use tipover_app::check::ballast::{self, BallastRequest};
use tipover_app::check::cog::{self, CogRequest, Weighed};
use tipover_app::check::lateral::{self, LateralRequest};
use tipover_app::check::rolling::{self, RollingRequest};
use tipover_app::check::{CheckError, Item, Note, Report};

use crate::{floats, real, refused, value_error, Real, Vehicle};

/// An item as a Python object.
fn object<'py>(py: Python<'py>, item: &Item) -> PyResult<Bound<'py, PyAny>> {
    Ok(match item {
        Item::Number { value, .. } => value.into_pyobject(py)?.into_any(),
        Item::Text(s) => s.into_pyobject(py)?.into_any(),
        Item::Flag(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Item::Missing => py.None().into_bound(py),
        Item::List(v) => {
            let l = PyList::empty(py);
            for x in v {
                l.append(object(py, x)?)?;
            }
            l.into_any()
        }
        Item::Record(r) => record(py, r)?.into_any(),
    })
}

fn record<'py>(py: Python<'py>, r: &[(&'static str, Item)]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in r {
        d.set_item(*k, object(py, v)?)?;
    }
    Ok(d)
}

fn report<'py>(py: Python<'py>, r: &Report) -> PyResult<Bound<'py, PyDict>> {
    record(py, &r.document(Note::for_python))
}

/// A procedure that cannot run on the vehicle, the file's field named.
fn on_vehicle(vehicle: &Vehicle) -> impl Fn(CheckError) -> PyErr + '_ {
    |e| value_error(e.for_vehicle(&vehicle.file.name, &vehicle.file))
}

/// The centre of gravity from axle weighing (`tipover check cog`): the
/// loads on level ground (`level_front_n` and `level_rear_n`, N, or
/// `level_wheels_n`: rear left, rear right, front left, front right, with
/// `front_track_m` and `rear_track_m`) and the rear axle's with the front
/// wheels lifted `raised_front_m` on blocks. Returns `forward_m` (from
/// the rear axle centre), `height_m`, `left_m` (per-wheel loads), each with
/// its `*_sd_m`, `lift_deg`, `lift_too_small`, `lift_for_max_sd_m`, the
/// clause followed, `inputs` and `notes`.
#[pyfunction]
#[pyo3(signature = (wheelbase_m, raised_front_m, raised_rear_n, loaded_radius_m, level_front_n = None, level_rear_n = None, *, front_loaded_radius_m = None, level_wheels_n = None, front_track_m = None, rear_track_m = None, scale_resolution_n = Real(0.0), lift_sd_m = Real(0.0)))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments, as the CLI's flags
fn check_cog<'py>(
    py: Python<'py>,
    wheelbase_m: Real,
    raised_front_m: Real,
    raised_rear_n: Real,
    loaded_radius_m: Real,
    level_front_n: Option<Real>,
    level_rear_n: Option<Real>,
    front_loaded_radius_m: Option<Real>,
    level_wheels_n: Option<&Bound<'py, PyAny>>,
    front_track_m: Option<Real>,
    rear_track_m: Option<Real>,
    scale_resolution_n: Real,
    lift_sd_m: Real,
) -> PyResult<Bound<'py, PyDict>> {
    // A few more than four read, so that the request says how many are needed.
    let level_wheels_n = level_wheels_n
        .map(|v| floats(v, "level_wheels_n", 16))
        .transpose()?;
    let request = CogRequest::new(&Weighed {
        wheelbase_m: Some(wheelbase_m.0),
        loaded_radius_m: Some(loaded_radius_m.0),
        front_loaded_radius_m: real(front_loaded_radius_m),
        level_front_n: real(level_front_n),
        level_rear_n: real(level_rear_n),
        level_wheels_n,
        front_track_m: real(front_track_m),
        rear_track_m: real(rear_track_m),
        raised_front_m: Some(raised_front_m.0),
        raised_rear_n: Some(raised_rear_n.0),
        scale_resolution_n: Some(scale_resolution_n.0),
        lift_sd_m: Some(lift_sd_m.0),
    })
    .map_err(refused)?;
    let run = cog::run(&request).map_err(refused)?;
    report(py, &run.report)
}

/// Ballast and axle loads with implements, as the operator manuals give
/// it (`tipover check ballast`), for a conventional tractor: implements
/// from the arguments (each mass with its distance), or else from the
/// vehicle file's `[[mass]]` entries. Returns `front_axle_share`,
/// `min_front_ballast_kg`, `min_rear_ballast_kg` (None where the
/// ballast's distance is not known), the actual `front_axle_kg`,
/// `rear_axle_kg`, `total_kg`, `checks` (each with its verdict), `verdict`,
/// `inputs` and `notes`.
#[pyfunction]
#[pyo3(signature = (vehicle, *, rear_mass_kg = None, rear_distance_m = None, front_mass_kg = None, front_distance_m = None, front_ballast_distance_m = None, rear_ballast_distance_m = None))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments, as the CLI's flags
fn check_ballast<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    rear_mass_kg: Option<Real>,
    rear_distance_m: Option<Real>,
    front_mass_kg: Option<Real>,
    front_distance_m: Option<Real>,
    front_ballast_distance_m: Option<Real>,
    rear_ballast_distance_m: Option<Real>,
) -> PyResult<Bound<'py, PyDict>> {
    let request = BallastRequest::new(
        real(rear_mass_kg),
        real(rear_distance_m),
        real(front_mass_kg),
        real(front_distance_m),
        real(front_ballast_distance_m),
        real(rear_ballast_distance_m),
    )
    .map_err(refused)?;
    let r = ballast::run(&vehicle.file, &request).map_err(on_vehicle(vehicle))?;
    report(py, &r)
}

/// The codes' lateral stability test on the tilting platform (the statics
/// core; `tipover check lateral`), each side downhill, against
/// `threshold_deg`; the static overturning angle as tipover reads ISO
/// 16231-2 beside it; and the angle with each of `tyre_stiffness` (N/m, at
/// most 4; None: 1e6 and 2e5) on every tyre. Returns `sides` (each with
/// `platform`, `iso_16231_2_soa_deg`, `difference_deg`, `sprung` and
/// `verdict`), `verdict`, `inputs` and `notes`.
#[pyfunction]
#[pyo3(signature = (vehicle, threshold_deg = Real(lateral::CODE_THRESHOLD_DEG), tyre_stiffness = None))]
fn check_lateral<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    threshold_deg: Real,
    tyre_stiffness: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    // A few more than the limit read, so that the request says how many.
    let stiffness = match tyre_stiffness {
        Some(k) => floats(k, "tyre_stiffness", 16)?,
        None => lateral::DEFAULT_STIFFNESSES_N_M.to_vec(),
    };
    let request = LateralRequest::new(threshold_deg.0, stiffness).map_err(refused)?;
    let file = &vehicle.file;
    let r = py
        .detach(|| lateral::run(file, &request))
        .map_err(on_vehicle(vehicle))?;
    report(py, &r)
}

/// The codes' non-continuous rolling calculation on a slope of 1 in 1.5
/// (`tipover check rolling`), each side downhill, for a conventional
/// tractor whose vehicle file has the `[check]` roll inertia, tyre heights
/// and structure. Returns `sides` (each with `rolling` "continuous" or
/// "non-continuous", `impacts` with the angular velocity and energy before
/// and after, `energy_margin_j`), `verdict`, `inputs` and `notes`.
#[pyfunction]
#[pyo3(signature = (vehicle, restitution = Real(rolling::CODE_RESTITUTION), allowance_m = Real(rolling::CODE_ALLOWANCE_M)))]
fn check_rolling<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    restitution: Real,
    allowance_m: Real,
) -> PyResult<Bound<'py, PyDict>> {
    let request = RollingRequest::new(restitution.0, allowance_m.0).map_err(refused)?;
    let r = rolling::run(&vehicle.file, &request).map_err(on_vehicle(vehicle))?;
    report(py, &r)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_cog, m)?)?;
    m.add_function(wrap_pyfunction!(check_ballast, m)?)?;
    m.add_function(wrap_pyfunction!(check_lateral, m)?)?;
    m.add_function(wrap_pyfunction!(check_rolling, m)?)?;
    Ok(())
}
