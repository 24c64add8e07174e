//! `tipover path`: a tractor driven along a path across an elevation
//! model: at each point the ground's slope and cross-slope under it, its
//! pose, SI_roll and SI_pitch, the tilt margins, the wheel loads and LTR;
//! the danger intervals with their worst point. CSV, JSON or text on
//! stdout (or --output), GeoJSON and a profile plot on request.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use serde::Serialize;
use tipover_app::terrain::{status, PathRequest, PathRow};
use tipover_terrain::dem::Dem;
use tipover_terrain::placement::PlaceError;

use crate::args::{refused, OutputArg, VehicleArg};
use crate::output::{self, num, round, Format};
use crate::terrain::{analysed, load_dem, load_vehicle, profile};

/// Analyse a path across a DEM: is this tractor close to overturning
/// anywhere along it?
///
/// The rear axle centre follows the path, the nose along it; the vehicle
/// stands straight (no steering) in its equilibrium on the terrain (the
/// statics core on the DEM, bicubic between cell centres). Speed (from
/// the file's speed or time columns, else --speed) adds the centripetal
/// acceleration of the path's curvature (over points at least 2 m apart)
/// and the along-path acceleration v dv/ds to the effective gravity.
///
/// Path files: CSV with a header naming x,y (the DEM's CRS) or lon,lat
/// (degrees, WGS84: on a geographic DEM, or a WGS84 UTM one), optional
/// speed_m_s and time_s columns; or a GPX track (.gpx). At most 64 MiB and
/// 1 000 000 points; a point may lie off the DEM (no data there), by at
/// most 10 km. DEMs: GeoTIFF or ESRI ASCII grid (.asc), at most 500 M
/// cells of 1 mm to 100 km.
///
/// Columns: distance_m, x, y (as given), bearing_deg (clockwise from grid
/// north), speed_m_s, curvature_1_m (positive left), accel_along_m_s2,
/// accel_lateral_m_s2, slope_deg, slope_along_deg (nose up positive),
/// cross_slope_deg (left side up positive), roll_deg (ISO: positive lowers
/// the right side), pitch_deg (positive nose down), joint_deg (a pivoting
/// axle's or an oscillating joint's angle), si_roll, si_pitch (%),
/// roll_margin_deg, pitch_margin_deg, load_rl_n .. load_fr_n, ltr
/// ((right - left) / total), method (closed-form: rigid body on a plane,
/// or core), status (ok, tips, rolls-away, no-data, held-by-friction), danger.
///
/// Exit code 1 when the path has a danger interval (a point with SI below
/// --danger-si, a margin below --danger-margin-deg, or no equilibrium); 2
/// on an error.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// Elevation model: GeoTIFF (single band) or ESRI ASCII grid (.asc).
    #[arg(long)]
    dem: PathBuf,
    /// Path: CSV (x,y or lon,lat; optional speed_m_s, time_s) or GPX.
    #[arg(long)]
    path: PathBuf,
    /// Speed where the path file gives neither speed nor time, m/s (0 to 30).
    #[arg(long, default_value_t = 0.0)]
    speed: f64,
    /// A point is dangerous with SI_roll or SI_pitch below this, percent (-100 to 100).
    #[arg(long, default_value_t = 25.0)]
    danger_si: f64,
    /// ... or a tilt margin below this, degrees (0 to 45).
    #[arg(long, default_value_t = 5.0)]
    danger_margin_deg: f64,
    /// Output format of the per-point table.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
    #[command(flatten)]
    output: OutputArg,
    /// Also write the path as GeoJSON (one LineString per segment with its
    /// properties, in the DEM's CRS), to open in QGIS.
    #[arg(long)]
    geojson: Option<PathBuf>,
    /// Also draw the profile along the path (PNG), danger intervals shaded.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct IntervalOut {
    start_m: f64,
    end_m: f64,
    points: usize,
    worst_distance_m: f64,
    worst_x: f64,
    worst_y: f64,
    worst_status: &'static str,
    worst_si: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Document<'a> {
    vehicle: &'a str,
    dem: String,
    dem_scale: String,
    path: String,
    danger_si: f64,
    danger_margin_deg: f64,
    points: Vec<PathRow>,
    danger_intervals: Vec<IntervalOut>,
}

pub fn run(args: &Args) -> Result<bool> {
    let request =
        PathRequest::new(args.speed, args.danger_si, args.danger_margin_deg).map_err(refused)?;
    let (file, tv) = load_vehicle(&args.vehicle.vehicle)?;
    let dem = load_dem(&args.dem)?;
    let (input, res) = analysed(&dem, &tv, &args.path, &request)?;
    let rows: Vec<PathRow> = res.samples.iter().map(PathRow::of).collect();
    let intervals: Vec<IntervalOut> = res
        .intervals
        .iter()
        .map(|iv| {
            let w = &res.samples[iv.worst];
            IntervalOut {
                start_m: iv.start_m,
                end_m: iv.end_m,
                points: iv.last - iv.first + 1,
                worst_distance_m: w.distance_m,
                worst_x: w.point.a,
                worst_y: w.point.b,
                worst_status: status(&w.result),
                worst_si: w.result.as_ref().ok().map(|st| st.si_min()),
            }
        })
        .collect();
    if let Some(g) = &args.geojson {
        let lonlat = input.coords == tipover_terrain::path::Coords::LonLat;
        let text = geojson(&dem, lonlat, &rows);
        std::fs::write(g, text).with_context(|| format!("cannot write {}", g.display()))?;
    }
    if let Some(p) = &args.plot {
        let fig = profile(
            &format!("{} along {}", file.name, args.path.display()),
            &res,
            args.danger_si,
        )?;
        let bytes = tipover_plot::render_png(&fig, tipover_plot::Size::WIDE)
            .with_context(|| format!("drawing {}", p.display()))?;
        std::fs::write(p, bytes).with_context(|| format!("cannot write {}", p.display()))?;
    }
    let mut out = output::open(args.output.output.as_deref())?;
    let o = |x: Option<f64>, d: usize| x.map_or(String::new(), |v| num(v, d));
    match args.format {
        Format::Csv | Format::Text => {
            writeln!(out, "# {}; {}", dem.source, dem.scale_note())?;
            writeln!(out, "distance_m,x,y,bearing_deg,speed_m_s,curvature_1_m,accel_along_m_s2,accel_lateral_m_s2,slope_deg,slope_along_deg,cross_slope_deg,roll_deg,pitch_deg,joint_deg,si_roll,si_pitch,roll_margin_deg,pitch_margin_deg,load_rl_n,load_rr_n,load_fl_n,load_fr_n,ltr,method,status,danger")?;
            for r in &rows {
                let l = |i: usize| r.loads_n.map(|l| l[i]);
                writeln!(
                    out,
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    num(r.distance_m, 3),
                    r.x,
                    r.y,
                    num(r.bearing_deg, 2),
                    num(r.speed_m_s, 3),
                    num(r.curvature_1_m, 5),
                    num(r.accel_along_m_s2, 4),
                    num(r.accel_lateral_m_s2, 4),
                    o(r.slope_deg, 3),
                    o(r.slope_along_deg, 3),
                    o(r.cross_slope_deg, 3),
                    o(r.roll_deg, 3),
                    o(r.pitch_deg, 3),
                    o(r.joint_deg, 3),
                    o(r.si_roll, 2),
                    o(r.si_pitch, 2),
                    o(r.roll_margin_deg, 3),
                    o(r.pitch_margin_deg, 3),
                    o(l(0), 1),
                    o(l(1), 1),
                    o(l(2), 1),
                    o(l(3), 1),
                    o(r.ltr, 4),
                    r.method.unwrap_or(""),
                    r.status,
                    r.danger,
                )?;
            }
            if args.format == Format::Text {
                writeln!(out)?;
                if intervals.is_empty() {
                    writeln!(out, "no danger interval")?;
                }
                for iv in &intervals {
                    writeln!(
                        out,
                        "danger from {:.1} m to {:.1} m ({} points); worst at {:.1} m ({}, {}): {}",
                        iv.start_m,
                        iv.end_m,
                        iv.points,
                        iv.worst_distance_m,
                        iv.worst_x,
                        iv.worst_y,
                        iv.worst_si
                            .map_or(iv.worst_status.to_string(), |s| format!("SI {s:.1} %")),
                    )?;
                }
            }
        }
        Format::Json => {
            let doc = Document {
                vehicle: &file.name,
                dem: dem.source.clone(),
                dem_scale: dem.scale_note(),
                path: args.path.display().to_string(),
                danger_si: args.danger_si,
                danger_margin_deg: args.danger_margin_deg,
                points: rows
                    .into_iter()
                    .map(|r| PathRow {
                        si_roll: r.si_roll.map(|v| round(v, 4)),
                        si_pitch: r.si_pitch.map(|v| round(v, 4)),
                        ..r
                    })
                    .collect(),
                danger_intervals: intervals,
            };
            serde_json::to_writer_pretty(&mut out, &doc)?;
            writeln!(out)?;
        }
    }
    out.flush()?;
    let unanswered = res
        .samples
        .iter()
        .filter(|s| matches!(s.result, Err(PlaceError::NoMode(_))))
        .count();
    if unanswered > 0 {
        eprintln!(
            "warning: {unanswered} of {} points have no answer from the statics core (they count as danger): it found an equilibrium without a tipping mode of some class",
            res.samples.len()
        );
    }
    if args.format != Format::Text {
        for iv in &res.intervals {
            eprintln!(
                "danger from {:.1} m to {:.1} m, worst at {:.1} m",
                iv.start_m, iv.end_m, res.samples[iv.worst].distance_m
            );
        }
    }
    Ok(!res.intervals.is_empty())
}

/// The path as GeoJSON: one LineString feature per segment (from a point
/// to the next) with the first point's values, in the path's coordinates:
/// the DEM's CRS (named in the `crs` member, which QGIS and GDAL read) or
/// lon,lat (GeoJSON's own), and the danger flag.
fn geojson(dem: &Dem, lonlat: bool, rows: &[PathRow]) -> String {
    let crs = match &dem.georef.crs {
        _ if lonlat => None,
        tipover_terrain::Crs::Projected { epsg: Some(e), .. }
        | tipover_terrain::Crs::Geographic { epsg: Some(e) } => {
            Some(format!("urn:ogc:def:crs:EPSG::{e}"))
        }
        _ => None,
    };
    let features: Vec<serde_json::Value> = rows
        .windows(2)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let mut props = serde_json::to_value(a).unwrap_or_default();
            if let Some(m) = props.as_object_mut() {
                m.insert(
                    "danger".into(),
                    serde_json::Value::Bool(a.danger || b.danger),
                );
                m.insert("to_distance_m".into(), b.distance_m.into());
            }
            serde_json::json!({
                "type": "Feature",
                "geometry": {"type": "LineString", "coordinates": [[a.x, a.y], [b.x, b.y]]},
                "properties": props,
            })
        })
        .collect();
    let mut doc = serde_json::json!({"type": "FeatureCollection", "name": "tipover path", "features": features});
    if let Some(c) = crs {
        // CRS84 lon,lat is GeoJSON's own; a named CRS (GeoJSON 2008) is what
        // QGIS and GDAL read for projected coordinates.
        if !c.ends_with(":4326") {
            doc["crs"] = serde_json::json!({"type": "name", "properties": {"name": c}});
        }
    }
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}
