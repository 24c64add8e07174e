//! Hostile inputs (issue 20): elevation files and paths made from the
//! sample DEM with a byte changed, or written here, that once panicked,
//! poisoned a path with NaN or allocated the whole raster from a header.
//! Each is an error naming the file (and the line or tag), or a result
//! that is finite.

use std::path::{Path, PathBuf};

use tipover_terrain::geotiff::{self, ReadOptions};
use tipover_terrain::path::{analyse, read_csv, read_gpx, PathOptions};
use tipover_terrain::placement::TerrainVehicle;

use crate::common::{dem_of, equal_tracks, tmp};
use crate::gdal::{have_gdal, run};

fn sample_dem() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/sample-dem/hillside.tif")
}

/// Byte offset of the IFD entry of `tag` in a little-endian classic TIFF
/// (the sample DEM's kind), read from the file's first IFD.
fn ifd_entry(bytes: &[u8], tag: u16) -> usize {
    assert_eq!(&bytes[..4], b"II*\0", "a little-endian classic TIFF");
    let u16_at = |o: usize| u16::from_le_bytes([bytes[o], bytes[o + 1]]);
    let ifd = u32::from_le_bytes(bytes[4..8].try_into().unwrap()) as usize;
    (0..u16_at(ifd) as usize)
        .map(|k| ifd + 2 + 12 * k)
        .find(|&e| u16_at(e) == tag)
        .unwrap_or_else(|| panic!("no tag {tag}"))
}

const SAMPLE_FORMAT: u16 = 339;
const IMAGE_WIDTH: u16 = 256;
const IMAGE_LENGTH: u16 = 257;
const ROWS_PER_STRIP: u16 = 278;

#[test]
fn a_sample_format_of_no_values_is_an_error_naming_the_tag() {
    // The sample DEM with SampleFormat's count (4 bytes after the tag and
    // type) set to 0: the tiff crate indexed its first value and panicked.
    let mut bytes = std::fs::read(sample_dem()).unwrap();
    let count = ifd_entry(&bytes, SAMPLE_FORMAT) + 4;
    bytes[count..count + 4].copy_from_slice(&0u32.to_le_bytes());
    let p = tmp("hostile-sf").join("count0.tif");
    std::fs::write(&p, &bytes).unwrap();
    let e = geotiff::read(&p, ReadOptions::DEFAULT)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("count0.tif") && e.contains("SampleFormat"),
        "{e}"
    );
}

#[test]
fn a_sample_format_of_text_is_an_error_naming_the_tag() {
    // The sample DEM with SampleFormat's field type (2 bytes after the tag)
    // made ASCII (2) and its inline value a NUL: the tiff crate read an
    // empty string as no sample formats and panicked as with a count of 0
    // (found by the dem_readers fuzz target).
    let mut bytes = std::fs::read(sample_dem()).unwrap();
    let e = ifd_entry(&bytes, SAMPLE_FORMAT);
    bytes[e + 2..e + 4].copy_from_slice(&2u16.to_le_bytes());
    bytes[e + 8] = 0;
    let p = tmp("hostile-sf-ascii").join("ascii.tif");
    std::fs::write(&p, &bytes).unwrap();
    let e = geotiff::read(&p, ReadOptions::DEFAULT)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ascii.tif") && e.contains("SampleFormat") && e.contains("field type 2"),
        "{e}"
    );
}

#[test]
fn a_bigtiff_entry_of_an_unknown_type_is_an_error_not_a_panic() {
    // The sample DEM as BigTIFF (20-byte entries). tiff 0.10.3 skips an
    // entry of an unknown type by 8 bytes, as if it were a classic TIFF's:
    // the entries after it are read out of step. Here the second-to-last
    // entry's type is made unknown and its value field made to read, out
    // of step, as SampleFormat with no values (the last entry's tag and
    // type zeroed supply the rest of that count): found by the dem_readers
    // fuzz target, where the decoder panicked as above.
    if !have_gdal() {
        return;
    }
    let d = tmp("hostile-bigtiff");
    let big = d.join("big.tif");
    let src = sample_dem();
    run(
        "gdal_translate",
        &[
            "-q",
            "-co",
            "BIGTIFF=YES",
            src.to_str().unwrap(),
            big.to_str().unwrap(),
        ],
    );
    let mut b = std::fs::read(&big).unwrap();
    assert_eq!(&b[..4], b"II+\0", "a little-endian BigTIFF");
    let ifd = u64::from_le_bytes(b[8..16].try_into().unwrap()) as usize;
    let n = u64::from_le_bytes(b[ifd..ifd + 8].try_into().unwrap()) as usize;
    let entry = |k: usize| ifd + 8 + 20 * k;
    let (e, last) = (entry(n - 2), entry(n - 1));
    b[e + 2..e + 4].copy_from_slice(&0xFFFFu16.to_le_bytes());
    b[e + 12..e + 14].copy_from_slice(&SAMPLE_FORMAT.to_le_bytes());
    b[e + 14..e + 16].copy_from_slice(&3u16.to_le_bytes());
    b[e + 16..e + 20].fill(0);
    b[last..last + 4].fill(0);
    let p = d.join("unknown-type.tif");
    std::fs::write(&p, &b).unwrap();
    let e = geotiff::read(&p, ReadOptions::DEFAULT)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown-type.tif") && e.contains("unknown field type"),
        "{e}"
    );
}

#[test]
fn a_tiff_header_claiming_more_cells_than_the_file_holds_fails_before_allocating() {
    // 8 x 8 cells of the sample DEM in one Deflate strip, then its header
    // made to claim 20000 x 20000 cells in one strip (1.6 GB as heights)
    // in a file of a few kilobytes. Even Deflate's densest stream (1032 to
    // 1) cannot hold that: the reader says so before taking the memory.
    if !have_gdal() {
        return;
    }
    let d = tmp("hostile-tiff-size");
    let small = d.join("small.tif");
    let (src, out) = (sample_dem(), small.clone());
    run(
        "gdal_translate",
        &[
            "-q",
            "-srcwin",
            "0",
            "0",
            "8",
            "8",
            "-co",
            "COMPRESS=DEFLATE",
            "-co",
            "BLOCKYSIZE=8",
            src.to_str().unwrap(),
            out.to_str().unwrap(),
        ],
    );
    let mut bytes = std::fs::read(&small).unwrap();
    assert!(bytes.len() < 4096, "{} bytes", bytes.len());
    for tag in [IMAGE_WIDTH, IMAGE_LENGTH, ROWS_PER_STRIP] {
        let e = ifd_entry(&bytes, tag);
        let typ = u16::from_le_bytes([bytes[e + 2], bytes[e + 3]]);
        match typ {
            3 => bytes[e + 8..e + 10].copy_from_slice(&20_000u16.to_le_bytes()),
            4 => bytes[e + 8..e + 12].copy_from_slice(&20_000u32.to_le_bytes()),
            t => panic!("tag {tag} of type {t}"),
        }
    }
    let huge = d.join("huge.tif");
    std::fs::write(&huge, &bytes).unwrap();
    let e = geotiff::read(&huge, ReadOptions::DEFAULT)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("huge.tif") && e.contains("20000 x 20000") && e.contains("bytes"),
        "{e}"
    );
}

#[test]
fn an_ascii_grid_header_claiming_more_cells_than_the_file_holds_fails_before_allocating() {
    let d = tmp("hostile-asc-size");
    let p = d.join("huge.asc");
    let text = "ncols 20000\nnrows 20000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n";
    assert_eq!(text.len(), 65);
    std::fs::write(&p, text).unwrap();
    let e = tipover_terrain::asc::read(&p, ReadOptions::DEFAULT)
        .unwrap_err()
        .to_string();
    // Not "ends after 4 of 400000000 values", which came after the 1.6 GB.
    assert!(
        e.contains("huge.asc") && e.contains("20000 x 20000") && e.contains("bytes"),
        "{e}"
    );
}

#[test]
fn a_non_ascii_character_in_a_gpx_time_is_an_error_not_a_panic() {
    for t in [
        "2024-05-01T10:00:00+0é00",
        "2024-05-01T10:00:00+é0:00",
        "2024-05-01T10:00:00.5é",
        "2024-05-0é10:00:00Z",
        "２０２４-05-01T10:00:00Z",
    ] {
        let text = format!(
            "<gpx><trk><trkseg><trkpt lat=\"46\" lon=\"11\"><time>{t}</time></trkpt>\
             <trkpt lat=\"46.0001\" lon=\"11\"/></trkseg></trk></gpx>"
        );
        let e = read_gpx("t.gpx", &text).unwrap_err().to_string();
        assert!(e.contains("t.gpx") && e.contains("ISO 8601"), "{t}: {e}");
    }
}

const OPTS: PathOptions = PathOptions {
    speed_m_s: 0.0,
    danger_si: 25.0,
    danger_margin_rad: 0.0,
};

#[test]
fn a_point_far_outside_the_dem_is_an_error_naming_its_line() {
    // 41 points east along a level DEM of 1 m cells, the 21st at x =
    // 1e308 (finite, and a finite cell): it made every later distance
    // infinite and every later point danger.
    let (v, c) = equal_tracks();
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = dem_of(41, 11, 1.0, |_, _| 0.0);
    let path = |far: &str| {
        let mut csv = String::from("x,y\n");
        for k in 0..41 {
            let x = 5.0 + 0.5 * k as f64;
            csv.push_str(&if k == 20 {
                format!("{far},-5\n")
            } else {
                format!("{x},-5\n")
            });
        }
        csv
    };
    let input = read_csv("far.csv", &path("1e308")).unwrap();
    let e = analyse(&dem, &tv, &input, &OPTS).unwrap_err().to_string();
    // The header is line 1: the 21st point is on line 22.
    assert!(
        e.contains("far.csv") && e.contains("line 22") && e.contains("outside the DEM"),
        "{e}"
    );
    // A point a kilometre off the DEM is no data there, not an error.
    let near = read_csv("near.csv", &path("1045")).unwrap();
    let res = analyse(&dem, &tv, &near, &OPTS).unwrap();
    assert!(res.samples.iter().all(|s| s.distance_m.is_finite()));
    assert!(res.intervals.is_empty(), "{:?}", res.intervals);
}

#[test]
fn an_exact_u_turn_has_a_finite_curvature_and_no_false_danger() {
    // A 5 m shuttle, east and back west over the same points, twice, at
    // 0 m/s on a gentle (5 %) slope rising north: every curvature finite,
    // bounded by the tightest turn the base resolves (2 / 2 m), and no
    // danger at a standstill.
    let (v, c) = equal_tracks();
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = dem_of(81, 41, 0.5, |_, n| 0.05 * n);
    let xs: Vec<f64> = (0..=10).map(|k| 10.0 + 0.5 * k as f64).collect();
    let mut csv = String::from("x,y\n");
    let back: Vec<f64> = xs.iter().rev().skip(1).copied().collect();
    let forth: Vec<f64> = xs.iter().skip(1).copied().collect();
    for x in xs.iter().chain(&back).chain(&forth).chain(&back) {
        csv.push_str(&format!("{x},-10\n"));
    }
    let res = analyse(&dem, &tv, &read_csv("shuttle.csv", &csv).unwrap(), &OPTS).unwrap();
    assert_eq!(res.samples.len(), 41);
    for s in &res.samples {
        assert!(
            s.curvature_1_m.is_finite() && s.curvature_1_m.abs() <= 1.0 + 1e-12,
            "{} m: {}",
            s.distance_m,
            s.curvature_1_m
        );
        assert!(s.yaw_rad.is_finite() && s.accel_lateral_m_s2 == 0.0);
        assert!(s.result.is_ok(), "{} m: {:?}", s.distance_m, s.result);
        assert!(!s.danger, "{} m", s.distance_m);
    }
    assert!(res.intervals.is_empty(), "{:?}", res.intervals);
}

#[test]
fn a_path_with_a_byte_order_mark_reads() {
    let p = read_csv("bom.csv", "\u{feff}x,y\n1,2\n3,4\n").unwrap();
    assert_eq!(p.points.len(), 2);
    assert_eq!(p.points[1].line, 3);
    let g = "\u{feff}<gpx><trk><trkseg><trkpt lat=\"46\" lon=\"11\"/>\n<trkpt lat=\"46.0001\" lon=\"11\"/></trkseg></trk></gpx>";
    let p = read_gpx("bom.gpx", g).unwrap();
    assert_eq!((p.points.len(), p.points[1].line), (2, 2));
}
