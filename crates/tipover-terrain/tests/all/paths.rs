//! Paths: reading CSV and GPX, curvature and speed into acceleration,
//! danger intervals.

use tipover_terrain::iso8601::unix_seconds;
use tipover_terrain::path::{analyse, read, read_csv, read_gpx, Coords, PathOptions};
use tipover_terrain::placement::TerrainVehicle;

use crate::common::{dem_of, equal_tracks, plane, tmp, vehicle};

const OPTS: PathOptions = PathOptions {
    speed_m_s: 0.0,
    danger_si: 25.0,
    danger_margin_rad: 0.0,
};

/// See placement.rs.
const F32_HEIGHTS_TOL_RAD: f64 = 1e-5;

#[test]
fn a_circle_at_speed_takes_the_centripetal_angle_off_the_margin() {
    // Level ground, a circle of radius 6 m anticlockwise at 3 m/s: the
    // acceleration v^2 / r points left (inside); the right edge of the
    // equal-track vehicle is 0.6 m from the centre of gravity, 0.8 m high.
    let (v, c) = equal_tracks();
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = dem_of(41, 41, 0.5, |_, _| 0.0);
    let (cx, cy, r) = (10.0, -10.0, 6.0);
    let mut csv = String::from("x,y,speed_m_s\n");
    for k in 0..=120 {
        let a = std::f64::consts::TAU * k as f64 / 120.0;
        csv.push_str(&format!("{},{},3\n", cx + r * a.cos(), cy + r * a.sin()));
    }
    let input = read_csv("circle.csv", &csv).unwrap();
    assert_eq!(input.coords, Coords::Crs);
    let res = analyse(&dem, &tv, &input, &OPTS).unwrap();
    let g = tipover::STANDARD_GRAVITY_M_S2;
    let want = (0.6f64 / 0.8).atan() - (9.0 / r / g).atan();
    // Away from the ends, where the curvature has points on both sides.
    for smp in &res.samples[10..110] {
        // Points of a circle: the three-point curvature is 1 / r exactly.
        assert!(
            (smp.curvature_1_m - 1.0 / r).abs() < 1e-9,
            "{}",
            smp.curvature_1_m
        );
        assert!((smp.accel_lateral_m_s2 - 9.0 / r).abs() < 1e-8);
        assert!(smp.accel_along_m_s2.abs() < 1e-9);
        let st = smp.result.unwrap();
        assert!(
            (st.roll_margin_rad - want).abs() < F32_HEIGHTS_TOL_RAD,
            "{} {}",
            st.roll_margin_rad,
            want
        );
        assert_eq!(st.roll_side, tipover::support::stability::EdgeSide::Right);
        // Heading along the tangent (anticlockwise: 90 degrees past the radius).
        let (dx, dy) = (smp.point.a - cx, smp.point.b - cy);
        let tangent = dx.atan2(-dy);
        let d = (smp.yaw_rad - tangent).rem_euclid(std::f64::consts::TAU);
        assert!(d.min(std::f64::consts::TAU - d) < 0.06, "{d}");
    }
    assert!(res.intervals.is_empty());
}

#[test]
fn speeding_up_tilts_the_gravity_back() {
    // Straight east on level ground, speed from the times; the
    // acceleration v dv/ds over points at least 2 m on either side.
    let (v, c) = equal_tracks();
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = dem_of(81, 21, 0.5, |_, _| 0.0);
    // x = 5 + t^2 / 2 (accel 1 m/s^2, speed t) for t from 1 to 5 s.
    let mut csv = String::from("x,y,time_s\n");
    for k in 0..=40 {
        let t = 1.0 + 0.1 * k as f64;
        csv.push_str(&format!("{},-5,{t}\n", 5.0 + 0.5 * t * t));
    }
    let res = analyse(&dem, &tv, &read_csv("accel.csv", &csv).unwrap(), &OPTS).unwrap();
    for smp in &res.samples[15..25] {
        // Speed from distance over time across the base, along a parabola:
        // the mean speed over [tj, tk] is the speed at its middle.
        assert!(
            (smp.accel_along_m_s2 - 1.0).abs() < 1e-9,
            "{}",
            smp.accel_along_m_s2
        );
        let st = smp.result.unwrap();
        // Accelerating: the effective gravity leans back, toward the rear
        // edge: the rear margin is atan(0.6 / 0.8) - atan(a / g).
        let want =
            (0.6f64 / 0.8).atan() - (smp.accel_along_m_s2 / tipover::STANDARD_GRAVITY_M_S2).atan();
        assert!((st.pitch_margin_rad - want).abs() < F32_HEIGHTS_TOL_RAD);
        assert_eq!(st.pitch_side, tipover::support::stability::EdgeSide::Rear);
    }
}

#[test]
fn danger_points_merge_into_intervals_with_their_worst_point() {
    // Heading east along a contour whose cross-slope rises from 0 to 0.8
    // (39 degrees, past this tractor's lateral limit) between 10 and 14 m,
    // stays to 22 m and falls back by 26 m.
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let s = |e: f64| 0.8 * ((e - 10.0) / 4.0).clamp(0.0, 1.0) * ((26.0 - e) / 4.0).clamp(0.0, 1.0);
    let dem = dem_of(81, 21, 0.5, |e, n| s(e) * (n + 5.0));
    let mut csv = String::from("x,y\n");
    for k in 0..=60 {
        csv.push_str(&format!("{},-5\n", 2.0 + 0.5 * k as f64));
    }
    let res = analyse(&dem, &tv, &read_csv("cross.csv", &csv).unwrap(), &OPTS).unwrap();
    assert_eq!(res.intervals.len(), 1, "{:?}", res.intervals);
    let iv = res.intervals[0];
    assert!(iv.start_m > 6.0 && iv.end_m < 24.0, "{iv:?}");
    // The worst point is on the steep stretch (14 to 22 m east: 12 to 20 m along).
    assert!(
        (10.0..=20.5).contains(&res.samples[iv.worst].distance_m),
        "{iv:?}"
    );
    assert!(res.samples[..iv.first].iter().all(|s| !s.danger));
    assert!(res.samples[iv.last + 1..].iter().all(|s| !s.danger));
    assert!(res.samples[iv.first..=iv.last].iter().all(|s| s.danger));
}

#[test]
fn bad_paths_are_clear_errors() {
    for (text, want) in [
        ("", "empty"),
        ("a,b\n1,2\n", "neither x,y nor lon,lat"),
        ("x,y\n1,2\n", "at least two"),
        ("x,y\n1,2\n3,oops\n", "line 3: y \"oops\" is not a number"),
        ("x,y\n1,2\n3,inf\n", "not finite"),
        ("lon,lat\n1,2\n3,95\n", "out of range"),
        ("x,y,speed_m_s\n1,2,1\n3,4,99\n", "speed 99 m/s"),
    ] {
        let e = read_csv("p.csv", text).unwrap_err().to_string();
        assert!(e.contains("p.csv") && e.contains(want), "{text:?}: {e}");
    }
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = plane(0.1, 0.0);
    let times = read_csv("t.csv", "x,y,time_s\n1,-1,5\n2,-1,4\n").unwrap();
    let e = analyse(&dem, &tv, &times, &OPTS).unwrap_err().to_string();
    assert!(
        e.contains("line 3") && e.contains("does not increase"),
        "{e}"
    );
    let lonlat = read_csv("ll.csv", "lon,lat\n11,46\n11.001,46\n").unwrap();
    // On a UTM DEM lon,lat are projected: these are thousands of km off
    // this DEM, beyond what a path may run off it.
    let e = analyse(&dem, &tv, &lonlat, &OPTS).unwrap_err().to_string();
    assert!(e.contains("line 2") && e.contains("outside the DEM"), "{e}");
    // 100 m off it: no data anywhere.
    let off = read_csv("off.csv", "x,y\n100,-5\n101,-5\n").unwrap();
    let e = analyse(&dem, &tv, &off, &OPTS).unwrap_err().to_string();
    assert!(e.contains("no point of the path"), "{e}");
    let mut laea = plane(0.1, 0.0);
    laea.georef.crs = tipover_terrain::dem::Crs::Projected {
        epsg: Some(3035),
        unit_m: 1.0,
    };
    let e = analyse(&laea, &tv, &lonlat, &OPTS).unwrap_err().to_string();
    assert!(e.contains("neither geographic nor WGS84 UTM"), "{e}");
    for (text, want) in [
        ("<gpx><trk><trkseg><trkpt lat=\"46\"/></trkseg></trk></gpx>", "no lon"),
        ("<gpx><trk><trkseg><trkpt lat=\"46\" lon=\"x\"/></trkseg></trk></gpx>", "lon \"x\""),
        ("<kml/>", "not a GPX"),
        ("<gpx><trk>", "not well-formed"),
        ("<gpx><trk><trkseg><trkpt lat=\"46\" lon=\"11\"><time>yesterday</time></trkpt></trkseg></trk></gpx>", "ISO 8601"),
    ] {
        let e = read_gpx("g.gpx", text).unwrap_err().to_string();
        assert!(e.contains("g.gpx") && e.contains(want), "{text:?}: {e}");
    }
    let d = tmp("paths");
    let e = read(&d).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}

#[test]
fn gpx_tracks_read_with_times() {
    let text = r#"<?xml version="1.0"?>
<gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1">
 <trk><trkseg>
  <trkpt lat="46.0000" lon="11.0000"><ele>500</ele><time>2024-05-01T10:00:00Z</time></trkpt>
  <trkpt lat="46.0001" lon="11.0000"><time>2024-05-01T10:00:05.5Z</time></trkpt>
  <trkpt lat="46.0002" lon="11.0000"><time>2024-05-01T12:00:10+02:00</time></trkpt>
 </trkseg></trk>
</gpx>"#;
    let p = read_gpx("t.gpx", text).unwrap();
    assert_eq!(p.coords, Coords::LonLat);
    assert_eq!(p.points.len(), 3);
    assert!((p.points[1].b - 46.0001).abs() < 1e-12);
    let t0 = p.points[0].time_s.unwrap();
    // Whole and half seconds are exact in f64.
    assert!((p.points[1].time_s.unwrap() - t0 - 5.5).abs() < 1e-9);
    assert!((p.points[2].time_s.unwrap() - t0 - 10.0).abs() < 1e-9);
    assert_eq!(p.points[1].line, 5);
}

#[test]
fn iso8601_times_count_from_1970() {
    assert_eq!(unix_seconds("1970-01-01T00:00:00Z"), Some(0.0));
    // 2000-03-01 is day 11017 (after the leap day of a century leap year).
    assert_eq!(
        unix_seconds("2000-03-01T00:00:00Z"),
        Some(11_017.0 * 86_400.0)
    );
    assert_eq!(
        unix_seconds("2000-03-01T01:00:00+01:00"),
        Some(11_017.0 * 86_400.0)
    );
    assert_eq!(unix_seconds("2000-13-01T00:00:00Z"), None);
    assert_eq!(unix_seconds("noon"), None);
}
