//! End-to-end tests of `tipover path` and `tipover riskmap` on DEMs made
//! here (ESRI ASCII grids) and, with GDAL, GeoTIFFs read back by gdalinfo.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{root, text, tipover};

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tipover-cli-terrain-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A plane rising north at `slope_deg`, 41 x 41 cells of 0.5 m, lower-left
/// corner at (1000, 2000).
fn plane_asc(dir: &Path, name: &str, slope_deg: f64) -> PathBuf {
    let t = slope_deg.to_radians().tan();
    let mut s = String::from("ncols 41\nnrows 41\nxllcorner 1000\nyllcorner 2000\ncellsize 0.5\n");
    for r in 0..41 {
        let y = (40 - r) as f64 * 0.5 + 0.25;
        let row: Vec<String> = (0..41).map(|_| format!("{:.9}", t * y)).collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

fn column(csv: &str, name: &str) -> Vec<Option<f64>> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().ok())
        .collect()
}

#[test]
fn a_path_on_a_plane_dem_reaches_zero_margin_at_tilts_overturn_angle() {
    // tilt's map at the four headings where the in-plane heading and the
    // heading seen from above coincide.
    let o = tipover(&[
        "tilt",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--heading-step",
        "90",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let d = tmp("tilt");
    for p in v["map"].as_array().unwrap() {
        let heading = p["heading_deg"].as_f64().unwrap();
        let overturn = p["overturn_deg"].as_f64().unwrap();
        // Uphill is north; heading from uphill anticlockwise: the nose
        // points at (-sin h, cos h).
        let (dx, dy) = (-heading.to_radians().sin(), heading.to_radians().cos());
        let path = d.join(format!("p{heading}.csv"));
        let (cx, cy) = (1010.25, 2010.25);
        std::fs::write(
            &path,
            format!(
                "x,y\n{},{}\n{cx},{cy}\n{},{}\n",
                cx - 0.5 * dx,
                cy - 0.5 * dy,
                cx + 0.5 * dx,
                cy + 0.5 * dy
            ),
        )
        .unwrap();
        for (slope, sign) in [(overturn, 0.0), (overturn - 1.0, 1.0)] {
            let dem = plane_asc(&d, &format!("plane{heading}-{slope}.asc"), slope);
            let o = tipover(&[
                "path",
                "--vehicle",
                "vehicles/mazzetto2013-conventional.toml",
                "--dem",
                dem.to_str().unwrap(),
                "--path",
                path.to_str().unwrap(),
            ]);
            let csv = text(&o.stdout);
            let roll = column(&csv, "roll_margin_deg")[1].unwrap();
            let pitch = column(&csv, "pitch_margin_deg")[1].unwrap();
            let m = roll.min(pitch);
            if sign == 0.0 {
                // Printed to 0.001 degree; the f32 heights tilt the plane by
                // under 1e-5 rad (6e-4 degree).
                assert!(
                    m.abs() <= 0.002,
                    "heading {heading}: margin {m} at tilt's {overturn}"
                );
                assert_eq!(
                    o.status.code(),
                    Some(1),
                    "a zero margin is a danger: exit 1"
                );
            } else {
                assert!(m > 0.5, "heading {heading}: margin {m} a degree below");
            }
            let slope_col = column(&csv, "slope_deg")[1].unwrap();
            assert!((slope_col - slope).abs() < 1e-3, "{slope_col} {slope}");
        }
    }
}

#[test]
fn path_outputs_geojson_json_and_a_profile() {
    let d = tmp("outputs");
    let dem = plane_asc(&d, "p.asc", 10.0);
    let path = d.join("p.csv");
    let mut s = String::from("x,y,speed_m_s\n");
    for k in 0..12 {
        s.push_str(&format!("{},2010,1.5\n", 1004.0 + k as f64));
    }
    std::fs::write(&path, s).unwrap();
    let (gj, png, js) = (d.join("p.geojson"), d.join("p.png"), d.join("p.json"));
    let o = tipover(&[
        "path",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--dem",
        dem.to_str().unwrap(),
        "--path",
        path.to_str().unwrap(),
        "--format",
        "json",
        "--output",
        js.to_str().unwrap(),
        "--geojson",
        gj.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&js).unwrap()).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 12);
    assert!(v["dem_scale"]
        .as_str()
        .unwrap()
        .contains("no CRS given: coordinates taken as metres"));
    // Heading east along the contour of a slope rising north: left side up.
    let p = &v["points"][5];
    assert!(
        (p["cross_slope_deg"].as_f64().unwrap() - 10.0).abs() < 1e-3,
        "{p}"
    );
    assert!((p["bearing_deg"].as_f64().unwrap() - 90.0).abs() < 1e-6);
    let g: serde_json::Value = serde_json::from_slice(&std::fs::read(&gj).unwrap()).unwrap();
    assert_eq!(g["type"], "FeatureCollection");
    let f = g["features"].as_array().unwrap();
    assert_eq!(f.len(), 11);
    assert_eq!(f[0]["geometry"]["type"], "LineString");
    assert_eq!(f[0]["geometry"]["coordinates"][1][0].as_f64(), Some(1005.0));
    assert!(f[0]["properties"]["si_roll"].is_number());
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn bad_terrain_inputs_are_errors_with_exit_code_2() {
    let d = tmp("bad");
    let dem = plane_asc(&d, "ok.asc", 5.0);
    let path = d.join("ok.csv");
    std::fs::write(&path, "x,y\n1005,2010\n1006,2010\n").unwrap();
    let bad_csv = d.join("bad.csv");
    std::fs::write(&bad_csv, "x,y\n1005,2010\n1006,north\n").unwrap();
    let not_tif = d.join("dem.tif");
    std::fs::write(&not_tif, "hello").unwrap();
    let v = "vehicles/mazzetto2013-conventional.toml";
    let (dem_s, path_s) = (dem.to_str().unwrap(), path.to_str().unwrap());
    let out = d.join("r.tif");
    let out_s = out.to_str().unwrap();
    for (args, want) in [
        (
            vec![
                "path",
                "--vehicle",
                v,
                "--dem",
                dem_s,
                "--path",
                bad_csv.to_str().unwrap(),
            ],
            "line 3: y \"north\" is not a number",
        ),
        (
            vec![
                "path",
                "--vehicle",
                v,
                "--dem",
                not_tif.to_str().unwrap(),
                "--path",
                path_s,
            ],
            "dem.tif: not a readable TIFF",
        ),
        (
            vec![
                "path",
                "--vehicle",
                v,
                "--dem",
                "missing.tif",
                "--path",
                path_s,
            ],
            "missing.tif",
        ),
        (
            vec![
                "path",
                "--vehicle",
                v,
                "--dem",
                dem_s,
                "--path",
                path_s,
                "--speed=-1",
            ],
            "--speed -1",
        ),
        (
            vec![
                "path",
                "--vehicle",
                v,
                "--dem",
                dem_s,
                "--path",
                path_s,
                "--danger-si",
                "nan",
            ],
            "--danger-si NaN",
        ),
        (
            vec![
                "riskmap",
                "--vehicle",
                v,
                "--dem",
                dem_s,
                "--output",
                out_s,
                "--headings",
                "0",
            ],
            "headings 0",
        ),
        (
            vec![
                "riskmap",
                "--vehicle",
                v,
                "--dem",
                dem_s,
                "--output",
                out_s,
                "--speed",
                "3",
            ],
            "turning radius",
        ),
        (
            vec![
                "riskmap",
                "--vehicle",
                v,
                "--dem",
                dem_s,
                "--output",
                out_s,
                "--scale-deg",
                "0",
            ],
            "--scale-deg 0",
        ),
    ] {
        let o = tipover(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = text(&o.stderr);
        assert!(e.contains(want), "{args:?}: {e}");
    }
}

#[test]
fn riskmap_writes_a_geotiff_and_a_picture() {
    let d = tmp("riskmap");
    let dem = plane_asc(&d, "r.asc", 12.0);
    let (out, png) = (d.join("r.tif"), d.join("r.png"));
    let o = tipover(&[
        "riskmap",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--dem",
        dem.to_str().unwrap(),
        "--output",
        out.to_str().unwrap(),
        "--headings",
        "12",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(
        s.contains("41 x 41 cells") && s.contains("stand at every heading"),
        "{s}"
    );
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let tif = std::fs::read(&out).unwrap();
    assert_eq!(&tif[..4], b"II*\0");
    let gdal = Command::new("gdalinfo")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !gdal {
        if std::env::var("TIPOVER_REQUIRE_GDAL").as_deref() == Ok("1") {
            panic!("TIPOVER_REQUIRE_GDAL=1 but gdalinfo is not on PATH");
        }
        skip("the gdalinfo part of the risk map's test");
        return;
    }
    let info = Command::new("gdalinfo")
        .arg("-json")
        .arg(&out)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    // The ASCII grid's corner and cell: (1000, 2020.5) and 0.5 m.
    assert_eq!(
        v["geoTransform"],
        serde_json::json!([1000.0, 0.5, 0.0, 2020.5, 0.0, -0.5])
    );
    let bands = v["bands"].as_array().unwrap();
    let names: Vec<&str> = bands
        .iter()
        .map(|b| b["description"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["min_margin_deg", "bearing_deg", "min_si_pct", "status"]
    );
}

#[test]
fn report_adds_the_risk_map_and_the_path_profile() {
    let d = tmp("report");
    let dem = plane_asc(&d, "r.asc", 8.0);
    let path = d.join("r.csv");
    std::fs::write(&path, "x,y\n1005,2010\n1008,2010\n1011,2010\n").unwrap();
    let out = d.join("r.html");
    let o = tipover(&[
        "report",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--dem",
        dem.to_str().unwrap(),
        "--path",
        path.to_str().unwrap(),
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let html = std::fs::read_to_string(&out).unwrap();
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(&html, opts).unwrap();
    let section = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("terrain"))
        .expect("a terrain section");
    let img = section
        .descendants()
        .find(|n| n.has_tag_name("img"))
        .unwrap();
    assert!(img
        .attribute("src")
        .unwrap()
        .starts_with("data:image/png;base64,iVBORw0KGgo"));
    assert!(section.descendants().any(|n| n.tag_name().name() == "svg"));
    let note = section
        .descendants()
        .find(|n| n.has_tag_name("p"))
        .unwrap()
        .text()
        .unwrap();
    assert!(note.contains("41 x 41 cells"), "{note}");
    // --path without --dem is refused by the argument parser.
    let o = tipover(&[
        "report",
        "--vehicle",
        "vehicles/mazzetto2013-conventional.toml",
        "--path",
        "x.csv",
        "--output",
        "y.html",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_sample_paths_geojson_opens_in_gdals_vector_reader() {
    let d = tmp("ogr");
    let gj = d.join("sample.geojson");
    let o = tipover(&[
        "path",
        "--vehicle",
        "docs/sample-dem/tractor-on-tyres.toml",
        "--dem",
        "docs/sample-dem/hillside.tif",
        "--path",
        "docs/sample-dem/hillside-path.csv",
        "--geojson",
        gj.to_str().unwrap(),
    ]);
    // 0, or 1 where the route has a danger interval: not an error.
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        text(&o.stderr)
    );
    let points = text(&o.stdout)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .count()
        - 1;
    let have = Command::new("ogrinfo")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        if std::env::var("TIPOVER_REQUIRE_GDAL").as_deref() == Ok("1") {
            panic!("TIPOVER_REQUIRE_GDAL=1 but ogrinfo is not on PATH");
        }
        skip("the ogrinfo part of the path's test");
        return;
    }
    let info = Command::new("ogrinfo")
        .args(["-so", "-al"])
        .arg(&gj)
        .output()
        .unwrap();
    let s = text(&info.stdout);
    assert!(info.status.success(), "{}", text(&info.stderr));
    assert!(s.contains("Geometry: Line String"), "{s}");
    assert!(s.contains(&format!("Feature Count: {}", points - 1)), "{s}");
    assert!(s.contains("UTM zone 32N"), "{s}");
    assert!(s.contains("si_roll: Real"), "{s}");
}

/// Rigid contacts, and tyres so stiff that they deflect less than half a
/// millimetre, are warned of on terrain (their results on uneven ground
/// are unreliable); a tyre like a real one is not.
#[test]
fn terrain_commands_note_the_stiff_default_of_rigid_tyres() {
    let d = tmp("stiff");
    let dem = plane_asc(&d, "s.asc", 5.0);
    let sprung =
        std::fs::read_to_string(root().join("docs/sample-dem/tractor-on-tyres.toml")).unwrap();
    assert!(sprung.contains("tyre_stiffness_n_m = 200000"));
    // Very stiff tyres of their own (0.12 mm under a quarter of the 950
    // kg) are used as they are: no note.
    let stiff = d.join("stiff.toml");
    std::fs::write(&stiff, sprung.replace("200000", "20000000")).unwrap();
    let stderr = |vehicle: &str| {
        let out = d.join("w.tif");
        let o = tipover(&[
            "riskmap",
            "--vehicle",
            vehicle,
            "--dem",
            dem.to_str().unwrap(),
            "--output",
            out.to_str().unwrap(),
            "--headings",
            "2",
        ]);
        assert!(o.status.success(), "{vehicle}: {}", text(&o.stderr));
        text(&o.stderr)
    };
    assert!(!stderr("docs/sample-dem/tractor-on-tyres.toml").contains("stiff default"));
    assert!(!stderr(stiff.to_str().unwrap()).contains("stiff default"));
    // Rigid tyres: the stiffness that deflects each by 1 mm under a
    // quarter of the weight (MODEL section 10), said with its figure.
    let rigid = stderr("vehicles/mazzetto2013-conventional.toml");
    let k = 950.0 * 9.80665 / 4.0 / 1e-3;
    assert!(
        rigid.contains("note: vehicles/mazzetto2013-conventional.toml: rigid tyre contacts")
            && rigid.contains("stiff default spring, 1 mm under the static load")
            && rigid.contains(&format!("({k:.3e}, {k:.3e}, {k:.3e}, {k:.3e} N/m")),
        "{rigid}"
    );
}

/// Say on the terminal (the harness captures `eprintln!`) that a part of a
/// test did not run for want of GDAL.
fn skip(what: &str) {
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr(),
        "SKIP: {what}: GDAL's command-line tools are not installed (apt-get install -y gdal-bin; CI sets TIPOVER_REQUIRE_GDAL=1)"
    );
}
