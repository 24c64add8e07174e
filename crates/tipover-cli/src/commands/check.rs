//! `tipover check`: the test-station and field procedures (MODEL section
//! 14), arguments and formatting over `tipover_app::check`, whose requests
//! check the arguments and whose reports say what each procedure found.
//! Exit code 1 when a procedure's verdict is a fail.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{anyhow, Context, Result};
use clap::Subcommand;
use serde_json::{json, Map, Value};
use tipover::file::VehicleFile;
use tipover_app::check::ballast::BallastRequest;
use tipover_app::check::cog::{self, CogRequest, Weighed};
use tipover_app::check::lateral::{self, LateralRequest};
use tipover_app::check::rolling::{self, RollingRequest};
use tipover_app::check::{CheckError, Item, Note, Report};
use tipover_app::report::{check_sections, CheckSection};

use crate::args::{refused, OutputArg, VehicleArg};
use crate::html::{esc, STYLE};
use crate::output::{self, round};

/// Test-station and field procedures: the centre of gravity from axle
/// weighing (`cog`), ballast and axle loads with implements (`ballast`),
/// the narrow-track tractor codes' lateral stability test (`lateral`) and
/// non-continuous rolling calculation (`rolling`), or all of them on one
/// HTML page (`all`). Each prints the document and clause it follows and
/// says where the clause's text was not at hand. Exit code 1 when a
/// verdict fails.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(Debug, Subcommand)]
enum What {
    Cog(CogArgs),
    Ballast(BallastArgs),
    Lateral(LateralArgs),
    Rolling(RollingArgs),
    All(AllArgs),
}

/// Output format of one procedure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// `name: value` lines.
    Text,
    /// One JSON document.
    Json,
}

// (Plain comments: a flattened struct's doc comment would become the
// command's description.)
// How one procedure's report is written.
#[derive(Debug, clap::Args)]
struct Printed {
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    #[command(flatten)]
    output: OutputArg,
}

/// The centre of gravity from axle weighing: the loads on level ground and
/// with the front wheels lifted on blocks (the vehicle turning about the
/// rear axle's centre, sin(theta) = H / L for equal radii). Prints
/// `forward_m` (from the rear axle centre), `height_m` (above the ground),
/// `left_m` (with per-wheel loads), each with its standard deviation from
/// the scale's resolution and the lift's uncertainty, and warns when the
/// lift is too small for the scale. Either the flags or --measure.
#[derive(Debug, clap::Args)]
struct CogArgs {
    /// Wheelbase, m, in [0.1, 100].
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    wheelbase_m: Option<f64>,
    /// Front axle load on level ground, N, in [1, 1e7].
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    level_front_n: Option<f64>,
    /// Rear axle load on level ground, N, in [1, 1e7].
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    level_rear_n: Option<f64>,
    /// The wheel loads on level ground instead of the axles', N, each in
    /// [0.5, 1e7]: rear left, rear right, front left, front right,
    /// comma-separated (with both tracks: the lateral position too).
    #[arg(
        long,
        conflicts_with = "measure",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    level_wheels_n: Option<Vec<f64>>,
    /// Front track between the contact centres, m, in [0.1, 100] (with
    /// --level-wheels-n).
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    front_track_m: Option<f64>,
    /// Rear track, m, in [0.1, 100] (with --level-wheels-n).
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    rear_track_m: Option<f64>,
    /// How high the front wheels are lifted, m, in [0.001, 5]; the pitch it
    /// gives must be 0.5 to 45 degrees.
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    raised_front_m: Option<f64>,
    /// Rear axle load with the front raised, N, in [1, 1e7].
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    raised_rear_n: Option<f64>,
    /// Loaded radius of the rear wheels (and of the front ones unless
    /// --front-loaded-radius-m), m, in [0.01, 5].
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    loaded_radius_m: Option<f64>,
    /// Loaded radius of the front wheels, m, in [0.01, 5].
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    front_loaded_radius_m: Option<f64>,
    /// The scale's resolution, N, in [0, 1e5]: each reading taken to err
    /// uniformly within half of it. Default 0.
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    scale_resolution_n: Option<f64>,
    /// Standard deviation of the lift, m, in [0, 0.1]. Default 0.
    #[arg(long, conflicts_with = "measure", allow_negative_numbers = true)]
    lift_sd_m: Option<f64>,
    /// A measurement file (TOML, at most 1 MiB) instead of the flags: see
    /// `vehicles/README.md`.
    #[arg(long)]
    measure: Option<PathBuf>,
    /// A conventional vehicle file to write the centre of gravity into
    /// (with --vehicle-out).
    #[arg(long, requires = "vehicle_out")]
    vehicle: Option<PathBuf>,
    /// Write --vehicle with its `[cg]` replaced by the one found here.
    #[arg(long, requires = "vehicle")]
    vehicle_out: Option<PathBuf>,
    #[command(flatten)]
    printed: Printed,
}

/// Ballast and axle loads with implements, as the operator manuals give
/// it: the front axle's share without ballast, the least front ballast for
/// the front axle to keep 20 % of the unladen mass with the rear implement
/// raised, the least rear ballast for the rear axle to keep 45 % with a
/// front implement, the actual loads against the permitted ones and the
/// tyres' capacities. Implements from the flags, or else from the vehicle
/// file's `[[mass]]` entries (ahead of the front axle, behind the rear one);
/// the tractor is the file's without them (a conventional one).
#[derive(Debug, clap::Args)]
struct BallastArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// A raised rear implement's mass, kg, in [0, 1e6] (with
    /// --rear-distance-m; replaces the file's rear masses).
    #[arg(long, allow_negative_numbers = true)]
    rear_mass_kg: Option<f64>,
    /// Its centre of gravity behind the rear axle, m, in [0, 100].
    #[arg(long, allow_negative_numbers = true)]
    rear_distance_m: Option<f64>,
    /// A front implement's mass, kg, in [0, 1e6] (with --front-distance-m;
    /// replaces the file's front masses).
    #[arg(long, allow_negative_numbers = true)]
    front_mass_kg: Option<f64>,
    /// Its centre of gravity ahead of the front axle, m, in [0, 100].
    #[arg(long, allow_negative_numbers = true)]
    front_distance_m: Option<f64>,
    /// Where front ballast would hang, m ahead of the front axle, in [0, 100].
    #[arg(long, allow_negative_numbers = true)]
    front_ballast_distance_m: Option<f64>,
    /// Where rear ballast would hang, m behind the rear axle, in [0, 100].
    #[arg(long, allow_negative_numbers = true)]
    rear_ballast_distance_m: Option<f64>,
    #[command(flatten)]
    printed: Printed,
}

/// The codes' lateral stability test: the tractor on the statics core's
/// tilting platform, its front axle's pivot (or oscillating joint) free,
/// tilted with each side downhill, the angle at overturn against the
/// threshold; the static overturning angle as tipover reads ISO 16231-2
/// beside it, and the angle with tyre springs of each --tyre-stiffness.
#[derive(Debug, clap::Args)]
struct LateralArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// The threshold, degrees, in [1, 89] (the codes' 38).
    #[arg(long, default_value_t = lateral::CODE_THRESHOLD_DEG, allow_negative_numbers = true)]
    threshold_deg: f64,
    /// Tyre stiffnesses to try, N/m, comma-separated, at most 4, each in
    /// [1e3, 1e9]; `none` for none.
    #[arg(long, default_value = "1e6,2e5", value_parser = stiffnesses)]
    tyre_stiffness: Stiffnesses,
    #[command(flatten)]
    printed: Printed,
}

/// `--tyre-stiffness`: numbers, or `none`.
#[derive(Clone, Debug)]
struct Stiffnesses(Vec<f64>);

fn stiffnesses(s: &str) -> Result<Stiffnesses, String> {
    if s.trim() == "none" {
        return Ok(Stiffnesses(vec![]));
    }
    s.split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|e| format!("`{x}` is not a number of N/m: {e}"))
        })
        .collect::<Result<_, _>>()
        .map(Stiffnesses)
}

/// The codes' non-continuous rolling calculation on a slope of 1 in 1.5:
/// continuous or not, the angular velocity at each impact and the energy
/// margin, for each side downhill. Needs the vehicle file's `[check]`
/// roll inertia, tyre heights and structure.
#[derive(Debug, clap::Args)]
struct RollingArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// Restitution of the impacts on the slope, in [0, 1] (the code's U,
    /// 0.2 as recalled: see the output's clause note).
    #[arg(long, default_value_t = rolling::CODE_RESTITUTION, allow_negative_numbers = true)]
    restitution: f64,
    /// The slope's yield plus the structure's deflection, m, in [0, 1] (the
    /// code's T, 0.2 m as recalled).
    #[arg(long, default_value_t = rolling::CODE_ALLOWANCE_M, allow_negative_numbers = true)]
    allowance_m: f64,
    #[command(flatten)]
    printed: Printed,
}

/// All four procedures on one self-contained HTML page: each one's inputs,
/// result and verdict, with the codes' settings and the file's implements
/// (the centre of gravity only with --measure). A procedure that cannot run
/// says why on the page.
#[derive(Debug, clap::Args)]
struct AllArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// An axle-weighing measurement file (TOML) for the centre of gravity.
    #[arg(long)]
    measure: Option<PathBuf>,
    /// The HTML file to write.
    #[arg(long)]
    output: PathBuf,
}

/// Run; true when a verdict fails.
pub fn run(args: &Args) -> Result<bool> {
    match &args.what {
        What::Cog(a) => weigh(a),
        What::Ballast(a) => {
            let request = BallastRequest::new(
                a.rear_mass_kg,
                a.rear_distance_m,
                a.front_mass_kg,
                a.front_distance_m,
                a.front_ballast_distance_m,
                a.rear_ballast_distance_m,
            )
            .map_err(refused)?;
            let file = a.vehicle.load()?;
            let r = tipover_app::check::ballast::run(&file, &request);
            print(&on_vehicle(&a.vehicle, &file, r)?, &a.printed)
        }
        What::Lateral(a) => {
            let request = LateralRequest::new(a.threshold_deg, a.tyre_stiffness.0.clone())
                .map_err(refused)?;
            let file = a.vehicle.load()?;
            let r = lateral::run(&file, &request);
            print(&on_vehicle(&a.vehicle, &file, r)?, &a.printed)
        }
        What::Rolling(a) => {
            let request = RollingRequest::new(a.restitution, a.allowance_m).map_err(refused)?;
            let file = a.vehicle.load()?;
            let r = rolling::run(&file, &request);
            print(&on_vehicle(&a.vehicle, &file, r)?, &a.printed)
        }
        What::All(a) => all(a),
    }
}

/// A procedure's error on the vehicle of `vehicle`, with the file named.
fn on_vehicle(
    vehicle: &VehicleArg,
    file: &VehicleFile,
    r: Result<Report, CheckError>,
) -> Result<Report> {
    r.map_err(|e| anyhow!(e.for_vehicle(&vehicle.shown(), file)))
}

fn weigh(a: &CogArgs) -> Result<bool> {
    let request = match &a.measure {
        Some(p) => CogRequest::read(p)?,
        None => CogRequest::new(&Weighed {
            wheelbase_m: a.wheelbase_m,
            loaded_radius_m: a.loaded_radius_m,
            front_loaded_radius_m: a.front_loaded_radius_m,
            level_front_n: a.level_front_n,
            level_rear_n: a.level_rear_n,
            level_wheels_n: a.level_wheels_n.clone(),
            front_track_m: a.front_track_m,
            rear_track_m: a.rear_track_m,
            raised_front_m: a.raised_front_m,
            raised_rear_n: a.raised_rear_n,
            scale_resolution_n: a.scale_resolution_n,
            lift_sd_m: a.lift_sd_m,
        })
        .map_err(refused)?,
    };
    let run = cog::run(&request).map_err(refused)?;
    if let (Some(vehicle), Some(out)) = (&a.vehicle, &a.vehicle_out) {
        let text = tipover_app::vehicle::read_text(vehicle, "vehicle file")?;
        let written = cog::with_centre(&vehicle.display().to_string(), &text, &run.centre)?;
        std::fs::write(out, written).with_context(|| format!("cannot write {}", out.display()))?;
    }
    print(&run.report, &a.printed)
}

/// An item as JSON, rounded to its decimals.
fn json(item: &Item) -> Value {
    match item {
        Item::Number {
            value,
            decimals: None,
        } => json!(value),
        Item::Number {
            value,
            decimals: Some(d),
        } => json!(round(*value, *d)),
        Item::Text(s) => json!(s),
        Item::Flag(b) => json!(b),
        Item::Missing => Value::Null,
        Item::List(v) => Value::Array(v.iter().map(json).collect()),
        Item::Record(r) => Value::Object(record(r)),
    }
}

fn record(r: &[(&'static str, Item)]) -> Map<String, Value> {
    r.iter().map(|(k, v)| (k.to_string(), json(v))).collect()
}

fn print(r: &Report, printed: &Printed) -> Result<bool> {
    let mut out = output::open(printed.output.output.as_deref())?;
    match printed.format {
        Format::Json => {
            serde_json::to_writer_pretty(&mut out, &record(&r.document(Note::for_cli)))?;
            writeln!(out)?;
        }
        Format::Text => {
            writeln!(out, "{}", r.title)?;
            writeln!(out, "follows: {}, {}", r.clause.document, r.clause.clause)?;
            writeln!(out, "clause: {}", r.clause.status)?;
            for (k, v) in rows(&r.inputs).into_iter().chain(rows(&r.results)) {
                writeln!(out, "{k}: {v}")?;
            }
            if let Some(v) = r.verdict {
                writeln!(out, "verdict: {v}")?;
            }
        }
    }
    out.flush()?;
    for n in &r.notes {
        eprintln!("warning: {}", n.for_cli());
    }
    Ok(r.failed())
}

/// A value for `name: value` lines and table cells.
fn text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => "-".into(),
        Value::Array(a) => a.iter().map(text).collect::<Vec<_>>().join("; "),
        Value::Object(o) => o
            .iter()
            .map(|(k, v)| format!("{k} {}", text(v)))
            .collect::<Vec<_>>()
            .join(", "),
        other => other.to_string(),
    }
}

/// A value as `name: value` rows: objects and arrays of objects opened up
/// (`sides[0].platform.angle_deg`), arrays of numbers kept on one row.
fn flatten(key: &str, v: &Value) -> Vec<(String, String)> {
    match v {
        Value::Object(o) => o
            .iter()
            .flat_map(|(k, v)| flatten(&format!("{key}.{k}"), v))
            .collect(),
        Value::Array(a) if a.iter().any(|x| x.is_object()) => a
            .iter()
            .enumerate()
            .flat_map(|(i, v)| flatten(&format!("{key}[{i}]"), v))
            .collect(),
        other => vec![(key.to_string(), text(other))],
    }
}

/// A report's inputs or results as `name: value` rows, by name.
fn rows(r: &[(&'static str, Item)]) -> Vec<(String, String)> {
    record(r).iter().flat_map(|(k, v)| flatten(k, v)).collect()
}

fn all(a: &AllArgs) -> Result<bool> {
    let weighing = a.measure.as_deref().map(CogRequest::read).transpose()?;
    let file = a.vehicle.load()?;
    let sections = check_sections(&a.vehicle.shown(), &file, weighing.as_ref());
    let mut out = output::open(Some(&a.output))?;
    out.write_all(page(&file.name, &sections).as_bytes())
        .and_then(|()| out.flush())
        .with_context(|| format!("cannot write {}", a.output.display()))?;
    for s in &sections {
        if let Err(e) = &s.report {
            eprintln!("warning: check {} not run: {e}", s.procedure.name());
        }
    }
    Ok(sections
        .iter()
        .any(|s| s.report.as_ref().is_ok_and(Report::failed)))
}

/// The page of `tipover check all`: one section per procedure with its
/// inputs, result and verdict; self-contained XHTML as the report's.
fn page(vehicle: &str, sections: &[CheckSection]) -> String {
    struct Shown {
        id: &'static str,
        title: String,
        clause: String,
        clause_status: &'static str,
        inputs: Vec<(String, String)>,
        results: Vec<(String, String)>,
        verdict: &'static str,
        notes: Vec<String>,
    }
    let shown: Vec<Shown> = sections
        .iter()
        .map(|s| {
            let id = s.procedure.name();
            match &s.report {
                Ok(r) => Shown {
                    id,
                    title: r.title.to_string(),
                    clause: format!("{}, {}", r.clause.document, r.clause.clause),
                    clause_status: r.clause.status,
                    inputs: rows(&r.inputs),
                    results: rows(&r.results),
                    verdict: r.verdict.unwrap_or("-"),
                    notes: r.notes.iter().map(Note::for_cli).collect(),
                },
                Err(e) => Shown {
                    id,
                    title: format!("{id}: not run"),
                    clause: String::new(),
                    clause_status: "",
                    inputs: vec![],
                    results: vec![("error".into(), e.clone())],
                    verdict: "not-run",
                    notes: vec![],
                },
            }
        })
        .collect();
    let mut h = String::new();
    let title = format!("tipover check: {}", esc(vehicle));
    h.push_str(
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n",
    );
    h.push_str("<meta charset=\"utf-8\"/>\n");
    let _ = writeln!(h, "<title>{title}</title>");
    let _ = writeln!(h, "<style>{STYLE}</style>\n</head>\n<body>");
    let _ = writeln!(h, "<h1>{title}</h1>");
    h.push_str("<table>\n<tr><th>procedure</th><th>verdict</th></tr>\n");
    for s in &shown {
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#{id}\">{}</a></td><td class=\"verdict-{v}\">{v}</td></tr>",
            esc(&s.title),
            id = esc(s.id),
            v = esc(s.verdict)
        );
    }
    h.push_str("</table>\n");
    for s in &shown {
        let _ = writeln!(
            h,
            "<section id=\"{}\">\n<h2>{}</h2>",
            esc(s.id),
            esc(&s.title)
        );
        if !s.clause.is_empty() {
            let _ = writeln!(
                h,
                "<p>Follows {}.</p>\n<p class=\"note\">{}</p>",
                esc(&s.clause),
                esc(s.clause_status)
            );
        }
        for (heading, rows) in [("input", &s.inputs), ("result", &s.results)] {
            if rows.is_empty() {
                continue;
            }
            let _ = writeln!(h, "<table>\n<tr><th>{heading}</th><th>value</th></tr>");
            for (k, v) in rows {
                let _ = writeln!(h, "<tr><td>{}</td><td>{}</td></tr>", esc(k), esc(v));
            }
            h.push_str("</table>\n");
        }
        let _ = writeln!(h, "<p><strong>verdict: {}</strong></p>", esc(s.verdict));
        for n in &s.notes {
            let _ = writeln!(h, "<p class=\"note\">warning: {}</p>", esc(n));
        }
        h.push_str("</section>\n");
    }
    h.push_str("</body>\n</html>\n");
    h
}
