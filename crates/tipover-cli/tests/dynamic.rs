//! End-to-end tests of `tipover dynamic`, `tipover dynamic critical` and
//! `tipover plot dynamic`: the documented outputs, the IMU file read by
//! `tipover monitor`, the errors naming their flags.

use std::path::PathBuf;

mod common;
use common::{text, tipover};

const V: &str = "vehicles/examples/conventional-pivot-dynamic.toml";

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("dynamic");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn roll_summary_has_the_documented_fields() {
    let o = tipover(&[
        "dynamic",
        "--vehicle",
        V,
        "--scenario",
        "roll",
        "--summary",
        "json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    for key in [
        "min_roll_deg",
        "max_roll_deg",
        "max_world_roll_deg",
        "overturn",
        "t_overturn_s",
        "t_first_unload_s",
        "roll_frequency_hz",
        "roll_damping_ratio",
        "lift_left",
        "lift_right",
        "joint_min_deg",
        "joint_max_deg",
        "time_on_stops_s",
        "max_stop_torque_n_m",
        "step",
    ] {
        assert!(v.get(key).is_some(), "{key} missing: {v}");
    }
    assert_eq!(v["overturn"], false);
    let f = v["roll_frequency_hz"].as_f64().unwrap();
    let z = v["roll_damping_ratio"].as_f64().unwrap();
    assert!(
        (1.3..1.8).contains(&f) && (0.1..0.3).contains(&z),
        "{f} {z}"
    );
    // The example gives every field: no notes.
    assert!(v["notes"].as_array().unwrap().is_empty());
    assert!(text(&o.stderr).is_empty(), "{}", text(&o.stderr));
}

#[test]
fn a_drop_writes_its_time_series_and_an_imu_file_the_monitor_reads() {
    let ts = scratch("drop.csv");
    let imu = scratch("drop-imu.csv");
    let o = tipover(&[
        "dynamic",
        "--vehicle",
        V,
        "--scenario",
        "drop",
        "--slope",
        "10",
        "--height",
        "0.08",
        "--side",
        "right",
        "--output",
        ts.to_str().unwrap(),
        "--imu-out",
        imu.to_str().unwrap(),
        "--rate-hz",
        "100",
        "--summary",
        "csv",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let summary = text(&o.stdout);
    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(header.len() > 20 && header.len() <= row.len());
    let series = std::fs::read_to_string(&ts).unwrap();
    let mut rows = series.lines();
    let cols = rows.next().unwrap().split(',').count();
    let times: Vec<f64> = rows
        .map(|r| {
            assert_eq!(r.split(',').count(), cols, "{r}");
            r.split(',').next().unwrap().parse().unwrap()
        })
        .collect();
    // The slope ramped in from -3.5 s, then the scenario to 4.5 s or the
    // overturn, at 100 Hz.
    assert!((times[0] + 3.5).abs() < 1e-9);
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    assert!(times.len() > 300);
    let imu_text = std::fs::read_to_string(&imu).unwrap();
    assert!(imu_text.starts_with("t_s,ax,ay,az,gx,gy,gz,speed_m_s\n"));
    let o = tipover(&[
        "monitor",
        "--vehicle",
        V,
        "--input",
        imu.to_str().unwrap(),
        "--rate-hz",
        "100",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert_eq!(
        out.lines().count(),
        times.len() + 1,
        "one line per sample and a header"
    );
    assert!(out.contains("caution") || out.contains("danger"), "{out}");
}

#[test]
fn critical_heights_of_several_slopes_at_once() {
    let o = tipover(&[
        "dynamic",
        "critical",
        "--vehicle",
        V,
        "--scenario",
        "bump",
        "--slope",
        "5:10:5",
        "--speed",
        "4",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    let mut last = f64::INFINITY;
    for r in rows {
        let (c, lo, hi) = (
            r["critical_m"].as_f64().unwrap(),
            r["lo_m"].as_f64().unwrap(),
            r["hi_m"].as_f64().unwrap(),
        );
        assert!(lo < c && c < hi && hi - lo <= 0.002 + 1e-9, "{r}");
        // A steeper slope needs a lower bump.
        assert!(c < last);
        last = c;
    }
}

#[test]
fn bad_flags_are_named() {
    for (args, flag) in [
        (
            vec!["--scenario", "drop", "--height", "0.1", "--slope", "75"],
            "--slope",
        ),
        (vec!["--scenario", "drop"], "--height"),
        (
            vec!["--scenario", "bump", "--height", "0.1", "--speed", "50"],
            "--speed",
        ),
        (vec!["--scenario", "roll", "--slope", "5"], "--slope"),
        (
            vec!["--scenario", "drop", "--height", "0.1", "--dt", "0.004"],
            "--dt",
        ),
        (
            vec!["--scenario", "drop", "--height", "0.1", "--duration", "1e9"],
            "--duration",
        ),
        (
            vec!["--scenario", "drop", "--height", "0.1", "--imu-at", "1,2"],
            "--imu-at",
        ),
        (
            vec!["--scenario", "drop", "--height", "0.1", "--rate-hz", "5000"],
            "--rate-hz",
        ),
    ] {
        let mut all = vec!["dynamic", "--vehicle", V];
        all.extend(args.iter());
        let o = tipover(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = text(&o.stderr);
        assert!(e.contains(flag), "{args:?}: {e}");
    }
    let o = tipover(&[
        "dynamic",
        "critical",
        "--vehicle",
        V,
        "--scenario",
        "roll",
        "--slope",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("drop or a bump"));
}

#[test]
fn a_file_without_dynamics_says_what_it_estimated() {
    let o = tipover(&[
        "dynamic",
        "--vehicle",
        "vehicles/examples/conventional-pivot.toml",
        "--scenario",
        "roll",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(
        e.contains("note:") && e.contains("inertia_kg_m2 not given"),
        "{e}"
    );
}

#[test]
fn plot_dynamic_draws_its_figures() {
    let dir = scratch("figures");
    let o = tipover(&[
        "plot",
        "dynamic",
        "--vehicle",
        V,
        "--scenario",
        "drop",
        "--height",
        "0.05",
        "--critical-slope",
        "0:5:5",
        "--out-dir",
        dir.to_str().unwrap(),
        "--format",
        "svg",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for name in ["dynamic-response", "dynamic-loads", "critical-heights"] {
        let p = dir.join(format!("conventional-pivot-dynamic-{name}.svg"));
        let svg = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(svg.contains("<svg"));
    }
}
