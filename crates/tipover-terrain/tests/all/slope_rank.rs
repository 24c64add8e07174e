//! Issue 16, defect 7 on a terrain with relief of its own: on the sample
//! hillside (`docs/sample-dem/`: 2 m cells, a 17 degree slope with a knoll,
//! a gully and a terrace scarp), a cell's smallest margin over the
//! headings must fall as the ground steepens. The review found no rank
//! relation on a real elevation model (Spearman -0.09 for the rigid
//! tractor, -0.54 on tyres: a creased surface and rocking onto a fourth
//! wheel counted as a tip). Here the local slope is taken from the DEM's
//! heights alone, a plane fitted by least squares to the 5 x 5 nodes
//! around the cell (8 m, the tractor's footprint and some), and the
//! margins from the risk map's cell evaluation.

use tipover_terrain::placement::TerrainVehicle;
use tipover_terrain::riskmap::{evaluate_cell, CellStatus, RiskOptions, Warm};

/// Spearman's rank correlation of `a` and `b` (no ties expected).
fn spearman(a: &[f64], b: &[f64]) -> f64 {
    let rank = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        for (k, &i) in idx.iter().enumerate() {
            r[i] = k as f64;
        }
        r
    };
    let (ra, rb) = (rank(a), rank(b));
    let n = a.len() as f64;
    let mean = (n - 1.0) / 2.0;
    let cov: f64 = ra
        .iter()
        .zip(&rb)
        .map(|(x, y)| (x - mean) * (y - mean))
        .sum();
    let var: f64 = ra.iter().map(|x| (x - mean) * (x - mean)).sum();
    cov / var
}

#[test]
fn the_smallest_margin_falls_as_the_hillside_steepens() {
    let root = format!("{}/../../docs/sample-dem", env!("CARGO_MANIFEST_DIR"));
    let dem = tipover_terrain::read_dem(
        std::path::Path::new(&format!("{root}/hillside.tif")),
        tipover_terrain::geotiff::ReadOptions::DEFAULT,
    )
    .unwrap();
    let (dx, dy) = dem.metres_per_cell(100.0);
    let options = RiskOptions {
        headings: 12,
        speed_m_s: 0.0,
        turn_radius_m: None,
    };
    for file in [
        format!("{root}/tractor-on-tyres.toml"),
        format!(
            "{}/../../vehicles/mazzetto2013-conventional.toml",
            env!("CARGO_MANIFEST_DIR")
        ),
    ] {
        let f = tipover::file::parse_vehicle(&std::fs::read_to_string(&file).unwrap()).unwrap();
        let tv = TerrainVehicle::new(&f.vehicle, &f.contacts).unwrap();
        let (mut slopes, mut margins) = (Vec::new(), Vec::new());
        let mut no_answer = 0;
        for row in (6..dem.rows() - 6).step_by(9) {
            for col in (6..dem.cols() - 6).step_by(9) {
                // The local slope from the 5 x 5 nodes: least squares.
                let (mut sxz, mut syz, mut sxx, mut syy, mut n) = (0.0, 0.0, 0.0, 0.0, 0);
                let mut complete = true;
                for j in -2i64..=2 {
                    for i in -2i64..=2 {
                        let Some(z) =
                            dem.height_m((col as i64 + i) as usize, (row as i64 + j) as usize)
                        else {
                            complete = false;
                            continue;
                        };
                        let (x, y) = (i as f64 * dx, -j as f64 * dy);
                        sxz += x * z;
                        syz += y * z;
                        sxx += x * x;
                        syy += y * y;
                        n += 1;
                    }
                }
                if !complete || n < 25 {
                    continue; // the pond
                }
                let slope = (sxz / sxx).hypot(syz / syy).atan();
                let cell = evaluate_cell(&dem, &tv, col, row, &options, &mut Warm::new(&options));
                match cell.status {
                    CellStatus::Stands | CellStatus::CannotStand => {
                        let m = if cell.status == CellStatus::Stands {
                            cell.margin_rad as f64
                        } else {
                            -1.0 // tips: below every margin
                        };
                        slopes.push(slope);
                        margins.push(m);
                    }
                    _ => no_answer += 1,
                }
            }
        }
        let rho = spearman(&slopes, &margins);
        eprintln!(
            "{file}: {} cells, Spearman {rho:.3} between local slope and smallest margin, {no_answer} without an answer",
            slopes.len()
        );
        assert!(slopes.len() > 300);
        assert_eq!(no_answer, 0);
        assert!(rho < -0.8, "{file}: Spearman {rho}");
    }
}
