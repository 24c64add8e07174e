//! # tipover
//!
//! Quasi-static rollover stability of agricultural tractors, conventional and
//! articulated, on slopes.
//!
//! The library holds all the physics and does no I/O: it reads no files and no
//! clock and prints nothing. Everything inside is SI (m, kg, s, N, rad); degrees
//! and percent appear only at the edges (the CLI, files, plots). The model and
//! its conventions are written down in `docs/MODEL.md` and `ARCHITECTURE.md`.
//!
//! The evaluation path ([`support::stability::evaluate`],
//! [`scenarios::circle::CircleSetup`],
//! [`publication::paper_index::PaperSetup`]) allocates nothing and never panics on user
//! input. Without the default `std` feature the crate is `no_std` and takes its
//! maths from `libm`.
//!
//! ```
//! use tipover::vehicle::{AxleSpec, CgSpec, ConventionalSpec, FrontAxleSpec, Vehicle};
//! use tipover::support::overturn::static_overturn;
//!
//! // Is a 1.2 m-track tractor with its centre of gravity 0.7 m high stable on a
//! // 20 degree cross-slope?
//! let spec = ConventionalSpec {
//!     mass_kg: 2000.0,
//!     wheelbase_m: 2.0,
//!     max_steer_rad: 0.7,
//!     cg: CgSpec { forward_m: 0.8, left_m: 0.0, height_m: 0.7 },
//!     front_axle: FrontAxleSpec { track_m: 1.0, tyre_width_m: 0.2, kingpin_offset_m: 0.0, pivot: None },
//!     rear_axle: AxleSpec { track_m: 1.0, tyre_width_m: 0.2 },
//! };
//! let tractor = Vehicle::conventional(spec).unwrap();
//! let stance = tractor.stance_straight();
//! // Heading 90 degrees from uphill: the left side faces downhill.
//! let overturn = static_overturn(&stance, core::f64::consts::FRAC_PI_2).unwrap();
//! // Closed form: tan(alpha) = (track/2 + tyre/2) / height = 0.6 / 0.7.
//! assert!((overturn.angle_rad - (0.6f64 / 0.7).atan()).abs() < 1e-12);
//! assert!(overturn.angle_rad > 20f64.to_radians());
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

// Layers, each using only those above it: geometry; ground; vehicle;
// support (the closed forms); mechanics (the statics core); measures;
// scenarios; publication and monitor; checks (test-station procedures);
// dynamics (the dynamic model); file (vehicle files).
pub mod checks;
pub mod dynamics;
#[cfg(feature = "file")]
pub mod file;
pub mod geometry;
pub mod ground;
pub mod measures;
pub mod mechanics;
pub mod monitor;
pub mod publication;
pub mod scenarios;
pub mod support;
pub mod vehicle;

pub use glam::{DVec2, DVec3};

/// Standard gravity, m/s^2 (MODEL section 2).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;
