//! Where results go: stdout or a file, and how a closed pipe ends quietly.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use anyhow::{Context, Result};

/// Output formats shared by the commands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned columns for reading.
    Text,
    /// Comma-separated values with a header row.
    Csv,
    /// One JSON document.
    Json,
}

/// Where a command's results go, a file or standard output, buffered;
/// every error writing to it names it ("cannot write out.csv: ...",
/// "cannot write standard output: ..."), keeping the error's kind (so that
/// a closed pipe still ends quietly). Every command writes its results
/// through one, and flushes it at the end (dropped unflushed, a buffered
/// writer loses its last error).
pub struct Output {
    inner: BufWriter<Box<dyn Write>>,
    name: String,
}

impl std::fmt::Debug for Output {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Output").field("name", &self.name).finish()
    }
}

/// The name of standard output in messages.
pub const STDOUT_NAME: &str = "standard output";

/// Results to the file `path` (created or truncated), or to standard
/// output without one.
pub fn open(path: Option<&Path>) -> Result<Output> {
    Ok(match path {
        Some(p) => Output {
            inner: BufWriter::new(Box::new(
                File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
            )),
            name: p.display().to_string(),
        },
        None => Output {
            inner: BufWriter::new(Box::new(io::stdout().lock())),
            name: STDOUT_NAME.to_string(),
        },
    })
}

impl Output {
    /// The error `e` met writing, with the output's name.
    fn named(&self, e: io::Error) -> io::Error {
        io::Error::new(e.kind(), format!("cannot write {}: {e}", self.name))
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.inner.write(buf).map_err(|e| self.named(e))
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.inner.write_all(buf).map_err(|e| self.named(e))
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush().map_err(|e| self.named(e))
    }
}

/// True when the error is a write to a pipe whose reader has gone.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<io::Error>()
            .is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// A number for a CSV or text table: fixed decimals. A negative number that
/// rounds to zero is written `0.000`, never `-0.000` (nor is -0.0 itself).
pub fn num(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// Appends `x` with `decimals` fixed decimals to `buf`: the same text as
/// [`num`], without the formatting machinery (the CSV writer of `tipover
/// circle` writes millions of them). The scaled value x 10^decimals is
/// rounded to an integer directly where that rounding cannot differ from
/// the exact decimal rounding that `format!` does: when its fraction is
/// farther from one half than the product's rounding error (with a margin
/// of 16 times). Near a half, and for large, NaN or infinite values, it
/// falls back to [`num`].
pub fn push_fixed(buf: &mut Vec<u8>, x: f64, decimals: usize) {
    const POW10: [f64; 10] = [1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];
    /// Below this the scaled value is an exact integer plus a fraction
    /// resolved to better than 1e-3 (2^53 / 1e3 and some).
    const MAX_SCALED: f64 = 1e12;
    if decimals < POW10.len() {
        let scaled = x * POW10[decimals];
        let a = scaled.abs();
        if a < MAX_SCALED {
            let floor = a.floor();
            // Exact: a and its floor share the exponent range.
            let fraction = a - floor;
            // |computed - exact| <= a 2^-53; 16 times that, and at least
            // the smallest normal number's worth, keeps off a half.
            let margin = a * (16.0 * f64::EPSILON) + f64::MIN_POSITIVE;
            if (fraction - 0.5).abs() > margin {
                let n = floor as u64 + u64::from(fraction > 0.5);
                if n != 0 && x < 0.0 {
                    buf.push(b'-');
                }
                push_scaled(buf, n, decimals);
                return;
            }
        }
    }
    buf.extend_from_slice(num(x, decimals).as_bytes());
}

/// `n / 10^decimals` written with `decimals` decimals.
fn push_scaled(buf: &mut Vec<u8>, n: u64, decimals: usize) {
    let mut digits = [0u8; 24];
    let mut len = 0;
    let mut m = n;
    loop {
        digits[len] = b'0' + (m % 10) as u8;
        len += 1;
        m /= 10;
        if m == 0 {
            break;
        }
    }
    // At least one digit before the point.
    while len < decimals + 1 {
        digits[len] = b'0';
        len += 1;
    }
    for i in (0..len).rev() {
        buf.push(digits[i]);
        if i == decimals && decimals > 0 {
            buf.push(b'.');
        }
    }
}

/// Round to `decimals` places for JSON, so that files stay readable; never
/// negative zero, and a number too large to scale is kept as it is.
pub fn round(x: f64, decimals: i32) -> f64 {
    let k = 10f64.powi(decimals);
    let scaled = x * k;
    if !scaled.is_finite() {
        return x;
    }
    // Adding +0.0 turns -0.0 into +0.0 and changes nothing else.
    (scaled.round() / k) + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_negative_zero() {
        assert_eq!(num(-0.0, 5), "0.00000");
        assert_eq!(num(-0.000001, 5), "0.00000");
        assert_eq!(num(-0.00001, 5), "-0.00001");
        assert_eq!(num(-1.5, 1), "-1.5");
        assert_eq!(num(-0.4, 0), "0");
        assert!(round(-0.0000001, 6).is_sign_positive());
        assert!(round(-0.0, 6).is_sign_positive());
        assert_eq!(round(1e300, 6).to_bits(), 1e300f64.to_bits());
    }

    #[test]
    fn push_fixed_writes_what_num_writes() {
        let check = |x: f64, d: usize| {
            let mut buf = Vec::new();
            push_fixed(&mut buf, x, d);
            assert_eq!(
                String::from_utf8(buf).unwrap(),
                num(x, d),
                "{x:e} to {d} decimals"
            );
        };
        // Halves and their neighbours (exact ties round to even in `num`),
        // zeros, signs, large values, non-finite values.
        let special = [
            0.0,
            -0.0,
            0.5,
            1.5,
            2.5,
            -0.5,
            -2.5,
            0.00005,
            0.00015,
            -0.00005,
            1.00005,
            0.125,
            0.0625,
            2.675,
            1e-300,
            -1e-300,
            99.99995,
            100.0,
            -100.0,
            123456.78905,
            1e11,
            1e12,
            1e15,
            9.9e18,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for x in special {
            for d in [0, 1, 4, 5, 9, 12] {
                check(x, d);
                check(next_up(x), d);
                check(next_down(x), d);
            }
        }
        // A million values of every magnitude (a seeded LCG over the bits)
        // and of the sizes the tables hold.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            state
        };
        for i in 0..1_000_000 {
            let bits = next();
            let x = if i % 2 == 0 {
                f64::from_bits(bits)
            } else {
                // -200 to 200, on a grid of 1e-5 and off it.
                (bits >> 11) as f64 / (1u64 << 53) as f64 * 400.0 - 200.0
            };
            let d = [1, 4, 5][i % 3];
            check(x, d);
            check((x * 1e4).round() / 1e4 + 0.00005, d);
        }
    }

    fn next_up(x: f64) -> f64 {
        if !x.is_finite() {
            return x;
        }
        let b = x.to_bits();
        f64::from_bits(if x >= 0.0 { b + 1 } else { b - 1 })
    }

    fn next_down(x: f64) -> f64 {
        -next_up(-x)
    }
}
