//! A tilting-platform test: each wheel's load against the tilt, the events
//! (a wheel lifting, the joint reaching its stop, sliding, the overturn)
//! marked as vertical lines.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::key::{self, Symbol};
use crate::{all_finite, bad, Drawn, Figure, PlotError, SERIES};

/// Loads against tilt, four wheels, with the events marked.
#[derive(Clone, Debug, PartialEq)]
pub struct PlatformLoads {
    title: String,
    tilts_deg: Vec<f64>,
    loads_n: Vec<[f64; 4]>,
    events: Vec<(String, f64)>,
}

const WHEELS: [&str; 4] = ["rear left", "rear right", "front left", "front right"];

impl PlatformLoads {
    /// `tilts_deg` rising, one set of loads (N: rear left, rear right, front
    /// left, front right) each; events as (label, tilt in degrees).
    pub fn new(
        title: impl Into<String>,
        tilts_deg: Vec<f64>,
        loads_n: Vec<[f64; 4]>,
        events: Vec<(String, f64)>,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "platform loads";
        if tilts_deg.len() < 2 || tilts_deg.len() != loads_n.len() {
            return Err(bad(WHAT, "needs at least two tilts, each with four loads"));
        }
        all_finite(WHAT, "tilt", tilts_deg.iter().copied())?;
        all_finite(WHAT, "load", loads_n.iter().flatten().copied())?;
        all_finite(WHAT, "event", events.iter().map(|e| e.1))?;
        if tilts_deg.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(bad(WHAT, "the tilts must rise"));
        }
        Ok(Self {
            title: title.into(),
            tilts_deg,
            loads_n,
            events,
        })
    }
}

/// Width of the legend's area on the right, px.
const KEY_AREA_PX: u32 = 230;

impl Figure for PlatformLoads {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = crate::titled(root, &self.title)?;
        let (w, _) = root.dim_in_pixel();
        let (plot, key_area) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let x0 = self.tilts_deg[0];
        let x1 = self
            .events
            .iter()
            .map(|e| e.1)
            .fold(self.tilts_deg[self.tilts_deg.len() - 1], f64::max);
        let top = self.loads_n.iter().flatten().fold(0.0f64, |a, b| a.max(*b));
        let y1 = (top / 1000.0).ceil() * 1000.0 + 500.0;
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, 0.0..y1)
            .drawn()?;
        crate::line_chart_mesh(&mut chart, "platform tilt (°)", "wheel load (N)", 10, 10)?;
        let mut entries = Vec::new();
        for (k, name) in WHEELS.iter().enumerate() {
            let colour = SERIES[k];
            chart
                .draw_series(LineSeries::new(
                    self.tilts_deg
                        .iter()
                        .copied()
                        .zip(self.loads_n.iter().map(|l| l[k])),
                    colour.stroke_width(3),
                ))
                .drawn()?;
            entries.push((Symbol::Line(colour, 3), (*name).to_string()));
        }
        if !self.events.is_empty() {
            entries.push((Symbol::None, String::new()));
        }
        for (label, at) in &self.events {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(*at, 0.0), (*at, y1)],
                    6,
                    4,
                    BLACK.mix(0.7).stroke_width(2),
                ))
                .drawn()?;
            entries.push((Symbol::Line(BLACK, 2), format!("{label} {at:.2}°")));
        }
        key::column(&key_area, &entries, (0, 30))
    }
}
