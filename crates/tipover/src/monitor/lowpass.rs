//! First-order low-pass filter of a vector, exact for any sample interval.

use glam::DVec3;

/// Components smaller than this are taken as zero (far below any sensor's
/// resolution; far above the subnormal range).
pub(crate) const FLUSH_BELOW: f64 = 1e-200;

/// y' = (x - y) / tau, discretised exactly for a value held over the interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LowPass {
    time_constant_s: f64,
    value: Option<DVec3>,
}

impl LowPass {
    /// A filter with time constant `time_constant_s` (> 0, checked by the caller).
    pub(crate) fn new(time_constant_s: f64) -> Self {
        Self {
            time_constant_s,
            value: None,
        }
    }

    /// Forget the state: the next input is taken as it is.
    pub(crate) fn reset(&mut self) {
        self.value = None;
    }

    /// Feed `x` after `dt_s` and return the filtered value.
    pub(crate) fn update(&mut self, x: DVec3, dt_s: f64) -> DVec3 {
        let y = match self.value {
            None => x,
            Some(y) => {
                let k = 1.0 - libm::exp(-dt_s / self.time_constant_s);
                y + (x - y) * k
            }
        };
        // Components decaying toward zero would become subnormal after some
        // 70 s (exp(-710)): flushed to zero, so that nothing downstream divides
        // by a subnormal.
        let y = DVec3::select(y.abs().cmplt(DVec3::splat(FLUSH_BELOW)), DVec3::ZERO, y);
        self.value = Some(y);
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_reaches_63_percent_after_one_time_constant() {
        let mut f = LowPass::new(0.1);
        f.update(DVec3::ZERO, 0.01);
        let mut y = DVec3::ZERO;
        for _ in 0..10 {
            y = f.update(DVec3::X, 0.01);
        }
        assert!((y.x - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
    }
}
