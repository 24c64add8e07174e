//! The risk map against the tilted plane of the core, its marks, and its
//! GeoTIFF read back by GDAL.

use tipover::measures::evaluator::Evaluator;
use tipover::scenarios::tilt::tilted_gravity;
use tipover_terrain::placement::TerrainVehicle;
use tipover_terrain::riskmap::{evaluate_cell, run, CellRisk, CellStatus, RiskOptions, Warm};

use crate::common::{dem_of, plane, tmp, vehicle};
use crate::gdal::{have_gdal, run as gdal};

/// See placement.rs: f32 heights tilt a fitted plane by about 1e-6 rad.
const F32_HEIGHTS_TOL_RAD: f64 = 1e-5;

const STILL: RiskOptions = RiskOptions {
    headings: 24,
    speed_m_s: 0.0,
    turn_radius_m: None,
};

#[test]
fn on_a_plane_dem_each_cell_is_the_minimum_of_the_tilted_plane_over_the_headings() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let ev = Evaluator::new(&v, v.straight(), &c).unwrap();
    let (slope, uphill) = (20f64.to_radians(), 2.0);
    let dem = plane(slope, uphill);
    // The same 24 headings seen from above, as headings from uphill in
    // the plane (tilt's): the in-plane angle of a direction at yaw
    // `uphill + d` is atan2(sin d, cos d / cos slope).
    let mut want = (f64::INFINITY, 0.0, f64::INFINITY);
    for k in 0..24 {
        let yaw = std::f64::consts::TAU * k as f64 / 24.0;
        let d = yaw - uphill;
        let heading = d.sin().atan2(d.cos() / slope.cos());
        let st = ev
            .evaluate(tilted_gravity(ev.stance().longitudinal, heading)(slope))
            .unwrap();
        let m = st.roll_margin_rad().min(st.pitch_margin_rad());
        if m < want.0 {
            want.0 = m;
            want.1 = yaw;
        }
        want.2 = want.2.min(st.si_min());
    }
    for (col, row) in [(10, 10), (8, 12), (12, 9)] {
        let got = evaluate_cell(&dem, &tv, col, row, &STILL, &mut Warm::new(&STILL));
        assert_eq!(got.status, CellStatus::Stands);
        assert!(
            (got.margin_rad as f64 - want.0).abs() < F32_HEIGHTS_TOL_RAD,
            "{} {}",
            got.margin_rad,
            want.0
        );
        assert!((got.yaw_rad as f64 - want.1).abs() < 1e-6);
        assert!((got.si_min as f64 - want.2).abs() < 0.01);
    }
    // Near the edge the footprint leaves the raster at some heading.
    assert_eq!(
        evaluate_cell(&dem, &tv, 0, 10, &STILL, &mut Warm::new(&STILL)).status,
        CellStatus::NoData
    );
}

#[test]
fn too_steep_cells_are_marked_as_cannot_stand() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    // Steeper than the lateral minimum of the stability map (about 29 degrees).
    let dem = plane(35f64.to_radians(), 0.0);
    let got = evaluate_cell(&dem, &tv, 10, 10, &STILL, &mut Warm::new(&STILL));
    assert_eq!(got.status, CellStatus::CannotStand);
    assert!(got.margin_rad < 0.0);
    // The pivoting axle on the core: no equilibrium at some heading.
    let (v, c) = vehicle("examples/conventional-pivot.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let eight = RiskOptions {
        headings: 8,
        ..STILL
    };
    let got = evaluate_cell(&dem, &tv, 10, 10, &eight, &mut Warm::new(&eight));
    assert_eq!(got.status, CellStatus::CannotStand);
}

#[test]
fn a_turn_at_speed_lowers_the_margin_by_the_angle_of_its_acceleration() {
    // Level ground: the weakest heading is any, the margin the level one
    // less atan(v^2 / (r g)) about the lateral edge.
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = plane(0.0, 0.0);
    let still = evaluate_cell(&dem, &tv, 10, 10, &STILL, &mut Warm::new(&STILL));
    let turning = RiskOptions {
        speed_m_s: 3.0,
        turn_radius_m: Some(5.0),
        ..STILL
    };
    let got = evaluate_cell(&dem, &tv, 10, 10, &turning, &mut Warm::new(&turning));
    let lean = (9.0f64 / 5.0 / tipover::STANDARD_GRAVITY_M_S2).atan();
    // The weakest lateral edge of this trapezoid is not parallel to the
    // axis, so the loss is at most the lean; on level ground still it is
    // the level lateral margin.
    assert!(got.margin_rad < still.margin_rad);
    assert!((still.margin_rad - got.margin_rad) as f64 <= lean + 1e-6);
    assert!(turning.check().is_ok());
    assert!(RiskOptions {
        turn_radius_m: None,
        ..turning
    }
    .check()
    .is_err());
    assert!(RiskOptions {
        headings: 0,
        ..STILL
    }
    .check()
    .is_err());
    assert!(RiskOptions {
        speed_m_s: f64::NAN,
        ..turning
    }
    .check()
    .is_err());
}

#[test]
fn bands_of_rows_cover_the_raster_once() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = dem_of(9, 7, 1.0, |e, n| 0.1 * e + 0.05 * n);
    let mut seen = [0u8; 63];
    let mut last = 0;
    run(
        &dem,
        &tv,
        &RiskOptions {
            headings: 4,
            ..STILL
        },
        3,
        |r0, cells: &[CellRisk]| -> Result<(), ()> {
            for k in 0..cells.len() {
                seen[r0 * 9 + k] += 1;
            }
            Ok(())
        },
        |done| last = done,
    )
    .unwrap();
    assert!(seen.iter().all(|s| *s == 1));
    assert_eq!(last, 63);
}

#[test]
fn the_geotiff_written_keeps_the_georeferencing_gdal_reads() {
    if !have_gdal() {
        return;
    }
    use std::process::Command;
    let d = tmp("riskmap-tif");
    // A DEM from GDAL (UTM 33N, pixel is area), read by tipover.
    let asc = d.join("plane.asc");
    let mut text = String::from(
        "ncols 30\nnrows 20\nxllcorner 400000\nyllcorner 5000000\ncellsize 1\nNODATA_value -9999\n",
    );
    for r in 0..20 {
        let row: Vec<String> = (0..30)
            .map(|c| {
                if (c, r) == (15, 10) {
                    "-9999".into()
                } else {
                    format!("{}", 0.2 * c as f64)
                }
            })
            .collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    std::fs::write(&asc, text).unwrap();
    let src = d.join("dem.tif");
    gdal(
        "gdal_translate",
        &[
            "-q",
            "-a_srs",
            "EPSG:32633",
            asc.to_str().unwrap(),
            src.to_str().unwrap(),
        ],
    );
    let dem = tipover_terrain::geotiff::read(&src, tipover_terrain::geotiff::ReadOptions::DEFAULT)
        .unwrap();
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let out = d.join("risk.tif");
    let opts = RiskOptions {
        headings: 8,
        ..STILL
    };
    let mut cells = Vec::new();
    tipover_terrain::geotiff_write::write_bands(
        &out,
        &dem,
        &["min_margin_deg", "heading_deg", "min_si_pct", "status"],
        7,
        |emit| -> Result<(), tipover_terrain::geotiff_write::WriteError> {
            run(
                &dem,
                &tv,
                &opts,
                7,
                |_, band: &[CellRisk]| {
                    let mut s = Vec::with_capacity(band.len() * 4);
                    for c in band {
                        let nd = |x: f32| {
                            if x.is_finite() {
                                x
                            } else {
                                tipover_terrain::geotiff_write::NODATA
                            }
                        };
                        s.extend([
                            nd(c.margin_rad.to_degrees()),
                            nd(c.yaw_rad.to_degrees()),
                            nd(c.si_min),
                            c.status as u8 as f32,
                        ]);
                    }
                    cells.extend_from_slice(band);
                    emit(&s)
                },
                |_| {},
            )
        },
    )
    .unwrap();
    let info = Command::new("gdalinfo")
        .arg("-json")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    let src_info: serde_json::Value = serde_json::from_slice(
        &Command::new("gdalinfo")
            .arg("-json")
            .arg(&src)
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert_eq!(v["geoTransform"], src_info["geoTransform"]);
    assert_eq!(v["size"], serde_json::json!([30, 20]));
    let wkt = v["coordinateSystem"]["wkt"].as_str().unwrap();
    assert!(
        wkt.contains("UTM zone 33N") && wkt.contains("32633"),
        "{wkt}"
    );
    let bands = v["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 4);
    assert_eq!(bands[0]["description"], "min_margin_deg");
    assert_eq!(bands[0]["noDataValue"].as_f64(), Some(-9999.0));
    // Band 1 as GDAL reads it, cell by cell, against what was computed.
    let b1 = d.join("b1.asc");
    gdal(
        "gdal_translate",
        &[
            "-q",
            "-of",
            "AAIGrid",
            "-b",
            "1",
            out.to_str().unwrap(),
            b1.to_str().unwrap(),
        ],
    );
    let back =
        tipover_terrain::asc::read(&b1, tipover_terrain::geotiff::ReadOptions::DEFAULT).unwrap();
    let mut stands = 0;
    for (k, c) in cells.iter().enumerate() {
        let h = back.height_m(k % 30, k / 30);
        match c.status {
            CellStatus::Stands => {
                stands += 1;
                let got = h.unwrap();
                assert!(
                    (got - (c.margin_rad as f64).to_degrees()).abs() < 1e-4,
                    "{k}: {got}"
                );
            }
            _ => assert_eq!(h, None, "{k}"),
        }
    }
    // The cell itself is nodata, and the footprint reaches it from around.
    assert_eq!(cells[10 * 30 + 15].status, CellStatus::NoData);
    assert!(stands > 100, "{stands}");
}
