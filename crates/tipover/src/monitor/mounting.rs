//! How the IMU is mounted: the rotation from sensor axes to body axes.

use glam::{DQuat, DVec3, EulerRot};

/// Orientation of the sensor's axes in the body frame (ISO 8855: x forward,
/// y left, z up), as yaw, then pitch, then roll of the sensor relative to the
/// body (intrinsic z-y-x, right-handed), rad. All zero: sensor axes are body
/// axes.
///
/// A sensor turned so that its x axis points to the vehicle's left has
/// `yaw_rad = pi/2`; one mounted upside down about its x axis has
/// `roll_rad = pi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorMounting {
    /// Rotation about the body z axis, rad, positive turning the sensor's x
    /// axis to the left.
    pub yaw_rad: f64,
    /// Then about the once-turned y axis, rad, positive lowering the sensor's x axis.
    pub pitch_rad: f64,
    /// Then about the sensor's own x axis, rad, positive lowering its y axis.
    pub roll_rad: f64,
}

impl SensorMounting {
    /// Sensor axes aligned with the body axes.
    pub const ALIGNED: SensorMounting = SensorMounting {
        yaw_rad: 0.0,
        pitch_rad: 0.0,
        roll_rad: 0.0,
    };

    /// True when every angle is finite.
    pub fn is_finite(&self) -> bool {
        self.yaw_rad.is_finite() && self.pitch_rad.is_finite() && self.roll_rad.is_finite()
    }

    /// The rotation taking a vector in sensor axes to body axes.
    pub fn sensor_to_body(&self) -> DQuat {
        // glam's ZYX takes (yaw, pitch, roll) in that order: named here once.
        DQuat::from_euler(EulerRot::ZYX, self.yaw_rad, self.pitch_rad, self.roll_rad)
    }

    /// A vector in sensor axes expressed in body axes.
    pub fn to_body(&self, sensor: DVec3) -> DVec3 {
        self.sensor_to_body() * sensor
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn a_sensor_yawed_left_reads_forward_motion_on_its_minus_y_axis() {
        let m = SensorMounting {
            yaw_rad: core::f64::consts::FRAC_PI_2,
            pitch_rad: 0.0,
            roll_rad: 0.0,
        };
        // The sensor's x axis points to the body's left.
        let v = m.to_body(DVec3::X);
        assert!((v - DVec3::Y).length() < TOL, "{v}");
    }

    #[test]
    fn pitch_lowers_the_sensor_x_axis_and_roll_lowers_its_y_axis() {
        let pitch = SensorMounting {
            yaw_rad: 0.0,
            pitch_rad: 0.1,
            roll_rad: 0.0,
        };
        assert!(pitch.to_body(DVec3::X).z < 0.0);
        let roll = SensorMounting {
            yaw_rad: 0.0,
            pitch_rad: 0.0,
            roll_rad: 0.1,
        };
        assert!(
            roll.to_body(DVec3::Y).z > 0.0,
            "the sensor's y (left) rises"
        );
        assert!(roll.to_body(DVec3::NEG_Y).z < 0.0);
    }

    #[test]
    fn upside_down_sensor_reads_gravity_reaction_on_minus_z() {
        let m = SensorMounting {
            yaw_rad: 0.0,
            pitch_rad: 0.0,
            roll_rad: core::f64::consts::PI,
        };
        let v = m.to_body(DVec3::new(0.0, 0.0, -9.8));
        assert!((v - DVec3::new(0.0, 0.0, 9.8)).length() < 1e-9);
    }
}
