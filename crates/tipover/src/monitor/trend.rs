//! Level and rate of change of a noisy scalar: Brown's double exponential
//! smoothing written as a critically damped alpha-beta tracker, which follows a
//! ramp without lag in either the level or the rate.

/// Tracker state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Trend {
    time_constant_s: f64,
    state: Option<(f64, f64)>,
}

impl Trend {
    /// A tracker whose smoothing has time constant `time_constant_s` (> 0,
    /// checked by the caller).
    pub(crate) fn new(time_constant_s: f64) -> Self {
        Self {
            time_constant_s,
            state: None,
        }
    }

    /// Forget the state.
    pub(crate) fn reset(&mut self) {
        self.state = None;
    }

    /// Feed `z` after `dt_s` (both finite, `dt_s` > 0); returns (level, rate
    /// per second). The first value after a reset has rate zero. `z` is
    /// clamped to +-[`TREND_LIMIT`] and a state that is not finite starts
    /// again from `z`, so the state is always finite.
    pub(crate) fn update(&mut self, z: f64, dt_s: f64) -> (f64, f64) {
        let z = if z.is_finite() {
            z.clamp(-TREND_LIMIT, TREND_LIMIT)
        } else {
            0.0
        };
        let (x, v) = match self.state {
            None => (z, 0.0),
            Some((x, v)) => {
                // Brown's smoothing with discount theta per step: alpha =
                // 1 - theta^2, beta = (1 - theta)^2 (critically damped).
                let theta = libm::exp(-dt_s / self.time_constant_s);
                let alpha = 1.0 - theta * theta;
                let beta = (1.0 - theta) * (1.0 - theta);
                let predicted = x + v * dt_s;
                let r = z - predicted;
                (predicted + alpha * r, v + beta * r / dt_s)
            }
        };
        let (x, v) = if x.is_finite() && v.is_finite() {
            (x, v)
        } else {
            (z, 0.0)
        };
        self.state = Some((x, v));
        (x, v)
    }
}

/// The tracked value is held within +-this (an index in percent: below -1000
/// the vehicle has long gone over, and the bound keeps the rate finite for any
/// step down to the duplicate tolerance).
pub(crate) const TREND_LIMIT: f64 = 1000.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extreme_inputs_and_steps_keep_the_state_finite() {
        let mut t = Trend::new(0.2);
        t.update(100.0, 0.01);
        for (z, dt) in [(-1e308, 1e-300), (1e308, 5e-324), (f64::NAN, 0.01)] {
            let (x, v) = t.update(z, dt);
            assert!(x.is_finite() && v.is_finite(), "{x} {v}");
        }
    }

    #[test]
    fn follows_a_ramp_without_lag() {
        let mut t = Trend::new(0.2);
        let mut out = (0.0, 0.0);
        for i in 0..1000 {
            out = t.update(100.0 - 3.0 * (i as f64 * 0.01), 0.01);
        }
        let truth = 100.0 - 3.0 * 9.99;
        assert!((out.0 - truth).abs() < 1e-9, "{out:?}");
        assert!((out.1 + 3.0).abs() < 1e-9, "{out:?}");
    }
}
