//! The CSV reader of `tipover monitor` over arbitrary bytes, its samples fed
//! to the monitor: never panics, memory bounded, every output finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tipover::monitor::{Monitor, MonitorConfig, SensorMounting, SensorRange};
use tipover_cli::stream::{Event, SampleReader};

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let vehicle = common::vehicles()[data.len() & 1];
    let range = SensorRange {
        accel_full_scale_m_s2: 16.0 * 9.80665,
        gyro_full_scale_rad_s: 35.0,
    };
    let config = MonitorConfig::new(SensorMounting::ALIGNED, 100.0, range);
    let mut m = Monitor::new(&vehicle, config).unwrap();
    let mut reader = SampleReader::new(data);
    while let Ok(Some(event)) = reader.next_event() {
        if let Event::Sample { sample, .. } = event {
            common::assert_finite(&m.update(&sample));
        }
    }
});
