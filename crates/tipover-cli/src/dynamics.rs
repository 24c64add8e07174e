//! The dynamic model as the commands take it (`tipover dynamic`, `tipover
//! plot dynamic`): the scenario and side flags, the vehicle file's model
//! read with its notes, the critical-height table with a progress bar, and
//! the figures of a run (MODEL section 11).

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Result};
use tipover::dynamics::{Observer, RunError, Sample, ScenarioKind, Side};
use tipover::file::VehicleFile;
use tipover_app::dynamic::{
    model, step_warning, CriticalRow, CriticalTable, DynamicRequest, Loaded, WHEELS,
};

use crate::args::refused;
use crate::figures::{stem, write_figure, FigureOut};
use crate::output::round;
use crate::progress::Progress;
use crate::range::Sweep;

/// Which scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Scenario {
    /// A roll vibration on level ground.
    Roll,
    /// A plate under one side drops.
    Drop,
    /// A bump under one side at speed.
    Bump,
    /// A slow tilt from level.
    TiltRamp,
}

impl Scenario {
    pub fn kind(self) -> ScenarioKind {
        match self {
            Scenario::Roll => ScenarioKind::Roll,
            Scenario::Drop => ScenarioKind::Drop,
            Scenario::Bump => ScenarioKind::Bump,
            Scenario::TiltRamp => ScenarioKind::TiltRamp,
        }
    }
}

/// The side of the event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SideArg {
    /// The left wheels (uphill).
    Left,
    /// The right wheels (downhill).
    Right,
}

impl SideArg {
    pub fn side(self) -> Side {
        match self {
            SideArg::Left => Side::Left,
            SideArg::Right => Side::Right,
        }
    }
}

/// Read `path` and its dynamic model; print each estimate as a note on
/// stderr.
pub fn load(path: &Path) -> Result<(VehicleFile, Loaded)> {
    let text = tipover_app::vehicle::read_text(path, "vehicle file")?;
    let origin = path.display().to_string();
    let file = tipover_app::vehicle::parse(&origin, &text)?;
    let loaded = model(&origin, &text, &file)?;
    for n in &loaded.dynamics.notes {
        eprintln!("note: {origin}: {n}");
    }
    Ok((file, loaded))
}

/// A run's error with the flag to change.
pub fn run_error(e: RunError) -> anyhow::Error {
    match e {
        RunError::StepTooLarge { .. } => anyhow!("--dt: {e}"),
        other => anyhow!("{other}"),
    }
}

/// The checked table of `dynamic critical` or `plot dynamic`.
pub fn critical_table(
    kind: ScenarioKind,
    slope: &Sweep,
    speed: Option<&Sweep>,
    side: Side,
    dt_s: f64,
) -> Result<CriticalTable> {
    let n = |s: &Sweep| {
        if s.step == 0.0 {
            1.0
        } else {
            ((s.end - s.start) / s.step).floor() + 1.0
        }
    };
    let max = tipover_app::dynamic::MAX_CRITICAL_CELLS as f64;
    for (s, flag) in [(Some(slope), "--slope"), (speed, "--speed")] {
        if let Some(s) = s {
            if !(n(s) <= max) {
                bail!("{flag}: more than the limit of {max} values");
            }
        }
    }
    CriticalTable::new(kind, slope.values(), speed.map(Sweep::values), side, dt_s).map_err(refused)
}

/// Every cell's critical height, with a progress bar.
pub fn critical_rows(table: &CriticalTable, loaded: &Loaded) -> Vec<CriticalRow> {
    let progress = std::sync::Mutex::new(Progress::stderr("critical", table.cells().len() as u64));
    let rows = table.run(&loaded.model, &|| {
        if let Ok(mut p) = progress.lock() {
            p.advance(1);
        }
    });
    if let Ok(p) = progress.into_inner() {
        p.finish();
    }
    rows
}

/// The scenario's flags, the same for `tipover dynamic` and `tipover plot
/// dynamic`.
#[derive(Debug, clap::Args)]
pub struct ScenarioArgs {
    /// Slope, degrees, from -60 to 60 (positive: the ground rises to the
    /// vehicle's left); roll: 0; tilt-ramp: the final slope (default 45).
    #[arg(long, allow_negative_numbers = true)]
    pub slope: Option<f64>,
    /// Speed along the contour, m/s, from 0.1 to 20 (bump only; default 4).
    #[arg(long)]
    pub speed: Option<f64>,
    /// The drop's depth or the bump's height, m, from 0 to 5 (drop and bump).
    #[arg(long)]
    pub height: Option<f64>,
    /// The side of the drop or bump.
    #[arg(long, value_enum, default_value_t = SideArg::Left)]
    pub side: SideArg,
    /// Horizon, s, at most 600 (tilt-ramp: the ramp's duration, default 1
    /// degree a second); default the scenario's (roll 4 s, drop 4.5 s, bump
    /// 0.5 + 1.8 / V + 3 s), extended by up to 4 s while the roll exceeds
    /// 25 degrees.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Integration step, s, from 1e-6 to 0.01; checked against the
    /// vehicle's stiffest rate (refused beyond RK4's stability).
    #[arg(long, default_value_t = 5e-4)]
    pub dt: f64,
}

/// Figures of a run (`tipover plot dynamic`): roll, joint angle and LTR
/// against time (`-dynamic-response`) and the wheel loads against time
/// (`-dynamic-loads`); with --critical-slope, critical heights of the drop
/// or bump against slope, one curve per --critical-speed
/// (`-critical-heights`). The run's flags are those of `tipover dynamic`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// Vehicle file (TOML, at most 1 MiB; see vehicles/README.md).
    #[arg(long)]
    pub vehicle: PathBuf,
    /// The scenario.
    #[arg(long, value_enum)]
    pub scenario: Scenario,
    #[command(flatten)]
    pub motion: ScenarioArgs,
    /// Slopes of the critical-height figure, degrees: START:END:STEP or one
    /// value (drop or bump); none: no such figure.
    #[arg(long, allow_negative_numbers = true)]
    pub critical_slope: Option<Sweep>,
    /// Speeds of its curves, m/s (bump): START:END:STEP or one value, at
    /// most 8.
    #[arg(long)]
    pub critical_speed: Option<Sweep>,
    #[command(flatten)]
    pub out: FigureOut,
}

/// Most samples a run's figures hold.
const MAX_PLOT_SAMPLES: f64 = 200_000.0;

/// The samples a figure needs.
#[derive(Default)]
struct Trace {
    t_s: Vec<f64>,
    roll_deg: Vec<f64>,
    world_roll_deg: Vec<f64>,
    joint_deg: Vec<f64>,
    ltr: Vec<[f64; 3]>,
    loads_n: Vec<[f64; 4]>,
}

impl Observer for Trace {
    fn sample(&mut self, s: &Sample) {
        if self.t_s.last().is_some_and(|&t| s.t_s <= t) {
            return;
        }
        self.t_s.push(s.t_s);
        self.roll_deg.push(s.attitude.roll_rad.to_degrees());
        self.world_roll_deg.push(s.world_roll_rad.to_degrees());
        self.joint_deg.push(s.joint_rad.to_degrees());
        self.ltr.push([s.ltr_rear, s.ltr_front, s.ltr]);
        self.loads_n.push(s.wheel_normal_n);
    }
}

/// Draw the figures of `tipover plot dynamic`; the files written.
pub fn plot(a: &PlotArgs) -> Result<Vec<PathBuf>> {
    use tipover_plot::{CriticalHeights, DynamicResponse, Size, WheelLoadsTime};
    if a.critical_speed
        .as_ref()
        .is_some_and(|s| s.values().len() > 8)
    {
        bail!("--critical-speed: at most 8 speeds (one curve each)");
    }
    let critical = match &a.critical_slope {
        Some(s) => Some(critical_table(
            a.scenario.kind(),
            s,
            a.critical_speed.as_ref(),
            a.motion.side.side(),
            a.motion.dt,
        )?),
        None if a.critical_speed.is_some() => bail!("--critical-speed needs --critical-slope"),
        None => None,
    };
    let (_, loaded) = load(&a.vehicle)?;
    let mut request = DynamicRequest::new(
        a.scenario.kind(),
        a.motion.slope,
        a.motion.speed,
        a.motion.height,
        a.motion.side.side(),
        a.motion.duration,
        a.motion.dt,
        None,
        None,
        &loaded.model,
    )
    .map_err(refused)?;
    let interval =
        (request.scenario.simulated_s() / MAX_PLOT_SAMPLES).max(request.options.sample_interval_s);
    request.options.sample_interval_s = interval;
    let mut trace = Trace::default();
    let summary = tipover::dynamics::run(
        &loaded.model,
        &request.scenario,
        &request.options,
        &mut trace,
    )
    .map_err(run_error)?;
    if let Some(w) = step_warning(&summary) {
        eprintln!("warning: {w}");
    }
    let mut events = Vec::new();
    if let (Some(t), Some(w)) = (summary.t_first_unload_s, summary.first_unload_wheel) {
        events.push((format!("{} unloads", WHEELS[w].replace('_', " ")), t));
    }
    if let Some(t) = summary.t_overturn_s {
        events.push(("overturn".to_string(), t));
    }
    let r = &request.scenario;
    let base = stem(&a.vehicle);
    let title = format!(
        "{base}: {}, slope {} deg{}",
        r.kind.name(),
        round(r.slope_rad.to_degrees(), 2),
        match r.kind {
            ScenarioKind::Drop => format!(", {} m drop, {}", r.height_m, r.side.name()),
            ScenarioKind::Bump => format!(
                ", {} m bump at {} m/s, {}",
                r.height_m,
                r.speed_m_s,
                r.side.name()
            ),
            _ => String::new(),
        }
    );
    let mut written = Vec::new();
    let fig = DynamicResponse::new(
        title.clone(),
        trace.t_s.clone(),
        trace.roll_deg,
        trace.world_roll_deg,
        trace.joint_deg,
        trace.ltr,
        events.clone(),
    )?;
    written.extend(write_figure(
        &a.out.out_dir,
        &format!("{base}-dynamic-response"),
        &fig,
        Size::WIDE,
        a.out.format,
    )?);
    let fig = WheelLoadsTime::new(title, trace.t_s, trace.loads_n, events)?;
    written.extend(write_figure(
        &a.out.out_dir,
        &format!("{base}-dynamic-loads"),
        &fig,
        Size::WIDE,
        a.out.format,
    )?);
    if let Some(table) = critical {
        let rows = critical_rows(&table, &loaded);
        if let Some(e) = rows.iter().find_map(|r| r.error.as_ref()) {
            eprintln!("warning: a cell has no critical height: {e}");
        }
        let n = table.speeds_m_s.len();
        let series = table
            .speeds_m_s
            .iter()
            .enumerate()
            .map(|(k, &v)| {
                let label = match table.kind {
                    ScenarioKind::Bump => format!("{v} m/s"),
                    _ => "drop".to_string(),
                };
                // The rows are in the cells' order: slopes outer, speeds inner.
                let heights = (0..table.slopes_deg.len())
                    .map(|i| rows[i * n + k].critical_m)
                    .collect();
                (label, heights)
            })
            .collect();
        let fig = CriticalHeights::new(
            format!(
                "{base}: critical {} height, {} side",
                table.kind.name(),
                table.side.name()
            ),
            table.slopes_deg.clone(),
            series,
        )?;
        written.extend(write_figure(
            &a.out.out_dir,
            &format!("{base}-critical-heights"),
            &fig,
            Size::WIDE,
            a.out.format,
        )?);
    }
    Ok(written)
}
