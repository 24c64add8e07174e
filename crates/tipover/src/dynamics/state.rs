//! The state of the dynamic model in its reduced coordinates (MODEL
//! section 11), and the attitude read from it.
//!
//! Coordinates: the main body's centre of gravity in the ground frame
//! (X along the contour, Y up the slope, Z the slope's normal), its
//! orientation as a unit quaternion (body to ground), the joint's angle
//! beta. Speeds: the centre of gravity's velocity in the ground frame, the
//! main body's angular velocity in its own axes, the joint's rate. Two
//! running integrals ride along: the energy dissipated and the work done
//! by the ground's motion.

use glam::{DMat3, DQuat, DVec3};

/// Numbers in a state.
pub const STATE_LEN: usize = 17;

pub(crate) const POS: usize = 0;
pub(crate) const QUAT: usize = 3;
pub(crate) const VEL: usize = 7;
pub(crate) const OMEGA: usize = 10;
pub(crate) const BETA: usize = 13;
pub(crate) const BETA_RATE: usize = 14;
pub(crate) const DISSIPATED: usize = 15;
pub(crate) const GROUND_WORK: usize = 16;

/// A state of the dynamic model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub(crate) y: [f64; STATE_LEN],
}

#[inline]
pub(crate) fn vec3(y: &[f64; STATE_LEN], at: usize) -> DVec3 {
    DVec3::new(y[at], y[at + 1], y[at + 2])
}

#[inline]
pub(crate) fn set3(y: &mut [f64; STATE_LEN], at: usize, v: DVec3) {
    y[at] = v.x;
    y[at + 1] = v.y;
    y[at + 2] = v.z;
}

impl State {
    /// A state from its parts: the main body's centre of gravity (m) and
    /// velocity (m/s) in the ground frame, its orientation (body to
    /// ground), its angular velocity in body axes (rad/s), the joint's
    /// angle (rad) and rate (rad/s).
    pub fn new(
        cg_m: DVec3,
        orientation: DQuat,
        velocity_m_s: DVec3,
        angular_velocity_rad_s: DVec3,
        joint_rad: f64,
        joint_rate_rad_s: f64,
    ) -> Self {
        let mut y = [0.0; STATE_LEN];
        set3(&mut y, POS, cg_m);
        let q = orientation.normalize();
        y[QUAT] = q.x;
        y[QUAT + 1] = q.y;
        y[QUAT + 2] = q.z;
        y[QUAT + 3] = q.w;
        set3(&mut y, VEL, velocity_m_s);
        set3(&mut y, OMEGA, angular_velocity_rad_s);
        y[BETA] = joint_rad;
        y[BETA_RATE] = joint_rate_rad_s;
        Self { y }
    }

    /// The main body's centre of gravity, ground frame, m.
    pub fn cg_m(&self) -> DVec3 {
        vec3(&self.y, POS)
    }

    /// The main body's orientation, body to ground (unit).
    pub fn orientation(&self) -> DQuat {
        quat(&self.y).normalize()
    }

    /// The rotation matrix body to ground.
    pub fn rotation(&self) -> DMat3 {
        DMat3::from_quat(self.orientation())
    }

    /// The main body's centre of gravity's velocity, ground frame, m/s.
    pub fn velocity_m_s(&self) -> DVec3 {
        vec3(&self.y, VEL)
    }

    /// The main body's angular velocity, its own axes, rad/s.
    pub fn angular_velocity_rad_s(&self) -> DVec3 {
        vec3(&self.y, OMEGA)
    }

    /// The joint's angle, rad (positive: the second body turned about +x
    /// relative to the main one).
    pub fn joint_rad(&self) -> f64 {
        self.y[BETA]
    }

    /// The joint's rate, rad/s.
    pub fn joint_rate_rad_s(&self) -> f64 {
        self.y[BETA_RATE]
    }

    /// Energy dissipated since the start, J.
    pub fn dissipated_j(&self) -> f64 {
        self.y[DISSIPATED]
    }

    /// Work done on the vehicle by the ground's motion (a dropping plate,
    /// a bump pushing the tyres up) since the start, J.
    pub fn ground_work_j(&self) -> f64 {
        self.y[GROUND_WORK]
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.y.iter().all(|v| v.is_finite())
    }

    /// The quaternion brought back to unit length (after a step).
    pub(crate) fn normalise(&mut self) {
        let q = quat(&self.y);
        let n = q.length();
        if n > 0.0 {
            for k in 0..4 {
                self.y[QUAT + k] /= n;
            }
        }
    }
}

#[inline]
pub(crate) fn quat(y: &[f64; STATE_LEN]) -> DQuat {
    DQuat::from_xyzw(y[QUAT], y[QUAT + 1], y[QUAT + 2], y[QUAT + 3])
}

/// Roll, pitch and yaw of a body, rad (intrinsic z-y-x: yaw, then pitch,
/// then roll).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attitude {
    /// Roll relative to the ground plane, atan2(R32, R33), rad: positive
    /// when the left side goes up (the right side down).
    pub roll_rad: f64,
    /// Pitch, asin(-R31), rad: positive nose down.
    pub pitch_rad: f64,
    /// Yaw, atan2(R21, R11), rad: positive turning left.
    pub yaw_rad: f64,
}

impl Attitude {
    /// The attitude of the rotation `r` (body to ground).
    pub fn of(r: &DMat3) -> Self {
        Self {
            roll_rad: libm::atan2(r.y_axis.z, r.z_axis.z),
            pitch_rad: libm::asin((-r.x_axis.z).clamp(-1.0, 1.0)),
            yaw_rad: libm::atan2(r.x_axis.y, r.x_axis.x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signs_of_the_attitude() {
        // Roll about x by +0.1: the left side (y) goes up.
        let r = DMat3::from_rotation_x(0.1);
        assert!(r.y_axis.z > 0.0);
        let a = Attitude::of(&r);
        assert!((a.roll_rad - 0.1).abs() < 1e-15 && a.pitch_rad.abs() < 1e-15);
        // Pitch about y by +0.1: the nose (x) goes down.
        let r = DMat3::from_rotation_y(0.1);
        assert!(r.x_axis.z < 0.0);
        assert!((Attitude::of(&r).pitch_rad - 0.1).abs() < 1e-15);
        // Yaw, then pitch, then roll.
        let r = DMat3::from_rotation_z(0.3)
            * DMat3::from_rotation_y(-0.2)
            * DMat3::from_rotation_x(0.4);
        let a = Attitude::of(&r);
        assert!((a.yaw_rad - 0.3).abs() < 1e-14);
        assert!((a.pitch_rad + 0.2).abs() < 1e-14);
        assert!((a.roll_rad - 0.4).abs() < 1e-14);
    }
}
