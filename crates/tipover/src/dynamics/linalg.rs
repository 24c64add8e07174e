//! Small dense linear algebra in fixed arrays for the dynamic model: a
//! Cholesky solve of a symmetric positive definite system and the largest
//! eigenvalue of a symmetric matrix (cyclic Jacobi). No allocation.

/// Solve the symmetric positive definite `a` against `b` by Cholesky. A
/// pivot that is not positive (a singular system, which a checked model
/// never gives) is taken as 1e-300 so that the answer stays finite or huge
/// rather than NaN; callers check finiteness.
#[inline]
pub(crate) fn solve_spd<const N: usize>(a: &[[f64; N]; N], b: &[f64; N]) -> [f64; N] {
    solve_spd_n(a, b, N)
}

/// [`solve_spd`] for the 4 x 4 system of the equations of motion, written
/// out (a tenth of a step's instructions went to the loops' bookkeeping).
#[inline]
pub(crate) fn solve_spd4(a: &[[f64; 4]; 4], b: &[f64; 4]) -> [f64; 4] {
    let root = |x: f64| libm::sqrt(x.max(1e-300));
    let l00 = root(a[0][0]);
    let l10 = a[1][0] / l00;
    let l20 = a[2][0] / l00;
    let l30 = a[3][0] / l00;
    let l11 = root(a[1][1] - l10 * l10);
    let l21 = (a[2][1] - l20 * l10) / l11;
    let l31 = (a[3][1] - l30 * l10) / l11;
    let l22 = root(a[2][2] - l20 * l20 - l21 * l21);
    let l32 = (a[3][2] - l30 * l20 - l31 * l21) / l22;
    let l33 = root(a[3][3] - l30 * l30 - l31 * l31 - l32 * l32);
    let y0 = b[0] / l00;
    let y1 = (b[1] - l10 * y0) / l11;
    let y2 = (b[2] - l20 * y0 - l21 * y1) / l22;
    let y3 = (b[3] - l30 * y0 - l31 * y1 - l32 * y2) / l33;
    let x3 = y3 / l33;
    let x2 = (y2 - l32 * x3) / l22;
    let x1 = (y1 - l21 * x2 - l31 * x3) / l11;
    let x0 = (y0 - l10 * x1 - l20 * x2 - l30 * x3) / l00;
    [x0, x1, x2, x3]
}

/// [`solve_spd`] on the leading `n` x `n` block; entries beyond `n` of the
/// answer are zero.
#[inline]
pub(crate) fn solve_spd_n<const N: usize>(a: &[[f64; N]; N], b: &[f64; N], n: usize) -> [f64; N] {
    let mut l = [[0.0; N]; N];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                l[i][i] = libm::sqrt(s.max(1e-300));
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
    x
}

/// The Cholesky factor L (a = L L^T) of the leading `n` block.
pub(crate) fn cholesky<const N: usize>(a: &[[f64; N]; N], n: usize) -> [[f64; N]; N] {
    let mut l = [[0.0; N]; N];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                l[i][i] = libm::sqrt(s.max(1e-300));
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    l
}

/// L^-1 C L^-T for the leading `n` block: the symmetric matrix whose
/// eigenvalues are those of M^-1 C when M = L L^T.
pub(crate) fn congruence<const N: usize>(
    l: &[[f64; N]; N],
    c: &[[f64; N]; N],
    n: usize,
) -> [[f64; N]; N] {
    // Y = L^-1 C (forward substitution per column), then (L^-1 Y^T)^T.
    let forward = |m: &[[f64; N]; N]| {
        let mut y = [[0.0; N]; N];
        for col in 0..n {
            for i in 0..n {
                let mut s = m[i][col];
                for k in 0..i {
                    s -= l[i][k] * y[k][col];
                }
                y[i][col] = s / l[i][i];
            }
        }
        y
    };
    let y = forward(c);
    let mut yt = [[0.0; N]; N];
    for i in 0..n {
        for j in 0..n {
            yt[i][j] = y[j][i];
        }
    }
    let z = forward(&yt);
    // z = L^-1 (L^-1 C)^T = L^-1 C L^-T (C symmetric).
    z
}

/// The largest eigenvalue of the symmetric leading `n` block of `a`
/// (cyclic Jacobi rotations to convergence, at most 50 sweeps).
pub(crate) fn largest_eigenvalue<const N: usize>(a: &[[f64; N]; N], n: usize) -> f64 {
    let mut m = *a;
    for _ in 0..50 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..n {
            diag += m[i][i] * m[i][i];
            for j in 0..n {
                if i != j {
                    off += m[i][j] * m[i][j];
                }
            }
        }
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if m[p][q] == 0.0 {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let t = theta.signum() / (theta.abs() + libm::sqrt(theta * theta + 1.0));
                let t = if theta == 0.0 { 1.0 } else { t };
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
            }
        }
    }
    (0..n).map(|i| m[i][i]).fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_spd_system() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let x = [1.0, -2.0, 0.5];
        let b: [f64; 3] = core::array::from_fn(|i| (0..3).map(|k| a[i][k] * x[k]).sum());
        let got = solve_spd(&a, &b);
        for i in 0..3 {
            assert!((got[i] - x[i]).abs() < 1e-14);
        }
        // Only the leading block.
        let got = solve_spd_n(&a, &[4.0, 1.0, 99.0], 1);
        assert!((got[0] - 1.0).abs() < 1e-15 && got[1] == 0.0 && got[2] == 0.0);
    }

    #[test]
    fn the_written_out_solve_is_the_loops() {
        let a = [
            [4.0, 1.0, 0.5, 0.2],
            [1.0, 3.0, 0.2, -0.1],
            [0.5, 0.2, 2.0, 0.3],
            [0.2, -0.1, 0.3, 1.5],
        ];
        let b = [1.0, -2.0, 0.5, 3.0];
        let (x, y) = (solve_spd4(&a, &b), solve_spd(&a, &b));
        for i in 0..4 {
            assert!((x[i] - y[i]).abs() < 1e-15, "{x:?} {y:?}");
        }
    }

    #[test]
    fn largest_eigenvalue_of_a_generalised_problem() {
        // M = diag(2, 1), C = [[4, 0], [0, 3]]: eigenvalues of M^-1 C are 2 and 3.
        let m = [[2.0, 0.0], [0.0, 1.0]];
        let c = [[4.0, 0.0], [0.0, 3.0]];
        let l = cholesky(&m, 2);
        let a = congruence(&l, &c, 2);
        assert!((largest_eigenvalue(&a, 2) - 3.0).abs() < 1e-12);
        // A full symmetric matrix: [[2, 1], [1, 2]] has 3 and 1.
        assert!((largest_eigenvalue(&[[2.0, 1.0], [1.0, 2.0]], 2) - 3.0).abs() < 1e-12);
    }
}
