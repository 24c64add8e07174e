//! The dynamic model in the time domain (MODEL section 11): `dynamic` runs
//! a scenario and returns its time series as numpy arrays with its
//! summary, as `tipover dynamic`; `critical` the critical heights of a
//! drop or a bump over slopes and speeds, as `tipover dynamic critical`.

use numpy::ndarray::{Array1, Array2};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use tipover::dynamics::{run, Observer, Sample};
use tipover_app::dynamic::{
    model, scenario as scenario_kind, side as side_of, CriticalTable, DynamicRequest, Loaded,
    SummaryRow,
};

use crate::{refused, value_error, Vehicle};

/// Most samples a run returns (about 500 MB of arrays).
const MAX_SAMPLES: f64 = 2e6;
fn loaded(vehicle: &Vehicle) -> PyResult<Loaded> {
    model("vehicle", vehicle.text(), &vehicle.file)
        .map_err(|e| crate::vehicle::VehicleError::new_err(e.0))
}

/// Every column of the time series, kept.
#[derive(Default)]
struct Columns {
    rows: Vec<Sample>,
}

impl Observer for Columns {
    fn sample(&mut self, s: &Sample) {
        if self.rows.last().is_none_or(|l| s.t_s > l.t_s) {
            self.rows.push(*s);
        }
    }
}

/// A scenario of the dynamic model (``tipover dynamic``): ``scenario`` is
/// "roll", "drop", "bump" or "tilt-ramp"; ``slope`` in degrees (-60 to 60;
/// roll 0; tilt-ramp the final slope, default 45), ``speed`` m/s (bump
/// only, 0.1 to 20, default 4), ``height`` m (the drop's depth or the
/// bump's height, 0 to 5; needed for those), ``side`` "left" (uphill) or
/// "right", ``duration`` s (the horizon; tilt-ramp the ramp's), ``dt`` s
/// (1e-6 to 0.01, checked against the vehicle's stiffest rate),
/// ``rate_hz`` samples a second (default 1000, at most one a step),
/// ``imu_at`` (x, y, z) m in the (rear) body's frame (default its centre
/// of gravity).
///
/// Returns a dict of arrays of the n samples: ``t_s``, ``slope_deg``,
/// ``roll_deg``, ``pitch_deg``, ``yaw_deg``, ``world_roll_deg``,
/// ``joint_deg``, ``joint_rate_deg_s``, ``position_m`` (n, 3: the rear
/// axle centre, ground frame: X along the contour, Y up the slope, Z its
/// normal), ``velocity_m_s`` (n, 3), ``speed_m_s``, ``point_normal_n`` (n,
/// 8: each tyre's outer and inner contact point), ``wheel_normal_n`` (n, 4:
/// rear left, rear right, front left, front right), ``wheel_lateral_n``
/// (n, 4), ``ltr_rear``, ``ltr_front``, ``ltr``, ``stop_torque_n_m``,
/// ``kinetic_j``, ``potential_j``, ``dissipated_j``, ``ground_work_j``,
/// ``imu_specific_force_m_s2`` (n, 3) and ``imu_rate_rad_s`` (n, 3) (body
/// axes); with ``summary`` (a dict with the fields of ``tipover dynamic
/// --summary json``) and ``notes`` (the estimates made for fields the
/// vehicle file does not give).
#[pyfunction]
#[pyo3(signature = (vehicle, scenario, slope = None, speed = None, height = None, side = "left", duration = None, dt = 5e-4, rate_hz = None, imu_at = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn dynamic<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    scenario: &str,
    slope: Option<f64>,
    speed: Option<f64>,
    height: Option<f64>,
    side: &str,
    duration: Option<f64>,
    dt: f64,
    rate_hz: Option<f64>,
    imu_at: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = scenario_kind(scenario).map_err(refused)?;
    let side = side_of(side).map_err(refused)?;
    let loaded = loaded(vehicle)?;
    let imu: Option<[f64; 3]> = imu_at.map(|(x, y, z)| [x, y, z]);
    let request = DynamicRequest::new(
        kind,
        slope,
        speed,
        height,
        side,
        duration,
        dt,
        rate_hz,
        imu.as_ref().map(|a| &a[..]),
        &loaded.model,
    )
    .map_err(refused)?;
    let samples = request.scenario.simulated_s() / request.options.sample_interval_s;
    if !(samples <= MAX_SAMPLES) {
        return Err(value_error(format!(
            "about {samples:.0} samples asked for (duration x rate_hz), more than the limit of {MAX_SAMPLES:.0}: lower rate_hz"
        )));
    }
    let (model, scenario_request, options) = (loaded.model, request.scenario, request.options);
    let mut columns = Columns::default();
    let summary = py
        .detach(|| run(&model, &scenario_request, &options, &mut columns))
        .map_err(|e| value_error(e.to_string()))?;
    let rows = columns.rows;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&Sample) -> f64| Array1::from_iter(rows.iter().map(f));
    let deg = f64::to_degrees;
    type Column<'a> = (&'a str, &'a dyn Fn(&Sample) -> f64);
    let scalars: [Column; 17] = [
        ("t_s", &|s| s.t_s),
        ("slope_deg", &|s| deg(s.slope_rad)),
        ("roll_deg", &|s| deg(s.attitude.roll_rad)),
        ("pitch_deg", &|s| deg(s.attitude.pitch_rad)),
        ("yaw_deg", &|s| deg(s.attitude.yaw_rad)),
        ("world_roll_deg", &|s| deg(s.world_roll_rad)),
        ("joint_deg", &|s| deg(s.joint_rad)),
        ("joint_rate_deg_s", &|s| deg(s.joint_rate_rad_s)),
        ("speed_m_s", &|s| s.speed_m_s),
        ("ltr_rear", &|s| s.ltr_rear),
        ("ltr_front", &|s| s.ltr_front),
        ("ltr", &|s| s.ltr),
        ("stop_torque_n_m", &|s| s.stop_torque_n_m),
        ("kinetic_j", &|s| s.kinetic_j),
        ("potential_j", &|s| s.potential_j),
        ("dissipated_j", &|s| s.dissipated_j),
        ("ground_work_j", &|s| s.ground_work_j),
    ];
    for (name, f) in scalars.iter() {
        d.set_item(*name, col(*f).into_pyarray(py))?;
    }
    let matrix = |width: usize, f: &dyn Fn(&Sample, usize) -> f64| {
        Array2::from_shape_fn((rows.len(), width), |(i, j)| f(&rows[i], j))
    };
    d.set_item(
        "position_m",
        matrix(3, &|s, j| s.position_m[j]).into_pyarray(py),
    )?;
    d.set_item(
        "velocity_m_s",
        matrix(3, &|s, j| s.velocity_m_s[j]).into_pyarray(py),
    )?;
    d.set_item(
        "point_normal_n",
        matrix(8, &|s, j| s.point_normal_n[j]).into_pyarray(py),
    )?;
    d.set_item(
        "wheel_normal_n",
        matrix(4, &|s, j| s.wheel_normal_n[j]).into_pyarray(py),
    )?;
    d.set_item(
        "wheel_lateral_n",
        matrix(4, &|s, j| s.wheel_lateral_n[j]).into_pyarray(py),
    )?;
    d.set_item(
        "imu_specific_force_m_s2",
        matrix(3, &|s, j| s.imu.specific_force_m_s2[j]).into_pyarray(py),
    )?;
    d.set_item(
        "imu_rate_rad_s",
        matrix(3, &|s, j| s.imu.rate_rad_s[j]).into_pyarray(py),
    )?;
    let row = SummaryRow::new(&vehicle.file.name, &loaded, &scenario_request, &summary);
    d.set_item("summary", summary_dict(py, &row)?)?;
    d.set_item("notes", row.notes.clone())?;
    Ok(d)
}

/// The summary as `tipover dynamic --summary json` gives it.
fn summary_dict<'py>(py: Python<'py>, s: &SummaryRow) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("vehicle", &s.vehicle)?;
    d.set_item("scenario", s.scenario)?;
    d.set_item("slope_deg", s.slope_deg)?;
    d.set_item("speed_m_s", s.speed_m_s)?;
    d.set_item("height_m", s.height_m)?;
    d.set_item("side", s.side)?;
    d.set_item("min_roll_deg", s.min_roll_deg)?;
    d.set_item("max_roll_deg", s.max_roll_deg)?;
    d.set_item("max_world_roll_deg", s.max_world_roll_deg)?;
    d.set_item("overturn", s.overturn)?;
    d.set_item("t_overturn_s", s.t_overturn_s)?;
    d.set_item("t_first_unload_s", s.t_first_unload_s)?;
    d.set_item("first_unload_wheel", s.first_unload_wheel)?;
    d.set_item("first_unload_slope_deg", s.first_unload_slope_deg)?;
    for (name, l) in [("lift_left", &s.lift_left), ("lift_right", &s.lift_right)] {
        let x = PyDict::new(py);
        x.set_item("t_first_s", l.t_first_s)?;
        x.set_item("max_clearance_m", l.max_clearance_m)?;
        d.set_item(name, x)?;
    }
    d.set_item("joint_min_deg", s.joint_min_deg)?;
    d.set_item("joint_max_deg", s.joint_max_deg)?;
    d.set_item("time_on_stops_s", s.time_on_stops_s)?;
    d.set_item("max_stop_torque_n_m", s.max_stop_torque_n_m)?;
    d.set_item("roll_frequency_hz", s.roll_frequency_hz)?;
    d.set_item("roll_damping_ratio", s.roll_damping_ratio)?;
    d.set_item("end_s", s.end_s)?;
    d.set_item("dt_s", s.step.dt_s)?;
    d.set_item("step_used", s.step.used)?;
    d.set_item("peak_load_factor", s.peak_load_factor)?;
    d.set_item("time_beyond_stability_s", s.time_beyond_stability_s)?;
    d.set_item("step_warning", s.step_warning)?;
    Ok(d)
}

/// The critical height of a drop or a bump (``tipover dynamic
/// critical``): doubling from 0.05 m until the vehicle overturns, then
/// bisecting to a bracket of 2 mm. ``scenario`` "drop" or "bump";
/// ``slopes`` degrees, ``speeds`` m/s (bump; default [4.0]); at most 400
/// cells, run on all cores with the GIL released.
///
/// Returns arrays of shape (len(slopes), len(speeds)): ``critical_m`` (the
/// bracket's midpoint; NaN where no height up to 3.2 m overturns it),
/// ``lo_m``, ``hi_m`` and ``runs``; with ``slope_deg`` and ``speed_m_s``.
#[pyfunction]
#[pyo3(signature = (vehicle, scenario, slopes, speeds = None, side = "left", dt = 5e-4))]
pub(crate) fn critical<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    scenario: &str,
    slopes: Vec<f64>,
    speeds: Option<Vec<f64>>,
    side: &str,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = scenario_kind(scenario).map_err(refused)?;
    let table = CriticalTable::new(kind, slopes, speeds, side_of(side).map_err(refused)?, dt)
        .map_err(refused)?;
    let loaded = loaded(vehicle)?;
    let rows = py.detach(|| table.run(&loaded.model, &|| {}));
    let (slopes, speeds) = (table.slopes_deg.clone(), table.speeds_m_s.clone());
    let shape = (slopes.len(), speeds.len());
    let mut crit = Array2::from_elem(shape, f64::NAN);
    let mut lo = Array2::from_elem(shape, f64::NAN);
    let mut hi = Array2::from_elem(shape, f64::NAN);
    let mut runs = Array2::from_elem(shape, 0u32);
    for (k, r) in rows.into_iter().enumerate() {
        let at = (k / speeds.len(), k % speeds.len());
        if let Some(e) = r.error {
            return Err(value_error(format!(
                "slope {} deg, speed {} m/s: {e}",
                r.slope_deg, r.speed_m_s
            )));
        }
        crit[at] = r.critical_m.unwrap_or(f64::NAN);
        lo[at] = r.lo_m.unwrap_or(f64::NAN);
        hi[at] = r.hi_m.unwrap_or(f64::NAN);
        runs[at] = r.runs;
    }
    let d = PyDict::new(py);
    d.set_item("critical_m", crit.into_pyarray(py))?;
    d.set_item("lo_m", lo.into_pyarray(py))?;
    d.set_item("hi_m", hi.into_pyarray(py))?;
    d.set_item("runs", runs.into_pyarray(py))?;
    d.set_item("slope_deg", Array1::from(slopes).into_pyarray(py))?;
    d.set_item("speed_m_s", Array1::from(speeds).into_pyarray(py))?;
    Ok(d)
}

/// Register `dynamic` and `critical` in the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dynamic, m)?)?;
    m.add_function(wrap_pyfunction!(critical, m)?)?;
    Ok(())
}
