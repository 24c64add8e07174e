//! Defects of the statics core (`tipover::mechanics`) found from the
//! terrain, kept as regression tests: each comment says what the core did
//! before its fix.

use glam::{DVec2, DVec3};
use tipover::mechanics::placement::settle;
use tipover_terrain::placement::{place, Placement, TerrainVehicle};
use tipover_terrain::surface::{Site, TerrainGround};

use crate::common::{dem_of, vehicle};

/// A contour whose cross-slope falls from 0.2 to 0 under the tractor
/// (east 25 to 26.2 m): 16 cm of twist between its axles. The core's own
/// set-down (`mechanics::placement::settle`: the rim on the plane fitted
/// under the contact ends, then `Solver::place`) starts two diagonal tyres
/// 4 cm into the ground; the placed search converges on those two tyres
/// alone carrying 4.0 times the weight (the grips, holding where the ends
/// first were, pinch the body down), then, once the lifted ends let go,
/// oscillates between two poses (energy 6040.31 and 6040.34 J) until its
/// 200 iterations run out: no equilibrium, read as a tip. The same tractor
/// lowered onto the ground until its first end touches (what
/// `placement::place` does) stands there, on three tyres, at a lateral
/// margin of 12.1 degrees, as its neighbours half a metre either way do
/// (9.6 to 15.4 degrees). The terrain lowers the vehicle and lets the
/// grips take hold where it touches (`Solver::place_touching`); the core's
/// `settle` still sets the rim on the fitted plane.
#[test]
#[ignore = "core: settle sets the rim on the plane fitted over 16 cm of twist (two diagonal tyres 4 cm deep) and its grips take hold there: no equilibrium where the tractor lowered onto the ground stands at 12.1 degrees"]
fn the_core_s_set_down_on_twisted_ground_finds_the_equilibrium() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let s = |e: f64| 0.8 * ((e - 10.0) / 4.0).clamp(0.0, 1.0) * ((26.0 - e) / 4.0).clamp(0.0, 1.0);
    let dem = dem_of(81, 21, 0.5, |e, n| s(e) * (n + 5.0));
    let (col, row) = (50.0, 10.0); // east 25 m, north -5 m
    let lowered = place(
        &dem,
        &tv,
        &Placement {
            col,
            row,
            yaw_rad: 0.0,
            accel_m_s2: DVec3::ZERO,
        },
        false,
    )
    .expect("lowered onto the ground, the tractor stands");
    assert!(lowered.roll_margin_rad > 10f64.to_radians());
    let ground = TerrainGround::new(&dem, Site::new(&dem, col, row).unwrap());
    let g = DVec3::new(0.0, 0.0, -tipover::STANDARD_GRAVITY_M_S2);
    let r = settle(tv.evaluator().model(), &ground, DVec2::X, g);
    assert!(r.is_ok(), "{:?}", r.err());
}

/// The paraboloid hill of `hill.rs`, its summit on a node: at a cell on
/// the diagonal through the summit (3 cells east, 3 north of it, slope
/// 7.3 degrees) the shipped tractor heading north-east, straight down
/// the fall line, stands on all four tyres, symmetric left to right, and
/// the core's modes find no lateral tipping mode at all. The convex hull
/// of the loaded ends (`Modes::hull`) sorts them by their coordinate
/// along the vehicle: the four ends of an axle have that coordinate equal
/// but for rounding (8.900244374921e-7 to 8.900244375619e-7 m here, out of
/// order with their lateral positions), and the monotone chain, which
/// takes such points as collinear within 1e-12, drops the rear right outer
/// end: the right side of the hull runs from the rear right inner end to
/// the front right outer one, and a turn about it presses the dropped end
/// into the ground, so it is no mode, nor its mirror on the left. The cell
/// has no answer (`NoMode("lateral")`). On the hill, 5 of 8664 poses, all
/// heading exactly along a diagonal fall line, go so.
#[test]
fn a_vehicle_straight_down_a_diagonal_fall_line_has_lateral_modes() {
    let (v, c) = vehicle("mazzetto2013-conventional.toml");
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let dem = dem_of(21, 21, 90.0, |e, n| {
        let (x, y) = (e - 900.0, n + 900.0);
        500.0 - (x * x + y * y) / 6000.0
    });
    let p = Placement {
        col: 13.0,
        row: 7.0,
        yaw_rad: std::f64::consts::FRAC_PI_4,
        accel_m_s2: DVec3::ZERO,
    };
    let got = place(&dem, &tv, &p, false);
    assert!(got.is_ok(), "{:?}", got.err());
}

/// The tractor on tyres of 200 kN/m (`docs/sample-dem/`) on a flat ground
/// under the gravity of a plane tilted by 21.0121 degrees, its nose at
/// -153.2009 degrees from uphill: the evaluator (the core set down level
/// and settled under that gravity, `Solver::place`) finds no equilibrium,
/// "the vehicle tips over", where at 21.0 and 21.05 degrees it stands
/// with margins of 25.5 and 14.4 degrees (lateral and longitudinal), and
/// `tilt` at that heading has tyre 0 lift at 20.75 degrees and the tip at
/// 34.79. A cell of the hill of `hill.rs` has that tangent plane.
#[test]
fn the_evaluator_settles_just_past_a_lift() {
    let root = format!("{}/../../docs/sample-dem", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(format!("{root}/tractor-on-tyres.toml")).unwrap();
    let f = tipover::file::parse_vehicle(&text).unwrap();
    let ev =
        tipover::measures::evaluator::Evaluator::new(&f.vehicle, f.vehicle.straight(), &f.contacts)
            .unwrap();
    let heading = (-153.2009f64).to_radians();
    let g = |deg: f64| {
        tipover::scenarios::tilt::tilted_gravity(ev.stance().longitudinal, heading)(
            deg.to_radians(),
        )
    };
    let margin = |deg: f64| {
        let s = ev.evaluate(g(deg)).expect("stands");
        s.roll_margin_rad().min(s.pitch_margin_rad())
    };
    let (before, after) = (margin(21.0), margin(21.05));
    let m = margin(21.0121);
    // Between its neighbours' margins: the same equilibrium branch.
    assert!(
        m <= before.max(after) && m >= before.min(after),
        "{before} {m} {after}"
    );
}
