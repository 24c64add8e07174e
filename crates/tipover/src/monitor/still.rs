//! Gyroscope bias estimated while the vehicle stands still.
//!
//! Still means: the rate about the current bias estimate is small, the
//! specific force is close to 1 g, the ground speed (when given) is close to
//! zero, and the direction of the low-passed specific force has not turned by
//! more than [`STILL_MAX_TURN_RAD`] since the still period began. The last test
//! is what keeps a slow, steady tilt (a tilting table) from being learnt as
//! bias: the gyroscope alone cannot tell the two apart.
//!
//! The turn is seen only after a delay (the low-pass, then the threshold), so
//! the rate is averaged over blocks of [`STILL_BLOCK_S`] and a block is learnt
//! from only once the block after it has also been still: motion that starts
//! within a block is detected before the next block ends and discards both.
//! The delay for a tilt at 1 deg/s is about 0.55 s; tilts slower than about
//! 0.3 deg/s are detected after more than a block and can be partly learnt.
//! The estimate is the mean of the learnt blocks, then an exponential average
//! with time constant [`BIAS_TIME_CONSTANT_S`].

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
/// about five times the noise of the low-passed direction with 0.05 m/s^2 of
/// accelerometer noise at 100 Hz.
pub const STILL_MAX_TURN_RAD: f64 = 0.25 * core::f64::consts::PI / 180.0;
/// Length of a block of still samples, s: longer than the delay with which a
/// tilt of 0.3 deg/s or faster is detected.
pub const STILL_BLOCK_S: f64 = 1.0;
/// Time constant of the bias estimate once averaged, s: long against the
/// gyroscope's noise, short against a session.
pub const BIAS_TIME_CONSTANT_S: f64 = 10.0;
/// Largest gyroscope bias learnt, per axis, rad/s (2 deg/s): several times
/// the turn-on bias of a MEMS gyroscope; it bounds the integral term's
/// wind-up, and stays below the monitor's turn threshold (3 deg/s), so that a
/// learnt bias alone never looks like a turn.
pub const MAX_BIAS_RAD_S: f64 = STILL_MAX_RATE_RAD_S;
/// Low-pass of the specific force for the direction test, s.
const DIRECTION_TIME_CONSTANT_S: f64 = 0.3;

/// Stillness detector and bias estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BiasEstimator {
    bias_rad_s: DVec3,
    learnt_blocks: u32,
    direction: LowPass,
    anchor: Option<DVec3>,
    block_sum: DVec3,
    block_s: f64,
    pending: Option<DVec3>,
    still_for_s: f64,
}

impl BiasEstimator {
    pub(crate) fn new() -> Self {
        Self {
            bias_rad_s: DVec3::ZERO,
            learnt_blocks: 0,
            direction: LowPass::new(DIRECTION_TIME_CONSTANT_S),
            anchor: None,
            block_sum: DVec3::ZERO,
            block_s: 0.0,
            pending: None,
            still_for_s: 0.0,
        }
    }

    /// Forget the stillness history; keep the bias learnt so far.
    pub(crate) fn restart(&mut self) {
        self.direction.reset();
        self.interrupt(None);
    }

    fn interrupt(&mut self, anchor: Option<DVec3>) {
        self.anchor = anchor;
        self.block_sum = DVec3::ZERO;
        self.block_s = 0.0;
        self.pending = None;
        self.still_for_s = 0.0;
    }

    /// Current bias estimate, rad/s, body axes.
    pub(crate) fn bias_rad_s(&self) -> DVec3 {
        self.bias_rad_s
    }

    /// Move the bias estimate by `delta_rad_s` (the attitude filter's
    /// integral term), each component held within +-[`MAX_BIAS_RAD_S`].
    pub(crate) fn nudge(&mut self, delta_rad_s: DVec3) {
        let next = self.bias_rad_s + delta_rad_s;
        if next.is_finite() {
            self.bias_rad_s =
                next.clamp(DVec3::splat(-MAX_BIAS_RAD_S), DVec3::splat(MAX_BIAS_RAD_S));
        }
    }

    /// True when the vehicle has been still long enough to learn from.
    pub(crate) fn is_still(&self) -> bool {
        self.still_for_s >= 2.0 * STILL_BLOCK_S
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
            self.interrupt(Some(dir));
            return;
        }
        self.still_for_s += dt_s;
        self.block_sum += rate_rad_s * dt_s;
        self.block_s += dt_s;
        if self.block_s >= STILL_BLOCK_S {
            let mean = self.block_sum / self.block_s;
            if let Some(p) = self.pending {
                self.learn(p);
            }
            self.pending = Some(mean);
            self.block_sum = DVec3::ZERO;
            self.block_s = 0.0;
        }
    }

    fn learn(&mut self, block_mean: DVec3) {
        self.learnt_blocks = self.learnt_blocks.saturating_add(1);
        let average = 1.0 / self.learnt_blocks as f64;
        let forget = 1.0 - libm::exp(-STILL_BLOCK_S / BIAS_TIME_CONSTANT_S);
        let k = average.max(forget);
        self.nudge((block_mean - self.bias_rad_s) * k);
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
    fn a_tilt_that_starts_after_standing_does_not_pollute_the_bias() {
        let bias = DVec3::new(0.004, 0.0, 0.0);
        let rate = 1f64.to_radians();
        let mut b = BiasEstimator::new();
        for i in 0..1000 {
            let t = i as f64 * 0.01;
            let a = rate * (t - 3.0).max(0.0);
            let up = DVec3::new(0.0, a.sin(), a.cos()) * STANDARD_GRAVITY_M_S2;
            let w = if t >= 3.0 { rate } else { 0.0 };
            b.update(DVec3::new(w, 0.0, 0.0) + bias, up, None, 0.01);
        }
        assert!(
            (b.bias_rad_s() - bias).length() < 1e-9,
            "{}",
            b.bias_rad_s()
        );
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
