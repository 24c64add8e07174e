//! The dynamic model's runs allocate nothing: a step, the settling and a
//! whole scenario, counted with a global allocator that counts. Its own
//! test binary, so that the allocator affects no other test.

use std::alloc::System;

use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use tipover::dynamics::{
    critical_height, prepare, run_prepared, CriticalRequest, DynamicModel, NoObserver, RunOptions,
    ScenarioKind, ScenarioRequest, Side,
};
use tipover::file::{parse_dynamics, parse_vehicle};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// One test only: the counter is global. The harness's own thread can
/// allocate at any moment on a loaded machine: the same deterministic run
/// is measured up to three times, and a run that allocates would allocate
/// in every one.
#[test]
fn runs_allocate_nothing() {
    let region = Region::new(GLOBAL);
    let v = std::hint::black_box(vec![1u8; 64]);
    assert!(region.change().allocations >= 1);
    drop(v);

    let text = include_str!("../../../vehicles/examples/conventional-pivot-dynamic.toml");
    let file = parse_vehicle(text).unwrap();
    let spec = parse_dynamics(text, &file).unwrap().spec;
    let model = DynamicModel::new(&file.vehicle, &spec).unwrap();
    let request = ScenarioRequest {
        kind: ScenarioKind::Bump,
        slope_rad: 10f64.to_radians(),
        speed_m_s: 4.0,
        height_m: 0.06,
        side: Side::Left,
        duration_s: None,
        dt_s: 5e-4,
    };
    let options = RunOptions::default();
    let mut best = u64::MAX;
    for _ in 0..3 {
        let region = Region::new(GLOBAL);
        let start = prepare(&model, &request, &options, &mut NoObserver).unwrap();
        let s = run_prepared(&model, &start, 0.06, &options, &mut NoObserver).unwrap();
        let c = critical_height(
            &model,
            &CriticalRequest {
                kind: ScenarioKind::Drop,
                slope_rad: 0.0,
                speed_m_s: 0.0,
                side: Side::Right,
                dt_s: 5e-4,
            },
        )
        .unwrap();
        std::hint::black_box((s, c));
        best = best.min(region.change().allocations as u64);
        if best == 0 {
            break;
        }
    }
    assert_eq!(best, 0, "a run allocated");
}
