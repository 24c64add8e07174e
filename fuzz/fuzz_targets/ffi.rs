//! The C entry points with arbitrary arguments: no panic crosses (one that
//! did would abort, which libFuzzer reports), every integer is checked.
#![no_main]
#![allow(unsafe_code)]

use std::ffi::CString;
use std::sync::Once;

use libfuzzer_sys::fuzz_target;
use tipover_ffi::*;

const VEHICLE: &str = concat!(include_str!("../../vehicles/mazzetto2013-articulated.toml"), "\0");

static QUIET: Once = Once::new();

fn f(chunk: &[u8]) -> f64 {
    let mut b = [0u8; 8];
    b[..chunk.len()].copy_from_slice(chunk);
    f64::from_le_bytes(b)
}

fn i(chunk: &[u8]) -> i32 {
    let mut b = [0u8; 4];
    b[..chunk.len()].copy_from_slice(chunk);
    i32::from_le_bytes(b)
}

fuzz_target!(|data: &[u8]| {
    // libfuzzer-sys aborts on every panic, even one caught: the interface
    // catches them by design, so only an uncaught one (which aborts by
    // itself at the extern "C" boundary) must count.
    QUIET.call_once(|| std::panic::set_hook(Box::new(|_| {})));
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if mode & 1 == 1 {
        // Arbitrary vehicle text and settings.
        let (nums, text) = rest.split_at(rest.len().min(24));
        let n: Vec<f64> = nums.chunks(8).map(f).chain(std::iter::repeat(100.0)).take(3).collect();
        let Ok(text) = CString::new(text) else {
            return;
        };
        // SAFETY: a NUL-terminated string.
        let m = unsafe { tipover_monitor_new(text.as_ptr(), n[0], n[1], n[2]) };
        // SAFETY: from tipover_monitor_new (or NULL, ignored).
        unsafe { tipover_monitor_free(m) };
        let _ = tipover_last_error();
        return;
    }
    // SAFETY: a NUL-terminated string.
    let m = unsafe { tipover_monitor_new(VEHICLE.as_ptr().cast(), 100.0, 156.9, 35.0) };
    assert!(!m.is_null());
    for s in rest.chunks(9 * 8 + 3 * 4 + 4) {
        let v: Vec<f64> = s.chunks(8).take(9).map(f).chain(std::iter::repeat(0.0)).take(9).collect();
        let ints: Vec<i32> = s.get(72..).unwrap_or(&[]).chunks(4).map(i).chain(std::iter::repeat(1)).take(4).collect();
        let sample = TipoverSample {
            t_s: v[0],
            accel_m_s2: [v[1], v[2], v[3]],
            gyro_rad_s: [v[4], v[5], v[6]],
            speed_m_s: v[7],
            articulation_rad: v[8],
            steer_rad: v[8],
            has_speed: ints[0],
            has_articulation: ints[1],
            has_steer: ints[2],
        };
        // SAFETY: all-zero is a valid TipoverOutput.
        let mut out: TipoverOutput = unsafe { std::mem::zeroed() };
        // SAFETY: valid pointers.
        let code = unsafe { tipover_monitor_update(m, &sample, &mut out) };
        let flags_ok = [ints[0], ints[1], ints[2]].iter().all(|x| *x == 0 || *x == 1);
        assert_eq!(code == TIPOVER_OK, flags_ok, "{code}");
        if code == TIPOVER_OK {
            assert!((0..=2).contains(&out.level));
            assert!(!tipover_level_name(out.level).is_null());
        }
        let named = tipover_level_name(ints[3]);
        assert_eq!(named.is_null(), !(0..=2).contains(&ints[3]));
    }
    // SAFETY: from tipover_monitor_new.
    unsafe { tipover_monitor_free(m) };
});
