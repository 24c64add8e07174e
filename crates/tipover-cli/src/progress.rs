//! A progress bar on stderr for long sweeps: drawn only when stderr is a
//! terminal and only once a run has lasted a second, so that short runs,
//! pipes and CI logs stay quiet.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// Quiet for runs shorter than this.
const SHOW_AFTER: Duration = Duration::from_secs(1);
/// Redraw at most this often.
const REDRAW_EVERY: Duration = Duration::from_millis(100);
/// Width of the bar itself, characters.
const BAR_WIDTH: usize = 30;

/// Counts work done out of a known total and shows it.
pub struct Progress<W: Write> {
    label: String,
    total: u64,
    done: u64,
    start: Instant,
    show_after: Duration,
    last_draw: Option<Instant>,
    out: Option<W>,
}

impl Progress<std::io::Stderr> {
    /// A bar on stderr if stderr is a terminal; otherwise one that draws nothing.
    pub fn stderr(label: impl Into<String>, total: u64) -> Self {
        let err = std::io::stderr();
        let out = err.is_terminal().then_some(err);
        Progress::new(label, total, out, SHOW_AFTER)
    }
}

impl<W: Write> Progress<W> {
    /// Draw on `out` (none: stay quiet) once `show_after` has passed.
    pub fn new(label: impl Into<String>, total: u64, out: Option<W>, show_after: Duration) -> Self {
        Self {
            label: label.into(),
            total,
            done: 0,
            start: Instant::now(),
            show_after,
            last_draw: None,
            out,
        }
    }

    /// `n` more units done.
    pub fn advance(&mut self, n: u64) {
        self.done = (self.done + n).min(self.total);
        let now = Instant::now();
        let due = now.duration_since(self.start) >= self.show_after
            && self
                .last_draw
                .is_none_or(|t| now.duration_since(t) >= REDRAW_EVERY);
        if let (true, Some(out)) = (due, self.out.as_mut()) {
            // A failed write to the terminal is no reason to stop the work.
            let _ = write!(out, "\r{}", bar(&self.label, self.done, self.total))
                .and_then(|()| out.flush());
            self.last_draw = Some(now);
        }
    }

    /// Clear the bar, if one was drawn.
    pub fn finish(mut self) {
        if let (Some(_), Some(out)) = (self.last_draw, self.out.as_mut()) {
            let width = bar(&self.label, self.total, self.total).chars().count();
            let _ = write!(out, "\r{}\r", " ".repeat(width)).and_then(|()| out.flush());
        }
    }
}

/// `label [#########.........]  45%`.
pub fn bar(label: &str, done: u64, total: u64) -> String {
    let fraction = if total == 0 {
        1.0
    } else {
        done.min(total) as f64 / total as f64
    };
    let filled = (fraction * BAR_WIDTH as f64).round() as usize;
    format!(
        "{label} [{}{}] {:>3.0}%",
        "#".repeat(filled),
        ".".repeat(BAR_WIDTH - filled),
        fraction * 100.0
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_fills_with_the_work_done() {
        assert_eq!(bar("x", 0, 10), format!("x [{}]   0%", ".".repeat(30)));
        assert_eq!(
            bar("x", 5, 10),
            format!("x [{}{}]  50%", "#".repeat(15), ".".repeat(15))
        );
        assert_eq!(bar("x", 12, 10), format!("x [{}] 100%", "#".repeat(30)));
        assert_eq!(bar("x", 0, 0), format!("x [{}] 100%", "#".repeat(30)));
    }

    #[test]
    fn draws_once_due_and_clears_at_the_end() {
        let mut p = Progress::new("sweep", 4, Some(Vec::new()), Duration::ZERO);
        p.advance(2);
        let drawn = String::from_utf8(p.out.clone().unwrap()).unwrap();
        assert!(drawn.contains("sweep ["), "{drawn}");
        assert!(drawn.contains(" 50%"), "{drawn}");
        p.finish();
    }

    #[test]
    fn stays_quiet_before_it_is_due() {
        let mut p = Progress::new("sweep", 4, Some(Vec::new()), Duration::from_secs(3600));
        p.advance(4);
        assert!(p.out.as_ref().unwrap().is_empty());
    }
}
