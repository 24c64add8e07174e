//! Attitude from gyroscope and accelerometer: a Mahony complementary filter
//! (Mahony, Hamel, Pflimlin 2008, the proportional-integral form) on a unit
//! quaternion, with start-up gains that decay to the nominal ones. The
//! integral term is the gyroscope bias: `update` returns the correction error
//! and the caller (the monitor) moves its bias estimate by `-ki * error * dt`,
//! so that one estimate is learnt both while still and while moving.
//!
//! The quaternion is the body-to-world rotation; world z is up. The filter
//! integrates the bias-corrected body rate and turns the estimate toward the
//! measured "up" (the accelerometer's specific force with the vehicle's own
//! acceleration removed by the caller) at a rate proportional to the error.

use glam::{DQuat, DVec3, EulerRot};

use crate::geometry::math::{atan2, sqrt};

/// Roll and pitch of the body relative to the horizontal, rad (ISO 8855:
/// roll positive lowers the right side, pitch positive lowers the nose).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tilt {
    /// Roll, rad.
    pub roll_rad: f64,
    /// Pitch, rad.
    pub pitch_rad: f64,
}

impl Tilt {
    /// Roll and pitch of a body whose "up" (unit, body axes) is `up`.
    pub fn from_up(up: DVec3) -> Self {
        Self {
            roll_rad: atan2(up.y, up.z),
            pitch_rad: atan2(-up.x, sqrt(up.y * up.y + up.z * up.z)),
        }
    }

    /// The world's "up" in body axes for this tilt (unit).
    pub fn up(&self) -> DVec3 {
        let (sr, cr) = libm::sincos(self.roll_rad);
        let (sp, cp) = libm::sincos(self.pitch_rad);
        DVec3::new(-sp, cp * sr, cp * cr)
    }
}

/// Gains of the filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeGains {
    /// Proportional gain of the accelerometer correction, rad/s per unit of
    /// error (1 / the correction's time constant). Larger follows the
    /// accelerometer faster and lets more vibration through.
    pub kp_rad_s: f64,
    /// Gain at start (and restart), decaying linearly to `kp_rad_s` over
    /// `startup_s`, so that a poor first estimate is corrected quickly.
    pub startup_kp_rad_s: f64,
    /// Length of the start-up phase, s.
    pub startup_s: f64,
    /// Integral gain, rad/s^2 per unit of error: the gyroscope bias moves by
    /// `-ki * error` per second. Zero turns the integral term off.
    pub ki_rad_s2: f64,
    /// Integral gain at start (and restart), decaying linearly to
    /// `ki_rad_s2` over `startup_s` (>= `ki_rad_s2`).
    pub startup_ki_rad_s2: f64,
}

/// Filter state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Attitude {
    gains: AttitudeGains,
    /// Body to world; `None` before the first sample.
    q: Option<DQuat>,
    startup_left_s: f64,
}

impl Attitude {
    pub(crate) fn new(gains: AttitudeGains) -> Self {
        Self {
            gains,
            q: None,
            startup_left_s: gains.startup_s,
        }
    }

    /// Start again from the next sample.
    pub(crate) fn reset(&mut self) {
        self.q = None;
        self.startup_left_s = self.gains.startup_s;
    }

    /// Start from a measured "up" (body axes, any length > 0), yaw zero.
    /// An up that is not finite or zero leaves the filter unstarted.
    pub(crate) fn start_from_up(&mut self, up: DVec3) {
        let Some(up) = up.try_normalize() else {
            return;
        };
        let t = Tilt::from_up(up);
        let q = DQuat::from_euler(EulerRot::ZYX, 0.0, t.pitch_rad, t.roll_rad);
        if q.is_finite() {
            self.q = Some(q);
            self.startup_left_s = self.gains.startup_s;
        }
    }

    /// Start level (yaw, pitch, roll zero): for tests of convergence.
    #[cfg(test)]
    pub(crate) fn start_level(&mut self) {
        self.q = Some(DQuat::IDENTITY);
        self.startup_left_s = self.gains.startup_s;
    }

    /// True once a first sample has been taken.
    pub(crate) fn is_started(&self) -> bool {
        self.q.is_some()
    }

    /// A gain now: `nominal` after start-up, `startup` at its beginning.
    fn gain(&self, nominal: f64, startup: f64) -> f64 {
        let g = &self.gains;
        if self.startup_left_s > 0.0 && g.startup_s > 0.0 {
            nominal + (startup - nominal) * (self.startup_left_s / g.startup_s)
        } else {
            nominal
        }
    }

    /// Integral gain now, rad/s^2.
    pub(crate) fn ki(&self) -> f64 {
        self.gain(self.gains.ki_rad_s2, self.gains.startup_ki_rad_s2)
    }

    /// One step of `dt_s` with the bias-corrected body rate `rate_rad_s` and,
    /// when trusted, the measured up (specific force less the vehicle's
    /// acceleration, body axes, any length > 0). Returns the correction
    /// error (measured up x estimated up, body axes) when one was applied.
    pub(crate) fn update(
        &mut self,
        rate_rad_s: DVec3,
        up: Option<DVec3>,
        dt_s: f64,
    ) -> Option<DVec3> {
        let Some(q) = self.q else {
            if let Some(u) = up {
                self.start_from_up(u);
            }
            return None;
        };
        let mut omega = rate_rad_s;
        let mut error = None;
        if let Some(u) = up {
            let measured = u.normalize_or_zero();
            let estimated = q.inverse() * DVec3::Z;
            // Turning the estimate about measured x estimated moves the
            // estimated up toward the measured one (d/dt v = v x omega).
            let e = measured.cross(estimated);
            omega += e * self.gain(self.gains.kp_rad_s, self.gains.startup_kp_rad_s);
            error = e.is_finite().then_some(e);
        }
        let next = (q * DQuat::from_scaled_axis(omega * dt_s)).normalize();
        if next.is_finite() {
            self.q = Some(next);
        }
        self.startup_left_s = (self.startup_left_s - dt_s).max(0.0);
        error
    }

    /// The world's up in body axes (unit).
    pub(crate) fn up(&self) -> Option<DVec3> {
        self.q.map(|q| q.inverse() * DVec3::Z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GAINS: AttitudeGains = AttitudeGains {
        kp_rad_s: 1.0,
        startup_kp_rad_s: 10.0,
        startup_s: 1.0,
        ki_rad_s2: 0.0,
        startup_ki_rad_s2: 0.0,
    };

    fn tilt(roll_deg: f64, pitch_deg: f64) -> Tilt {
        Tilt {
            roll_rad: roll_deg.to_radians(),
            pitch_rad: pitch_deg.to_radians(),
        }
    }

    #[test]
    fn tilt_and_up_are_inverse_and_signs_follow_iso_8855() {
        let t = tilt(12.0, -7.0);
        let back = Tilt::from_up(t.up());
        assert!((back.roll_rad - t.roll_rad).abs() < 1e-12);
        assert!((back.pitch_rad - t.pitch_rad).abs() < 1e-12);
        // Right side down: up leans toward the body's left (+y).
        assert!(tilt(10.0, 0.0).up().y > 0.0);
        // Nose down: up leans backward (-x).
        assert!(tilt(0.0, 10.0).up().x < 0.0);
    }

    #[test]
    fn from_level_the_filter_turns_to_a_measured_tilt_within_half_a_degree_in_two_seconds() {
        let truth = tilt(20.0, -10.0);
        let mut a = Attitude::new(GAINS);
        a.start_level();
        let dt = 0.01;
        for _ in 0..200 {
            a.update(DVec3::ZERO, Some(truth.up() * 9.8), dt);
        }
        let t = Tilt::from_up(a.up().unwrap());
        assert!(
            (t.roll_rad - truth.roll_rad).abs() < 0.5f64.to_radians(),
            "{t:?}"
        );
        assert!(
            (t.pitch_rad - truth.pitch_rad).abs() < 0.5f64.to_radians(),
            "{t:?}"
        );
    }

    #[test]
    fn the_gyro_alone_carries_a_roll_rate_into_roll() {
        let mut a = Attitude::new(GAINS);
        a.start_level();
        for _ in 0..100 {
            a.update(DVec3::new(0.1, 0.0, 0.0), None, 0.01);
        }
        let t = Tilt::from_up(a.up().unwrap());
        assert!((t.roll_rad - 0.1).abs() < 1e-9, "{t:?}");
    }
}
