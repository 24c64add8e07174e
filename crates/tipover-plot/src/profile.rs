//! A path's profile: SI_roll and SI_pitch against the distance along the
//! path, the danger threshold as a dashed line, the danger intervals
//! shaded, the points where the vehicle has no equilibrium marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::key::{self, Symbol};
use crate::{all_finite, bad, Drawn, Figure, PlotError, SERIES};

/// The indices along a path.
#[derive(Clone, Debug, PartialEq)]
pub struct PathProfile {
    title: String,
    distance_m: Vec<f64>,
    si_roll: Vec<Option<f64>>,
    si_pitch: Vec<Option<f64>>,
    no_equilibrium_m: Vec<f64>,
    danger_m: Vec<(f64, f64)>,
    danger_si: f64,
}

/// Shown range of the indices, percent (values beyond are drawn at the edge).
const SI_RANGE: (f64, f64) = (-25.0, 125.0);
/// Width of the legend's area on the right, px.
const KEY_AREA_PX: u32 = 250;
/// Light red of a danger interval.
const DANGER: RGBColor = RGBColor(244, 180, 170);

impl PathProfile {
    /// Distances (m, non-decreasing) with SI_roll and SI_pitch (percent;
    /// `None` where the vehicle has no measures), points with no
    /// equilibrium (m), danger intervals (m), the danger threshold (percent).
    pub fn new(
        title: impl Into<String>,
        distance_m: Vec<f64>,
        si_roll: Vec<Option<f64>>,
        si_pitch: Vec<Option<f64>>,
        no_equilibrium_m: Vec<f64>,
        danger_m: Vec<(f64, f64)>,
        danger_si: f64,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "path profile";
        if distance_m.len() < 2
            || si_roll.len() != distance_m.len()
            || si_pitch.len() != distance_m.len()
        {
            return Err(bad(
                WHAT,
                "needs at least two points, each with SI_roll and SI_pitch",
            ));
        }
        all_finite(WHAT, "distance", distance_m.iter().copied())?;
        all_finite(
            WHAT,
            "SI",
            si_roll.iter().chain(si_pitch.iter()).flatten().copied(),
        )?;
        all_finite(WHAT, "interval", danger_m.iter().flat_map(|d| [d.0, d.1]))?;
        all_finite(WHAT, "point", no_equilibrium_m.iter().copied())?;
        all_finite(WHAT, "threshold", [danger_si])?;
        if distance_m.windows(2).any(|w| !(w[1] >= w[0])) {
            return Err(bad(WHAT, "the distances must not decrease"));
        }
        if !(distance_m[distance_m.len() - 1] > distance_m[0]) {
            return Err(bad(WHAT, "the path has no length"));
        }
        Ok(Self {
            title: title.into(),
            distance_m,
            si_roll,
            si_pitch,
            no_equilibrium_m,
            danger_m,
            danger_si,
        })
    }
}

impl Figure for PathProfile {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = crate::titled(root, &self.title)?;
        let (w, _) = root.dim_in_pixel();
        let (plot, key_area) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let (x0, x1) = (
            self.distance_m[0],
            self.distance_m[self.distance_m.len() - 1],
        );
        let (y0, y1) = SI_RANGE;
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .drawn()?;
        // A lone point's interval gets a visible width: a thousandth of the path.
        let pad = (x1 - x0) * 1e-3;
        chart
            .draw_series(
                self.danger_m
                    .iter()
                    .map(|&(a, b)| Rectangle::new([(a - pad, y0), (b + pad, y1)], DANGER.filled())),
            )
            .drawn()?;
        crate::line_chart_mesh(
            &mut chart,
            "distance along the path (m)",
            "stability index (%)",
            10,
            7,
        )?;
        let clamp = |v: f64| v.clamp(y0, y1);
        for (k, series) in [&self.si_roll, &self.si_pitch].into_iter().enumerate() {
            // Lines broken where there is no value.
            let mut run: Vec<(f64, f64)> = Vec::new();
            let colour = SERIES[k];
            for (d, v) in self.distance_m.iter().zip(series.iter()) {
                match v {
                    Some(v) => run.push((*d, clamp(*v))),
                    None => {
                        if !run.is_empty() {
                            chart
                                .draw_series(LineSeries::new(
                                    std::mem::take(&mut run),
                                    colour.stroke_width(2),
                                ))
                                .drawn()?;
                        }
                    }
                }
            }
            if !run.is_empty() {
                chart
                    .draw_series(LineSeries::new(run, colour.stroke_width(2)))
                    .drawn()?;
            }
        }
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x0, self.danger_si), (x1, self.danger_si)],
                8,
                5,
                BLACK.mix(0.7).stroke_width(2),
            ))
            .drawn()?;
        chart
            .draw_series(
                self.no_equilibrium_m.iter().map(|&d| {
                    TriangleMarker::new((d, y0 + 6.0), 7, crate::colour::TIPPED.filled())
                }),
            )
            .drawn()?;
        let mut entries = vec![
            (Symbol::Line(SERIES[0], 3), "SI_roll".to_string()),
            (Symbol::Line(SERIES[1], 3), "SI_pitch".to_string()),
            (
                Symbol::Line(BLACK, 2),
                format!("danger threshold {:.0} %", self.danger_si),
            ),
            (Symbol::Swatch(DANGER), "danger interval".to_string()),
        ];
        if !self.no_equilibrium_m.is_empty() {
            entries.push((
                Symbol::Triangle(crate::colour::TIPPED),
                "no equilibrium (tips or rolls away)".to_string(),
            ));
        }
        entries.push((Symbol::None, String::new()));
        entries.push((
            Symbol::None,
            format!("indices shown within {y0:.0} to {y1:.0} %"),
        ));
        key::column(&key_area, &entries, (0, 30))
    }
}
