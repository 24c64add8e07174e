//! Small dense linear algebra on fixed arrays (no allocation): the 7 x 7
//! systems of the equilibrium and the rank and null spaces of the
//! constraint rows.

/// Generalised coordinates: translation (3), rotation (3), joint angle (1).
pub(crate) const N: usize = 7;

pub(crate) type Vec7 = [f64; N];
pub(crate) type Mat7 = [[f64; N]; N];

/// Solve `a x = b` for symmetric positive definite `a` (Cholesky) over the
/// first `n` coordinates; `None` if `a` is not positive definite.
pub(crate) fn cholesky_solve(a: &Mat7, b: &Vec7, n: usize) -> Option<Vec7> {
    let mut l = [[0.0; N]; N];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if !(s > 0.0) {
                    return None;
                }
                l[i][i] = libm::sqrt(s);
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let mut y = [0.0; N];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [0.0; N];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    Some(x)
}

/// Eigen-decomposition of the symmetric `g` over the first `n`
/// coordinates by Jacobi rotations: eigenvalues and eigenvectors (the
/// vectors are the rows of the second result).
pub(crate) fn eigen_sym(g: &Mat7, n: usize) -> (Vec7, [Vec7; N]) {
    let mut a = *g;
    let mut v = [[0.0; N]; N];
    for (i, row) in v.iter_mut().enumerate().take(n) {
        row[i] = 1.0;
    }
    for _sweep in 0..30 {
        let mut off = 0.0;
        for i in 0..n {
            for j in i + 1..n {
                off += a[i][j] * a[i][j];
            }
        }
        let scale: f64 = (0..n).map(|i| a[i][i].abs()).sum::<f64>() + 1e-300;
        if off < 1e-30 * scale * scale {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + libm::sqrt(theta * theta + 1.0));
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / libm::sqrt(t * t + 1.0);
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut().take(n) {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let mut vals = [0.0; N];
    let mut vecs = [[0.0; N]; N];
    for j in 0..n {
        vals[j] = a[j][j];
        for i in 0..n {
            vecs[j][i] = v[i][j];
        }
    }
    (vals, vecs)
}

/// Most rows a [`Rows`] holds.
pub(crate) const MAX_ROWS: usize = 40;

/// Rows of linear conditions on the generalised velocities (no allocation).
#[derive(Clone, Copy)]
pub(crate) struct Rows {
    r: [Vec7; MAX_ROWS],
    n: usize,
}

impl Rows {
    pub(crate) const EMPTY: Rows = Rows {
        r: [[0.0; N]; MAX_ROWS],
        n: 0,
    };

    /// Add a row (rows beyond [`MAX_ROWS`] are a caller's bug: debug
    /// builds assert, release builds drop them).
    pub(crate) fn push(&mut self, row: Vec7) {
        debug_assert!(self.n < MAX_ROWS);
        if self.n < MAX_ROWS {
            self.r[self.n] = row;
            self.n += 1;
        }
    }

    pub(crate) fn as_slice(&self) -> &[Vec7] {
        &self.r[..self.n]
    }
}

/// A row is independent of the ones before it when what is left of it
/// after their part is taken off is above this fraction of the longest row
/// (a singular value of about 1e-5 of the largest).
pub(crate) const RANK_TOL: f64 = 1e-5;

/// Orthonormal basis of the motions (over the first `n` coordinates) that
/// every row of `rows` leaves at zero: the null space, by Gram-Schmidt
/// (twice, for rounding) on the rows, then on the unit vectors, each time
/// the one with most left. Returns the basis and its size.
pub(crate) fn null_basis(rows: &[Vec7], n: usize) -> ([Vec7; N], usize) {
    let mut q = [[0.0; N]; N];
    let mut rank = 0;
    let longest = rows.iter().map(|r| dot(r, r)).fold(0.0f64, f64::max);
    let floor = RANK_TOL * libm::sqrt(longest);
    let take_off = |v: &mut Vec7, basis: &[Vec7]| {
        for _ in 0..2 {
            for b in basis {
                let d = dot(v, b);
                for (x, y) in v.iter_mut().zip(b) {
                    *x -= d * y;
                }
            }
        }
    };
    for r in rows {
        if rank == n {
            break;
        }
        let mut v = *r;
        for x in v.iter_mut().skip(n) {
            *x = 0.0;
        }
        take_off(&mut v, &q[..rank]);
        let len = libm::sqrt(dot(&v, &v));
        if len > floor && len > 0.0 {
            for x in v.iter_mut() {
                *x /= len;
            }
            q[rank] = v;
            rank += 1;
        }
    }
    let mut basis = [[0.0; N]; N];
    let count = n - rank;
    for k in 0..count {
        let mut best = ([0.0; N], 0.0);
        for i in 0..n {
            let mut v = [0.0; N];
            v[i] = 1.0;
            take_off(&mut v, &q[..rank]);
            take_off(&mut v, &basis[..k]);
            let len = dot(&v, &v);
            if len > best.1 {
                best = (v, len);
            }
        }
        let len = libm::sqrt(best.1);
        basis[k] = best.0.map(|x| x / len);
    }
    (basis, count)
}

pub(crate) fn dot(a: &Vec7, b: &Vec7) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_a_spd_system() {
        let mut a = [[0.0; N]; N];
        for i in 0..N {
            a[i][i] = 2.0 + i as f64;
            if i + 1 < N {
                a[i][i + 1] = 0.5;
                a[i + 1][i] = 0.5;
            }
        }
        let b = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let x = cholesky_solve(&a, &b, N).unwrap();
        for i in 0..N {
            let r: f64 = (0..N).map(|j| a[i][j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn null_basis_of_two_rows_in_three_dimensions_is_their_cross_product() {
        let rows = [
            [1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            // Dependent on the two before: adds nothing.
            [1.0, 3.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        ];
        let (basis, count) = null_basis(&rows, 3);
        assert_eq!(count, 1);
        let want = [2.0, -1.0, 1.0];
        let norm = 6f64.sqrt();
        let s = basis[0][0] * want[0] / norm;
        let sign = s.signum();
        for i in 0..3 {
            assert!((basis[0][i] - sign * want[i] / norm).abs() < 1e-10);
        }
        // No rows: the whole space; rows spanning it: nothing.
        assert_eq!(null_basis(&[], 7).1, 7);
        let full: Vec<Vec7> = (0..7)
            .map(|i| core::array::from_fn(|j| if j <= i { 1.0 } else { 0.0 }))
            .collect();
        assert_eq!(null_basis(&full, 7).1, 0);
    }
}
