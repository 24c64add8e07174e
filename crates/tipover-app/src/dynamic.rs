//! The dynamic model in the time domain (MODEL section 11), as the command
//! line and Python take it: a run's request in the front ends' units (its
//! defaults and limits, checked once), a vehicle file's dynamic model, the
//! time series' and the IMU file's rows, the summary's row, and the
//! critical-height table over slopes and speeds (in parallel).

use rayon::prelude::*;
use serde::Serialize;
use tipover::dynamics::{
    critical_height, Critical, CriticalRequest, DynamicModel, RunError, RunOptions, Sample,
    ScenarioKind, ScenarioRequest, Side, SideLift, Summary, RK4_REAL_LIMIT,
};
use tipover::file::{parse_dynamics, DynamicsFile, VehicleFile};
use tipover::DVec3;

use crate::error::{Arg, RequestError};

/// Most cells (slopes times speeds) of one critical-height table: each is
/// a dozen runs of a few seconds of simulated time.
pub const MAX_CRITICAL_CELLS: usize = 400;
/// Most samples a second of a time series.
pub const DEFAULT_RATE_HZ: f64 = 1000.0;
/// A bump's speed when none is given, m/s.
pub const DEFAULT_BUMP_SPEED_M_S: f64 = 4.0;
/// A tilt ramp's final slope when none is given, degrees.
pub const DEFAULT_TILT_RAMP_SLOPE_DEG: f64 = 45.0;

/// The wheels' names in rows.
pub const WHEELS: [&str; 4] = ["rear_left", "rear_right", "front_left", "front_right"];

/// A scenario by its name: `roll`, `drop`, `bump`, `tilt-ramp`.
pub fn scenario(name: &str) -> Result<ScenarioKind, RequestError> {
    Ok(match name {
        "roll" => ScenarioKind::Roll,
        "drop" => ScenarioKind::Drop,
        "bump" => ScenarioKind::Bump,
        "tilt-ramp" => ScenarioKind::TiltRamp,
        other => {
            return Err(RequestError::text(
                Arg::Scenario,
                other,
                "the scenario is roll, drop, bump or tilt-ramp",
            ))
        }
    })
}

/// A side by its name: `left`, `right`.
pub fn side(name: &str) -> Result<Side, RequestError> {
    match name {
        "left" => Ok(Side::Left),
        "right" => Ok(Side::Right),
        other => Err(RequestError::text(
            Arg::Side,
            other,
            "the side is left or right",
        )),
    }
}

/// The library's limit of a scenario as the request's error.
fn refused(e: &tipover::dynamics::RequestError, given: &dyn Fn(Arg) -> f64) -> RequestError {
    use tipover::dynamics::RequestError as E;
    match e {
        E::OutOfRange {
            field, expected, ..
        } => {
            let arg = match *field {
                "slope" => Arg::Slope,
                "speed" => Arg::Speed,
                "height" => Arg::Height,
                "duration" => Arg::Duration,
                "dt" => Arg::Dt,
                "rate-hz" => Arg::RateHz,
                "imu-at" => Arg::ImuAt,
                _ => Arg::Scenario,
            };
            RequestError::number(arg, given(arg), *expected)
        }
        E::TooManySteps { .. } => RequestError::whole(Arg::Duration, e.to_string()),
    }
}

/// A run, checked: the scenario and the outputs' settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicRequest {
    /// The scenario (SI).
    pub scenario: ScenarioRequest,
    /// Where the samples go.
    pub options: RunOptions,
}

impl DynamicRequest {
    /// A run of `kind` in the front ends' units: `slope_deg` (roll 0;
    /// tilt-ramp the final slope, default [`DEFAULT_TILT_RAMP_SLOPE_DEG`];
    /// otherwise default 0), `speed_m_s` (bump only, default
    /// [`DEFAULT_BUMP_SPEED_M_S`]), `height_m` (drop and bump only, needed
    /// there), the event's `side`, `duration_s`, the step `dt_s`,
    /// `rate_hz` samples a second (default [`DEFAULT_RATE_HZ`] or one a
    /// step when fewer; at most one a step) and the IMU at `imu_at_m`
    /// (x, y, z in the main body's frame; default the model's centre of
    /// gravity). The limits are the library's
    /// ([`ScenarioRequest::check`], [`RunOptions::check`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kind: ScenarioKind,
        slope_deg: Option<f64>,
        speed_m_s: Option<f64>,
        height_m: Option<f64>,
        side: Side,
        duration_s: Option<f64>,
        dt_s: f64,
        rate_hz: Option<f64>,
        imu_at_m: Option<&[f64]>,
        model: &DynamicModel,
    ) -> Result<Self, RequestError> {
        let event = matches!(kind, ScenarioKind::Drop | ScenarioKind::Bump);
        let height = match (event, height_m) {
            (true, Some(h)) => h,
            (true, None) => {
                return Err(RequestError::whole(
                    Arg::Height,
                    format!(
                        "is needed for a {}: the drop's depth or the bump's height, m",
                        kind.name()
                    ),
                ))
            }
            (false, Some(h)) => {
                return Err(RequestError::number(
                    Arg::Height,
                    h,
                    "applies to drop and bump only",
                ))
            }
            (false, None) => 0.0,
        };
        let speed = match (kind, speed_m_s) {
            (ScenarioKind::Bump, v) => v.unwrap_or(DEFAULT_BUMP_SPEED_M_S),
            (_, Some(v)) => {
                return Err(RequestError::number(
                    Arg::Speed,
                    v,
                    "applies to bump only (the others start at rest)",
                ))
            }
            (_, None) => 0.0,
        };
        let slope = slope_deg.unwrap_or(if kind == ScenarioKind::TiltRamp {
            DEFAULT_TILT_RAMP_SLOPE_DEG
        } else {
            0.0
        });
        let scenario = ScenarioRequest {
            kind,
            slope_rad: slope.to_radians(),
            speed_m_s: speed,
            height_m: height,
            side,
            duration_s,
            dt_s,
        };
        let rate = rate_hz.unwrap_or((1.0 / dt_s).min(DEFAULT_RATE_HZ));
        let given = |a: Arg| match a {
            Arg::Slope => slope,
            Arg::Speed => speed,
            Arg::Height => height,
            Arg::Duration => duration_s.unwrap_or(f64::NAN),
            Arg::Dt => dt_s,
            Arg::RateHz => rate,
            _ => f64::NAN,
        };
        scenario.check().map_err(|e| refused(&e, &given))?;
        let imu_at_m = match imu_at_m {
            None => model.main_cg_m(),
            Some(&[x, y, z]) => DVec3::new(x, y, z),
            Some(v) => {
                return Err(RequestError::whole(
                    Arg::ImuAt,
                    format!("three coordinates x, y, z are needed, {} given", v.len()),
                ))
            }
        };
        if !(rate > 0.0 && rate * dt_s <= 1.0 + 1e-9) {
            return Err(RequestError::number(
                Arg::RateHz,
                rate,
                format!(
                    "must be greater than 0 and at most one sample a step ({} Hz)",
                    crate::shown(1.0 / dt_s)
                ),
            ));
        }
        let options = RunOptions {
            sample_interval_s: 1.0 / rate,
            imu_at_m,
        };
        options.check().map_err(|e| refused(&e, &given))?;
        Ok(Self { scenario, options })
    }
}

/// A vehicle file's dynamic model with the notes of what was estimated.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    /// The `[dynamics]` table read, estimates filled in.
    pub dynamics: DynamicsFile,
    /// The model.
    pub model: DynamicModel,
}

/// The dynamic model of the vehicle file `text` read as `file`, naming
/// `origin` in errors.
pub fn model(
    origin: &str,
    text: &str,
    file: &VehicleFile,
) -> Result<Loaded, crate::vehicle::LoadError> {
    let fail = |e: String| crate::vehicle::LoadError(format!("{origin}: {e}"));
    let dynamics = parse_dynamics(text, file).map_err(|e| fail(e.to_string()))?;
    let model =
        DynamicModel::new(&file.vehicle, &dynamics.spec).map_err(|e| fail(e.to_string()))?;
    Ok(Loaded { dynamics, model })
}

/// The time series' columns.
pub const SERIES_COLUMNS: [&str; 45] = [
    "t_s",
    "slope_deg",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "world_roll_deg",
    "joint_deg",
    "joint_rate_deg_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "speed_m_s",
    "n_rl_out_n",
    "n_rl_in_n",
    "n_rr_out_n",
    "n_rr_in_n",
    "n_fl_out_n",
    "n_fl_in_n",
    "n_fr_out_n",
    "n_fr_in_n",
    "n_rl_n",
    "n_rr_n",
    "n_fl_n",
    "n_fr_n",
    "lat_rl_n",
    "lat_rr_n",
    "lat_fl_n",
    "lat_fr_n",
    "ltr_rear",
    "ltr_front",
    "ltr",
    "stop_torque_n_m",
    "kinetic_j",
    "potential_j",
    "dissipated_j",
    "ground_work_j",
    "imu_ax",
    "imu_ay",
    "imu_az",
    "imu_gx",
    "imu_gy",
    "imu_gz",
];

/// Decimals of each column as written.
pub const SERIES_DECIMALS: [usize; 45] = [
    5, 4, 5, 5, 5, 5, 5, 4, 6, 6, 6, 6, 6, 6, 5, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 5,
    5, 5, 2, 4, 4, 4, 4, 5, 5, 5, 6, 6, 6,
];

/// One time-series row, in the columns' units (degrees, m, N, J, m/s^2, rad/s).
pub fn series_row(s: &Sample) -> [f64; 45] {
    let d = f64::to_degrees;
    let mut v = [0.0; 45];
    let head = [
        s.t_s,
        d(s.slope_rad),
        d(s.attitude.roll_rad),
        d(s.attitude.pitch_rad),
        d(s.attitude.yaw_rad),
        d(s.world_roll_rad),
        d(s.joint_rad),
        d(s.joint_rate_rad_s),
    ];
    v[..8].copy_from_slice(&head);
    v[8..11].copy_from_slice(&s.position_m.to_array());
    v[11..14].copy_from_slice(&s.velocity_m_s.to_array());
    v[14] = s.speed_m_s;
    v[15..23].copy_from_slice(&s.point_normal_n);
    v[23..27].copy_from_slice(&s.wheel_normal_n);
    v[27..31].copy_from_slice(&s.wheel_lateral_n);
    v[31..35].copy_from_slice(&[s.ltr_rear, s.ltr_front, s.ltr, s.stop_torque_n_m]);
    v[35..39].copy_from_slice(&[s.kinetic_j, s.potential_j, s.dissipated_j, s.ground_work_j]);
    v[39..42].copy_from_slice(&s.imu.specific_force_m_s2.to_array());
    v[42..45].copy_from_slice(&s.imu.rate_rad_s.to_array());
    v
}

/// The IMU file's columns: `tipover monitor`'s input (m/s^2, rad/s, body
/// axes; the speed along the body's x).
pub const IMU_COLUMNS: [&str; 8] = ["t_s", "ax", "ay", "az", "gx", "gy", "gz", "speed_m_s"];
/// Decimals of each IMU column.
pub const IMU_DECIMALS: [usize; 8] = [5, 6, 6, 6, 7, 7, 7, 5];

/// One IMU row.
pub fn imu_row(s: &Sample) -> [f64; 8] {
    let f = s.imu.specific_force_m_s2;
    let g = s.imu.rate_rad_s;
    [s.t_s, f.x, f.y, f.z, g.x, g.y, g.z, s.speed_m_s]
}

/// One side's lift in the summary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LiftRow {
    /// When a tyre of that side first carried nothing, s.
    pub t_first_s: Option<f64>,
    /// The largest clearance of its points, m.
    pub max_clearance_m: f64,
}

impl LiftRow {
    fn of(l: &SideLift) -> Self {
        Self {
            t_first_s: l.t_first_s,
            max_clearance_m: l.max_clearance_m,
        }
    }
}

/// The step's check in the summary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepRow {
    /// The step, s.
    pub dt_s: f64,
    /// The damping rate, 1/s.
    pub damping_rate_1_s: f64,
    /// The oscillation rate, 1/s.
    pub oscillation_rate_1_s: f64,
    /// The share of the longest stable step used.
    pub used: f64,
    /// The longest stable step, s.
    pub max_dt_s: f64,
}

impl StepRow {
    fn of(c: &tipover::dynamics::StepCheck) -> Self {
        Self {
            dt_s: c.dt_s,
            damping_rate_1_s: c.rates.damping_1_s,
            oscillation_rate_1_s: c.rates.oscillation_1_s,
            used: c.used(),
            max_dt_s: c.max_dt_s(),
        }
    }
}

/// A run's summary as the front ends give it (degrees, s, m, N m).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SummaryRow {
    /// The vehicle's name.
    pub vehicle: String,
    /// The scenario.
    pub scenario: &'static str,
    /// Slope, degrees.
    pub slope_deg: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// The drop's depth or the bump's height, m.
    pub height_m: f64,
    /// The event's side.
    pub side: &'static str,
    /// Smallest roll relative to the ground from scenario time 0, degrees.
    pub min_roll_deg: f64,
    /// Largest, degrees.
    pub max_roll_deg: f64,
    /// Largest |roll + slope|, degrees.
    pub max_world_roll_deg: f64,
    /// Whether it overturned.
    pub overturn: bool,
    /// When, s.
    pub t_overturn_s: Option<f64>,
    /// When a tyre first carried nothing, s.
    pub t_first_unload_s: Option<f64>,
    /// Which.
    pub first_unload_wheel: Option<&'static str>,
    /// The slope then, degrees.
    pub first_unload_slope_deg: Option<f64>,
    /// The left side's lift.
    pub lift_left: LiftRow,
    /// The right side's lift.
    pub lift_right: LiftRow,
    /// The joint's range, degrees.
    pub joint_min_deg: f64,
    /// The joint's range, degrees.
    pub joint_max_deg: f64,
    /// Time beyond the stops, s.
    pub time_on_stops_s: f64,
    /// The largest stop torque, N m.
    pub max_stop_torque_n_m: f64,
    /// The roll's damped frequency (`roll`), Hz.
    pub roll_frequency_hz: Option<f64>,
    /// The roll's damping ratio (`roll`).
    pub roll_damping_ratio: Option<f64>,
    /// Scenario time at the end, s.
    pub end_s: f64,
    /// The step's check at the static loads.
    pub step: StepRow,
    /// The step's check at the peak loads.
    pub step_at_peak_loads: StepRow,
    /// The highest axle load over its static one.
    pub peak_load_factor: f64,
    /// Time the loads took the step beyond stability, s.
    pub time_beyond_stability_s: f64,
    /// True when that time is not zero.
    pub step_warning: bool,
    /// The estimates made for fields the file does not give.
    pub notes: Vec<String>,
}

impl SummaryRow {
    /// The summary of `s`, a run of `r` on the vehicle named `vehicle`.
    pub fn new(vehicle: &str, loaded: &Loaded, r: &ScenarioRequest, s: &Summary) -> Self {
        let d = f64::to_degrees;
        Self {
            vehicle: vehicle.to_string(),
            scenario: r.kind.name(),
            slope_deg: d(r.slope_rad),
            speed_m_s: r.speed_m_s,
            height_m: r.height_m,
            side: r.side.name(),
            min_roll_deg: d(s.min_roll_rad),
            max_roll_deg: d(s.max_roll_rad),
            max_world_roll_deg: d(s.max_world_roll_rad),
            overturn: s.overturn,
            t_overturn_s: s.t_overturn_s,
            t_first_unload_s: s.t_first_unload_s,
            first_unload_wheel: s.first_unload_wheel.map(|w| WHEELS[w]),
            first_unload_slope_deg: s.first_unload_slope_rad.map(d),
            lift_left: LiftRow::of(&s.lift_left),
            lift_right: LiftRow::of(&s.lift_right),
            joint_min_deg: d(s.joint_min_rad),
            joint_max_deg: d(s.joint_max_rad),
            time_on_stops_s: s.time_on_stops_s,
            max_stop_torque_n_m: s.max_stop_torque_n_m,
            roll_frequency_hz: s.roll_fit.map(|f| f.frequency_hz),
            roll_damping_ratio: s.roll_fit.map(|f| f.damping_ratio),
            end_s: s.end_s,
            step: StepRow::of(&s.step),
            step_at_peak_loads: StepRow::of(&s.step_at_peak_loads),
            peak_load_factor: s.peak_load_factor,
            time_beyond_stability_s: s.time_beyond_stability_s,
            step_warning: s.step_warning(),
            notes: loaded.dynamics.notes.clone(),
        }
    }
}

/// The warning of a run whose loads took the step beyond stability.
pub fn step_warning(s: &Summary) -> Option<String> {
    s.step_warning().then(|| {
        format!(
            "for {:.4} s of the run an axle carried more than {:.2} times its static load (up to {:.2}), where the friction's stiffest rate ({:.0} 1/s at the peak) takes the step {} s beyond RK4's stability ({:.0} % of the longest stable step, dt x rate at most {RK4_REAL_LIMIT}); compare with a step of {:.1e} s",
            s.time_beyond_stability_s,
            s.stable_load_factor,
            s.peak_load_factor,
            s.step_at_peak_loads.rate_1_s(),
            s.step.dt_s,
            100.0 * s.step_at_peak_loads.used(),
            s.step_at_peak_loads.max_dt_s()
        )
    })
}

/// A critical-height table, checked: its scenario, cells and step.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalTable {
    /// Drop or bump.
    pub kind: ScenarioKind,
    /// The slopes, degrees (the table's rows).
    pub slopes_deg: Vec<f64>,
    /// The speeds, m/s (its columns; 0 for a drop).
    pub speeds_m_s: Vec<f64>,
    /// The event's side.
    pub side: Side,
    /// The step, s.
    pub dt_s: f64,
}

impl CriticalTable {
    /// The critical heights of a drop or bump of `kind` at `slopes_deg`
    /// and (bump only; default [`DEFAULT_BUMP_SPEED_M_S`]) `speeds_m_s`:
    /// at most [`MAX_CRITICAL_CELLS`] cells, each one's request checked.
    pub fn new(
        kind: ScenarioKind,
        slopes_deg: Vec<f64>,
        speeds_m_s: Option<Vec<f64>>,
        side: Side,
        dt_s: f64,
    ) -> Result<Self, RequestError> {
        if !matches!(kind, ScenarioKind::Drop | ScenarioKind::Bump) {
            return Err(RequestError::text(
                Arg::Scenario,
                kind.name(),
                "a critical height is that of a drop or a bump",
            ));
        }
        let speeds = match (kind, speeds_m_s) {
            (ScenarioKind::Bump, s) => s.unwrap_or_else(|| vec![DEFAULT_BUMP_SPEED_M_S]),
            (_, Some(_)) => {
                return Err(RequestError::whole(
                    Arg::Speed,
                    "applies to bump only (a drop starts at rest)",
                ))
            }
            (_, None) => vec![0.0],
        };
        if slopes_deg.is_empty()
            || speeds.is_empty()
            || slopes_deg.len() * speeds.len() > MAX_CRITICAL_CELLS
        {
            return Err(RequestError::whole(
                Arg::Slope,
                format!(
                    "{} slopes x {} speeds: from 1 to {MAX_CRITICAL_CELLS} cells",
                    slopes_deg.len(),
                    speeds.len()
                ),
            ));
        }
        for &a in &slopes_deg {
            for &v in &speeds {
                ScenarioRequest {
                    kind,
                    slope_rad: a.to_radians(),
                    speed_m_s: v,
                    height_m: 0.0,
                    side,
                    duration_s: None,
                    dt_s,
                }
                .check()
                .map_err(|e| {
                    refused(&e, &|arg| match arg {
                        Arg::Slope => a,
                        Arg::Speed => v,
                        Arg::Dt => dt_s,
                        _ => f64::NAN,
                    })
                })?;
            }
        }
        Ok(Self {
            kind,
            slopes_deg,
            speeds_m_s: speeds,
            side,
            dt_s,
        })
    }

    /// The cells, slopes outer and speeds inner.
    pub fn cells(&self) -> Vec<(f64, f64)> {
        self.slopes_deg
            .iter()
            .flat_map(|&a| self.speeds_m_s.iter().map(move |&v| (a, v)))
            .collect()
    }

    /// Every cell's critical height, in parallel (rayon), in the cells'
    /// order; `done` is called as each cell finishes. A cell that fails is a
    /// row with its error, never the table's end.
    pub fn run(&self, model: &DynamicModel, done: &(dyn Fn() + Sync)) -> Vec<CriticalRow> {
        self.cells()
            .par_iter()
            .map(|&(a, v)| {
                let r = critical_height(
                    model,
                    &CriticalRequest {
                        kind: self.kind,
                        slope_rad: a.to_radians(),
                        speed_m_s: v,
                        side: self.side,
                        dt_s: self.dt_s,
                    },
                );
                done();
                CriticalRow::new(a, v, self.side, r)
            })
            .collect()
    }
}

/// One cell of a critical-height table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CriticalRow {
    /// Slope, degrees.
    pub slope_deg: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// The event's side.
    pub side: &'static str,
    /// The bracket's midpoint, m; `None` when nothing up to 3.2 m overturns it.
    pub critical_m: Option<f64>,
    /// The highest height that did not overturn it, m.
    pub lo_m: Option<f64>,
    /// The lowest that did, m.
    pub hi_m: Option<f64>,
    /// Runs made.
    pub runs: u32,
    /// Why the cell has no answer, when it failed.
    pub error: Option<String>,
}

impl CriticalRow {
    fn new(slope_deg: f64, speed_m_s: f64, side: Side, r: Result<Critical, RunError>) -> Self {
        match r {
            Ok(c) => Self {
                slope_deg,
                speed_m_s,
                side: side.name(),
                critical_m: c.critical_m,
                lo_m: Some(c.lo_m),
                hi_m: c.hi_m,
                runs: c.runs,
                error: None,
            },
            Err(e) => Self {
                slope_deg,
                speed_m_s,
                side: side.name(),
                critical_m: None,
                lo_m: None,
                hi_m: None,
                runs: 0,
                error: Some(e.to_string()),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> DynamicModel {
        let text = include_str!("../../../vehicles/examples/conventional-pivot-dynamic.toml");
        let file = tipover::file::parse_vehicle(text).unwrap();
        super::model("example", text, &file).unwrap().model
    }

    #[test]
    fn defaults_and_limits_are_the_requests() {
        let m = model();
        let r = DynamicRequest::new(
            ScenarioKind::Bump,
            None,
            None,
            Some(0.1),
            Side::Left,
            None,
            5e-4,
            None,
            None,
            &m,
        )
        .unwrap();
        assert!((r.scenario.speed_m_s - DEFAULT_BUMP_SPEED_M_S).abs() < 1e-12);
        assert!((r.options.sample_interval_s - 1e-3).abs() < 1e-15);
        let e = DynamicRequest::new(
            ScenarioKind::Drop,
            Some(70.0),
            None,
            Some(0.1),
            Side::Left,
            None,
            5e-4,
            None,
            None,
            &m,
        )
        .unwrap_err();
        assert!(e.for_cli().starts_with("--slope 70:"), "{}", e.for_cli());
        let e = DynamicRequest::new(
            ScenarioKind::Drop,
            None,
            None,
            None,
            Side::Left,
            None,
            5e-4,
            None,
            None,
            &m,
        )
        .unwrap_err();
        assert!(e.for_python().starts_with("height:"), "{}", e.for_python());
        let e = DynamicRequest::new(
            ScenarioKind::Roll,
            None,
            None,
            None,
            Side::Left,
            None,
            5e-4,
            Some(5000.0),
            None,
            &m,
        )
        .unwrap_err();
        assert_eq!(e.arg, Arg::RateHz);
        assert!(CriticalTable::new(ScenarioKind::Roll, vec![0.0], None, Side::Left, 5e-4).is_err());
        let t = CriticalTable::new(
            ScenarioKind::Bump,
            vec![0.0, 5.0],
            Some(vec![2.0, 4.0]),
            Side::Left,
            5e-4,
        )
        .unwrap();
        assert_eq!(t.cells()[1], (0.0, 4.0));
        assert_eq!(scenario("tilt-ramp").unwrap(), ScenarioKind::TiltRamp);
        assert!(side("up").is_err());
    }
}
