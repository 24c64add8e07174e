//! SI_roll against angular position, one curve per slope: the publication's
//! Fig. 5, with its published points marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use plotters::coord::types::RangedCoordf64;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::heatmap::CircleGrid;
use crate::key::{self, Symbol};
use crate::{all_finite, bad, text, Drawn, Figure, PlotError, SERIES};

/// A published value to mark on the curves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PublishedPoint {
    /// Angular position, rad.
    pub phi_rad: f64,
    /// Slope, rad: the marker takes the colour of this slope's curve.
    pub slope_rad: f64,
    /// SI_roll as published, percent.
    pub si_roll: f64,
}

/// One curve per slope of a [`CircleGrid`], published points as triangles.
#[derive(Clone, Debug, PartialEq)]
pub struct PhiCurves {
    title: String,
    grid: CircleGrid,
    published: Vec<PublishedPoint>,
}

/// Most curves one figure takes: beyond this the colours repeat.
pub const MAX_CURVES: usize = SERIES.len();

/// Two slopes closer than this are the same (a published point's slope is
/// matched to a curve's), rad: far below any slope step anyone would sweep.
const SAME_SLOPE_RAD: f64 = 1e-6;

impl PhiCurves {
    /// At most [`MAX_CURVES`] slopes and at least two angular positions.
    pub fn new(
        title: impl Into<String>,
        grid: CircleGrid,
        published: Vec<PublishedPoint>,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "SI_roll curves";
        let n = grid.slopes_rad().len();
        if n > MAX_CURVES {
            return Err(bad(
                WHAT,
                format!("{n} slopes: at most {MAX_CURVES} curves fit one figure"),
            ));
        }
        if grid.phis_rad().len() < 2 {
            return Err(bad(WHAT, "needs at least two angular positions"));
        }
        all_finite(
            WHAT,
            "published value",
            published
                .iter()
                .flat_map(|p| [p.phi_rad, p.slope_rad, p.si_roll]),
        )?;
        Ok(Self {
            title: title.into(),
            grid,
            published,
        })
    }

    fn colour_of(&self, slope_rad: f64) -> RGBColor {
        self.grid
            .slopes_rad()
            .iter()
            .position(|s| (s - slope_rad).abs() < SAME_SLOPE_RAD)
            .map_or(BLACK, |k| SERIES[k])
    }

    /// The y range, percent: 0 (or below, to show tipping) to just above the
    /// largest value.
    fn y_range(&self) -> (f64, f64) {
        let values = self
            .grid
            .si_roll()
            .iter()
            .flatten()
            .copied()
            .chain(self.published.iter().map(|p| p.si_roll));
        let (lo, hi) = values.fold((0.0f64, 100.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        ((lo / 10.0).floor() * 10.0, (hi / 10.0).ceil() * 10.0 + 5.0)
    }
}

/// Width of the legend's area on the right, px.
const KEY_AREA_PX: u32 = 210;

impl Figure for PhiCurves {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let full = root;
        let root = crate::titled(root, &self.title)?;
        let (w, _) = root.dim_in_pixel();
        let (plot, key_area) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let phis = self.grid.phis_deg();
        let (x0, x1) = (phis[0], phis[phis.len() - 1]);
        let (y0, y1) = self.y_range();
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .drawn()?;
        crate::line_chart_mesh(&mut chart, "angular position φ (°)", "SI_roll (%)", 0, 12)?;
        angle_axis(full, &mut chart, true)?;
        // The tipping line.
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x0, 0.0), (x1, 0.0)],
                BLACK.stroke_width(2),
            )))
            .drawn()?;
        let mut entries = Vec::new();
        for (k, (slope, row)) in self
            .grid
            .slopes_deg()
            .iter()
            .zip(self.grid.si_roll())
            .enumerate()
        {
            let colour = SERIES[k % SERIES.len()];
            // Broken where the vehicle tips over (NaN: no equilibrium).
            let points: Vec<(f64, f64)> = phis.iter().copied().zip(row.iter().copied()).collect();
            for run in points.split(|p| p.1.is_nan()).filter(|r| !r.is_empty()) {
                chart
                    .draw_series(LineSeries::new(run.iter().copied(), colour.stroke_width(3)))
                    .drawn()?;
            }
            entries.push((Symbol::Line(colour, 3), format!("α = {slope:.0}°")));
        }
        if !self.published.is_empty() {
            chart
                .draw_series(self.published.iter().map(|p| {
                    EmptyElement::at((p.phi_rad.to_degrees(), p.si_roll))
                        + TriangleMarker::new((0, 0), 10, BLACK.filled())
                        + TriangleMarker::new((0, 0), 7, self.colour_of(p.slope_rad).filled())
                }))
                .drawn()?;
            entries.push((Symbol::None, String::new()));
            entries.push((Symbol::Triangle(WHITE), "published".to_string()));
            entries.push((Symbol::None, "(Table 4), coloured".to_string()));
            entries.push((Symbol::None, "as its slope's curve".to_string()));
        }
        key::column(&key_area, &entries, (0, 30))
    }
}

/// Ticks, labels and (with `grid`) light vertical lines at [`angle_ticks`]
/// along the x axis of `chart`; `full` is the whole figure's area.
pub(crate) fn angle_axis<'a, DB: DrawingBackend + 'a>(
    full: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    grid: bool,
) -> Result<(), PlotError> {
    let x = chart.x_range();
    let y = chart.y_range();
    let font = crate::style(text::TICK).pos(Pos::new(HPos::Center, VPos::Top));
    for t in angle_ticks(x.start, x.end) {
        if grid {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(t, y.start), (t, y.end)],
                    BLACK.mix(0.12),
                )))
                .drawn()?;
        }
        let (px, py) = chart.backend_coord(&(t, y.start));
        full.draw(&PathElement::new(vec![(px, py), (px, py + 5)], BLACK))
            .drawn()?;
        full.draw(&Text::new(format!("{t:.0}"), (px, py + 8), font.clone()))
            .drawn()?;
    }
    Ok(())
}

/// Tick positions for an angle axis, degrees: every 30 over a full turn,
/// finer over a short range.
pub(crate) fn angle_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let step = if span >= 120.0 {
        30.0
    } else if span >= 40.0 {
        10.0
    } else if span >= 8.0 {
        2.0
    } else {
        return vec![lo, hi];
    };
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}
