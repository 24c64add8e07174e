//! Outputs of a run (MODEL section 11): a time series, one [`Sample`] at a
//! time to an [`Observer`], and a [`Summary`] accumulated over the run
//! (fixed storage, no allocation).

use glam::DVec3;

use super::environment::Environment;
use super::equations::Evaluation;
use super::fit::{fit_damped_sine, DampedSine, RollRecord};
use super::ground::EventGround;
use super::integrator::StepCheck;
use super::model::{DynamicModel, POINTS};
use super::scenario::ScenarioKind;
use super::state::{Attitude, State};

/// What an IMU fixed to the main body reads, body axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuReading {
    /// Specific force (acceleration less gravity), m/s^2: 1 g up at rest.
    pub specific_force_m_s2: DVec3,
    /// Angular rate, rad/s.
    pub rate_rad_s: DVec3,
}

/// One row of the time series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Scenario time, s (negative while the slope is ramped in and held).
    pub t_s: f64,
    /// The slope at that time, rad.
    pub slope_rad: f64,
    /// The main body's attitude relative to the ground plane.
    pub attitude: Attitude,
    /// Roll relative to the true vertical: roll + slope, rad.
    pub world_roll_rad: f64,
    /// The joint's angle, rad (0 without a joint).
    pub joint_rad: f64,
    /// The joint's rate, rad/s.
    pub joint_rate_rad_s: f64,
    /// The main frame's origin (the rear axle centre on the ground),
    /// ground frame, m.
    pub position_m: DVec3,
    /// Its velocity, ground frame, m/s.
    pub velocity_m_s: DVec3,
    /// Its speed along the main body's x axis, m/s.
    pub speed_m_s: f64,
    /// Each contact point's normal force, N.
    pub point_normal_n: [f64; POINTS],
    /// Each wheel's normal force (its two points), N: rear left, rear
    /// right, front left, front right.
    pub wheel_normal_n: [f64; 4],
    /// Each wheel's lateral force, N.
    pub wheel_lateral_n: [f64; 4],
    /// Lateral load transfer of the rear axle, (right - left) / (right +
    /// left); 0 when the axle carries nothing.
    pub ltr_rear: f64,
    /// The same of the front axle.
    pub ltr_front: f64,
    /// The same of all four wheels.
    pub ltr: f64,
    /// The stop's torque, N m.
    pub stop_torque_n_m: f64,
    /// Kinetic energy, J.
    pub kinetic_j: f64,
    /// Potential energy (gravity, tyres, stops), J.
    pub potential_j: f64,
    /// Energy dissipated since the start, J.
    pub dissipated_j: f64,
    /// Work done by the ground's motion since the start, J.
    pub ground_work_j: f64,
    /// The IMU's reading at the chosen point.
    pub imu: ImuReading,
}

/// Takes the samples of a run as they come.
pub trait Observer {
    /// One sample of the time series.
    fn sample(&mut self, sample: &Sample);
    /// How far the run is: scenario time `t_s` of `end_s` (the horizon,
    /// which may still be extended). Called every few thousand steps.
    fn progress(&mut self, _t_s: f64, _end_s: f64) {}
    /// False when samples are not wanted (they are then not computed).
    fn wants_samples(&self) -> bool {
        true
    }
}

/// An observer that keeps nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn sample(&mut self, _sample: &Sample) {}
    fn wants_samples(&self) -> bool {
        false
    }
}

/// One side's lift in a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideLift {
    /// Scenario time when a tyre of that side first carried nothing, s.
    pub t_first_s: Option<f64>,
    /// The largest clearance of that side's points above where their
    /// tyres' springs reach their free length, m (0 when never lifted).
    pub max_clearance_m: f64,
}

/// The summary of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// The scenario.
    pub kind: ScenarioKind,
    /// Its slope, rad.
    pub slope_rad: f64,
    /// Its drop depth or bump height, m.
    pub height_m: f64,
    /// The smallest roll relative to the ground plane from scenario time
    /// 0, rad.
    pub min_roll_rad: f64,
    /// The largest, rad.
    pub max_roll_rad: f64,
    /// The largest magnitude of the roll relative to the true vertical
    /// (|roll + slope|), rad.
    pub max_world_roll_rad: f64,
    /// True when |roll + slope| passed the overturn angle.
    pub overturn: bool,
    /// When, scenario time, s.
    pub t_overturn_s: Option<f64>,
    /// When a tyre first carried nothing (both its points unloaded),
    /// scenario time, s.
    pub t_first_unload_s: Option<f64>,
    /// Which (0 rear left, 1 rear right, 2 front left, 3 front right).
    pub first_unload_wheel: Option<usize>,
    /// The slope then, rad.
    pub first_unload_slope_rad: Option<f64>,
    /// The left side's lift.
    pub lift_left: SideLift,
    /// The right side's lift.
    pub lift_right: SideLift,
    /// The joint's smallest angle, rad.
    pub joint_min_rad: f64,
    /// Its largest, rad.
    pub joint_max_rad: f64,
    /// Time spent beyond the stops, s.
    pub time_on_stops_s: f64,
    /// The largest stop torque's magnitude, N m.
    pub max_stop_torque_n_m: f64,
    /// The damped sine fitted to the roll's decay (`roll` only).
    pub roll_fit: Option<DampedSine>,
    /// Scenario time at the end of the run, s.
    pub end_s: f64,
    /// The step checked at the level static loads before the run.
    pub step: StepCheck,
    /// The step checked again at the highest axle loads reached (as a
    /// multiple of their static ones); not stable means the run's forces
    /// went beyond what the step can follow.
    pub step_at_peak_loads: StepCheck,
    /// The highest ratio of an axle's total normal force to its static
    /// load.
    pub peak_load_factor: f64,
    /// The axle load factor beyond which the step leaves the stability
    /// region (infinite when none does).
    pub stable_load_factor: f64,
    /// Time during which an axle's load was beyond it, s: the step was
    /// then outside RK4's stability for the friction's stiffest mode.
    pub time_beyond_stability_s: f64,
}

impl Summary {
    /// True when the forces reached during the run took the step beyond
    /// its stability region for some time: compare with a shorter step.
    pub fn step_warning(&self) -> bool {
        self.time_beyond_stability_s > 0.0
    }
}

/// Accumulates a run's summary step by step.
pub(crate) struct Tracker {
    pub(crate) summary: Summary,
    roll: Option<RollRecord>,
    static_axle_n: [f64; 2],
    last_t_s: Option<f64>,
}

impl Tracker {
    pub(crate) fn new(
        model: &DynamicModel,
        kind: ScenarioKind,
        slope_rad: f64,
        height_m: f64,
        step: StepCheck,
        stable_load_factor: f64,
    ) -> Self {
        let n0 = model.preloads_n();
        let lift = SideLift {
            t_first_s: None,
            max_clearance_m: 0.0,
        };
        Self {
            summary: Summary {
                kind,
                slope_rad,
                height_m,
                min_roll_rad: f64::INFINITY,
                max_roll_rad: f64::NEG_INFINITY,
                max_world_roll_rad: 0.0,
                overturn: false,
                t_overturn_s: None,
                t_first_unload_s: None,
                first_unload_wheel: None,
                first_unload_slope_rad: None,
                lift_left: lift,
                lift_right: lift,
                joint_min_rad: 0.0,
                joint_max_rad: 0.0,
                time_on_stops_s: 0.0,
                max_stop_torque_n_m: 0.0,
                roll_fit: None,
                end_s: 0.0,
                step,
                step_at_peak_loads: step,
                peak_load_factor: 1.0,
                stable_load_factor,
                time_beyond_stability_s: 0.0,
            },
            roll: (kind == ScenarioKind::Roll).then(RollRecord::new),
            static_axle_n: [n0[..4].iter().sum(), n0[4..].iter().sum()],
            last_t_s: None,
        }
    }

    /// Take the state at scenario time `t_s` with its evaluation.
    pub(crate) fn update(
        &mut self,
        model: &DynamicModel,
        t_s: f64,
        slope_rad: f64,
        roll_rad: f64,
        s: &State,
        e: &Evaluation,
    ) {
        let dt = self.last_t_s.map_or(0.0, |l| t_s - l);
        self.last_t_s = Some(t_s);
        let m = &mut self.summary;
        m.end_s = t_s;
        m.min_roll_rad = m.min_roll_rad.min(roll_rad);
        m.max_roll_rad = m.max_roll_rad.max(roll_rad);
        m.max_world_roll_rad = m.max_world_roll_rad.max((roll_rad + slope_rad).abs());
        let n = &e.contacts.normal_n;
        for wheel in 0..4 {
            let (a, b) = (2 * wheel, 2 * wheel + 1);
            let lift = if wheel % 2 == 0 {
                &mut m.lift_left
            } else {
                &mut m.lift_right
            };
            let c = e.contacts.clearance_m[a].max(e.contacts.clearance_m[b]);
            if c.is_finite() {
                lift.max_clearance_m = lift.max_clearance_m.max(c);
            }
            if n[a] + n[b] == 0.0 {
                if lift.t_first_s.is_none() {
                    lift.t_first_s = Some(t_s);
                }
                if m.t_first_unload_s.is_none() {
                    m.t_first_unload_s = Some(t_s);
                    m.first_unload_wheel = Some(wheel);
                    m.first_unload_slope_rad = Some(slope_rad);
                }
            }
        }
        let mut factor = 0.0f64;
        for (axle, range) in [(0, 0..4), (1, 4..8)] {
            let total: f64 = n[range].iter().sum();
            if self.static_axle_n[axle] > 0.0 {
                factor = factor.max(total / self.static_axle_n[axle]);
            }
        }
        m.peak_load_factor = m.peak_load_factor.max(factor);
        if factor > m.stable_load_factor {
            m.time_beyond_stability_s += dt;
        }
        if model.has_joint() {
            let beta = s.joint_rad();
            m.joint_min_rad = m.joint_min_rad.min(beta);
            m.joint_max_rad = m.joint_max_rad.max(beta);
            if model.stop_rad().is_some_and(|stop| beta.abs() > stop) {
                m.time_on_stops_s += dt;
            }
            m.max_stop_torque_n_m = m.max_stop_torque_n_m.max(e.stop_torque_n_m.abs());
        }
        if let Some(r) = self.roll.as_mut() {
            r.push(t_s, roll_rad);
        }
    }

    /// The summary, with the roll's fit.
    pub(crate) fn finish(mut self, step_at_peak: StepCheck) -> Summary {
        self.summary.step_at_peak_loads = step_at_peak;
        if let Some(r) = &self.roll {
            self.summary.roll_fit = fit_damped_sine(r.samples(), r.interval_s(), 3);
        }
        if !self.summary.min_roll_rad.is_finite() {
            self.summary.min_roll_rad = 0.0;
            self.summary.max_roll_rad = 0.0;
        }
        self.summary
    }
}

impl DynamicModel {
    /// The time-series row of state `s` at simulation time `t_sim_s`
    /// (scenario time `t_s`), with its evaluation `e`, the IMU at `imu_m`
    /// (main frame).
    pub(crate) fn sample_of<G: EventGround>(
        &self,
        env: &Environment<G>,
        t_sim_s: f64,
        t_s: f64,
        s: &State,
        e: &Evaluation,
        imu_m: DVec3,
    ) -> Sample {
        let r = s.rotation();
        let attitude = Attitude::of(&r);
        let slope = env.slope.slope_rad(t_sim_s);
        let w = s.angular_velocity_rad_s();
        let c = self.main.cg_m;
        let position_m = s.cg_m() - r * c;
        let velocity_m_s = s.velocity_m_s() + r * w.cross(-c);
        let arm = imu_m - c;
        let alpha = e.angular_accel_rad_s2;
        let a_imu = e.accel_m_s2 + r * (alpha.cross(arm) + w.cross(w.cross(arm)));
        let n = e.contacts.normal_n;
        let wheel_normal_n: [f64; 4] = core::array::from_fn(|k| n[2 * k] + n[2 * k + 1]);
        let lat = e.contacts.lateral_n;
        let wheel_lateral_n: [f64; 4] = core::array::from_fn(|k| lat[2 * k] + lat[2 * k + 1]);
        let ltr = |left: f64, right: f64| {
            let t = left + right;
            if t > 0.0 {
                (right - left) / t
            } else {
                0.0
            }
        };
        let en = self.energies(env, t_sim_s, s);
        Sample {
            t_s,
            slope_rad: slope,
            attitude,
            world_roll_rad: attitude.roll_rad + slope,
            joint_rad: s.joint_rad(),
            joint_rate_rad_s: s.joint_rate_rad_s(),
            position_m,
            velocity_m_s,
            speed_m_s: velocity_m_s.dot(r.x_axis),
            point_normal_n: n,
            wheel_normal_n,
            wheel_lateral_n,
            ltr_rear: ltr(wheel_normal_n[0], wheel_normal_n[1]),
            ltr_front: ltr(wheel_normal_n[2], wheel_normal_n[3]),
            ltr: ltr(
                wheel_normal_n[0] + wheel_normal_n[2],
                wheel_normal_n[1] + wheel_normal_n[3],
            ),
            stop_torque_n_m: e.stop_torque_n_m,
            kinetic_j: en.kinetic_j,
            potential_j: en.potential_j,
            dissipated_j: s.dissipated_j(),
            ground_work_j: s.ground_work_j(),
            imu: ImuReading {
                specific_force_m_s2: r.transpose() * (a_imu - e.gravity_m_s2),
                rate_rad_s: w,
            },
        }
    }
}
