//! A write that fails (a full disk: /dev/full) is an error naming what was
//! being written, the --output file or standard output, with exit code 2:
//! every command that writes results, as riskmap did for its GeoTIFF.

use std::fs::OpenOptions;
use std::process::{Command, Output, Stdio};

mod common;
use common::root;

/// `tipover args`, its standard output to /dev/full.
fn to_full_stdout(args: &[&str], stdin: Option<Vec<u8>>) -> Output {
    let full = OpenOptions::new().write(true).open("/dev/full").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_tipover"))
        .args(args)
        .current_dir(root())
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(full)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(input) = stdin {
        use std::io::Write;
        // The monitor may stop reading at its first failed write.
        let _ = child.stdin.take().unwrap().write_all(&input);
    }
    child.wait_with_output().unwrap()
}

fn tipover(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tipover"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn failed_naming(o: &Output, name: &str, what: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{what}: {err}");
    assert!(
        err.contains(&format!("cannot write {name}")) && err.contains("No space left"),
        "{what}: {err}"
    );
    assert!(!err.contains("panicked"), "{what}: {err}");
}

const CONVENTIONAL: &str = "vehicles/mazzetto2013-conventional.toml";
const PIVOT: &str = "vehicles/examples/conventional-pivot.toml";
const TYRES: &str = "docs/sample-dem/tractor-on-tyres.toml";
const DEM: &str = "docs/sample-dem/hillside.tif";
const PATH: &str = "docs/sample-dem/hillside-path.csv";

fn commands<'a>() -> Vec<(&'static str, Vec<&'a str>)> {
    vec![
        (
            "platform",
            vec!["platform", "--vehicle", PIVOT, "--tilt", "0:40:5"],
        ),
        (
            "path",
            vec!["path", "--vehicle", TYRES, "--dem", DEM, "--path", PATH],
        ),
        (
            "circle",
            vec![
                "circle",
                "--vehicle",
                CONVENTIONAL,
                "--radius",
                "5",
                "--slope",
                "0:40:10",
                "--phi",
                "0:330:30",
            ],
        ),
        ("tilt", vec!["tilt", "--vehicle", CONVENTIONAL]),
    ]
}

#[test]
fn an_output_file_that_cannot_be_written_is_named() {
    for (what, mut args) in commands() {
        args.extend(["--output", "/dev/full"]);
        failed_naming(&tipover(&args), "/dev/full", what);
    }
}

#[test]
fn a_full_standard_output_is_named() {
    let map = std::env::temp_dir().join(format!("tipover-write-errors-{}.tif", std::process::id()));
    let mut all = commands();
    all.extend([
        ("paper", vec!["paper"]),
        (
            "imu-sim",
            vec!["imu-sim", "--vehicle", CONVENTIONAL, "--scenario", "tilt"],
        ),
        (
            "riskmap",
            vec![
                "riskmap",
                "--vehicle",
                CONVENTIONAL,
                "--dem",
                DEM,
                "--output",
                map.to_str().unwrap(),
                "--headings",
                "2",
            ],
        ),
    ]);
    for (what, args) in all {
        failed_naming(&to_full_stdout(&args, None), "standard output", what);
    }
    let trace = tipover(&["imu-sim", "--vehicle", CONVENTIONAL, "--scenario", "tilt"]);
    assert!(trace.status.success());
    let o = to_full_stdout(&["monitor", "--vehicle", CONVENTIONAL], Some(trace.stdout));
    failed_naming(&o, "standard output", "monitor");
}
