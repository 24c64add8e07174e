//! `tipover tilt`: static overturn angle for each heading (the stability map).

use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Result};
use serde::Serialize;
use tipover::overturn::{map_minima, static_overturn, Overturn};

use crate::output::{self, num, round, Format};
use crate::vehicle_io;

/// The static overturn angle for each heading: the slope of a plane on which
/// the vehicle, standing straight, tips over, and the edge it tips about.
///
/// Heading is measured from uphill to the vehicle's nose, anticlockwise seen
/// from above, in degrees: 0 nose uphill, 90 left side downhill, 180 nose
/// downhill, 270 right side downhill. Angles in degrees. The lateral and
/// longitudinal minima are exact (the weakest edge facing straight downhill),
/// not read off the sampled headings, for a rigid vehicle; with a pivoting
/// axle, an oscillating joint or liquid in tanks they are found numerically.
/// The part column says which part tips: the whole vehicle, or with an
/// oscillating joint the rear or front half. With a pivoting axle that has
/// stops, axle_free_deg is the slope where the free-axle support gave way.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file (TOML, at most 1 MiB; see vehicles/README.md).
    #[arg(long)]
    vehicle: PathBuf,
    /// Step between headings, degrees, from 0.1 to 360 (at most 3600 headings).
    #[arg(long, default_value_t = 5.0)]
    heading_step: f64,
    /// Tyre-ground friction coefficient (dimensionless), above 0 and at most
    /// 10. With it, each heading
    /// also says which comes first on a rising slope: sliding (at
    /// atan(friction), whatever the heading) or overturning.
    #[arg(long)]
    friction: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Write to this file instead of stdout.
    #[arg(long)]
    output: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct Point {
    heading_deg: f64,
    overturn_deg: f64,
    edge: &'static str,
    /// With a pivoting front axle that has stops: the slope at which the
    /// free-axle support gave way and the body rolled onto the stop.
    axle_free_deg: Option<f64>,
    /// With a friction coefficient: `slide` or `overturn`, whichever a
    /// rising slope brings first.
    first: Option<&'static str>,
    /// The part that tips: `whole`, or with an oscillating joint the
    /// `rear-half` or `front-half`.
    part: &'static str,
}

#[derive(Debug, Serialize)]
struct Minimum {
    overturn_deg: f64,
    heading_deg: f64,
    edge: &'static str,
}

#[derive(Debug, Serialize)]
struct Minima {
    lateral: Minimum,
    longitudinal: Minimum,
}

#[derive(Debug, Serialize)]
struct Document<'a> {
    vehicle: &'a str,
    kind: &'static str,
    map: Vec<Point>,
    minima: Minima,
}

fn point(heading_deg: f64, o: Overturn, slide_deg: Option<f64>) -> Point {
    Point {
        heading_deg,
        overturn_deg: o.angle_rad.to_degrees(),
        edge: o.edge.name(),
        axle_free_deg: o.axle_free_rad.map(f64::to_degrees),
        part: o.part.name(),
        first: slide_deg.map(|s| {
            if s < o.angle_rad.to_degrees() {
                "slide"
            } else {
                "overturn"
            }
        }),
    }
}

/// Smallest step between headings, degrees: 3600 headings a turn.
pub const MIN_HEADING_STEP_DEG: f64 = 0.1;

pub fn run(args: &Args) -> Result<()> {
    let step = args.heading_step;
    if !(MIN_HEADING_STEP_DEG..=360.0).contains(&step) {
        bail!("--heading-step {}: the step must be at least {MIN_HEADING_STEP_DEG} and at most 360 degrees (at most 3600 headings)", crate::output::shown(step));
    }
    crate::commands::circle::check_friction(args.friction)?;
    let slide_deg = args.friction.map(|mu| mu.atan().to_degrees());
    let file = vehicle_io::load(&args.vehicle)?;
    let stance = file.vehicle.stance_straight();
    let n = (360.0 / step - 1e-9).ceil() as usize;
    let map = (0..n)
        .map(|i| {
            let h = i as f64 * step;
            static_overturn(&stance, h.to_radians()).map(|o| point(h, o, slide_deg))
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| vehicle_io::explain(&args.vehicle, &file, "stability map", e.into()))?;
    let m = map_minima(&stance)
        .map_err(|e| vehicle_io::explain(&args.vehicle, &file, "stability map minima", e.into()))?;
    let minima = Minima {
        lateral: Minimum {
            overturn_deg: m.lateral.angle_rad.to_degrees(),
            heading_deg: m.lateral_heading_rad.to_degrees(),
            edge: m.lateral.edge.name(),
        },
        longitudinal: Minimum {
            overturn_deg: m.longitudinal.angle_rad.to_degrees(),
            heading_deg: m.longitudinal_heading_rad.to_degrees(),
            edge: m.longitudinal.edge.name(),
        },
    };
    let mut out = output::open(args.output.as_deref())?;
    match args.format {
        Format::Csv => {
            writeln!(
                out,
                "heading_deg,overturn_deg,edge,part,axle_free_deg,first"
            )?;
            for p in &map {
                writeln!(
                    out,
                    "{},{},{},{},{},{}",
                    p.heading_deg,
                    num(p.overturn_deg, 4),
                    p.edge,
                    p.part,
                    p.axle_free_deg.map_or(String::new(), |a| num(a, 4)),
                    p.first.unwrap_or(""),
                )?;
            }
        }
        Format::Json => {
            let doc = Document {
                vehicle: &file.name,
                kind: file.vehicle.kind_name(),
                map: map
                    .into_iter()
                    .map(|p| Point {
                        overturn_deg: round(p.overturn_deg, 6),
                        axle_free_deg: p.axle_free_deg.map(|a| round(a, 6)),
                        ..p
                    })
                    .collect(),
                minima,
            };
            serde_json::to_writer_pretty(&mut out, &doc)?;
            writeln!(out)?;
        }
        Format::Text => {
            writeln!(
                out,
                "{} ({}): static overturn angle by heading",
                file.name,
                file.vehicle.kind_name()
            )?;
            writeln!(
                out,
                "heading from uphill, anticlockwise: 0 nose uphill, 90 left side downhill\n"
            )?;
            let two_phase = map.iter().any(|p| p.axle_free_deg.is_some());
            if two_phase {
                writeln!(
                    out,
                    "two-phase overturn: axle_free_deg is where the free-axle support gives way and the\n\
                     body rolls onto the axle's stop; overturn_deg is where it finally goes over\n"
                )?;
            }
            writeln!(
                out,
                "{:>11} {:>12}  {:<5} {:<10} {:>13}",
                "heading_deg",
                "overturn_deg",
                "edge",
                "part",
                if two_phase { "axle_free_deg" } else { "" }
            )?;
            for p in &map {
                let free = p.axle_free_deg.map_or(String::new(), |a| format!("{a:.2}"));
                writeln!(
                    out,
                    "{:>11} {:>12.2}  {:<5} {:<10} {:>13}",
                    p.heading_deg, p.overturn_deg, p.edge, p.part, free
                )?;
            }
            writeln!(out)?;
            if let Some(s) = slide_deg {
                let slides = map.iter().filter(|p| p.first == Some("slide")).count();
                writeln!(
                    out,
                    "sliding at {s:.2} deg (friction {}): first at {slides} of {} headings\n",
                    args.friction.unwrap_or_default(),
                    map.len()
                )?;
            }
            for (what, m) in [
                ("lateral", &minima.lateral),
                ("longitudinal", &minima.longitudinal),
            ] {
                writeln!(
                    out,
                    "{what:<12} minimum: {:.2} deg at heading {:.2} deg, about the {} edge",
                    m.overturn_deg, m.heading_deg, m.edge
                )?;
            }
        }
    }
    out.flush()?;
    Ok(())
}
