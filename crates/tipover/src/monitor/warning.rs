//! Warning levels from the stability index: thresholds, hysteresis, minimum
//! dwell, and an early Danger from the predicted time to reach it.
//!
//! Escalation is immediate (a warning must not wait); a level is left only
//! when the index has come back past its threshold by the hysteresis, the
//! prediction no longer calls for Danger, and the level has been held for the
//! minimum dwell. Together these keep noise near a threshold from making the
//! level flicker: at worst one noisy crossing raises one warning, held for the
//! dwell.

/// Warning level, in increasing order of concern. A sensor fault is not a
/// level: it is reported beside it (`Output::fault`), and while it lasts the
/// level holds, or rises, but never falls.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Level {
    /// The index is above the Caution threshold.
    Safe = 0,
    /// The index is below the Caution threshold.
    Caution = 1,
    /// The index is below the Danger threshold, or predicted to reach it
    /// within the lead time.
    Danger = 2,
}

/// The level shown before any valid data has been seen: nothing is known
/// yet, and that is not Safe.
pub const UNKNOWN_LEVEL: Level = Level::Caution;

impl Level {
    /// Lower-case name, for files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Level::Safe => "safe",
            Level::Caution => "caution",
            Level::Danger => "danger",
        }
    }

    /// The level of a small integer (0 Safe, 1 Caution, 2 Danger), if valid.
    pub fn from_code(code: i64) -> Option<Self> {
        match code {
            0 => Some(Level::Safe),
            1 => Some(Level::Caution),
            2 => Some(Level::Danger),
            _ => None,
        }
    }
}

/// Thresholds and timing of the warnings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WarningConfig {
    /// Caution below this stability index, percent.
    pub caution_si_pct: f64,
    /// Danger below this stability index, percent (below `caution_si_pct`).
    pub danger_si_pct: f64,
    /// A level is left only when the index is this far above its threshold,
    /// percentage points (>= 0).
    pub hysteresis_pct: f64,
    /// A level is held at least this long before it is lowered, s (>= 0).
    pub min_dwell_s: f64,
    /// Danger is raised early when the predicted time to reach the Danger
    /// threshold is below this, s (>= 0). The default is 0.5 s.
    pub lead_s: f64,
}

/// A prediction is cleared only when the predicted time exceeds the lead by
/// this factor, so that a rate estimate hovering near the lead does not flicker.
pub const LEAD_RELEASE_FACTOR: f64 = 2.0;

/// Why the level is what it is, when the data are good.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cause {
    /// The index is above the Caution threshold.
    AboveThresholds,
    /// The index is below the Caution threshold.
    BelowCaution,
    /// The index is below the Danger threshold.
    BelowDanger,
    /// The index is predicted to reach the Danger threshold within the lead.
    PredictedDanger,
    /// The level is held by hysteresis or the minimum dwell.
    Held,
}

/// Level state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Warning {
    config: WarningConfig,
    current: Option<(Level, f64)>,
}

impl Warning {
    pub(crate) fn new(config: WarningConfig) -> Self {
        Self {
            config,
            current: None,
        }
    }

    /// Forget the level (the monitor's reset).
    pub(crate) fn reset(&mut self) {
        self.current = None;
    }

    /// The level in force, [`UNKNOWN_LEVEL`] before any valid data.
    pub(crate) fn level(&self) -> Level {
        self.current.map_or(UNKNOWN_LEVEL, |(l, _)| l)
    }

    /// The clock has started again (a restarted sensor, or a gap): the dwell
    /// of the level in force counts from `t_s`, on the new clock.
    pub(crate) fn rebase(&mut self, t_s: f64) {
        if let Some((l, _)) = self.current {
            self.current = Some((l, t_s));
        }
    }

    fn raw(&self, si_pct: f64, time_to_danger_s: Option<f64>) -> (Level, Cause) {
        let c = &self.config;
        let predicted = time_to_danger_s.is_some_and(|t| t < c.lead_s);
        if si_pct < c.danger_si_pct {
            (Level::Danger, Cause::BelowDanger)
        } else if predicted {
            (Level::Danger, Cause::PredictedDanger)
        } else if si_pct < c.caution_si_pct {
            (Level::Caution, Cause::BelowCaution)
        } else {
            (Level::Safe, Cause::AboveThresholds)
        }
    }

    /// For data that may raise the level but not lower it (recovering after a
    /// fault, or the gyroscope alone): the level in force, or the level of
    /// the index if that is higher (which then is in force).
    pub(crate) fn raise(
        &mut self,
        t_s: f64,
        si_pct: f64,
        time_to_danger_s: Option<f64>,
    ) -> (Level, Cause) {
        let (raw, cause) = self.raw(si_pct, time_to_danger_s);
        let level = self.level();
        if raw > level {
            self.current = Some((raw, t_s));
            (raw, cause)
        } else {
            if self.current.is_none() {
                self.current = Some((level, t_s));
            }
            (level, Cause::Held)
        }
    }

    /// The level at `t_s` for index `si_pct` and predicted time to Danger
    /// `time_to_danger_s` (None: not approaching).
    pub(crate) fn update(
        &mut self,
        t_s: f64,
        si_pct: f64,
        time_to_danger_s: Option<f64>,
    ) -> (Level, Cause) {
        let c = &self.config;
        let (raw, raw_cause) = self.raw(si_pct, time_to_danger_s);
        let Some((level, since_s)) = self.current else {
            self.current = Some((raw, t_s));
            return (raw, raw_cause);
        };
        if raw >= level {
            if raw > level {
                self.current = Some((raw, t_s));
            }
            return (raw, raw_cause);
        }
        // The level the index allows once it is clear of the thresholds by the hysteresis.
        let prediction_clear = time_to_danger_s.is_none_or(|t| t > c.lead_s * LEAD_RELEASE_FACTOR);
        let released = if si_pct < c.danger_si_pct + c.hysteresis_pct || !prediction_clear {
            Level::Danger
        } else if si_pct < c.caution_si_pct + c.hysteresis_pct {
            Level::Caution
        } else {
            Level::Safe
        };
        let lower = released.max(raw);
        if lower < level && t_s - since_s >= c.min_dwell_s {
            self.current = Some((lower, t_s));
            let cause = if lower == raw { raw_cause } else { Cause::Held };
            (lower, cause)
        } else {
            (level, Cause::Held)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CONFIG: WarningConfig = WarningConfig {
        caution_si_pct: 50.0,
        danger_si_pct: 25.0,
        hysteresis_pct: 5.0,
        min_dwell_s: 0.5,
        lead_s: 0.5,
    };

    #[test]
    fn escalates_at_once_and_lowers_only_past_hysteresis_after_the_dwell() {
        let mut w = Warning::new(CONFIG);
        assert_eq!(
            w.update(0.0, 80.0, None),
            (Level::Safe, Cause::AboveThresholds)
        );
        assert_eq!(
            w.update(0.1, 49.0, None),
            (Level::Caution, Cause::BelowCaution)
        );
        // Back above the threshold but within the hysteresis: held.
        assert_eq!(w.update(1.0, 52.0, None), (Level::Caution, Cause::Held));
        // Clear of the hysteresis but inside the dwell.
        let mut w2 = Warning::new(CONFIG);
        w2.update(0.0, 49.0, None);
        assert_eq!(w2.update(0.2, 60.0, None), (Level::Caution, Cause::Held));
        assert_eq!(
            w2.update(0.6, 60.0, None),
            (Level::Safe, Cause::AboveThresholds)
        );
        assert_eq!(
            w.update(1.1, 24.0, None),
            (Level::Danger, Cause::BelowDanger)
        );
    }

    #[test]
    fn raise_only_data_raises_but_never_lowers() {
        let mut w = Warning::new(CONFIG);
        assert_eq!(w.level(), UNKNOWN_LEVEL);
        w.update(0.0, 20.0, None);
        assert_eq!(w.raise(5.0, 90.0, None), (Level::Danger, Cause::Held));
        let mut w = Warning::new(CONFIG);
        w.update(0.0, 90.0, None);
        assert_eq!(
            w.raise(0.1, 20.0, None),
            (Level::Danger, Cause::BelowDanger)
        );
    }

    #[test]
    fn a_clock_restarted_at_zero_keeps_the_dwell_on_the_new_clock() {
        let mut w = Warning::new(CONFIG);
        w.update(100.0, 20.0, None);
        w.rebase(0.0);
        assert_eq!(w.update(0.1, 90.0, None), (Level::Danger, Cause::Held));
        assert_eq!(
            w.update(0.6, 90.0, None),
            (Level::Safe, Cause::AboveThresholds)
        );
    }

    #[test]
    fn a_short_predicted_time_raises_danger_early() {
        let mut w = Warning::new(CONFIG);
        assert_eq!(
            w.update(0.0, 60.0, Some(2.0)),
            (Level::Safe, Cause::AboveThresholds)
        );
        assert_eq!(
            w.update(0.1, 45.0, Some(0.4)),
            (Level::Danger, Cause::PredictedDanger)
        );
        // The prediction must clear by the release factor.
        assert_eq!(w.update(1.0, 45.0, Some(0.8)), (Level::Danger, Cause::Held));
        assert_eq!(
            w.update(1.1, 45.0, Some(1.2)),
            (Level::Caution, Cause::BelowCaution)
        );
    }
}
