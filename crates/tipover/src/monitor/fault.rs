//! Sensor faults: values that are not numbers, saturated or out-of-range
//! readings, gaps, and timestamps that go backwards; repeated timestamps; and
//! the timeline that recovers from them.

use glam::DVec3;

use super::Sample;

/// Which reading of a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Channel {
    /// The timestamp.
    Time = 0,
    /// The accelerometer.
    Accelerometer = 1,
    /// The gyroscope.
    Gyroscope = 2,
    /// The ground speed.
    Speed = 3,
    /// The articulation angle.
    Articulation = 4,
    /// The steering angle.
    Steering = 5,
}

/// What is wrong with the sensor data.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum Fault {
    /// A reading is NaN or infinite; the sample is ignored.
    #[error("a {0:?} reading is not a finite number")]
    NotFinite(Channel),
    /// A reading is at or beyond the sensor's full scale; the sample is ignored.
    #[error("a {0:?} reading is at the sensor's full scale")]
    Saturated(Channel),
    /// The time since the last good sample is longer than the gap limit; the
    /// filters start again from this sample.
    #[error("{dt_s} s since the last good sample, more than the gap limit")]
    Gap {
        /// Time since the last good sample, s.
        dt_s: f64,
    },
    /// The timestamp is not later than the last good one; the sample is ignored.
    #[error("the timestamp went back by {back_s} s")]
    TimeBackwards {
        /// How far back, s (0 for a repeated timestamp).
        back_s: f64,
    },
    /// The articulation angle is beyond the vehicle's limit.
    #[error("articulation {angle_rad} rad is beyond the vehicle's limit")]
    ArticulationOutOfRange {
        /// The angle read, rad.
        angle_rad: f64,
    },
    /// A finite reading beyond any physical value (a ground speed above
    /// [`MAX_SPEED_M_S`], a steering angle beyond the vehicle's limit); the
    /// sample is ignored.
    #[error("a {0:?} reading is beyond any physical value")]
    OutOfRange(Channel),
    /// Neither the attitude nor the specific force gives a vertical that
    /// presses the vehicle onto the ground (free fall, or an accelerometer
    /// that reads nothing): no index.
    #[error("no vertical: neither the attitude nor the specific force presses the vehicle onto the ground")]
    NoVertical,
}

impl Fault {
    /// Lower-case name, for files and tables.
    pub fn name(&self) -> &'static str {
        match self {
            Fault::NotFinite(c) => match c {
                Channel::Time => "not_finite_time",
                Channel::Accelerometer => "not_finite_accelerometer",
                Channel::Gyroscope => "not_finite_gyroscope",
                Channel::Speed => "not_finite_speed",
                Channel::Articulation => "not_finite_articulation",
                Channel::Steering => "not_finite_steering",
            },
            Fault::Saturated(c) => match c {
                Channel::Accelerometer => "saturated_accelerometer",
                Channel::Gyroscope => "saturated_gyroscope",
                _ => "saturated",
            },
            Fault::Gap { .. } => "gap",
            Fault::TimeBackwards { .. } => "time_backwards",
            Fault::ArticulationOutOfRange { .. } => "articulation_out_of_range",
            Fault::OutOfRange(c) => match c {
                Channel::Speed => "speed_out_of_range",
                Channel::Steering => "steering_out_of_range",
                _ => "out_of_range",
            },
            Fault::NoVertical => "no_vertical",
        }
    }

    /// A small integer for the C interface: 1 + the variant's position, the
    /// channel in the tens (NotFinite of the gyroscope is 21).
    pub fn code(&self) -> u32 {
        match self {
            Fault::NotFinite(c) => 1 + 10 * *c as u32,
            Fault::Saturated(c) => 2 + 10 * *c as u32,
            Fault::Gap { .. } => 3,
            Fault::TimeBackwards { .. } => 4,
            Fault::ArticulationOutOfRange { .. } => 5,
            Fault::OutOfRange(c) => 6 + 10 * *c as u32,
            Fault::NoVertical => 7,
        }
    }
}

/// Full scales of the sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorRange {
    /// Accelerometer full scale per axis, m/s^2 (> 0).
    pub accel_full_scale_m_s2: f64,
    /// Gyroscope full scale per axis, rad/s (> 0).
    pub gyro_full_scale_rad_s: f64,
}

/// A reading within this fraction of full scale is taken as saturated: a
/// clipped reading sits at the last code, which is a count or two below the
/// nominal full scale.
pub const SATURATION_FRACTION: f64 = 0.999;

fn saturated(v: DVec3, full_scale: f64) -> bool {
    v.abs().max_element() >= full_scale * SATURATION_FRACTION
}

/// The largest ground speed taken as a reading, m/s (360 km/h): anything
/// faster is a corrupt value, and it would make the turn compensation
/// overflow.
pub const MAX_SPEED_M_S: f64 = 100.0;

/// Non-finite, out-of-range and saturated readings, in the order time,
/// accelerometer, gyroscope, speed, articulation, steering; a saturated
/// gyroscope before a saturated accelerometer (the monitor rides through the
/// latter on the gyroscope alone, so it must be the last reported).
pub(crate) fn check_values(s: &Sample, range: &SensorRange) -> Result<(), Fault> {
    if !s.t_s.is_finite() {
        return Err(Fault::NotFinite(Channel::Time));
    }
    if !s.accel_m_s2.is_finite() {
        return Err(Fault::NotFinite(Channel::Accelerometer));
    }
    if !s.gyro_rad_s.is_finite() {
        return Err(Fault::NotFinite(Channel::Gyroscope));
    }
    if s.speed_m_s.is_some_and(|v| !v.is_finite()) {
        return Err(Fault::NotFinite(Channel::Speed));
    }
    if s.articulation_rad.is_some_and(|v| !v.is_finite()) {
        return Err(Fault::NotFinite(Channel::Articulation));
    }
    if s.steer_rad.is_some_and(|v| !v.is_finite()) {
        return Err(Fault::NotFinite(Channel::Steering));
    }
    if s.speed_m_s.is_some_and(|v| !(v.abs() <= MAX_SPEED_M_S)) {
        return Err(Fault::OutOfRange(Channel::Speed));
    }
    if saturated(s.gyro_rad_s, range.gyro_full_scale_rad_s) {
        return Err(Fault::Saturated(Channel::Gyroscope));
    }
    if saturated(s.accel_m_s2, range.accel_full_scale_m_s2) {
        return Err(Fault::Saturated(Channel::Accelerometer));
    }
    Ok(())
}

/// What the timeline says of a sample's timestamp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Step {
    /// The first sample, or the first of a new timeline: start the filters.
    Start,
    /// The next sample, `dt_s` after the last good one.
    Next { dt_s: f64 },
    /// The same timestamp as the last good one (within the duplicate
    /// tolerance): the sample is counted and skipped.
    Duplicate,
}

/// The last good timestamp, and a candidate new timeline after the clock went
/// back (a sensor that restarted counts from zero again): once
/// `adopt_after` samples in a row advance on it, it is adopted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Timeline {
    last_s: Option<f64>,
    candidate: Option<(f64, u32)>,
    gap_s: f64,
    duplicate_s: f64,
    adopt_after: u32,
}

/// A timestamp within this fraction of a nominal period of the last one is a
/// repeat of it (a logger writing the same stamp twice, or stamps rounded to
/// the millisecond at 1 kHz): a step this short would make the rate of the
/// index meaningless (and, for a subnormal step, infinite).
pub const DUPLICATE_PERIOD_FRACTION: f64 = 0.01;

impl Timeline {
    pub(crate) fn new(period_s: f64, gap_s: f64, adopt_after: u32) -> Self {
        Self {
            last_s: None,
            candidate: None,
            gap_s,
            duplicate_s: period_s * DUPLICATE_PERIOD_FRACTION,
            adopt_after,
        }
    }

    /// Place `t_s` (finite) on the timeline.
    pub(crate) fn advance(&mut self, t_s: f64) -> Result<Step, Fault> {
        let Some(last) = self.last_s else {
            self.last_s = Some(t_s);
            return Ok(Step::Start);
        };
        // `t_s - last` can overflow to infinity for finite stamps of opposite
        // sign near f64::MAX: it is reported capped.
        if (t_s - last).abs() < self.duplicate_s {
            return Ok(Step::Duplicate);
        }
        if t_s > last {
            self.candidate = None;
            self.last_s = Some(t_s);
            let dt_s = (t_s - last).min(f64::MAX);
            return if dt_s > self.gap_s {
                Err(Fault::Gap { dt_s })
            } else {
                Ok(Step::Next { dt_s })
            };
        }
        let run = match self.candidate {
            Some((c, _)) if (t_s - c).abs() < self.duplicate_s => return Ok(Step::Duplicate),
            Some((c, n)) if t_s > c && t_s - c <= self.gap_s => n + 1,
            _ => 1,
        };
        if run >= self.adopt_after {
            self.candidate = None;
            self.last_s = Some(t_s);
            return Ok(Step::Start);
        }
        self.candidate = Some((t_s, run));
        Err(Fault::TimeBackwards {
            back_s: (last - t_s).min(f64::MAX),
        })
    }

    /// Forget everything: the next sample starts.
    pub(crate) fn reset(&mut self) {
        self.last_s = None;
        self.candidate = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_step_back_is_a_fault_and_the_old_timeline_continues() {
        let mut t = Timeline::new(0.01, 0.1, 5);
        assert_eq!(t.advance(1.0), Ok(Step::Start));
        assert_eq!(t.advance(1.01), Ok(Step::Next { dt_s: 1.01 - 1.0 }));
        assert!(matches!(t.advance(0.5), Err(Fault::TimeBackwards { .. })));
        assert!(matches!(t.advance(1.02), Ok(Step::Next { .. })));
    }

    #[test]
    fn a_restarted_clock_is_adopted_after_a_run_of_good_samples() {
        let mut t = Timeline::new(0.01, 0.1, 3);
        t.advance(10.0).unwrap();
        assert!(t.advance(0.0).is_err());
        assert!(t.advance(0.01).is_err());
        assert_eq!(t.advance(0.02), Ok(Step::Start));
        assert!(matches!(t.advance(0.03), Ok(Step::Next { .. })));
    }

    #[test]
    fn a_repeated_timestamp_is_a_duplicate_not_a_fault() {
        let mut t = Timeline::new(0.01, 0.05, 3);
        t.advance(1.0).unwrap();
        assert_eq!(t.advance(1.0), Ok(Step::Duplicate));
        assert_eq!(t.advance(1.0 + 1e-320), Ok(Step::Duplicate));
        assert!(matches!(t.advance(1.01), Ok(Step::Next { .. })));
    }

    #[test]
    fn extreme_timestamps_give_finite_steps() {
        let mut t = Timeline::new(0.01, 0.05, 3);
        t.advance(-f64::MAX).unwrap();
        assert_eq!(t.advance(f64::MAX), Err(Fault::Gap { dt_s: f64::MAX }));
    }

    #[test]
    fn a_gap_is_reported_with_its_length() {
        let mut t = Timeline::new(0.01, 0.05, 3);
        t.advance(0.0).unwrap();
        assert_eq!(t.advance(0.5), Err(Fault::Gap { dt_s: 0.5 }));
        assert!(matches!(t.advance(0.51), Ok(Step::Next { .. })));
    }
}
