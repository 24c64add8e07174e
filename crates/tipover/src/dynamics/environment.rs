//! What the vehicle is driven by (MODEL section 11): the slope, applied by
//! turning gravity in the ground frame, g = -g0 (0, sin a, cos a), which is
//! exactly a plane of slope a under vertical gravity; the ground under the
//! tyres; each axle's tangential condition.

use glam::DVec3;

use super::model::AxleConditions;
use crate::STANDARD_GRAVITY_M_S2;

/// Time over which a scenario's slope is ramped in, s.
pub const SLOPE_RAMP_S: f64 = 2.0;
/// Time the slope is then held before the scenario's clock starts, s.
pub const SLOPE_HOLD_S: f64 = 1.5;

/// The slope as a function of time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SlopeProfile {
    /// A constant slope, rad.
    Constant {
        /// Slope, rad (positive: the ground rises to +Y).
        slope_rad: f64,
    },
    /// Ramped in from level as a (1 - cos(pi t / T)) / 2 over T, then held.
    RampIn {
        /// Final slope, rad.
        slope_rad: f64,
        /// Ramp time T, s (> 0).
        ramp_s: f64,
    },
    /// Rising from level at a constant rate up to a final slope, then held.
    Linear {
        /// Rate, rad/s.
        rate_rad_s: f64,
        /// Final slope, rad.
        max_rad: f64,
    },
}

impl SlopeProfile {
    /// The slope at `t_s`, rad.
    #[inline]
    pub fn slope_rad(&self, t_s: f64) -> f64 {
        match *self {
            SlopeProfile::Constant { slope_rad } => slope_rad,
            SlopeProfile::RampIn { slope_rad, ramp_s } => {
                if t_s >= ramp_s {
                    slope_rad
                } else if t_s <= 0.0 {
                    0.0
                } else {
                    slope_rad * 0.5 * (1.0 - libm::cos(core::f64::consts::PI * t_s / ramp_s))
                }
            }
            SlopeProfile::Linear {
                rate_rad_s,
                max_rad,
            } => {
                let a = rate_rad_s * t_s.max(0.0);
                if rate_rad_s >= 0.0 {
                    a.min(max_rad)
                } else {
                    a.max(max_rad)
                }
            }
        }
    }

    /// Gravity in the ground frame at `t_s`, m/s^2.
    #[inline]
    pub fn gravity_m_s2(&self, t_s: f64) -> DVec3 {
        let (s, c) = libm::sincos(self.slope_rad(t_s));
        DVec3::new(0.0, -STANDARD_GRAVITY_M_S2 * s, -STANDARD_GRAVITY_M_S2 * c)
    }
}

/// The ground, the slope and the axles' conditions of a run.
#[derive(Clone, Copy, Debug)]
pub struct Environment<G> {
    /// The ground under the tyres.
    pub ground: G,
    /// The slope in time.
    pub slope: SlopeProfile,
    /// Each axle's tangential condition.
    pub axles: AxleConditions,
}

#[cfg(test)]
// The laws give exact values (zeros, preloads, held slopes): compared exactly.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_is_smooth_and_reaches_the_slope() {
        let p = SlopeProfile::RampIn {
            slope_rad: 0.3,
            ramp_s: SLOPE_RAMP_S,
        };
        assert_eq!(p.slope_rad(0.0), 0.0);
        assert!((p.slope_rad(1.0) - 0.15).abs() < 1e-15);
        assert_eq!(p.slope_rad(2.5), 0.3);
        let g = p.gravity_m_s2(3.0);
        assert!((g.length() - STANDARD_GRAVITY_M_S2).abs() < 1e-12);
        // Gravity pulls down the slope (toward -Y) and into the ground.
        assert!(g.y < 0.0 && g.z < 0.0);
        assert!(((-g.y / -g.z) - 0.3f64.tan()).abs() < 1e-12);
    }
}
