//! The statics core (MODEL section 10): bodies, joints, unilateral tyre
//! contacts with tangential conditions, the equilibrium on any ground, its
//! tipping modes, and overturn by continuation.
//!
//! - [`config`]: the configuration (the rear body's pose, the joint angle)
//!   and its increments; the kinematics of the bodies' points.
//! - [`model`]: a vehicle and its steering as the core sees it: one or two
//!   rigid bodies, an optional revolute joint with stops, and four tyres,
//!   each a contact segment on its radial spring, with its axle's
//!   tangential condition.
//! - [`tyre_law`]: the tyre's radial law, `bed` or `ends`, in closed form.
//! - `energy`: the potential energy and its exact derivatives.
//! - `constraints`: the tyres' grips (stiff springs where a tyre took
//!   hold: sideways, along a braked wheel, a differential's pair) and the
//!   rows of a stop, a held joint and a placement.
//! - [`solver`]: the equilibrium, by Newton's method in the motions the
//!   conditions allow.
//! - [`modes`]: the tipping modes of an equilibrium and their measures.
//! - [`continuation`]: the tilt raised from level, the events found.
//! - [`friction`], [`placement`]: joints held by friction; setting a
//!   vehicle down on a ground.

// Small dense numerics read best indexed: the loops below run over the
// coordinates of fixed-size vectors and matrices.
#![allow(clippy::needless_range_loop)]

pub mod config;
pub(crate) mod constraints;
pub mod continuation;
pub(crate) mod energy;
pub mod friction;
pub(crate) mod linalg;
pub mod model;
pub mod modes;
pub mod placement;
pub mod solver;
pub mod tyre_law;

pub use config::Config;
pub use constraints::{ALONG_GIVE, LATERAL_GIVE};
pub use continuation::{
    overturn, overturn_with, Event, EventKind, Overturn, OverturnError, TiltPath, TipCause,
};
pub use model::{ContactSpec, Model, ModelError, Rigidity, Wheels};
pub use modes::{Mode, ModeMeasures, Modes};
pub use solver::{Equilibrium, EquilibriumError, Placement, Solver, State};
pub use tyre_law::TyreContact;
