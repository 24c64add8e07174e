//! Golden tests against the reference publication: Mazzetto, Bietresato,
//! Vidoni (2013), Table 4 (see golden/mazzetto2013/README.md).

use tipover::publication::mazzetto2013::{table4, Table4Cell};

use crate::common::{shipped, workspace};

/// The paper prints whole percent (0.5 of rounding) and describes its
/// construction only in words; 1.0 point covers both (golden README).
const TABLE4_TOLERANCE_POINTS: f64 = 1.0;

/// Cells that are known not to reproduce, with the reason (golden README).
const KNOWN_FAILURES: &[(&str, &str)] = &[(
    "conventional",
    "Table 2's conventional parameters do not reproduce Table 4 under any reading consistent with the articulated one (SPEC section 8)",
)];

struct Published {
    tractor: String,
    phi_deg: f64,
    slope_deg: f64,
    si_roll_percent: f64,
}

fn published() -> Vec<Published> {
    let path = workspace().join("golden/mazzetto2013/table4.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Published {
                tractor: f[0].to_string(),
                phi_deg: f[1].parse().unwrap(),
                slope_deg: f[2].parse().unwrap(),
                si_roll_percent: f[3].parse().unwrap(),
            }
        })
        .collect()
}

fn computed() -> [Table4Cell; 16] {
    table4(
        &shipped("mazzetto2013-articulated.toml"),
        &shipped("mazzetto2013-conventional.toml"),
    )
    .unwrap()
}

/// (published, computed) for each published cell of `tractor`.
fn residuals(tractor: &str) -> Vec<(Published, f64)> {
    let cells = computed();
    published()
        .into_iter()
        .filter(|p| p.tractor == tractor)
        .map(|p| {
            let c = cells
                .iter()
                .find(|c| {
                    c.tractor == p.tractor
                        && (c.phi_rad.to_degrees() - p.phi_deg).abs() < 1e-9
                        && (c.slope_rad.to_degrees() - p.slope_deg).abs() < 1e-9
                })
                .unwrap_or_else(|| {
                    panic!(
                        "no computed cell for {} {} {}",
                        p.tractor, p.phi_deg, p.slope_deg
                    )
                });
            let si = c.si_roll_paper;
            (p, si)
        })
        .collect()
}

#[test]
fn table4_articulated_phi90_within_a_point() {
    let rows = residuals("articulated");
    assert_eq!(rows.len(), 4, "four published articulated cells");
    for (p, si) in &rows {
        let r = si - p.si_roll_percent;
        println!(
            "articulated phi {} slope {}: computed {si:.2}, published {}, residual {r:+.2}",
            p.phi_deg, p.slope_deg, p.si_roll_percent
        );
        assert!(
            r.abs() <= TABLE4_TOLERANCE_POINTS,
            "articulated, slope {}: computed {si:.2} vs published {}",
            p.slope_deg,
            p.si_roll_percent
        );
    }
}

#[test]
fn table4_conventional_is_a_known_failure() {
    let (_, reason) = KNOWN_FAILURES
        .iter()
        .find(|(t, _)| *t == "conventional")
        .unwrap();
    let rows = residuals("conventional");
    assert_eq!(rows.len(), 4);
    let mut failing = 0;
    for (p, si) in &rows {
        let r = si - p.si_roll_percent;
        println!(
            "KNOWN FAILURE conventional phi {} slope {}: computed {si:.2}, published {}, residual {r:+.2} ({reason})",
            p.phi_deg, p.slope_deg, p.si_roll_percent
        );
        if r.abs() > TABLE4_TOLERANCE_POINTS {
            failing += 1;
        }
    }
    assert!(
        failing > 0,
        "the conventional Table 4 column now reproduces: remove it from KNOWN_FAILURES and the golden README, and find out why"
    );
}

#[test]
fn physical_mode_has_none_of_the_paper_artefacts() {
    use tipover::publication::paper_index::PaperSetup;
    use tipover::scenarios::circle::CircleSetup;
    let v = shipped("mazzetto2013-articulated.toml");
    let paper = PaperSetup::new(&v, 5.0).unwrap();
    let physical = CircleSetup::new(&v, 5.0).unwrap();
    // Paper: below 100 on level ground; physical: exactly 100.
    let level_paper = paper.evaluate(0.0, 90f64.to_radians()).unwrap().si_roll;
    assert!(
        level_paper < 99.0,
        "the paper construction's level-ground artefact: {level_paper}"
    );
    let level = physical.evaluate(0.0, 90f64.to_radians()).unwrap();
    assert!((level.si_roll - 100.0).abs() < 1e-9);
    // Paper: the two sides of the circle differ for a symmetric tractor;
    // physical: phi = 90 (downhill outside) and 270 (downhill inside) agree,
    // the polygon and the centre of gravity being symmetric about the chord.
    for slope_deg in [10.0f64, 20.0, 30.0, 40.0] {
        let s = slope_deg.to_radians();
        let p90 = paper.evaluate(s, 90f64.to_radians()).unwrap().si_roll;
        let p270 = paper.evaluate(s, 270f64.to_radians()).unwrap().si_roll;
        assert!((p90 - p270).abs() > 1.0);
        let a = physical.evaluate(s, 90f64.to_radians()).unwrap().si_roll;
        let b = physical.evaluate(s, 270f64.to_radians()).unwrap().si_roll;
        assert!((a - b).abs() < 1e-9, "slope {slope_deg}: {a} vs {b}");
    }
    // Paper: a kink near 2 degrees where the chosen side flips; physical: SI
    // linear in tan(slope), so equal second differences vanish.
    let phi = 90f64.to_radians();
    let si = |deg: f64| physical.evaluate(deg.to_radians(), phi).unwrap().si_roll;
    let t = |deg: f64| f64::tan(deg.to_radians());
    let slope_lo = (si(2.0) - si(0.5)) / (t(2.0) - t(0.5));
    let slope_hi = (si(4.0) - si(2.0)) / (t(4.0) - t(2.0));
    assert!(
        (slope_lo - slope_hi).abs() < 1e-6,
        "{slope_lo} vs {slope_hi}"
    );
}
