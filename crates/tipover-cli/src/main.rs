//! `tipover`: rollover stability of agricultural tractors on slopes.
//!
//! Arguments and formatting over the application layer (`tipover-app`),
//! which checks the requests and computes; output formats and exit codes
//! (0 ran, 1 a danger found where that is the question, 2 error) here. The
//! commands (`commands/`, one a subcommand) do not import each other: what
//! they share is in `args`, `figures`, `html`, `terrain`, `output`,
//! `progress` and `range`.

mod args;
mod commands;
mod dynamics;
mod figures;
mod html;
mod output;
mod progress;
mod range;
mod terrain;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Quasi-static rollover stability of conventional and articulated tractors on slopes.
///
/// Units at this interface: lengths in metres, angles in degrees, stability
/// indices in percent (100 on level ground, 0 at tipping), tilt margins in degrees.
#[derive(Debug, Parser)]
#[command(name = "tipover", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Check(commands::check::Args),
    Circle(commands::circle::Args),
    Dynamic(commands::dynamic::Args),
    ImuSim(commands::imu_sim::Args),
    Monitor(commands::monitor::Args),
    Paper(commands::paper::Args),
    Path(commands::path::Args),
    Platform(commands::platform::Args),
    Plot(commands::plot::Args),
    Report(commands::report::Args),
    Riskmap(commands::riskmap::Args),
    Tilt(commands::tilt::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check(a) => match commands::check::run(a) {
            Ok(true) => return ExitCode::from(1),
            Ok(false) => Ok(()),
            Err(e) => Err(e),
        },
        Command::Circle(a) => commands::circle::run(a),
        Command::Dynamic(a) => commands::dynamic::run(a),
        Command::ImuSim(a) => commands::imu_sim::run(a),
        Command::Monitor(a) => commands::monitor::run(a),
        Command::Paper(a) => commands::paper::run(a),
        Command::Plot(a) => commands::plot::run(a),
        Command::Report(a) => commands::report::run(a),
        Command::Riskmap(a) => commands::riskmap::run(a),
        Command::Path(a) => match commands::path::run(a) {
            Ok(true) => return ExitCode::from(1),
            Ok(false) => Ok(()),
            Err(e) => Err(e),
        },
        Command::Tilt(a) => commands::tilt::run(a),
        Command::Platform(a) => commands::platform::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if output::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
