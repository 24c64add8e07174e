//! The real-time monitor, one sample: fault checks, bias, attitude, static
//! and dynamic indices through the support polygon, trend and warning level.
//! Run: `cargo bench -p tipover-bench --bench monitor`.
//!
//! The samples are made beforehand by the seeded synthetic generator
//! (`tipover_imu_sim`), so that only `update` is timed.

use divan::black_box;
use tipover::monitor::{Monitor, MonitorConfig, Sample, SensorMounting, SensorRange};
use tipover::DVec3;
use tipover_imu_sim::{CircleDrive, Scenario, SensorModel, Trace};

fn main() {
    divan::main();
}

const RATE_HZ: f64 = 100.0;

fn samples(vehicle: &tipover::vehicle::Vehicle) -> Vec<Sample> {
    let sensor = SensorModel {
        accel_noise_m_s2: 0.05,
        gyro_noise_rad_s: 0.002,
        gyro_bias_rad_s: DVec3::new(0.004, -0.003, 0.005),
        accel_bias_m_s2: DVec3::ZERO,
        mounting: SensorMounting::ALIGNED,
    };
    let scenario = Scenario::Circle(CircleDrive {
        slope_rad: 0.26,
        radius_m: 5.0,
        speed_m_s: 3.0,
        start_phi_rad: 0.0,
    });
    Trace::new(vehicle, scenario, sensor, RATE_HZ, 100.0, 1)
        .unwrap()
        .map(|p| p.sample)
        .collect()
}

fn config() -> MonitorConfig {
    let range = SensorRange {
        accel_full_scale_m_s2: 16.0 * 9.80665,
        gyro_full_scale_rad_s: 35.0,
    };
    MonitorConfig::new(SensorMounting::ALIGNED, RATE_HZ, range)
}

/// One `Monitor::update` on a trace of driving the circle at 3 m/s (the
/// articulated tractor's samples carry the articulation angle, constant here,
/// so the support is not rebuilt). The pivoting-axle tractor goes through
/// the statics core at every sample, warm from the sample before.
#[divan::bench(args = ["articulated", "conventional", "pivot"])]
fn update(bencher: divan::Bencher, tractor: &str) {
    let vehicle = match tractor {
        "articulated" => tipover_bench::articulated(),
        "pivot" => tipover_bench::conventional_pivot(),
        _ => tipover_bench::conventional(),
    };
    let trace = samples(&vehicle);
    let mut monitor = Monitor::new(&vehicle, config()).unwrap();
    let mut i = 0usize;
    let mut offset = 0.0;
    let period = trace.len() as f64 / RATE_HZ;
    bencher.bench_local(|| {
        let mut s = trace[i];
        s.t_s += offset;
        i += 1;
        if i == trace.len() {
            i = 0;
            offset += period;
        }
        black_box(monitor.update(black_box(&s)))
    });
}

/// One update whose articulation changes every sample by more than the
/// rebuild tolerance: the support polygon rebuilt each time (the worst case).
#[divan::bench]
fn update_rebuilding_support(bencher: divan::Bencher) {
    let vehicle = tipover_bench::articulated();
    let trace = samples(&vehicle);
    let mut monitor = Monitor::new(&vehicle, config()).unwrap();
    let mut i = 0usize;
    let mut offset = 0.0;
    let period = trace.len() as f64 / RATE_HZ;
    bencher.bench_local(|| {
        let mut s = trace[i];
        s.t_s += offset;
        s.articulation_rad = Some(if i % 2 == 0 { 0.2 } else { 0.25 });
        i += 1;
        if i == trace.len() {
            i = 0;
            offset += period;
        }
        black_box(monitor.update(black_box(&s)))
    });
}
