//! The C entry points called as C would: no panic crosses, every integer is
//! checked, errors are readable.
#![allow(unsafe_code)]

use std::ffi::{CStr, CString};
use std::ptr;

use tipover_ffi::*;

const CONVENTIONAL: &str = include_str!("../../../vehicles/mazzetto2013-conventional.toml");
const G: f64 = 9.80665;

fn last_error() -> String {
    // SAFETY: a valid NUL-terminated string owned by this thread.
    unsafe { CStr::from_ptr(tipover_last_error()) }
        .to_string_lossy()
        .into_owned()
}

fn monitor(text: &str) -> *mut TipoverMonitor {
    let c = CString::new(text).unwrap();
    // SAFETY: a NUL-terminated string.
    unsafe { tipover_monitor_new(c.as_ptr(), 100.0, 16.0 * G, 35.0) }
}

fn sample(t_s: f64, roll_rad: f64) -> TipoverSample {
    TipoverSample {
        t_s,
        accel_m_s2: [0.0, G * roll_rad.sin(), G * roll_rad.cos()],
        gyro_rad_s: [0.0; 3],
        speed_m_s: 0.0,
        articulation_rad: 0.0,
        steer_rad: 0.0,
        has_speed: 1,
        has_articulation: 0,
        has_steer: 0,
    }
}

fn update(m: *mut TipoverMonitor, s: &TipoverSample) -> (i32, TipoverOutput) {
    // SAFETY: all-zero is a valid TipoverOutput (null pointers, zeros).
    let mut out: TipoverOutput = unsafe { std::mem::zeroed() };
    // SAFETY: valid pointers.
    let code = unsafe { tipover_monitor_update(m, s, &mut out) };
    (code, out)
}

#[test]
fn a_level_code_out_of_range_is_null_with_a_reason_not_undefined_behaviour() {
    assert!(tipover_level_name(7).is_null());
    assert!(last_error().contains('7'), "{}", last_error());
    assert!(tipover_level_name(-1).is_null());
    // SAFETY: a valid static string.
    let name = unsafe { CStr::from_ptr(tipover_level_name(TIPOVER_LEVEL_DANGER)) };
    assert_eq!(name.to_str().unwrap(), "danger");
}

#[test]
fn a_flag_other_than_0_or_1_is_an_error_and_nothing_is_written() {
    let m = monitor(CONVENTIONAL);
    assert!(!m.is_null(), "{}", last_error());
    let mut s = sample(0.0, 0.0);
    s.has_speed = 2;
    let (code, out) = update(m, &s);
    assert_eq!(code, TIPOVER_ERR_INVALID);
    assert!(out.reason.is_null(), "nothing written");
    assert!(last_error().contains("has_speed"), "{}", last_error());
    s.has_speed = 1;
    assert_eq!(update(m, &s).0, TIPOVER_OK);
    // SAFETY: from tipover_monitor_new.
    unsafe { tipover_monitor_free(m) };
}

#[test]
fn null_pointers_and_bad_text_are_errors_with_reasons() {
    // SAFETY: NULL is allowed.
    assert!(unsafe { tipover_monitor_new(ptr::null(), 100.0, 160.0, 35.0) }.is_null());
    assert!(last_error().contains("NULL"));
    assert!(monitor("not a vehicle").is_null());
    assert!(last_error().starts_with("vehicle"), "{}", last_error());
    let m = monitor(CONVENTIONAL);
    let s = sample(0.0, 0.0);
    // SAFETY: NULL is allowed.
    assert_eq!(
        unsafe { tipover_monitor_update(m, &s, ptr::null_mut()) },
        TIPOVER_ERR_NULL
    );
    // SAFETY: from tipover_monitor_new; NULL is ignored.
    unsafe {
        tipover_monitor_free(m);
        tipover_monitor_free(ptr::null_mut());
    }
}

#[test]
fn a_panic_inside_never_reaches_the_caller() {
    // The vehicle text of issue 9, item 8, which made `parse_vehicle` panic:
    // whatever the library does with it now, the call returns.
    let text = CONVENTIONAL
        .replacen("mass_kg = ", "mass_kg = 1e-308 # ", 1)
        .replacen("forward_m = ", "forward_m = 1e-308 # ", 1);
    let m = monitor(&text);
    if m.is_null() {
        assert!(!last_error().is_empty());
    } else {
        // SAFETY: from tipover_monitor_new.
        unsafe { tipover_monitor_free(m) };
    }
}

#[test]
fn a_fault_in_danger_shows_the_fault_and_keeps_danger() {
    let m = monitor(CONVENTIONAL);
    let roll = 40f64.to_radians();
    let mut o = update(m, &sample(0.0, roll)).1;
    for i in 1..100 {
        o = update(m, &sample(i as f64 / 100.0, roll)).1;
    }
    assert_eq!(o.level, TIPOVER_LEVEL_DANGER);
    let mut bad = sample(1.0, roll);
    bad.accel_m_s2[1] = f64::NAN;
    let (code, o) = update(m, &bad);
    assert_eq!(code, TIPOVER_OK);
    assert_eq!(o.level, TIPOVER_LEVEL_DANGER);
    assert_eq!(o.fault, 11, "not finite, accelerometer");
    // SAFETY: a static string.
    let name = unsafe { CStr::from_ptr(o.fault_name) };
    assert_eq!(name.to_str().unwrap(), "not_finite_accelerometer");
    // SAFETY: from tipover_monitor_new.
    unsafe { tipover_monitor_free(m) };
}
