//! A request out of its limits: which argument, its value, and what would
//! be right. The rule is written once; each front end names the argument
//! its own way (`--radius 0: ...` on the command line, `radius = 0: ...`
//! in Python).

use tipover::checks::Procedure;

use crate::shown;

/// An argument of a request.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arg {
    /// The circle's radius, m.
    Radius,
    /// The circle study's slopes, degrees.
    Slopes,
    /// The circle study's angular positions, degrees.
    Phis,
    /// Slopes and positions together (the grid's size).
    Grid,
    /// Which index.
    Index,
    /// Speed, m/s.
    Speed,
    /// Acceleration along the path, m/s^2.
    Accel,
    /// Friction coefficient.
    Friction,
    /// Step between headings of a map, degrees.
    HeadingStep,
    /// The headings of a map, degrees.
    Headings,
    /// One heading, degrees.
    Heading,
    /// The vehicle's heading on a tilting platform, degrees.
    Rotation,
    /// Plate heights on a tilting platform, m.
    Plates,
    /// Tilts of a platform test, degrees.
    Tilts,
    /// A path's danger threshold of SI, percent.
    DangerSi,
    /// A path's danger threshold of tilt margin, degrees.
    DangerMargin,
    /// Turning radius on a risk map, m.
    TurnRadius,
    /// Top of the risk-map picture's scale, degrees.
    ScaleDeg,
    /// Cell size of a block of heights, m.
    CellSize,
    /// Monitor: sample rate, Hz.
    RateHz,
    /// Monitor: accelerometer full scale, g.
    AccelRange,
    /// Monitor: gyroscope full scale, deg/s.
    GyroRange,
    /// Monitor: sensor mounting, yaw, degrees.
    MountYaw,
    /// Monitor: sensor mounting, pitch, degrees.
    MountPitch,
    /// Monitor: sensor mounting, roll, degrees.
    MountRoll,
    /// Monitor: Caution threshold, percent.
    CautionSi,
    /// Monitor: Danger threshold, percent.
    MonitorDangerSi,
    /// Monitor: hysteresis, percentage points.
    Hysteresis,
    /// Monitor: dwell, s.
    Dwell,
    /// Monitor: lead of the early Danger, s.
    Lead,
    /// Monitor: any other setting (named by the core's field path).
    MonitorSetting,
    /// Step of angular position in a figure, degrees.
    PhiStep,
    /// Slope of a figure's top view, degrees.
    TopViewSlope,
    /// Slope of the publication's top views, degrees.
    FigureSlope,
    /// Dynamics: the scenario.
    Scenario,
    /// Dynamics: one slope, degrees.
    Slope,
    /// Dynamics: a drop's depth or a bump's height, m.
    Height,
    /// Dynamics: the event's side.
    Side,
    /// Dynamics: the horizon, s.
    Duration,
    /// Dynamics: the integration step, s.
    Dt,
    /// Dynamics: the IMU's position, m.
    ImuAt,
    /// A test-station procedure's inputs taken together (one that does not
    /// hold with the others).
    Check(Procedure),
    /// Axle weighing: wheelbase, m.
    WheelbaseM,
    /// Axle weighing: loaded radius of the rear wheels, m.
    LoadedRadiusM,
    /// Axle weighing: loaded radius of the front wheels, m.
    FrontLoadedRadiusM,
    /// Axle weighing: front axle load on level ground, N.
    LevelFrontN,
    /// Axle weighing: rear axle load on level ground, N.
    LevelRearN,
    /// Axle weighing: the four wheel loads on level ground, N.
    LevelWheelsN,
    /// Axle weighing: the level loads, both axles' or the four wheels'.
    LevelLoads,
    /// Axle weighing: front track, m.
    FrontTrackM,
    /// Axle weighing: rear track, m.
    RearTrackM,
    /// Axle weighing: how high the front wheels are lifted, m.
    RaisedFrontM,
    /// Axle weighing: rear axle load with the front raised, N.
    RaisedRearN,
    /// Axle weighing: the scale's resolution, N.
    ScaleResolutionN,
    /// Axle weighing: standard deviation of the lift, m.
    LiftSdM,
    /// Ballast: a rear implement's mass, kg.
    RearMassKg,
    /// Ballast: its distance behind the rear axle, m.
    RearDistanceM,
    /// Ballast: a front implement's mass, kg.
    FrontMassKg,
    /// Ballast: its distance ahead of the front axle, m.
    FrontDistanceM,
    /// Ballast: where front ballast would hang, m.
    FrontBallastDistanceM,
    /// Ballast: where rear ballast would hang, m.
    RearBallastDistanceM,
    /// Lateral stability: the threshold, degrees.
    ThresholdDeg,
    /// Lateral stability: the tyre stiffnesses tried, N/m.
    TyreStiffness,
    /// Rolling: the restitution of the impacts.
    Restitution,
    /// Rolling: the slope's yield plus the structure's deflection, m.
    AllowanceM,
}

impl Arg {
    /// The command line's flag.
    pub fn flag(self) -> &'static str {
        match self {
            Arg::Radius => "--radius",
            Arg::Slopes => "--slope",
            Arg::Phis => "--phi",
            Arg::Grid => "--slope and --phi",
            Arg::Index => "--index",
            Arg::Speed => "--speed",
            Arg::Accel => "--accel",
            Arg::Friction => "--friction",
            Arg::HeadingStep => "--heading-step",
            Arg::Headings => "--headings",
            Arg::Heading => "--heading",
            Arg::Rotation => "--rotation",
            Arg::Plates => "--plates",
            Arg::Tilts => "--tilt",
            Arg::DangerSi => "--danger-si",
            Arg::DangerMargin => "--danger-margin-deg",
            Arg::TurnRadius => "--turn-radius",
            Arg::ScaleDeg => "--scale-deg",
            Arg::CellSize => "--cell-size",
            Arg::RateHz => "--rate-hz",
            Arg::AccelRange => "--accel-range-g",
            Arg::GyroRange => "--gyro-range-dps",
            Arg::MountYaw => "--mount-yaw-deg",
            Arg::MountPitch => "--mount-pitch-deg",
            Arg::MountRoll => "--mount-roll-deg",
            Arg::CautionSi => "--caution-si",
            Arg::MonitorDangerSi => "--danger-si",
            Arg::Hysteresis => "--hysteresis",
            Arg::Dwell => "--dwell-s",
            Arg::Lead => "--lead-s",
            Arg::MonitorSetting => "monitor setting",
            Arg::PhiStep => "--phi-step",
            Arg::TopViewSlope => "--top-view-slope",
            Arg::FigureSlope => "--figure-slope",
            Arg::Scenario => "--scenario",
            Arg::Slope => "--slope",
            Arg::Height => "--height",
            Arg::Side => "--side",
            Arg::Duration => "--duration",
            Arg::Dt => "--dt",
            Arg::ImuAt => "--imu-at",
            Arg::Check(p) => match p {
                Procedure::AxleWeighing => "check cog",
                Procedure::Ballast => "check ballast",
                Procedure::Lateral => "check lateral",
                Procedure::Rolling => "check rolling",
            },
            Arg::WheelbaseM => "--wheelbase-m",
            Arg::LoadedRadiusM => "--loaded-radius-m",
            Arg::FrontLoadedRadiusM => "--front-loaded-radius-m",
            Arg::LevelFrontN => "--level-front-n",
            Arg::LevelRearN => "--level-rear-n",
            Arg::LevelWheelsN => "--level-wheels-n",
            Arg::LevelLoads => "--level-front-n and --level-rear-n (or --level-wheels-n)",
            Arg::FrontTrackM => "--front-track-m",
            Arg::RearTrackM => "--rear-track-m",
            Arg::RaisedFrontM => "--raised-front-m",
            Arg::RaisedRearN => "--raised-rear-n",
            Arg::ScaleResolutionN => "--scale-resolution-n",
            Arg::LiftSdM => "--lift-sd-m",
            Arg::RearMassKg => "--rear-mass-kg",
            Arg::RearDistanceM => "--rear-distance-m",
            Arg::FrontMassKg => "--front-mass-kg",
            Arg::FrontDistanceM => "--front-distance-m",
            Arg::FrontBallastDistanceM => "--front-ballast-distance-m",
            Arg::RearBallastDistanceM => "--rear-ballast-distance-m",
            Arg::ThresholdDeg => "--threshold-deg",
            Arg::TyreStiffness => "--tyre-stiffness",
            Arg::Restitution => "--restitution",
            Arg::AllowanceM => "--allowance-m",
        }
    }

    /// The Python package's keyword argument.
    pub fn keyword(self) -> &'static str {
        match self {
            Arg::Radius => "radius",
            Arg::Slopes => "slopes",
            Arg::Phis => "phis",
            Arg::Grid => "slopes and phis",
            Arg::Index => "index",
            Arg::Speed => "speed",
            Arg::Accel => "accel",
            Arg::Friction => "friction",
            Arg::HeadingStep => "heading_step",
            Arg::Headings => "headings",
            Arg::Heading => "heading",
            Arg::Rotation => "rotation",
            Arg::Plates => "plates",
            Arg::Tilts => "tilts",
            Arg::DangerSi => "danger_si",
            Arg::DangerMargin => "danger_margin_deg",
            Arg::TurnRadius => "turn_radius",
            Arg::ScaleDeg => "scale_deg",
            Arg::CellSize => "cell_size",
            Arg::RateHz => "rate_hz",
            Arg::AccelRange => "accel_range_g",
            Arg::GyroRange => "gyro_range_dps",
            Arg::MountYaw => "mount_yaw_deg",
            Arg::MountPitch => "mount_pitch_deg",
            Arg::MountRoll => "mount_roll_deg",
            Arg::CautionSi => "caution_si",
            Arg::MonitorDangerSi => "danger_si",
            Arg::Hysteresis => "hysteresis",
            Arg::Dwell => "dwell_s",
            Arg::Lead => "lead_s",
            Arg::MonitorSetting => "monitor setting",
            Arg::PhiStep => "phi_step",
            Arg::TopViewSlope => "top_view_slope",
            Arg::FigureSlope => "figure_slope",
            Arg::Scenario => "scenario",
            Arg::Slope => "slope",
            Arg::Height => "height",
            Arg::Side => "side",
            Arg::Duration => "duration",
            Arg::Dt => "dt",
            Arg::ImuAt => "imu_at",
            Arg::Check(p) => match p {
                Procedure::AxleWeighing => "check_cog",
                Procedure::Ballast => "check_ballast",
                Procedure::Lateral => "check_lateral",
                Procedure::Rolling => "check_rolling",
            },
            Arg::WheelbaseM => "wheelbase_m",
            Arg::LoadedRadiusM => "loaded_radius_m",
            Arg::FrontLoadedRadiusM => "front_loaded_radius_m",
            Arg::LevelFrontN => "level_front_n",
            Arg::LevelRearN => "level_rear_n",
            Arg::LevelWheelsN => "level_wheels_n",
            Arg::LevelLoads => "level_front_n and level_rear_n (or level_wheels_n)",
            Arg::FrontTrackM => "front_track_m",
            Arg::RearTrackM => "rear_track_m",
            Arg::RaisedFrontM => "raised_front_m",
            Arg::RaisedRearN => "raised_rear_n",
            Arg::ScaleResolutionN => "scale_resolution_n",
            Arg::LiftSdM => "lift_sd_m",
            Arg::RearMassKg => "rear_mass_kg",
            Arg::RearDistanceM => "rear_distance_m",
            Arg::FrontMassKg => "front_mass_kg",
            Arg::FrontDistanceM => "front_distance_m",
            Arg::FrontBallastDistanceM => "front_ballast_distance_m",
            Arg::RearBallastDistanceM => "rear_ballast_distance_m",
            Arg::ThresholdDeg => "threshold_deg",
            Arg::TyreStiffness => "tyre_stiffness",
            Arg::Restitution => "restitution",
            Arg::AllowanceM => "allowance_m",
        }
    }
}

/// The value that was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A number (shown short).
    Number(f64),
    /// A word, shown quoted.
    Text(String),
    /// Nothing to show (the rule says it: a count, a combination).
    None,
}

/// A request out of its limits.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", self.for_python())]
pub struct RequestError {
    /// Which argument.
    pub arg: Arg,
    /// Which element of a sequence, when one is refused.
    pub at: Option<usize>,
    /// The value refused.
    pub value: Value,
    /// What would be right, for a person.
    pub rule: String,
}

impl RequestError {
    /// An argument whose number is out of its limits.
    pub fn number(arg: Arg, value: f64, rule: impl Into<String>) -> Self {
        Self {
            arg,
            at: None,
            value: Value::Number(value),
            rule: rule.into(),
        }
    }

    /// Element `at` of a sequence out of its limits.
    pub fn element(arg: Arg, at: usize, value: f64, rule: impl Into<String>) -> Self {
        Self {
            arg,
            at: Some(at),
            value: Value::Number(value),
            rule: rule.into(),
        }
    }

    /// An argument refused as a whole (a size, a combination).
    pub fn whole(arg: Arg, rule: impl Into<String>) -> Self {
        Self {
            arg,
            at: None,
            value: Value::None,
            rule: rule.into(),
        }
    }

    /// An argument whose word is not one of those known.
    pub fn text(arg: Arg, value: &str, rule: impl Into<String>) -> Self {
        Self {
            arg,
            at: None,
            value: Value::Text(value.to_string()),
            rule: rule.into(),
        }
    }

    /// As the command line says it: `--radius 0: ...`; an element of a
    /// sweep by its value alone (`--slope 95: ...`).
    pub fn for_cli(&self) -> String {
        let flag = self.arg.flag();
        match &self.value {
            Value::Number(x) => format!("{flag} {}: {}", shown(*x), self.rule),
            Value::Text(t) => format!("{flag} {t}: {}", self.rule),
            Value::None => format!("{flag}: {}", self.rule),
        }
    }

    /// As the Python package says it: `radius = 0: ...`, `slopes[1] = 90: ...`.
    pub fn for_python(&self) -> String {
        let name = match self.at {
            Some(i) => format!("{}[{i}]", self.arg.keyword()),
            None => self.arg.keyword().to_string(),
        };
        match &self.value {
            Value::Number(x) => format!("{name} = {}: {}", shown(*x), self.rule),
            Value::Text(t) => format!("{name} = {t:?}: {}", self.rule),
            Value::None => format!("{name}: {}", self.rule),
        }
    }
}

/// `value` within `[min, max]`, else the error with `rule`.
pub(crate) fn within(
    arg: Arg,
    value: f64,
    min: f64,
    max: f64,
    rule: impl FnOnce() -> String,
) -> Result<f64, RequestError> {
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(RequestError::number(arg, value, rule()))
    }
}

/// The friction coefficient, when given: above 0 and at most
/// [`crate::circle::MAX_FRICTION`].
pub(crate) fn friction(mu: Option<f64>) -> Result<Option<f64>, RequestError> {
    use crate::circle::MAX_FRICTION;
    match mu {
        Some(mu) if !(mu > 0.0 && mu <= MAX_FRICTION) => Err(RequestError::number(
            Arg::Friction,
            mu,
            format!("the friction coefficient must be above 0 and at most {MAX_FRICTION}"),
        )),
        _ => Ok(mu),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_rule_two_spellings() {
        let e = RequestError::element(Arg::Slopes, 1, 90.0, "each slope must be below 90 degrees");
        assert_eq!(
            e.for_cli(),
            "--slope 90: each slope must be below 90 degrees"
        );
        assert_eq!(
            e.for_python(),
            "slopes[1] = 90: each slope must be below 90 degrees"
        );
        let e = RequestError::text(Arg::Index, "nope", "the index is physical or paper");
        assert_eq!(
            e.for_python(),
            "index = \"nope\": the index is physical or paper"
        );
    }
}
