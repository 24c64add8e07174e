//! `n` RK4 steps of the dynamic model on the shipped pivoting-axle
//! tractor, for instruction counts:
//! `valgrind --tool=callgrind target/release/examples/dynamics_steps 2000`
//! and with 1000; the difference over 1000 is the instructions of a step.

use glam::{DQuat, DVec3};
use tipover::dynamics::{
    rk4_step, AxleConditions, Environment, Level, SlopeProfile, State, Tangential,
};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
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
    let c = model.main_cg_m();
    let w = DVec3::new(0.3, 0.05, 0.11);
    let mut s = State::new(c, DQuat::from_rotation_x(0.05), w.cross(c), w, 0.02, -0.3);
    for i in 0..n {
        rk4_step(&model, &env, i as f64 * 5e-4, &mut s, 5e-4);
    }
    println!("{:?}", s.cg_m());
}
