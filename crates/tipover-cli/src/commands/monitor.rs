//! `tipover monitor`: IMU samples in, one line of attitude, indices and
//! warning level out per sample, streamed.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Write};

use anyhow::{bail, Context, Result};
use tipover::monitor::Monitor;
use tipover_app::monitor::{MonitorRow, MonitorSettings, NUMBER_COLUMNS, WORD_COLUMNS};
use tipover_cli::stream::{Event, SampleReader};

use crate::args::{refused, VehicleArg};

/// Run the real-time monitor over a stream of IMU samples.
///
/// Input: CSV with a header row naming at least `t_s,ax,ay,az,gx,gy,gz`
/// (seconds; specific force in m/s^2, 1 g up at rest; body rates in rad/s;
/// sensor axes), and optionally `speed_m_s`, `articulation_deg` (articulated
/// tractors) and `steer_deg` (conventional ones; with either angle and no
/// speed, the speed in a turn comes from the yaw rate). Other columns are
/// ignored (so `tipover imu-sim` output, with its `true_*` columns, can be fed
/// as it is). An empty optional field means unknown.
///
/// A line longer than 64 KiB (65536 bytes), not UTF-8, or with a number that
/// does not parse is corrupt: it is reported on stderr, counted and skipped
/// (with `--strict`, it ends the run with exit code 2).
///
/// Output: one line per sample, written and flushed before the next is read:
/// time, roll and pitch (deg), static and dynamic SI (percent), tilt margins
/// (deg), governing SI and its rate, predicted time to Danger (s), level
/// (safe, caution, danger: never replaced by a fault, which holds it), reason,
/// fault (empty when none) and degraded (empty, `accelerometer_saturated` or
/// `turn_without_speed`). A sample that repeats the last timestamp is not
/// used: its line repeats the last output, with reason `duplicate`. At the
/// end a summary of skipped lines and repeated timestamps goes to stderr.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    vehicle: VehicleArg,
    /// Sample file, or `-` for standard input.
    #[arg(long, default_value = "-")]
    input: String,
    /// Output format: CSV with a header, or one JSON object per line.
    #[arg(long, value_enum, default_value_t = StreamFormat::Csv)]
    format: StreamFormat,
    /// Nominal sample rate, Hz.
    #[arg(long, default_value_t = 100.0)]
    rate_hz: f64,
    /// Accelerometer full scale, g.
    #[arg(long, default_value_t = 16.0)]
    accel_range_g: f64,
    /// Gyroscope full scale, deg/s.
    #[arg(long, default_value_t = 2000.0)]
    gyro_range_dps: f64,
    /// Sensor mounting: yaw of the sensor's axes relative to the body, deg
    /// (each angle at most 360 either way).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    mount_yaw_deg: f64,
    /// Sensor mounting: then pitch, deg.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    mount_pitch_deg: f64,
    /// Sensor mounting: then roll, deg.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    mount_roll_deg: f64,
    /// Caution below this SI, percent [default: 50].
    #[arg(long)]
    caution_si: Option<f64>,
    /// Danger below this SI, percent [default: 25].
    #[arg(long)]
    danger_si: Option<f64>,
    /// Hysteresis for leaving a level, percentage points, 0 to 100 [default: 5].
    #[arg(long)]
    hysteresis: Option<f64>,
    /// Minimum time at a level before it is lowered, s, 0 to 60 [default: 0.5].
    #[arg(long)]
    dwell_s: Option<f64>,
    /// Danger early when the predicted time to Danger is below this, s, 0
    /// to 10 [default: 0.5].
    #[arg(long)]
    lead_s: Option<f64>,
    /// Stop at the first corrupt input line (exit code 2) instead of
    /// reporting and skipping it.
    #[arg(long)]
    strict: bool,
}

/// Corrupt lines reported one by one on stderr; beyond this many only the
/// count is, at the end.
const CORRUPT_REPORTED: u64 = 20;

/// Streaming output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StreamFormat {
    /// Comma-separated values with a header row.
    Csv,
    /// One JSON object per line.
    Jsonl,
}

/// Decimals of the numbers written (a thousandth of a degree or percent).
const DECIMALS: i32 = 3;

/// The row's numbers as written: rounded, `t_s` as read.
fn written(row: &MonitorRow) -> [Option<f64>; 14] {
    let mut n = row.numbers;
    for x in n.iter_mut().skip(1) {
        *x = x.map(|v| crate::output::round(v, DECIMALS));
    }
    n
}

/// The row's words: level, reason, fault, degraded.
fn words(row: &MonitorRow) -> [Option<&'static str>; 4] {
    [
        Some(row.level_name()),
        Some(row.reason),
        row.fault,
        row.degraded,
    ]
}

fn csv(out: &mut impl Write, row: &MonitorRow) -> io::Result<()> {
    let mut line = String::with_capacity(160);
    for (k, x) in written(row).iter().enumerate() {
        if k > 0 {
            line.push(',');
        }
        if let Some(x) = x {
            line.push_str(&x.to_string());
        }
    }
    for w in words(row) {
        line.push(',');
        line.push_str(w.unwrap_or_default());
    }
    writeln!(out, "{line}")
}

fn jsonl(out: &mut impl Write, row: &MonitorRow) -> Result<()> {
    let mut line = String::with_capacity(400);
    line.push('{');
    for (k, (name, x)) in NUMBER_COLUMNS.iter().zip(written(row)).enumerate() {
        if k > 0 {
            line.push(',');
        }
        line.push_str(&format!(
            "{}:{}",
            serde_json::to_string(name)?,
            serde_json::to_string(&x)?
        ));
    }
    for (name, w) in WORD_COLUMNS.iter().zip(words(row)) {
        line.push_str(&format!(
            ",{}:{}",
            serde_json::to_string(name)?,
            serde_json::to_string(&w)?
        ));
    }
    line.push('}');
    writeln!(out, "{line}")?;
    Ok(())
}

fn settings(args: &Args) -> MonitorSettings {
    MonitorSettings {
        rate_hz: args.rate_hz,
        accel_range_g: args.accel_range_g,
        gyro_range_dps: args.gyro_range_dps,
        mount_deg: [
            args.mount_yaw_deg,
            args.mount_pitch_deg,
            args.mount_roll_deg,
        ],
        caution_si: args.caution_si,
        danger_si: args.danger_si,
        hysteresis: args.hysteresis,
        dwell_s: args.dwell_s,
        lead_s: args.lead_s,
    }
}

pub fn run(args: &Args) -> Result<()> {
    let config = settings(args).config().map_err(refused)?;
    let file = args.vehicle.load()?;
    let mut monitor = Monitor::new(&file.vehicle, config).context("monitor settings")?;
    let input: Box<dyn BufRead> = if args.input == "-" {
        Box::new(BufReader::new(io::stdin().lock()))
    } else {
        Box::new(BufReader::new(
            File::open(&args.input).with_context(|| format!("cannot open {}", args.input))?,
        ))
    };
    let mut out = crate::output::open(None)?;
    if args.format == StreamFormat::Csv {
        writeln!(
            out,
            "{},{}",
            NUMBER_COLUMNS.join(","),
            WORD_COLUMNS.join(",")
        )?;
        out.flush()?;
    }
    let mut reader = SampleReader::new(input);
    let mut corrupt: u64 = 0;
    while let Some(event) = reader
        .next_event()
        .with_context(|| format!("reading {}", args.input))?
    {
        let s = match event {
            Event::Sample { sample, .. } => sample,
            Event::Corrupt { line, reason } => {
                if args.strict {
                    bail!("{}: line {line}: {reason}", args.input);
                }
                corrupt += 1;
                if corrupt <= CORRUPT_REPORTED {
                    eprintln!(
                        "tipover monitor: {}: line {line} skipped: {reason}",
                        args.input
                    );
                }
                continue;
            }
        };
        let row = MonitorRow::of(&monitor.update(&s));
        match args.format {
            StreamFormat::Csv => csv(&mut out, &row)?,
            StreamFormat::Jsonl => jsonl(&mut out, &row)?,
        }
        out.flush()?;
    }
    if !reader.has_header() {
        bail!(
            "{}: no header row: it needs t_s,ax,ay,az,gx,gy,gz",
            args.input
        );
    }
    if corrupt > 0 || monitor.duplicates() > 0 {
        eprintln!(
            "tipover monitor: {}: {corrupt} corrupt line(s) skipped; {} repeated timestamp(s) not used (each has its line, the last output repeated with reason `duplicate`)",
            args.input,
            monitor.duplicates()
        );
    }
    Ok(())
}
