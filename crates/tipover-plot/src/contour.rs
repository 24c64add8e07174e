//! Contour lines of a function sampled on a rectangular grid (marching
//! squares), joined into polylines.

use std::collections::HashMap;

/// Where a contour crosses a grid edge: (0 = along x, 1 = along y, i, j) of
/// the edge's first corner. Exact, so segments of neighbouring cells join
/// without comparing floats.
type EdgeKey = (u8, usize, usize);

/// The lines where `z` equals `level`.
///
/// `z[j][i]` is the value at `(xs[i], ys[j])`; `xs` and `ys` ascend. Points
/// on a line are interpolated linearly along the grid edges; each polyline is
/// open (it ends on the grid's border) or closed (first point repeated last).
/// A saddle cell is resolved by the mean of its corners; a cell with a NaN
/// corner has no line. Returns no line when
/// the grid is smaller than 2 x 2 or ragged.
pub fn contour_lines(xs: &[f64], ys: &[f64], z: &[Vec<f64>], level: f64) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 || z.len() != ny || z.iter().any(|row| row.len() != nx) {
        return Vec::new();
    }
    let above = |i: usize, j: usize| z[j][i] >= level;
    let point = |key: EdgeKey| -> (f64, f64) {
        let (kind, i, j) = key;
        let (i2, j2) = if kind == 0 { (i + 1, j) } else { (i, j + 1) };
        let (za, zb) = (z[j][i], z[j2][i2]);
        // The corners are on opposite sides of the level, so za != zb.
        let t = (level - za) / (zb - za);
        (xs[i] + t * (xs[i2] - xs[i]), ys[j] + t * (ys[j2] - ys[j]))
    };
    let mut segments: Vec<(EdgeKey, EdgeKey)> = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            // A cell with a value missing (NaN) has no line through it.
            if [z[j][i], z[j][i + 1], z[j + 1][i + 1], z[j + 1][i]]
                .iter()
                .any(|v| v.is_nan())
            {
                continue;
            }
            let corners = [
                above(i, j),
                above(i + 1, j),
                above(i + 1, j + 1),
                above(i, j + 1),
            ];
            // Edges: bottom, right, top, left; corner k lies between edges k-1 and k.
            let edges: [EdgeKey; 4] = [(0, i, j), (1, i + 1, j), (0, i, j + 1), (1, i, j)];
            let crossed: Vec<usize> = (0..4)
                .filter(|&k| corners[k] != corners[(k + 1) % 4])
                .collect();
            match crossed.len() {
                2 => segments.push((edges[crossed[0]], edges[crossed[1]])),
                4 => {
                    let centre =
                        (z[j][i] + z[j][i + 1] + z[j + 1][i + 1] + z[j + 1][i]) / 4.0 >= level;
                    // Cut off the corners whose side differs from the centre's.
                    for k in 0..4 {
                        if corners[k] != centre {
                            segments.push((edges[(k + 3) % 4], edges[k]));
                        }
                    }
                }
                _ => {}
            }
        }
    }
    chain(&segments)
        .into_iter()
        .map(|keys| keys.into_iter().map(point).collect())
        .collect()
}

/// Join segments that share an end into polylines of edge keys.
fn chain(segments: &[(EdgeKey, EdgeKey)]) -> Vec<Vec<EdgeKey>> {
    let mut at: HashMap<EdgeKey, Vec<usize>> = HashMap::new();
    for (n, (a, b)) in segments.iter().enumerate() {
        at.entry(*a).or_default().push(n);
        at.entry(*b).or_default().push(n);
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    // Open lines first, from an end used by one segment only; then loops.
    let mut starts: Vec<usize> = (0..segments.len())
        .filter(|&n| at[&segments[n].0].len() == 1 || at[&segments[n].1].len() == 1)
        .collect();
    starts.extend(0..segments.len());
    for start in starts {
        if used[start] {
            continue;
        }
        used[start] = true;
        let (a, b) = segments[start];
        let (first, mut next) = if at[&a].len() == 1 { (a, b) } else { (b, a) };
        let mut line = vec![first, next];
        while let Some(&n) = at[&next].iter().find(|&&n| !used[n]) {
            used[n] = true;
            let (p, q) = segments[n];
            next = if p == next { q } else { p };
            line.push(next);
        }
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grid points to a tolerance far below the grid spacing.
    const TOL: f64 = 1e-9;

    #[test]
    fn a_plane_gives_one_straight_line() {
        let xs: Vec<f64> = (0..5).map(f64::from).collect();
        let ys: Vec<f64> = (0..4).map(f64::from).collect();
        let z: Vec<Vec<f64>> = ys.iter().map(|_| xs.clone()).collect();
        let lines = contour_lines(&xs, &ys, &z, 2.5);
        assert_eq!(lines.len(), 1);
        assert_eq!(lines[0].len(), 4);
        assert!(lines[0].iter().all(|p| (p.0 - 2.5).abs() < TOL));
    }

    #[test]
    fn a_cone_gives_one_closed_ring() {
        let xs: Vec<f64> = (-5..=5).map(f64::from).collect();
        let z: Vec<Vec<f64>> = xs
            .iter()
            .map(|y| xs.iter().map(|x| (x * x + y * y).sqrt()).collect())
            .collect();
        let lines = contour_lines(&xs, &xs, &z, 3.0);
        assert_eq!(lines.len(), 1);
        let ring = &lines[0];
        assert_eq!(ring.first(), ring.last());
        assert!(ring
            .iter()
            .all(|p| ((p.0 * p.0 + p.1 * p.1).sqrt() - 3.0).abs() < 0.2));
    }

    #[test]
    fn no_line_when_level_is_out_of_range_or_grid_is_ragged() {
        let xs = [0.0, 1.0];
        let z = vec![vec![0.0, 1.0], vec![0.0, 1.0]];
        assert!(contour_lines(&xs, &xs, &z, 5.0).is_empty());
        assert!(contour_lines(&xs, &xs, &[vec![0.0, 1.0]], 0.5).is_empty());
    }
}
