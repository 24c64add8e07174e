//! The stability map on the statics core: for a heading, the plane tilted
//! from level under the vehicle standing straight, the equilibrium
//! followed, and the events and the overturn found (SPEC section 10).
//!
//! Heading is measured from uphill to the vehicle's longitudinal axis,
//! anticlockwise seen from above: 0 nose uphill, 90 degrees left side
//! downhill.
//!
//! For a single rigid body on rigid contacts the tip is where the
//! projection of the centre of gravity reaches an edge of the support
//! polygon, in closed form ([`crate::overturn::static_overturn`]); the
//! continuation finds it too, and the closed form is what is reported.

use glam::{DVec2, DVec3};

use crate::ground::Ground;
use crate::mechanics::continuation::{overturn, Overturn, OverturnError};
use crate::mechanics::{ContactSpec, Equilibrium, Model, ModelError};
use crate::vehicle::Vehicle;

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

/// The vehicle standing straight on `ground`, the plane tilted at
/// `heading_from_uphill_rad`; `friction` gives the sliding event.
/// `on_step` sees each step's equilibrium.
pub fn tilt_on<G: Ground + ?Sized>(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    ground: &G,
    heading_from_uphill_rad: f64,
    friction: Option<f64>,
    on_step: impl FnMut(f64, &Equilibrium),
) -> Result<Overturn, TiltError> {
    if !heading_from_uphill_rad.is_finite() || friction.is_some_and(|m| !m.is_finite()) {
        return Err(TiltError::NotFinite);
    }
    let model = Model::new(vehicle, vehicle.straight(), contacts)?;
    let l = model.longitudinal.truncate();
    let path = tilted_gravity(l, heading_from_uphill_rad);
    let mut result = overturn(&model, ground, &path, friction, on_step)?;
    if model.is_rigid_body() && ground.is_flat() {
        if let (Some(mut tip), Ok(exact)) = (
            result.tip,
            crate::overturn::static_overturn(&vehicle.stance_straight(), heading_from_uphill_rad),
        ) {
            tip.angle_rad = exact.angle_rad;
            result.set_tip(tip);
        }
    }
    Ok(result)
}

/// [`tilt_on`] on a flat plane: one heading of the stability map.
pub fn tilt(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    heading_from_uphill_rad: f64,
    friction: Option<f64>,
) -> Result<Overturn, TiltError> {
    tilt_on(
        vehicle,
        contacts,
        &crate::ground::Flat,
        heading_from_uphill_rad,
        friction,
        |_, _| {},
    )
}
