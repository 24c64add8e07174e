//! The statics core: one equilibrium with its measures on a height field,
//! and the full overturn search for one heading with a pivoting axle on its
//! stops and tyre springs. Run: `cargo bench -p tipover-bench --bench core`.

use divan::black_box;
use glam::{DVec2, DVec3};
use tipover::ground::HeightField;
use tipover::mechanics::{ContactSpec, Model, Modes, Solver, State};
use tipover::scenarios::tilt::tilt;

fn main() {
    divan::main();
}

fn springs(v: &tipover::vehicle::Vehicle) -> ContactSpec {
    ContactSpec {
        stiffness_n_m: [Some(2e5), Some(2e5), Some(3e5), Some(3e5)],
        ..ContactSpec::defaults(v)
    }
}

/// A rolling height field (a gentle wave over a 10 degree slope), 2 m cells.
fn field() -> Vec<f64> {
    let n = 21;
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            0.18 * (j * 2.0 - 20.0) + 0.05 * (0.7 * i).sin() * (0.5 * j).cos()
        })
        .collect()
}

/// One equilibrium of the pivoting-axle tractor on tyre springs on a height
/// field, from the one a step before (as a path or a risk map goes on), and
/// its tipping modes with index and margins.
#[divan::bench]
fn equilibrium_and_measures_on_a_height_field(bencher: divan::Bencher) {
    let v = tipover_bench::conventional_pivot();
    let m = Model::new(&v, v.straight(), &springs(&v)).unwrap();
    let heights = field();
    let f = HeightField::new(
        DVec2::new(-20.0, -20.0),
        DVec2::splat(2.0),
        21,
        21,
        &heights,
    )
    .unwrap();
    let solver = Solver::new(&m, &f);
    let g = DVec3::new(0.0, 0.0, -tipover::STANDARD_GRAVITY_M_S2);
    let mut start = State::REFERENCE;
    start.config.position_m.z = 0.0;
    let base = solver.solve(&mut start, g).unwrap().state;
    let mut dx = 0.0;
    bencher.bench_local(|| {
        dx = if dx > 0.5 { 0.0 } else { dx + 0.01 };
        let mut s = base;
        s.config.position_m.x += dx;
        let eq = solver.solve(&mut s, black_box(g)).unwrap();
        let mm = Modes::new(&m, &eq, g).measures();
        black_box((eq.loads_n, mm.roll_margin_rad))
    });
}

/// The whole overturn search for one heading: tilt raised from level, lift,
/// stop and tip bracketed, with the pivoting axle on its stops and springs.
#[divan::bench(sample_count = 20)]
fn overturn_search_pivot_stops_springs(bencher: divan::Bencher) {
    let v = tipover_bench::conventional_pivot();
    let c = springs(&v);
    bencher.bench_local(|| black_box(tilt(&v, &c, black_box(2.0), None).unwrap()));
}

/// The same search on rigid contacts.
#[divan::bench(sample_count = 20)]
fn overturn_search_pivot_stops_rigid(bencher: divan::Bencher) {
    let v = tipover_bench::conventional_pivot();
    let c = ContactSpec::defaults(&v);
    bencher.bench_local(|| black_box(tilt(&v, &c, black_box(2.0), None).unwrap()));
}
