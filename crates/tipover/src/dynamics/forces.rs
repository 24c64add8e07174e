//! The force laws of the dynamic model (MODEL section 11), each a pure
//! function: the tyres' normal law at a contact point, the regularised
//! Coulomb law of their tangential forces, the joints' one-sided stops.
//! Each also gives its elastic part, so that energy can be accounted for.

/// A contact point's normal force, N: `max(0, N0 + k d + c dd/dt)`, with
/// `preload_n` N0 (its share of the level static load), `stiffness_n_m` k,
/// `damping_n_s_m` c, the penetration `d_m` (ground height less the
/// point's height, along the slope's normal) and its rate `d_rate_m_s`.
#[inline]
pub fn normal_n(
    preload_n: f64,
    stiffness_n_m: f64,
    damping_n_s_m: f64,
    d_m: f64,
    d_rate_m_s: f64,
) -> f64 {
    (preload_n + stiffness_n_m * d_m + damping_n_s_m * d_rate_m_s).max(0.0)
}

/// The elastic part of [`normal_n`], N: `max(0, N0 + k d)`.
#[inline]
pub fn normal_elastic_n(preload_n: f64, stiffness_n_m: f64, d_m: f64) -> f64 {
    (preload_n + stiffness_n_m * d_m).max(0.0)
}

/// Energy stored in a contact point's spring, J: the integral of
/// [`normal_elastic_n`] from the spring's free length,
/// `max(0, N0 + k d)^2 / (2 k)`.
#[inline]
pub fn normal_energy_j(preload_n: f64, stiffness_n_m: f64, d_m: f64) -> f64 {
    let n = normal_elastic_n(preload_n, stiffness_n_m, d_m);
    n * n / (2.0 * stiffness_n_m)
}

/// `tanh`, to within 3e-16 of the library's (checked on a dense grid),
/// at about a third of `libm::tanh`'s cost: it is the friction law's, up to
/// 12 times an evaluation, and was a third of a step's time. Below 0.625
/// the rational form of Cephes' `tanh.c` (x + x^3 P(x^2) / Q(x^2));
/// up to 22, (1 - t) / (1 + t) with t = exp(-2 |x|) from the reduction and
/// polynomial of FreeBSD's `e_exp.c` without its range checks (the argument
/// is always in [-44, -1.25] there); beyond, +-1 (tanh 22 is 1 to 1e-19).
#[inline]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    if a < 0.625 {
        const P: [f64; 3] = [
            -9.643_991_794_250_523e-1,
            -9.928_772_310_019_186e1,
            -1.614_687_684_417_084_5e3,
        ];
        const Q: [f64; 3] = [
            1.128_116_784_916_329_3e2,
            2.235_488_390_601_004_6e3,
            4.844_063_053_251_255e3,
        ];
        let z = x * x;
        let p = (P[0] * z + P[1]) * z + P[2];
        let q = ((z + Q[0]) * z + Q[1]) * z + Q[2];
        x + x * z * p / q
    } else if a < 22.0 {
        let t = exp_of_negative(-2.0 * a);
        ((1.0 - t) / (1.0 + t)).copysign(x)
    } else if a >= 22.0 {
        1.0f64.copysign(x)
    } else {
        x // NaN stays NaN
    }
}

/// exp(x) for x in [-44, -1.25]: x = k ln 2 + r, |r| <= ln 2 / 2, exp(r)
/// by FreeBSD's `e_exp.c` rational form, scaled by 2^k through the
/// exponent bits.
#[inline]
fn exp_of_negative(x: f64) -> f64 {
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    const INV_LN2: f64 = core::f64::consts::LOG2_E;
    const P1: f64 = 1.666_666_666_666_660_2e-1;
    const P2: f64 = -2.777_777_777_701_559_3e-3;
    const P3: f64 = 6.613_756_321_437_934e-5;
    const P4: f64 = -1.653_390_220_546_525_2e-6;
    const P5: f64 = 4.138_136_797_057_238_5e-8;
    let kf = libm::round(x * INV_LN2);
    let hi = x - kf * LN2_HI;
    let lo = kf * LN2_LO;
    let r = hi - lo;
    let t = r * r;
    let c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
    let y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
    // 2^k for k in [-64, -1]: a normal number built from its exponent.
    let scale = f64::from_bits(((1023 + kf as i64) as u64) << 52);
    y * scale
}

/// A tangential force component, N: `-mu N tanh(v / eps)` for the slip
/// speed `v_m_s` along that direction.
#[inline]
pub fn friction_n(mu: f64, normal_n: f64, v_m_s: f64, eps_m_s: f64) -> f64 {
    friction_per_eps_n(mu, normal_n, v_m_s, 1.0 / eps_m_s)
}

/// [`friction_n`] with `1 / eps` given, 1/(m/s) (a multiplication where the
/// law is evaluated many times).
#[inline]
pub fn friction_per_eps_n(mu: f64, normal_n: f64, v_m_s: f64, inv_eps_s_m: f64) -> f64 {
    -mu * normal_n * tanh(v_m_s * inv_eps_s_m)
}

/// A joint's stop torque on the jointed body, N m: beyond `+stop_rad`,
/// `-max(0, K (beta - stop) + C dbeta/dt)`; beyond `-stop_rad`,
/// `+max(0, -K (beta + stop) - C dbeta/dt)`; zero between.
#[inline]
pub fn stop_torque_n_m(
    beta_rad: f64,
    rate_rad_s: f64,
    stop_rad: f64,
    stiffness_n_m_rad: f64,
    damping_n_m_s_rad: f64,
) -> f64 {
    if beta_rad > stop_rad {
        -(stiffness_n_m_rad * (beta_rad - stop_rad) + damping_n_m_s_rad * rate_rad_s).max(0.0)
    } else if beta_rad < -stop_rad {
        (-stiffness_n_m_rad * (beta_rad + stop_rad) - damping_n_m_s_rad * rate_rad_s).max(0.0)
    } else {
        0.0
    }
}

/// The elastic part of [`stop_torque_n_m`], N m.
#[inline]
pub fn stop_elastic_n_m(beta_rad: f64, stop_rad: f64, stiffness_n_m_rad: f64) -> f64 {
    stop_torque_n_m(beta_rad, 0.0, stop_rad, stiffness_n_m_rad, 0.0)
}

/// Energy stored in a stop, J: `K (|beta| - stop)^2 / 2` beyond it.
#[inline]
pub fn stop_energy_j(beta_rad: f64, stop_rad: f64, stiffness_n_m_rad: f64) -> f64 {
    let over = (beta_rad.abs() - stop_rad).max(0.0);
    0.5 * stiffness_n_m_rad * over * over
}

#[cfg(test)]
// The laws give exact values (zeros, preloads, held slopes): compared exactly.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_law_is_one_sided_and_preloaded() {
        // At zero deflection and rate the point carries its preload.
        assert_eq!(normal_n(1000.0, 5e4, 1500.0, 0.0, 0.0), 1000.0);
        // 1 cm in at 0.1 m/s: 1000 + 500 + 150.
        assert!((normal_n(1000.0, 5e4, 1500.0, 0.01, 0.1) - 1650.0).abs() < 1e-9);
        // Lifted beyond the free length: nothing, never a pull.
        assert_eq!(normal_n(1000.0, 5e4, 1500.0, -0.03, 0.0), 0.0);
        // Leaving fast: the damper cannot pull either.
        assert_eq!(normal_n(1000.0, 5e4, 1500.0, 0.0, -1.0), 0.0);
        // Energy: zero at the free length (d = -N0/k), N^2 / 2k otherwise.
        assert_eq!(normal_energy_j(1000.0, 5e4, -0.02), 0.0);
        assert!((normal_energy_j(1000.0, 5e4, 0.0) - 10.0).abs() < 1e-12);
        // Its derivative along d is the elastic force.
        let h = 1e-7;
        let de = (normal_energy_j(1000.0, 5e4, 0.004 + h)
            - normal_energy_j(1000.0, 5e4, 0.004 - h))
            / (2.0 * h);
        assert!((de - normal_elastic_n(1000.0, 5e4, 0.004)).abs() < 1e-4);
    }

    #[test]
    fn tanh_is_the_library_function() {
        for x in [-30.0, -20.5, -3.0, -1e-9, 0.0, 1e-12, 0.3, 2.0, 19.9, 40.0] {
            let t: f64 = tanh(x);
            assert!(
                (t - libm::tanh(x)).abs() <= 2e-16 * (1.0 + x.abs()),
                "{x}: {t}"
            );
        }
    }

    #[test]
    fn friction_opposes_the_slip_and_saturates_at_mu_n() {
        assert!(friction_n(0.9, 1000.0, 0.01, 0.05) < 0.0);
        assert!(friction_n(0.9, 1000.0, -0.01, 0.05) > 0.0);
        assert_eq!(friction_n(0.9, 1000.0, 0.0, 0.05), 0.0);
        assert!((friction_n(0.9, 1000.0, 5.0, 0.05) + 900.0).abs() < 1e-9);
        // Its slope at zero is mu N / eps.
        let s = -friction_n(0.9, 1000.0, 1e-8, 0.05) / 1e-8;
        assert!((s - 0.9 * 1000.0 / 0.05).abs() < 1e-3);
        // Regularised creep: at v = eps atanh(tan a / mu) it holds tan a N.
        let (a, mu, eps) = (0.25f64, 0.9, 0.05);
        let v = eps * libm::atanh(a.tan() / mu);
        assert!((friction_n(mu, 1000.0, v, eps) + 1000.0 * a.tan()).abs() < 1e-9);
    }

    #[test]
    fn stops_act_only_beyond_the_stop_and_never_pull_back() {
        let (s, k, c) = (0.1, 2e5, 2e3);
        assert_eq!(stop_torque_n_m(0.05, 1.0, s, k, c), 0.0);
        assert_eq!(stop_torque_n_m(-0.099, -5.0, s, k, c), 0.0);
        // 0.01 beyond, still going: spring and damper against it.
        assert!((stop_torque_n_m(0.11, 0.5, s, k, c) + (2e3 + 1e3)).abs() < 1e-9);
        // Mirror.
        assert!((stop_torque_n_m(-0.11, -0.5, s, k, c) - (2e3 + 1e3)).abs() < 1e-9);
        // Leaving fast: the damper cannot hold it on the stop.
        assert_eq!(stop_torque_n_m(0.101, -10.0, s, k, c), 0.0);
        assert!((stop_energy_j(-0.12, s, k) - 0.5 * k * 0.02 * 0.02).abs() < 1e-12);
        assert!((stop_elastic_n_m(0.12, s, k) + k * 0.02).abs() < 1e-9);
    }
}
