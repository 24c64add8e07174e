//! Dynamics in the time domain (MODEL section 11): the vehicle with
//! inertia, driven through time by the forces of its tyres, its joint's
//! stops and gravity on a slope, through drops, bumps, vibrations and slow
//! tilts; the critical height of a drop or a bump; the specific force and
//! angular rate an IMU would read.
//!
//! `no_std`, no allocation per step (fixed arrays); outputs go to an
//! [`Observer`] one sample at a time. Built on the checked
//! [`crate::vehicle::Vehicle`] and its dynamic parameters
//! ([`DynamicSpec`]), independently of the statics core.
//!
//! ```
//! use tipover::dynamics::{
//!     DynamicModel, DynamicSpec, FrictionLaw, Inertia, ScenarioKind, ScenarioRequest,
//!     SecondBody, Side, TyreLaw, run, NoObserver, RunOptions,
//! };
//! use tipover::vehicle::{AxleSpec, CgSpec, ConventionalSpec, FrontAxleSpec, Vehicle};
//!
//! // A rigid 950 kg tractor: does a 5 cm drop under its downhill wheels
//! // on a 10 degree slope turn it over?
//! let tractor = Vehicle::conventional(ConventionalSpec {
//!     mass_kg: 950.0,
//!     wheelbase_m: 1.2,
//!     max_steer_rad: 0.7,
//!     cg: CgSpec { forward_m: 0.8, left_m: 0.0, height_m: 0.6 },
//!     front_axle: FrontAxleSpec { track_m: 0.6, tyre_width_m: 0.26, kingpin_offset_m: 0.0, pivot: None },
//!     rear_axle: AxleSpec { track_m: 0.8, tyre_width_m: 0.2 },
//! })
//! .unwrap();
//! let tyre = TyreLaw { stiffness_n_m: 1e5, damping_n_s_m: 3000.0 };
//! let spec = DynamicSpec {
//!     main_inertia: Inertia::diagonal(170.0, 390.0, 430.0),
//!     second: SecondBody::None,
//!     rear_tyre: tyre,
//!     front_tyre: tyre,
//!     stop: None,
//!     friction: FrictionLaw { mu: 0.9, eps_m_s: 0.05 },
//! };
//! let model = DynamicModel::new(&tractor, &spec).unwrap();
//! let request = ScenarioRequest {
//!     kind: ScenarioKind::Drop,
//!     slope_rad: 10f64.to_radians(),
//!     speed_m_s: 0.0,
//!     height_m: 0.05,
//!     side: Side::Right,
//!     duration_s: None,
//!     dt_s: 5e-4,
//! };
//! let summary = run(&model, &request, &RunOptions::default(), &mut NoObserver).unwrap();
//! assert!(!summary.overturn);
//! // No, but it rolls it by over 5 degrees more than the slope.
//! assert!(summary.max_world_roll_rad > 15f64.to_radians());
//! ```

// Small fixed-size matrix algebra reads best indexed.
#![allow(clippy::needless_range_loop)]

mod critical;
mod energy;
mod environment;
mod equations;
mod fit;
pub mod forces;
mod ground;
mod integrator;
mod linalg;
mod model;
mod output;
mod params;
mod scenario;
mod state;

pub use critical::{
    critical_height, Critical, CriticalRequest, BRACKET_M, MAX_HEIGHT_M, START_HEIGHT_M,
};
pub use energy::Energies;
pub use environment::{Environment, SlopeProfile, SLOPE_HOLD_S, SLOPE_RAMP_S};
pub use equations::{ContactForces, Evaluation};
pub use fit::{fit_damped_sine, DampedSine};
pub use ground::{
    EventGround, GroundSample, HalfSineBump, Level, PlateDrop, Side, Terrain, BUMP_LENGTH_M,
    DROP_RAMP_S,
};
pub use integrator::{
    check_step, rk4_step, stiffest_rates, Rates, StepCheck, RK4_REAL_LIMIT, RK4_STABLE_RADIUS,
};
pub use model::{AxleConditions, DynamicModel, ModelError, Tangential, POINTS, POINT_WHEEL};
pub use output::{ImuReading, NoObserver, Observer, Sample, SideLift, Summary};
pub use params::{
    estimate, AxleBody, DynamicSpec, FrictionLaw, Inertia, ParamError, ParamProblem, SecondBody,
    StopLaw, TyreLaw, MAX_FRICTION_COEFFICIENT, MAX_FRICTION_EPS_M_S, MAX_INERTIA_KG_M2,
    MAX_LAW_COEFFICIENT, MIN_FRICTION_EPS_M_S, MIN_INERTIA_KG_M2,
};
pub use scenario::MAX_HEIGHT_M as MAX_EVENT_HEIGHT_M;
pub use scenario::{
    prepare, run, run_prepared, Prepared, RequestError, RunError, RunOptions, ScenarioKind,
    ScenarioRequest, DROP_HORIZON_S, DROP_START_S, EXTEND_ABOVE_RAD, EXTEND_STEP_S, MAX_DT_S,
    MAX_DURATION_S, MAX_EXTENSION_S, MAX_SAMPLE_RATE_HZ, MAX_SLOPE_RAD, MAX_SPEED_M_S, MAX_STEPS,
    MIN_BUMP_SPEED_M_S, MIN_DT_S, OVERTURN_RAD, ROLL_HORIZON_S, ROLL_RATE_RAD_S,
    TILT_RAMP_RATE_RAD_S,
};
pub use state::{Attitude, State, STATE_LEN};
