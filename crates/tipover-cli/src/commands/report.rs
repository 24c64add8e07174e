//! `tipover report`: one self-contained HTML page about a vehicle (or two,
//! side by side): its data, its stability map, the circle study and the
//! minima. Figures are inline SVG; the page loads nothing from anywhere.
//!
//! The page is well-formed XML (XHTML syntax: every element closed, text
//! escaped), so that tests can parse it.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use tipover_app::report::{assess, radius_for, Assessment, Quantity, MAP_HEADING_STEP_DEG};
use tipover_app::terrain::PathRequest;
use tipover_app::tilt::{map, minima, TiltRequest};
use tipover_plot::{render_svg, Figure, Heatmap, PhiCurves, Size, StabilityMap};

use crate::args::{explain, refused, VehicleArg};
use crate::figures::{circle_grid, map_series, report_written};
use crate::html::{esc, STYLE};
use crate::progress::Progress;
use crate::terrain::{analysed, load_dem, load_vehicle, profile};

/// An HTML page that shows a vehicle's stability at a glance, to open offline.
///
/// Sections: the vehicle's data (masses, centre of gravity, tracks,
/// wheelbase), its stability map (static overturn angle against heading),
/// the circle study at one radius (SI_roll curves per slope and a heatmap
/// over slope and angular position, physical index), a table of minima and
/// where they occur and, with `--compare`, the two vehicles side by side
/// with their differences. Angles in degrees, lengths in metres.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// A second vehicle file (at most 1 MiB), shown beside the first with the differences.
    #[arg(long)]
    compare: Option<PathBuf>,
    /// Radius of the circle study, metres. Default: 5 m (the publication's),
    /// or 1.25 times the largest minimum turning radius, rounded up to 0.5 m,
    /// where a vehicle cannot turn on 5 m. At most 10000 m.
    #[arg(long)]
    radius: Option<f64>,
    /// The HTML file to write.
    #[arg(long)]
    output: PathBuf,
    /// An elevation model (GeoTIFF or .asc): adds the first vehicle's risk
    /// map over it (at most 120 x 120 cells computed, every k-th cell of a
    /// larger DEM, 12 headings; `tipover riskmap` makes the full one).
    #[arg(long)]
    dem: Option<PathBuf>,
    /// A path across --dem (CSV or GPX, see `tipover path`): adds its
    /// profile and danger intervals.
    #[arg(long, requires = "dem")]
    path: Option<PathBuf>,
}

/// Most cells a side of the report's risk map.
const REPORT_MAP_CELLS: usize = 120;
/// Headings of the report's risk map.
const REPORT_HEADINGS: usize = 12;

/// Everything the page shows about one vehicle.
struct Assessed {
    path: String,
    a: Assessment,
    curves: PhiCurves,
    heatmap: Heatmap,
}

pub fn run(args: &Args) -> Result<()> {
    let mut vehicles = vec![VehicleArg {
        vehicle: args.vehicle.vehicle.clone(),
    }];
    if let Some(other) = &args.compare {
        vehicles.push(VehicleArg {
            vehicle: other.clone(),
        });
    }
    let files = vehicles
        .iter()
        .map(|v| v.load())
        .collect::<Result<Vec<_>>>()?;
    let radius_m = radius_for(args.radius, files.iter().map(|f| &f.vehicle)).map_err(refused)?;
    let request = TiltRequest::every(
        MAP_HEADING_STEP_DEG,
        MAP_HEADING_STEP_DEG,
        MAP_HEADING_STEP_DEG,
        None,
    )
    .map_err(refused)?;
    let mut progress = Progress::stderr("report", files.len() as u64);
    let mut assessed = Vec::new();
    let mut series = Vec::new();
    for (v, file) in vehicles.iter().zip(&files) {
        let points = map(file, &request).map_err(|e| explain(v, file, "stability map", e))?;
        let a = assess(file, radius_m, &points, |_| {})
            .map_err(|e| explain(v, file, "assessing", e))?;
        let found = minima(file, &points).map_err(|e| explain(v, file, "stability map", e))?;
        series.push(
            map_series(&file.name, &points, &found)
                .map_err(|e| explain(v, file, "stability map", e))?,
        );
        let heatmap = Heatmap::new(
            format!("{}: SI_roll, r = {radius_m} m", file.name),
            circle_grid(a.heatmap.clone())?,
        )?;
        let curves = PhiCurves::new(
            format!("{}: SI_roll by slope, r = {radius_m} m", file.name),
            circle_grid(a.curves.clone())?,
            Vec::new(),
        )?;
        assessed.push(Assessed {
            path: v.shown(),
            a,
            curves,
            heatmap,
        });
        progress.advance(1);
    }
    progress.finish();
    let map = StabilityMap::new("Stability map: static overturn angle by heading", series)?;
    let mut html = page(&assessed, &map, radius_m)?;
    if let Some(dem_path) = &args.dem {
        let terrain = terrain_section(&args.vehicle.vehicle, dem_path, args.path.as_deref())?;
        html = html.replacen("</body>", &format!("{terrain}</body>"), 1);
    }
    let mut out = crate::output::open(Some(&args.output))?;
    out.write_all(html.as_bytes())
        .and_then(|()| out.flush())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    report_written(std::slice::from_ref(&args.output));
    Ok(())
}

fn svg(figure: &impl Figure, size: Size) -> Result<String> {
    let s = render_svg(figure, size)?;
    // Make the figure scale with the page: keep its viewBox, drop its fixed size.
    Ok(s.replacen(
        &format!(
            "<svg width=\"{}\" height=\"{}\"",
            size.width_px, size.height_px
        ),
        "<svg class=\"figure\"",
        1,
    ))
}

fn page(vs: &[Assessed], map: &StabilityMap, radius_m: f64) -> Result<String> {
    let mut h = String::new();
    let names: Vec<String> = vs.iter().map(|v| esc(&v.a.name)).collect();
    let title = format!("tipover report: {}", names.join(" compared with "));
    h.push_str(
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n",
    );
    h.push_str("<meta charset=\"utf-8\"/>\n");
    let _ = writeln!(h, "<title>{title}</title>");
    let _ = writeln!(h, "<style>{STYLE}</style>\n</head>\n<body>");
    let _ = writeln!(h, "<h1>{title}</h1>");
    let _ = writeln!(
        h,
        "<p class=\"note\">Quasi-static rollover stability computed by tipover {}. \
         Angles in degrees, lengths in metres, masses in kilograms; SI_roll in percent \
         (100 on level ground, 0 at tipping).</p>",
        env!("CARGO_PKG_VERSION")
    );

    // Vehicle data.
    h.push_str("<section id=\"vehicle\">\n<h2>Vehicle</h2>\n<table>\n<tr><th>quantity</th>");
    for v in vs {
        let _ = write!(h, "<th>{}</th>", esc(&v.a.name));
    }
    h.push_str("</tr>\n");
    let text_row = |h: &mut String, label: &str, f: &dyn Fn(&Assessed) -> String| {
        let _ = write!(h, "<tr><td>{label}</td>");
        for v in vs {
            let _ = write!(h, "<td>{}</td>", esc(&f(v)));
        }
        h.push_str("</tr>\n");
    };
    text_row(&mut h, "file", &|v| v.path.clone());
    text_row(&mut h, "kind", &|v| v.a.kind.to_string());
    text_row(&mut h, "source", &|v| {
        v.a.source.clone().unwrap_or_else(|| "-".into())
    });
    quantity_rows(&mut h, vs, |v| &v.a.data);
    h.push_str("</table>\n</section>\n");

    // Stability map.
    h.push_str("<section id=\"stability-map\">\n<h2>Stability map</h2>\n");
    h.push_str(
        "<p class=\"note\">The slope of a plane on which the vehicle, standing straight, \
         tips over, for each heading of its nose from uphill (anticlockwise). The dots and \
         squares mark the smallest lateral and longitudinal overturn angles.</p>\n",
    );
    h.push_str(&svg(map, Size::MAP)?);
    h.push_str("\n</section>\n");

    // Circle study.
    let _ = writeln!(
        h,
        "<section id=\"circle\">\n<h2>Circle study, r = {radius_m} m</h2>\n\
         <p class=\"note\">The rear axle centre runs anticlockwise round a circle of radius \
         {radius_m} m on a plane of slope α; φ is its angular position, 90° at the lowest \
         point and 270° at the highest. Physical index (steady turning, no slip).</p>"
    );
    h.push_str("<div class=\"side\">\n");
    for v in vs {
        h.push_str("<div>\n");
        h.push_str(&svg(&v.curves, Size::WIDE)?);
        h.push('\n');
        h.push_str(&svg(&v.heatmap, Size::WIDE)?);
        h.push_str("\n</div>\n");
    }
    h.push_str("</div>\n</section>\n");

    // Minima.
    h.push_str("<section id=\"minima\">\n<h2>Minima</h2>\n<table>\n<tr><th>quantity</th>");
    for v in vs {
        let _ = write!(h, "<th>{}</th><th>where</th>", esc(&v.a.name));
    }
    h.push_str("</tr>\n");
    let labels: Vec<String> = vs[0].a.minima.iter().map(|m| m.label.clone()).collect();
    let mut all_labels = labels.clone();
    for v in vs.iter().skip(1) {
        for m in &v.a.minima {
            if !all_labels.contains(&m.label) {
                all_labels.push(m.label.clone());
            }
        }
    }
    for w in vs.iter().flat_map(|v| v.a.where_.iter()) {
        if !all_labels.contains(&w.0) {
            all_labels.push(w.0.clone());
        }
    }
    for label in &all_labels {
        let _ = write!(h, "<tr><td>{}</td>", esc(label));
        for v in vs {
            let value =
                v.a.minima
                    .iter()
                    .find(|m| &m.label == label)
                    .map_or("-".to_string(), |m| m.shown(true));
            let place =
                v.a.where_
                    .iter()
                    .find(|w| &w.0 == label)
                    .map_or("", |w| w.1.as_str());
            let _ = write!(
                h,
                "<td class=\"num\">{}</td><td>{}</td>",
                esc(&value),
                esc(place)
            );
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n</section>\n");

    // Comparison.
    if let [a, b] = vs {
        h.push_str("<section id=\"comparison\">\n<h2>Comparison</h2>\n");
        let _ = writeln!(
            h,
            "<p class=\"note\">Second minus first. For the stability measures, a blue \
             difference means the second vehicle is the more stable, a red one the less \
             stable.</p>\n\
             <table>\n<tr><th>quantity</th><th>{}</th><th>{}</th><th>difference</th></tr>",
            esc(&a.a.name),
            esc(&b.a.name)
        );
        for (qa, stability_measure) in
            a.a.data
                .iter()
                .map(|q| (q, false))
                .chain(a.a.minima.iter().map(|q| (q, true)))
        {
            let Some(qb) =
                b.a.data
                    .iter()
                    .chain(&b.a.minima)
                    .find(|q| q.label == qa.label)
            else {
                continue;
            };
            let d = qb.value - qa.value;
            let class = match (stability_measure, d) {
                (true, d) if d > 0.0 => " better",
                (true, d) if d < 0.0 => " worse",
                _ => "",
            };
            let diff = if d.is_nan() {
                "-".to_string()
            } else {
                format!("{:+.*} {}", qa.decimals, d, qa.unit)
            };
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
                 <td class=\"num{class}\">{}</td></tr>",
                esc(&qa.label),
                esc(&qa.shown(true)),
                esc(&qb.shown(true)),
                esc(&diff),
            );
        }
        h.push_str("</table>\n</section>\n");
    }
    h.push_str("</body>\n</html>\n");
    Ok(h)
}

/// One row per quantity of the first vehicle, values of each vehicle.
fn quantity_rows(h: &mut String, vs: &[Assessed], of: impl Fn(&Assessed) -> &Vec<Quantity>) {
    let mut labels: Vec<(String, &'static str)> = Vec::new();
    for v in vs {
        for q in of(v) {
            if !labels.iter().any(|(l, _)| l == &q.label) {
                labels.push((q.label.clone(), q.unit));
            }
        }
    }
    for (label, unit) in labels {
        let _ = write!(h, "<tr><td>{} ({})</td>", esc(&label), esc(unit));
        for v in vs {
            let cell = of(v)
                .iter()
                .find(|q| q.label == label)
                .map_or("-".to_string(), |q| q.shown(false));
            let _ = write!(h, "<td class=\"num\">{cell}</td>");
        }
        h.push_str("</tr>\n");
    }
}

/// The terrain section: the risk map over the DEM and the path's profile.
fn terrain_section(vehicle: &Path, dem_path: &Path, path: Option<&Path>) -> Result<String> {
    use tipover_terrain::riskmap::{sample, CellStatus, RiskOptions};
    let (file, tv) = load_vehicle(vehicle)?;
    let dem = load_dem(dem_path)?;
    let stride = dem.cols().max(dem.rows()).div_ceil(REPORT_MAP_CELLS).max(1);
    let options = RiskOptions {
        headings: REPORT_HEADINGS,
        speed_m_s: 0.0,
        turn_radius_m: None,
    };
    let (cols, rows, cells) = sample(&dem, &tv, &options, stride);
    let picture_cells = cells
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let shade = tipover_terrain::hillshade(&dem, (k % cols) * stride, (k / cols) * stride);
            match c.status {
                CellStatus::Stands => {
                    tipover_plot::RiskCell::Margin(c.margin_rad.to_degrees(), shade)
                }
                CellStatus::CannotStand => tipover_plot::RiskCell::CannotStand,
                CellStatus::HeldByFriction | CellStatus::NoAnswer => {
                    tipover_plot::RiskCell::HeldByFriction
                }
                CellStatus::NoData => tipover_plot::RiskCell::NoData(shade),
            }
        })
        .collect();
    let (mx, _) = dem.metres_per_cell(dem.rows() as f64 / 2.0);
    let picture = tipover_plot::RiskMapPicture::new(
        format!(
            "{}: smallest tilt margin over {REPORT_HEADINGS} headings",
            file.name
        ),
        cols,
        rows,
        picture_cells,
        mx.abs() * stride as f64,
        30.0,
    )?;
    let png = tipover_plot::render_png(&picture, Size::MAP)?;
    let count = |s: CellStatus| cells.iter().filter(|c| c.status == s).count();
    let mut h = String::new();
    let _ = write!(
        h,
        "<section id=\"terrain\">\n<h2>Terrain: risk map</h2>\n<p class=\"note\">{} ({} x {} cells; {}). Every {} cell(s) computed: {} x {} cells, {} headings each; {} stand at every heading, {} cannot stand, {} have no data under the vehicle, {} no answer. The full map: <code>tipover riskmap</code>.</p>\n<img class=\"figure\" alt=\"risk map\" src=\"data:image/png;base64,{}\"/>\n",
        esc(&dem.source),
        dem.cols(),
        dem.rows(),
        esc(&dem.scale_note()),
        stride,
        cols,
        rows,
        REPORT_HEADINGS,
        count(CellStatus::Stands),
        count(CellStatus::CannotStand),
        count(CellStatus::NoData),
        count(CellStatus::HeldByFriction) + count(CellStatus::NoAnswer),
        base64(&png),
    );
    if let Some(path) = path {
        let request = PathRequest::new(0.0, 25.0, 5.0).map_err(refused)?;
        let (_, res) = analysed(&dem, &tv, path, &request)?;
        let fig = profile(
            &format!("{} along {}", file.name, path.display()),
            &res,
            25.0,
        )?;
        let _ = write!(
            h,
            "<h2>Terrain: path {}</h2>\n<p class=\"note\">Danger: SI below 25 % or a tilt margin below 5 degrees, or no equilibrium; speed from the file (or none).</p>\n",
            esc(&path.display().to_string())
        );
        h.push_str(&svg(&fig, Size::WIDE)?);
        h.push_str("\n<table>\n<tr><th>danger from (m)</th><th>to (m)</th><th>worst at (m)</th><th>worst SI (%)</th></tr>\n");
        for iv in &res.intervals {
            let w = &res.samples[iv.worst];
            let _ = writeln!(
                h,
                "<tr><td class=\"num\">{:.1}</td><td class=\"num\">{:.1}</td><td class=\"num\">{:.1}</td><td class=\"num\">{}</td></tr>",
                iv.start_m,
                iv.end_m,
                w.distance_m,
                w.result.as_ref().map_or("no equilibrium".to_string(), |s| format!("{:.1}", s.si_min())),
            );
        }
        h.push_str("</table>\n");
    }
    h.push_str("</section>\n");
    Ok(h)
}

/// Standard base64 (RFC 4648) for the page's inline PNG.
fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for i in 0..4 {
            if i <= c.len() {
                out.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod terrain_tests {
    #[test]
    fn base64_of_rfc4648s_examples() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(super::base64(i.as_bytes()), o);
        }
    }
}
