//! `tipover dynamic`: the dynamic model in the time domain (MODEL section
//! 11): a scenario's time series and summary, the IMU's reading for
//! `tipover monitor`, and (`tipover dynamic critical`) the critical height
//! of a drop or a bump over slopes and speeds.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Result;
use tipover::dynamics::{Observer, Sample};
use tipover_app::dynamic::{
    imu_row, series_row, step_warning, CriticalRow, DynamicRequest, Loaded, SummaryRow,
    IMU_COLUMNS, IMU_DECIMALS, SERIES_COLUMNS, SERIES_DECIMALS,
};

use crate::args::refused;
use crate::dynamics::{
    critical_rows, critical_table, load, run_error, Scenario, ScenarioArgs, SideArg,
};
use crate::output::{self, num, round, Format};
use crate::progress::Progress;
use crate::range::Sweep;

/// A scenario of the dynamic model (MODEL section 11) on a vehicle file
/// with its `[dynamics]` table (see vehicles/README.md; what it does not
/// give is estimated, each estimate printed as a note on stderr).
///
/// Scenarios: `roll` (level ground, the chassis set rolling at 0.3 rad/s
/// about the line from the rear axle centre to the joint; the summary has
/// the roll's damped frequency and damping ratio), `drop` (at rest on the
/// slope, rear wheels braked, the plate under the --side wheels drops by
/// --height over 0.05 s at t = 0.5 s; left is uphill), `bump` (coasting
/// along the contour at --speed, all wheels rolling, a half-sine bump of
/// --height and 0.6 m under the --side wheels met by the front tyres at
/// t = 0.5 s), `tilt-ramp` (at rest, rear braked, the slope rising from
/// level to --slope over --duration; the first lift and the slope then).
/// A sloped drop or bump first ramps the slope in over 2 s and holds it
/// 1.5 s (negative times in the time series). A run stops at the overturn
/// (|roll + slope| > 75 degrees). Angles in degrees, lengths in metres.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    critical: Option<Sub>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, clap::Subcommand)]
enum Sub {
    Critical(CriticalArgs),
}

/// Summary formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SummaryFormat {
    /// Lines for reading.
    Text,
    /// One JSON document.
    Json,
    /// A header row and one row.
    Csv,
}

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Vehicle file (TOML, at most 1 MiB; see vehicles/README.md).
    #[arg(long, required = true)]
    pub vehicle: Option<PathBuf>,
    /// The scenario.
    #[arg(long, value_enum, required = true)]
    pub scenario: Option<Scenario>,
    #[command(flatten)]
    pub motion: ScenarioArgs,
    /// Samples a second of the time series and of the IMU, at most 100000
    /// and at most one a step; default 1000, or one a step when fewer.
    #[arg(long)]
    pub rate_hz: Option<f64>,
    /// Write the time series (CSV) to this file.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// The summary's format (on stdout).
    #[arg(long, value_enum, default_value_t = SummaryFormat::Text)]
    pub summary: SummaryFormat,
    /// Write the IMU's readings to this file, in `tipover monitor`'s input
    /// format (t_s,ax,ay,az,gx,gy,gz,speed_m_s: m/s^2 and rad/s, body axes).
    #[arg(long)]
    pub imu_out: Option<PathBuf>,
    /// Where the IMU is, metres in the (rear) body's frame: x,y,z from the
    /// rear axle centre on the ground; default the body's centre of gravity.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub imu_at: Option<Vec<f64>>,
}

/// The critical height of a drop or a bump (MODEL section 11): doubling
/// from 0.05 m until the vehicle overturns, then bisecting to a bracket of
/// 2 mm; prints critical_m (the bracket's midpoint), lo_m (the highest that
/// did not overturn it) and hi_m (the lowest that did) for each slope and
/// speed, the cells run in parallel. No overturn up to 3.2 m leaves
/// critical_m and hi_m empty.
#[derive(Debug, clap::Args)]
pub struct CriticalArgs {
    /// Vehicle file (TOML, at most 1 MiB; see vehicles/README.md).
    #[arg(long)]
    pub vehicle: PathBuf,
    /// `drop` or `bump`.
    #[arg(long, value_enum)]
    pub scenario: Scenario,
    /// Slopes, degrees: START:END:STEP or one value, each from -60 to 60.
    #[arg(long, allow_negative_numbers = true)]
    pub slope: Sweep,
    /// Speeds, m/s (bump): START:END:STEP or one value, each from 0.1 to 20.
    #[arg(long)]
    pub speed: Option<Sweep>,
    /// The side of the drop or bump.
    #[arg(long, value_enum, default_value_t = SideArg::Left)]
    pub side: SideArg,
    /// Integration step, s, from 1e-6 to 0.01.
    #[arg(long, default_value_t = 5e-4)]
    pub dt: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write to this file instead of stdout.
    #[arg(long)]
    pub output: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    match &args.critical {
        Some(Sub::Critical(c)) => run_critical(c),
        None => run_scenario(&args.run),
    }
}

/// The run's request from the flags.
fn request(a: &RunArgs, loaded: &Loaded) -> Result<DynamicRequest> {
    let scenario = a.scenario.expect("clap requires --scenario");
    DynamicRequest::new(
        scenario.kind(),
        a.motion.slope,
        a.motion.speed,
        a.motion.height,
        a.motion.side.side(),
        a.motion.duration,
        a.motion.dt,
        a.rate_hz,
        a.imu_at.as_deref(),
        &loaded.model,
    )
    .map_err(refused)
}

/// A row of numbers with their decimals, comma-separated.
fn row(values: &[f64], decimals: &[usize]) -> String {
    values
        .iter()
        .zip(decimals)
        .map(|(v, d)| num(*v, *d))
        .collect::<Vec<_>>()
        .join(",")
}

/// Writes the samples as they come, and draws the progress.
struct Writer {
    series: Option<output::Output>,
    imu: Option<output::Output>,
    error: Option<std::io::Error>,
    progress: Option<Progress<std::io::Stderr>>,
    /// Thousandths of the horizon shown so far.
    shown: u64,
}

impl Observer for Writer {
    fn sample(&mut self, s: &Sample) {
        if self.error.is_some() {
            return;
        }
        if let Some(w) = self.series.as_mut() {
            if let Err(e) = writeln!(w, "{}", row(&series_row(s), &SERIES_DECIMALS)) {
                self.error = Some(e);
                return;
            }
        }
        if let Some(w) = self.imu.as_mut() {
            if let Err(e) = writeln!(w, "{}", row(&imu_row(s), &IMU_DECIMALS)) {
                self.error = Some(e);
            }
        }
    }

    fn progress(&mut self, t_s: f64, end_s: f64) {
        if let (true, Some(p)) = (end_s > 0.0, self.progress.as_mut()) {
            let done = ((t_s.max(0.0) / end_s).min(1.0) * 1000.0).round() as u64;
            if done > self.shown {
                p.advance(done - self.shown);
                self.shown = done;
            }
        }
    }

    fn wants_samples(&self) -> bool {
        self.series.is_some() || self.imu.is_some()
    }
}

fn open_with_header(path: Option<&Path>, header: &[&str]) -> Result<Option<output::Output>> {
    match path {
        None => Ok(None),
        Some(p) => {
            let mut w = output::open(Some(p))?;
            writeln!(w, "{}", header.join(","))?;
            Ok(Some(w))
        }
    }
}

fn run_scenario(a: &RunArgs) -> Result<()> {
    let path = a.vehicle.as_deref().expect("clap requires --vehicle");
    let (file, loaded) = load(path)?;
    let request = request(a, &loaded)?;
    let mut writer = Writer {
        series: open_with_header(a.output.as_deref(), &SERIES_COLUMNS)?,
        imu: open_with_header(a.imu_out.as_deref(), &IMU_COLUMNS)?,
        error: None,
        progress: Some(Progress::stderr("dynamic", 1000)),
        shown: 0,
    };
    let summary = tipover::dynamics::run(
        &loaded.model,
        &request.scenario,
        &request.options,
        &mut writer,
    )
    .map_err(run_error)?;
    if let Some(p) = writer.progress.take() {
        p.finish();
    }
    if let Some(e) = writer.error.take() {
        return Err(e.into());
    }
    for (w, p) in [
        (&mut writer.series, &a.output),
        (&mut writer.imu, &a.imu_out),
    ] {
        if let (Some(w), Some(_)) = (w.as_mut(), p) {
            w.flush()?;
        }
    }
    if let Some(w) = step_warning(&summary) {
        eprintln!("warning: {w}");
    }
    let s = SummaryRow::new(&file.name, &loaded, &request.scenario, &summary);
    let mut out = output::open(None)?;
    match a.summary {
        SummaryFormat::Json => {
            serde_json::to_writer_pretty(&mut out, &rounded(&s))?;
            writeln!(out)?;
        }
        SummaryFormat::Csv => {
            let f = fields(&s);
            let names: Vec<&str> = f.iter().map(|x| x.0).collect();
            let values: Vec<String> = f.into_iter().map(|x| x.1).collect();
            writeln!(out, "{}\n{}", names.join(","), values.join(","))?;
        }
        SummaryFormat::Text => {
            for (k, v) in fields(&s) {
                writeln!(out, "{k:<26} {}", if v.is_empty() { "-" } else { &v })?;
            }
        }
    }
    out.flush()?;
    Ok(())
}

/// The summary with its numbers rounded for JSON.
fn rounded(s: &SummaryRow) -> SummaryRow {
    let r = |x: f64, d: i32| round(x, d);
    let o = |x: Option<f64>, d: i32| x.map(|v| round(v, d));
    let mut t = s.clone();
    for x in [
        &mut t.slope_deg,
        &mut t.min_roll_deg,
        &mut t.max_roll_deg,
        &mut t.max_world_roll_deg,
        &mut t.joint_min_deg,
        &mut t.joint_max_deg,
        &mut t.time_on_stops_s,
        &mut t.end_s,
        &mut t.peak_load_factor,
    ] {
        *x = r(*x, 4);
    }
    for x in [
        &mut t.t_overturn_s,
        &mut t.t_first_unload_s,
        &mut t.first_unload_slope_deg,
        &mut t.lift_left.t_first_s,
        &mut t.lift_right.t_first_s,
    ] {
        *x = o(*x, 4);
    }
    t.roll_frequency_hz = o(t.roll_frequency_hz, 5);
    t.roll_damping_ratio = o(t.roll_damping_ratio, 5);
    t.lift_left.max_clearance_m = r(t.lift_left.max_clearance_m, 5);
    t.lift_right.max_clearance_m = r(t.lift_right.max_clearance_m, 5);
    t.max_stop_torque_n_m = r(t.max_stop_torque_n_m, 1);
    t.time_beyond_stability_s = r(t.time_beyond_stability_s, 5);
    for step in [&mut t.step, &mut t.step_at_peak_loads] {
        step.damping_rate_1_s = r(step.damping_rate_1_s, 1);
        step.oscillation_rate_1_s = r(step.oscillation_rate_1_s, 1);
        step.used = r(step.used, 4);
    }
    t
}

/// The summary's flat fields for CSV and text: (name, value as written).
fn fields(s: &SummaryRow) -> Vec<(&'static str, String)> {
    let s = rounded(s);
    let o = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
    vec![
        ("vehicle", format!("\"{}\"", s.vehicle.replace('"', "'"))),
        ("scenario", s.scenario.into()),
        ("slope_deg", s.slope_deg.to_string()),
        ("speed_m_s", s.speed_m_s.to_string()),
        ("height_m", s.height_m.to_string()),
        ("side", s.side.into()),
        ("min_roll_deg", s.min_roll_deg.to_string()),
        ("max_roll_deg", s.max_roll_deg.to_string()),
        ("max_world_roll_deg", s.max_world_roll_deg.to_string()),
        ("overturn", s.overturn.to_string()),
        ("t_overturn_s", o(s.t_overturn_s)),
        ("t_first_unload_s", o(s.t_first_unload_s)),
        (
            "first_unload_wheel",
            s.first_unload_wheel.unwrap_or("").into(),
        ),
        ("first_unload_slope_deg", o(s.first_unload_slope_deg)),
        ("lift_left_t_first_s", o(s.lift_left.t_first_s)),
        ("lift_left_max_m", s.lift_left.max_clearance_m.to_string()),
        ("lift_right_t_first_s", o(s.lift_right.t_first_s)),
        ("lift_right_max_m", s.lift_right.max_clearance_m.to_string()),
        ("joint_min_deg", s.joint_min_deg.to_string()),
        ("joint_max_deg", s.joint_max_deg.to_string()),
        ("time_on_stops_s", s.time_on_stops_s.to_string()),
        ("max_stop_torque_n_m", s.max_stop_torque_n_m.to_string()),
        ("roll_frequency_hz", o(s.roll_frequency_hz)),
        ("roll_damping_ratio", o(s.roll_damping_ratio)),
        ("end_s", s.end_s.to_string()),
        ("dt_s", s.step.dt_s.to_string()),
        ("damping_rate_1_s", s.step.damping_rate_1_s.to_string()),
        (
            "oscillation_rate_1_s",
            s.step.oscillation_rate_1_s.to_string(),
        ),
        ("step_used", s.step.used.to_string()),
        ("peak_load_factor", s.peak_load_factor.to_string()),
        (
            "step_used_at_peak_loads",
            s.step_at_peak_loads.used.to_string(),
        ),
        (
            "time_beyond_stability_s",
            s.time_beyond_stability_s.to_string(),
        ),
        ("step_warning", s.step_warning.to_string()),
    ]
}

fn run_critical(a: &CriticalArgs) -> Result<()> {
    let table = critical_table(
        a.scenario.kind(),
        &a.slope,
        a.speed.as_ref(),
        a.side.side(),
        a.dt,
    )?;
    let (_, loaded) = load(&a.vehicle)?;
    let rows = critical_rows(&table, &loaded);
    write_critical(&rows, a.format, a.output.as_deref())
}

fn write_critical(rows: &[CriticalRow], format: Format, path: Option<&Path>) -> Result<()> {
    let mut out = output::open(path)?;
    let o = |x: Option<f64>, d: usize| x.map_or(String::new(), |v| num(v, d));
    match format {
        Format::Json => {
            let rounded: Vec<CriticalRow> = rows
                .iter()
                .map(|r| CriticalRow {
                    critical_m: r.critical_m.map(|x| round(x, 5)),
                    lo_m: r.lo_m.map(|x| round(x, 5)),
                    hi_m: r.hi_m.map(|x| round(x, 5)),
                    ..r.clone()
                })
                .collect();
            serde_json::to_writer_pretty(&mut out, &rounded)?;
            writeln!(out)?;
        }
        Format::Csv => {
            writeln!(
                out,
                "slope_deg,speed_m_s,side,critical_m,lo_m,hi_m,runs,error"
            )?;
            for r in rows {
                let error = r
                    .error
                    .as_deref()
                    .map_or(String::new(), |e| format!("\"{}\"", e.replace('"', "'")));
                writeln!(
                    out,
                    "{},{},{},{},{},{},{},{error}",
                    num(r.slope_deg, 3),
                    num(r.speed_m_s, 3),
                    r.side,
                    o(r.critical_m, 4),
                    o(r.lo_m, 4),
                    o(r.hi_m, 4),
                    r.runs,
                )?;
            }
        }
        Format::Text => {
            writeln!(
                out,
                "{:>9} {:>9} {:>5} {:>10} {:>8} {:>8} {:>4}",
                "slope_deg", "speed_m_s", "side", "critical_m", "lo_m", "hi_m", "runs"
            )?;
            for r in rows {
                let c = match (&r.error, r.critical_m) {
                    (Some(_), _) => "error".to_string(),
                    (None, Some(c)) => num(c, 4),
                    (None, None) => "none".to_string(),
                };
                let error = r
                    .error
                    .as_deref()
                    .map_or(String::new(), |e| format!("  {e}"));
                writeln!(
                    out,
                    "{:>9} {:>9} {:>5} {:>10} {:>8} {:>8} {:>4}{error}",
                    num(r.slope_deg, 2),
                    num(r.speed_m_s, 2),
                    r.side,
                    c,
                    o(r.lo_m, 4),
                    o(r.hi_m, 4),
                    r.runs,
                )?;
            }
        }
    }
    out.flush()?;
    Ok(())
}
