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

/// A buffered writer to `path`, or to stdout without one.
pub fn open(path: Option<&Path>) -> Result<Box<dyn Write>> {
    Ok(match path {
        Some(p) => Box::new(BufWriter::new(
            File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
        )),
        None => Box::new(BufWriter::new(io::stdout().lock())),
    })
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

/// A number as given, for an error message: plain when of ordinary size,
/// in exponent form when very large or small (1e200, not 201 digits).
pub fn shown(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e9).contains(&a) || !a.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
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
    fn numbers_in_messages_stay_short() {
        assert_eq!(shown(1e200), "1e200");
        assert_eq!(shown(1e-300), "1e-300");
        assert_eq!(shown(2.5), "2.5");
        assert_eq!(shown(-50.0), "-50");
    }
}
