//! One evaluation of the stability kernel: placement on the circle, support
//! polygon, indices and margins. Run: `cargo bench -p tipover-bench --bench stability`.

use divan::black_box;
use tipover::publication::paper_index::PaperSetup;
use tipover::scenarios::circle::CircleSetup;

fn main() {
    divan::main();
}

fn vehicle(tractor: &str) -> tipover::vehicle::Vehicle {
    match tractor {
        "articulated" => tipover_bench::articulated(),
        _ => tipover_bench::conventional(),
    }
}

/// Physical mode, one (slope, phi) point on the circle as `tipover circle`
/// computes it: placement (gravity into the body frame), indices and both
/// tilt margins, the support polygon built once per steering state.
#[divan::bench(args = ["articulated", "conventional"])]
fn physical_evaluation(bencher: divan::Bencher, tractor: &str) {
    let setup = CircleSetup::new(&vehicle(tractor), 5.0).unwrap();
    let mut phi = 0.0f64;
    bencher.bench_local(|| {
        phi += 0.01;
        let s = setup.evaluate(black_box(0.35), black_box(phi)).unwrap();
        black_box((
            s.si_roll,
            s.si_pitch,
            s.roll_margin_rad(),
            s.pitch_margin_rad(),
        ))
    });
}

/// The same point from scratch: the stance placed in plane coordinates, its
/// support polygon built (convex hull of the eight contact ends), indices and
/// margins.
#[divan::bench(args = ["articulated", "conventional"])]
fn physical_from_scratch(bencher: divan::Bencher, tractor: &str) {
    let setup = CircleSetup::new(&vehicle(tractor), 5.0).unwrap();
    let gravity = tipover::ground::GroundPlane::circle_scenario(0.35)
        .unwrap()
        .gravity_m_s2();
    let mut phi = 0.0f64;
    bencher.bench_local(|| {
        phi += 0.01;
        let stance = setup.stance_at(black_box(phi)).unwrap();
        let s = tipover::measures::stability::evaluate(&stance, black_box(gravity)).unwrap();
        black_box((
            s.si_roll,
            s.si_pitch,
            s.roll_margin_rad(),
            s.pitch_margin_rad(),
        ))
    });
}

/// The convex hull alone.
#[divan::bench]
fn support_polygon(bencher: divan::Bencher) {
    let setup = CircleSetup::new(&tipover_bench::conventional(), 5.0).unwrap();
    let stance = setup.stance_at(1.0).unwrap();
    bencher.bench_local(|| {
        black_box(
            tipover::geometry::support_polygon::SupportPolygon::from_contacts(black_box(
                &stance.contacts,
            )),
        )
    });
}

/// Paper mode, one point.
#[divan::bench(args = ["articulated", "conventional"])]
fn paper_evaluation(bencher: divan::Bencher, tractor: &str) {
    let setup = PaperSetup::new(&vehicle(tractor), 5.0).unwrap();
    let mut phi = 0.0f64;
    bencher.bench_local(|| {
        phi += 0.01;
        black_box(setup.evaluate(black_box(0.35), black_box(phi)))
    });
}

/// Static overturn angle for one heading.
#[divan::bench]
fn static_overturn(bencher: divan::Bencher) {
    let stance = tipover_bench::conventional().stance_straight();
    let mut h = 0.0f64;
    bencher.bench_local(|| {
        h += 0.01;
        black_box(tipover::measures::overturn::static_overturn(
            &stance,
            black_box(h),
        ))
    });
}
