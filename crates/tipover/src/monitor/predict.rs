//! The attitude carried ahead by the measured rotation: where the estimated
//! vertical will be in the lead time if the body keeps turning as the
//! gyroscope says now (MODEL section 13).
//!
//! The index's own trend ([`super::trend`]) is smoothed over 0.2 s and so
//! lags a roll that starts suddenly (a wheel dropping off a plate, a bump
//! at speed): measured on the dynamic model's drops and bumps at 1.2 and
//! 1.5 times their critical heights, its Danger came 0.65 to 2.0 s before
//! the overturn. The gyroscope shows such a roll at once; the index
//! evaluated at the vertical turned by the rate over the lead time gives a
//! time to Danger that does not wait for the trend.
//!
//! The turn of the vertical over `tau` at a constant body rate w is exact
//! (Rodrigues): up(tau) = R(-w tau) up, the vertical seen from the body
//! turning the other way. No state: one rotation and one evaluation of the
//! support a sample, only while the body turns by more than
//! [`MIN_PREDICTED_TURN_RAD`] over the lead.

use glam::DVec3;

/// Below this turn of the vertical over the lead time, rad (1 degree: 2
/// deg/s at the default lead of 0.5 s), nothing is predicted: at such
/// rates a gyroscope's residual bias and noise (tenths of a degree a
/// second) are a large part of the rate, while the trend follows a slow
/// tilt without lag (on the slow tilt of the monitor's tests the
/// gyroscope's prediction at 1 deg/s was 22 % short); and a still vehicle
/// costs no second evaluation.
pub const MIN_PREDICTED_TURN_RAD: f64 = core::f64::consts::PI / 180.0;

/// The body's vertical `up` (unit, body axes) after `tau_s` of turning at
/// the body rate `rate_rad_s`; `None` when the vertical's own turn (the
/// rate across it: a yaw about the vertical does not tilt the body) is
/// below [`MIN_PREDICTED_TURN_RAD`].
#[inline]
pub(crate) fn up_after(up: DVec3, rate_rad_s: DVec3, tau_s: f64) -> Option<DVec3> {
    let tilting = rate_rad_s.cross(up).length() * tau_s;
    if !(tilting >= MIN_PREDICTED_TURN_RAD) || !tilting.is_finite() {
        return None;
    }
    let turn = rate_rad_s * (-tau_s);
    let angle = turn.length();
    let k = turn / angle;
    let (s, c) = libm::sincos(angle);
    // Rodrigues: v c + (k x v) s + k (k . v)(1 - c).
    let v = up * c + k.cross(up) * s + k * (k.dot(up) * (1.0 - c));
    let n = v.length();
    (n > 0.0).then(|| v / n)
}

/// The time to reach the Danger threshold, s, from the index `si_now_pct`
/// and the index `si_ahead_pct` predicted `lead_s` ahead: linear between
/// them; `None` when the prediction does not reach it within the lead.
#[inline]
pub(crate) fn time_to_danger_s(
    si_now_pct: f64,
    si_ahead_pct: f64,
    danger_pct: f64,
    lead_s: f64,
) -> Option<f64> {
    if !(si_ahead_pct <= danger_pct) {
        return None;
    }
    if si_now_pct <= danger_pct {
        return Some(0.0);
    }
    let t = lead_s * (si_now_pct - danger_pct) / (si_now_pct - si_ahead_pct);
    t.is_finite().then_some(t.clamp(0.0, lead_s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_roll_rate_turns_the_vertical_the_other_way() {
        // Rolling right side down (about +x) at 0.5 rad/s for 0.5 s: the
        // vertical seen from the body tilts toward +y by 0.25 rad.
        let up = up_after(DVec3::Z, DVec3::new(0.5, 0.0, 0.0), 0.5).unwrap();
        assert!((up.y - 0.25f64.sin()).abs() < 1e-12, "{up}");
        assert!((up.z - 0.25f64.cos()).abs() < 1e-12);
        assert!(up_after(DVec3::Z, DVec3::new(0.03, 0.0, 0.0), 0.5).is_none());
        assert!(up_after(DVec3::Z, DVec3::new(f64::NAN, 0.0, 0.0), 0.5).is_none());
        // A yaw does not tilt the vertical: nothing to predict.
        assert!(up_after(DVec3::Z, DVec3::new(0.0, 0.0, 2.0), 0.5).is_none());
        let up = up_after(DVec3::Z, DVec3::new(0.5, 0.0, 2.0), 0.5).unwrap();
        assert!((up.length() - 1.0).abs() < 1e-12 && up.y > 0.0);
    }

    #[test]
    fn the_time_to_danger_is_interpolated_within_the_lead() {
        assert_eq!(time_to_danger_s(40.0, 30.0, 25.0, 0.5), None);
        assert!((time_to_danger_s(45.0, 25.0, 25.0, 0.5).unwrap() - 0.5).abs() < 1e-12);
        assert!((time_to_danger_s(45.0, 5.0, 25.0, 0.5).unwrap() - 0.25).abs() < 1e-12);
        assert_eq!(time_to_danger_s(20.0, 5.0, 25.0, 0.5), Some(0.0));
    }
}
