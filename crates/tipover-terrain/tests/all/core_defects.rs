//! Defects of the statics core (`tipover::mechanics`) found from the
//! terrain, each a failing test marked ignored with its figures, for the
//! core's owner: they pass when the core is fixed.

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
/// (9.6 to 15.4 degrees).
#[test]
#[ignore = "core: Solver::place from the rim on the fitted plane over 16 cm of twist ends on two diagonal tyres at 4.0 W, then oscillates to its iteration limit: NoNeighbour (a tip) where the tractor stands at 12.1 degrees"]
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
