//! `tipover tilt`: the stability map on the statics core: for each heading
//! the plane is tilted from level under the vehicle, the equilibrium is
//! followed, and the events and the overturn are reported.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Result};
use serde::Serialize;
use tipover::support::overturn::{map_minima, MapMinima, Overturn};
use tipover::support::stability::EdgeSide;
use tipover::mechanics::{ContactSpec, EventKind, OverturnError};
use tipover::scenarios::tilt::{tilt, TiltError, TiltResult};
use tipover::vehicle::Vehicle;

use crate::output::{self, num, round, Format};
use crate::vehicle_io;

/// The stability map: for each heading, the plane under the vehicle
/// (standing straight) tilted from level until it goes over, on the statics
/// core (joints, tyre springs, the wheels' tangential conditions, liquid).
///
/// Heading is measured from uphill to the vehicle's nose, anticlockwise seen
/// from above, in degrees: 0 nose uphill, 90 left side downhill, 180 nose
/// downhill, 270 right side downhill. Angles in degrees. Columns:
/// overturn_deg (where it tips; empty when it does not), outcome (tip,
/// rolls-away: it rolls on its wheels before it tips, at rolls_away_deg,
/// for example on open differentials once a wheel of each axle has lifted;
/// held-by-friction: a free joint between braked axles has no
/// friction-free answer; or stable up to 89 degrees), edge (the side of the support it tips over), part
/// (whole, or with an oscillating joint the half that goes first),
/// first_lift_deg and lift (the first tyre to lift: rl, rr, fl, fr),
/// stop_deg (a pivoting axle or oscillating joint reaching its stop),
/// slide_deg (with --friction, where the friction needed under the wheels'
/// conditions exceeds it) and first (slide or overturn, whichever comes
/// first). Events are bracketed to 0.005 degree and the tip to 0.001 degree;
/// for a rigid vehicle on rigid contacts the tip is the closed form. The
/// lateral and longitudinal minima are exact for a rigid vehicle and the
/// lowest sampled heading otherwise.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file (TOML, at most 1 MiB; see vehicles/README.md).
    #[arg(long)]
    vehicle: PathBuf,
    /// Step between headings, degrees, from 1 to 360 (at most 360 headings:
    /// each is a continuation of the statics core).
    #[arg(long, default_value_t = 5.0)]
    heading_step: f64,
    /// Tyre-ground friction coefficient (dimensionless), above 0 and at most
    /// 10. With it, each heading also says where the tyres slide under their
    /// wheels' conditions (braked, rolling, differential) and which comes
    /// first.
    #[arg(long)]
    friction: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Write to this file instead of stdout.
    #[arg(long)]
    output: Option<PathBuf>,
}

/// Smallest step between headings, degrees.
pub const MIN_HEADING_STEP_DEG: f64 = 1.0;

#[derive(Debug, Clone, Serialize)]
pub struct Point {
    pub heading_deg: f64,
    pub overturn_deg: Option<f64>,
    pub outcome: &'static str,
    /// Where it rolls away instead of tipping.
    pub rolls_away_deg: Option<f64>,
    pub edge: Option<&'static str>,
    #[serde(skip)]
    pub edge_side: Option<EdgeSide>,
    pub part: Option<&'static str>,
    pub first_lift_deg: Option<f64>,
    pub lift: Option<&'static str>,
    pub stop_deg: Option<f64>,
    pub slide_deg: Option<f64>,
    pub first: Option<&'static str>,
}

#[derive(Debug, Serialize)]
struct Minimum {
    overturn_deg: f64,
    heading_deg: f64,
    edge: &'static str,
}

#[derive(Debug, Serialize)]
struct Minima {
    lateral: Option<Minimum>,
    longitudinal: Option<Minimum>,
}

#[derive(Debug, Serialize)]
struct Document<'a> {
    vehicle: &'a str,
    kind: &'static str,
    rear_wheels: &'static str,
    front_wheels: &'static str,
    map: Vec<Point>,
    minima: Minima,
}

const TYRES: [&str; 4] = ["rl", "rr", "fl", "fr"];

/// One heading of the map, for the CLI's tables and figures.
pub fn point(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    heading_deg: f64,
    friction: Option<f64>,
) -> Result<Point, TiltError> {
    let blank = Point {
        heading_deg,
        overturn_deg: None,
        outcome: "stable",
        rolls_away_deg: None,
        edge: None,
        edge_side: None,
        part: None,
        first_lift_deg: None,
        lift: None,
        stop_deg: None,
        slide_deg: None,
        first: None,
    };
    let r: TiltResult = match tilt(vehicle, contacts, heading_deg.to_radians(), friction) {
        Ok(r) => r,
        Err(TiltError::Overturn(OverturnError::HeldByFriction)) => {
            return Ok(Point {
                outcome: "held-by-friction",
                ..blank
            })
        }
        Err(e) => return Err(e),
    };
    let o = &r.overturn;
    let deg = |e: Option<tipover::mechanics::Event>| e.map(|e| e.angle_rad.to_degrees());
    let lift = o.first(|k| matches!(k, EventKind::Lift(_)));
    let slide = o.first(|k| k == EventKind::Slide);
    let rolls = o.first(|k| k == EventKind::RollsAway);
    let end = o.tip.or(rolls);
    Ok(Point {
        overturn_deg: deg(o.tip),
        rolls_away_deg: if o.tip.is_none() { deg(rolls) } else { None },
        outcome: if o.tip.is_some() {
            "tip"
        } else if o.rolls_away {
            "rolls-away"
        } else {
            "stable"
        },
        edge: r.tip_side.map(|s| s.name()),
        edge_side: r.tip_side,
        part: o.tip.map(|_| r.tip_part.name()),
        first_lift_deg: deg(lift),
        lift: lift.and_then(|e| match e.kind {
            EventKind::Lift(i) => TYRES.get(i).copied(),
            _ => None,
        }),
        stop_deg: deg(o.first(|k| matches!(k, EventKind::Stop(_)))),
        slide_deg: deg(slide),
        first: friction.map(|_| match (slide, end) {
            (Some(s), Some(e)) if s.angle_rad < e.angle_rad => "slide",
            (Some(_), None) => "slide",
            (_, Some(e)) if e.kind == EventKind::RollsAway => "rolls-away",
            (_, Some(_)) => "overturn",
            (None, None) => "none",
        }),
        ..blank
    })
}

/// The map over `headings_deg`, on two threads.
pub fn map(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    headings_deg: &[f64],
    friction: Option<f64>,
) -> Result<Vec<Point>, TiltError> {
    let half = headings_deg.len().div_ceil(2);
    let (a, b) = headings_deg.split_at(half.min(headings_deg.len()));
    let run = |hs: &[f64]| {
        hs.iter()
            .map(|&h| point(vehicle, contacts, h, friction))
            .collect::<Result<Vec<_>, _>>()
    };
    let (ra, rb) = std::thread::scope(|s| {
        let t = s.spawn(|| run(b));
        (run(a), t.join())
    });
    let mut out = ra?;
    match rb {
        Ok(r) => out.extend(r?),
        Err(_) => return Err(TiltError::NotFinite),
    }
    Ok(out)
}

pub fn run(args: &Args) -> Result<()> {
    let step = args.heading_step;
    if !(MIN_HEADING_STEP_DEG..=360.0).contains(&step) {
        bail!("--heading-step {}: the step must be at least {MIN_HEADING_STEP_DEG} and at most 360 degrees (at most 360 headings)", crate::output::shown(step));
    }
    crate::commands::circle::check_friction(args.friction)?;
    let file = vehicle_io::load(&args.vehicle)?;
    let n = (360.0 / step - 1e-9).ceil() as usize;
    let headings: Vec<f64> = (0..n).map(|i| i as f64 * step).collect();
    let map = map(&file.vehicle, &file.contacts, &headings, args.friction)
        .map_err(|e| vehicle_io::explain(&args.vehicle, &file, "stability map", e.into()))?;
    let found = minima_of(&file.vehicle, &file.contacts, &map)
        .map_err(|e| vehicle_io::explain(&args.vehicle, &file, "stability map minima", e.into()))?;
    let minimum = |m: Option<(Overturn, f64)>| {
        m.map(|(o, h)| Minimum {
            overturn_deg: o.angle_rad.to_degrees(),
            heading_deg: h.to_degrees(),
            edge: o.edge.name(),
        })
    };
    let minima = Minima {
        lateral: minimum(found.0),
        longitudinal: minimum(found.1),
    };
    let mut out = output::open(args.output.as_deref())?;
    let o = |x: Option<f64>, d: usize| x.map_or(String::new(), |v| num(v, d));
    match args.format {
        Format::Csv => {
            writeln!(
                out,
                "heading_deg,overturn_deg,outcome,rolls_away_deg,edge,part,first_lift_deg,lift,stop_deg,slide_deg,first"
            )?;
            for p in &map {
                writeln!(
                    out,
                    "{},{},{},{},{},{},{},{},{},{},{}",
                    p.heading_deg,
                    o(p.overturn_deg, 4),
                    p.outcome,
                    o(p.rolls_away_deg, 4),
                    p.edge.unwrap_or(""),
                    p.part.unwrap_or(""),
                    o(p.first_lift_deg, 4),
                    p.lift.unwrap_or(""),
                    o(p.stop_deg, 4),
                    o(p.slide_deg, 4),
                    p.first.unwrap_or(""),
                )?;
            }
        }
        Format::Json => {
            let r6 = |x: Option<f64>| x.map(|v| round(v, 6));
            let doc = Document {
                vehicle: &file.name,
                kind: file.vehicle.kind_name(),
                rear_wheels: file.contacts.rear.name(),
                front_wheels: file.contacts.front.name(),
                map: map
                    .into_iter()
                    .map(|p| Point {
                        overturn_deg: r6(p.overturn_deg),
                        rolls_away_deg: r6(p.rolls_away_deg),
                        first_lift_deg: r6(p.first_lift_deg),
                        stop_deg: r6(p.stop_deg),
                        slide_deg: r6(p.slide_deg),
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
                "{} ({}): static overturn angle by heading (statics core; rear wheels {}, front wheels {})",
                file.name,
                file.vehicle.kind_name(),
                file.contacts.rear.name(),
                file.contacts.front.name()
            )?;
            writeln!(
                out,
                "heading from uphill, anticlockwise: 0 nose uphill, 90 left side downhill\n"
            )?;
            writeln!(
                out,
                "{:>11} {:>12} {:<16} {:>14} {:<5} {:<10} {:>14} {:<4} {:>8} {:>9}",
                "heading_deg",
                "overturn_deg",
                "outcome",
                "rolls_away_deg",
                "edge",
                "part",
                "first_lift_deg",
                "lift",
                "stop_deg",
                "slide_deg"
            )?;
            let t = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.2}"));
            for p in &map {
                writeln!(
                    out,
                    "{:>11} {:>12} {:<16} {:>14} {:<5} {:<10} {:>14} {:<4} {:>8} {:>9}",
                    p.heading_deg,
                    t(p.overturn_deg),
                    p.outcome,
                    t(p.rolls_away_deg),
                    p.edge.unwrap_or(""),
                    p.part.unwrap_or(""),
                    t(p.first_lift_deg),
                    p.lift.unwrap_or(""),
                    t(p.stop_deg),
                    t(p.slide_deg),
                )?;
            }
            writeln!(out)?;
            if map.iter().any(|p| p.outcome == "held-by-friction") {
                writeln!(
                    out,
                    "held-by-friction: the free joint is held only by the friction of braked wheels on\n\
                     both sides of it; the answer depends on friction, so none is given\n"
                )?;
            }
            if let Some(mu) = args.friction {
                let slides = map.iter().filter(|p| p.first == Some("slide")).count();
                writeln!(
                    out,
                    "friction {mu}: slides first at {slides} of {} headings\n",
                    map.len()
                )?;
            }
            for (what, m) in [
                ("lateral", &minima.lateral),
                ("longitudinal", &minima.longitudinal),
            ] {
                match m {
                    Some(m) => writeln!(
                        out,
                        "{what:<12} minimum: {:.2} deg at heading {:.2} deg, about the {} edge",
                        m.overturn_deg, m.heading_deg, m.edge
                    )?,
                    None => writeln!(out, "{what:<12} minimum: none (no heading tips that way)")?,
                }
            }
        }
    }
    out.flush()?;
    Ok(())
}

/// The map's lowest points, lateral and longitudinal (overturn, heading
/// rad): exact for a rigid vehicle on rigid contacts that tips at every
/// heading, the lowest sampled tip otherwise.
pub fn minima_of(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    map: &[Point],
) -> Result<MinimaPair, tipover::support::stability::StabilityError> {
    let rigid = tipover::mechanics::Model::new(vehicle, vehicle.straight(), contacts)
        .map(|m| m.is_rigid_body())
        .unwrap_or(false);
    if rigid && map.iter().all(|p| p.outcome == "tip") {
        let m: MapMinima = map_minima(&vehicle.stance_straight())?;
        return Ok((
            Some((m.lateral, m.lateral_heading_rad)),
            Some((m.longitudinal, m.longitudinal_heading_rad)),
        ));
    }
    let pick = |lateral: bool| {
        map.iter()
            .filter_map(|p| {
                let edge = p.edge_side?;
                (edge.is_lateral() == lateral).then_some((p.overturn_deg?, p.heading_deg, edge))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(deg, heading_deg, edge)| {
                (
                    Overturn {
                        angle_rad: deg.to_radians(),
                        edge,
                    },
                    heading_deg.to_radians(),
                )
            })
    };
    Ok((pick(true), pick(false)))
}

/// Lateral and longitudinal minima: (overturn, heading rad) each, if any.
pub type MinimaPair = (Option<(Overturn, f64)>, Option<(Overturn, f64)>);
