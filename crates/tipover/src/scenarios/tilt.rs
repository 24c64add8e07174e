//! The stability map on the statics core: for a heading, the plane tilted
//! from level under the vehicle standing straight, the equilibrium
//! followed, and the events and the overturn found (MODEL section 10).
//!
//! Heading is measured from uphill to the vehicle's longitudinal axis,
//! anticlockwise seen from above: 0 nose uphill, 90 degrees left side
//! downhill.
//!
//! For a single rigid body on rigid contacts on a level plane everything has
//! a closed form (`rigid_tilt`): the loads, the lifts, the tip
//! where the projection of the centre of gravity reaches an edge of the
//! support polygon. The continuation finds the same tip (a test holds them
//! together); the closed form is what is reported.

use glam::{DVec2, DVec3};

use crate::ground::Ground;
use crate::mechanics::continuation::{overturn, Overturn, OverturnError};
use crate::mechanics::{ContactSpec, Equilibrium, Model, ModelError, Modes, Solver};
use crate::support::stability::{EdgeSide, RollPart};
use crate::vehicle::Vehicle;

/// One heading of the map: the events of the rising tilt and, for a tip,
/// the side it tips toward and the part that goes first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TiltResult {
    /// The events and the tip or roll-away.
    pub overturn: Overturn,
    /// For a tip: the side of the support it tips over (the mode of the
    /// support in force with the smallest margin just before it).
    pub tip_side: Option<EdgeSide>,
    /// For a tip: the part that goes first.
    pub tip_part: RollPart,
}

/// The effective gravity, in the ground's frame, of a plane tilted by a
/// rising angle with its uphill direction at `heading_from_uphill_rad`
/// from `longitudinal` (unit, in the ground's plane), m/s^2.
pub fn tilted_gravity(longitudinal: DVec2, heading_from_uphill_rad: f64) -> impl Fn(f64) -> DVec3 {
    let (s, c) = libm::sincos(-heading_from_uphill_rad);
    let up = DVec2::new(
        longitudinal.x * c - longitudinal.y * s,
        longitudinal.x * s + longitudinal.y * c,
    );
    move |angle_rad: f64| {
        let g = crate::STANDARD_GRAVITY_M_S2;
        let (sa, ca) = libm::sincos(angle_rad);
        DVec3::new(-up.x * g * sa, -up.y * g * sa, -g * ca)
    }
}

/// Why a heading of the map has no result.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum TiltError {
    /// The model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The continuation could not go on, or has no friction-free answer.
    #[error(transparent)]
    Overturn(#[from] OverturnError),
    /// The heading or friction is not finite.
    #[error("the heading and the friction coefficient must be finite numbers")]
    NotFinite,
}

/// One step of a rising tilt: the loads and the joint there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TiltStep {
    /// Tilt, rad.
    pub tilt_rad: f64,
    /// Normal loads, N: rear left, rear right, front left, front right.
    pub loads_n: [f64; 4],
    /// Joint angle, rad.
    pub joint_rad: f64,
    /// Which tyres have lifted.
    pub lifted: [bool; 4],
}

impl TiltStep {
    fn of(tilt_rad: f64, e: &Equilibrium) -> Self {
        Self {
            tilt_rad,
            loads_n: e.loads_n,
            joint_rad: e.joint_rad,
            lifted: e.lifted,
        }
    }
}

/// The vehicle standing straight on `ground`, the plane tilted at
/// `heading_from_uphill_rad`; `friction` gives the sliding event.
/// `on_step` sees each step. A single rigid body on rigid contacts on a
/// level plane has closed forms for all of it (`rigid_tilt`);
/// anything else is followed by the statics core's continuation.
pub fn tilt_on<G: Ground + ?Sized>(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    ground: &G,
    heading_from_uphill_rad: f64,
    friction: Option<f64>,
    mut on_step: impl FnMut(TiltStep),
) -> Result<TiltResult, TiltError> {
    if !heading_from_uphill_rad.is_finite() || friction.is_some_and(|m| !m.is_finite()) {
        return Err(TiltError::NotFinite);
    }
    let model = Model::new(vehicle, vehicle.straight(), contacts)?;
    let l = model.longitudinal.truncate();
    let path = tilted_gravity(l, heading_from_uphill_rad);
    let level = ground
        .plane()
        .is_some_and(|p| p.gradient == glam::DVec2::ZERO);
    if model.is_rigid_body() && level {
        let stance = vehicle.stance_straight();
        return Ok(super::rigid_tilt::rigid_tilt(
            &model,
            &stance,
            &path,
            heading_from_uphill_rad,
            friction,
            on_step,
        ));
    }
    let mut result = overturn(&model, ground, &path, friction, |a, e| {
        on_step(TiltStep::of(a, e))
    })?;
    let Some(loss) = result.tip else {
        return Ok(TiltResult {
            overturn: result,
            tip_side: None,
            tip_part: RollPart::Whole,
        });
    };
    // The side: the weakest mode of the support in force just before.
    let solver = Solver::new(&model, ground);
    let mut s = loss.state;
    let g = path(loss.angle_rad);
    let tip_side = solver
        .solve(&mut s, g)
        .ok()
        .and_then(|eq| Modes::new(&model, &eq, g).measures().weakest())
        .map(|m| m.side);
    result.set_loss(loss);
    Ok(TiltResult {
        overturn: result,
        tip_side,
        tip_part: loss.part,
    })
}

/// [`tilt_on`] on a flat plane: one heading of the stability map.
pub fn tilt(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    heading_from_uphill_rad: f64,
    friction: Option<f64>,
) -> Result<TiltResult, TiltError> {
    tilt_on(
        vehicle,
        contacts,
        &crate::ground::Flat,
        heading_from_uphill_rad,
        friction,
        |_| {},
    )
}
