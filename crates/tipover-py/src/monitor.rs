//! The real-time monitor from Python: one sample at a time (`update`) or a
//! whole log (`run`), with the settings of `tipover monitor`.

use glam::DVec3;
use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tipover_lib::monitor::{
    IndexReading, Monitor as Core, MonitorConfig, Output, Sample, SensorMounting, SensorRange,
};
use tipover_lib::STANDARD_GRAVITY_M_S2;

use crate::{value_error, Vehicle};

/// Codes of the level arrays.
pub(crate) const LEVEL_NAMES: [&str; 3] = ["safe", "caution", "danger"];
/// Most samples of one `run` (each gives 16 numbers).
const MAX_SAMPLES: usize = 10_000_000;

/// The monitor of one vehicle: IMU samples in, attitude, indices and a
/// warning level out (as `tipover monitor`).
#[pyclass(module = "tipover")]
#[derive(Debug)]
pub struct Monitor {
    core: Core,
}

/// The monitor's answer for one sample. Angles in degrees, indices in
/// percent, times in seconds; `None` where there is no value yet.
#[pyclass(frozen, get_all, skip_from_py_object, module = "tipover")]
#[derive(Clone, Debug)]
pub struct MonitorOutput {
    /// Timestamp, s.
    t_s: f64,
    /// "safe", "caution" or "danger".
    level: &'static str,
    /// Why the level is what it is.
    reason: &'static str,
    /// The fault of this sample, or None.
    fault: Option<&'static str>,
    /// "accelerometer_saturated", "turn_without_speed" or None.
    degraded: Option<&'static str>,
    roll_deg: Option<f64>,
    pitch_deg: Option<f64>,
    si_static_roll: Option<f64>,
    si_static_pitch: Option<f64>,
    si_dynamic_roll: Option<f64>,
    si_dynamic_pitch: Option<f64>,
    margin_static_roll_deg: Option<f64>,
    margin_static_pitch_deg: Option<f64>,
    margin_dynamic_roll_deg: Option<f64>,
    margin_dynamic_pitch_deg: Option<f64>,
    /// The governing index, percent.
    si: Option<f64>,
    /// Its rate, percent per second.
    si_rate_per_s: Option<f64>,
    /// Predicted time to Danger, s.
    time_to_danger_s: Option<f64>,
    /// Repeated timestamps skipped so far.
    duplicates: u64,
}

#[pymethods]
impl MonitorOutput {
    fn __repr__(&self) -> String {
        format!(
            "MonitorOutput(t_s={}, level={:?}, si={:?}, reason={:?}, fault={:?})",
            self.t_s, self.level, self.si, self.reason, self.fault
        )
    }
}

/// The numbers of one output, in the order of `FIELDS`.
const FIELDS: [&str; 14] = [
    "roll_deg",
    "pitch_deg",
    "si_static_roll",
    "si_static_pitch",
    "si_dynamic_roll",
    "si_dynamic_pitch",
    "margin_static_roll_deg",
    "margin_static_pitch_deg",
    "margin_dynamic_roll_deg",
    "margin_dynamic_pitch_deg",
    "si",
    "si_rate_per_s",
    "time_to_danger_s",
    "t_s",
];

fn numbers(o: &Output) -> [Option<f64>; 14] {
    let idx = |i: Option<IndexReading>, f: fn(&IndexReading) -> f64| i.map(|i| f(&i));
    [
        o.tilt.map(|t| t.roll_rad.to_degrees()),
        o.tilt.map(|t| t.pitch_rad.to_degrees()),
        idx(o.static_index, |i| i.si_roll_pct),
        idx(o.static_index, |i| i.si_pitch_pct),
        idx(o.dynamic_index, |i| i.si_roll_pct),
        idx(o.dynamic_index, |i| i.si_pitch_pct),
        idx(o.static_index, |i| i.roll_margin_rad.to_degrees()),
        idx(o.static_index, |i| i.pitch_margin_rad.to_degrees()),
        idx(o.dynamic_index, |i| i.roll_margin_rad.to_degrees()),
        idx(o.dynamic_index, |i| i.pitch_margin_rad.to_degrees()),
        o.si_pct,
        o.si_rate_pct_s,
        o.time_to_danger_s,
        Some(o.t_s),
    ]
}

fn level_code(o: &Output) -> i8 {
    match o.level.name() {
        "safe" => 0,
        "caution" => 1,
        _ => 2,
    }
}

fn output(o: &Output) -> MonitorOutput {
    let n = numbers(o);
    MonitorOutput {
        t_s: o.t_s,
        level: o.level.name(),
        reason: o.reason.name(),
        fault: o.fault.map(|f| f.name()),
        degraded: o.degraded.map(|d| d.name()),
        roll_deg: n[0],
        pitch_deg: n[1],
        si_static_roll: n[2],
        si_static_pitch: n[3],
        si_dynamic_roll: n[4],
        si_dynamic_pitch: n[5],
        margin_static_roll_deg: n[6],
        margin_static_pitch_deg: n[7],
        margin_dynamic_roll_deg: n[8],
        margin_dynamic_pitch_deg: n[9],
        si: n[10],
        si_rate_per_s: n[11],
        time_to_danger_s: n[12],
        duplicates: o.duplicates,
    }
}

/// `None` or NaN is "not known".
fn known(x: Option<f64>) -> Option<f64> {
    x.filter(|v| !v.is_nan())
}

#[pymethods]
impl Monitor {
    /// The monitor of `vehicle` with the settings of `tipover monitor`:
    /// sample rate (Hz), sensor ranges (g, degrees per second), the sensor's
    /// mounting (degrees: yaw, then pitch, then roll from body to sensor
    /// axes) and the warning thresholds (percent SI, seconds); a threshold
    /// left as None keeps the library's default.
    #[new]
    #[pyo3(signature = (vehicle, rate_hz = 100.0, accel_range_g = 16.0, gyro_range_dps = 2000.0,
        mount_yaw_deg = 0.0, mount_pitch_deg = 0.0, mount_roll_deg = 0.0,
        caution_si = None, danger_si = None, hysteresis = None, dwell_s = None, lead_s = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        vehicle: &Vehicle,
        rate_hz: f64,
        accel_range_g: f64,
        gyro_range_dps: f64,
        mount_yaw_deg: f64,
        mount_pitch_deg: f64,
        mount_roll_deg: f64,
        caution_si: Option<f64>,
        danger_si: Option<f64>,
        hysteresis: Option<f64>,
        dwell_s: Option<f64>,
        lead_s: Option<f64>,
    ) -> PyResult<Self> {
        let mounting = SensorMounting {
            yaw_rad: mount_yaw_deg.to_radians(),
            pitch_rad: mount_pitch_deg.to_radians(),
            roll_rad: mount_roll_deg.to_radians(),
        };
        let range = SensorRange {
            accel_full_scale_m_s2: accel_range_g * STANDARD_GRAVITY_M_S2,
            gyro_full_scale_rad_s: gyro_range_dps.to_radians(),
        };
        let mut c = MonitorConfig::new(mounting, rate_hz, range);
        let w = &mut c.warning;
        w.caution_si_pct = caution_si.unwrap_or(w.caution_si_pct);
        w.danger_si_pct = danger_si.unwrap_or(w.danger_si_pct);
        w.hysteresis_pct = hysteresis.unwrap_or(w.hysteresis_pct);
        w.min_dwell_s = dwell_s.unwrap_or(w.min_dwell_s);
        w.lead_s = lead_s.unwrap_or(w.lead_s);
        let core = Core::new(&vehicle.file.vehicle, c)
            .map_err(|e| value_error(format!("monitor settings: {e}")))?;
        Ok(Self { core })
    }

    /// One sample: time `t` (s), specific force `acc` (3 numbers, m/s^2,
    /// sensor axes, 1 g up at rest), angular rate `gyro` (3 numbers, rad/s),
    /// and when known the speed (m/s), articulation and steering (degrees).
    /// Bad numbers are faults in the answer, not exceptions.
    #[pyo3(signature = (t, acc, gyro, speed = None, articulation_deg = None, steer_deg = None))]
    fn update(
        &mut self,
        t: f64,
        acc: [f64; 3],
        gyro: [f64; 3],
        speed: Option<f64>,
        articulation_deg: Option<f64>,
        steer_deg: Option<f64>,
    ) -> MonitorOutput {
        let s = Sample {
            t_s: t,
            accel_m_s2: DVec3::from_array(acc),
            gyro_rad_s: DVec3::from_array(gyro),
            speed_m_s: speed,
            articulation_rad: articulation_deg.map(f64::to_radians),
            steer_rad: steer_deg.map(f64::to_radians),
        };
        output(&self.core.update(&s))
    }

    /// A whole log: an array of n rows of t, ax, ay, az, gx, gy, gz (s,
    /// m/s^2, rad/s), optionally followed by speed (m/s), articulation and
    /// steering (degrees), NaN where not known (7 to 10 columns). Returns a
    /// dictionary of arrays of length n (NaN where there is no value),
    /// `level` as codes into `LEVEL_NAMES`, and lists of strings for
    /// `reason`, `fault` and `degraded` (None where there is none). The
    /// monitor's state carries on from (and into) `update`.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        samples: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let np = py.import("numpy")?;
        let arr = np
            .call_method1("asarray", (samples, "float64"))
            .map_err(|e| value_error(format!("samples: not an array of numbers ({e})")))?;
        let arr = arr
            .cast_into::<numpy::PyArrayDyn<f64>>()
            .map_err(|_| value_error("samples: not an array of numbers"))?;
        let shape = arr.shape().to_vec();
        if shape.len() != 2 || !(7..=10).contains(&shape[1]) {
            return Err(value_error(format!(
                "samples: an array of n rows of 7 to 10 columns (t, ax, ay, az, gx, gy, gz[, speed, articulation_deg, steer_deg]) is needed, this has shape {shape:?}"
            )));
        }
        let (n, cols) = (shape[0], shape[1]);
        if n > MAX_SAMPLES {
            return Err(value_error(format!(
                "samples: {n} rows, more than the limit of {MAX_SAMPLES}"
            )));
        }
        let data: Vec<f64> = arr.readonly().as_array().iter().copied().collect();
        let core = &mut self.core;
        let outs: Vec<Output> = py.detach(|| {
            data.chunks_exact(cols)
                .map(|r| {
                    let col = |k: usize| if k < cols { known(Some(r[k])) } else { None };
                    core.update(&Sample {
                        t_s: r[0],
                        accel_m_s2: DVec3::new(r[1], r[2], r[3]),
                        gyro_rad_s: DVec3::new(r[4], r[5], r[6]),
                        speed_m_s: col(7),
                        articulation_rad: col(8).map(f64::to_radians),
                        steer_rad: col(9).map(f64::to_radians),
                    })
                })
                .collect()
        });
        let d = PyDict::new(py);
        let nums: Vec<[Option<f64>; 14]> = outs.iter().map(numbers).collect();
        for (k, name) in FIELDS.iter().enumerate() {
            let a = Array1::from_iter(nums.iter().map(|v| v[k].unwrap_or(f64::NAN)));
            d.set_item(*name, a.into_pyarray(py))?;
        }
        d.set_item(
            "level",
            Array1::from_iter(outs.iter().map(level_code)).into_pyarray(py),
        )?;
        d.set_item(
            "reason",
            outs.iter().map(|o| o.reason.name()).collect::<Vec<_>>(),
        )?;
        d.set_item(
            "fault",
            outs.iter()
                .map(|o| o.fault.map(|f| f.name()))
                .collect::<Vec<_>>(),
        )?;
        d.set_item(
            "degraded",
            outs.iter()
                .map(|o| o.degraded.map(|x| x.name()))
                .collect::<Vec<_>>(),
        )?;
        d.set_item("duplicates", self.core.duplicates())?;
        Ok(d)
    }

    /// Repeated timestamps skipped so far.
    #[getter]
    fn duplicates(&self) -> u64 {
        self.core.duplicates()
    }
}
