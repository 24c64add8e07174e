//! The tyre's radial law (MODEL section 10): a tyre's energy, its two
//! equivalent end forces and their stiffness, from the compressions of the
//! two ends of its contact segment.
//!
//! Both laws take the tyre's radial stiffness `k` (N/m, the whole tyre's)
//! and the compressions `c0`, `c1` (m) of the segment's two ends along the
//! wheel's vertical axis, positive into the ground; between the ends the
//! compression is linear across the segment (a locally flat patch). Each
//! gives the energy E(c0, c1) and its derivatives: the equivalent end
//! forces dE/dc (their sum is the tyre's spring force, and they place its
//! centre of pressure) and the 2 x 2 stiffness d2E/dc2.
//!
//! - **Bed** (the default): `k` spread evenly across the segment, each
//!   element unilateral, k / w per metre of width. For a linear
//!   compression from c0 to c1 the energy is
//!   E = k / (6 (c1 - c0)) (c1+^3 - c0+^3), in closed form:
//!   k (c0^2 + c0 c1 + c1^2) / 6 while both ends bear (a trapezoid of
//!   penetration), k c1^3 / (6 (c1 - c0)) once end 0 has lifted (a
//!   triangle), 0 when both have. It is twice continuously differentiable
//!   through an end's lift, and its roll stiffness is k w^2 / 12.
//! - **Ends**: two point springs at the segment's ends, k / 2 each, each
//!   unilateral: E = k (c0+^2 + c1+^2) / 4, each spring taking hold over
//!   its first `onset` of compression (E = k c^3 / (12 onset) there, then
//!   k (c^2 - onset c + onset^2 / 3) / 4), so that the law is twice
//!   continuously differentiable and Newton's method does not rock a tyre
//!   from end to end across a kink. The onset is [`ENDS_ONSET`] of the
//!   tyre's deflection under a quarter of the weight: the springs' force is
//!   k (c - onset / 2) / 2 beyond it, the rigid limit within that much.

/// Which law a tyre follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TyreContact {
    /// The stiffness spread evenly across the contact segment.
    Bed,
    /// Two point springs at the segment's ends.
    Ends,
}

impl TyreContact {
    /// The name used in vehicle files.
    pub fn name(self) -> &'static str {
        match self {
            TyreContact::Bed => "bed",
            TyreContact::Ends => "ends",
        }
    }
}

/// A tyre's law at one pair of end compressions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TyreState {
    /// Energy, J.
    pub energy_j: f64,
    /// The equivalent end forces dE/dc0, dE/dc1, N.
    pub force_n: [f64; 2],
    /// The stiffness d2E/dc_i dc_j, N/m.
    pub stiffness_n_m: [[f64; 2]; 2],
}

impl TyreState {
    /// The spring force, N: the sum of the end forces.
    pub fn load_n(&self) -> f64 {
        self.force_n[0] + self.force_n[1]
    }

    /// Where the spring force acts along the segment, from its centre
    /// toward end 1, as a fraction of the segment's length (-1/2 at end 0,
    /// +1/2 at end 1); 0 when the tyre carries nothing.
    pub fn centre_of_pressure(&self) -> f64 {
        let l = self.load_n();
        if l > 0.0 {
            0.5 * (self.force_n[1] - self.force_n[0]) / l
        } else {
            0.0
        }
    }
}

/// The `ends` law's springs take hold over this fraction of the tyre's
/// deflection under a quarter of the weight.
pub const ENDS_ONSET: f64 = 0.01;

/// The law `contact` for stiffness `k_n_m` at end compressions `c`; an
/// `ends` spring takes hold over `onset_m` of compression.
pub fn tyre_state(contact: TyreContact, k_n_m: f64, c: [f64; 2], onset_m: f64) -> TyreState {
    match contact {
        TyreContact::Bed => bed(k_n_m, c),
        TyreContact::Ends => ends(k_n_m, c, onset_m),
    }
}

fn ends(k: f64, c: [f64; 2], onset: f64) -> TyreState {
    let mut s = TyreState::default();
    let q = 0.25 * k;
    for e in 0..2 {
        let x = c[e];
        if !(x > 0.0) {
            continue;
        }
        let (phi, d1, d2) = if x < onset {
            (x * x * x / (3.0 * onset), x * x / onset, 2.0 * x / onset)
        } else {
            (
                x * x - onset * x + onset * onset / 3.0,
                2.0 * x - onset,
                2.0,
            )
        };
        s.energy_j += q * phi;
        s.force_n[e] = q * d1;
        s.stiffness_n_m[e][e] = q * d2;
    }
    s
}

fn bed(k: f64, c: [f64; 2]) -> TyreState {
    let [c0, c1] = c;
    if c0 > 0.0 && c1 > 0.0 {
        let k6 = k / 6.0;
        return TyreState {
            energy_j: k6 * (c0 * c0 + c0 * c1 + c1 * c1),
            force_n: [k6 * (2.0 * c0 + c1), k6 * (c0 + 2.0 * c1)],
            stiffness_n_m: [[2.0 * k6, k6], [k6, 2.0 * k6]],
        };
    }
    if c1 > 0.0 {
        return triangle(k, c1, c0);
    }
    if c0 > 0.0 {
        return triangle(k, c0, c1).swapped();
    }
    TyreState::default()
}

impl TyreState {
    fn swapped(self) -> Self {
        let f = self.force_n;
        let s = self.stiffness_n_m;
        TyreState {
            energy_j: self.energy_j,
            force_n: [f[1], f[0]],
            stiffness_n_m: [[s[1][1], s[1][0]], [s[0][1], s[0][0]]],
        }
    }
}

/// The bed with end 1 bearing (`u` = c1 > 0) and end 0 lifted (`v` = c0
/// <= 0): E = k u^3 / (6 (u - v)); force and stiffness in the order
/// (end 0, end 1).
fn triangle(k: f64, u: f64, v: f64) -> TyreState {
    let d = u - v;
    let k6 = k / 6.0;
    let (r, r2) = (u / d, (u / d) * (u / d));
    let r3 = r2 * r;
    TyreState {
        energy_j: k6 * u * u * r,
        // dE/dv = k u^3 / (6 d^2), dE/du = k u^2 (3 d - u) / (6 d^2).
        force_n: [k6 * u * r2, k6 * u * (3.0 * r - r2)],
        stiffness_n_m: [
            [2.0 * k6 * r3, k6 * (3.0 * r2 - 2.0 * r3)],
            [
                k6 * (3.0 * r2 - 2.0 * r3),
                k6 * (6.0 * r - 6.0 * r2 + 2.0 * r3),
            ],
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bed's energy by integrating its elements (midpoint rule).
    fn bed_by_elements(k: f64, c: [f64; 2]) -> (f64, f64, f64) {
        let n = 20_000;
        let (mut e, mut f, mut m) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let x = (i as f64 + 0.5) / n as f64; // 0 at end 0, 1 at end 1
            let p = (c[0] * (1.0 - x) + c[1] * x).max(0.0);
            let kw = k / n as f64;
            e += 0.5 * kw * p * p;
            f += kw * p;
            m += kw * p * (x - 0.5);
        }
        (e, f, m)
    }

    #[test]
    fn the_bed_is_the_integral_of_its_elements() {
        let k = 1e5;
        for c in [
            [0.01, 0.02],
            [0.02, 0.01],
            [-0.01, 0.02],
            [0.03, -0.002],
            [-0.01, -0.02],
            [0.0, 0.01],
        ] {
            let s = bed(k, c);
            let (e, f, m) = bed_by_elements(k, c);
            let scale = k * 0.03 * 0.03;
            assert!(
                (s.energy_j - e).abs() < 1e-6 * scale,
                "{c:?}: {} {e}",
                s.energy_j
            );
            assert!((s.load_n() - f).abs() < 1e-6 * k * 0.03, "{c:?}");
            // The centre of pressure: moment over force.
            if f > 0.0 {
                assert!((s.centre_of_pressure() - m / f).abs() < 1e-6, "{c:?}");
            }
        }
    }

    #[test]
    fn the_bed_has_a_roll_stiffness_of_k_w2_over_12() {
        // Turning the rim by phi about the segment's centre changes the
        // ends' compressions by -+ phi w / 2: the energy's second
        // derivative in phi is k w^2 / 12 while both ends bear.
        let (k, w, c) = (2e5, 0.3, 0.01);
        let energy = |phi: f64| bed(k, [c - phi * w / 2.0, c + phi * w / 2.0]).energy_j;
        let h = 1e-4;
        let d2 = (energy(h) - 2.0 * energy(0.0) + energy(-h)) / (h * h);
        assert!((d2 - k * w * w / 12.0).abs() < 1e-6 * d2, "{d2}");
    }

    /// Derivatives against central differences, for both laws, on both
    /// sides of an end's lift and through it.
    #[test]
    fn forces_and_stiffness_are_the_derivatives_of_the_energy() {
        let k = 3e5;
        for law in [TyreContact::Bed, TyreContact::Ends] {
            for c in [
                [0.01, 0.02],
                [-0.004, 0.01],
                [0.015, -0.01],
                [1e-4, 0.02],
                [0.02, 1e-4],
                [5e-4, 0.02],
            ] {
                let s = tyre_state(law, k, c, 1e-3);
                let h = 1e-7;
                for e in 0..2 {
                    let mut up = c;
                    up[e] += h;
                    let mut dn = c;
                    dn[e] -= h;
                    let (su, sd) = (tyre_state(law, k, up, 1e-3), tyre_state(law, k, dn, 1e-3));
                    let de = (su.energy_j - sd.energy_j) / (2.0 * h);
                    assert!((de - s.force_n[e]).abs() < 1e-6 * k * 0.02, "{law:?} {c:?}");
                    for j in 0..2 {
                        let dk = (su.force_n[j] - sd.force_n[j]) / (2.0 * h);
                        assert!(
                            (dk - s.stiffness_n_m[j][e]).abs() < 1e-5 * k,
                            "{law:?} {c:?} {j}{e}: {dk} {}",
                            s.stiffness_n_m[j][e]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_bed_is_smooth_through_a_lift() {
        // Across c0 = 0 the energy, the forces and the stiffness are
        // continuous (the trapezoid meets the triangle).
        let k = 1e5;
        let (a, b) = (bed(k, [1e-12, 0.02]), bed(k, [-1e-12, 0.02]));
        for e in 0..2 {
            assert!((a.force_n[e] - b.force_n[e]).abs() < 1e-6);
            for j in 0..2 {
                assert!((a.stiffness_n_m[e][j] - b.stiffness_n_m[e][j]).abs() < 1e-3);
            }
        }
        // And it fades out as the last end lifts.
        let c = bed(k, [-0.01, 1e-9]);
        assert!(c.load_n() < 1e-9 * k && c.stiffness_n_m[1][1] < 1e-5 * k);
    }

    #[test]
    fn bed_and_ends_agree_for_a_narrow_tyre() {
        // A narrow tyre: its ends' compressions differ little, and both
        // laws give the load k times the mean compression.
        let k = 2e5;
        let c = [0.01, 0.01 + 1e-9];
        let (b, e) = (bed(k, c), ends(k, c, 1e-9));
        assert!((b.load_n() - e.load_n()).abs() < 1e-6 * b.load_n());
        assert!((b.energy_j - e.energy_j).abs() < 1e-6 * b.energy_j);
    }
}
