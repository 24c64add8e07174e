//! Independent computations, written here from the physics and not from
//! the library's approach: what the core's answers are checked against.
//!
//! - [`plane_loads`]: a rigid vehicle on a plane, its tyres sampled along
//!   their contact segments (a bed as many small unilateral springs, the
//!   `ends` law as two), the loads from the three balance equations by an
//!   active set over the samples. Small displacement: exact as the springs
//!   stiffen, and the way the library's rigid contacts are defined (eight
//!   equal springs at the segments' ends).
//! - [`planar_roll_tip`]: a symmetric vehicle seen from behind, broadside
//!   to the fall line, on two sprung tyres: its equilibria found in large
//!   displacement (the body turned by its roll, the bed integrated
//!   numerically across the tread) by bisection, and the tilt at which they
//!   end (the fold) by a scan and golden-section search.

use glam::DVec2;

/// How a tyre's stiffness lies along its segment.
#[derive(Clone, Copy, Debug)]
pub enum Spread {
    /// Evenly across the segment (the only law the references need so far).
    Bed,
}

/// Samples of the bed across a segment.
const BED_SAMPLES: usize = 2000;

/// The normal loads (N) of four tyres, each the segment `seg[i]` (two
/// points in the plane, m) with stiffness `k[i]` (relative values suffice)
/// spread as `spread[i]` and preloaded by `preload[i]` (N over the same
/// stiffness: its spring's shortening in the reference pose, the same
/// across the tyre), carrying `n` newtons whose line of action meets the
/// plane at `foot`; a rigid plane motion w + a x + b y of penetration added
/// to the preload, each sample bearing only while pressed.
pub fn plane_loads(
    seg: &[[DVec2; 2]; 4],
    k: [f64; 4],
    spread: [Spread; 4],
    preload: [f64; 4],
    foot: DVec2,
    n: f64,
) -> [f64; 4] {
    // Samples: (tyre, point, stiffness).
    let mut pts = Vec::new();
    for i in 0..4 {
        match spread[i] {
            Spread::Bed => {
                for s in 0..BED_SAMPLES {
                    let t = (s as f64 + 0.5) / BED_SAMPLES as f64;
                    pts.push((i, seg[i][0].lerp(seg[i][1], t), k[i] / BED_SAMPLES as f64));
                }
            }
        }
    }
    let pen = |sol: &[f64; 3], i: usize, p: DVec2| {
        preload[i] + sol[0] + sol[1] * (p.x - foot.x) + sol[2] * (p.y - foot.y)
    };
    let mut active = vec![true; pts.len()];
    let mut sol = [0.0; 3];
    for _ in 0..200 {
        let mut m = [[0.0; 3]; 3];
        let mut rhs = [n, 0.0, 0.0];
        for (j, &(i, p, kk)) in pts.iter().enumerate() {
            if !active[j] {
                continue;
            }
            let r = [1.0, p.x - foot.x, p.y - foot.y];
            for a in 0..3 {
                rhs[a] -= kk * preload[i] * r[a];
                for b in 0..3 {
                    m[a][b] += kk * r[a] * r[b];
                }
            }
        }
        sol = solve3(m, rhs);
        let next: Vec<bool> = pts.iter().map(|&(i, p, _)| pen(&sol, i, p) > 0.0).collect();
        if next == active {
            break;
        }
        active = next;
    }
    let mut loads = [0.0; 4];
    for &(i, p, kk) in &pts {
        loads[i] += kk * pen(&sol, i, p).max(0.0);
    }
    loads
}

/// Gaussian elimination with partial pivoting, 3 x 3.
fn solve3(mut m: [[f64; 3]; 3], mut b: [f64; 3]) -> [f64; 3] {
    for c in 0..3 {
        let p = (c..3)
            .max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))
            .unwrap();
        m.swap(c, p);
        b.swap(c, p);
        for r in c + 1..3 {
            let f = m[r][c] / m[c][c];
            let pivot = m[c];
            for (x, p) in m[r][c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| m[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / m[r][r];
    }
    x
}

/// A vehicle seen from behind: its weight `weight_n` at `cg_height_m`
/// above the treads' line on the centre line; its tyres (each side's
/// together) with treads of width `width_m` centred `half_track_m` to
/// either side, of radial stiffness `k_n_m` spread evenly across the tread
/// (each element unilateral).
#[derive(Clone, Copy, Debug)]
pub struct Section {
    pub weight_n: f64,
    pub cg_height_m: f64,
    pub half_track_m: f64,
    pub width_m: f64,
    pub k_n_m: f64,
}

/// Samples across a tread in [`Section`].
const TREAD_SAMPLES: usize = 600;

/// Ground frame: y across the slope (downhill +y), z normal to it. The
/// body's origin is the treads' centre line, at height z; its roll phi
/// turns the downhill side down: the body point (s, t) is at
/// (y0 + s cos phi + t sin phi, z - s sin phi + t cos phi).
///
/// Potential: V = W cos(alpha) z_g - W sin(alpha) y_g + the tread
/// elements' k / (2 w) ds p^2, p an element's compression along the body's
/// vertical axis: its depth below the ground over cos phi, plus the
/// preload W / (2 k) that has each side carry half the weight standing
/// level with the origin on the ground (the dimensions are those of the
/// loaded vehicle, MODEL section 10).
///
/// The grip holds the treads along the wheels' axles (the body's lateral
/// axis): the body may turn about its origin and move along its vertical
/// axis (sin phi, cos phi), not across. The ground's force on a tyre is
/// then the springs' push normal to the ground and the grip's along the
/// axle, so that its component along the wheel's vertical axis is the
/// spring's k p, as MODEL section 10 has it. Equilibrium: dV/dphi = 0 and
/// sin(phi) dV/dy + cos(phi) dV/dz = 0.
impl Section {
    /// dV/du (u along the body's vertical axis) and dV/dphi at (z, phi)
    /// under tilt alpha.
    fn gradient(&self, z: f64, phi: f64, alpha: f64) -> (f64, f64) {
        let (sp, cp) = phi.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        let per = self.k_n_m / self.width_m;
        let ds = self.width_m / TREAD_SAMPLES as f64;
        let h = self.cg_height_m;
        let preload = self.weight_n / (2.0 * self.k_n_m);
        // Gravity: z_g = z + h cos phi, y_g = h sin phi.
        let mut dz = self.weight_n * ca;
        let mut dphi = -self.weight_n * ca * h * sp - self.weight_n * sa * h * cp;
        for side in [-1.0, 1.0] {
            for j in 0..TREAD_SAMPLES {
                let s = side * self.half_track_m - self.width_m / 2.0 + (j as f64 + 0.5) * ds;
                // p = (s sin phi - z) / cos phi + the preload where positive.
                let p = (s * sp - z) / cp + preload;
                if p <= 0.0 {
                    continue;
                }
                let f = per * ds * p;
                dz += f * (-1.0 / cp);
                dphi += f * (s - z * sp) / (cp * cp);
            }
        }
        // dV/dy is the weight's downhill part alone.
        let dy = -self.weight_n * sa;
        (sp * dy + cp * dz, dphi)
    }

    /// The height at which the springs carry the weight's part along the
    /// body's vertical axis at roll phi and tilt alpha (bisection: dV/du
    /// rises with z).
    fn height(&self, phi: f64, alpha: f64) -> f64 {
        let (mut lo, mut hi) = (-0.5, 0.5);
        for _ in 0..55 {
            let mid = 0.5 * (lo + hi);
            if self.gradient(mid, phi, alpha).0 < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The tilt (rad) at which roll phi is an equilibrium: dV/dphi = 0
    /// with the height in balance (bisection on the tilt, the weight's
    /// downhill moment growing with it); `None` beyond 89 degrees.
    pub fn tilt_holding(&self, phi: f64) -> Option<f64> {
        let f = |alpha: f64| self.gradient(self.height(phi, alpha), phi, alpha).1;
        let (mut lo, mut hi) = (0.0, 89f64.to_radians());
        if f(lo) < 0.0 || f(hi) > 0.0 {
            return None;
        }
        for _ in 0..48 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The highest tilt any roll holds (rad), and that roll: where the
    /// equilibria end (a fold), by a scan of the roll and a golden-section
    /// search about its best.
    pub fn fold(&self) -> (f64, f64) {
        let at = |phi: f64| self.tilt_holding(phi).unwrap_or(0.0);
        let n = 32;
        let top = 0.4;
        let (mut best, mut phi_best) = (0.0, 0.0);
        for i in 1..=n {
            let phi = top * i as f64 / n as f64;
            let a = at(phi);
            if a > best {
                (best, phi_best) = (a, phi);
            }
        }
        let (mut a, mut b) = (phi_best - top / n as f64, phi_best + top / n as f64);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..30 {
            let (c, d) = (b - r * (b - a), a + r * (b - a));
            if at(c) > at(d) {
                b = d;
            } else {
                a = c;
            }
        }
        let phi = 0.5 * (a + b);
        (at(phi), phi)
    }
}
