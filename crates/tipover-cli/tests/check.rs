//! End-to-end tests of `tipover check`: the two commands given exactly, the
//! agreement of `check lateral` with `tipover platform`, errors naming the
//! field and the procedure, and the report page.

use std::process::Output;

use serde_json::Value;

mod common;
use common::{root, tipover};

fn json(o: &Output) -> Value {
    assert!(
        o.status.code().is_some_and(|c| c == 0 || c == 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

const EXAMPLE: &str = "vehicles/examples/narrow-track-check.toml";

#[test]
fn cog_from_flags_prints_the_documented_fields() {
    // A 2 m wheelbase, 8000 N front and 12000 N rear level, front raised
    // 0.3 m: the rear carries 12600 N. By hand: forward = L F / W = 0.8 m;
    // h = r + L (R2 - R) / (W tan theta), sin theta = 0.3 / 2.
    let o = tipover(&[
        "check",
        "cog",
        "--wheelbase-m",
        "2.0",
        "--level-front-n",
        "8000",
        "--level-rear-n",
        "12000",
        "--raised-front-m",
        "0.3",
        "--raised-rear-n",
        "12600",
        "--loaded-radius-m",
        "0.6",
        "--scale-resolution-n",
        "10",
        "--format",
        "json",
    ]);
    let v = json(&o);
    let theta = (0.3f64 / 2.0).asin();
    let h = 0.6 + 2.0 * 600.0 / (20_000.0 * theta.tan());
    assert!((v["forward_m"].as_f64().unwrap() - 0.8).abs() < 1e-6, "{v}");
    assert!((v["height_m"].as_f64().unwrap() - h).abs() < 1e-6, "{v}");
    // By hand: the readings' sd is 10 / sqrt(12) N; the height moves by
    // L / (W tan theta) per newton of R2 - R and by (h - r) / W per newton
    // of the weight.
    let (k, c, s) = (2.0 / (20_000.0 * theta.tan()), h - 0.6, 10.0 / 12f64.sqrt());
    let sd = s * (k * k + (k + c / 20_000.0).powi(2) + (c / 20_000.0).powi(2)).sqrt();
    assert!(
        (v["height_sd_m"].as_f64().unwrap() / sd - 1.0).abs() < 1e-3,
        "{v} {sd}"
    );
    assert!(v["clause"].as_str().unwrap().contains("clause 4"));
}

#[test]
fn cog_from_wheel_loads_gives_the_lateral_position() {
    let o = tipover(&[
        "check",
        "cog",
        "--wheelbase-m",
        "2.0",
        "--level-wheels-n",
        "6500,5500,4200,3800",
        "--front-track-m",
        "1.0",
        "--rear-track-m",
        "1.2",
        "--raised-front-m",
        "0.3",
        "--raised-rear-n",
        "12600",
        "--loaded-radius-m",
        "0.6",
        "--format",
        "json",
    ]);
    let v = json(&o);
    // By hand: ((6500 - 5500) 1.2 / 2 + (4200 - 3800) 1.0 / 2) / 20000, and
    // the axles' sums as with the axle loads: forward = L F / W.
    let left = (1000.0 * 0.6 + 400.0 * 0.5) / 20_000.0;
    assert!((v["left_m"].as_f64().unwrap() - left).abs() < 1e-6, "{v}");
    assert!((v["forward_m"].as_f64().unwrap() - 0.8).abs() < 1e-6, "{v}");
    // Three loads are not four: the flag is named.
    let o = tipover(&[
        "check",
        "cog",
        "--wheelbase-m",
        "2.0",
        "--level-wheels-n",
        "6500,5500,4200",
        "--front-track-m",
        "1.0",
        "--rear-track-m",
        "1.2",
        "--raised-front-m",
        "0.3",
        "--raised-rear-n",
        "12600",
        "--loaded-radius-m",
        "0.6",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--level-wheels-n: four loads are needed"),
        "{err}"
    );
}

#[test]
fn cog_warns_when_the_lift_is_too_small_for_the_scale() {
    let o = tipover(&[
        "check",
        "cog",
        "--wheelbase-m",
        "2.0",
        "--level-front-n",
        "8000",
        "--level-rear-n",
        "12000",
        "--raised-front-m",
        "0.05",
        "--raised-rear-n",
        "12100",
        "--loaded-radius-m",
        "0.6",
        "--scale-resolution-n",
        "50",
    ]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("the lift is too small for the scale") && err.contains("1 / tan"),
        "{err}"
    );
}

#[test]
fn cog_from_a_measurement_file_writes_the_vehicle() {
    let dir = std::env::temp_dir().join(format!("tipover-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
    let bare = &text[..text.find("# The masses the ballast check reads").unwrap()];
    let template = dir.join("bare.toml");
    std::fs::write(&template, bare).unwrap();
    let out = dir.join("weighed.toml");
    let o = tipover(&[
        "check",
        "cog",
        "--measure",
        "docs/check/axle-weighing.toml",
        "--vehicle",
        template.to_str().unwrap(),
        "--vehicle-out",
        out.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let v = json(&o);
    let f = tipover::file::parse_vehicle(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let tipover::vehicle::Vehicle::Conventional(c) = f.vehicle else {
        panic!()
    };
    assert!((c.spec().cg.height_m - v["height_m"].as_f64().unwrap()).abs() < 1e-4);
    assert!((c.spec().cg.forward_m - v["forward_m"].as_f64().unwrap()).abs() < 1e-4);
    // The weighing's loads were made from the file's centre of gravity and
    // rounded to the 10 N scale: it comes back within a few of its sd.
    assert!(
        (v["height_m"].as_f64().unwrap() - 0.75).abs() < 3.0 * v["height_sd_m"].as_f64().unwrap(),
        "{v}"
    );
    // The check data survive.
    assert_eq!(f.check.roll_inertia_kg_m2, Some(380.0));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ballast_from_flags_prints_the_documented_fields() {
    let o = tipover(&[
        "check",
        "ballast",
        "--vehicle",
        EXAMPLE,
        "--rear-mass-kg",
        "900",
        "--rear-distance-m",
        "1.2",
        "--front-ballast-distance-m",
        "0.6",
        "--format",
        "json",
    ]);
    let v = json(&o);
    // By hand from the file: T_L 1800 kg, T_V = 1800 x 0.75 / 1.9, b 1.9;
    // its front ballast (150 kg, 0.55 m ahead) sets a; an operator of 75 kg
    // 0.2 m ahead of the rear axle is carried.
    let (tl, b) = (1800.0, 1.9);
    let tv = tl * 0.75 / b;
    let share = ((tv * b - 900.0 * 1.2) / b + 75.0 * 0.2 / b) / (tl + 900.0 + 75.0);
    let least = (900.0 * 1.2 - tv * b + 0.2 * tl * b) / (0.55 + b);
    assert!(
        (v["front_axle_share"].as_f64().unwrap() - share).abs() < 1e-6,
        "{v}"
    );
    assert!(
        (v["min_front_ballast_kg"].as_f64().unwrap() - least).abs() < 1e-3,
        "{v}"
    );
    assert_eq!(v["checks"].as_array().unwrap().len(), 7);
}

#[test]
fn lateral_agrees_with_tipover_platform() {
    for vehicle in [EXAMPLE, "vehicles/examples/conventional-pivot.toml"] {
        let check = json(&tipover(&[
            "check",
            "lateral",
            "--vehicle",
            vehicle,
            "--tyre-stiffness",
            "none",
            "--format",
            "json",
        ]));
        for (side, rotation) in [(0, "90"), (1, "-90")] {
            let p = json(&tipover(&[
                "platform",
                "--vehicle",
                vehicle,
                "--rotation",
                rotation,
                "--tilt",
                "0",
                "--format",
                "json",
            ]));
            let a = check["sides"][side]["platform"]["angle_deg"]
                .as_f64()
                .unwrap();
            let b = p["overturn_deg"].as_f64().unwrap();
            assert!(
                (a - b).abs() < 1e-3,
                "{vehicle} {rotation}: {a} against {b}"
            );
        }
    }
}

#[test]
fn rolling_names_the_missing_field_and_the_procedure() {
    let o = tipover(&[
        "check",
        "rolling",
        "--vehicle",
        "vehicles/examples/conventional-pivot.toml",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("check.roll_inertia_kg_m2") && err.contains("non-continuous rolling"),
        "{err}"
    );
    let o = tipover(&[
        "check",
        "rolling",
        "--vehicle",
        EXAMPLE,
        "--restitution",
        "1.5",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("restitution"));
}

#[test]
fn rolling_of_the_example_stops_and_a_low_structure_rolls_on() {
    let v = json(&tipover(&[
        "check",
        "rolling",
        "--vehicle",
        EXAMPLE,
        "--format",
        "json",
    ]));
    assert_eq!(v["verdict"], "pass");
    for s in v["sides"].as_array().unwrap() {
        assert_eq!(s["rolling"], "non-continuous");
        assert!(s["energy_margin_j"].as_f64().unwrap() > 0.0);
        assert!(!s["impacts"].as_array().unwrap().is_empty());
    }
    let text = std::fs::read_to_string(root().join(EXAMPLE))
        .unwrap()
        .replace("height_m = 2.25", "height_m = 1.70");
    let path = std::env::temp_dir().join(format!("tipover-low-rops-{}.toml", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let o = tipover(&[
        "check",
        "rolling",
        "--vehicle",
        path.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(1), "a continuous roll is a fail");
    assert_eq!(json(&o)["sides"][0]["rolling"], "continuous");
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn all_writes_one_page_with_every_procedure() {
    let out = std::env::temp_dir().join(format!("tipover-check-all-{}.html", std::process::id()));
    let o = tipover(&[
        "check",
        "all",
        "--vehicle",
        EXAMPLE,
        "--measure",
        "docs/check/axle-weighing.toml",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let page = std::fs::read_to_string(&out).unwrap();
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(&page, opts).unwrap();
    let ids: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("section"))
        .filter_map(|n| n.attribute("id"))
        .collect();
    assert_eq!(ids, ["cog", "ballast", "lateral", "rolling"]);
    for needle in [
        "verdict: pass",
        "OECD Standard Code 6",
        "ISO 16231-2",
        "height_sd_m",
    ] {
        assert!(page.contains(needle), "{needle}");
    }
    // A vehicle without the rolling data still gets its page, the missing
    // field named there.
    let o = tipover(&[
        "check",
        "all",
        "--vehicle",
        "vehicles/examples/conventional-pivot.toml",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.code().is_some_and(|c| c <= 1));
    let page = std::fs::read_to_string(&out).unwrap();
    assert!(page.contains("check.roll_inertia_kg_m2") && page.contains("not-run"));
    std::fs::remove_file(&out).unwrap();
}
