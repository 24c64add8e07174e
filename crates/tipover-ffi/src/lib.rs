//! C interface to the tipover real-time monitor.
//!
//! A C program builds a monitor from a vehicle file's text, feeds it samples
//! one at a time and reads the level. The header `include/tipover.h` is
//! generated from this file by cbindgen (build.rs). Every function checks its
//! pointers for null and never unwinds into C (the monitor never panics).
//!
//! Units as in the library: SI, angles in radians. Optional readings (speed,
//! articulation) carry a flag; absent numbers in the output are NaN.

use std::ffi::{c_char, CStr};

use tipover::file::parse_vehicle;
use tipover::monitor::{
    IndexReading, Monitor, MonitorConfig, Output, Reason, Sample, SensorMounting, SensorRange,
};
use tipover::DVec3;

/// An opaque monitor.
#[derive(Debug)]
pub struct TipoverMonitor {
    inner: Monitor,
}

/// One IMU sample, sensor axes.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct TipoverSample {
    /// Timestamp, s.
    pub t_s: f64,
    /// Accelerometer (specific force), m/s^2, x y z.
    pub accel_m_s2: [f64; 3],
    /// Gyroscope, rad/s, x y z.
    pub gyro_rad_s: [f64; 3],
    /// Ground speed, m/s; used when `has_speed`.
    pub speed_m_s: f64,
    /// Articulation angle, rad; used when `has_articulation`.
    pub articulation_rad: f64,
    /// Whether `speed_m_s` is known.
    pub has_speed: bool,
    /// Whether `articulation_rad` is known.
    pub has_articulation: bool,
}

/// Warning levels.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TipoverLevel {
    /// Above the Caution threshold.
    TipoverSafe = 0,
    /// Below the Caution threshold.
    TipoverCaution = 1,
    /// Below the Danger threshold, or predicted to reach it within the lead.
    TipoverDanger = 2,
    /// The sensor data cannot be trusted.
    TipoverSensorFault = 3,
}

/// The monitor's answer for one sample. NaN where a value is unknown.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct TipoverOutput {
    /// The sample's timestamp, s.
    pub t_s: f64,
    /// Warning level.
    pub level: TipoverLevel,
    /// Why, as a static NUL-terminated name (`below_caution`, `gap`, ...).
    pub reason: *const c_char,
    /// Roll, rad (positive lowers the right side).
    pub roll_rad: f64,
    /// Pitch, rad (positive lowers the nose).
    pub pitch_rad: f64,
    /// Static SI_roll and SI_pitch, percent.
    pub si_static_pct: [f64; 2],
    /// Dynamic SI_roll and SI_pitch, percent.
    pub si_dynamic_pct: [f64; 2],
    /// Static tilt margins, roll and pitch, rad.
    pub margin_static_rad: [f64; 2],
    /// Governing SI, percent.
    pub si_pct: f64,
    /// Predicted time to Danger, s (NaN: not approaching).
    pub time_to_danger_s: f64,
}

fn reason_name(r: &Reason) -> &'static CStr {
    // The names of `Reason::name`, NUL-terminated; an unknown one (a variant
    // added later) maps to "other".
    const NAMES: [&CStr; 21] = [
        c"above_thresholds",
        c"below_caution",
        c"below_danger",
        c"predicted_danger",
        c"held",
        c"overturned",
        c"no_vertical",
        c"recovering",
        c"not_finite_time",
        c"not_finite_accelerometer",
        c"not_finite_gyroscope",
        c"not_finite_speed",
        c"not_finite_articulation",
        c"saturated_accelerometer",
        c"saturated_gyroscope",
        c"saturated",
        c"gap",
        c"time_backwards",
        c"articulation_out_of_range",
        c"other",
        c"other",
    ];
    let name = r.name();
    NAMES
        .iter()
        .find(|c| c.to_bytes() == name.as_bytes())
        .copied()
        .unwrap_or(c"other")
}

fn pair(i: Option<IndexReading>, f: fn(&IndexReading) -> [f64; 2]) -> [f64; 2] {
    i.map(|i| f(&i)).unwrap_or([f64::NAN; 2])
}

fn to_c(o: &Output) -> TipoverOutput {
    use tipover::monitor::Level;
    TipoverOutput {
        t_s: o.t_s,
        level: match o.level {
            Level::Safe => TipoverLevel::TipoverSafe,
            Level::Caution => TipoverLevel::TipoverCaution,
            Level::Danger => TipoverLevel::TipoverDanger,
            Level::SensorFault => TipoverLevel::TipoverSensorFault,
        },
        reason: reason_name(&o.reason).as_ptr(),
        roll_rad: o.tilt.map_or(f64::NAN, |t| t.roll_rad),
        pitch_rad: o.tilt.map_or(f64::NAN, |t| t.pitch_rad),
        si_static_pct: pair(o.static_index, |i| [i.si_roll_pct, i.si_pitch_pct]),
        si_dynamic_pct: pair(o.dynamic_index, |i| [i.si_roll_pct, i.si_pitch_pct]),
        margin_static_rad: pair(o.static_index, |i| [i.roll_margin_rad, i.pitch_margin_rad]),
        si_pct: o.si_pct.unwrap_or(f64::NAN),
        time_to_danger_s: o.time_to_danger_s.unwrap_or(f64::NAN),
    }
}

/// A monitor for the vehicle described by `vehicle_toml` (the text of a
/// vehicle file, NUL-terminated), a sensor aligned with the body axes,
/// sampled at `sample_rate_hz`, with the given full scales, and the library's
/// default thresholds (Caution below SI 50 %, Danger below 25 %, lead 0.5 s).
/// Returns NULL if the text or a setting is invalid. Free with
/// `tipover_monitor_free`.
///
/// # Safety
/// `vehicle_toml` must be NULL or point to a NUL-terminated string.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn tipover_monitor_new(
    vehicle_toml: *const c_char,
    sample_rate_hz: f64,
    accel_full_scale_m_s2: f64,
    gyro_full_scale_rad_s: f64,
) -> *mut TipoverMonitor {
    if vehicle_toml.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    let text = unsafe { CStr::from_ptr(vehicle_toml) };
    let Ok(text) = text.to_str() else {
        return std::ptr::null_mut();
    };
    let Ok(file) = parse_vehicle(text) else {
        return std::ptr::null_mut();
    };
    let range = SensorRange {
        accel_full_scale_m_s2,
        gyro_full_scale_rad_s,
    };
    let config = MonitorConfig::new(SensorMounting::ALIGNED, sample_rate_hz, range);
    match Monitor::new(&file.vehicle, config) {
        Ok(inner) => Box::into_raw(Box::new(TipoverMonitor { inner })),
        Err(_) => std::ptr::null_mut(),
    }
}

/// Feed one sample; writes the answer to `out`. Returns 0, or -1 if a
/// pointer is NULL (then nothing is written). Allocates nothing.
///
/// # Safety
/// `monitor` must come from `tipover_monitor_new` and not be freed; `sample`
/// and `out` must be NULL or valid for reading and writing one struct.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn tipover_monitor_update(
    monitor: *mut TipoverMonitor,
    sample: *const TipoverSample,
    out: *mut TipoverOutput,
) -> i32 {
    if monitor.is_null() || sample.is_null() || out.is_null() {
        return -1;
    }
    // SAFETY: non-null, and valid by the caller's contract.
    let (m, s, out) = unsafe { (&mut *monitor, &*sample, &mut *out) };
    let sample = Sample {
        t_s: s.t_s,
        accel_m_s2: DVec3::from_array(s.accel_m_s2),
        gyro_rad_s: DVec3::from_array(s.gyro_rad_s),
        speed_m_s: s.has_speed.then_some(s.speed_m_s),
        articulation_rad: s.has_articulation.then_some(s.articulation_rad),
    };
    *out = to_c(&m.inner.update(&sample));
    0
}

/// Free a monitor. NULL is ignored.
///
/// # Safety
/// `monitor` must be NULL or come from `tipover_monitor_new`, freed once.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn tipover_monitor_free(monitor: *mut TipoverMonitor) {
    if !monitor.is_null() {
        // SAFETY: made by Box::into_raw in tipover_monitor_new, freed once.
        drop(unsafe { Box::from_raw(monitor) });
    }
}

/// The level's name, static and NUL-terminated.
#[no_mangle]
#[allow(unsafe_code)]
pub extern "C" fn tipover_level_name(level: TipoverLevel) -> *const c_char {
    match level {
        TipoverLevel::TipoverSafe => c"safe".as_ptr(),
        TipoverLevel::TipoverCaution => c"caution".as_ptr(),
        TipoverLevel::TipoverDanger => c"danger".as_ptr(),
        TipoverLevel::TipoverSensorFault => c"sensor_fault".as_ptr(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_reason_name_has_a_c_string() {
        use tipover::monitor::{Cause, Channel, Fault};
        let faults = [
            Fault::NotFinite(Channel::Time),
            Fault::NotFinite(Channel::Accelerometer),
            Fault::NotFinite(Channel::Gyroscope),
            Fault::NotFinite(Channel::Speed),
            Fault::NotFinite(Channel::Articulation),
            Fault::Saturated(Channel::Accelerometer),
            Fault::Saturated(Channel::Gyroscope),
            Fault::Gap { dt_s: 1.0 },
            Fault::TimeBackwards { back_s: 1.0 },
            Fault::ArticulationOutOfRange { angle_rad: 1.0 },
        ];
        let mut reasons = vec![Reason::Overturned, Reason::NoVertical];
        for c in [
            Cause::AboveThresholds,
            Cause::BelowCaution,
            Cause::BelowDanger,
            Cause::PredictedDanger,
            Cause::Held,
        ] {
            reasons.push(Reason::Index(c));
        }
        for f in faults {
            reasons.push(Reason::Fault(f));
            reasons.push(Reason::Recovering(f));
        }
        for r in reasons {
            assert_eq!(reason_name(&r).to_str().unwrap(), r.name());
        }
    }
}
