//! End-to-end tests of the `tipover` binary: outputs, errors, exit codes.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

mod common;
use common::{root, stderr, stdout, tipover};

#[test]
fn paper_text_table() {
    let o = tipover(&["paper"]);
    assert!(o.status.success(), "{}", stderr(&o));
    insta::assert_snapshot!(stdout(&o));
}

#[test]
fn paper_json_has_the_documented_shape() {
    let o = tipover(&["paper", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let obj = v.as_object().unwrap();
    assert_eq!(obj.keys().collect::<Vec<_>>(), vec!["table4"]);
    let cells = v["table4"].as_array().unwrap();
    assert_eq!(cells.len(), 16);
    let first = &cells[0];
    let mut keys: Vec<&str> = first
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort_unstable();
    let mut documented = [
        "tractor",
        "phi_deg",
        "slope_deg",
        "si_roll",
        "si_roll_physical",
        "published",
    ];
    documented.sort_unstable();
    assert_eq!(keys, documented);
    assert_eq!(first["tractor"], "articulated");
    assert_eq!(first["phi_deg"], 90);
    assert_eq!(first["slope_deg"], 10);
    assert_eq!(first["published"], 89.0);
    for c in cells {
        assert!(c["si_roll"].is_f64() && c["si_roll_physical"].is_f64());
        if c["phi_deg"] == 270 {
            assert!(c["published"].is_null(), "no published value at 270: {c}");
        } else {
            assert!(c["published"].is_f64());
        }
    }
}

#[test]
fn circle_csv_rows_and_columns() {
    let o = tipover(&[
        "circle",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--radius",
        "5",
        "--slope",
        "0:40:10",
        "--phi",
        "0:330:30",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[..4], ["slope_deg", "phi_deg", "si_roll", "si_pitch"]);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 5 * 12);
    for r in &rows {
        assert_eq!(r.len(), header.len());
        if r[0] == "0" {
            assert_eq!(r[2], "100.0000");
            assert_eq!(r[3], "100.0000");
        }
    }
}

/// The columns of a CSV table by name.
fn csv_columns(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn circle_columns_are_the_full_tables_columns_in_the_order_asked() {
    // A rigid vehicle (the batch kernel) and one with a pivoting axle on
    // the statics core, physical and paper index.
    for (vehicle, index) in [
        ("vehicles/mazzetto2013-articulated.toml", "physical"),
        ("vehicles/mazzetto2013-articulated.toml", "paper"),
        ("vehicles/examples/conventional-pivot.toml", "physical"),
    ] {
        let base = [
            "circle",
            "--vehicle",
            vehicle,
            "--radius",
            "5",
            "--slope",
            "0:20:10",
            "--phi",
            "0:300:60",
            "--index",
            index,
            "--friction",
            "0.6",
        ];
        let full = tipover(&base);
        assert!(full.status.success(), "{}", stderr(&full));
        let (header, rows) = csv_columns(&stdout(&full));
        let chosen = [
            "pitch_margin_deg",
            "si_roll",
            "phi_deg",
            "ltr",
            "failure",
            "load_fr_n",
        ];
        let mut args = base.to_vec();
        args.extend([
            "--columns",
            "pitch_margin_deg,si_roll,phi_deg,ltr,failure,load_fr_n",
        ]);
        let some = tipover(&args);
        assert!(some.status.success(), "{}", stderr(&some));
        let (h, r) = csv_columns(&stdout(&some));
        assert_eq!(h, chosen);
        assert_eq!(r.len(), rows.len());
        for (sub, row) in r.iter().zip(&rows) {
            for (k, name) in chosen.iter().enumerate() {
                let i = header.iter().position(|c| c == name).unwrap();
                assert_eq!(sub[k], row[i], "{vehicle} {index} {name}");
            }
        }
    }
}

#[test]
fn circle_bad_columns_are_errors_that_list_the_valid_ones() {
    let run = |cols: &str, format: &str| {
        tipover(&[
            "circle",
            "--vehicle",
            "vehicles/mazzetto2013-conventional.toml",
            "--radius",
            "5",
            "--slope",
            "10",
            "--phi",
            "90",
            "--format",
            format,
            "--columns",
            cols,
        ])
    };
    let o = run("si_roll,si_rol", "csv");
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("unknown column `si_rol`"), "{e}");
    assert!(
        e.contains("slope_deg, phi_deg, si_roll") && e.contains("articulation_deg"),
        "{e}"
    );
    assert!(o.stdout.is_empty());
    let o = run("si_roll,si_roll", "csv");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`si_roll` is given twice"),
        "{}",
        stderr(&o)
    );
    let o = run("si_roll", "json");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("CSV output only"), "{}", stderr(&o));
}

#[test]
fn circle_paper_json_to_a_file() {
    let out = std::env::temp_dir().join(format!("tipover-circle-{}.json", std::process::id()));
    let o = tipover(&[
        "circle",
        "--vehicle",
        "vehicles/mazzetto2013-articulated.toml",
        "--radius",
        "5",
        "--slope",
        "10",
        "--phi",
        "90",
        "--index",
        "paper",
        "--format",
        "json",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).ok();
    assert_eq!(v["index"], "paper");
    let row = &v["rows"][0];
    let si = row["si_roll"].as_f64().unwrap();
    assert!((si - 89.0).abs() <= 1.0, "{si}");
    // The paper construction's articulation: 2 atan(2 l / r).
    let art = row["articulation_deg"].as_f64().unwrap();
    assert!((art - 2.0 * (1.2f64 / 5.0).atan().to_degrees()).abs() < 1e-4);
}

#[test]
fn radius_below_minimum_states_the_minimum() {
    let o = tipover(&[
        "circle",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--radius",
        "1",
        "--slope",
        "10",
        "--phi",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("minimum turning radius of 1.500 m"), "{e}");
}

#[test]
fn bad_vehicle_file_names_file_line_and_field() {
    let dir = std::env::temp_dir().join(format!("tipover-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    let text = std::fs::read_to_string(root().join("vehicles/mazzetto2013-conventional.toml"))
        .unwrap()
        .replace("mass_kg = 950", "mass_kg = -950");
    std::fs::write(&path, &text).unwrap();
    let o = tipover(&["tilt", "--vehicle", path.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    let line = text.lines().position(|l| l.starts_with("mass_kg")).unwrap() + 1;
    assert!(e.contains("bad.toml"), "{e}");
    assert!(e.contains(&format!("line {line}")), "{e}");
    assert!(
        e.contains("`mass_kg` = -950: must be greater than zero"),
        "{e}"
    );
}

#[test]
fn missing_file_and_bad_ranges_exit_2() {
    let o = tipover(&["tilt", "--vehicle", "no/such/file.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no/such/file.toml"));
    let o = tipover(&[
        "circle",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--radius",
        "5",
        "--slope",
        "0:95:5",
        "--phi",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("below 90 degrees"));
    let o = tipover(&[
        "circle",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--radius",
        "5",
        "--slope",
        "0:10:0",
        "--phi",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("step"));
}

#[test]
fn tilt_json_minima() {
    let o = tipover(&[
        "tilt",
        "--vehicle",
        "vehicles/mazzetto2013-articulated.toml",
        "--format",
        "json",
        "--heading-step",
        "15",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["map"].as_array().unwrap().len(), 24);
    // Symmetric tractor, half-width 0.45 m, height 0.35 m: atan(0.45 / 0.35).
    let lat = v["minima"]["lateral"]["overturn_deg"].as_f64().unwrap();
    assert!(
        (lat - (0.45f64 / 0.35).atan().to_degrees()).abs() < 1e-4,
        "{lat}"
    );
    let h = v["minima"]["lateral"]["heading_deg"].as_f64().unwrap();
    assert!((h - 90.0).abs() < 1e-6 || (h - 270.0).abs() < 1e-6, "{h}");
}

#[test]
fn every_help_states_units() {
    for cmd in ["circle", "paper", "tilt"] {
        let o = tipover(&[cmd, "--help"]);
        assert!(o.status.success());
        let h = stdout(&o);
        assert!(h.contains("degrees"), "{cmd} --help: {h}");
        if cmd != "paper" {
            assert!(
                h.contains("TOML"),
                "{cmd} --help names the vehicle file format"
            );
        }
    }
    let h = stdout(&tipover(&["circle", "--help"]));
    assert!(h.contains("metres") && h.contains("percent"));
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tipover"))
        .args([
            "circle",
            "--vehicle",
            "vehicles/mazzetto2013-conventional.toml",
            "--radius",
            "5",
            "--slope",
            "0:80:0.01",
            "--phi",
            "0:359:1",
        ])
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // The reader is dropped here: the pipe closes while tipover still writes.
    let out = child.wait_with_output().unwrap();
    assert!(first.starts_with("slope_deg,"));
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

// Hostile input (issue 9, items 8 to 12): every refusal exits 2 with a
// message that names the file and field or the flag and the limit; nothing
// panics (exit 101), aborts, or prints NaN, infinity or negative zero.

/// A scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tipover-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A shipped vehicle file with each `(key line start, replacement line)` applied.
fn edited(dir: &std::path::Path, shipped: &str, edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(root().join("vehicles").join(shipped)).unwrap();
    for (start, line) in edits {
        // A start ending in a newline is a whole line.
        let old = match start.strip_suffix('\n') {
            Some(whole) => format!("{whole}\n"),
            None => text
                .lines()
                .find(|l| l.starts_with(start))
                .unwrap_or_else(|| panic!("no line `{start}` in {shipped}"))
                .to_string(),
        };
        assert!(text.contains(&old), "no `{old}` in {shipped}");
        text = text.replacen(&old, line, 1);
    }
    let path = dir.join(shipped.replace('/', "-"));
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

/// Exit 2 (an error, not a panic) and stderr naming each of `words`.
fn refused(o: &Output, words: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for w in words {
        assert!(e.contains(w), "`{w}` not in: {e}");
    }
}

/// No field of a CSV or JSON output is NaN, infinite or negative zero.
fn all_numbers_clean(text: &str) {
    for field in text.split([',', '\n', ' ', ':']) {
        let f = field.trim().trim_end_matches(',');
        let lower = f.to_ascii_lowercase();
        assert!(
            !(lower == "nan" || lower.contains("inf") && lower.parse::<f64>().is_ok()),
            "not finite: {f}"
        );
        if let Some(rest) = f.strip_prefix('-') {
            assert!(
                !(rest.parse::<f64>().is_ok() && rest.bytes().all(|b| b == b'0' || b == b'.')),
                "negative zero: {f}"
            );
        }
    }
}

#[test]
fn item8_a_centre_of_gravity_on_the_edge_does_not_panic() {
    let dir = scratch("edge");
    let v = edited(
        &dir,
        "mazzetto2013-conventional.toml",
        &[
            ("mass_kg", "mass_kg = 7"),
            ("left_m", "left_m = 0.4219720619212748"),
        ],
    );
    let o = tipover(&["tilt", "--vehicle", &v]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = edited(
        &dir,
        "mazzetto2013-conventional.toml",
        &[
            ("mass_kg", "mass_kg = 1e-308"),
            ("forward_m", "forward_m = 1e-308"),
        ],
    );
    let o = tipover(&["tilt", "--vehicle", &v]);
    std::fs::remove_dir_all(&dir).ok();
    refused(
        &o,
        &[
            "mazzetto2013-conventional.toml",
            "`mass_kg` = 1e-308",
            "1 g",
        ],
    );
}

#[test]
fn item9_steps_and_grids_have_stated_limits() {
    let v = "vehicles/mazzetto2013-conventional.toml";
    let o = tipover(&["tilt", "--vehicle", v, "--heading-step", "1e-6"]);
    refused(&o, &["--heading-step", "at least 1"]);
    let out = scratch("plots");
    let out = out.to_str().unwrap();
    let o = tipover(&[
        "plot",
        "tilt",
        "--vehicle",
        v,
        "--heading-step",
        "1e-300",
        "--out-dir",
        out,
    ]);
    refused(&o, &["--heading-step 1e-300", "at least 1"]);
    let o = tipover(&[
        "plot",
        "circle",
        "--vehicle",
        v,
        "--radius",
        "5",
        "--phi-step",
        "1e-6",
        "--out-dir",
        out,
    ]);
    refused(&o, &["--phi-step", "at least 0.1"]);
    std::fs::remove_dir_all(out).ok();
    let o = tipover(&[
        "circle",
        "--vehicle",
        v,
        "--radius",
        "5",
        "--slope",
        "0:80:0.008",
        "--phi",
        "0:360:0.036",
    ]);
    refused(&o, &["--slope and --phi", "limit of 10000000 points"]);
    assert!(o.stdout.is_empty(), "nothing written before the check");
    let o = tipover(&[
        "circle",
        "--vehicle",
        v,
        "--radius",
        "5",
        "--slope",
        "0:40:0.1",
        "--phi",
        "0:360:0.1",
        "--format",
        "json",
    ]);
    refused(&o, &["limit of 100000 points for JSON"]);
    for (cmd, limit) in [
        (&["tilt", "--help"][..], "360 headings"),
        (&["circle", "--help"][..], "10000000 points"),
        (&["plot", "circle", "--help"][..], "3601 positions"),
        (&["plot", "tilt", "--help"][..], "360 headings"),
    ] {
        let h = stdout(&tipover(cmd));
        assert!(h.contains(limit), "{cmd:?}: {h}");
        assert!(h.contains("1 MiB"), "{cmd:?}: {h}");
    }
}

#[test]
fn item9_vehicle_files_are_regular_and_small() {
    let o = tipover(&["tilt", "--vehicle", "/dev/zero"]);
    refused(&o, &["/dev/zero", "not a regular file"]);
    let o = tipover(&["tilt", "--vehicle", "vehicles"]);
    refused(&o, &["not a regular file"]);
    let dir = scratch("big");
    let big = dir.join("big.toml");
    std::fs::write(&big, vec![b'#'; (1 << 20) + 1]).unwrap();
    let o = tipover(&["tilt", "--vehicle", big.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).ok();
    refused(&o, &["big.toml", "1048576 bytes (1 MiB)"]);
}

#[test]
fn item10_out_of_range_numbers_are_refused_not_printed_as_inf_or_nan() {
    let v = "vehicles/mazzetto2013-conventional.toml";
    let o = tipover(&[
        "circle",
        "--vehicle",
        v,
        "--radius",
        "5",
        "--slope",
        "10",
        "--phi",
        "0",
        "--accel",
        "1e308",
    ]);
    refused(&o, &["--accel 1e308", "50 m/s^2"]);
    let o = tipover(&[
        "circle",
        "--vehicle",
        v,
        "--radius",
        "1e300",
        "--slope",
        "10",
        "--phi",
        "0",
    ]);
    refused(&o, &["--radius 1e300", "10000"]);
    let dir = scratch("heavy");
    let heavy = edited(
        &dir,
        "mazzetto2013-conventional.toml",
        &[("mass_kg", "mass_kg = 1e308")],
    );
    let o = tipover(&[
        "circle",
        "--vehicle",
        &heavy,
        "--radius",
        "5",
        "--slope",
        "10",
        "--phi",
        "0",
    ]);
    std::fs::remove_dir_all(&dir).ok();
    refused(&o, &["`mass_kg` = 1e308", "1000000 kg"]);
}

#[test]
fn item10_no_negative_zero_nan_or_infinity_in_tables() {
    for v in [
        "vehicles/mazzetto2013-conventional.toml",
        "vehicles/mazzetto2013-articulated.toml",
        "vehicles/examples/articulated-oscillating.toml",
        "vehicles/examples/conventional-at-work.toml",
    ] {
        for format in ["csv", "json"] {
            let o = tipover(&[
                "circle",
                "--vehicle",
                v,
                "--radius",
                "8",
                "--slope",
                "0:20:10",
                "--phi",
                "0:360:15",
                "--format",
                format,
            ]);
            assert!(o.status.success(), "{v}: {}", stderr(&o));
            all_numbers_clean(&stdout(&o));
        }
        let o = tipover(&["tilt", "--vehicle", v, "--format", "csv"]);
        assert!(o.status.success(), "{v}: {}", stderr(&o));
        all_numbers_clean(&stdout(&o));
    }
}

#[test]
fn item11_subnormal_geometry_is_refused_by_field() {
    let dir = scratch("subnormal");
    let v = edited(
        &dir,
        "mazzetto2013-articulated.toml",
        &[("joint_to_axle_m", "joint_to_axle_m = 2.2e-322")],
    );
    let o = tipover(&[
        "circle",
        "--vehicle",
        &v,
        "--radius",
        "5",
        "--slope",
        "0",
        "--phi",
        "0",
    ]);
    refused(&o, &["front.joint_to_axle_m", "1 mm"]);
    let v = edited(
        &dir,
        "examples/conventional-at-work.toml",
        &[("height_m = 0.6\n", "height_m = 1e-308\n")],
    );
    let o = tipover(&["tilt", "--vehicle", &v]);
    std::fs::remove_dir_all(&dir).ok();
    refused(&o, &["tank[0].height_m", "1 mm"]);
}

#[test]
fn item12_messages_name_the_file_and_field_or_the_flag() {
    let dir = scratch("joint");
    let v = edited(
        &dir,
        "examples/articulated-oscillating.toml",
        &[("height_m = 0.30", "height_m = 2.0")],
    );
    // On the statics core a roll joint 2 m high is no error: the core
    // finds how the halves tip (the old construction had no front or rear
    // edge left and failed without naming the field).
    let o = tipover(&["tilt", "--vehicle", &v, "--heading-step", "30"]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("lateral      minimum:"), "{text}");
    let o = tipover(&[
        "circle",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--radius",
        "5",
        "--slope",
        "10",
        "--phi",
        "0",
        "--speed",
        "1e200",
    ]);
    refused(&o, &["--speed 1e200", "50 m/s"]);
}

#[test]
fn platform_prints_loads_events_and_the_overturn() {
    let o = tipover(&[
        "platform",
        "--vehicle",
        "vehicles/examples/conventional-pivot.toml",
        "--tilt",
        "0:40:10",
        "--rotation",
        "120",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let steps = v["steps"].as_array().unwrap();
    // The continuation stops at the overturn (about 35.6 degrees).
    assert_eq!(steps.len(), 4);
    // Level: the lever rule, 950 kg with the centre of gravity 0.8 of 1.2 m forward.
    let level: Vec<f64> = steps[0]["loads_n"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let w = 950.0 * 9.80665;
    assert!(
        (level[0] + level[1] - w / 3.0).abs() < 1e-3 * w,
        "{level:?}"
    );
    let events: Vec<&str> = v["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["event"].as_str().unwrap())
        .collect();
    assert!(
        events.contains(&"lift") && events.contains(&"stop"),
        "{events:?}"
    );
    assert_eq!(v["outcome"], "tip");
    let tip = v["overturn_deg"].as_f64().unwrap();
    assert!((tip - 35.64).abs() < 0.05, "{tip}");
    // Plates out of range are refused, naming the flag.
    let o = tipover(&[
        "platform",
        "--vehicle",
        "vehicles/examples/conventional-pivot.toml",
        "--tilt",
        "0:10:5",
        "--plates",
        "0,0,5,0",
    ]);
    refused(&o, &["--plates", "plate 2"]);
}

#[test]
fn imu_sim_sizes_have_stated_limits() {
    let v = "vehicles/mazzetto2013-articulated.toml";
    let o = tipover(&[
        "imu-sim",
        "--vehicle",
        v,
        "--scenario",
        "tilt",
        "--duration-s",
        "1e9",
    ]);
    refused(&o, &["--duration-s", "36000"]);
    let o = tipover(&[
        "imu-sim",
        "--vehicle",
        v,
        "--scenario",
        "tilt",
        "--rate-hz",
        "1e9",
    ]);
    refused(&o, &["--rate-hz", "10000"]);
    let o = tipover(&[
        "imu-sim",
        "--vehicle",
        v,
        "--scenario",
        "tilt",
        "--rate-hz",
        "10000",
        "--duration-s",
        "20000",
    ]);
    refused(&o, &["10000000 samples"]);
    let h = stdout(&tipover(&["imu-sim", "--help"]));
    assert!(
        h.contains("at most 36000") && h.contains("from 1 to 10000"),
        "{h}"
    );
}

/// Points past the tractor's limits are rows, not warnings: on 40 degrees
/// the conventional tractor stands on its front wheels alone at phi 36.7
/// (rear loads 0), so no braked wheel can hold it along its heading: its
/// friction demand is infinite ("inf"), and the sweep exits 0 with every
/// row (it once dropped such points as "not a finite number", exit 2).
#[test]
fn circle_points_past_the_limits_are_rows() {
    let o = tipover(&[
        "circle",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--radius",
        "5",
        "--slope",
        "40",
        "--phi",
        "30:40:0.1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 101);
    let r = rows.iter().find(|r| r[1] == "36.7").unwrap();
    assert_eq!(r[col("friction_demand")], "inf");
    assert_eq!(r[col("load_rl_n")], "0.0");
    assert_eq!(r[col("load_rr_n")], "0.0");
}
