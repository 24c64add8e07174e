//! The figure and report commands, run as a user runs them: files are
//! written where asked, PNGs decode to the expected size, SVGs and the HTML
//! report parse and hold what they should, and bad input ends with exit code 2
//! and a message rather than a panic.

use std::path::{Path, PathBuf};

mod common;
use common::{stderr, tipover};

/// An empty folder of its own for each test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    (info.width, info.height)
}

/// Polylines of more than two points (curves, not axes or ticks), and polygons.
fn svg_counts(path: &Path) -> (usize, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let curves = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count()
                > 2
        })
        .count();
    let polygons = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .count();
    (curves, polygons)
}

#[test]
fn paper_figures_are_all_written_and_readable() {
    let dir = scratch("paper-figures");
    let o = tipover(&["paper", "--figures", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The table still goes to stdout.
    assert!(String::from_utf8_lossy(&o.stdout).contains("Table 4"));
    let mut n = 0;
    for tractor in ["articulated", "conventional"] {
        for mode in ["paper", "physical"] {
            for (fig, size) in [
                ("fig3", (900, 900)),
                ("fig4", (1000, 650)),
                ("fig5", (1000, 650)),
            ] {
                let stem = dir.join(format!("{fig}-{tractor}-{mode}"));
                assert_eq!(
                    png_size(&stem.with_extension("png")),
                    size,
                    "{}",
                    stem.display()
                );
                let (curves, polygons) = svg_counts(&stem.with_extension("svg"));
                match fig {
                    // Twelve support polygons, one every 30 degrees.
                    "fig3" => assert_eq!(polygons, 12),
                    // Five slopes; Table 4's four points (two triangles each)
                    // and the legend's triangle pair.
                    "fig5" => {
                        assert_eq!(curves, 5);
                        assert_eq!(polygons, 2 * 4 + 2);
                    }
                    // At least the 50 and 75 % contours on both sides of the circle.
                    _ => assert!(curves >= 4, "{fig}: {curves} contour lines"),
                }
                n += 2;
            }
        }
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), n);
}

#[test]
fn plot_circle_and_tilt_write_their_figures() {
    let dir = scratch("plot");
    let d = dir.to_str().unwrap();
    let v = "vehicles/mazzetto2013-articulated.toml";
    let o = tipover(&[
        "plot",
        "circle",
        "--vehicle",
        v,
        "--radius",
        "6",
        "--slope",
        "0:30:15",
        "--out-dir",
        d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (curves, _) = svg_counts(&dir.join("mazzetto2013-articulated-curves.svg"));
    assert_eq!(curves, 3);
    assert_eq!(
        png_size(&dir.join("mazzetto2013-articulated-top-view.png")),
        (900, 900)
    );
    let o = tipover(&[
        "plot",
        "tilt",
        "--vehicle",
        v,
        "--out-dir",
        d,
        "--format",
        "svg",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = dir.join("mazzetto2013-articulated-stability-map.svg");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("lateral min") && text.contains("longit. min"));
    assert!(!dir
        .join("mazzetto2013-articulated-stability-map.png")
        .exists());
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let dir = scratch("bad");
    let d = dir.to_str().unwrap();
    let v = "vehicles/mazzetto2013-conventional.toml";
    for (args, says) in [
        (
            vec![
                "plot",
                "circle",
                "--vehicle",
                v,
                "--radius",
                "1",
                "--out-dir",
                d,
            ],
            "minimum turning radius",
        ),
        (
            vec![
                "plot",
                "circle",
                "--vehicle",
                v,
                "--radius",
                "5",
                "--slope",
                "0:80:10",
                "--out-dir",
                d,
            ],
            "at most 8",
        ),
        (
            vec![
                "plot",
                "circle",
                "--vehicle",
                v,
                "--radius",
                "5",
                "--slope",
                "95",
                "--out-dir",
                d,
            ],
            "below 90",
        ),
        (
            vec![
                "plot",
                "circle",
                "--vehicle",
                v,
                "--radius",
                "5",
                "--phi-step",
                "0",
                "--out-dir",
                d,
            ],
            "--phi-step",
        ),
        (
            vec!["plot", "tilt", "--vehicle", "missing.toml", "--out-dir", d],
            "cannot read vehicle file",
        ),
        (
            vec![
                "report",
                "--vehicle",
                v,
                "--radius=-3",
                "--output",
                "/tmp/never.html",
            ],
            "--radius",
        ),
        (
            vec![
                "report",
                "--vehicle",
                v,
                "--compare",
                "missing.toml",
                "--output",
                "/tmp/never.html",
            ],
            "missing.toml",
        ),
        (
            vec!["paper", "--figures", d, "--figure-slope", "90"],
            "--figure-slope",
        ),
    ] {
        let o = tipover(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}");
    }
}

/// Parse a report and return its section ids and the number of inline SVGs.
fn report_parts(path: &Path) -> (Vec<String>, usize, String) {
    let text = std::fs::read_to_string(path).unwrap();
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(&text, opts).unwrap();
    let sections = doc
        .descendants()
        .filter(|n| n.has_tag_name("section"))
        .filter_map(|n| n.attribute("id").map(String::from))
        .collect();
    let svgs = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "svg")
        .count();
    // Nothing fetched from anywhere: no script, no link, no src or href.
    assert!(!doc
        .descendants()
        .any(|n| n.has_tag_name("script") || n.has_tag_name("link")));
    assert!(!doc
        .descendants()
        .any(|n| n.attribute("src").is_some() || n.attribute("href").is_some()));
    (sections, svgs, text)
}

#[test]
fn report_has_every_section_and_compares_two_vehicles() {
    let dir = scratch("report");
    let one = dir.join("one.html");
    let o = tipover(&[
        "report",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--output",
        one.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (sections, svgs, text) = report_parts(&one);
    assert_eq!(sections, ["vehicle", "stability-map", "circle", "minima"]);
    // The stability map, then curves and heatmap.
    assert_eq!(svgs, 3);
    assert!(text.contains("950"), "the mass is shown");
    assert!(text.contains("lateral static overturn angle"));

    let two = dir.join("two.html");
    let o = tipover(&[
        "report",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--compare",
        "vehicles/mazzetto2013-articulated.toml",
        "--output",
        two.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (sections, svgs, text) = report_parts(&two);
    assert_eq!(
        sections,
        ["vehicle", "stability-map", "circle", "minima", "comparison"]
    );
    assert_eq!(svgs, 1 + 2 * 2);
    assert!(
        text.contains("Mazzetto 2013 articulated") && text.contains("Mazzetto 2013 conventional")
    );
    // The articulated tractor's lateral overturn angle (52.1) exceeds the
    // conventional one's (37.0): the difference is positive and marked better.
    assert!(text.contains("better\">+15.1 °"), "lateral difference");
}

/// A report is written for every shipped vehicle, however steep its
/// circle: points where a vehicle tips over or rolls away are results the
/// page names ("no index", and where it starts), never an error that
/// stops the report.
#[test]
fn every_shipped_vehicle_has_a_report() {
    let dir = scratch("report-all");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files: Vec<PathBuf> = ["vehicles", "vehicles/examples"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 7, "{files:?}");
    for f in &files {
        let out = dir.join(f.file_stem().unwrap()).with_extension("html");
        let o = tipover(&[
            "report",
            "--vehicle",
            f.to_str().unwrap(),
            "--output",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}: {}", f.display(), stderr(&o));
        let (sections, _, text) = report_parts(&out);
        assert_eq!(sections, ["vehicle", "stability-map", "circle", "minima"]);
        if f.ends_with("examples/conventional-pivot.toml") {
            // Its axle on stops: past 30 degrees the circle has points with
            // no static equilibrium.
            assert!(text.contains("no index"), "{}", f.display());
            assert!(text.contains("no static equilibrium"), "{}", f.display());
        }
    }
}
