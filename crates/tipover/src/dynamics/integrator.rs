//! Time integration (MODEL section 11): the classic fourth-order
//! Runge-Kutta method at a fixed step, forces evaluated at every stage,
//! and the step checked against the stiffest rate of the model.
//!
//! Cost, estimated before it was written (and measured in
//! `crates/tipover-bench/benches/dynamics.rs`): 17 numbers of state (7
//! degrees of freedom: 14 numbers of position and speed with the
//! quaternion's fourth, and two energy integrals). One evaluation of the
//! equations is about 1500 floating-point operations: the two bodies'
//! pose and the second body's inertia turned into the main axes (about
//! 260, and one sincos), 8 contact points at about 100 each (position,
//! velocity, penetration, the normal law, the lateral and, braked, the
//! longitudinal friction law through one `expm1` each, force and moment),
//! the velocity terms (about 150) and the reduced 4 x 4 Cholesky solve
//! (about 80). Four stages a step: about 6000 operations and 32 to 48
//! exponentials. At 1.5 to 2 operations a cycle for this scalar code on a
//! 3 GHz core that is 1 to 1.3 us, plus 0.3 to 0.5 us for the
//! exponentials: a floor of about 1.5 us a step, under the 2 us aimed at;
//! 10 s at 0.5 ms (20 000 steps) about 30 ms.

use super::environment::Environment;
use super::equations::Evaluation;
use super::ground::EventGround;
use super::linalg::{cholesky, congruence, largest_eigenvalue};
use super::model::{AxleConditions, DynamicModel, Tangential, POINTS};
use super::state::{State, STATE_LEN};
use glam::DVec3;

/// The radius of the largest half disc of the left half-plane inside the
/// classic Runge-Kutta method's region of absolute stability (the region
/// reaches 2.785 on the negative real axis and 2.828 on the imaginary one;
/// it is narrowest, 2.6156, at 122.7 degrees from the positive real axis,
/// computed from |1 + z + z^2/2 + z^3/6 + z^4/24| = 1). A step h with h
/// times the stiffest rate within it is stable for every mode, whatever
/// its damping.
pub const RK4_STABLE_RADIUS: f64 = 2.6;

/// Advance `state` from `t_s` by `h_s` with one classic Runge-Kutta step;
/// the evaluation at the step's start (the first stage) is returned, so
/// that outputs at `t_s` cost no more evaluations.
pub fn rk4_step<G: EventGround>(
    model: &DynamicModel,
    env: &Environment<G>,
    t_s: f64,
    state: &mut State,
    h_s: f64,
) -> Evaluation {
    let y = state.y;
    let e1 = model.evaluate_raw(env, t_s, &y);
    let k1 = e1.rate;
    let k2 = model
        .evaluate_raw(env, t_s + 0.5 * h_s, &axpy(&y, 0.5 * h_s, &k1))
        .rate;
    let k3 = model
        .evaluate_raw(env, t_s + 0.5 * h_s, &axpy(&y, 0.5 * h_s, &k2))
        .rate;
    let k4 = model.evaluate_raw(env, t_s + h_s, &axpy(&y, h_s, &k3)).rate;
    let sixth = h_s / 6.0;
    for i in 0..STATE_LEN {
        state.y[i] = y[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    state.normalise();
    e1
}

#[inline]
fn axpy(y: &[f64; STATE_LEN], a: f64, k: &[f64; STATE_LEN]) -> [f64; STATE_LEN] {
    core::array::from_fn(|i| y[i] + a * k[i])
}

/// Where the classic Runge-Kutta method's region of absolute stability
/// meets the negative real axis: 2.785 (|R(-x)| = 1, R the method's
/// amplification 1 + z + z^2/2 + z^3/6 + z^4/24).
pub const RK4_REAL_LIMIT: f64 = 2.785;

/// The model's stiffest rates, 1/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rates {
    /// rho(M^-1 C): no overdamped (real) eigenvalue is faster.
    pub damping_1_s: f64,
    /// sqrt(rho(M^-1 K)): no underdamped (complex) eigenvalue has a larger
    /// modulus.
    pub oscillation_1_s: f64,
}

/// The step checked against the model's stiffest rates: stable when dt
/// times the damping rate is within [`RK4_REAL_LIMIT`] (every real
/// eigenvalue inside the region) and dt times the oscillation rate within
/// [`RK4_STABLE_RADIUS`] (every complex one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepCheck {
    /// The step, s.
    pub dt_s: f64,
    /// The rates (see [`stiffest_rates`]).
    pub rates: Rates,
}

impl StepCheck {
    /// The share of the longest stable step that `dt_s` is: at most 1 when
    /// stable.
    pub fn used(&self) -> f64 {
        (self.dt_s * self.rates.damping_1_s / RK4_REAL_LIMIT)
            .max(self.dt_s * self.rates.oscillation_1_s / RK4_STABLE_RADIUS)
    }

    /// The longest stable step for these rates, s.
    pub fn max_dt_s(&self) -> f64 {
        self.dt_s / self.used()
    }

    /// The faster of the two rates, 1/s.
    pub fn rate_1_s(&self) -> f64 {
        self.rates.damping_1_s.max(self.rates.oscillation_1_s)
    }

    /// True when the step is within the stability region.
    pub fn is_stable(&self) -> bool {
        self.used() <= 1.0
    }
}

/// The stiffest rates of the model, 1/s, with its contact points loaded at
/// `load_factor` times their level static loads and the joint on its stop:
/// the model linearised at the level pose, M q'' + C q' + K q = 0, with C
/// the tyres' dampers, the friction laws' slopes mu N / eps (laterally at
/// every point, along the heading at braked ones) and the stop's damper,
/// and K the tyres' springs and the stop's. By the eigenvalues' Rayleigh
/// quotients (m l^2 + c l + k = 0), a real eigenvalue has modulus at most
/// rho(M^-1 C) and a complex one at most sqrt(rho(M^-1 K)).
pub fn stiffest_rates(model: &DynamicModel, axles: AxleConditions, load_factor: f64) -> Rates {
    let (m, n) = level_mass_matrix(model);
    let mut c = [[0.0; 7]; 7];
    let mut k = [[0.0; 7]; 7];
    let pts = model.points_m();
    let cg = model.main.cg_m;
    let joint = model.second.map_or(DVec3::ZERO, |s| s.joint_main_m);
    let mu_eps = model.friction.mu / model.friction.eps_m_s;
    for i in 0..POINTS {
        let p = &model.points[i];
        let rho = pts[i] - cg;
        let row = |dir: DVec3| -> [f64; 7] {
            let r = rho.cross(dir);
            let b = if p.body == 1 && n == 7 {
                DVec3::X.cross(pts[i] - joint).dot(dir)
            } else {
                0.0
            };
            [dir.x, dir.y, dir.z, r.x, r.y, r.z, b]
        };
        let add = |into: &mut [[f64; 7]; 7], row: &[f64; 7], coef: f64| {
            for a in 0..7 {
                for b in 0..7 {
                    into[a][b] += coef * row[a] * row[b];
                }
            }
        };
        let z = row(DVec3::Z);
        add(&mut c, &z, p.damping_n_s_m);
        add(&mut k, &z, p.stiffness_n_m);
        let slope = mu_eps * p.preload_n * load_factor;
        add(&mut c, &row(DVec3::Y), slope);
        let axle = if i < 4 { axles.rear } else { axles.front };
        if axle == Tangential::Braked {
            add(&mut c, &row(DVec3::X), slope);
        }
    }
    if let (Some(st), 7) = (&model.stops, n) {
        c[6][6] += st.law.damping_n_m_s_rad;
        k[6][6] += st.law.stiffness_n_m_rad;
    }
    let l = cholesky(&m, n);
    let rho_c = largest_eigenvalue(&congruence(&l, &c, n), n);
    let rho_k = largest_eigenvalue(&congruence(&l, &k, n), n);
    Rates {
        damping_1_s: rho_c.max(0.0),
        oscillation_1_s: libm::sqrt(rho_k.max(0.0)),
    }
}

/// The mass matrix in the generalised speeds (centre of gravity velocity,
/// angular velocity, joint rate) at the level pose, and its size (6 or 7).
fn level_mass_matrix(model: &DynamicModel) -> ([[f64; 7]; 7], usize) {
    let y = State::new(
        model.main.cg_m,
        glam::DQuat::IDENTITY,
        DVec3::ZERO,
        DVec3::ZERO,
        0.0,
        0.0,
    )
    .y;
    let kin = model.kinematics(&y);
    let m2 = model.second.map_or(0.0, |s| s.body.mass_kg);
    let u = DVec3::X;
    let dv = u.cross(kin.d);
    let s = kin.s;
    let mut m = [[0.0; 7]; 7];
    for i in 0..3 {
        m[i][i] = model.mass_kg;
    }
    // M_aw = -m2 [s], so that M_aw w = -m2 s x w.
    let skew = [[0.0, -s.z, s.y], [s.z, 0.0, -s.x], [-s.y, s.x, 0.0]];
    let ss = [
        [s.x * s.x - s.length_squared(), s.x * s.y, s.x * s.z],
        [s.y * s.x, s.y * s.y - s.length_squared(), s.y * s.z],
        [s.z * s.x, s.z * s.y, s.z * s.z - s.length_squared()],
    ];
    let i1 = model.main.inertia;
    let i2 = kin.i_2;
    for a in 0..3 {
        for b in 0..3 {
            m[a][3 + b] = -m2 * skew[a][b];
            m[3 + b][a] = m[a][3 + b];
            m[3 + a][3 + b] = i1.col(b)[a] + i2.col(b)[a] - m2 * ss[a][b];
        }
    }
    let n = if model.has_joint() {
        let wb = i2 * u + s.cross(dv) * m2;
        for a in 0..3 {
            m[a][6] = m2 * dv[a];
            m[6][a] = m[a][6];
            m[3 + a][6] = wb[a];
            m[6][3 + a] = wb[a];
        }
        m[6][6] = u.dot(i2 * u) + m2 * dv.dot(dv);
        7
    } else {
        6
    };
    (m, n)
}

/// The check of `dt_s` for `model` under `axles`, at `load_factor` times
/// the level static loads.
pub fn check_step(
    model: &DynamicModel,
    axles: AxleConditions,
    dt_s: f64,
    load_factor: f64,
) -> StepCheck {
    StepCheck {
        dt_s,
        rates: stiffest_rates(model, axles, load_factor),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_real_limit_is_the_regions_edge() {
        let r = |x: f64| 1.0 - x + x * x / 2.0 - x * x * x / 6.0 + x * x * x * x / 24.0;
        assert!(r(RK4_REAL_LIMIT).abs() <= 1.0);
        assert!(r(RK4_REAL_LIMIT + 0.001).abs() > 1.0);
    }

    #[test]
    fn the_stable_radius_is_inside_the_region() {
        // |R(z)| <= 1 on the half circle of that radius in the left half-plane.
        for i in 0..=180 {
            let th = core::f64::consts::FRAC_PI_2 + core::f64::consts::FRAC_PI_2 * i as f64 / 180.0;
            let (zr, zi) = (
                RK4_STABLE_RADIUS * libm::cos(th),
                RK4_STABLE_RADIUS * libm::sin(th),
            );
            // R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 in complex arithmetic.
            let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
            let z = (zr, zi);
            let z2 = mul(z, z);
            let z3 = mul(z2, z);
            let z4 = mul(z3, z);
            let r = (
                1.0 + z.0 + z2.0 / 2.0 + z3.0 / 6.0 + z4.0 / 24.0,
                z.1 + z2.1 / 2.0 + z3.1 / 6.0 + z4.1 / 24.0,
            );
            assert!(r.0 * r.0 + r.1 * r.1 <= 1.0, "{th}");
        }
    }
}
