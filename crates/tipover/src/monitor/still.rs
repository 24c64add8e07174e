//! Gyroscope bias estimated while the vehicle stands still.
//!
//! Still means, for at least [`STILL_MIN_S`]: the rate about the current bias
//! estimate is small, the specific force is close to 1 g, the ground speed
//! (when given) is close to zero, and the direction of the low-passed specific
//! force has not turned by more than [`STILL_MAX_TURN_RAD`]. The last test is
//! what keeps a slow, steady tilt (a tilting table) from being learnt as bias:
//! the gyroscope alone cannot tell the two apart. While still, the bias
//! estimate follows the raw rate with time constant [`BIAS_TIME_CONSTANT_S`].

use glam::DVec3;

use super::lowpass::LowPass;
use crate::STANDARD_GRAVITY_M_S2;

/// Largest rate about the bias estimate that counts as still, rad/s (2 deg/s):
/// above the turn-on bias of a calibrated MEMS gyroscope (tenths of a degree a
/// second), below any deliberate motion of a tractor.
pub const STILL_MAX_RATE_RAD_S: f64 = 0.035;
/// Largest departure of the specific force from 1 g that counts as still,
/// m/s^2: engine vibration at idle is a few tenths.
pub const STILL_MAX_ACCEL_ERROR_M_S2: f64 = 0.5;
/// Largest ground speed that counts as still, m/s.
pub const STILL_MAX_SPEED_M_S: f64 = 0.05;
/// Largest turn of the measured "up" during a still period, rad (0.25 deg):
/// five times the noise of the low-passed direction with 0.05 m/s^2 of noise,
/// and reached in 0.25 s by a table tilting at 1 deg/s.
pub const STILL_MAX_TURN_RAD: f64 = 0.25 * core::f64::consts::PI / 180.0;
/// Time the conditions must hold before the bias is learnt, s.
pub const STILL_MIN_S: f64 = 0.5;
/// Time constant of the bias estimate while still, s: long against the
/// gyroscope's noise, short against a session.
pub const BIAS_TIME_CONSTANT_S: f64 = 2.0;
/// Low-pass of the specific force for the direction test, s.
const DIRECTION_TIME_CONSTANT_S: f64 = 0.2;

/// Stillness detector and bias estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BiasEstimator {
    bias_rad_s: DVec3,
    direction: LowPass,
    anchor: Option<DVec3>,
    still_for_s: f64,
}

impl BiasEstimator {
    pub(crate) fn new() -> Self {
        Self {
            bias_rad_s: DVec3::ZERO,
            direction: LowPass::new(DIRECTION_TIME_CONSTANT_S),
            anchor: None,
            still_for_s: 0.0,
        }
    }

    /// Forget the stillness history; keep the bias learnt so far.
    pub(crate) fn restart(&mut self) {
        self.direction.reset();
        self.anchor = None;
        self.still_for_s = 0.0;
    }

    /// Current bias estimate, rad/s, body axes.
    pub(crate) fn bias_rad_s(&self) -> DVec3 {
        self.bias_rad_s
    }

    /// True when the last sample was part of a still period long enough to learn from.
    pub(crate) fn is_still(&self) -> bool {
        self.still_for_s >= STILL_MIN_S
    }

    /// Feed one sample (body axes) and learn from it if still.
    pub(crate) fn update(
        &mut self,
        rate_rad_s: DVec3,
        specific_force_m_s2: DVec3,
        speed_m_s: Option<f64>,
        dt_s: f64,
    ) {
        let dir = self.direction.update(specific_force_m_s2, dt_s);
        let quiet = (rate_rad_s - self.bias_rad_s).length() < STILL_MAX_RATE_RAD_S
            && (specific_force_m_s2.length() - STANDARD_GRAVITY_M_S2).abs()
                < STILL_MAX_ACCEL_ERROR_M_S2
            && speed_m_s.is_none_or(|v| v.abs() < STILL_MAX_SPEED_M_S);
        let turned = match self.anchor {
            Some(a) => a.angle_between(dir) > STILL_MAX_TURN_RAD,
            None => true,
        };
        if !quiet || turned {
            self.anchor = Some(dir);
            self.still_for_s = 0.0;
            return;
        }
        self.still_for_s += dt_s;
        if self.is_still() {
            let k = 1.0 - libm::exp(-dt_s / BIAS_TIME_CONSTANT_S);
            self.bias_rad_s += (rate_rad_s - self.bias_rad_s) * k;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: DVec3 = DVec3::new(0.0, 0.0, STANDARD_GRAVITY_M_S2);

    #[test]
    fn learns_a_constant_bias_while_standing() {
        let bias = DVec3::new(0.004, -0.003, 0.006);
        let mut b = BiasEstimator::new();
        for _ in 0..1500 {
            b.update(bias, G, Some(0.0), 0.01);
        }
        assert!((b.bias_rad_s() - bias).length() < 0.01 * bias.length());
    }

    #[test]
    fn a_slow_tilt_is_not_learnt_as_bias() {
        // 1 deg/s about x: the gyroscope reads it and up turns with it.
        let rate = 1f64.to_radians();
        let mut b = BiasEstimator::new();
        for i in 0..2000 {
            let a = rate * i as f64 * 0.01;
            let up = DVec3::new(0.0, a.sin(), a.cos()) * STANDARD_GRAVITY_M_S2;
            b.update(DVec3::new(rate, 0.0, 0.0), up, None, 0.01);
        }
        assert!(b.bias_rad_s().length() < 1e-12, "{}", b.bias_rad_s());
    }

    #[test]
    fn moving_is_not_still() {
        let mut b = BiasEstimator::new();
        for _ in 0..500 {
            b.update(DVec3::new(0.0, 0.0, 0.01), G, Some(2.0), 0.01);
        }
        assert!(!b.is_still());
        assert!(b.bias_rad_s().length() < 1e-12);
    }
}
