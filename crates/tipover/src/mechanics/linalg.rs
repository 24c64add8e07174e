//! Small dense linear algebra on fixed arrays (no allocation): the systems
//! of at most seven unknowns of the equilibrium (the rear body's
//! translation and rotation, the joint angle), and the row and null spaces
//! of the contact conditions.

/// Generalised coordinates: translation (3), rotation (3), joint angle (1).
pub(crate) const N: usize = 7;

pub(crate) type Vec7 = [f64; N];
pub(crate) type Mat7 = [[f64; N]; N];

pub(crate) const ZERO7: Vec7 = [0.0; N];
pub(crate) const ZERO77: Mat7 = [[0.0; N]; N];

pub(crate) fn dot(a: &Vec7, b: &Vec7) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        s += a[i] * b[i];
    }
    s
}

/// `a x` over the first `n` coordinates.
pub(crate) fn mul(a: &Mat7, x: &Vec7, n: usize) -> Vec7 {
    let mut y = ZERO7;
    for i in 0..n {
        let mut s = 0.0;
        for j in 0..n {
            s += a[i][j] * x[j];
        }
        y[i] = s;
    }
    y
}

/// Solve `a x = b` over the first `n` coordinates by Gaussian elimination
/// with partial pivoting; `None` if `a` is singular (a pivot below
/// `1e-14` of the largest entry).
pub(crate) fn lu_solve(a: &Mat7, b: &Vec7, n: usize) -> Option<Vec7> {
    let mut m = *a;
    let mut x = *b;
    let mut big = 0.0f64;
    for row in m.iter().take(n) {
        for v in row.iter().take(n) {
            big = big.max(v.abs());
        }
    }
    if !(big > 0.0) {
        return None;
    }
    for c in 0..n {
        let mut p = c;
        for r in c + 1..n {
            if m[r][c].abs() > m[p][c].abs() {
                p = r;
            }
        }
        if !(m[p][c].abs() > 1e-14 * big) {
            return None;
        }
        m.swap(c, p);
        x.swap(c, p);
        for r in c + 1..n {
            let f = m[r][c] / m[c][c];
            if f != 0.0 {
                for k in c..n {
                    m[r][k] -= f * m[c][k];
                }
                x[r] -= f * x[c];
            }
        }
    }
    for c in (0..n).rev() {
        let mut s = x[c];
        for k in c + 1..n {
            s -= m[c][k] * x[k];
        }
        x[c] = s / m[c][c];
    }
    x.iter().take(n).all(|v| v.is_finite()).then_some(x)
}

/// The Cholesky factor of the symmetric `a` over the first `n`
/// coordinates, `None` if `a` is not positive definite.
fn cholesky(a: &Mat7, n: usize) -> Option<Mat7> {
    let mut l = ZERO77;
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
    Some(l)
}

fn cholesky_back(l: &Mat7, b: &Vec7, n: usize) -> Vec7 {
    let mut y = ZERO7;
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = ZERO7;
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}

/// True when the symmetric `a` is positive definite over the first `n`
/// coordinates.
pub(crate) fn is_positive_definite(a: &Mat7, n: usize) -> bool {
    cholesky(a, n).is_some()
}

/// Solve `(a + tau I) x = b` for the symmetric `a` with the least shift
/// `tau` (0, or doubled from a small multiple of the largest diagonal
/// entry) that makes the matrix positive definite: the modified Cholesky
/// step of a minimisation where the energy is not convex (Nocedal and
/// Wright, Numerical Optimization, algorithm 3.3). Returns the step and
/// the shift.
pub(crate) fn shifted_cholesky_solve(a: &Mat7, b: &Vec7, n: usize) -> (Vec7, f64) {
    let mut diag = 0.0f64;
    let mut least = f64::INFINITY;
    for i in 0..n {
        diag = diag.max(a[i][i].abs());
        least = least.min(a[i][i]);
    }
    let diag = diag.max(f64::MIN_POSITIVE);
    let mut tau = if least > 0.0 {
        0.0
    } else {
        1e-3 * diag - least
    };
    for _ in 0..80 {
        let mut m = *a;
        for (i, row) in m.iter_mut().enumerate().take(n) {
            row[i] += tau;
        }
        if let Some(l) = cholesky(&m, n) {
            return (cholesky_back(&l, b, n), tau);
        }
        tau = (2.0 * tau).max(1e-3 * diag);
    }
    // Not reached for finite matrices: the shift passes the largest
    // eigenvalue's size within the doublings.
    (ZERO7, f64::INFINITY)
}

/// Eigenvalues of the symmetric `a` over the first `n` coordinates by
/// cyclic Jacobi rotations, smallest first. Used for the stability of an
/// equilibrium, not for its steps.
/// The smallest eigenvalue of the symmetric `a` over the first `n`
/// coordinates: where `a` is positive definite, by inverse iteration on
/// its Cholesky factor (a few solves of O(n^2); fast where it matters, near
/// a fold, where the smallest is far below the next; elsewhere a Rayleigh
/// quotient above it by little, on the scale of the others); otherwise by
/// the Jacobi rotations.
pub(crate) fn lowest_eigenvalue(a: &Mat7, n: usize) -> f64 {
    let Some(l) = cholesky(a, n) else {
        return eigen_sym(a, n).0[0];
    };
    let mut x = ZERO7;
    for (i, v) in x.iter_mut().enumerate().take(n) {
        // Not along a coordinate: a start with a part in every direction.
        *v = 1.0 + 0.1 * i as f64;
    }
    let mut lambda = f64::INFINITY;
    for _ in 0..8 {
        let y = cholesky_back(&l, &x, n);
        let norm = libm::sqrt(dot(&y, &y));
        if !(norm > 0.0) {
            break;
        }
        x = y.map(|v| v / norm);
        let next = dot(&x, &mul(a, &x, n));
        let done = (next - lambda).abs() <= 1e-10 * next.abs();
        lambda = next;
        if done {
            break;
        }
    }
    lambda
}

pub(crate) fn eigenvalues_sym(a: &Mat7, n: usize) -> Vec7 {
    eigen_sym(a, n).0
}

/// The smallest eigenvalue of the symmetric `a` over the first `n`
/// coordinates and its unit eigenvector (cyclic Jacobi rotations): the
/// direction of most negative curvature at a saddle.
pub(crate) fn smallest_eigen(a: &Mat7, n: usize) -> (f64, Vec7) {
    let (vals, vecs) = eigen_sym(a, n);
    let k = (0..n)
        .min_by(|&i, &j| vals[i].total_cmp(&vals[j]))
        .unwrap_or(0);
    (vals[k], vecs[k])
}

/// Eigenvalues, ascending, with their unit eigenvectors (as rows) in the
/// same order.
pub(crate) fn eigen_sym(a: &Mat7, n: usize) -> (Vec7, [Vec7; N]) {
    let mut m = *a;
    let mut v = ZERO77;
    for (i, row) in v.iter_mut().enumerate().take(n) {
        row[i] = 1.0;
    }
    for _sweep in 0..40 {
        let mut off = 0.0;
        let mut scale = 0.0;
        for i in 0..n {
            scale += m[i][i] * m[i][i];
            for j in i + 1..n {
                off += m[i][j] * m[i][j];
            }
        }
        if off <= 1e-30 * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if m[p][q] == 0.0 {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let t = if theta == 0.0 {
                    1.0
                } else {
                    theta.signum() / (theta.abs() + libm::sqrt(theta * theta + 1.0))
                };
                let c = 1.0 / libm::sqrt(t * t + 1.0);
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k][p], m[k][q]);
                    m[k][p] = c * mkp - s * mkq;
                    m[k][q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p][k], m[q][k]);
                    m[p][k] = c * mpk - s * mqk;
                    m[q][k] = s * mpk + c * mqk;
                }
                for row in v.iter_mut().take(n) {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let mut order = [0usize; N];
    for (i, o) in order.iter_mut().enumerate() {
        *o = i;
    }
    order[..n].sort_unstable_by(|&i, &j| m[i][i].total_cmp(&m[j][j]));
    let mut vals = [f64::INFINITY; N];
    let mut vecs = [ZERO7; N];
    for (k, &i) in order[..n].iter().enumerate() {
        vals[k] = m[i][i];
        for r in 0..n {
            vecs[k][r] = v[r][i];
        }
    }
    (vals, vecs)
}

/// Most rows of conditions a [`Rows`] holds: two ends and three
/// tangential conditions for each of four tyres, a differential per axle,
/// the joint, with room to spare.
pub(crate) const MAX_ROWS: usize = 24;

/// Rows of linear conditions on the generalised velocities (no allocation).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rows {
    r: [Vec7; MAX_ROWS],
    n: usize,
}

impl Rows {
    pub(crate) const EMPTY: Rows = Rows {
        r: [ZERO7; MAX_ROWS],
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

    pub(crate) fn len(&self) -> usize {
        self.n
    }
}

/// A row is independent of the ones before it when what is left of it,
/// after their parts are taken off, is above this fraction of its own
/// length. The conditions of the core are exactly dependent (rows of the
/// same rigid motion) or independent by a margin of the geometry's size,
/// so the choice does not move an answer (a test scales it).
pub(crate) const RANK_TOL: f64 = 1e-4;

/// An orthonormal split of the first `n` coordinates: the span of some
/// rows (`range`, `rank` vectors) and its complement (`null`, the motions
/// every row leaves at zero, `n - rank` vectors).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Split {
    pub(crate) range: [Vec7; N],
    pub(crate) rank: usize,
    pub(crate) null: [Vec7; N],
    pub(crate) nullity: usize,
}

fn take_off(v: &mut Vec7, basis: &[Vec7]) {
    // Twice, for rounding.
    for _ in 0..2 {
        for b in basis {
            let d = dot(v, b);
            for (x, y) in v.iter_mut().zip(b) {
                *x -= d * y;
            }
        }
    }
}

/// The row space and null space of `rows` over the first `n` coordinates,
/// by Gram-Schmidt on the rows, then on the unit vectors (each time the
/// one with most left).
pub(crate) fn split(rows: &[Vec7], n: usize) -> Split {
    if rows.is_empty() {
        // No conditions: every motion is allowed, the unit vectors.
        let mut null = [ZERO7; N];
        for (i, v) in null.iter_mut().enumerate().take(n) {
            v[i] = 1.0;
        }
        return Split {
            range: [ZERO7; N],
            rank: 0,
            null,
            nullity: n,
        };
    }
    let mut range = [ZERO7; N];
    let mut rank = 0;
    for r in rows {
        if rank == n {
            break;
        }
        let mut v = *r;
        for x in v.iter_mut().skip(n) {
            *x = 0.0;
        }
        let own = libm::sqrt(dot(&v, &v));
        take_off(&mut v, &range[..rank]);
        let len = libm::sqrt(dot(&v, &v));
        if own > 0.0 && len > RANK_TOL * own {
            range[rank] = v.map(|x| x / len);
            rank += 1;
        }
    }
    // The null space: the unit vectors, those least in the row space
    // first, each less its parts in the row space and in the null vectors
    // before it.
    let mut null = [ZERO7; N];
    let nullity = n - rank;
    let mut order = [(0usize, 0.0f64); N];
    for (i, o) in order.iter_mut().enumerate().take(n) {
        let in_range: f64 = range[..rank].iter().map(|q| q[i] * q[i]).sum();
        *o = (i, 1.0 - in_range);
    }
    order[..n].sort_unstable_by(|a, b| b.1.total_cmp(&a.1));
    let mut k = 0;
    for &(i, _) in &order[..n] {
        if k == nullity {
            break;
        }
        let mut v = ZERO7;
        v[i] = 1.0;
        take_off(&mut v, &range[..rank]);
        take_off(&mut v, &null[..k]);
        let len = libm::sqrt(dot(&v, &v));
        if len > 1e-6 {
            null[k] = v.map(|x| x / len);
            k += 1;
        }
    }
    Split {
        range,
        rank,
        null,
        nullity,
    }
}

/// The multipliers `lambda` (one per row) with `sum lambda_k rows_k = f`
/// over the first `n` coordinates that are least in the sum of
/// `lambda_k^2 / weight_k`: the reactions of conditions that share a load
/// in proportion to their weights (a tyre's load, so that a tyre about to
/// lift carries no tangential force). `f` must lie in the span of the
/// rows (the part outside is left unbalanced). Rows of zero weight get no
/// multiplier.
pub(crate) fn weighted_multipliers(
    rows: &[Vec7],
    weight: &[f64],
    f: &Vec7,
    n: usize,
) -> [f64; MAX_ROWS] {
    // lambda = W A mu with (A^T W A) mu = f over the rows' span: the
    // normal equations in the coordinates, solved in the span (where the
    // matrix is positive definite) by a shifted Cholesky of tiny shift.
    let mut m = ZERO77;
    for (r, &w) in rows.iter().zip(weight) {
        if !(w > 0.0) {
            continue;
        }
        for i in 0..n {
            for j in 0..n {
                m[i][j] += w * r[i] * r[j];
            }
        }
    }
    let s = split(rows, n);
    // In the basis of the span: M_red = Q^T M Q, f_red = Q^T f.
    let k = s.rank;
    let mut mr = ZERO77;
    let mut fr = ZERO7;
    for a in 0..k {
        let ma = mul(&m, &s.range[a], n);
        for b in 0..k {
            mr[a][b] = dot(&s.range[b], &ma);
        }
        fr[a] = dot(&s.range[a], f);
    }
    let mut lambda = [0.0; MAX_ROWS];
    let mu_red = match cholesky(&mr, k) {
        Some(l) => cholesky_back(&l, &fr, k),
        None => shifted_cholesky_solve(&mr, &fr, k).0,
    };
    let mut mu = ZERO7;
    for a in 0..k {
        for i in 0..n {
            mu[i] += mu_red[a] * s.range[a][i];
        }
    }
    for (l, (r, &w)) in lambda.iter_mut().zip(rows.iter().zip(weight)) {
        if w > 0.0 {
            *l = w * dot(r, &mu);
        }
    }
    lambda
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd() -> Mat7 {
        let mut a = ZERO77;
        for i in 0..N {
            a[i][i] = 2.0 + i as f64;
            if i + 1 < N {
                a[i][i + 1] = 0.5;
                a[i + 1][i] = 0.5;
            }
        }
        a
    }

    #[test]
    fn lu_and_cholesky_solve_a_system() {
        let a = spd();
        let b = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let (x, tau) = shifted_cholesky_solve(&a, &b, N);
        // Positive definite: no shift.
        assert!(tau.abs() <= 0.0, "{tau}");
        let y = lu_solve(&a, &b, N).unwrap();
        for i in 0..N {
            let r: f64 = (0..N).map(|j| a[i][j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-12);
            assert!((x[i] - y[i]).abs() < 1e-12);
        }
        // A non-symmetric one.
        let mut c = a;
        c[0][3] = 1.5;
        let z = lu_solve(&c, &b, N).unwrap();
        for i in 0..N {
            let r: f64 = (0..N).map(|j| c[i][j] * z[j]).sum();
            assert!((r - b[i]).abs() < 1e-12);
        }
        let mut sing = ZERO77;
        sing[0][0] = 1.0;
        assert!(lu_solve(&sing, &b, 2).is_none());
    }

    #[test]
    fn an_indefinite_matrix_is_shifted_to_a_descent_step() {
        let mut a = spd();
        a[2][2] = -3.0;
        let b = [1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let (x, tau) = shifted_cholesky_solve(&a, &b, N);
        assert!(tau > 3.0);
        // (a + tau) x = b with a + tau positive definite: x . b > 0.
        assert!(dot(&x, &b) > 0.0);
        assert!(!is_positive_definite(&a, N));
        assert!(is_positive_definite(&spd(), N));
    }

    #[test]
    fn eigenvalues_of_a_rotated_diagonal() {
        // R diag(-1, 2, 5) R^T for a rotation in the first three coordinates.
        let (c, s) = (0.6f64, 0.8f64);
        let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let d = [-1.0, 2.0, 5.0];
        let mut a = ZERO77;
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum();
            }
        }
        let v = eigenvalues_sym(&a, 3);
        for (got, want) in v.iter().zip(d) {
            assert!((got - want).abs() < 1e-12, "{got} {want}");
        }
    }

    #[test]
    fn the_null_space_of_two_rows_in_three_dimensions_is_their_cross_product() {
        let rows = [
            [1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            // Dependent on the two before: adds nothing.
            [1.0, 3.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        ];
        let s = split(&rows, 3);
        assert_eq!((s.rank, s.nullity), (2, 1));
        let want = [2.0, -1.0, 1.0].map(|x: f64| x / 6f64.sqrt());
        let sign = (s.null[0][0] * want[0]).signum();
        for i in 0..3 {
            assert!((s.null[0][i] - sign * want[i]).abs() < 1e-12);
        }
        assert_eq!(split(&[], 7).nullity, 7);
        let full: Vec<Vec7> = (0..7)
            .map(|i| core::array::from_fn(|j| if j <= i { 1.0 } else { 0.0 }))
            .collect();
        assert_eq!(split(&full, 7).nullity, 0);
    }

    #[test]
    fn weighted_multipliers_share_a_force_by_weight() {
        // Two equal rows carry f: in proportion to their weights.
        let r = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let f = [3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let l = weighted_multipliers(&[r, r], &[1.0, 2.0], &f, 3);
        assert!((l[0] - 1.0).abs() < 1e-12 && (l[1] - 2.0).abs() < 1e-12);
        // A row of zero weight carries nothing.
        let l = weighted_multipliers(&[r, r], &[0.0, 2.0], &f, 3);
        assert!(l[0] == 0.0 && (l[1] - 3.0).abs() < 1e-12);
    }
}
