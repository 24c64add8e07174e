//! `tipover plot`: figures of the circle study and of the stability map for
//! any vehicle file, as PNG and SVG (drawn by `tipover-plot`).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use tipover_app::circle::{slopes, Index};
use tipover_app::study::{full_turn, Study};
use tipover_app::tilt::{map, minima, TiltRequest, MIN_HEADING_STEP_DEG};
use tipover_app::Arg;
use tipover_plot::{Size, StabilityMap};

use crate::args::{explain, refused, PlatformSetup, VehicleArg};
use crate::figures::{circle_figures, map_series, report_written, stem, FigureOut};
use crate::range::Sweep;

/// Figures for one vehicle file: the circle study (the publication's Fig. 3,
/// 4 and 5) or the stability map (static overturn angle against heading).
///
/// Figures are written into `--out-dir` as `<stem>-<figure>.png` and `.svg`,
/// `<stem>` being the vehicle file's name without `.toml`. Angles in degrees.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(Debug, clap::Subcommand)]
enum What {
    Circle(CircleArgs),
    Tilt(TiltArgs),
    /// A tilting-platform test: each wheel's load against the tilt, the
    /// events marked (`-platform`).
    Platform(PlatformArgs),
    Dynamic(crate::dynamics::PlotArgs),
}

/// The circle study: top view (`-top-view`), SI_roll heatmap over angular
/// position and slope (`-heatmap`) and SI_roll curves, one per slope (`-curves`).
#[derive(Debug, clap::Args)]
struct CircleArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// Radius of the rear axle centre's circle, metres, at most 10000.
    #[arg(long)]
    radius: f64,
    /// Slopes of the curves, degrees: START:END:STEP or one value, at most 8;
    /// the heatmap runs from 0 to the largest of them.
    #[arg(long, default_value = "0:40:10")]
    slope: Sweep,
    /// Step of angular position, degrees, from 0.1 to 90 (at most 3601 positions).
    #[arg(long, default_value_t = 2.0)]
    phi_step: f64,
    /// Slope of the top view, degrees.
    #[arg(long, default_value_t = 30.0)]
    top_view_slope: f64,
    /// Which index: `physical` (default) or `paper`.
    #[arg(long, default_value = "physical", value_parser = crate::args::index)]
    index: Index,
    #[command(flatten)]
    out: FigureOut,
}

/// The stability map as a polar plot (`-stability-map`).
#[derive(Debug, clap::Args)]
struct TiltArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// Step between headings, degrees, from 1 to 90 (at most 360 headings:
    /// each is a continuation of the statics core).
    #[arg(long, default_value_t = 2.0)]
    heading_step: f64,
    #[command(flatten)]
    out: FigureOut,
}

/// Loads against tilt on a tilting platform (`-platform`).
#[derive(Debug, clap::Args)]
struct PlatformArgs {
    #[command(flatten)]
    setup: PlatformSetup,
    #[command(flatten)]
    out: FigureOut,
}

pub fn run(args: &Args) -> Result<()> {
    let written = match &args.what {
        What::Circle(a) => run_circle(a)?,
        What::Tilt(a) => run_tilt(a)?,
        What::Platform(a) => run_platform(a)?,
        What::Dynamic(a) => crate::dynamics::plot(a)?,
    };
    report_written(&written);
    Ok(())
}

fn run_circle(a: &CircleArgs) -> Result<Vec<PathBuf>> {
    let file = a.vehicle.load()?;
    let slopes_deg = a.slope.values();
    slopes(Arg::Slopes, &slopes_deg).map_err(refused)?;
    slopes(Arg::TopViewSlope, &[a.top_view_slope]).map_err(refused)?;
    let phis_deg = full_turn(a.phi_step, Arg::PhiStep).map_err(refused)?;
    let max_slope = slopes_deg.iter().fold(0.0f64, |m, s| m.max(*s));
    if max_slope < 1.0 {
        bail!("--slope: the heatmap runs from 0 to the largest slope, which must be at least 1 degree (got {max_slope})");
    }
    let heat_slopes: Vec<f64> = Sweep {
        start: 0.0,
        end: max_slope,
        step: 0.5,
    }
    .values();
    let study = Study::new(&file.vehicle, a.radius, a.index)
        .with_context(|| format!("circle study of {}", a.vehicle.shown()))?;
    let what = format!(
        "{}, {} index, r = {} m",
        file.name,
        a.index.name(),
        a.radius
    );
    let figures = circle_figures(
        &study,
        &what,
        &slopes_deg,
        &heat_slopes,
        &phis_deg,
        a.top_view_slope,
        Vec::new(),
    )?;
    let stem = stem(&a.vehicle.vehicle);
    let mut written = Vec::new();
    written.extend(
        a.out
            .write(&format!("{stem}-top-view"), &figures.top_view, Size::SQUARE)?,
    );
    written.extend(
        a.out
            .write(&format!("{stem}-heatmap"), &figures.heatmap, Size::WIDE)?,
    );
    written.extend(
        a.out
            .write(&format!("{stem}-curves"), &figures.curves, Size::WIDE)?,
    );
    Ok(written)
}

fn run_tilt(a: &TiltArgs) -> Result<Vec<PathBuf>> {
    let file = a.vehicle.load()?;
    let request =
        TiltRequest::every(a.heading_step, MIN_HEADING_STEP_DEG, 90.0, None).map_err(refused)?;
    let context = || format!("stability map of {}", file.name);
    let points = map(&file, &request)
        .with_context(context)
        .map_err(|e| explain(&a.vehicle, &file, "stability map", e))?;
    let found = minima(&file, &points)
        .with_context(context)
        .map_err(|e| explain(&a.vehicle, &file, "stability map", e))?;
    let series = map_series(&file.name, &points, &found)
        .map_err(|e| explain(&a.vehicle, &file, "stability map", e))?;
    let fig = StabilityMap::new(format!("{}: stability map", file.name), vec![series])?;
    a.out.write(
        &format!("{}-stability-map", stem(&a.vehicle.vehicle)),
        &fig,
        Size::MAP,
    )
}

fn run_platform(a: &PlatformArgs) -> Result<Vec<PathBuf>> {
    let (file, run) = a.setup.simulate(Vec::new())?;
    if run.result.is_none() {
        bail!("{}: the free joint is held by friction alone (braked wheels on both sides of it): there is no friction-free answer to draw", a.setup.vehicle.shown());
    }
    let events = run
        .events
        .iter()
        .map(|e| {
            let label = match e.tyre {
                Some(t) => format!("lift {t}"),
                None => e.event.to_string(),
            };
            (label, e.angle_deg)
        })
        .collect();
    let fig = tipover_plot::PlatformLoads::new(
        format!(
            "{}: tilting platform, heading {} deg",
            file.name, a.setup.rotation
        ),
        run.steps.iter().map(|s| s.tilt_rad.to_degrees()).collect(),
        run.steps.iter().map(|s| s.loads_n).collect(),
        events,
    )?;
    a.out.write(
        &format!("{}-platform", stem(&a.setup.vehicle.vehicle)),
        &fig,
        Size::WIDE,
    )
}
