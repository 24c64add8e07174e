//! The reference scenario (SPEC sections 2 and 4): the tractor driven
//! anticlockwise around a circle of radius r on a plane of slope alpha, its
//! rear axle centre at angular position phi.
//!
//! Plane coordinates have the circle's centre at the origin and the steepest
//! ascent along -Y: phi = 90 degrees, at (0, r), is the lowest point of the
//! circle and phi = 270 degrees the highest.

use crate::ground::{GroundError, GroundPlane};
use crate::math::{cos, sin};
use crate::stability::{evaluate, Stability, StabilityError};
use crate::stance::{Pose, Stance};
use crate::vehicle::{KinematicsError, Steering, Vehicle};

/// A vehicle set up to run the circle: its steady-turn steering computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleSetup {
    vehicle: Vehicle,
    radius_m: f64,
    steering: Steering,
}

/// Why a point of the circle study has no result.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum CircleError {
    /// The slope is outside [0, 90) degrees.
    #[error(transparent)]
    Ground(#[from] GroundError),
    /// The vehicle could not be placed.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The stance has no stability measures.
    #[error(transparent)]
    Stability(#[from] StabilityError),
}

impl CircleSetup {
    /// The vehicle on a circle of radius `radius_m` (> 0, anticlockwise),
    /// with steady-turn steering (Ackermann or articulation). A radius below
    /// the vehicle's minimum turning radius is an error that states it.
    pub fn new(vehicle: &Vehicle, radius_m: f64) -> Result<Self, KinematicsError> {
        if !(radius_m > 0.0) {
            return Err(KinematicsError::RadiusNotFinite { radius_m });
        }
        let steering = vehicle.steady_turn(radius_m)?;
        Ok(Self {
            vehicle: *vehicle,
            radius_m,
            steering,
        })
    }

    /// The vehicle on a circle of radius `radius_m` with a steering of the
    /// caller's choice (the paper construction's articulation, say), checked
    /// against the vehicle's limits.
    pub fn with_steering(
        vehicle: &Vehicle,
        radius_m: f64,
        steering: Steering,
    ) -> Result<Self, KinematicsError> {
        if !(radius_m > 0.0 && radius_m.is_finite()) {
            return Err(KinematicsError::RadiusNotFinite { radius_m });
        }
        vehicle.stance(Pose::ORIGIN, steering)?;
        Ok(Self {
            vehicle: *vehicle,
            radius_m,
            steering,
        })
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// Radius of the rear axle centre's path, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// The steering used.
    pub fn steering(&self) -> Steering {
        self.steering
    }

    /// Rear axle centre at angular position `phi_rad`, heading along the
    /// anticlockwise tangent.
    pub fn pose_at(&self, phi_rad: f64) -> Pose {
        Pose {
            position_m: glam::DVec2::new(
                self.radius_m * cos(phi_rad),
                self.radius_m * sin(phi_rad),
            ),
            heading_rad: phi_rad + core::f64::consts::FRAC_PI_2,
        }
    }

    /// The vehicle placed at angular position `phi_rad`.
    pub fn stance_at(&self, phi_rad: f64) -> Result<Stance, KinematicsError> {
        self.vehicle.stance(self.pose_at(phi_rad), self.steering)
    }

    /// Physical-mode stability at angular position `phi_rad` on slope `slope_rad`.
    pub fn evaluate(&self, slope_rad: f64, phi_rad: f64) -> Result<Stability, CircleError> {
        let plane = GroundPlane::circle_scenario(slope_rad)?;
        let stance = self.stance_at(phi_rad)?;
        Ok(evaluate(&stance, plane.gravity_m_s2())?)
    }
}
