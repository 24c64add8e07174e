//! Real-time monitor: IMU samples in, attitude, stability indices and warnings
//! out, one sample at a time (MODEL section 13).
//!
//! [`Monitor::update`] allocates nothing, reads no clock and never panics, and
//! every number in its [`Output`] is finite. A bad sample gives an output
//! whose `fault` names it; the warning `level` is reported beside the fault,
//! never replaced by it: while data are bad (and while the monitor recovers
//! after them) the level holds the level of the last valid data, or rises,
//! but never falls. The module is `no_std`.
//!
//! Per sample, one stage each (`pipeline`):
//! 1. Faults: non-finite, out-of-range and saturated readings are rejected; the
//!    timestamp must advance, by no more than the gap limit ([`fault`]); a
//!    repeated timestamp is a duplicate, counted and skipped. A saturated
//!    accelerometer alone is not rejected: the gyroscope carries the attitude
//!    through it ([`Degraded::AccelerometerSaturated`]).
//! 2. Readings turned from sensor to body axes ([`SensorMounting`]).
//! 3. Gyroscope bias learnt while the vehicle stands still ([`still`]).
//! 4. Attitude by a Mahony filter ([`attitude`]), whose integral term also
//!    moves the bias estimate while the vehicle moves; with a ground speed
//!    (given, or derived from the yaw rate and the turning radius of the
//!    articulation or steering angle read), the vehicle's own acceleration in
//!    a turn (body rate x velocity: speed times yaw rate, sideways) is removed
//!    from the accelerometer before it is used as the reference for "up"; a
//!    specific force far from 1 g is not used. With no speed at all, the
//!    accelerometer is not used while the yaw rate shows a turn, and the
//!    attitude is flagged [`Degraded::TurnWithoutSpeed`] while the lateral
//!    specific force shows one too.
//! 5. Static index: gravity alone along the estimated vertical. Dynamic index:
//!    the effective gravity, minus the low-passed specific force (gravity less
//!    the acceleration, as the accelerometer sees it). Both through the
//!    simulator's own [`Support`](crate::support::stability::Support). The accelerometer is taken to be near the
//!    centre of gravity: its lever arm is not corrected.
//! 6. The lower of the two indices (the governing index) drives the warnings
//!    ([`warning`]); its level and rate from a ramp-following tracker
//!    (`trend`) give the predicted time to reach the Danger threshold.
//!
//! The support polygon is built in the body frame once, and again only when the
//! articulation angle read from an articulated vehicle changes by more than
//! [`ARTICULATION_REBUILD_TOL_RAD`].
//!
//! ```
//! use tipover::monitor::{Level, Monitor, MonitorConfig, Sample, SensorMounting, SensorRange};
//! use tipover::vehicle::{AxleSpec, CgSpec, ConventionalSpec, FrontAxleSpec, Vehicle};
//! use tipover::DVec3;
//!
//! let tractor = Vehicle::conventional(ConventionalSpec {
//!     mass_kg: 2000.0,
//!     wheelbase_m: 2.0,
//!     max_steer_rad: 0.7,
//!     cg: CgSpec { forward_m: 0.8, left_m: 0.0, height_m: 0.7 },
//!     front_axle: FrontAxleSpec { track_m: 1.0, tyre_width_m: 0.2, kingpin_offset_m: 0.0, pivot: None },
//!     rear_axle: AxleSpec { track_m: 1.0, tyre_width_m: 0.2 },
//! })
//! .unwrap();
//! let range = SensorRange { accel_full_scale_m_s2: 16.0 * 9.80665, gyro_full_scale_rad_s: 35.0 };
//! let config = MonitorConfig::new(SensorMounting::ALIGNED, 100.0, range);
//! let mut monitor = Monitor::new(&tractor, config).unwrap();
//! // Standing level: the accelerometer reads 1 g up.
//! let out = monitor.update(&Sample {
//!     t_s: 0.0,
//!     accel_m_s2: DVec3::new(0.0, 0.0, 9.80665),
//!     gyro_rad_s: DVec3::ZERO,
//!     speed_m_s: None,
//!     articulation_rad: None,
//!     steer_rad: None,
//! });
//! assert_eq!(out.level, Level::Safe);
//! assert_eq!(out.fault, None);
//! assert!((out.static_index.unwrap().si_roll_pct - 100.0).abs() < 1e-9);
//! ```

pub mod attitude;
mod config;
pub mod fault;
mod lowpass;
pub mod mounting;
mod output;
mod pipeline;
mod predict;
mod sample;
pub mod still;
mod trend;
pub mod warning;

pub use attitude::{AttitudeGains, Tilt};
pub use config::{
    MonitorConfig, MonitorError, MAX_DWELL_S, MAX_HYSTERESIS_PCT, MAX_LEAD_S, MAX_MOUNT_ANGLE_RAD,
    MAX_SAMPLE_RATE_HZ, MIN_SAMPLE_RATE_HZ,
};
pub use fault::{Channel, Fault, SensorRange, DUPLICATE_PERIOD_FRACTION, MAX_SPEED_M_S};
pub use mounting::SensorMounting;
pub use output::{Degraded, IndexReading, Output, Reason};
pub use pipeline::{
    Monitor, ARTICULATION_REBUILD_TOL_RAD, MAX_TIME_TO_DANGER_S, MIN_APPROACH_RATE_PCT_S,
    MIN_RADIUS_ANGLE_RAD, MIN_START_SPECIFIC_FORCE_M_S2, ON_ITS_SIDE_UP_Z, TURN_MAX_GYRO_ONLY_S,
    TURN_MIN_LATERAL_M_S2, TURN_MIN_YAW_RATE_RAD_S,
};
pub use sample::Sample;
pub use warning::{Cause, Level, WarningConfig, UNKNOWN_LEVEL};
