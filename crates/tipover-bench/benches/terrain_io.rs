//! Terrain input: reading a path of 5 000 to 40 000 points as GPX and as
//! CSV (the text in memory, so that the parser alone is measured). Both
//! readers are linear in the points: the time per point stays the same
//! from 5 000 to 40 000. GPX was quadratic (line numbers counted from the
//! start of the text for every point): on the 2-core development machine,
//! fastest of 10, 163 / 648 / 2 565 / 10 160 ms before and 6.7 / 13.7 /
//! 28.5 / 59.6 ms after, 24 to 170 times faster; CSV 0.76 to 5.9 ms.
//! Run: `cargo bench -p tipover-bench --bench terrain_io`.

use divan::black_box;
use tipover_terrain::path::{read_csv, read_gpx};

fn main() {
    divan::main();
}

const POINTS: [usize; 4] = [5_000, 10_000, 20_000, 40_000];

/// A GPX track of `n` points a second apart, northward from (11, 46)
/// at about 1 m a point, each on its own lines with its time, as GPS
/// loggers write them.
fn gpx(n: usize) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"bench\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n <trk><trkseg>\n",
    );
    for k in 0..n {
        let (h, m, sec) = (k / 3600, (k / 60) % 60, k % 60);
        s.push_str(&format!(
            "  <trkpt lat=\"{:.7}\" lon=\"11.0000000\">\n   <ele>500.0</ele>\n   <time>2024-05-01T{:02}:{:02}:{:02}Z</time>\n  </trkpt>\n",
            46.0 + 9e-6 * k as f64,
            h % 24,
            m,
            sec
        ));
    }
    s.push_str(" </trkseg></trk>\n</gpx>\n");
    s
}

/// The same track as CSV (lon, lat, time).
fn csv(n: usize) -> String {
    let mut s = String::from("lon,lat,time_s\n");
    for k in 0..n {
        s.push_str(&format!("11.0000000,{:.7},{k}\n", 46.0 + 9e-6 * k as f64));
    }
    s
}

#[divan::bench(args = POINTS, sample_count = 10)]
fn gpx_read(bencher: divan::Bencher, n: usize) {
    let text = gpx(n);
    bencher.bench(|| {
        read_gpx("bench.gpx", black_box(&text))
            .unwrap()
            .points
            .len()
    });
}

#[divan::bench(args = POINTS, sample_count = 10)]
fn csv_read(bencher: divan::Bencher, n: usize) {
    let text = csv(n);
    bencher.bench(|| {
        read_csv("bench.csv", black_box(&text))
            .unwrap()
            .points
            .len()
    });
}
