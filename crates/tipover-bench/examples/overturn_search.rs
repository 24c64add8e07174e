//! The statics core's overturn search for one heading (2 degrees from
//! uphill), the pivoting-axle tractor on its stops, repeated `n` times,
//! for instruction counts:
//! `valgrind --tool=callgrind target/release/examples/overturn_search 2 60000`
//! and with 1; the difference is the instructions of one search. The
//! second argument is the tyres' stiffness, N/m (0: the rigid contacts).

use tipover::mechanics::ContactSpec;
use tipover::scenarios::tilt::tilt;

fn main() {
    let arg = |i: usize, default: f64| {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(default)
    };
    let n = arg(1, 1.0) as usize;
    let k = arg(2, 0.0);
    let v = tipover_bench::conventional_pivot();
    let mut c = ContactSpec::defaults(&v);
    if k > 0.0 {
        c.stiffness_n_m = [Some(k); 4];
    }
    for _ in 0..n {
        let r = tilt(&v, &c, 2f64.to_radians(), None).expect("the shipped tractor tilts");
        std::hint::black_box(r);
    }
}
