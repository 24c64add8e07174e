//! Rasters written by GDAL's command-line tools (Debian's `gdal-bin`), read
//! back by tipover and compared with the source values and with what
//! `gdalinfo -json` says of the georeferencing.
//!
//! Without GDAL these tests say SKIP on the terminal and pass, unless
//! `TIPOVER_REQUIRE_GDAL=1` (as in CI), when they fail.

use std::path::{Path, PathBuf};
use std::process::Command;

use tipover_terrain::dem::{Crs, Dem};
use tipover_terrain::geotiff::{self, ReadOptions};

use crate::common::tmp;

/// True when GDAL's tools are there; otherwise says why the test is
/// skipped, or fails when GDAL is required.
pub fn have_gdal() -> bool {
    let ok = Command::new("gdal_translate")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        if std::env::var("TIPOVER_REQUIRE_GDAL").as_deref() == Ok("1") {
            panic!("TIPOVER_REQUIRE_GDAL=1 but gdal_translate is not on PATH (apt-get install -y gdal-bin)");
        }
        // Straight to the terminal: the test harness captures eprintln!.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIP: a GDAL test passes without running: GDAL's command-line tools are not installed (apt-get install -y gdal-bin; CI sets TIPOVER_REQUIRE_GDAL=1)"
        );
    }
    ok
}

/// Run a GDAL tool; panics with its stderr when it fails.
pub fn run(tool: &str, args: &[&str]) {
    let out = Command::new(tool).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{tool} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

const COLS: usize = 37;
const ROWS: usize = 23;
const NODATA: f64 = -9999.0;

/// The source values: whole numbers (exact in int16), nodata at a few cells.
fn value(c: usize, r: usize) -> Option<f64> {
    if (c == 5 && r == 3) || (c == 36 && r == 22) || (c == 0 && r == 10) {
        return None;
    }
    Some(100.0 + 3.0 * c as f64 - 2.0 * r as f64 + ((c * r) % 7) as f64)
}

/// An ESRI ASCII grid of the source values, lower-left corner (x, y), cell `cell`.
fn source(dir: &Path, x: f64, y: f64, cell: f64) -> PathBuf {
    let mut s = format!(
        "ncols {COLS}\nnrows {ROWS}\nxllcorner {x}\nyllcorner {y}\ncellsize {cell}\nNODATA_value {NODATA}\n"
    );
    for r in 0..ROWS {
        let row: Vec<String> = (0..COLS)
            .map(|c| value(c, r).unwrap_or(NODATA).to_string())
            .collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    let p = dir.join("source.asc");
    std::fs::write(&p, s).unwrap();
    p
}

/// The geotransform GDAL reads: (origin x, step x, origin y, step y) of the
/// outer corner of cell (0, 0).
fn gdal_geotransform(p: &Path) -> [f64; 4] {
    let out = Command::new("gdalinfo")
        .arg("-json")
        .arg(p)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let g = &v["geoTransform"];
    [
        g[0].as_f64().unwrap(),
        g[1].as_f64().unwrap(),
        g[3].as_f64().unwrap(),
        g[5].as_f64().unwrap(),
    ]
}

/// Every cell as the source has it (nodata as nodata, never zero), and the
/// georeferencing as GDAL reads it (tipover keeps cell centres).
fn check(dem: &Dem, p: &Path) {
    assert_eq!((dem.cols(), dem.rows()), (COLS, ROWS), "{}", p.display());
    for r in 0..ROWS {
        for c in 0..COLS {
            assert_eq!(
                dem.height_m(c, r),
                value(c, r),
                "{} cell ({c}, {r})",
                p.display()
            );
        }
    }
    let [x, dx, y, dy] = gdal_geotransform(p);
    let g = &dem.georef;
    assert!((g.dx - dx).abs() < 1e-9 * dx.abs() && (g.dy - dy).abs() < 1e-9 * dy.abs());
    assert!(
        (g.x0 - (x + 0.5 * dx)).abs() < 1e-9 * x.abs().max(1.0),
        "{} x0 {} {}",
        p.display(),
        g.x0,
        x
    );
    assert!(
        (g.y0 - (y + 0.5 * dy)).abs() < 1e-9 * y.abs().max(1.0),
        "{} y0 {} {}",
        p.display(),
        g.y0,
        y
    );
}

#[test]
fn gdal_rasters_in_every_layout_read_back_exactly() {
    if !have_gdal() {
        return;
    }
    let d = tmp("gdal-layouts");
    let src = source(&d, 500_000.0, 5_100_000.0, 2.0);
    let variants: &[(&str, &[&str])] = &[
        ("f32-strips-none.tif", &["-ot", "Float32"]),
        (
            "f32-tiles-lzw.tif",
            &[
                "-ot",
                "Float32",
                "-co",
                "TILED=YES",
                "-co",
                "BLOCKXSIZE=16",
                "-co",
                "BLOCKYSIZE=16",
                "-co",
                "COMPRESS=LZW",
            ],
        ),
        (
            "f32-strips-deflate-fp.tif",
            &[
                "-ot",
                "Float32",
                "-co",
                "COMPRESS=DEFLATE",
                "-co",
                "PREDICTOR=3",
                "-co",
                "BLOCKYSIZE=5",
            ],
        ),
        (
            "f64-tiles-deflate.tif",
            &[
                "-ot",
                "Float64",
                "-co",
                "TILED=YES",
                "-co",
                "BLOCKXSIZE=32",
                "-co",
                "BLOCKYSIZE=16",
                "-co",
                "COMPRESS=DEFLATE",
            ],
        ),
        (
            "f64-strips-lzw-fp.tif",
            &[
                "-ot",
                "Float64",
                "-co",
                "COMPRESS=LZW",
                "-co",
                "PREDICTOR=3",
            ],
        ),
        (
            "i16-tiles-deflate-h.tif",
            &[
                "-ot",
                "Int16",
                "-co",
                "TILED=YES",
                "-co",
                "BLOCKXSIZE=16",
                "-co",
                "BLOCKYSIZE=32",
                "-co",
                "COMPRESS=DEFLATE",
                "-co",
                "PREDICTOR=2",
            ],
        ),
        (
            "i16-strips-packbits.tif",
            &["-ot", "Int16", "-co", "COMPRESS=PACKBITS"],
        ),
    ];
    for (name, opts) in variants {
        let out = d.join(name);
        let mut args: Vec<&str> = vec!["-q", "-a_srs", "EPSG:32632"];
        args.extend_from_slice(opts);
        let (s, o) = (src.to_str().unwrap(), out.to_str().unwrap());
        args.extend([s, o]);
        run("gdal_translate", &args);
        let dem =
            geotiff::read(&out, ReadOptions::DEFAULT).unwrap_or_else(|e| panic!("{name}: {e}"));
        check(&dem, &out);
        assert_eq!(dem.nodata, Some(NODATA));
        assert_eq!(
            dem.georef.crs,
            Crs::Projected {
                epsg: Some(32632),
                unit_m: 1.0
            },
            "{name}"
        );
        assert!(dem.scale_note().contains("EPSG:32632"));
    }
}

#[test]
fn nan_nodata_and_pixel_is_point_from_gdal() {
    if !have_gdal() {
        return;
    }
    let d = tmp("gdal-nan");
    let src = source(&d, 600_000.0, 4_000_000.0, 0.5);
    let (s, nan, point) = (
        src.to_str().unwrap().to_string(),
        d.join("nan.tif"),
        d.join("point.tif"),
    );
    // gdalwarp rewrites the nodata cells as NaN, the new nodata value.
    run(
        "gdalwarp",
        &[
            "-q",
            "-overwrite",
            "-s_srs",
            "EPSG:32633",
            "-dstnodata",
            "nan",
            "-ot",
            "Float32",
            &s,
            nan.to_str().unwrap(),
        ],
    );
    let dem = geotiff::read(&nan, ReadOptions::DEFAULT).unwrap();
    check(&dem, &nan);
    assert!(dem.nodata.is_some_and(f64::is_nan));
    assert_eq!(dem.nodata_cells(), 3);
    // Pixel-is-point: the tiepoint is a cell centre; GDAL still reports
    // the outer corner, which `check` compares.
    run(
        "gdal_translate",
        &[
            "-q",
            "-a_srs",
            "EPSG:32633",
            "-mo",
            "AREA_OR_POINT=Point",
            &s,
            point.to_str().unwrap(),
        ],
    );
    let dem = geotiff::read(&point, ReadOptions::DEFAULT).unwrap();
    check(&dem, &point);
}

#[test]
fn a_geographic_gdal_raster_gets_metres_at_each_row() {
    if !have_gdal() {
        return;
    }
    let d = tmp("gdal-4326");
    let src = source(&d, 11.0, 46.0, 0.0001);
    let out = d.join("wgs84.tif");
    run(
        "gdal_translate",
        &[
            "-q",
            "-a_srs",
            "EPSG:4326",
            "-co",
            "COMPRESS=DEFLATE",
            src.to_str().unwrap(),
            out.to_str().unwrap(),
        ],
    );
    let dem = geotiff::read(&out, ReadOptions::DEFAULT).unwrap();
    check(&dem, &out);
    assert_eq!(dem.georef.crs, Crs::Geographic { epsg: Some(4326) });
    assert!(dem
        .scale_note()
        .contains("converted to metres at each row's latitude on the WGS84 ellipsoid"));
    // Row r's centre is at latitude y0 + r dy; its cells are 1e-4 degree.
    for r in [0.0, 22.0] {
        let (_, lat) = dem.grid_to_crs(0.0, r);
        let (e, n) = tipover_terrain::geodesy::metres_per_degree(lat);
        let (mx, my) = dem.metres_per_cell(r);
        assert!((mx - 1e-4 * e).abs() < 1e-9 && (my + 1e-4 * n).abs() < 1e-9);
        // A sphere of the equator's radius is within 1 % of the
        // ellipsoid's radii of curvature at mid latitudes.
        let k = tipover_terrain::geodesy::WGS84_A_M * std::f64::consts::PI / 180.0 * 1e-4;
        assert!(
            (mx / (k * lat.to_radians().cos()) - 1.0).abs() < 0.01,
            "{mx}"
        );
        assert!((-my / k - 1.0).abs() < 0.01, "{my}");
    }
}

#[test]
fn bad_gdal_rasters_are_clear_errors() {
    if !have_gdal() {
        return;
    }
    let d = tmp("gdal-bad");
    let src = source(&d, 500_000.0, 5_100_000.0, 2.0);
    let s = src.to_str().unwrap();
    let cases: &[(&str, &[&str], &str)] = &[
        (
            "jpeg.tif",
            &[
                "-a_srs",
                "EPSG:32632",
                "-ot",
                "Byte",
                "-scale",
                "-co",
                "COMPRESS=JPEG",
            ],
            "unsupported compression JPEG",
        ),
        (
            "zstd.tif",
            &["-a_srs", "EPSG:32632", "-co", "COMPRESS=ZSTD"],
            "unsupported compression ZSTD",
        ),
        ("nocrs.tif", &[], "missing georeferencing"),
        (
            "baseline.tif",
            &["-a_srs", "EPSG:32632", "-co", "PROFILE=BASELINE"],
            "missing georeferencing",
        ),
        (
            "two.tif",
            &["-a_srs", "EPSG:32632", "-b", "1", "-b", "1"],
            "2 bands",
        ),
    ];
    for (name, opts, want) in cases {
        let out = d.join(name);
        let mut args: Vec<&str> = vec!["-q"];
        args.extend_from_slice(opts);
        args.extend([s, out.to_str().unwrap()]);
        run("gdal_translate", &args);
        let e = geotiff::read(&out, ReadOptions::DEFAULT)
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
    // Too large for the limit: the size needed is named.
    let ok = d.join("ok.tif");
    run(
        "gdal_translate",
        &["-q", "-a_srs", "EPSG:32632", s, ok.to_str().unwrap()],
    );
    let e = geotiff::read(&ok, ReadOptions { max_cells: 100 })
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("too large for memory") && e.contains("37 x 23"),
        "{e}"
    );
    // Not a TIFF, truncated, empty: errors, never a panic.
    let bytes = std::fs::read(&ok).unwrap();
    for (name, data) in [
        ("text.tif", b"not a tiff".to_vec()),
        ("empty.tif", Vec::new()),
        ("cut.tif", bytes[..bytes.len() / 2].to_vec()),
        ("cut-head.tif", bytes[..200.min(bytes.len())].to_vec()),
    ] {
        let p = d.join(name);
        std::fs::write(&p, data).unwrap();
        let e = geotiff::read(&p, ReadOptions::DEFAULT)
            .unwrap_err()
            .to_string();
        assert!(e.contains(name), "{e}");
    }
}

#[test]
fn utm_projection_agrees_with_gdaltransform() {
    if !have_gdal() {
        return;
    }
    use std::io::Write;
    for (lon, lat, epsg) in [
        (11.3, 46.5, 32632u32),
        (9.0, 45.0, 32632),
        (-70.6, -33.4, 32719),
        (14.99, 60.0, 32633),
    ] {
        let mut child = Command::new("gdaltransform")
            .args([
                "-s_srs",
                "EPSG:4326",
                "-t_srs",
                &format!("EPSG:{epsg}"),
                "-output_xy",
            ])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // gdaltransform reads x y: longitude first.
        writeln!(child.stdin.take().unwrap(), "{lon} {lat}").unwrap();
        let out = child.wait_with_output().unwrap();
        let text = String::from_utf8(out.stdout).unwrap();
        let v: Vec<f64> = text
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        let (e, n) = tipover_terrain::geodesy::utm(lon, lat, epsg % 100, epsg < 32700);
        // Krueger's series to n^3 is good to well under a millimetre.
        assert!(
            (e - v[0]).abs() < 1e-3 && (n - v[1]).abs() < 1e-3,
            "{lon} {lat}: {e} {n} against {text}"
        );
    }
}

#[test]
fn corrupted_geotiffs_are_errors_or_rasters_never_panics() {
    if !have_gdal() {
        return;
    }
    let d = tmp("gdal-corrupt");
    let src = source(&d, 500_000.0, 5_100_000.0, 2.0);
    for (name, opts) in [
        (
            "tiled.tif",
            &[
                "-co",
                "TILED=YES",
                "-co",
                "BLOCKXSIZE=16",
                "-co",
                "BLOCKYSIZE=16",
                "-co",
                "COMPRESS=DEFLATE",
            ][..],
        ),
        ("strips.tif", &["-co", "COMPRESS=LZW"][..]),
    ] {
        let good = d.join(name);
        let mut args = vec!["-q", "-a_srs", "EPSG:32632"];
        args.extend_from_slice(opts);
        args.extend([src.to_str().unwrap(), good.to_str().unwrap()]);
        run("gdal_translate", &args);
        let bytes = std::fs::read(&good).unwrap();
        // A fixed pseudo-random sequence (xorshift): bytes set to extreme
        // values at many offsets, headers and data alike.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let bad = d.join(format!("bad-{name}"));
        for _ in 0..300 {
            let mut b = bytes.clone();
            for _ in 0..4 {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let at = (x as usize) % b.len();
                b[at] = [0x00, 0xFF, 0x7F, 0x80][(x >> 32) as usize % 4];
            }
            std::fs::write(&bad, &b).unwrap();
            if let Err(e) = geotiff::read(&bad, ReadOptions::DEFAULT) {
                assert!(e.to_string().contains("bad-"), "{e}");
            }
        }
    }
}
