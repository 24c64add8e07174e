//! The dynamic model (MODEL section 11) on the shipped pivoting-axle
//! tractor with its dynamic parameters (7 degrees of freedom): one RK4
//! step, 10 s of simulated time at 0.5 ms, one critical height, and a
//! 5 x 3 table of critical heights over slope and speed on 2 cores.
//! Run: `cargo bench -p tipover-bench --bench dynamics`.
//!
//! Aims (issue 17): a step under 2 us; 10 s under 50 ms on one core; one
//! critical height under 1 s; the table under 10 s on 2 cores.

use divan::black_box;
use glam::{DQuat, DVec3};
use rayon::prelude::*;
use tipover::dynamics::{
    critical_height, rk4_step, run, AxleConditions, CriticalRequest, Environment, Level,
    NoObserver, RunOptions, ScenarioKind, ScenarioRequest, Side, SlopeProfile, State, Tangential,
};

fn main() {
    divan::main();
}

const DT_S: f64 = 5e-4;

/// A state of the drop scenario mid-motion: rolled, moving, on the stops'
/// way, so that every contact law is active.
fn moving(model: &tipover::dynamics::DynamicModel) -> State {
    let c = model.main_cg_m();
    let w = DVec3::new(0.3, 0.05, 0.11);
    State::new(
        c,
        DQuat::from_rotation_x(0.05),
        w.cross(c) + DVec3::new(0.01, -0.02, 0.0),
        w,
        0.02,
        -0.3,
    )
}

/// One classic Runge-Kutta step (four evaluations of the equations:
/// forces at all eight contact points, the 7 x 7 dynamics solved), on a
/// 15 degree slope, rear wheels braked.
#[divan::bench(sample_size = 1000)]
fn rk4_step_7dof(bencher: divan::Bencher) {
    let (_, model) = tipover_bench::conventional_pivot_dynamic();
    let env = Environment {
        ground: Level,
        slope: SlopeProfile::Constant {
            slope_rad: 15f64.to_radians(),
        },
        axles: AxleConditions {
            rear: Tangential::Braked,
            front: Tangential::Rolling,
        },
    };
    let start = moving(&model);
    bencher.bench_local(|| {
        let mut s = black_box(start);
        rk4_step(&model, &env, black_box(1.0), &mut s, DT_S);
        s
    });
}

/// 10 s of simulated time at 0.5 ms (20 000 steps): the `roll` scenario
/// with a 10 s horizon, no time series.
#[divan::bench(sample_count = 20)]
fn ten_seconds(bencher: divan::Bencher) {
    let (_, model) = tipover_bench::conventional_pivot_dynamic();
    let req = ScenarioRequest {
        kind: ScenarioKind::Roll,
        slope_rad: 0.0,
        speed_m_s: 0.0,
        height_m: 0.0,
        side: Side::Left,
        duration_s: Some(10.0),
        dt_s: DT_S,
    };
    bencher.bench_local(|| {
        run(
            &model,
            black_box(&req),
            &RunOptions::default(),
            &mut NoObserver,
        )
        .unwrap()
    });
}

fn bump(slope_deg: f64, speed_m_s: f64) -> CriticalRequest {
    CriticalRequest {
        kind: ScenarioKind::Bump,
        slope_rad: slope_deg.to_radians(),
        speed_m_s,
        side: Side::Left,
        dt_s: DT_S,
    }
}

/// One critical bump height at 4 m/s on 15 degrees (the settling once,
/// then doubling and bisection to 2 mm).
#[divan::bench(sample_count = 5)]
fn critical_bump(bencher: divan::Bencher) {
    let (_, model) = tipover_bench::conventional_pivot_dynamic();
    bencher.bench_local(|| critical_height(&model, black_box(&bump(15.0, 4.0))).unwrap());
}

/// A table of critical bump heights: slopes 0, 5, 10, 15, 20 degrees by
/// speeds 2, 4, 6 m/s, the 15 searches spread over 2 threads.
#[divan::bench(sample_count = 2)]
fn critical_table_5x3_two_cores(bencher: divan::Bencher) {
    let (_, model) = tipover_bench::conventional_pivot_dynamic();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let cells: Vec<(f64, f64)> = [0.0, 5.0, 10.0, 15.0, 20.0]
        .iter()
        .flat_map(|&a| [2.0, 4.0, 6.0].map(|v| (a, v)))
        .collect();
    bencher.bench_local(|| {
        pool.install(|| {
            cells
                .par_iter()
                .map(|&(a, v)| critical_height(&model, &bump(a, v)).map(|c| c.critical_m))
                .collect::<Vec<_>>()
        })
    });
}
