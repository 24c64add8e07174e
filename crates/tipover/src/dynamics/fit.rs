//! The roll vibration's frequency and damping (MODEL section 11): a damped
//! sine y = c + exp(-sigma t) (a sin(omega t) + b cos(omega t)) fitted by
//! least squares (Gauss-Newton with Levenberg-Marquardt damping) to the
//! first periods of a record, started from the zero crossings and the
//! logarithmic decrement of the peaks. The damped frequency is omega / 2
//! pi and the damping ratio sigma / sqrt(sigma^2 + omega^2).

use super::linalg::solve_spd;

/// Samples a record keeps; when full, every other one is dropped and the
/// interval doubled, so that a record of any length fits.
pub(crate) const RECORD_LEN: usize = 2048;

/// A record of a signal at a uniform interval, thinned as it grows.
#[derive(Clone, Debug)]
pub(crate) struct RollRecord {
    values: [f64; RECORD_LEN],
    len: usize,
    stride: usize,
    count: usize,
    t0_s: Option<f64>,
    dt_s: f64,
}

impl RollRecord {
    pub(crate) fn new() -> Self {
        Self {
            values: [0.0; RECORD_LEN],
            len: 0,
            stride: 1,
            count: 0,
            t0_s: None,
            dt_s: 0.0,
        }
    }

    /// Take a value at `t_s` (uniformly spaced calls).
    pub(crate) fn push(&mut self, t_s: f64, value: f64) {
        match self.t0_s {
            None => self.t0_s = Some(t_s),
            Some(t0) if self.count == 1 => self.dt_s = t_s - t0,
            _ => {}
        }
        if self.count % self.stride == 0 {
            if self.len == RECORD_LEN {
                for i in 0..RECORD_LEN / 2 {
                    self.values[i] = self.values[2 * i];
                }
                self.len = RECORD_LEN / 2;
                self.stride *= 2;
            }
            if self.count % self.stride == 0 {
                self.values[self.len] = value;
                self.len += 1;
            }
        }
        self.count += 1;
    }

    pub(crate) fn samples(&self) -> &[f64] {
        &self.values[..self.len]
    }

    pub(crate) fn interval_s(&self) -> f64 {
        self.dt_s * self.stride as f64
    }
}

/// A damped sine fitted to a record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedSine {
    /// The damped frequency, Hz.
    pub frequency_hz: f64,
    /// The damping ratio.
    pub damping_ratio: f64,
    /// The amplitude at the record's start, in the signal's unit.
    pub amplitude: f64,
    /// The offset c (the signal's resting value).
    pub offset: f64,
    /// Full periods in the window fitted.
    pub periods: usize,
    /// Root mean square of the fit's residuals, in the signal's unit.
    pub rms_residual: f64,
}

/// Fit a damped sine to the first `periods` full periods of `y` (sampled
/// every `interval_s` from t = 0); `None` when the record holds less than
/// one period (an overdamped or a still signal).
pub fn fit_damped_sine(y: &[f64], interval_s: f64, periods: usize) -> Option<DampedSine> {
    if y.len() < 8 || !(interval_s > 0.0) {
        return None;
    }
    let tail = &y[y.len() * 3 / 4..];
    let c0 = tail.iter().sum::<f64>() / tail.len() as f64;
    // Zero crossings of y - c0 (times, interpolated), after the start.
    let mut crossings = [0.0; 64];
    let mut nc = 0;
    for i in 1..y.len() {
        let (a, b) = (y[i - 1] - c0, y[i] - c0);
        if i > 1 && ((a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)) && nc < crossings.len() {
            crossings[nc] = ((i - 1) as f64 + a / (a - b)) * interval_s;
            nc += 1;
        }
    }
    if nc < 2 {
        return None;
    }
    let half_periods = (2 * periods).min(nc - (nc % 2)).max(2);
    let full = half_periods / 2;
    let t_end = crossings[half_periods - 1];
    let n = ((t_end / interval_s) as usize + 1).min(y.len());
    let y = &y[..n];
    let half = (crossings[half_periods - 1] - crossings[0]) / (half_periods - 1).max(1) as f64;
    let half = if half_periods > 1 { half } else { crossings[0] };
    let omega0 = core::f64::consts::PI / half;
    // Peaks between crossings for the decrement.
    let mut peaks = [0.0; 64];
    let mut np = 0;
    let mut start = 0usize;
    for k in 0..half_periods {
        let end = ((crossings[k] / interval_s) as usize).min(n);
        let p = y[start..end.max(start)]
            .iter()
            .fold(0.0f64, |m, v| m.max((v - c0).abs()));
        if p > 0.0 && np < peaks.len() {
            peaks[np] = p;
            np += 1;
        }
        start = end;
    }
    let sigma0 = if np >= 2 && peaks[np - 1] > 0.0 {
        libm::log(peaks[0] / peaks[np - 1]) / ((np - 1) as f64 * half)
    } else {
        0.0
    };
    let mut p = [c0, 0.0, 0.0, sigma0.max(0.0), omega0];
    // Linear start for (c, a, b) at the estimated sigma and omega.
    linear_start(y, interval_s, &mut p);
    let mut lambda = 1e-3;
    let mut cost = residual_cost(y, interval_s, &p);
    for _ in 0..100 {
        let (jtj, jtr) = normal_equations(y, interval_s, &p);
        let mut a = jtj;
        for i in 0..5 {
            a[i][i] *= 1.0 + lambda;
        }
        let step = solve_spd(&a, &jtr);
        let trial: [f64; 5] = core::array::from_fn(|i| p[i] + step[i]);
        let c = residual_cost(y, interval_s, &trial);
        if c.is_finite() && c < cost {
            let small = (0..5).all(|i| step[i].abs() <= 1e-12 * (1.0 + p[i].abs()));
            p = trial;
            lambda = (lambda / 3.0).max(1e-12);
            let done = cost - c <= 1e-14 * cost || small;
            cost = c;
            if done {
                break;
            }
        } else {
            lambda *= 4.0;
            if lambda > 1e12 {
                break;
            }
        }
    }
    let [c, a, b, sigma, omega] = p;
    let omega = omega.abs();
    let out = DampedSine {
        frequency_hz: omega / (2.0 * core::f64::consts::PI),
        damping_ratio: sigma / libm::sqrt(sigma * sigma + omega * omega),
        amplitude: libm::sqrt(a * a + b * b),
        offset: c,
        periods: full,
        rms_residual: libm::sqrt(cost / n as f64),
    };
    (out.frequency_hz.is_finite() && out.damping_ratio.is_finite()).then_some(out)
}

#[inline]
fn model_terms(t: f64, p: &[f64; 5]) -> (f64, f64, f64) {
    let e = libm::exp(-p[3] * t);
    let (s, c) = libm::sincos(p[4] * t);
    (e, s, c)
}

fn residual_cost(y: &[f64], dt: f64, p: &[f64; 5]) -> f64 {
    let mut cost = 0.0;
    for (i, &v) in y.iter().enumerate() {
        let t = i as f64 * dt;
        let (e, s, c) = model_terms(t, p);
        let r = v - (p[0] + e * (p[1] * s + p[2] * c));
        cost += r * r;
    }
    cost
}

fn normal_equations(y: &[f64], dt: f64, p: &[f64; 5]) -> ([[f64; 5]; 5], [f64; 5]) {
    let mut jtj = [[0.0; 5]; 5];
    let mut jtr = [0.0; 5];
    for (i, &v) in y.iter().enumerate() {
        let t = i as f64 * dt;
        let (e, s, c) = model_terms(t, p);
        let osc = p[1] * s + p[2] * c;
        let r = v - (p[0] + e * osc);
        let j = [
            1.0,
            e * s,
            e * c,
            -t * e * osc,
            t * e * (p[1] * c - p[2] * s),
        ];
        for a in 0..5 {
            jtr[a] += j[a] * r;
            for b in 0..5 {
                jtj[a][b] += j[a] * j[b];
            }
        }
    }
    (jtj, jtr)
}

/// (c, a, b) by linear least squares at p's sigma and omega.
fn linear_start(y: &[f64], dt: f64, p: &mut [f64; 5]) {
    let mut m = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    for (i, &v) in y.iter().enumerate() {
        let (e, s, c) = model_terms(i as f64 * dt, p);
        let j = [1.0, e * s, e * c];
        for a in 0..3 {
            rhs[a] += j[a] * v;
            for b in 0..3 {
                m[a][b] += j[a] * j[b];
            }
        }
    }
    let x = solve_spd(&m, &rhs);
    if x.iter().all(|v| v.is_finite()) {
        p[0] = x[0];
        p[1] = x[1];
        p[2] = x[2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_damped_sine() {
        let (f, zeta) = (1.6, 0.16);
        let wn = 2.0 * core::f64::consts::PI * f / libm::sqrt(1.0 - zeta * zeta);
        let (sigma, wd) = (zeta * wn, 2.0 * core::f64::consts::PI * f);
        let mut r = RollRecord::new();
        for i in 0..8000 {
            let t = i as f64 * 5e-4;
            r.push(t, 0.02 * libm::exp(-sigma * t) * libm::sin(wd * t) + 0.001);
        }
        // Thinned once: 8000 pushes into 2048 slots.
        assert!(r.interval_s() > 5e-4);
        let fit = fit_damped_sine(r.samples(), r.interval_s(), 3).unwrap();
        assert!((fit.frequency_hz - f).abs() < 1e-6 * f, "{fit:?}");
        assert!((fit.damping_ratio - zeta).abs() < 1e-6 * zeta, "{fit:?}");
        assert!((fit.offset - 0.001).abs() < 1e-9);
        assert_eq!(fit.periods, 3);
    }

    #[test]
    fn a_still_signal_has_no_fit() {
        assert_eq!(fit_damped_sine(&[0.0; 100], 0.01, 3), None);
    }
}
