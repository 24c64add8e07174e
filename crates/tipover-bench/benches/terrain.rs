//! Terrain: one pose (equilibrium on the DEM and measures) of the shipped
//! conventional tractor with its pivoting axle on a wavy slope and on a
//! plane, on the statics core; one risk-map cell (24 headings) of a rigid
//! tractor where the closed forms apply (a plane DEM); and a block of the
//! risk map asked for (the pivoting-axle tractor, 24 headings) on both
//! cores, from which the 1000 x 1000 map's time follows.
//! Run: `cargo bench -p tipover-bench --bench terrain`.

use divan::black_box;
use tipover::mechanics::ContactSpec;
use tipover_terrain::dem::{Crs, Dem, Georef};
use tipover_terrain::placement::{place, Placement, TerrainVehicle};
use tipover_terrain::riskmap::{evaluate_cell, RiskOptions, Warm};

fn main() {
    divan::main();
}

/// A 40 x 40 DEM of 1 m cells: a 15 % slope with a wave on it.
fn hills(wave_m: f64) -> Dem {
    let n = 40;
    let h: Vec<f64> = (0..n * n)
        .map(|k| {
            let (c, r) = ((k % n) as f64, (k / n) as f64);
            0.15 * r + wave_m * (0.4 * c).sin() * (0.3 * r).cos()
        })
        .collect();
    let g = Georef {
        x0: 0.0,
        y0: 0.0,
        dx: 1.0,
        dy: -1.0,
        crs: Crs::Projected {
            epsg: Some(32632),
            unit_m: 1.0,
        },
        geokeys: None,
    };
    Dem::from_heights("bench", n, n, &h, g).unwrap()
}

/// The benchmark's vehicle, `vehicles/examples/conventional-pivot.toml`,
/// on tyre springs of 200 kN/m.
fn sprung_pivot() -> TerrainVehicle {
    let v = tipover_bench::conventional_pivot();
    let c = ContactSpec {
        stiffness_n_m: [Some(2e5); 4],
        ..ContactSpec::defaults(&v)
    };
    TerrainVehicle::new(&v, &c).unwrap()
}

/// Amplitude of the wave on the slope, m: gentle field undulation.
const WAVE_M: f64 = 0.05;

const OPTIONS: RiskOptions = RiskOptions {
    headings: 24,
    speed_m_s: 0.0,
    turn_radius_m: None,
};

fn cells() -> impl Iterator<Item = (usize, usize)> + Clone {
    (0..6).map(|k| (12 + 3 * k, 15 + 2 * k))
}

/// The benchmark measures cells where the vehicle stands at every heading
/// (a cell that tips at its first heading returns at once and would flatter
/// the figure).
fn check_stands(dem: &Dem, tv: &TerrainVehicle) {
    for (c, r) in cells() {
        let got = evaluate_cell(dem, tv, c, r, &OPTIONS, &mut Warm::new(&OPTIONS));
        assert_eq!(
            got.status,
            tipover_terrain::riskmap::CellStatus::Stands,
            "cell ({c}, {r}): {got:?}"
        );
    }
}

/// One pose (equilibrium on the terrain and measures, no loads) of
/// `vehicles/examples/conventional-pivot.toml` as the file has it (rigid
/// contacts), on the wavy slope: the core solves, and with rigid contacts
/// on uneven ground finds no front or rear tipping mode (`NoMode`, a known
/// problem of the core); the cost is that of the solve and the modes all
/// the same.
#[divan::bench(sample_count = 50, sample_size = 1)]
fn pose_pivot_rigid_contacts_on_waves(bencher: divan::Bencher) {
    let v = tipover_bench::conventional_pivot();
    let tv = TerrainVehicle::new(&v, &ContactSpec::defaults(&v)).unwrap();
    let dem = hills(WAVE_M);
    let mut k = 0usize;
    bencher.bench_local(|| {
        k += 1;
        let p = Placement {
            col: 12.0 + (k % 7) as f64,
            row: 15.0 + (k % 5) as f64,
            yaw_rad: (k % 24) as f64 * std::f64::consts::TAU / 24.0,
            accel_m_s2: glam::DVec3::ZERO,
        };
        black_box(place(&dem, &tv, black_box(&p), false).is_ok())
    });
}

/// The same file on a plane DEM (the core from the level equilibrium).
#[divan::bench(sample_count = 50, sample_size = 1)]
fn pose_pivot_rigid_contacts_on_a_plane(bencher: divan::Bencher) {
    let v = tipover_bench::conventional_pivot();
    let tv = TerrainVehicle::new(&v, &ContactSpec::defaults(&v)).unwrap();
    let dem = hills(0.0);
    let mut k = 0usize;
    bencher.bench_local(|| {
        k += 1;
        let p = Placement {
            col: 12.0 + (k % 7) as f64,
            row: 15.0 + (k % 5) as f64,
            yaw_rad: (k % 24) as f64 * std::f64::consts::TAU / 24.0,
            accel_m_s2: glam::DVec3::ZERO,
        };
        black_box(place(&dem, &tv, black_box(&p), false).unwrap())
    });
}

/// The benchmark's vehicle, `vehicles/examples/conventional-pivot.toml`,
/// on tyre springs of 200 kN/m, one pose on the wavy slope (whatever the
/// core answers: an equilibrium with its modes, or none).
#[divan::bench(sample_count = 50, sample_size = 1)]
fn pose_pivot_tyre_springs_on_waves(bencher: divan::Bencher) {
    let tv = sprung_pivot();
    let dem = hills(WAVE_M);
    let mut k = 0usize;
    bencher.bench_local(|| {
        k += 1;
        let p = Placement {
            col: 12.0 + (k % 7) as f64,
            row: 15.0 + (k % 5) as f64,
            yaw_rad: (k % 24) as f64 * std::f64::consts::TAU / 24.0,
            accel_m_s2: glam::DVec3::ZERO,
        };
        black_box(place(&dem, &tv, black_box(&p), false).is_ok())
    });
}

/// A rigid tractor on a plane DEM: the closed forms, no core solve.
#[divan::bench]
fn cell_24_headings_rigid_on_a_plane(bencher: divan::Bencher) {
    let v = tipover_bench::conventional();
    let tv = TerrainVehicle::new(&v, &ContactSpec::defaults(&v)).unwrap();
    let dem = hills(0.0);
    check_stands(&dem, &tv);
    let mut it = cells().cycle();
    bencher.bench_local(|| {
        let (c, r) = it.next().unwrap();
        black_box(evaluate_cell(
            &dem,
            &tv,
            c,
            r,
            black_box(&OPTIONS),
            &mut Warm::new(&OPTIONS),
        ))
    });
}

/// Cells of the risk-map block: 8 x 8 on the wavy slope, where the
/// vehicle's footprint is on the raster at every heading.
const BLOCK: usize = 8;

/// A block of the risk map the issue asks for: `BLOCK` x `BLOCK` cells of
/// the wavy slope, 24 headings each, of the shipped pivoting-axle tractor
/// on tyre springs of 200 kN/m, the cells in parallel on every core as
/// `tipover riskmap` computes them. Every cell stands at every heading
/// (checked), so all 24 poses of each are solved: a 1000 x 1000 map
/// takes 1e6 / 64 times one iteration. (With the file's rigid contacts
/// most cells have no answer at some heading and stop there, which would
/// flatter the figure.)
#[divan::bench(sample_count = 5, sample_size = 1)]
fn riskmap_block_8x8_pivot_24_headings_all_cores(bencher: divan::Bencher) {
    use rayon::prelude::*;
    let tv = sprung_pivot();
    let dem = hills(WAVE_M);
    let block: Vec<(usize, usize)> = (0..BLOCK * BLOCK)
        .map(|k| (16 + k % BLOCK, 16 + k / BLOCK))
        .collect();
    let map = |block: &[(usize, usize)]| {
        block
            .par_iter()
            .map(|&(c, r)| {
                evaluate_cell(
                    &dem,
                    &tv,
                    c,
                    r,
                    black_box(&OPTIONS),
                    &mut Warm::new(&OPTIONS),
                )
            })
            .collect::<Vec<_>>()
    };
    for (cell, got) in block.iter().zip(map(&block)) {
        assert_eq!(
            got.status,
            tipover_terrain::riskmap::CellStatus::Stands,
            "cell {cell:?}: {got:?}"
        );
    }
    bencher.bench_local(|| black_box(map(&block)));
}
