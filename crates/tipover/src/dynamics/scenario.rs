//! The scenarios of the dynamic model (MODEL section 11), defined so that
//! their results can be compared with another program's:
//!
//! - `roll`: level ground, all wheels rolling; at t = 0 the main body turns
//!   at 0.3 rad/s of roll about the line e from the rear axle centre (on
//!   the ground) to the joint (with angular velocity (0.3 / e_x) e), the
//!   second body does not roll (the joint's rate is -0.3 rad/s), nothing
//!   else moves. The summary has the damped sine fitted to the roll.
//! - `drop`: rear wheels braked, front rolling, at rest on the slope; at
//!   t = 0.5 s the plate under the named side's wheels (left is uphill)
//!   falls by the height over 0.05 s; horizon 4.5 s.
//! - `bump`: all wheels rolling, coasting along the contour at V; a
//!   half-sine bump of the height, 0.6 m long, under the named side's
//!   wheels, starting (front axle's distance + 0.5 V) ahead of the rear
//!   axle centre at t = 0, so that the front tyres meet it at 0.5 s;
//!   horizon 0.5 + 1.8 / V + 3 s.
//! - `tilt-ramp`: rear braked, front rolling, at rest on level ground; the
//!   slope rises at a constant rate to its final value over the duration
//!   (default 1 degree a second); the first lift and the slope then.
//!
//! A sloped `drop` or `bump` starts at rest (or at V along X) in the level
//! pose with zero deflection; the slope is ramped in as
//! a (1 - cos(pi t / 2)) / 2 over 2 s and held for 1.5 s; the scenario's
//! clock starts then, in the settled creep ([`prepare`]). On level ground
//! that start is already at rest (or in uniform motion), and is skipped.
//! Horizons are extended in 0.5 s steps, up to 4 s more, while the roll
//! relative to the true vertical exceeds 25 degrees; a run stops at the
//! overturn (|roll + slope| > 75 degrees).

use glam::{DQuat, DVec2, DVec3};

use super::environment::{Environment, SlopeProfile, SLOPE_HOLD_S, SLOPE_RAMP_S};
use super::ground::{
    EventGround, GroundSample, HalfSineBump, PlateDrop, Side, BUMP_LENGTH_M, DROP_RAMP_S,
};
use super::integrator::{check_step, rk4_step, StepCheck};
use super::model::{AxleConditions, DynamicModel, Tangential};
use super::output::{Observer, Summary, Tracker};
use super::state::{Attitude, State};

/// The overturn angle: |roll + slope| beyond it is an overturn, rad (75
/// degrees).
pub const OVERTURN_RAD: f64 = 75.0 * core::f64::consts::PI / 180.0;
/// The roll beyond which a horizon is extended, rad (25 degrees).
pub const EXTEND_ABOVE_RAD: f64 = 25.0 * core::f64::consts::PI / 180.0;
/// Each extension of a horizon, s.
pub const EXTEND_STEP_S: f64 = 0.5;
/// The most a horizon is extended, s.
pub const MAX_EXTENSION_S: f64 = 4.0;
/// The `roll` scenario's initial roll rate, rad/s.
pub const ROLL_RATE_RAD_S: f64 = 0.3;
/// The `roll` scenario's horizon when none is given, s (about six periods
/// of a tractor's roll on its tyres).
pub const ROLL_HORIZON_S: f64 = 4.0;
/// When the `drop` scenario's plate starts to fall, scenario time, s.
pub const DROP_START_S: f64 = 0.5;
/// The `drop` scenario's horizon, s.
pub const DROP_HORIZON_S: f64 = 4.5;
/// The `tilt-ramp` scenario's rate when no duration is given, rad/s (1
/// degree a second).
pub const TILT_RAMP_RATE_RAD_S: f64 = core::f64::consts::PI / 180.0;

/// Largest slope, rad (60 degrees).
pub const MAX_SLOPE_RAD: f64 = 60.0 * core::f64::consts::PI / 180.0;
/// Largest speed, m/s (72 km/h).
pub const MAX_SPEED_M_S: f64 = 20.0;
/// Smallest speed for a bump, m/s (its horizon grows as 1.8 / V).
pub const MIN_BUMP_SPEED_M_S: f64 = 0.1;
/// Largest drop or bump height, m.
pub const MAX_HEIGHT_M: f64 = 5.0;
/// Largest duration, s.
pub const MAX_DURATION_S: f64 = 600.0;
/// Smallest step, s.
pub const MIN_DT_S: f64 = 1e-6;
/// Largest step, s.
pub const MAX_DT_S: f64 = 0.01;
/// The most steps a run may take (about a minute of computing).
pub const MAX_STEPS: f64 = 2e7;

/// A scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ScenarioKind {
    /// A roll vibration on level ground.
    Roll,
    /// A plate under one side drops.
    Drop,
    /// A bump under one side at speed.
    Bump,
    /// A slow tilt.
    TiltRamp,
}

impl ScenarioKind {
    /// `roll`, `drop`, `bump`, `tilt-ramp`.
    pub fn name(&self) -> &'static str {
        match self {
            ScenarioKind::Roll => "roll",
            ScenarioKind::Drop => "drop",
            ScenarioKind::Bump => "bump",
            ScenarioKind::TiltRamp => "tilt-ramp",
        }
    }

    /// Each axle's tangential condition in this scenario.
    pub fn axles(&self) -> AxleConditions {
        let braked_rear = AxleConditions {
            rear: Tangential::Braked,
            front: Tangential::Rolling,
        };
        match self {
            ScenarioKind::Drop | ScenarioKind::TiltRamp => braked_rear,
            ScenarioKind::Roll | ScenarioKind::Bump => AxleConditions {
                rear: Tangential::Rolling,
                front: Tangential::Rolling,
            },
        }
    }
}

/// A run asked for, its limits checked in one place ([`ScenarioRequest::check`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenarioRequest {
    /// The scenario.
    pub kind: ScenarioKind,
    /// The slope, rad, in [-60, 60] degrees (positive: the ground rises to
    /// the vehicle's left); 0 for `roll`; the final slope of `tilt-ramp`.
    pub slope_rad: f64,
    /// Speed along the contour, m/s: `bump` only, in [0.1, 20].
    pub speed_m_s: f64,
    /// The drop's depth or the bump's height, m, in [0, 5].
    pub height_m: f64,
    /// The side of the drop or the bump.
    pub side: Side,
    /// The horizon (for `tilt-ramp` the ramp's duration), s, in (0, 600];
    /// `None`: the scenario's own.
    pub duration_s: Option<f64>,
    /// The step, s, in [1e-6, 0.01].
    pub dt_s: f64,
}

/// A request outside its limits.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RequestError {
    /// A value outside its range.
    #[error("`{field}` = {value}: {expected}")]
    OutOfRange {
        /// The request's field (the CLI's flag without dashes).
        field: &'static str,
        /// The value, SI.
        value: f64,
        /// What would be right.
        expected: &'static str,
    },
    /// Too many steps.
    #[error("{steps:.0} steps of {dt_s} s asked for, more than the limit of 2e7: take a longer step or a shorter duration")]
    TooManySteps {
        /// Steps the run would take.
        steps: f64,
        /// The step, s.
        dt_s: f64,
    },
}

fn range(
    field: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), RequestError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(RequestError::OutOfRange {
            field,
            value,
            expected,
        })
    }
}

impl ScenarioRequest {
    /// Check every limit; the one place they are written.
    pub fn check(&self) -> Result<(), RequestError> {
        range(
            "slope",
            self.slope_rad,
            self.slope_rad.abs() <= MAX_SLOPE_RAD,
            "must be from -60 to 60 degrees",
        )?;
        range(
            "dt",
            self.dt_s,
            (MIN_DT_S..=MAX_DT_S).contains(&self.dt_s),
            "must be from 1e-6 s to 0.01 s",
        )?;
        range(
            "height",
            self.height_m,
            (0.0..=MAX_HEIGHT_M).contains(&self.height_m),
            "must be from 0 to 5 m",
        )?;
        match self.kind {
            ScenarioKind::Bump => range(
                "speed",
                self.speed_m_s,
                (MIN_BUMP_SPEED_M_S..=MAX_SPEED_M_S).contains(&self.speed_m_s),
                "a bump is met at speed: from 0.1 to 20 m/s",
            )?,
            _ => range(
                "speed",
                self.speed_m_s,
                self.speed_m_s == 0.0,
                "only a bump is met at speed: 0 for roll, drop and tilt-ramp",
            )?,
        }
        if self.kind == ScenarioKind::Roll {
            range(
                "slope",
                self.slope_rad,
                self.slope_rad == 0.0,
                "the roll vibration runs on level ground: 0",
            )?;
        }
        if self.kind == ScenarioKind::TiltRamp {
            range(
                "slope",
                self.slope_rad,
                self.slope_rad != 0.0,
                "the final slope of a tilt ramp must not be 0",
            )?;
        }
        if let Some(d) = self.duration_s {
            range(
                "duration",
                d,
                d > 0.0 && d <= MAX_DURATION_S,
                "must be greater than 0 s and at most 600 s",
            )?;
        }
        let steps = self.simulated_s() / self.dt_s;
        if !(steps <= MAX_STEPS) {
            return Err(RequestError::TooManySteps {
                steps,
                dt_s: self.dt_s,
            });
        }
        Ok(())
    }

    /// The horizon before any extension, scenario time, s.
    pub fn horizon_s(&self) -> f64 {
        self.duration_s.unwrap_or(match self.kind {
            ScenarioKind::Roll => ROLL_HORIZON_S,
            ScenarioKind::Drop => DROP_HORIZON_S,
            ScenarioKind::Bump => 0.5 + 1.8 / self.speed_m_s + 3.0,
            ScenarioKind::TiltRamp => self.slope_rad.abs() / TILT_RAMP_RATE_RAD_S,
        })
    }

    /// True when the run starts by ramping the slope in and settling.
    pub fn settles(&self) -> bool {
        matches!(self.kind, ScenarioKind::Drop | ScenarioKind::Bump) && self.slope_rad != 0.0
    }

    /// The longest simulated time, settling and extensions included, s.
    pub fn simulated_s(&self) -> f64 {
        let settle = if self.settles() {
            SLOPE_RAMP_S + SLOPE_HOLD_S
        } else {
            0.0
        };
        settle + self.horizon_s() + MAX_EXTENSION_S
    }

    /// The slope in simulation time.
    pub fn slope_profile(&self) -> SlopeProfile {
        match self.kind {
            ScenarioKind::TiltRamp => SlopeProfile::Linear {
                rate_rad_s: self.slope_rad / self.horizon_s(),
                max_rad: self.slope_rad,
            },
            _ if self.settles() => SlopeProfile::RampIn {
                slope_rad: self.slope_rad,
                ramp_s: SLOPE_RAMP_S,
            },
            _ => SlopeProfile::Constant {
                slope_rad: self.slope_rad,
            },
        }
    }
}

/// Settings of a run's outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    /// Interval between samples of the time series, s (rounded to whole
    /// steps, at least one).
    pub sample_interval_s: f64,
    /// Where the IMU is, main body's frame, m.
    pub imu_at_m: DVec3,
}

/// The most samples a second of the time series, Hz.
pub const MAX_SAMPLE_RATE_HZ: f64 = 1e5;

impl RunOptions {
    /// Check the options: a sample interval of at least 1e-5 s (at most
    /// 100 000 samples a second; infinite: none but the first), the IMU
    /// within 100 m of the main frame's origin.
    pub fn check(&self) -> Result<(), RequestError> {
        let i = self.sample_interval_s;
        if !(i >= 1.0 / MAX_SAMPLE_RATE_HZ) {
            return Err(RequestError::OutOfRange {
                field: "rate-hz",
                value: 1.0 / i,
                expected: "must be greater than 0 and at most 100000 samples a second",
            });
        }
        let a = self.imu_at_m;
        if !(a.is_finite() && a.abs().max_element() <= crate::vehicle::MAX_LENGTH_M) {
            return Err(RequestError::OutOfRange {
                field: "imu-at",
                value: a.abs().max_element(),
                expected: "each coordinate must be a finite number from -100 to 100 m",
            });
        }
        Ok(())
    }
}

impl Default for RunOptions {
    /// A sample every millisecond, the IMU at the rear axle centre on the
    /// ground (an output setting, not a physical parameter).
    fn default() -> Self {
        Self {
            sample_interval_s: 1e-3,
            imu_at_m: DVec3::ZERO,
        }
    }
}

/// Why a run did not give a result.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The request is outside its limits.
    #[error(transparent)]
    Request(#[from] RequestError),
    /// The step is beyond the stability of the method for the model's
    /// stiffest rate.
    #[error("the step {dt_s} s is too long for this vehicle: its stiffest rates are {damping_1_s:.0} 1/s of damping (tyres' dampers, friction's slope mu N / eps, stops) and {oscillation_1_s:.0} 1/s of oscillation (springs), beyond RK4's stability (dt x rate at most 2.785 and 2.6); take at most {max_dt_s:.2e} s")]
    StepTooLarge {
        /// The step, s.
        dt_s: f64,
        /// The damping rate, 1/s.
        damping_1_s: f64,
        /// The oscillation rate, 1/s.
        oscillation_1_s: f64,
        /// The longest stable step, s.
        max_dt_s: f64,
    },
    /// The integration left the finite numbers.
    #[error("the integration diverged at scenario time {t_s:.4} s (a state that is not finite)")]
    Diverged {
        /// When, scenario time, s.
        t_s: f64,
    },
}

/// A run's start: the state at scenario time 0 (after any settling).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prepared {
    /// The request (its height is replaced by each run's).
    pub request: ScenarioRequest,
    /// The state at scenario time 0.
    pub state: State,
    /// The simulation time of scenario time 0, s.
    pub t0_s: f64,
    /// The step's check.
    pub step: StepCheck,
    /// The axle load factor (total normal force over its static one)
    /// beyond which the step leaves RK4's stability.
    pub stable_load_factor: f64,
}

/// The ground of a scenario.
#[derive(Clone, Copy, Debug)]
enum ScenarioGround {
    Level,
    Drop(PlateDrop),
    Bump(HalfSineBump),
}

impl EventGround for ScenarioGround {
    #[inline]
    fn sample(&self, t_s: f64, xy: DVec2, wheel: usize) -> Option<GroundSample> {
        match self {
            ScenarioGround::Level => Some(GroundSample::LEVEL),
            ScenarioGround::Drop(d) => d.sample(t_s, xy, wheel),
            ScenarioGround::Bump(b) => b.sample(t_s, xy, wheel),
        }
    }
}

/// The initial state of a scenario before any settling: the level pose
/// with zero deflection, at rest, at V along X, or turning for `roll`.
fn initial_state(model: &DynamicModel, req: &ScenarioRequest) -> State {
    let c = model.main.cg_m;
    match req.kind {
        ScenarioKind::Roll => {
            let e = model.roll_line;
            let w = e * (ROLL_RATE_RAD_S / e.x);
            let joint_rate = if model.has_joint() {
                -ROLL_RATE_RAD_S
            } else {
                0.0
            };
            State::new(c, DQuat::IDENTITY, w.cross(c), w, 0.0, joint_rate)
        }
        _ => State::new(
            c,
            DQuat::IDENTITY,
            DVec3::X * req.speed_m_s,
            DVec3::ZERO,
            0.0,
            0.0,
        ),
    }
}

/// Steps between samples for an interval.
fn stride(options: &RunOptions, dt_s: f64) -> u64 {
    let n = libm::round(options.sample_interval_s / dt_s);
    if !(n >= 1.0) {
        1
    } else if n >= 1e18 {
        u64::MAX
    } else {
        n as u64
    }
}

/// Check the request and the step, and settle a sloped scenario: the state
/// at scenario time 0. The settling's samples (negative scenario times) go
/// to `observer`.
pub fn prepare<O: Observer>(
    model: &DynamicModel,
    request: &ScenarioRequest,
    options: &RunOptions,
    observer: &mut O,
) -> Result<Prepared, RunError> {
    request.check()?;
    options.check()?;
    let axles = request.kind.axles();
    let step = check_step(model, axles, request.dt_s, 1.0);
    if !step.is_stable() {
        return Err(RunError::StepTooLarge {
            dt_s: step.dt_s,
            damping_1_s: step.rates.damping_1_s,
            oscillation_1_s: step.rates.oscillation_1_s,
            max_dt_s: step.max_dt_s(),
        });
    }
    let mut state = initial_state(model, request);
    let mut t0_s = 0.0;
    if request.settles() {
        let env = Environment {
            ground: ScenarioGround::Level,
            slope: request.slope_profile(),
            axles,
        };
        let settle = SLOPE_RAMP_S + SLOPE_HOLD_S;
        let n = libm::round(settle / request.dt_s) as u64;
        let every = stride(options, request.dt_s);
        for i in 0..n {
            let t = i as f64 * request.dt_s;
            let before = state;
            let e = rk4_step(model, &env, t, &mut state, request.dt_s);
            if i % every == 0 && observer.wants_samples() {
                observer.sample(&model.sample_of(
                    &env,
                    t,
                    t - settle,
                    &before,
                    &e,
                    options.imu_at_m,
                ));
            }
            if !state.is_finite() {
                return Err(RunError::Diverged { t_s: t - settle });
            }
        }
        t0_s = n as f64 * request.dt_s;
    }
    Ok(Prepared {
        request: *request,
        state,
        t0_s,
        step,
        stable_load_factor: stable_load_factor(model, axles, request.dt_s),
    })
}

/// The largest axle load factor f (the friction laws' slopes at f times
/// the static loads) at which `dt_s` stays within RK4's stability: found by
/// bisection to 1 %, infinite when even 100 is stable.
fn stable_load_factor(model: &DynamicModel, axles: AxleConditions, dt_s: f64) -> f64 {
    let stable = |f: f64| check_step(model, axles, dt_s, f).is_stable();
    let (mut lo, mut hi) = (1.0, 100.0);
    if stable(hi) {
        return f64::INFINITY;
    }
    while hi / lo > 1.01 {
        let mid = libm::sqrt(lo * hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Run a scenario: [`prepare`], then [`run_prepared`] at the request's height.
pub fn run<O: Observer>(
    model: &DynamicModel,
    request: &ScenarioRequest,
    options: &RunOptions,
    observer: &mut O,
) -> Result<Summary, RunError> {
    let p = prepare(model, request, options, observer)?;
    run_prepared(model, &p, request.height_m, options, observer)
}

/// Run a prepared scenario with the drop's depth or the bump's height
/// `height_m` (checked as the request's), from scenario time 0 to its
/// horizon (extended while the roll is large), stopping at an overturn.
pub fn run_prepared<O: Observer>(
    model: &DynamicModel,
    prepared: &Prepared,
    height_m: f64,
    options: &RunOptions,
    observer: &mut O,
) -> Result<Summary, RunError> {
    let req = ScenarioRequest {
        height_m,
        ..prepared.request
    };
    req.check()?;
    let dt = req.dt_s;
    let t0 = prepared.t0_s;
    let mut state = prepared.state;
    let origin_x = state.cg_m().x - (state.rotation() * model.main.cg_m).x;
    let ground = match req.kind {
        ScenarioKind::Drop => ScenarioGround::Drop(PlateDrop {
            side: req.side,
            start_s: t0 + DROP_START_S,
            depth_m: height_m,
            ramp_s: DROP_RAMP_S,
        }),
        ScenarioKind::Bump => ScenarioGround::Bump(HalfSineBump {
            side: req.side,
            start_x_m: origin_x + model.front_axle_x_m + 0.5 * req.speed_m_s,
            height_m,
            length_m: BUMP_LENGTH_M,
        }),
        ScenarioKind::Roll | ScenarioKind::TiltRamp => ScenarioGround::Level,
    };
    let axles = req.kind.axles();
    let env = Environment {
        ground,
        slope: req.slope_profile(),
        axles,
    };
    let mut tracker = Tracker::new(
        model,
        req.kind,
        req.slope_rad,
        height_m,
        prepared.step,
        prepared.stable_load_factor,
    );
    let every = stride(options, dt);
    let base = req.horizon_s();
    let mut end = base;
    let mut i: u64 = 0;
    loop {
        let t_s = i as f64 * dt;
        let t_sim = t0 + t_s;
        let before = state;
        let e = rk4_step(model, &env, t_sim, &mut state, dt);
        let slope = env.slope.slope_rad(t_sim);
        let roll = Attitude::of(&before.rotation()).roll_rad;
        tracker.update(model, t_s, slope, roll, &before, &e);
        if i % every == 0 && observer.wants_samples() {
            observer.sample(&model.sample_of(&env, t_sim, t_s, &before, &e, options.imu_at_m));
        }
        if i % 4096 == 0 {
            observer.progress(t_s, end);
        }
        if (roll + slope).abs() > OVERTURN_RAD {
            tracker.summary.overturn = true;
            tracker.summary.t_overturn_s = Some(t_s);
            if i % every != 0 && observer.wants_samples() {
                observer.sample(&model.sample_of(&env, t_sim, t_s, &before, &e, options.imu_at_m));
            }
            break;
        }
        if !state.is_finite() {
            return Err(RunError::Diverged { t_s });
        }
        i += 1;
        let t_next = i as f64 * dt;
        if t_next > end - 0.5 * dt {
            let world_roll =
                Attitude::of(&state.rotation()).roll_rad + env.slope.slope_rad(t0 + t_next);
            if world_roll.abs() > EXTEND_ABOVE_RAD && end < base + MAX_EXTENSION_S - 1e-9 {
                end += EXTEND_STEP_S;
            } else {
                // The end state itself.
                let t_end = t0 + t_next;
                let e = model.evaluate_raw(&env, t_end, &state.y);
                let roll = Attitude::of(&state.rotation()).roll_rad;
                tracker.update(model, t_next, env.slope.slope_rad(t_end), roll, &state, &e);
                if (roll + env.slope.slope_rad(t_end)).abs() > OVERTURN_RAD {
                    tracker.summary.overturn = true;
                    tracker.summary.t_overturn_s = Some(t_next);
                }
                break;
            }
        }
    }
    observer.progress(end, end);
    let at_peak = check_step(model, axles, dt, tracker.summary.peak_load_factor);
    Ok(tracker.finish(at_peak))
}
