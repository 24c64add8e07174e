//! The monitor's pipeline: [`Monitor::update`] takes a sample through its
//! stages, one method each: admit it (faults, the timeline, the steering),
//! turn it into body axes (bias, speed), estimate the attitude, evaluate the
//! indices, predict the time to Danger, and set the warning level.

use glam::DVec3;

use crate::geometry::math::{cos, sin, sqrt, tan};
use crate::support::stability::{StabilityError, Support};
use crate::vehicle::stance::Pose;
use crate::vehicle::{Steering, Vehicle};
use crate::STANDARD_GRAVITY_M_S2;

use super::attitude::{self, Attitude};
use super::config::{MonitorConfig, MonitorError};
use super::fault::{self, Channel, Fault, Step, Timeline, MAX_SPEED_M_S};
use super::lowpass::LowPass;
use super::output::{Degraded, IndexReading, Output, Reason};
use super::sample::Sample;
use super::still::BiasEstimator;
use super::trend::Trend;
use super::warning::{Cause, Level, Warning};

/// The support is rebuilt when the articulation read differs from the one it
/// was built for by more than this, rad (0.25 deg): the index of the
/// publication's articulated tractor moves by less than 0.1 percentage point
/// over such a change, well inside the attitude's own uncertainty.
pub const ARTICULATION_REBUILD_TOL_RAD: f64 = 0.25 * core::f64::consts::PI / 180.0;

/// The attitude is started from a specific force of at least this, m/s^2 (0.1
/// g): below it the accelerometer is in free fall or reads nothing.
pub const MIN_START_SPECIFIC_FORCE_M_S2: f64 = 0.1 * STANDARD_GRAVITY_M_S2;

/// An estimated up whose body z component is below this (0.57 deg from the
/// ground plane) is on its side: the index there is thousands of percent
/// below zero and meaningless. A low-passed specific force that close to the
/// ground plane gives no dynamic index.
pub const ON_ITS_SIDE_UP_Z: f64 = 0.01;

/// The predicted time to Danger is reported up to this, s (a day).
pub const MAX_TIME_TO_DANGER_S: f64 = 86_400.0;

/// A falling index slower than this, percent per second, is not an approach
/// to Danger (it would take over an hour to lose four points).
pub const MIN_APPROACH_RATE_PCT_S: f64 = 1e-3;

/// The smallest articulation or steering angle from which a turning radius
/// (and so a speed from the yaw rate) is derived, rad (1 deg): below it the
/// radius is hundreds of metres and the yaw rate's noise times it swamps the
/// speed. The lateral acceleration of such a turn is small anyway.
pub const MIN_RADIUS_ANGLE_RAD: f64 = core::f64::consts::PI / 180.0;

/// With no speed, a yaw rate above this, rad/s (3 deg/s), is a turn and the
/// accelerometer is not used for the attitude: a tractor at 10 km/h on a
/// 50 m radius turns at 0.055 rad/s and sees 0.15 m/s^2 sideways.
pub const TURN_MIN_YAW_RATE_RAD_S: f64 = 0.05;
/// With such a turn, a lateral specific force (less gravity's share along
/// the estimated vertical, or as read) beyond this, m/s^2, flags the
/// attitude as degraded: 0.3 m/s^2 taken as gravity would tilt the vertical
/// by 1.75 deg.
pub const TURN_MIN_LATERAL_M_S2: f64 = 0.3;

/// The gyroscope alone carries the attitude through a turn without speed for
/// at most this long, s (a bias error of 0.02 deg/s makes 0.6 deg in that
/// time); beyond it, or when the turn began before the accelerometer ever
/// corrected the attitude, the accelerometer is used again (flagged).
pub const TURN_MAX_GYRO_ONLY_S: f64 = 30.0;

/// A sample admitted by the first stage.
#[derive(Clone, Copy, Debug)]
struct Admitted {
    /// Time since the last sample, s (a nominal period after a restart).
    dt_s: f64,
    /// The gap this sample follows, if any.
    gap: Option<Fault>,
    /// The accelerometer is saturated: the gyroscope carries the attitude.
    accel_saturated: bool,
}

/// Why the first stage refused a sample.
#[derive(Clone, Copy, Debug)]
enum Refused {
    /// A fault: the level is held.
    Fault(Fault),
    /// The last timestamp again: the last output is repeated.
    Duplicate,
}

/// One sample's readings in body axes.
#[derive(Clone, Copy, Debug)]
struct BodyReadings {
    /// Specific force, m/s^2.
    f_m_s2: DVec3,
    /// Body rate less the learnt bias, rad/s.
    rate_rad_s: DVec3,
    /// Ground speed, given or derived, m/s.
    speed_m_s: Option<f64>,
}

/// The indices of one sample.
#[derive(Clone, Copy, Debug)]
struct Indices {
    /// The estimated vertical no longer presses the vehicle onto its wheels.
    overturned: bool,
    static_index: Option<IndexReading>,
    dynamic_index: Option<IndexReading>,
    /// The governing index, percent.
    si: Option<f64>,
}

/// The monitor. Build once per vehicle and sensor; feed every sample.
#[derive(Clone, Copy, Debug)]
pub struct Monitor {
    vehicle: Vehicle,
    config: MonitorConfig,
    mount: glam::DQuat,
    support: Support,
    /// A vehicle with a joint, tyre springs or liquid is evaluated on the
    /// statics core (its rigid support would overstate a free joint).
    core: Option<crate::measures::evaluator::Evaluator>,
    /// The core's last equilibria, warm starts for the next sample: of the
    /// vertical, of the specific force, of the vertical carried ahead.
    warm: [Option<crate::mechanics::State>; 3],
    articulation_rad: f64,
    timeline: Timeline,
    attitude: Attitude,
    bias: BiasEstimator,
    specific_force: LowPass,
    trend: Trend,
    warning: Warning,
    recovering: Option<(Fault, u32)>,
    duplicates: u64,
    last: Option<Output>,
    /// Time since the accelerometer last corrected the attitude, s; `None`
    /// when it has not since the filters started.
    uncorrected_s: Option<f64>,
}

impl Monitor {
    /// A monitor for `vehicle` with `config`, checked.
    pub fn new(vehicle: &Vehicle, config: MonitorConfig) -> Result<Self, MonitorError> {
        config.check()?;
        let c = &config;
        let support = Support::new(&vehicle.stance(Pose::ORIGIN, vehicle.straight())?)?;
        let core = core_evaluator(vehicle, vehicle.straight());
        Ok(Self {
            vehicle: *vehicle,
            config,
            mount: c.mounting.sensor_to_body(),
            support,
            core,
            warm: [None; 3],
            articulation_rad: 0.0,
            timeline: Timeline::new(
                1.0 / c.sample_rate_hz,
                c.gap_periods / c.sample_rate_hz,
                c.recovery_samples,
            ),
            attitude: Attitude::new(c.attitude),
            bias: BiasEstimator::new(),
            specific_force: LowPass::new(c.specific_force_time_constant_s),
            trend: Trend::new(c.trend_time_constant_s),
            warning: Warning::new(c.warning),
            recovering: None,
            duplicates: 0,
            last: None,
            uncorrected_s: None,
        })
    }

    /// Duplicate timestamps skipped so far.
    pub fn duplicates(&self) -> u64 {
        self.duplicates
    }

    /// The settings.
    pub fn config(&self) -> &MonitorConfig {
        &self.config
    }

    /// The support polygon in use (body frame).
    pub fn support(&self) -> &Support {
        &self.support
    }

    /// Forget the state (the learnt bias included): as if just built.
    pub fn reset(&mut self) {
        self.timeline.reset();
        self.bias = BiasEstimator::new();
        self.restart_filters();
        self.warning.reset();
        self.recovering = None;
        self.duplicates = 0;
        self.last = None;
    }

    fn restart_filters(&mut self) {
        self.uncorrected_s = None;
        self.attitude.reset();
        self.bias.restart();
        self.specific_force.reset();
        self.trend.reset();
    }

    fn period_s(&self) -> f64 {
        1.0 / self.config.sample_rate_hz
    }

    /// A timestamp to show: the sample's when finite, else the last shown.
    fn shown_time(&self, t_s: f64) -> f64 {
        if t_s.is_finite() {
            t_s
        } else {
            self.last.map_or(0.0, |o| o.t_s)
        }
    }

    /// An output with no indices: the level in force, held.
    fn blank(&self, t_s: f64, reason: Reason, fault: Option<Fault>) -> Output {
        Output {
            t_s: self.shown_time(t_s),
            level: self.warning.level(),
            reason,
            fault,
            degraded: None,
            duplicates: self.duplicates,
            tilt: None,
            static_index: None,
            dynamic_index: None,
            si_pct: None,
            si_rate_pct_s: None,
            time_to_danger_s: None,
            gyro_bias_rad_s: self.bias.bias_rad_s(),
            still: false,
        }
    }

    /// A sample that cannot be used: the fault is reported, the level held,
    /// and the recovery count starts again.
    fn held(&mut self, t_s: f64, fault: Fault) -> Output {
        self.recovering = Some((fault, self.config.recovery_samples));
        self.blank(t_s, Reason::Fault(fault), Some(fault))
    }

    /// A repeated timestamp: counted, and the last output repeated.
    fn duplicate(&mut self, t_s: f64) -> Output {
        self.duplicates = self.duplicates.saturating_add(1);
        match self.last {
            Some(mut o) => {
                o.t_s = self.shown_time(t_s);
                o.reason = Reason::Duplicate;
                o.duplicates = self.duplicates;
                o
            }
            None => self.blank(t_s, Reason::Duplicate, None),
        }
    }

    /// The indices under `g` (body frame): on the statics core for a
    /// vehicle with a joint, springs or liquid, the closed form otherwise.
    fn evaluate_support(
        &mut self,
        g: DVec3,
        which: Warm,
    ) -> Result<crate::support::stability::Stability, StabilityError> {
        match &self.core {
            Some(e) => e.evaluate_warm(&mut self.warm[which as usize], g),
            None => self.support.evaluate(g),
        }
    }

    /// Rebuild the support if an articulated vehicle's articulation has
    /// moved; check a conventional one's steering angle against its limit.
    fn follow_steering(&mut self, sample: &Sample) -> Result<(), Fault> {
        match (&self.vehicle, sample.articulation_rad, sample.steer_rad) {
            (Vehicle::Articulated(_), Some(angle_rad), _) => {
                if (angle_rad - self.articulation_rad).abs() <= ARTICULATION_REBUILD_TOL_RAD {
                    return Ok(());
                }
                let stance = self
                    .vehicle
                    .stance(Pose::ORIGIN, Steering::Articulation { angle_rad })
                    .map_err(|_| Fault::ArticulationOutOfRange { angle_rad })?;
                self.support = Support::new(&stance)
                    .map_err(|_| Fault::ArticulationOutOfRange { angle_rad })?;
                if self.core.is_some() {
                    self.core = core_evaluator(&self.vehicle, Steering::Articulation { angle_rad });
                    self.warm = [None; 3];
                }
                self.articulation_rad = angle_rad;
                Ok(())
            }
            (Vehicle::Conventional(c), _, Some(steer_rad))
                if !(steer_rad.abs() <= c.spec().max_steer_rad) =>
            {
                Err(Fault::OutOfRange(Channel::Steering))
            }
            _ => Ok(()),
        }
    }

    /// Radius of the rear axle centre's path for the articulation or steering
    /// angle read, m, positive turning left; `None` when nearly straight or
    /// not known.
    fn turn_radius_m(&self, sample: &Sample) -> Option<f64> {
        match &self.vehicle {
            Vehicle::Articulated(a) => {
                let theta = sample.articulation_rad?;
                if !(theta.abs() >= MIN_RADIUS_ANGLE_RAD) {
                    return None;
                }
                // As `Articulated::min_turn_radius_m`: the joint and both axle
                // centres on the circle whose diameter is centre-to-joint.
                let (lb, lf) = (
                    a.spec().rear.joint_to_axle_m,
                    a.spec().front.joint_to_axle_m,
                );
                let bf = sqrt(lb * lb + lf * lf + 2.0 * lb * lf * cos(theta));
                let oj = bf / sin(theta).abs();
                Some(sqrt((oj * oj - lb * lb).max(0.0)).copysign(theta))
            }
            Vehicle::Conventional(c) => {
                let delta = sample.steer_rad?;
                if !(delta.abs() >= MIN_RADIUS_ANGLE_RAD) {
                    return None;
                }
                // The mean front wheel angle of a bicycle model: the turning
                // centre on the rear axle line.
                Some(c.spec().wheelbase_m / tan(delta))
            }
        }
    }

    /// Take one sample and say what it means. Allocates nothing, never
    /// panics; every number in the output is finite.
    pub fn update(&mut self, sample: &Sample) -> Output {
        let out = self.step(sample);
        self.last = Some(out);
        out
    }

    fn step(&mut self, sample: &Sample) -> Output {
        let t_s = sample.t_s;
        let admitted = match self.admit(sample) {
            Ok(a) => a,
            Err(Refused::Fault(f)) => return self.held(t_s, f),
            Err(Refused::Duplicate) => return self.duplicate(t_s),
        };
        let dt_s = admitted.dt_s;
        let body = self.body_axes(sample, dt_s);
        let degraded = self.estimate_attitude(&body, admitted.accel_saturated, dt_s);
        let indices = self.indices(body.f_m_s2, admitted.accel_saturated, dt_s);
        let (si_rate, ttd) = self.predict(&indices, body.rate_rad_s, dt_s);
        let (level, reason, fault) = match self.warn(t_s, &admitted, &indices, ttd) {
            Ok(w) => w,
            Err(f) => return self.held(t_s, f),
        };
        Output {
            t_s,
            level,
            reason,
            fault,
            degraded,
            duplicates: self.duplicates,
            tilt: self.attitude.up().map(attitude::Tilt::from_up),
            static_index: indices.static_index,
            dynamic_index: indices.dynamic_index,
            si_pct: indices.si,
            si_rate_pct_s: si_rate,
            time_to_danger_s: ttd,
            gyro_bias_rad_s: self.bias.bias_rad_s(),
            still: self.bias.is_still(),
        }
    }

    /// Stage 1: the sample's values, its timestamp and the steering read.
    /// A sample refused here gives the output that holds the level.
    fn admit(&mut self, sample: &Sample) -> Result<Admitted, Refused> {
        let t_s = sample.t_s;
        let accel_saturated = match fault::check_values(sample, &self.config.range) {
            Ok(()) => false,
            Err(Fault::Saturated(Channel::Accelerometer)) => true,
            Err(f) => return Err(Refused::Fault(f)),
        };
        let mut gap = None;
        let dt_s = match self.timeline.advance(t_s) {
            Ok(Step::Next { dt_s }) => dt_s,
            Ok(Step::Duplicate) => return Err(Refused::Duplicate),
            Ok(Step::Start) => {
                self.restart_filters();
                self.warning.rebase(t_s);
                self.period_s()
            }
            Err(f @ Fault::Gap { .. }) => {
                self.restart_filters();
                self.warning.rebase(t_s);
                gap = Some(f);
                self.period_s()
            }
            Err(f) => return Err(Refused::Fault(f)),
        };
        self.follow_steering(sample).map_err(Refused::Fault)?;
        Ok(Admitted {
            dt_s,
            gap,
            accel_saturated,
        })
    }

    /// Stage 2: the readings in body axes, the gyroscope's bias learnt and
    /// removed, and the speed (given, or from the yaw rate and the turning
    /// radius).
    fn body_axes(&mut self, sample: &Sample, dt_s: f64) -> BodyReadings {
        let f_m_s2 = self.mount * sample.accel_m_s2;
        let raw_rate = self.mount * sample.gyro_rad_s;
        self.bias.update(raw_rate, f_m_s2, sample.speed_m_s, dt_s);
        let rate_rad_s = raw_rate - self.bias.bias_rad_s();
        let speed_m_s = sample.speed_m_s.or_else(|| {
            let v = rate_rad_s.z * self.turn_radius_m(sample)?;
            (v.abs() <= MAX_SPEED_M_S).then_some(v)
        });
        BodyReadings {
            f_m_s2,
            rate_rad_s,
            speed_m_s,
        }
    }

    /// Stage 3: the attitude, corrected by the accelerometer where it can be
    /// trusted as the vertical; what is degraded, if anything.
    fn estimate_attitude(
        &mut self,
        body: &BodyReadings,
        accel_saturated: bool,
        dt_s: f64,
    ) -> Option<Degraded> {
        let (f_m_s2, rate) = (body.f_m_s2, body.rate_rad_s);
        // The vehicle's own acceleration in a turn: omega x (v, 0, 0).
        let up_measured = match body.speed_m_s {
            Some(v) => f_m_s2 - rate.cross(DVec3::new(v, 0.0, 0.0)),
            None => f_m_s2,
        };
        // A turn with no speed: the accelerometer is not the vertical. The
        // lateral specific force is taken both less gravity's share along
        // the estimated vertical and as read (an attitude started in the
        // turn has taken the turn's acceleration for gravity).
        let yaw_turn = body.speed_m_s.is_none() && rate.z.abs() > TURN_MIN_YAW_RATE_RAD_S;
        let lateral_m_s2 = self
            .attitude
            .up()
            .map_or(0.0, |u| (f_m_s2.y - u.y * STANDARD_GRAVITY_M_S2).abs());
        let degraded = if accel_saturated {
            Some(Degraded::AccelerometerSaturated)
        } else if yaw_turn && lateral_m_s2.max(f_m_s2.y.abs()) > TURN_MIN_LATERAL_M_S2 {
            Some(Degraded::TurnWithoutSpeed)
        } else {
            None
        };
        // The gyroscope alone carries a turn only from an attitude that the
        // accelerometer has corrected before it, and for a limited time.
        let gyro_carries_turn =
            yaw_turn && self.uncorrected_s.is_some_and(|t| t < TURN_MAX_GYRO_ONLY_S);
        let trusted = !accel_saturated
            && !gyro_carries_turn
            && (up_measured.length() - STANDARD_GRAVITY_M_S2).abs() < self.config.accel_reject_m_s2;
        self.uncorrected_s = if trusted && !yaw_turn {
            Some(0.0)
        } else {
            self.uncorrected_s.map(|t| t + dt_s)
        };
        if self.attitude.is_started() {
            let error = self
                .attitude
                .update(rate, trusted.then_some(up_measured), dt_s);
            // Mahony's integral term: the bias follows -ki * error; not in a
            // turn without speed, whose acceleration taken for gravity would
            // wind it up.
            if let Some(e) = error.filter(|_| !yaw_turn) {
                self.bias.nudge(-e * (self.attitude.ki() * dt_s));
            }
        } else if !accel_saturated && up_measured.length() > MIN_START_SPECIFIC_FORCE_M_S2 {
            self.attitude.start_from_up(up_measured);
        }
        degraded
    }

    /// Stage 4: the static index (gravity along the estimated vertical),
    /// the dynamic one (the low-passed specific force) and the governing
    /// index, the lower.
    fn indices(&mut self, f_m_s2: DVec3, accel_saturated: bool, dt_s: f64) -> Indices {
        let f_lp = (!accel_saturated).then(|| self.specific_force.update(f_m_s2, dt_s));
        let up = self.attitude.up();
        let mut overturned = false;
        let mut static_index = None;
        if up.is_some_and(|u| u.z < ON_ITS_SIDE_UP_Z) {
            // Gravity within 0.57 deg of the ground plane (or beyond): on its
            // side, whatever the (huge, meaningless) index would say.
            overturned = true;
        } else if let Some(u) = up {
            match self.evaluate_support(-u * STANDARD_GRAVITY_M_S2, Warm::Vertical) {
                Ok(s) => {
                    let r = IndexReading::from_stability(&s);
                    if r.is_finite() {
                        static_index = Some(r);
                    }
                }
                Err(StabilityError::GravityNotIntoGround { .. })
                | Err(StabilityError::NoEquilibrium { rolls_away: false }) => overturned = true,
                Err(_) => {}
            }
        }
        let dynamic_index = f_lp
            .filter(|f| f.z > ON_ITS_SIDE_UP_Z * f.length())
            .and_then(|f| self.evaluate_support(-f, Warm::Force).ok())
            .map(|s| IndexReading::from_stability(&s))
            .filter(IndexReading::is_finite);
        let si = match (static_index, dynamic_index) {
            (Some(s), Some(d)) => Some(s.si_min_pct().min(d.si_min_pct())),
            (Some(s), None) => Some(s.si_min_pct()),
            (None, Some(d)) if !overturned => Some(d.si_min_pct()),
            _ => None,
        };
        Indices {
            overturned,
            static_index,
            dynamic_index,
            si,
        }
    }

    /// Stage 5: the governing index's rate, and the predicted time for it
    /// to reach the Danger threshold (zero below it, `None` when not
    /// falling): the sooner of the trend's and the index at the vertical
    /// carried ahead by the body `rate` over the lead time (`predict.rs`).
    fn predict(&mut self, indices: &Indices, rate: DVec3, dt_s: f64) -> (Option<f64>, Option<f64>) {
        let danger = self.config.warning.danger_si_pct;
        match indices.si {
            Some(z) => {
                let (x, v) = self.trend.update(z, dt_s);
                let ttd = if x <= danger {
                    Some(0.0)
                } else if v < -MIN_APPROACH_RATE_PCT_S {
                    Some(((x - danger) / -v).min(MAX_TIME_TO_DANGER_S))
                } else {
                    None
                };
                let up = self.attitude.up().filter(|_| !indices.overturned);
                let ahead = self.time_to_danger_ahead(up, rate, z);
                let ttd = match (ttd, ahead) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                };
                (Some(v), ttd)
            }
            None => (None, None),
        }
    }

    /// The time to Danger predicted from the index at the vertical `up`
    /// carried ahead by the body `rate` over the lead time, from the index
    /// `si_pct` now; `None` when the body hardly tilts or that index stays
    /// above Danger.
    fn time_to_danger_ahead(&mut self, up: Option<DVec3>, rate: DVec3, si_pct: f64) -> Option<f64> {
        let w = self.config.warning;
        let ahead = super::predict::up_after(up?, rate, w.lead_s)?;
        let s = self
            .evaluate_support(-ahead * STANDARD_GRAVITY_M_S2, Warm::Ahead)
            .ok()?;
        let r = IndexReading::from_stability(&s);
        r.is_finite()
            .then(|| {
                super::predict::time_to_danger_s(si_pct, r.si_min_pct(), w.danger_si_pct, w.lead_s)
            })
            .flatten()
    }

    /// Stage 6: the warning level and why, with the fault being recovered
    /// from. While a gap's own sample, the good samples after a fault, or a
    /// saturated accelerometer last, the level may rise, not fall. With no
    /// vertical at all the sample is held (the fault returned).
    fn warn(
        &mut self,
        t_s: f64,
        admitted: &Admitted,
        indices: &Indices,
        ttd: Option<f64>,
    ) -> Result<(Level, Reason, Option<Fault>), Fault> {
        let recovering = if let Some(f) = admitted.gap {
            self.recovering = Some((f, self.config.recovery_samples));
            Some((f, Reason::Fault(f)))
        } else if let Some((f, left)) = self.recovering {
            self.recovering = (left > 1).then_some((f, left - 1));
            Some((f, Reason::Recovering(f)))
        } else {
            None
        };
        let raise_only = recovering.is_some() || admitted.accel_saturated;
        let (z, ttd_in, on_side) = match (indices.overturned, indices.si) {
            (true, _) => (f64::NEG_INFINITY, Some(0.0), true),
            (false, Some(z)) => (z, ttd, false),
            (false, None) => return Err(Fault::NoVertical),
        };
        let (level, cause) = if raise_only {
            self.warning.raise(t_s, z, ttd_in)
        } else {
            self.warning.update(t_s, z, ttd_in)
        };
        let reason = match (recovering, on_side, cause) {
            (Some((_, r)), _, Cause::Held) => r,
            (_, true, _) => Reason::Overturned,
            (_, false, c) => Reason::Index(c),
        };
        Ok((level, reason, recovering.map(|(f, _)| f)))
    }
}

/// Which of the core's warm starts an evaluation uses.
#[derive(Clone, Copy)]
enum Warm {
    Vertical,
    Force,
    Ahead,
}

/// The statics core's evaluator for a vehicle that needs it (a joint, tyre
/// springs or liquid), with the documented default wheels; `None` for a
/// rigid vehicle, whose closed-form support is exact.
fn core_evaluator(
    vehicle: &Vehicle,
    steering: Steering,
) -> Option<crate::measures::evaluator::Evaluator> {
    let contacts = crate::mechanics::ContactSpec::defaults(vehicle);
    let e = crate::measures::evaluator::Evaluator::new(vehicle, steering, &contacts).ok()?;
    (e.rigid_support().is_none()).then_some(e)
}
