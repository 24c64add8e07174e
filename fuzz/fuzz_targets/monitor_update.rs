//! `Monitor::update` over arbitrary f64 readings: never panics, every output
//! finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tipover::monitor::{Monitor, MonitorConfig, Sample, SensorMounting, SensorRange};
use tipover::DVec3;

#[path = "common.rs"]
mod common;

fn f(chunk: &[u8]) -> f64 {
    let mut b = [0u8; 8];
    b[..chunk.len()].copy_from_slice(chunk);
    f64::from_le_bytes(b)
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let vehicle = common::vehicles()[usize::from(which & 1)];
    let range = SensorRange {
        accel_full_scale_m_s2: 16.0 * 9.80665,
        gyro_full_scale_rad_s: 35.0,
    };
    let config = MonitorConfig::new(SensorMounting::ALIGNED, 100.0, range);
    let mut m = Monitor::new(&vehicle, config).unwrap();
    // Each sample: a flag byte (which optional readings are present, and
    // whether the time is an offset from the last), then 10 f64.
    for s in rest.chunks(81) {
        let flags = s[0];
        let v: Vec<f64> = s[1..].chunks(8).map(f).chain(std::iter::repeat(0.0)).take(10).collect();
        let t_s = v[0];
        let sample = Sample {
            t_s,
            accel_m_s2: DVec3::new(v[1], v[2], v[3]),
            gyro_rad_s: DVec3::new(v[4], v[5], v[6]),
            speed_m_s: (flags & 1 != 0).then_some(v[7]),
            articulation_rad: (flags & 2 != 0).then_some(v[8]),
            steer_rad: (flags & 4 != 0).then_some(v[9]),
        };
        let out = m.update(&sample);
        common::assert_finite(&out);
        if !(t_s.is_finite() && sample.accel_m_s2.is_finite() && sample.gyro_rad_s.is_finite()) {
            assert!(out.fault.is_some(), "{sample:?} {out:?}");
        }
    }
});
