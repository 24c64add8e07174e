//! `tipover paper`: the reference publication's study with its two tractors.

use std::io::Write;

use anyhow::{Context, Result};
use serde::Serialize;
use tipover::publication::mazzetto2013::{self, Table4Cell};

use tipover_plot::{PublishedPoint, Size};

use crate::commands::circle::Index;
use crate::commands::plot;
use crate::output::{self, round};
use crate::vehicle_io;

/// The shipped vehicles of the publication (Table 2).
pub const ARTICULATED_TOML: &str =
    include_str!("../../../../vehicles/mazzetto2013-articulated.toml");
/// See [`ARTICULATED_TOML`].
pub const CONVENTIONAL_TOML: &str =
    include_str!("../../../../vehicles/mazzetto2013-conventional.toml");
/// Table 4's published values, as printed (percent).
const PUBLISHED_CSV: &str = include_str!("../../../../golden/mazzetto2013/table4.csv");

/// The study of Mazzetto, Bietresato, Vidoni (2013): Table 4.
///
/// SI_roll (percent) on a circle of radius 5 m at angular positions phi = 90
/// degrees (lowest point) and 270 degrees (highest point), slopes 10, 20, 30
/// and 40 degrees, for the publication's articulated and conventional
/// tractors (vehicles/mazzetto2013-*.toml), with the publication's own index
/// construction ("paper"), the published value where the source gives one,
/// and the physical index of the same cell.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output format.
    #[arg(long, value_enum, default_value_t = PaperFormat::Text)]
    format: PaperFormat,
    /// Also write the publication's figures into this folder, for both
    /// tractors in paper and physical mode, as PNG and SVG:
    /// fig3-* (top view), fig4-* (SI_roll heatmap), fig5-* (SI_roll curves
    /// with Table 4's published points).
    #[arg(long)]
    figures: Option<std::path::PathBuf>,
    /// Slope of the Fig. 3 top views, degrees.
    #[arg(long, default_value_t = 30.0)]
    figure_slope: f64,
}

/// Formats of the paper table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PaperFormat {
    /// A table for reading.
    Text,
    /// `{"table4": [...]}`.
    Json,
}

#[derive(Debug, Serialize)]
struct Cell {
    tractor: &'static str,
    phi_deg: i64,
    slope_deg: i64,
    si_roll: f64,
    si_roll_physical: f64,
    published: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Document {
    table4: Vec<Cell>,
}

/// Published SI_roll for a cell, percent.
fn published(tractor: &str, phi_deg: i64, slope_deg: i64) -> Result<Option<f64>> {
    for (i, line) in PUBLISHED_CSV.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let parse = |k: usize| -> Result<f64> {
            f.get(k)
                .and_then(|t| t.trim().parse().ok())
                .with_context(|| format!("golden/mazzetto2013/table4.csv line {}", i + 1))
        };
        if f.first() == Some(&tractor)
            && parse(1)? as i64 == phi_deg
            && parse(2)? as i64 == slope_deg
        {
            return Ok(Some(parse(3)?));
        }
    }
    Ok(None)
}

/// The publication's Fig. 3, 4 and 5 for both tractors and both indices.
fn figures(dir: &std::path::Path, top_view_slope_deg: f64) -> Result<Vec<std::path::PathBuf>> {
    let articulated =
        vehicle_io::parse("vehicles/mazzetto2013-articulated.toml", ARTICULATED_TOML)?;
    let conventional =
        vehicle_io::parse("vehicles/mazzetto2013-conventional.toml", CONVENTIONAL_TOML)?;
    let curve_slopes: Vec<f64> = (0..=4).map(|k| f64::from(k) * 10.0).collect();
    let heat_slopes: Vec<f64> = (0..=80).map(|k| f64::from(k) * 0.5).collect();
    let phis = plot::full_turn(2.0, "phi step")?;
    let mut written = Vec::new();
    for file in [&articulated, &conventional] {
        let tractor = file.vehicle.kind_name();
        let mut marks = Vec::new();
        for phi_deg in [90i64, 270] {
            for slope_deg in [10i64, 20, 30, 40] {
                if let Some(si_roll) = published(tractor, phi_deg, slope_deg)? {
                    marks.push(PublishedPoint {
                        phi_rad: (phi_deg as f64).to_radians(),
                        slope_rad: (slope_deg as f64).to_radians(),
                        si_roll,
                    });
                }
            }
        }
        for index in [Index::Paper, Index::Physical] {
            let mode = plot::index_name(index);
            let study = plot::Study::new(&file.vehicle, mazzetto2013::RADIUS_M, index)
                .with_context(|| format!("{tractor} tractor, {mode} index"))?;
            let what = format!("{tractor}, {mode} index, r = {} m", mazzetto2013::RADIUS_M);
            let f = study.figures(
                &what,
                &curve_slopes,
                &heat_slopes,
                &phis,
                top_view_slope_deg,
                marks.clone(),
            )?;
            let stem = |fig: &str| format!("{fig}-{tractor}-{mode}");
            let both = plot::FigureFormat::Both;
            written.extend(plot::write_figure(
                dir,
                &stem("fig3"),
                &f.top_view,
                Size::SQUARE,
                both,
            )?);
            written.extend(plot::write_figure(
                dir,
                &stem("fig4"),
                &f.heatmap,
                Size::WIDE,
                both,
            )?);
            written.extend(plot::write_figure(
                dir,
                &stem("fig5"),
                &f.curves,
                Size::WIDE,
                both,
            )?);
        }
    }
    Ok(written)
}

/// Table 4 computed with the shipped vehicles, with the published values.
fn table() -> Result<Vec<Cell>> {
    let articulated =
        vehicle_io::parse("vehicles/mazzetto2013-articulated.toml", ARTICULATED_TOML)?;
    let conventional =
        vehicle_io::parse("vehicles/mazzetto2013-conventional.toml", CONVENTIONAL_TOML)?;
    let cells = mazzetto2013::table4(&articulated.vehicle, &conventional.vehicle)?;
    cells
        .iter()
        .map(|c: &Table4Cell| {
            let phi_deg = c.phi_rad.to_degrees().round() as i64;
            let slope_deg = c.slope_rad.to_degrees().round() as i64;
            Ok(Cell {
                tractor: c.tractor,
                phi_deg,
                slope_deg,
                si_roll: c.si_roll_paper,
                si_roll_physical: c.si_roll_physical,
                published: published(c.tractor, phi_deg, slope_deg)?,
            })
        })
        .collect()
}

pub fn run(args: &Args) -> Result<()> {
    if let Some(dir) = &args.figures {
        plot::check_slopes(&[args.figure_slope], "--figure-slope")?;
        let written = figures(dir, args.figure_slope)?;
        plot::report_written(&written);
    }
    let cells = table()?;
    let mut out = output::open(None)?;
    match args.format {
        PaperFormat::Json => {
            let doc = Document {
                table4: cells
                    .into_iter()
                    .map(|c| Cell {
                        si_roll: round(c.si_roll, 4),
                        si_roll_physical: round(c.si_roll_physical, 4),
                        ..c
                    })
                    .collect(),
            };
            serde_json::to_writer_pretty(&mut out, &doc)?;
            writeln!(out)?;
        }
        PaperFormat::Text => {
            writeln!(
                out,
                "Mazzetto, Bietresato, Vidoni (2013), Table 4: SI_roll (%) on a circle of r = {} m",
                mazzetto2013::RADIUS_M
            )?;
            writeln!(
                out,
                "paper = the publication's index construction; physical = tipover's physical index\n"
            )?;
            writeln!(
                out,
                "{:<13} {:>8} {:>10} {:>8} {:>10} {:>9} {:>9}",
                "tractor", "phi_deg", "slope_deg", "paper", "published", "residual", "physical"
            )?;
            for c in &cells {
                let (p, r) = match c.published {
                    Some(p) => (format!("{p:.0}"), format!("{:+.2}", c.si_roll - p)),
                    None => ("-".into(), "-".into()),
                };
                writeln!(
                    out,
                    "{:<13} {:>8} {:>10} {:>8.2} {:>10} {:>9} {:>9.2}",
                    c.tractor, c.phi_deg, c.slope_deg, c.si_roll, p, r, c.si_roll_physical
                )?;
            }
            writeln!(
                out,
                "\nThe conventional tractor's published values are not reproduced with Table 2's\n\
                 parameters (a known failure, SPEC section 8); the articulated ones are, within a point."
            )?;
        }
    }
    out.flush()?;
    Ok(())
}
