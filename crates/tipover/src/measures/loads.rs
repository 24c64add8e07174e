//! Wheel loads, lateral load transfer and friction demand (MODEL section
//! 10): of an equilibrium of the statics core, or of the closed form of a
//! rigid body on a plane.

use glam::DVec3;

use crate::mechanics::friction::{demand, friction_demand};
use crate::mechanics::{Equilibrium, Model, Wheels};
use crate::support::loads::RigidLoads;

/// Normal load on each wheel, N: rear left, rear right, front left, front right.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelLoads {
    /// Loads along the ground's normal, N, in the order of the tyres.
    pub normal_n: [f64; 4],
    /// Lateral load transfer ratio (F_right - F_left) / (F_right + F_left):
    /// 0 balanced, +1 or -1 when one side carries everything.
    pub ltr: f64,
    /// The friction coefficient the tyres must supply under their
    /// tangential conditions (see [`demand`]); infinite where the tyres
    /// that could carry the force along the heading (braked ones, a
    /// differential's pair) bear nothing: no friction holds the vehicle.
    pub friction_demand: f64,
    /// Which wheels have lifted.
    pub lifted: [bool; 4],
}

/// Why wheel loads cannot be given.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// No equilibrium: the vehicle tips over or rolls away.
    #[error("no static equilibrium (the vehicle tips over or rolls away): no static wheel loads")]
    Tipping,
    /// A free joint held by friction alone: the loads depend on friction.
    #[error("the joint is held by friction alone: the wheel loads have no friction-free answer")]
    HeldByFriction,
}

fn ltr(f: &[f64; 4]) -> f64 {
    let left = f[0] + f[2];
    let right = f[1] + f[3];
    let total = left + right;
    if total > 0.0 {
        (right - left) / total
    } else {
        0.0
    }
}

impl WheelLoads {
    /// The loads of `eq`, an equilibrium of `model` under `g`.
    pub fn of(model: &Model, eq: &Equilibrium, g: DVec3) -> Self {
        Self {
            normal_n: eq.loads_n,
            ltr: ltr(&eq.loads_n),
            friction_demand: friction_demand(model, eq, g),
            lifted: eq.lifted,
        }
    }

    /// The closed-form loads of a rigid body on a plane (its normal the
    /// frame's z, its heading along `x`) of mass `mass_kg` under `g`, with
    /// the rear and front axles' `wheels`.
    pub fn rigid(r: &RigidLoads, wheels: [Wheels; 2], x: DVec3, mass_kg: f64, g: DVec3) -> Self {
        Self {
            normal_n: r.normal_n,
            ltr: ltr(&r.normal_n),
            friction_demand: demand(&r.normal_n, wheels, DVec3::Z, x, g * mass_kg),
            lifted: r.lifted,
        }
    }
}
