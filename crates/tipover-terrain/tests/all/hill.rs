//! A smooth hill on a coarse DEM (issue 16, defect 7): a vehicle much
//! smaller than a cell stands on a locally smooth surface, so each cell's
//! smallest margin is that of the tangent plane there, and neighbouring
//! cells differ only as their slopes do.
//!
//! The hill is the paraboloid z = -(x^2 + y^2) / (2 R), R = 3000 m, on 90 m
//! cells of a projected (UTM-like) DEM, its summit near the middle cell:
//! the local slope atan(r / R) is 5 degrees 262 m from the summit (2.9
//! cells) and 15 degrees at 804 m (8.9 cells). The summit is off the grid
//! by a fraction of a cell (a fall line exactly along a diagonal of the
//! grid is `core_defects.rs`'s case). The bicubic surface reproduces a
//! quadratic exactly, so the ground under the vehicle is the paraboloid
//! itself, whose tangent plane turns by 1 / R = 3.3e-4 rad a metre: over
//! the footprint (about a metre from its centre) the plane fitted under it
//! is the tangent plane at the rear axle centre within 4e-4 rad (0.02
//! degree), and the curvature lifts the contacts off that plane by 0.2 mm.
//!
//! The reference is the tangent plane at the cell's centre: the same map
//! cell (24 headings seen from above) on a plane DEM of that slope and
//! aspect, where the rigid tractor has the closed forms of the support
//! polygon (`riskmap.rs` has them equal to `tilt`'s) and the one on tyres
//! the core on the plane.

use tipover_terrain::dem::Dem;
use tipover_terrain::placement::TerrainVehicle;
use tipover_terrain::riskmap::{evaluate_cell, run, CellRisk, CellStatus, RiskOptions, Warm};

use crate::common::{dem_of, plane};

const R_M: f64 = 3000.0;
const CELL_M: f64 = 90.0;
/// Cells each way from the middle: the corners are about 21 degrees steep,
/// the middles of the edges 17.
const HALF: usize = 10;
/// The summit's offset from the middle cell's centre, cells east and north.
const SUMMIT: (f64, f64) = (0.3, 0.2);
const HEADINGS: RiskOptions = RiskOptions {
    headings: 24,
    speed_m_s: 0.0,
    turn_radius_m: None,
};
/// Each cell against its tangent plane (issue 16: 0.1 degree).
const TANGENT_PLANE_TOL_DEG: f64 = 0.1;
/// Two neighbouring cells' margins differ as their tangent planes' do,
/// within this: the tangent planes stand for the ground under the
/// vehicle within 0.02 degree (above), in the same way at neighbouring
/// cells.
const NEIGHBOURS_TOL_DEG: f64 = 0.02;

/// The summit's offset to the east and north of cell (col, row), m.
fn from_summit(east_m: f64, north_m: f64) -> (f64, f64) {
    let c = HALF as f64 * CELL_M;
    (
        east_m - c - SUMMIT.0 * CELL_M,
        north_m + c - SUMMIT.1 * CELL_M,
    )
}

/// The hill's DEM, 2 HALF + 1 cells a side, the summit 500 m up.
fn hill() -> Dem {
    dem_of(2 * HALF + 1, 2 * HALF + 1, CELL_M, |e, n| {
        let (x, y) = from_summit(e, n);
        500.0 - (x * x + y * y) / (2.0 * R_M)
    })
}

/// The slope (rad) and the uphill azimuth (anticlockwise from east, rad)
/// of the tangent plane at cell (col, row).
fn tangent(col: usize, row: usize) -> (f64, f64) {
    let (x, y) = from_summit(col as f64 * CELL_M, -(row as f64) * CELL_M);
    // grad z = -(x, y) / R: uphill toward the summit.
    ((x.hypot(y) / R_M).atan(), (-y).atan2(-x))
}

/// The smallest margin over the map's headings of the same vehicle on a
/// plane DEM of `slope` rising toward `uphill`, degrees.
fn plane_margin_deg(tv: &TerrainVehicle, slope: f64, uphill: f64) -> f64 {
    let dem = plane(slope, uphill);
    let cell = evaluate_cell(&dem, tv, 10, 10, &HEADINGS, &mut Warm::new(&HEADINGS));
    assert_eq!(cell.status, CellStatus::Stands);
    (cell.margin_rad as f64).to_degrees()
}

/// The hill's map for the vehicle file `file` against the tangent planes,
/// at the cells of local slope up to `max_slope_deg`.
fn on_the_hill(file: &str, max_slope_deg: f64) {
    let text =
        std::fs::read_to_string(format!("{}/../../{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let f = tipover::file::parse_vehicle(&text).unwrap();
    let tv = TerrainVehicle::new(&f.vehicle, &f.contacts).unwrap();
    let dem = hill();
    let n = dem.cols();
    let mut cells: Vec<CellRisk> = Vec::new();
    run(
        &dem,
        &tv,
        &HEADINGS,
        4,
        |_, band: &[CellRisk]| -> Result<(), ()> {
            cells.extend_from_slice(band);
            Ok(())
        },
        |_| {},
    )
    .unwrap();
    // The border cells' surface leans on nodes extended past the raster
    // (linearly: not the paraboloid): the interior is compared.
    let interior = |c: usize, r: usize| (1..n - 1).contains(&c) && (1..n - 1).contains(&r);
    let mut residual = vec![f64::NAN; n * n];
    let mut worst: f64 = 0.0;
    let mut checked_slopes = Vec::new();
    for r in 0..n {
        for c in 0..n {
            if !interior(c, r) {
                continue;
            }
            let cell = cells[r * n + c];
            assert_eq!(cell.status, CellStatus::Stands, "{file}: cell ({c}, {r})");
            let (slope, uphill) = tangent(c, r);
            if slope.to_degrees() > max_slope_deg {
                continue;
            }
            let want = plane_margin_deg(&tv, slope, uphill);
            let got = (cell.margin_rad as f64).to_degrees();
            residual[r * n + c] = got - want;
            worst = worst.max((got - want).abs());
            assert!(
                (got - want).abs() < TANGENT_PLANE_TOL_DEG,
                "{file}: cell ({c}, {r}), local slope {:.2} degrees: margin {got:.3} degrees against the tangent plane's {want:.3}",
                slope.to_degrees()
            );
            checked_slopes.push(slope.to_degrees());
        }
    }
    // Cells of local slopes about 5 and 15 degrees were among them.
    for slope_deg in [5.0, 15.0] {
        assert!(checked_slopes.iter().any(|s| (s - slope_deg).abs() < 0.3));
    }
    // Neighbours: the difference of margins is the tangent planes'.
    let mut worst_step: f64 = 0.0;
    for r in 0..n {
        for c in 0..n {
            for (dc, dr) in [(1, 0), (0, 1)] {
                let (c2, r2) = (c + dc, r + dr);
                if !(interior(c, r) && c2 < n && r2 < n && interior(c2, r2)) {
                    continue;
                }
                let d = residual[r2 * n + c2] - residual[r * n + c];
                if d.is_nan() {
                    continue; // a cell steeper than compared
                }
                worst_step = worst_step.max(d.abs());
                assert!(
                    d.abs() < NEIGHBOURS_TOL_DEG,
                    "{file}: cells ({c}, {r}) and ({c2}, {r2}) differ from their tangent planes by {:.4} and {:.4} degrees",
                    residual[r * n + c],
                    residual[r2 * n + c2]
                );
            }
        }
    }
    eprintln!(
        "{file}: {} cells of local slope {:.1} to {:.1} degrees: margins within {worst:.4} degree of the tangent planes', neighbours' residuals within {worst_step:.4}",
        checked_slopes.len(),
        checked_slopes.iter().copied().fold(f64::INFINITY, f64::min),
        checked_slopes.iter().copied().fold(0.0, f64::max)
    );
}

/// The shipped conventional tractor, rigid tyres: the closed forms on each
/// tangent plane; on the hill (not a plane) the core with the stiff
/// default of MODEL section 10, within some thousandths of a degree of
/// them.
#[test]
fn on_a_smooth_hill_the_rigid_tractor_s_margins_are_the_tangent_planes() {
    on_the_hill("vehicles/mazzetto2013-conventional.toml", 90.0);
}

/// The same tractor on tyres of 200 kN/m: the core on each tangent plane
/// and on the hill, every interior cell (to 21 degrees of local slope,
/// past tyre 0's lift at 20.75 degrees at some headings).
#[test]
fn on_a_smooth_hill_the_tractor_on_tyres_has_the_tangent_planes_margins() {
    on_the_hill("docs/sample-dem/tractor-on-tyres.toml", 90.0);
}
