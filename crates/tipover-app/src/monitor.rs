//! The real-time monitor's settings as the front ends take them (degrees,
//! g, deg/s) and its output row (MODEL section 13).

use tipover::monitor::{
    IndexReading, MonitorConfig, MonitorError, Output, SensorMounting, SensorRange,
};
use tipover::STANDARD_GRAVITY_M_S2;

use crate::codes;
use crate::error::{Arg, RequestError, Value};

/// Most samples of one log run at once (the Python package's `run`).
pub const MAX_LOG_SAMPLES: usize = 10_000_000;

/// The monitor's settings as given, with the library's defaults for those
/// left out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorSettings {
    /// Nominal sample rate, Hz.
    pub rate_hz: f64,
    /// Accelerometer full scale, g.
    pub accel_range_g: f64,
    /// Gyroscope full scale, deg/s.
    pub gyro_range_dps: f64,
    /// Mounting: yaw, then pitch, then roll from body to sensor axes, degrees.
    pub mount_deg: [f64; 3],
    /// Caution below this SI, percent.
    pub caution_si: Option<f64>,
    /// Danger below this SI, percent.
    pub danger_si: Option<f64>,
    /// Hysteresis, percentage points.
    pub hysteresis: Option<f64>,
    /// Dwell before a level is lowered, s.
    pub dwell_s: Option<f64>,
    /// Lead of the early Danger, s.
    pub lead_s: Option<f64>,
}

impl MonitorSettings {
    /// The defaults of the command line and the Python package: 100 Hz,
    /// 16 g, 2000 deg/s, the sensor aligned with the body, the library's
    /// thresholds.
    pub const DEFAULT: MonitorSettings = MonitorSettings {
        rate_hz: 100.0,
        accel_range_g: 16.0,
        gyro_range_dps: 2000.0,
        mount_deg: [0.0; 3],
        caution_si: None,
        danger_si: None,
        hysteresis: None,
        dwell_s: None,
        lead_s: None,
    };

    /// The library's settings, each checked against its range (the
    /// monitor's own check, [`MonitorConfig::check`]); an error names the
    /// argument as given.
    pub fn config(&self) -> Result<MonitorConfig, RequestError> {
        let [yaw, pitch, roll] = self.mount_deg;
        let mounting = SensorMounting {
            yaw_rad: yaw.to_radians(),
            pitch_rad: pitch.to_radians(),
            roll_rad: roll.to_radians(),
        };
        let range = SensorRange {
            accel_full_scale_m_s2: self.accel_range_g * STANDARD_GRAVITY_M_S2,
            gyro_full_scale_rad_s: self.gyro_range_dps.to_radians(),
        };
        let mut c = MonitorConfig::new(mounting, self.rate_hz, range);
        let w = &mut c.warning;
        w.caution_si_pct = self.caution_si.unwrap_or(w.caution_si_pct);
        w.danger_si_pct = self.danger_si.unwrap_or(w.danger_si_pct);
        w.hysteresis_pct = self.hysteresis.unwrap_or(w.hysteresis_pct);
        w.min_dwell_s = self.dwell_s.unwrap_or(w.min_dwell_s);
        w.lead_s = self.lead_s.unwrap_or(w.lead_s);
        match c.check() {
            Ok(()) => Ok(c),
            Err(MonitorError::Config {
                field, expected, ..
            }) => {
                // The argument as given (degrees, g), with the library's rule.
                let (arg, value) = match field {
                    "sample_rate_hz" => (Arg::RateHz, self.rate_hz),
                    "range.accel_full_scale_m_s2" => (Arg::AccelRange, self.accel_range_g),
                    "range.gyro_full_scale_rad_s" => (Arg::GyroRange, self.gyro_range_dps),
                    "mounting.yaw_rad" => (Arg::MountYaw, yaw),
                    "mounting.pitch_rad" => (Arg::MountPitch, pitch),
                    "mounting.roll_rad" => (Arg::MountRoll, roll),
                    "warning.caution_si_pct" => (
                        Arg::CautionSi,
                        w_value(self.caution_si, c.warning.caution_si_pct),
                    ),
                    "warning.danger_si_pct" => (
                        Arg::MonitorDangerSi,
                        w_value(self.danger_si, c.warning.danger_si_pct),
                    ),
                    "warning.hysteresis_pct" => (
                        Arg::Hysteresis,
                        w_value(self.hysteresis, c.warning.hysteresis_pct),
                    ),
                    "warning.min_dwell_s" => {
                        (Arg::Dwell, w_value(self.dwell_s, c.warning.min_dwell_s))
                    }
                    "warning.lead_s" => (Arg::Lead, w_value(self.lead_s, c.warning.lead_s)),
                    _ => {
                        return Err(RequestError {
                            arg: Arg::MonitorSetting,
                            at: None,
                            value: Value::None,
                            rule: format!("`{field}` {expected}"),
                        })
                    }
                };
                Err(RequestError::number(
                    arg,
                    value,
                    format!("`{field}` {}", rule_in_units(field, expected)),
                ))
            }
            Err(e) => Err(RequestError::whole(Arg::MonitorSetting, e.to_string())),
        }
    }
}

fn w_value(given: Option<f64>, used: f64) -> f64 {
    given.unwrap_or(used)
}

/// The library's rule for a setting, said in the front ends' units where
/// those differ from the library's (the mounting's turn, the full scales).
fn rule_in_units(field: &str, expected: &'static str) -> String {
    match field {
        "mounting.yaw_rad" | "mounting.pitch_rad" | "mounting.roll_rad" => {
            "must be a finite angle of at most 360 degrees either way".into()
        }
        "range.accel_full_scale_m_s2" => "must exceed 1 g, up to 1e4 m/s^2 (1019.7 g)".into(),
        "range.gyro_full_scale_rad_s" => {
            "must be greater than zero, up to 1000 rad/s (57296 deg/s)".into()
        }
        _ => expected.to_string(),
    }
}

/// The numbers of a row, in the order of [`NUMBER_COLUMNS`].
pub const NUMBER_COLUMNS: [&str; 14] = [
    "t_s",
    "roll_deg",
    "pitch_deg",
    "si_static_roll",
    "si_static_pitch",
    "si_dynamic_roll",
    "si_dynamic_pitch",
    "margin_static_roll_deg",
    "margin_static_pitch_deg",
    "margin_dynamic_roll_deg",
    "margin_dynamic_pitch_deg",
    "si",
    "si_rate_per_s",
    "time_to_danger_s",
];

/// The words of a row, after its numbers.
pub const WORD_COLUMNS: [&str; 4] = ["level", "reason", "fault", "degraded"];

/// The monitor's answer for one sample as the front ends show it: angles
/// in degrees, indices in percent, times in seconds; `None` where there is
/// no value yet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorRow {
    /// The numbers, in the order of [`NUMBER_COLUMNS`] (`t_s` always there).
    pub numbers: [Option<f64>; 14],
    /// The level.
    pub level: tipover::monitor::Level,
    /// Why.
    pub reason: &'static str,
    /// The fault, if any.
    pub fault: Option<&'static str>,
    /// What is degraded, if anything.
    pub degraded: Option<&'static str>,
}

impl MonitorRow {
    /// The row of one output.
    pub fn of(o: &Output) -> Self {
        let idx = |i: Option<IndexReading>, f: fn(&IndexReading) -> f64| i.map(|i| f(&i));
        Self {
            numbers: [
                Some(o.t_s),
                o.tilt.map(|t| t.roll_rad.to_degrees()),
                o.tilt.map(|t| t.pitch_rad.to_degrees()),
                idx(o.static_index, |i| i.si_roll_pct),
                idx(o.static_index, |i| i.si_pitch_pct),
                idx(o.dynamic_index, |i| i.si_roll_pct),
                idx(o.dynamic_index, |i| i.si_pitch_pct),
                idx(o.static_index, |i| i.roll_margin_rad.to_degrees()),
                idx(o.static_index, |i| i.pitch_margin_rad.to_degrees()),
                idx(o.dynamic_index, |i| i.roll_margin_rad.to_degrees()),
                idx(o.dynamic_index, |i| i.pitch_margin_rad.to_degrees()),
                o.si_pct,
                o.si_rate_pct_s,
                o.time_to_danger_s,
            ],
            level: o.level,
            reason: o.reason.name(),
            fault: o.fault.map(|f| f.name()),
            degraded: o.degraded.map(|d| d.name()),
        }
    }

    /// The level's name.
    pub fn level_name(&self) -> &'static str {
        self.level.name()
    }

    /// The level's code ([`codes::LEVEL_NAMES`]).
    pub fn level_code(&self) -> i8 {
        codes::level(self.level)
    }
}

/// Faults, by code.
pub const FAULT_NAMES: [&str; 16] = [
    "not_finite_time",
    "not_finite_accelerometer",
    "not_finite_gyroscope",
    "not_finite_speed",
    "not_finite_articulation",
    "not_finite_steering",
    "saturated_accelerometer",
    "saturated_gyroscope",
    "saturated",
    "gap",
    "time_backwards",
    "articulation_out_of_range",
    "speed_out_of_range",
    "steering_out_of_range",
    "out_of_range",
    "no_vertical",
];
/// The causes of a level and the states of the data, the first reasons.
const CAUSE_NAMES: [&str; 8] = [
    "above_thresholds",
    "below_caution",
    "below_danger",
    "predicted_danger",
    "held",
    "overturned",
    "recovering",
    "duplicate",
];
/// Reasons, by code: the causes of a level, the states of the data, then
/// each fault (a faulty sample's reason is its fault), as [`FAULT_NAMES`].
pub const REASON_NAMES: [&str; 24] = join(CAUSE_NAMES, FAULT_NAMES);

/// `a` then `b`, in a constant.
const fn join<const A: usize, const B: usize, const C: usize>(
    a: [&'static str; A],
    b: [&'static str; B],
) -> [&'static str; C] {
    assert!(A + B == C);
    let mut out = [""; C];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    let mut j = 0;
    while j < B {
        out[A + j] = b[j];
        j += 1;
    }
    out
}
/// What is degraded, by code.
pub const DEGRADED_NAMES: [&str; 2] = ["accelerometer_saturated", "turn_without_speed"];

/// The code of a fault ([`FAULT_NAMES`]), -1 for none.
pub fn fault_code(f: Option<tipover::monitor::Fault>) -> i8 {
    f.and_then(|f| FAULT_NAMES.iter().position(|n| *n == f.name()))
        .map_or(-1, |i| i as i8)
}

/// The code of a reason ([`REASON_NAMES`]).
pub fn reason_code(r: &tipover::monitor::Reason) -> i8 {
    use tipover::monitor::{Cause, Reason};
    match r {
        Reason::Index(c) => match c {
            Cause::AboveThresholds => 0,
            Cause::BelowCaution => 1,
            Cause::BelowDanger => 2,
            Cause::PredictedDanger => 3,
            Cause::Held => 4,
        },
        Reason::Overturned => 5,
        Reason::Recovering(_) => 6,
        Reason::Duplicate => 7,
        Reason::Fault(f) => 8 + fault_code(Some(*f)),
    }
}

/// The code of what is degraded ([`DEGRADED_NAMES`]), -1 for none.
pub fn degraded_code(d: Option<tipover::monitor::Degraded>) -> i8 {
    use tipover::monitor::Degraded;
    match d {
        None => -1,
        Some(Degraded::AccelerometerSaturated) => 0,
        Some(Degraded::TurnWithoutSpeed) => 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_name_the_argument_as_given() {
        let lead = MonitorSettings {
            lead_s: Some(1e308),
            ..MonitorSettings::DEFAULT
        };
        let e = lead.config().unwrap_err();
        assert_eq!(e.arg, Arg::Lead);
        assert!(
            e.for_cli()
                .starts_with("--lead-s 1e308: `warning.lead_s` must be from 0 to 10 s"),
            "{}",
            e.for_cli()
        );
        let yaw = MonitorSettings {
            mount_deg: [1e308, 0.0, 0.0],
            ..MonitorSettings::DEFAULT
        };
        let e = yaw.config().unwrap_err();
        assert!(
            e.for_python().starts_with("mount_yaw_deg = 1e308:"),
            "{}",
            e.for_python()
        );
        assert!(MonitorSettings::DEFAULT.config().is_ok());
    }

    #[test]
    fn every_fault_reason_and_degradation_has_a_code() {
        use tipover::monitor::{Cause, Channel, Degraded, Fault, Reason};
        let channels = [
            Channel::Time,
            Channel::Accelerometer,
            Channel::Gyroscope,
            Channel::Speed,
            Channel::Articulation,
            Channel::Steering,
        ];
        let mut faults = vec![
            Fault::Gap { dt_s: 1.0 },
            Fault::TimeBackwards { back_s: 1.0 },
            Fault::ArticulationOutOfRange { angle_rad: 1.0 },
            Fault::NoVertical,
        ];
        for c in channels {
            faults.extend([
                Fault::NotFinite(c),
                Fault::Saturated(c),
                Fault::OutOfRange(c),
            ]);
        }
        for f in faults {
            assert_eq!(FAULT_NAMES[fault_code(Some(f)) as usize], f.name());
            for r in [Reason::Fault(f), Reason::Recovering(f)] {
                assert_eq!(REASON_NAMES[reason_code(&r) as usize], r.name());
            }
        }
        for c in [
            Cause::AboveThresholds,
            Cause::BelowCaution,
            Cause::BelowDanger,
            Cause::PredictedDanger,
            Cause::Held,
        ] {
            let r = Reason::Index(c);
            assert_eq!(REASON_NAMES[reason_code(&r) as usize], r.name());
        }
        for r in [Reason::Overturned, Reason::Duplicate] {
            assert_eq!(REASON_NAMES[reason_code(&r) as usize], r.name());
        }
        for d in [Degraded::AccelerometerSaturated, Degraded::TurnWithoutSpeed] {
            assert_eq!(DEGRADED_NAMES[degraded_code(Some(d)) as usize], d.name());
        }
    }
}
