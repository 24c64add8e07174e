//! A vehicle placed on a DEM against `tilt`'s map, the core on a tilted
//! plane, and analytic answers.

use glam::DVec3;
use tipover::measures::evaluator::Evaluator;
use tipover::scenarios::tilt::{tilt, tilted_gravity};
use tipover_terrain::placement::{place, Method, PlaceError, Placement, TerrainVehicle};

use crate::common::{dem_of, equal_tracks, plane, vehicle};

/// Heights are stored as f32 offsets: on the test planes (relief under
/// 10 m) they round by about 1e-6 m, which tilts a plane fitted over a
/// metre by about 1e-6 rad; margins and tip angles agree to this.
const F32_HEIGHTS_TOL_RAD: f64 = 1e-5;
/// Two routes through the core on an exactly planar DEM differ only by
/// rounding in the frame's rotation (1e-16) amplified by the solver's
/// convergence (generalised forces below 1e-6 of the weight).
const EXACT_PLANE_TOL_RAD: f64 = 1e-7;
/// The solver stops when every generalised force is below 1e-6 of the
/// weight; the loads of four stiff contacts sharing that residual differ
/// by up to some times more: loads agree to 1e-5 of the weight.
const LOAD_TOL: f64 = 1e-5;
/// Rigid contacts are penalty springs: angles within about 1e-3 degree of
/// the rigid limit (docs/MODEL.md, section 10).
const RIGID_CONTACT_TOL_RAD: f64 = 1e-3 * std::f64::consts::PI / 180.0;

/// The world yaw (seen from above) of a vehicle whose nose is at
/// `heading_rad` from uphill measured in the plane (tilt's heading), on a
/// plane of slope `slope_rad` rising toward `uphill_rad`: the in-plane
/// direction (cos h, sin h) is foreshortened along the fall line by
/// cos(slope) seen from above.
fn yaw_of(heading_rad: f64, slope_rad: f64, uphill_rad: f64) -> f64 {
    uphill_rad + heading_rad.sin().atan2(heading_rad.cos() * slope_rad.cos())
}

fn at_centre(yaw_rad: f64) -> Placement {
    Placement {
        col: 10.0,
        row: 10.0,
        yaw_rad,
        accel_m_s2: DVec3::ZERO,
    }
}

#[test]
fn a_rigid_vehicle_on_a_plane_dem_tips_at_tilts_angle_for_every_heading() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let uphill = 0.4;
    for k in 0..12 {
        let heading = (k as f64 * 30.0).to_radians();
        let want = tilt(&v, &c, heading, None)
            .unwrap()
            .overturn
            .tip
            .unwrap()
            .angle_rad;
        let margin_at = |slope: f64| {
            let dem = plane(slope, uphill);
            let s = place(&dem, &tv, &at_centre(yaw_of(heading, slope, uphill)), false).unwrap();
            assert_eq!(s.method, Method::ClosedForm);
            s.margin_rad()
        };
        // The slope where the smallest margin vanishes, by bisection.
        let (mut lo, mut hi) = (want - 0.05, want + 0.05);
        assert!(margin_at(lo) > 0.0 && margin_at(hi) < 0.0, "heading {k}");
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if margin_at(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let found = 0.5 * (lo + hi);
        assert!(
            (found - want).abs() < F32_HEIGHTS_TOL_RAD,
            "heading {}: {} against tilt's {} degrees",
            k * 30,
            found.to_degrees(),
            want.to_degrees()
        );
    }
}

#[test]
fn on_a_plane_dem_the_measures_are_those_of_the_tilted_plane() {
    for file in [
        "mazzetto2013-conventional.toml",
        "mazzetto2013-articulated.toml",
    ] {
        let (v, c) = vehicle(file);
        let tv = TerrainVehicle::new(&v, &c).unwrap();
        let ev = Evaluator::new(&v, v.straight(), &c).unwrap();
        let slope = 17f64.to_radians();
        let dem = plane(slope, -1.0);
        for k in 0..8 {
            let heading = (k as f64 * 45.0 + 10.0).to_radians();
            let g = tilted_gravity(ev.stance().longitudinal, heading)(slope);
            let want = ev.evaluate(g).unwrap();
            let got = place(&dem, &tv, &at_centre(yaw_of(heading, slope, -1.0)), false).unwrap();
            assert!(
                (got.roll_margin_rad - want.roll_margin_rad()).abs() < F32_HEIGHTS_TOL_RAD,
                "{file} {k}"
            );
            assert!((got.pitch_margin_rad - want.pitch_margin_rad()).abs() < F32_HEIGHTS_TOL_RAD);
            // SI is 100 d(P)/d(P0): a tilt of 1e-5 rad moves it by well under 0.01 point.
            assert!(
                (got.si_roll - want.si_roll).abs() < 0.01,
                "{} {}",
                got.si_roll,
                want.si_roll
            );
            assert!((got.si_pitch - want.si_pitch).abs() < 0.01);
            assert!((got.slope_rad - slope).abs() < F32_HEIGHTS_TOL_RAD);
        }
    }
}

#[test]
fn the_core_on_a_plane_dem_agrees_with_the_core_under_tilted_gravity() {
    // The pivoting axle goes through the core on both routes: on the DEM
    // through the terrain frame, and on a flat ground under tilted gravity.
    let (v, c) = vehicle("examples/conventional-pivot.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let ev = Evaluator::new(&v, v.straight(), &c).unwrap();
    // A slope of 1 in 4 rising east on 0.5 m cells: every height is a
    // multiple of 1/8 m, exact in f32, so the DEM is exactly a plane. (The
    // core's measures of this vehicle move by about 0.02 degree under
    // micrometre changes of the ground, as f32 rounding of an arbitrary
    // plane makes.)
    let slope = 0.25f64.atan();
    let dem = plane(slope, 0.0);
    for k in 0..6 {
        let heading = (k as f64 * 60.0 + 20.0).to_radians();
        let g = tilted_gravity(ev.stance().longitudinal, heading)(slope);
        let want = ev.evaluate(g).unwrap();
        let got = place(&dem, &tv, &at_centre(yaw_of(heading, slope, 0.0)), true).unwrap();
        assert_eq!(got.method, Method::Core);
        let tol = EXACT_PLANE_TOL_RAD;
        assert!(
            (got.roll_margin_rad - want.roll_margin_rad()).abs() < tol,
            "{k}: {} {}",
            got.roll_margin_rad,
            want.roll_margin_rad()
        );
        assert!(
            (got.pitch_margin_rad - want.pitch_margin_rad()).abs() < tol,
            "{k}: {} {} roll {} {}",
            got.pitch_margin_rad,
            want.pitch_margin_rad(),
            got.si_pitch,
            want.si_pitch
        );
        let loads = got.loads.unwrap();
        let want_loads = ev.wheel_loads(g).unwrap();
        let w = v.mass_kg() * tipover::STANDARD_GRAVITY_M_S2;
        for i in 0..4 {
            assert!(
                (loads.normal_n[i] - want_loads.normal_n[i]).abs() < LOAD_TOL * w,
                "{k} {i}: {} {}",
                loads.normal_n[i],
                want_loads.normal_n[i]
            );
        }
        let total: f64 = loads.normal_n.iter().sum();
        assert!((total - w * slope.cos()).abs() < 1e-3 * w);
    }
}

#[test]
fn a_lateral_acceleration_takes_its_angle_off_the_margin() {
    // Level ground, acceleration a to the left (a turn to the left): the
    // effective gravity leans right by atan(a / g); the right edge is 0.6 m
    // (track / 2 + tyre / 2) from the centre of gravity, 0.8 m high.
    let (v, c) = equal_tracks();
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = plane(0.0, 0.0);
    let g = tipover::STANDARD_GRAVITY_M_S2;
    for a in [0.0, 1.0, 3.0] {
        let p = Placement {
            accel_m_s2: DVec3::new(0.0, a, 0.0),
            ..at_centre(0.0)
        };
        let got = place(&dem, &tv, &p, false).unwrap();
        let want = (0.6f64 / 0.8).atan() - (a / g).atan();
        assert!(
            (got.roll_margin_rad - want).abs() < F32_HEIGHTS_TOL_RAD,
            "{a}"
        );
        if a > 0.0 {
            assert_eq!(got.roll_side, tipover::support::stability::EdgeSide::Right);
        }
    }
}

#[test]
fn off_the_raster_or_over_nodata_there_is_no_ground() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = plane(0.1, 0.0);
    let edge = Placement {
        col: 20.0,
        ..at_centre(0.0)
    };
    assert_eq!(place(&dem, &tv, &edge, false), Err(PlaceError::NoGround));
    // One node missing (east 6.5, north -5.5) in the 4 x 4 block of nodes
    // the bicubic surface under the front right tyre uses (the tyre at
    // east 6.2, in the cell from 6.0 to 6.5, reaches a node either side of
    // it). Turned round, the vehicle's rear axle is at east 5.0 and its
    // blocks reach east 6.0 at most: it stands.
    let holed = dem_of(21, 21, 0.5, |e, n| {
        if (e - 6.5).abs() < 0.1 && (n + 5.5).abs() < 0.1 {
            f64::NAN
        } else {
            0.0
        }
    });
    assert_eq!(
        place(&holed, &tv, &at_centre(0.0), false),
        Err(PlaceError::NoGround)
    );
    assert!(place(&holed, &tv, &at_centre(std::f64::consts::PI), false).is_ok());
}

#[test]
fn on_a_geographic_dem_cell_sizes_become_metres_at_the_row() {
    // A plane rising north by 20 % laid on a grid of 1e-5 degree at 46 N:
    // heights from the metres north of the first row. Read in degrees
    // as if metres, the slope would be wrong by a factor of 1e5; in metres
    // the plane's slope and tilt's closed form come back.
    use tipover_terrain::dem::{Crs, Dem, Georef};
    let (lat0, step) = (46.0, 1e-5);
    let (_, m_per_deg_lat) = tipover_terrain::geodesy::metres_per_degree(lat0);
    let (cols, rows) = (61, 61);
    let h: Vec<f64> = (0..cols * rows)
        .map(|k| {
            let r = (k / cols) as f64;
            // Row r is r steps south of the first: the north coordinate in
            // metres at that latitude (the metres per degree change by a
            // part in 1e7 over the grid).
            let lat = lat0 - r * step;
            0.2 * (lat - lat0) * tipover_terrain::geodesy::metres_per_degree(lat).1
        })
        .collect();
    let g = Georef {
        x0: 11.0,
        y0: lat0,
        dx: step,
        dy: -step,
        crs: Crs::Geographic { epsg: Some(4326) },
        geokeys: None,
    };
    let dem = Dem::from_heights("geo", cols, rows, &h, g).unwrap();
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let p = Placement {
        col: 30.0,
        row: 30.0,
        yaw_rad: std::f64::consts::PI, // nose west: the slope rises to the right
        accel_m_s2: DVec3::ZERO,
    };
    let got = place(&dem, &tv, &p, false).unwrap();
    // Cells are about 0.77 m east by 1.11 m north here (a sphere of the
    // equator's radius is within 1 % of the ellipsoid's radii).
    let (mx, my) = dem.metres_per_cell(30.0);
    let k = tipover_terrain::geodesy::WGS84_A_M * std::f64::consts::PI / 180.0 * step;
    assert!(
        (mx / (k * (lat0 - 30.0 * step).to_radians().cos()) - 1.0).abs() < 0.01,
        "{mx}"
    );
    assert!((my + step * m_per_deg_lat).abs() < 1e-3, "{my}");
    assert!(
        (got.slope_rad - 0.2f64.atan()).abs() < 1e-6,
        "{}",
        got.slope_rad.to_degrees()
    );
    // Nose west, north to the right: the right side is higher (negative cross-slope).
    assert!((got.cross_slope_rad + 0.2f64.atan()).abs() < 1e-6);
    let ev = Evaluator::new(&v, v.straight(), &c).unwrap();
    let want = ev
        .evaluate(tilted_gravity(
            ev.stance().longitudinal,
            -std::f64::consts::FRAC_PI_2,
        )(0.2f64.atan()))
        .unwrap();
    assert!((got.roll_margin_rad - want.roll_margin_rad()).abs() < F32_HEIGHTS_TOL_RAD);
}

/// Turning the terrain and the vehicle together by a quarter turn about
/// the vertical changes nothing: the grid maps onto itself, so the
/// bicubic surface, the fitted plane and the core's problem are the same
/// up to rounding. Tyre springs, a wavy hillside: the core on uneven ground.
#[test]
fn a_quarter_turn_of_terrain_and_vehicle_together_changes_nothing() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let c = tipover::mechanics::ContactSpec {
        stiffness_n_m: [Some(2e5); 4],
        ..c
    };
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    // Around the site at (10, -10) m (cell (20, 20) of 0.5 m cells).
    let f = |x: f64, y: f64| 0.25 * y + 0.1 * x + 0.08 * (0.9 * x).sin() * (0.7 * y).cos();
    let (e0, n0) = (10.0, -10.0);
    let dem = dem_of(41, 41, 0.5, |e, n| f(e - e0, n - n0));
    // The terrain turned by +90 degrees: the point (x, y) of the turned one
    // was at (y, -x).
    let turned = dem_of(41, 41, 0.5, |e, n| f(n - n0, -(e - e0)));
    // Converged to forces below 1e-6 of the weight: angles agree to about that.
    const SOLVER_TOL_RAD: f64 = 1e-6;
    let mut stood = 0;
    for k in 0..8 {
        let yaw = k as f64 * 0.8 + 0.1;
        let p = |yaw_rad: f64| Placement {
            col: 20.0,
            row: 20.0,
            yaw_rad,
            accel_m_s2: DVec3::ZERO,
        };
        let a = place(&dem, &tv, &p(yaw), true);
        let b = place(&turned, &tv, &p(yaw + std::f64::consts::FRAC_PI_2), true);
        // The same answer: both stand, or neither does, for the same reason.
        let (a, b) = match (a, b) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => {
                assert_eq!(a.err(), b.err(), "{k}");
                continue;
            }
        };
        stood += 1;
        assert_eq!(a.method, Method::Core);
        assert!(
            (a.roll_margin_rad - b.roll_margin_rad).abs() < SOLVER_TOL_RAD,
            "{k}: {} {}",
            a.roll_margin_rad,
            b.roll_margin_rad
        );
        assert!(
            (a.pitch_margin_rad - b.pitch_margin_rad).abs() < SOLVER_TOL_RAD,
            "{k}"
        );
        assert!(
            (a.roll_rad - b.roll_rad).abs() < SOLVER_TOL_RAD
                && (a.pitch_rad - b.pitch_rad).abs() < SOLVER_TOL_RAD
        );
        assert!((a.si_roll - b.si_roll).abs() < 1e-4 && (a.si_pitch - b.si_pitch).abs() < 1e-4);
        let (la, lb) = (a.loads.unwrap(), b.loads.unwrap());
        let w = v.mass_kg() * tipover::STANDARD_GRAVITY_M_S2;
        for i in 0..4 {
            assert!(
                (la.normal_n[i] - lb.normal_n[i]).abs() < LOAD_TOL * w,
                "{k} {i}: {} {}",
                la.normal_n[i],
                lb.normal_n[i]
            );
        }
    }
    // Most headings stand on this 14 degree hillside: the comparison is not empty.
    assert!(stood >= 6, "{stood}");
}

/// A symmetric tractor on terrain mirrored about its longitudinal axis:
/// the same margins, the roll and the lateral load transfer negated, the
/// tipping side swapped.
#[test]
fn mirrored_terrain_mirrors_a_symmetric_tractor() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let c = tipover::mechanics::ContactSpec {
        stiffness_n_m: [Some(2e5); 4],
        ..c
    };
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let f =
        |x: f64, y: f64| 0.05 * x + 0.2 * y + 0.06 * (0.8 * x + 0.3).sin() * (0.6 * y + 0.2).cos();
    let (e0, n0) = (10.0, -10.0);
    let dem = dem_of(41, 41, 0.5, |e, n| f(e - e0, n - n0));
    let mirrored = dem_of(41, 41, 0.5, |e, n| f(e - e0, -(n - n0)));
    const SOLVER_TOL_RAD: f64 = 1e-6;
    let p = Placement {
        col: 20.0,
        row: 20.0,
        yaw_rad: 0.0,
        accel_m_s2: DVec3::ZERO,
    };
    let a = place(&dem, &tv, &p, true).unwrap();
    let b = place(&mirrored, &tv, &p, true).unwrap();
    assert!((a.roll_margin_rad - b.roll_margin_rad).abs() < SOLVER_TOL_RAD);
    assert!((a.pitch_margin_rad - b.pitch_margin_rad).abs() < SOLVER_TOL_RAD);
    assert!(
        (a.roll_rad + b.roll_rad).abs() < SOLVER_TOL_RAD
            && (a.pitch_rad - b.pitch_rad).abs() < SOLVER_TOL_RAD
    );
    // The two DEMs round their f32 heights from different bases.
    assert!((a.cross_slope_rad + b.cross_slope_rad).abs() < F32_HEIGHTS_TOL_RAD);
    assert_ne!(a.roll_side, b.roll_side);
    let (la, lb) = (a.loads.unwrap(), b.loads.unwrap());
    assert!((la.ltr + lb.ltr).abs() < LOAD_TOL, "{} {}", la.ltr, lb.ltr);
}

/// On the sample hillside (`docs/sample-dem/`) the sprung tractor stands at
/// these poses, with margins close to the mean of the eight neighbouring
/// cells' at the same heading. The first-generation core stalled at each
/// of these (Newton rocking a tyre on and off the edge of its segment):
/// they were dots of "cannot stand" on a map that stands.
///
/// Close is within 1 degree: the 2 m cells' relief changes from cell to
/// cell under a vehicle of about that size, and a pose that settled
/// elsewhere (another stance, a tyre lifted) is degrees off.
const NEIGHBOURS_TOL_RAD: f64 = 1.0 * std::f64::consts::PI / 180.0;

#[test]
fn where_the_search_stalled_the_pose_stands_among_its_neighbours() {
    let root = format!("{}/../../docs/sample-dem", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(format!("{root}/tractor-on-tyres.toml")).unwrap();
    let f = tipover::file::parse_vehicle(&text).unwrap();
    let tv = TerrainVehicle::new(&f.vehicle, &f.contacts).unwrap();
    let dem = tipover_terrain::read_dem(
        std::path::Path::new(&format!("{root}/hillside.tif")),
        tipover_terrain::geotiff::ReadOptions::DEFAULT,
    )
    .unwrap();
    // (column, row, heading in 24ths of a turn)
    for (c, r, k) in [(52, 61, 15), (52, 75, 15), (129, 160, 16), (130, 160, 20)] {
        let yaw_rad = std::f64::consts::TAU * k as f64 / 24.0;
        let at = |dc: i32, dr: i32| {
            let p = Placement {
                col: (c + dc) as f64,
                row: (r + dr) as f64,
                yaw_rad,
                accel_m_s2: DVec3::ZERO,
            };
            place(&dem, &tv, &p, false)
                .unwrap_or_else(|e| panic!("cell ({}, {}) heading {k}: {e}", c + dc, r + dr))
        };
        let centre = at(0, 0);
        let around: Vec<_> = (-1..=1)
            .flat_map(|dr| (-1..=1).map(move |dc| (dc, dr)))
            .filter(|&d| d != (0, 0))
            .map(|(dc, dr)| at(dc, dr))
            .collect();
        type Margin = fn(&tipover_terrain::placement::Standing) -> f64;
        let roll: Margin = |s| s.roll_margin_rad;
        let pitch: Margin = |s| s.pitch_margin_rad;
        for (what, m) in [("roll", roll), ("pitch", pitch)] {
            let mean = around.iter().map(m).sum::<f64>() / around.len() as f64;
            assert!(
                (m(&centre) - mean).abs() < NEIGHBOURS_TOL_RAD,
                "cell ({c}, {r}) heading {k}: {what} margin {} against its neighbours' mean {mean}",
                m(&centre)
            );
        }
    }
}

/// On a plane the pivoting-axle tractor tips forward or back over its
/// axles as the same tractor with a rigid axle does: its front or rear
/// margin from the core's modes is the closed form's (the pivot's own
/// lines are lateral). Before the mode search held the joint of a body
/// lifting whole, the tip over the front axle was missed: nose down on
/// 10 degrees the margin read 63.1 degrees (over the rear axle) where the
/// closed form gives 23.7.
#[test]
fn a_pivoting_axle_tractor_tips_over_its_axles_as_the_rigid_one_on_a_plane() {
    let (rigid, rc) = vehicle("mazzetto2013-conventional.toml");
    let (pivot, pc) = vehicle("examples/conventional-pivot.toml");
    let (rigid, pivot) = (
        TerrainVehicle::new(&rigid, &rc).unwrap(),
        TerrainVehicle::new(&pivot, &pc).unwrap(),
    );
    let slope = 10f64.to_radians();
    let dem = plane(slope, 0.4);
    for k in 0..12 {
        let p = at_centre(yaw_of(TAU_12 * k as f64, slope, 0.4));
        let closed = place(&dem, &rigid, &p, false).unwrap();
        assert_eq!(closed.method, Method::ClosedForm);
        let core = place(&dem, &pivot, &p, false).unwrap();
        assert_eq!(core.method, Method::Core);
        assert!(
            (core.pitch_margin_rad - closed.pitch_margin_rad).abs() < RIGID_CONTACT_TOL_RAD,
            "heading {k}: pivot {} against the closed form {}",
            core.pitch_margin_rad.to_degrees(),
            closed.pitch_margin_rad.to_degrees()
        );
        // Across the slope (headings 3 and 9) front and rear have the same
        // index, 100 (within the f32 heights' tilt of the plane, about 1e-8
        // rad along it): either is the weakest.
        if k % 6 != 3 {
            assert_eq!(core.pitch_side, closed.pitch_side, "heading {k}");
        } else {
            assert!(
                (closed.si_pitch - 100.0).abs() < 1e-5,
                "heading {k}: {closed:?}"
            );
        }
    }
}

/// A twelfth of a turn.
const TAU_12: f64 = std::f64::consts::TAU / 12.0;
