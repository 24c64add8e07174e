//! `tipover platform`: a tilting-platform test on the statics core.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Result};
use serde::Serialize;
use tipover::mechanics::{EventKind, OverturnError};
use tipover::scenarios::platform::{platform_test, step_at, PlatformStep, PlatformTestError};
use tipover::scenarios::tilt::TiltError;

use crate::output::{self, num, round, Format};
use crate::range::Sweep;
use crate::vehicle_io;

/// A tilting-platform test (as in ISO 16231-2 and at test stations): the
/// vehicle stands straight on the deck, turned so that its heading from the
/// deck's uphill direction is --rotation (0 nose uphill, 90 left side
/// downhill), optionally with four plates under its wheels at different
/// heights; the deck tilts from level. The statics core follows the
/// equilibrium: for each tilt of --tilt it prints the wheel loads (N, along
/// the deck's normal) and the joint angle (degrees: a pivoting axle or an
/// oscillating joint), then each event with its angle (a wheel lifts, the
/// joint reaches its stop, the tyres slide with --friction) and the final
/// overturn, or that it rolls away on its wheels, or that a free joint held
/// by braked wheels has no friction-free answer.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub setup: Setup,
    /// Tilts to print, degrees: START:END:STEP or one value, each in [0, 89];
    /// at most 10000 values. The continuation itself steps by one degree and
    /// brackets the events to 0.005 degree and the tip to 0.001 degree.
    #[arg(long)]
    tilt: Sweep,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Write to this file instead of stdout.
    #[arg(long)]
    output: Option<PathBuf>,
}

/// The vehicle on the platform: what `platform` and `plot platform` share.
#[derive(Debug, clap::Args)]
pub struct Setup {
    /// Vehicle file (TOML, at most 1 MiB; see vehicles/README.md).
    #[arg(long)]
    pub vehicle: PathBuf,
    /// Heading of the vehicle on the deck from the deck's uphill direction,
    /// degrees, anticlockwise seen from above.
    #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
    pub rotation: f64,
    /// Plate heights under the rear left, rear right, front left and front
    /// right wheels, metres, comma-separated, each within +-1.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub plates: Option<Vec<f64>>,
    /// Tyre-ground friction coefficient (dimensionless), above 0 and at most 10.
    #[arg(long)]
    pub friction: Option<f64>,
}

/// A platform test run: the vehicle file, every step of the continuation,
/// and the result (`None`: held by friction alone).
pub struct Run {
    pub file: tipover::file::VehicleFile,
    pub plates_m: [f64; 4],
    pub steps: Vec<PlatformStep>,
    pub result: Option<tipover::scenarios::tilt::TiltResult>,
}

/// Check the setup's flags and run the test.
pub fn simulate(s: &Setup) -> Result<Run> {
    if !s.rotation.is_finite() {
        bail!("--rotation must be a finite number of degrees");
    }
    crate::commands::circle::check_friction(s.friction)?;
    let plates_m: [f64; 4] = match s.plates.as_deref() {
        None => [0.0; 4],
        Some(&[a, b, c, d]) => [a, b, c, d],
        Some(p) => bail!("--plates: four heights are needed (rear left, rear right, front left, front right), {} given", p.len()),
    };
    let file = vehicle_io::load(&s.vehicle)?;
    let mut steps = Vec::new();
    let result = match platform_test(
        &file.vehicle,
        &file.contacts,
        s.rotation.to_radians(),
        plates_m,
        s.friction,
        |x| steps.push(x),
    ) {
        Ok(r) => Some(r),
        Err(PlatformTestError::Tilt(TiltError::Overturn(OverturnError::HeldByFriction))) => None,
        Err(PlatformTestError::Platform(e)) => bail!("--plates: {e}"),
        Err(e) => {
            return Err(vehicle_io::explain(
                &s.vehicle,
                &file,
                "platform test",
                e.into(),
            ))
        }
    };
    Ok(Run {
        file,
        plates_m,
        steps,
        result,
    })
}

/// Most tilts printed.
pub const MAX_TILTS: usize = 10_000;

#[derive(Debug, Serialize)]
struct Row {
    tilt_deg: f64,
    loads_n: [f64; 4],
    joint_deg: f64,
}

#[derive(Debug, Serialize)]
struct EventRow {
    event: &'static str,
    tyre: Option<&'static str>,
    angle_deg: f64,
}

#[derive(Debug, Serialize)]
struct Document<'a> {
    vehicle: &'a str,
    rotation_deg: f64,
    plates_m: [f64; 4],
    steps: Vec<Row>,
    events: Vec<EventRow>,
    outcome: &'static str,
    overturn_deg: Option<f64>,
}

const TYRES: [&str; 4] = ["rl", "rr", "fl", "fr"];

/// Interpolate the continuation's steps at the tilts asked for.
fn at_tilts(steps: &[PlatformStep], tilts_deg: &[f64]) -> Vec<Row> {
    let mut out = Vec::new();
    for &t in tilts_deg {
        let Some(s) = step_at(steps, t.to_radians()) else {
            break;
        };
        out.push(Row {
            tilt_deg: t,
            loads_n: s.loads_n,
            joint_deg: s.joint_rad.to_degrees(),
        });
    }
    out
}

pub fn run(args: &Args) -> Result<()> {
    let n = ((args.tilt.end - args.tilt.start) / args.tilt.step.max(1e-300)).abs();
    if args.tilt.step != 0.0 && !(n.is_finite() && n < MAX_TILTS as f64) {
        bail!("--tilt: more than the limit of {MAX_TILTS} tilts");
    }
    let tilts = args.tilt.values();
    if let Some(bad) = tilts.iter().find(|t| !(0.0..=89.0).contains(*t)) {
        bail!("--tilt {bad}: each tilt must be from 0 to 89 degrees");
    }
    let Run {
        file,
        plates_m: plates,
        steps,
        result: r,
    } = simulate(&args.setup)?;
    let rows = at_tilts(&steps, &tilts);
    let events: Vec<EventRow> = r
        .map(|r| {
            r.overturn
                .events()
                .iter()
                .flatten()
                .map(|e| EventRow {
                    event: e.kind.name(),
                    tyre: match e.kind {
                        EventKind::Lift(i) => TYRES.get(i).copied(),
                        _ => None,
                    },
                    angle_deg: e.angle_rad.to_degrees(),
                })
                .collect()
        })
        .unwrap_or_default();
    let (outcome, overturn_deg) = match &r {
        None => ("held-by-friction", None),
        Some(r) if r.overturn.tip.is_some() => {
            ("tip", r.overturn.tip.map(|e| e.angle_rad.to_degrees()))
        }
        Some(r) if r.overturn.rolls_away => ("rolls-away", None),
        Some(_) => ("stable", None),
    };
    let mut out = output::open(args.output.as_deref())?;
    match args.format {
        Format::Csv => {
            writeln!(
                out,
                "tilt_deg,load_rl_n,load_rr_n,load_fl_n,load_fr_n,joint_deg"
            )?;
            for r in &rows {
                writeln!(
                    out,
                    "{},{},{},{},{},{}",
                    r.tilt_deg,
                    num(r.loads_n[0], 1),
                    num(r.loads_n[1], 1),
                    num(r.loads_n[2], 1),
                    num(r.loads_n[3], 1),
                    num(r.joint_deg, 4)
                )?;
            }
            for e in &events {
                writeln!(
                    out,
                    "# {} {} at {:.3} deg",
                    e.event,
                    e.tyre.unwrap_or(""),
                    e.angle_deg
                )?;
            }
            writeln!(out, "# outcome {outcome}")?;
        }
        Format::Json => {
            let doc = Document {
                vehicle: &file.name,
                rotation_deg: args.setup.rotation,
                plates_m: plates,
                steps: rows
                    .into_iter()
                    .map(|r| Row {
                        loads_n: r.loads_n.map(|x| round(x, 3)),
                        joint_deg: round(r.joint_deg, 6),
                        ..r
                    })
                    .collect(),
                events: events
                    .into_iter()
                    .map(|e| EventRow {
                        angle_deg: round(e.angle_deg, 6),
                        ..e
                    })
                    .collect(),
                outcome,
                overturn_deg: overturn_deg.map(|x| round(x, 6)),
            };
            serde_json::to_writer_pretty(&mut out, &doc)?;
            writeln!(out)?;
        }
        Format::Text => {
            writeln!(
                out,
                "{}: tilting platform, heading {} deg from the deck's uphill, plates {:?} m\n\
                 (rear wheels {}, front wheels {})\n",
                file.name,
                args.setup.rotation,
                plates,
                file.contacts.rear.name(),
                file.contacts.front.name()
            )?;
            writeln!(
                out,
                "{:>8} {:>10} {:>10} {:>10} {:>10} {:>9}",
                "tilt_deg", "rl_n", "rr_n", "fl_n", "fr_n", "joint_deg"
            )?;
            for r in &rows {
                writeln!(
                    out,
                    "{:>8} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>9.3}",
                    r.tilt_deg, r.loads_n[0], r.loads_n[1], r.loads_n[2], r.loads_n[3], r.joint_deg
                )?;
            }
            writeln!(out)?;
            for e in &events {
                writeln!(
                    out,
                    "{:<11} {:<3} at {:.3} deg",
                    e.event,
                    e.tyre.unwrap_or(""),
                    e.angle_deg
                )?;
            }
            match (outcome, overturn_deg) {
                ("tip", Some(a)) => writeln!(out, "overturn at {a:.3} deg")?,
                ("rolls-away", _) => writeln!(out, "it rolls away on its wheels before it tips (not an overturn)")?,
                ("held-by-friction", _) => writeln!(
                    out,
                    "no friction-free answer: the free joint is held by the friction of braked wheels on both sides of it"
                )?,
                _ => writeln!(out, "stable up to 89 deg")?,
            }
        }
    }
    out.flush()?;
    Ok(())
}
