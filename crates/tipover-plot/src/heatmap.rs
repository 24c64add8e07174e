//! SI_roll over (angular position, slope): the publication's Fig. 4 as a
//! banded heatmap with contour lines.

use plotters::coord::Shift;
use plotters::prelude::*;

use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::colour::{band, band_colour, BAND_PERCENT};
use crate::curves::angle_axis;
use crate::{all_finite, bad, text, Drawn, Figure, PlotError, FONT};

/// SI_roll of the circle study on a grid of angular positions and slopes.
#[derive(Clone, Debug, PartialEq)]
pub struct CircleGrid {
    phis_rad: Vec<f64>,
    slopes_rad: Vec<f64>,
    si_roll: Vec<Vec<f64>>,
}

impl CircleGrid {
    /// `si_roll[k][i]` (percent) is the index on slope `slopes_rad[k]` at
    /// angular position `phis_rad[i]`, NaN where there is no index (the
    /// vehicle tips over: drawn as tipped). Angles ascend strictly; every
    /// other value is finite.
    pub fn new(
        phis_rad: Vec<f64>,
        slopes_rad: Vec<f64>,
        si_roll: Vec<Vec<f64>>,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "circle grid";
        all_finite(WHAT, "phi", phis_rad.iter().copied())?;
        all_finite(WHAT, "slope", slopes_rad.iter().copied())?;
        if phis_rad.is_empty() || slopes_rad.is_empty() {
            return Err(bad(
                WHAT,
                "needs at least one angular position and one slope",
            ));
        }
        for (name, v) in [("phi", &phis_rad), ("slope", &slopes_rad)] {
            if v.windows(2).any(|w| !(w[1] > w[0])) {
                return Err(bad(WHAT, format!("the {name} values must ascend strictly")));
            }
        }
        if si_roll.len() != slopes_rad.len() || si_roll.iter().any(|r| r.len() != phis_rad.len()) {
            return Err(bad(
                WHAT,
                format!(
                    "expected {} rows (one per slope) of {} values (one per phi)",
                    slopes_rad.len(),
                    phis_rad.len()
                ),
            ));
        }
        all_finite(
            WHAT,
            "SI_roll",
            si_roll.iter().flatten().copied().filter(|v| !v.is_nan()),
        )?;
        Ok(Self {
            phis_rad,
            slopes_rad,
            si_roll,
        })
    }

    /// Angular positions, rad.
    pub fn phis_rad(&self) -> &[f64] {
        &self.phis_rad
    }

    /// Slopes, rad.
    pub fn slopes_rad(&self) -> &[f64] {
        &self.slopes_rad
    }

    /// SI_roll, percent: one row per slope, one value per angular position.
    pub fn si_roll(&self) -> &[Vec<f64>] {
        &self.si_roll
    }

    pub(crate) fn phis_deg(&self) -> Vec<f64> {
        self.phis_rad.iter().map(|p| p.to_degrees()).collect()
    }

    pub(crate) fn slopes_deg(&self) -> Vec<f64> {
        self.slopes_rad.iter().map(|p| p.to_degrees()).collect()
    }
}

/// Levels of the heatmap's contour lines, percent (the 0, 25, 50, 75).
pub const CONTOUR_LEVELS: [f64; 4] = [0.0, 25.0, 50.0, 75.0];

/// SI_roll as colour over angular position (x) and slope (y), in bands of
/// 5 %, with contour lines at [`CONTOUR_LEVELS`] and a colour bar.
#[derive(Clone, Debug, PartialEq)]
pub struct Heatmap {
    title: String,
    grid: CircleGrid,
}

impl Heatmap {
    /// Needs at least two angular positions and two slopes.
    pub fn new(title: impl Into<String>, grid: CircleGrid) -> Result<Self, PlotError> {
        if grid.phis_rad.len() < 2 || grid.slopes_rad.len() < 2 {
            return Err(bad(
                "heatmap",
                "needs at least two angular positions and two slopes",
            ));
        }
        Ok(Self {
            title: title.into(),
            grid,
        })
    }

    /// Rectangles of one colour band, merged along phi: (x0, x1, y0, y1, band).
    /// Each grid value fills the cell halfway to its neighbours.
    pub(crate) fn cells(&self) -> Vec<(f64, f64, f64, f64, f64)> {
        let xs = self.grid.phis_deg();
        let ys = self.grid.slopes_deg();
        let bounds = |v: &[f64], k: usize| {
            let lo = if k == 0 {
                v[0]
            } else {
                (v[k - 1] + v[k]) / 2.0
            };
            let hi = if k + 1 == v.len() {
                v[k]
            } else {
                (v[k] + v[k + 1]) / 2.0
            };
            (lo, hi)
        };
        let mut out = Vec::new();
        for (k, row) in self.grid.si_roll.iter().enumerate() {
            let (y0, y1) = bounds(&ys, k);
            let mut i = 0;
            while i < row.len() {
                let b = band(row[i]);
                let mut end = i;
                while end + 1 < row.len() && (band(row[end + 1]) - b).abs() < 1e-9 {
                    end += 1;
                }
                out.push((bounds(&xs, i).0, bounds(&xs, end).1, y0, y1, b));
                i = end + 1;
            }
        }
        out
    }

    /// The contour lines, degrees, with their level.
    pub(crate) fn lines(&self) -> Vec<(f64, Vec<(f64, f64)>)> {
        let xs = self.grid.phis_deg();
        let ys = self.grid.slopes_deg();
        CONTOUR_LEVELS
            .iter()
            .flat_map(|&level| {
                crate::contour_lines(&xs, &ys, &self.grid.si_roll, level)
                    .into_iter()
                    .map(move |l| (level, l))
            })
            .collect()
    }
}

/// Width of the colour bar's area, px.
const BAR_AREA_PX: u32 = 110;

impl Figure for Heatmap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let full = root;
        let root = crate::titled(root, &self.title)?;
        let (w, _) = root.dim_in_pixel();
        let (plot, bar) = root.split_horizontally(w.saturating_sub(BAR_AREA_PX));
        let xs = self.grid.phis_deg();
        let ys = self.grid.slopes_deg();
        let (x0, x1) = (xs[0], xs[xs.len() - 1]);
        let (y0, y1) = (ys[0], ys[ys.len() - 1]);
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .drawn()?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .x_desc("angular position φ (°)")
            .y_desc("slope α (°)")
            .label_style((FONT, text::TICK))
            .axis_desc_style((FONT, text::LABEL))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .drawn()?;
        chart
            .draw_series(self.cells().into_iter().map(|(a, b, c, d, band)| {
                Rectangle::new([(a, c), (b, d)], band_colour(band).filled())
            }))
            .drawn()?;
        angle_axis(full, &mut chart, false)?;
        let lines = self.lines();
        for (level, line) in &lines {
            let style = if *level <= 0.0 {
                BLACK.stroke_width(3)
            } else {
                BLACK.stroke_width(1)
            };
            chart
                .draw_series(std::iter::once(PathElement::new(line.clone(), style)))
                .drawn()?;
        }
        // One label per line, at its middle point, on a white box.
        let font = crate::style(text::NOTE);
        for (level, line) in &lines {
            if line.len() < 4 {
                continue;
            }
            let label = format!("{level:.0} %");
            let (tw, th) = plot.estimate_text_size(&label, &font).drawn()?;
            let (hw, hh) = (tw as i32 / 2 + 3, th as i32 / 2 + 2);
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(line[line.len() / 2])
                        + Rectangle::new([(-hw, -hh), (hw, hh)], WHITE.mix(0.85).filled())
                        + Text::new(
                            label,
                            (0, 0),
                            font.clone().pos(Pos::new(HPos::Center, VPos::Center)),
                        ),
                ))
                .drawn()?;
        }
        // The frame, over the cells.
        chart
            .plotting_area()
            .draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))
            .drawn()?;
        colour_bar(&bar)
    }
}

/// A vertical colour bar of SI_roll bands from 0 to 100 %, labelled every
/// 25 %, with a separate box below it for values past tipping.
pub(crate) fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let (top, bottom) = (70, h - 110);
    let (left, right) = (12, 36.min(w));
    let n_bands = (100.0 / BAND_PERCENT) as i32;
    let band_px = f64::from(bottom - top) / f64::from(n_bands);
    let y_of = |si: f64| bottom - (si / BAND_PERCENT * band_px).round() as i32;
    for k in 0..n_bands {
        let lower = f64::from(k) * BAND_PERCENT;
        area.draw(&Rectangle::new(
            [(left, y_of(lower + BAND_PERCENT)), (right, y_of(lower))],
            band_colour(lower).filled(),
        ))
        .drawn()?;
    }
    area.draw(&Rectangle::new(
        [(left, top), (right, bottom)],
        BLACK.stroke_width(1),
    ))
    .drawn()?;
    let font = crate::style(text::TICK).pos(Pos::new(HPos::Left, VPos::Center));
    for si in [0.0, 25.0, 50.0, 75.0, 100.0] {
        let y = y_of(si);
        area.draw(&PathElement::new(vec![(right, y), (right + 5, y)], BLACK))
            .drawn()?;
        area.draw(&Text::new(format!("{si:.0}"), (right + 8, y), font.clone()))
            .drawn()?;
    }
    let (t0, t1) = (bottom + 14, bottom + 14 + band_px.round().max(12.0) as i32);
    area.draw(&Rectangle::new(
        [(left, t0), (right, t1)],
        band_colour(-BAND_PERCENT).filled(),
    ))
    .drawn()?;
    area.draw(&Text::new("< 0", (right + 8, (t0 + t1) / 2), font.clone()))
        .drawn()?;
    area.draw(&Text::new("tipped", (left - 4, t1 + 14), font))
        .drawn()?;
    area.draw(&Text::new(
        "SI_roll",
        (left - 4, top - 44),
        (FONT, text::LABEL),
    ))
    .drawn()?;
    area.draw(&Text::new("(%)", (left - 4, top - 24), (FONT, text::LABEL)))
        .drawn()?;
    Ok(())
}
