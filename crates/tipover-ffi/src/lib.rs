//! C interface to the tipover real-time monitor.
//!
//! A C program builds a monitor from a vehicle file's text, feeds it samples
//! one at a time and reads the level, the fault and the degraded flag. The
//! header `include/tipover.h` is generated from this file by cbindgen
//! (build.rs).
//!
//! At the boundary every value is a plain integer or double: levels, faults
//! and flags are `int32_t` constants, and every integer that comes in (the
//! `has_*` flags, a level) is checked, so that no bit pattern a C caller can
//! pass is undefined behaviour. Every entry point runs under
//! `catch_unwind`: no panic reaches C; the function returns its error value
//! (an error code, or NULL) and `tipover_last_error` says why.
//!
//! Thread safety: a monitor is not synchronised. Use each monitor from one
//! thread at a time (it may move between threads); distinct monitors are
//! independent. `tipover_last_error` is per thread.
//!
//! Units as in the library: SI, angles in radians. Optional readings (speed,
//! articulation, steering) carry a flag; absent numbers in the output are
//! NaN (the only NaN the interface gives: the monitor's numbers are finite).

use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use tipover::file::parse_vehicle;
use tipover::monitor::{
    IndexReading, Level, Monitor, MonitorConfig, Output, Reason, Sample, SensorMounting,
    SensorRange,
};
use tipover::DVec3;

/// Success.
pub const TIPOVER_OK: i32 = 0;
/// A pointer argument is NULL.
pub const TIPOVER_ERR_NULL: i32 = -1;
/// An argument is out of range (a flag other than 0 or 1, a level code).
pub const TIPOVER_ERR_INVALID: i32 = -2;
/// An internal error was caught (a panic); the monitor is no longer used.
pub const TIPOVER_ERR_INTERNAL: i32 = -3;

/// Level: above the Caution threshold.
pub const TIPOVER_LEVEL_SAFE: i32 = 0;
/// Level: below the Caution threshold (also the level before any valid data).
pub const TIPOVER_LEVEL_CAUTION: i32 = 1;
/// Level: below the Danger threshold, or predicted to reach it within the lead.
pub const TIPOVER_LEVEL_DANGER: i32 = 2;

/// Fault: none.
pub const TIPOVER_FAULT_NONE: i32 = 0;

/// Degraded: no.
pub const TIPOVER_DEGRADED_NONE: i32 = 0;
/// Degraded: the accelerometer is saturated; the gyroscope carries the attitude.
pub const TIPOVER_DEGRADED_ACCELEROMETER_SATURATED: i32 = 1;
/// Degraded: a turn with no speed; the gyroscope carries the attitude.
pub const TIPOVER_DEGRADED_TURN_WITHOUT_SPEED: i32 = 2;

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_error(message: &str) {
    let c = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
}

/// Run `f`, catching a panic: the error value and a message instead.
fn guard<T>(failed: T, f: impl FnOnce() -> Result<T, String>) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => v,
        Ok(Err(message)) => {
            set_error(&message);
            failed
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            set_error(&format!("internal error (caught panic): {what}"));
            failed
        }
    }
}

/// An opaque monitor.
#[derive(Debug)]
pub struct TipoverMonitor {
    inner: Monitor,
    /// A panic was caught inside `update`: the state may be inconsistent.
    poisoned: bool,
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
    /// Ground speed, m/s; used when `has_speed` is 1.
    pub speed_m_s: f64,
    /// Articulation angle of an articulated tractor, rad; used when
    /// `has_articulation` is 1.
    pub articulation_rad: f64,
    /// Mean front wheel steering angle of a conventional tractor, rad; used
    /// when `has_steer` is 1.
    pub steer_rad: f64,
    /// 1 if `speed_m_s` is known, 0 if not; any other value is an error.
    pub has_speed: i32,
    /// 1 if `articulation_rad` is known, 0 if not; any other value is an error.
    pub has_articulation: i32,
    /// 1 if `steer_rad` is known, 0 if not; any other value is an error.
    pub has_steer: i32,
}

/// The monitor's answer for one sample. NaN where a value is unknown.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct TipoverOutput {
    /// The sample's timestamp, s.
    pub t_s: f64,
    /// Warning level, a `TIPOVER_LEVEL_*`: always set, a fault never takes
    /// its place (while data are bad the level holds, or rises).
    pub level: i32,
    /// `TIPOVER_FAULT_NONE`, or the fault's code (the sample's, or the one
    /// being recovered from): 1 not finite, 2 saturated, 6 out of range, with
    /// the channel in the tens (0 time, 1 accelerometer, 2 gyroscope, 3 speed,
    /// 4 articulation, 5 steering); 3 gap, 4 time backwards, 5 articulation
    /// beyond the limit, 7 no vertical.
    pub fault: i32,
    /// A `TIPOVER_DEGRADED_*`.
    pub degraded: i32,
    /// Why the level is what it is, as a static NUL-terminated name
    /// (`below_caution`, `gap`, `recovering`, `duplicate`, ...).
    pub reason: *const c_char,
    /// The fault's name, static and NUL-terminated; "" when none.
    pub fault_name: *const c_char,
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
    /// Duplicate timestamps skipped so far.
    pub duplicates: u64,
}

/// The names of `Reason::name` and `Fault::name`, NUL-terminated.
const NAMES: [&CStr; 28] = [
    c"above_thresholds",
    c"below_caution",
    c"below_danger",
    c"predicted_danger",
    c"held",
    c"overturned",
    c"no_vertical",
    c"recovering",
    c"duplicate",
    c"not_finite_time",
    c"not_finite_accelerometer",
    c"not_finite_gyroscope",
    c"not_finite_speed",
    c"not_finite_articulation",
    c"not_finite_steering",
    c"saturated_accelerometer",
    c"saturated_gyroscope",
    c"saturated",
    c"gap",
    c"time_backwards",
    c"articulation_out_of_range",
    c"speed_out_of_range",
    c"steering_out_of_range",
    c"out_of_range",
    c"safe",
    c"caution",
    c"danger",
    c"other",
];

/// A static C string for `name`; "other" for one not in the table (a
/// variant added later).
fn c_name(name: &str) -> &'static CStr {
    NAMES
        .iter()
        .find(|c| c.to_bytes() == name.as_bytes())
        .copied()
        .unwrap_or(c"other")
}

fn reason_name(r: &Reason) -> &'static CStr {
    c_name(r.name())
}

fn pair(i: Option<IndexReading>, f: fn(&IndexReading) -> [f64; 2]) -> [f64; 2] {
    i.map(|i| f(&i)).unwrap_or([f64::NAN; 2])
}

fn level_code(l: Level) -> i32 {
    match l {
        Level::Safe => TIPOVER_LEVEL_SAFE,
        Level::Caution => TIPOVER_LEVEL_CAUTION,
        Level::Danger => TIPOVER_LEVEL_DANGER,
    }
}

fn to_c(o: &Output) -> TipoverOutput {
    TipoverOutput {
        t_s: o.t_s,
        level: level_code(o.level),
        fault: o.fault.map_or(TIPOVER_FAULT_NONE, |f| f.code() as i32),
        degraded: o
            .degraded
            .map_or(TIPOVER_DEGRADED_NONE, |d| d.code() as i32),
        reason: reason_name(&o.reason).as_ptr(),
        fault_name: o.fault.map_or(c"", |f| c_name(f.name())).as_ptr(),
        roll_rad: o.tilt.map_or(f64::NAN, |t| t.roll_rad),
        pitch_rad: o.tilt.map_or(f64::NAN, |t| t.pitch_rad),
        si_static_pct: pair(o.static_index, |i| [i.si_roll_pct, i.si_pitch_pct]),
        si_dynamic_pct: pair(o.dynamic_index, |i| [i.si_roll_pct, i.si_pitch_pct]),
        margin_static_rad: pair(o.static_index, |i| [i.roll_margin_rad, i.pitch_margin_rad]),
        si_pct: o.si_pct.unwrap_or(f64::NAN),
        time_to_danger_s: o.time_to_danger_s.unwrap_or(f64::NAN),
        duplicates: o.duplicates,
    }
}

/// A flag from C: 0 or 1.
fn flag(value: i32, name: &str) -> Result<bool, String> {
    match value {
        0 => Ok(false),
        1 => Ok(true),
        v => Err(format!("{name} = {v}: must be 0 or 1")),
    }
}

fn sample_from_c(s: &TipoverSample) -> Result<Sample, String> {
    let has_speed = flag(s.has_speed, "has_speed")?;
    let has_articulation = flag(s.has_articulation, "has_articulation")?;
    let has_steer = flag(s.has_steer, "has_steer")?;
    Ok(Sample {
        t_s: s.t_s,
        accel_m_s2: DVec3::from_array(s.accel_m_s2),
        gyro_rad_s: DVec3::from_array(s.gyro_rad_s),
        speed_m_s: has_speed.then_some(s.speed_m_s),
        articulation_rad: has_articulation.then_some(s.articulation_rad),
        steer_rad: has_steer.then_some(s.steer_rad),
    })
}

fn new_monitor(
    text: &str,
    sample_rate_hz: f64,
    accel_full_scale_m_s2: f64,
    gyro_full_scale_rad_s: f64,
) -> Result<*mut TipoverMonitor, String> {
    let file = parse_vehicle(text).map_err(|e| format!("vehicle: {e}"))?;
    let range = SensorRange {
        accel_full_scale_m_s2,
        gyro_full_scale_rad_s,
    };
    let config = MonitorConfig::new(SensorMounting::ALIGNED, sample_rate_hz, range);
    let inner = Monitor::new(&file.vehicle, config).map_err(|e| format!("monitor: {e}"))?;
    Ok(Box::into_raw(Box::new(TipoverMonitor {
        inner,
        poisoned: false,
    })))
}

/// A monitor for the vehicle described by `vehicle_toml` (the text of a
/// vehicle file, NUL-terminated, UTF-8), a sensor aligned with the body
/// axes, sampled at `sample_rate_hz`, with the given full scales, and the
/// library's default thresholds (Caution below SI 50 %, Danger below 25 %,
/// lead 0.5 s). Returns NULL if the text or a setting is invalid (or on an
/// internal error); `tipover_last_error` then says why. Free with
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
    guard(std::ptr::null_mut(), || {
        if vehicle_toml.is_null() {
            return Err("vehicle_toml is NULL".into());
        }
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        let text = unsafe { CStr::from_ptr(vehicle_toml) };
        let text = text
            .to_str()
            .map_err(|e| format!("vehicle_toml is not UTF-8: {e}"))?;
        new_monitor(
            text,
            sample_rate_hz,
            accel_full_scale_m_s2,
            gyro_full_scale_rad_s,
        )
    })
}

/// Feed one sample; writes the answer to `out`. Returns `TIPOVER_OK`, or
/// `TIPOVER_ERR_NULL` if a pointer is NULL, `TIPOVER_ERR_INVALID` if a
/// `has_*` flag is not 0 or 1, `TIPOVER_ERR_INTERNAL` after an internal
/// error (then and ever after for this monitor); on an error nothing is
/// written and `tipover_last_error` says why. Allocates nothing when it
/// succeeds.
///
/// # Safety
/// `monitor` must be NULL or come from `tipover_monitor_new` and not be
/// freed; `sample` and `out` must be NULL or valid for reading and writing
/// one struct.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn tipover_monitor_update(
    monitor: *mut TipoverMonitor,
    sample: *const TipoverSample,
    out: *mut TipoverOutput,
) -> i32 {
    if monitor.is_null() || sample.is_null() || out.is_null() {
        set_error("tipover_monitor_update: a pointer is NULL");
        return TIPOVER_ERR_NULL;
    }
    // SAFETY: non-null, and valid by the caller's contract.
    let (m, s, out) = unsafe { (&mut *monitor, &*sample, &mut *out) };
    if m.poisoned {
        set_error("tipover_monitor_update: this monitor had an internal error; build a new one");
        return TIPOVER_ERR_INTERNAL;
    }
    let result = guard(Err(TIPOVER_ERR_INTERNAL), || {
        let sample = match sample_from_c(s) {
            Ok(v) => v,
            Err(e) => {
                set_error(&e);
                return Ok(Err(TIPOVER_ERR_INVALID));
            }
        };
        Ok(Ok(to_c(&m.inner.update(&sample))))
    });
    match result {
        Ok(o) => {
            *out = o;
            TIPOVER_OK
        }
        Err(code) => {
            if code == TIPOVER_ERR_INTERNAL {
                m.poisoned = true;
            }
            code
        }
    }
}

/// Free a monitor. NULL is ignored.
///
/// # Safety
/// `monitor` must be NULL or come from `tipover_monitor_new`, freed once.
#[allow(unsafe_code)]
#[no_mangle]
pub unsafe extern "C" fn tipover_monitor_free(monitor: *mut TipoverMonitor) {
    if !monitor.is_null() {
        guard((), || {
            // SAFETY: made by Box::into_raw in tipover_monitor_new, freed once.
            drop(unsafe { Box::from_raw(monitor) });
            Ok(())
        });
    }
}

/// The name of a `TIPOVER_LEVEL_*` code, static and NUL-terminated; NULL
/// (and `tipover_last_error` set) for any other value.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn tipover_level_name(level: i32) -> *const c_char {
    guard(std::ptr::null(), || {
        match Level::from_code(i64::from(level)) {
            Some(l) => Ok(c_name(l.name()).as_ptr()),
            None => Err(format!(
                "tipover_level_name: level {level} is not a TIPOVER_LEVEL_* code (0, 1, 2)"
            )),
        }
    })
}

/// The message of the last error on this thread, NUL-terminated; "" if
/// none yet. Valid until the next failing tipover call on this thread.
#[allow(unsafe_code)]
#[no_mangle]
pub extern "C" fn tipover_last_error() -> *const c_char {
    guard(c"".as_ptr(), || {
        Ok(LAST_ERROR
            .try_with(|e| e.borrow().as_ptr())
            .unwrap_or(c"".as_ptr()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_reason_and_fault_name_has_a_c_string() {
        use tipover::monitor::{Cause, Channel, Fault};
        let channels = [
            Channel::Time,
            Channel::Accelerometer,
            Channel::Gyroscope,
            Channel::Speed,
            Channel::Articulation,
            Channel::Steering,
        ];
        let mut faults = vec![
            Fault::Gap { dt_s: 1.0 },
            Fault::TimeBackwards { back_s: 1.0 },
            Fault::ArticulationOutOfRange { angle_rad: 1.0 },
            Fault::NoVertical,
        ];
        for c in channels {
            faults.extend([
                Fault::NotFinite(c),
                Fault::Saturated(c),
                Fault::OutOfRange(c),
            ]);
        }
        let mut reasons = vec![Reason::Overturned, Reason::Duplicate];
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
            assert_eq!(c_name(f.name()).to_str().unwrap(), f.name());
            reasons.push(Reason::Fault(f));
            reasons.push(Reason::Recovering(f));
        }
        for r in reasons {
            assert_eq!(reason_name(&r).to_str().unwrap(), r.name());
        }
    }
}
