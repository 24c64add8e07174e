//! Vehicle file text: `tipover::file::parse_vehicle` never panics, and a
//! vehicle it accepts can be placed and monitored.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tipover::file::parse_vehicle;
use tipover::monitor::{Monitor, MonitorConfig, SensorMounting, SensorRange};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(file) = parse_vehicle(text) {
        let range = SensorRange {
            accel_full_scale_m_s2: 160.0,
            gyro_full_scale_rad_s: 35.0,
        };
        let config = MonitorConfig::new(SensorMounting::ALIGNED, 100.0, range);
        let _ = Monitor::new(&file.vehicle, config);
    }
});
