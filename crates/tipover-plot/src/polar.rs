//! The stability map as a polar plot: static overturn angle (radius) against
//! heading from uphill (angle, anticlockwise from the top), with the lateral
//! and longitudinal minima marked.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use tipover::support::overturn::MapMinima;

use crate::key::{self, Symbol};
use crate::{all_finite, bad, text, Drawn, Figure, PlotError, SERIES};

/// One vehicle's stability map.
#[derive(Clone, Debug, PartialEq)]
pub struct MapSeries {
    name: String,
    headings_rad: Vec<f64>,
    overturn_rad: Vec<f64>,
    minima: MapMinima,
}

impl MapSeries {
    /// `overturn_rad[i]` is the static overturn angle (rad, in (0, 90)
    /// degrees) at heading `headings_rad[i]` from uphill, anticlockwise.
    pub fn new(
        name: impl Into<String>,
        headings_rad: Vec<f64>,
        overturn_rad: Vec<f64>,
        minima: MapMinima,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "stability map";
        if headings_rad.len() < 3 || headings_rad.len() != overturn_rad.len() {
            return Err(bad(
                WHAT,
                format!(
                    "needs as many overturn angles as headings, at least 3 ({} headings, {} angles)",
                    headings_rad.len(),
                    overturn_rad.len()
                ),
            ));
        }
        all_finite(WHAT, "heading", headings_rad.iter().copied())?;
        all_finite(
            WHAT,
            "minimum",
            [
                minima.lateral.angle_rad,
                minima.lateral_heading_rad,
                minima.longitudinal.angle_rad,
                minima.longitudinal_heading_rad,
            ],
        )?;
        let right_angle = core::f64::consts::FRAC_PI_2;
        if let Some(bad_angle) = overturn_rad
            .iter()
            .chain([&minima.lateral.angle_rad, &minima.longitudinal.angle_rad])
            .find(|a| !(**a > 0.0 && **a < right_angle))
        {
            return Err(bad(
                WHAT,
                format!("overturn angle {bad_angle} rad is not in (0, 90) degrees"),
            ));
        }
        Ok(Self {
            name: name.into(),
            headings_rad,
            overturn_rad,
            minima,
        })
    }
}

/// One or more stability maps on one polar plot.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityMap {
    title: String,
    series: Vec<MapSeries>,
}

impl StabilityMap {
    /// At least one series, at most as many as there are series colours.
    pub fn new(title: impl Into<String>, series: Vec<MapSeries>) -> Result<Self, PlotError> {
        if series.is_empty() || series.len() > SERIES.len() {
            return Err(bad(
                "stability map",
                format!("needs 1 to {} vehicles, got {}", SERIES.len(), series.len()),
            ));
        }
        Ok(Self {
            title: title.into(),
            series,
        })
    }

    /// Outer ring, degrees: the largest angle rounded up to 10.
    fn max_deg(&self) -> f64 {
        let m = self
            .series
            .iter()
            .flat_map(|s| s.overturn_rad.iter())
            .fold(0.0f64, |m, a| m.max(a.to_degrees()));
        ((m / 10.0).ceil() * 10.0).clamp(10.0, 90.0)
    }
}

/// Plot coordinates of heading `h` (from the top, anticlockwise) and radius `r`.
fn at(h_rad: f64, r: f64) -> (f64, f64) {
    (-r * h_rad.sin(), r * h_rad.cos())
}

/// Width of the legend's area on the right, px.
const KEY_AREA_PX: u32 = 340;

impl Figure for StabilityMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = crate::titled(root, &self.title)?;
        let (w, h) = root.dim_in_pixel();
        let (plot, key) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let (pw, _) = plot.dim_in_pixel();
        // A square plot area, centred vertically.
        let side = pw.min(h);
        let plot = plot.margin((h - side) / 2, (h - side) / 2, 0, pw - side);
        let r_max = self.max_deg();
        let edge = r_max * 1.3; // room for the heading labels
        let mut chart = ChartBuilder::on(&plot)
            .margin(8)
            .build_cartesian_2d(-edge..edge, -edge..edge)
            .drawn()?;
        let grey = BLACK.mix(0.25);
        let font = crate::style(text::TICK);
        // Rings every 10 degrees.
        let mut ring = 10.0;
        while ring <= r_max + 1e-9 {
            let pts: Vec<(f64, f64)> = (0..=360)
                .map(|k| at(f64::from(k).to_radians(), ring))
                .collect();
            chart
                .draw_series(std::iter::once(PathElement::new(pts, grey)))
                .drawn()?;
            let (x, y) = at(-8f64.to_radians(), ring);
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{ring:.0}°"),
                    (x, y),
                    font.clone()
                        .color(&BLACK.mix(0.6))
                        .pos(Pos::new(HPos::Left, VPos::Bottom)),
                )))
                .drawn()?;
            ring += 10.0;
        }
        // Spokes every 30 degrees of heading, labelled outside the outer ring.
        for k in 0..12 {
            let deg = f64::from(k) * 30.0;
            let h_rad = deg.to_radians();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(0.0, 0.0), at(h_rad, r_max)],
                    grey,
                )))
                .drawn()?;
            let label = match k {
                0 => "0° nose uphill".to_string(),
                6 => "180° nose downhill".to_string(),
                _ => format!("{deg:.0}°"),
            };
            let hpos = match k {
                0 | 6 => HPos::Center,
                1..=5 => HPos::Right,
                _ => HPos::Left,
            };
            let vpos = match k {
                0 | 1 | 11 => VPos::Bottom,
                5..=7 => VPos::Top,
                _ => VPos::Center,
            };
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    at(h_rad, r_max * 1.04),
                    font.clone().pos(Pos::new(hpos, vpos)),
                )))
                .drawn()?;
            if k == 3 || k == 9 {
                let side = if k == 3 { "left side" } else { "right side" };
                let (x, y) = at(h_rad, r_max * 1.04);
                for (dy, line) in [(0.055, side), (0.11, "downhill")] {
                    chart
                        .draw_series(std::iter::once(Text::new(
                            line,
                            (x, y - dy * r_max),
                            font.clone().pos(Pos::new(hpos, VPos::Center)),
                        )))
                        .drawn()?;
                }
            }
        }
        for (k, s) in self.series.iter().enumerate() {
            let colour = SERIES[k];
            let mut pts: Vec<(f64, f64)> = s
                .headings_rad
                .iter()
                .zip(&s.overturn_rad)
                .map(|(h, a)| at(*h, a.to_degrees()))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    pts.clone(),
                    colour.mix(0.12).filled(),
                )))
                .drawn()?;
            pts.push(pts[0]);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts,
                    colour.stroke_width(3),
                )))
                .drawn()?;
            let m = &s.minima;
            let lat = at(m.lateral_heading_rad, m.lateral.angle_rad.to_degrees());
            let lon = at(
                m.longitudinal_heading_rad,
                m.longitudinal.angle_rad.to_degrees(),
            );
            chart
                .draw_series([EmptyElement::at(lat)
                    + Circle::new((0, 0), 8, BLACK.filled())
                    + Circle::new((0, 0), 6, colour.filled())])
                .drawn()?;
            chart
                .draw_series([EmptyElement::at(lon)
                    + Rectangle::new([(-7, -7), (7, 7)], BLACK.filled())
                    + Rectangle::new([(-5, -5), (5, 5)], colour.filled())])
                .drawn()?;
        }
        self.draw_key(&key)
    }
}

impl StabilityMap {
    /// How to read the plot, then per vehicle its colour and name and its two minima.
    fn draw_key<DB: DrawingBackend>(&self, key: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let mut entries = vec![
            (Symbol::None, "radius: static overturn angle,".to_string()),
            (
                Symbol::None,
                "the slope (°) that tips the vehicle".to_string(),
            ),
            (Symbol::None, "angle: heading of the nose, from".to_string()),
            (Symbol::None, "uphill (top), anticlockwise".to_string()),
            (Symbol::None, String::new()),
        ];
        for (k, s) in self.series.iter().enumerate() {
            let colour = SERIES[k];
            let m = &s.minima;
            entries.push((Symbol::Line(colour, 3), s.name.clone()));
            entries.push((
                Symbol::Dot(colour, 6),
                format!(
                    "lateral min {:.1}° at {:.0}° ({})",
                    m.lateral.angle_rad.to_degrees(),
                    m.lateral_heading_rad.to_degrees(),
                    m.lateral.edge.name()
                ),
            ));
            entries.push((
                Symbol::Square(colour),
                format!(
                    "longit. min {:.1}° at {:.0}° ({})",
                    m.longitudinal.angle_rad.to_degrees(),
                    m.longitudinal_heading_rad.to_degrees(),
                    m.longitudinal.edge.name()
                ),
            ));
            entries.push((Symbol::None, String::new()));
        }
        key::column(key, &entries, (0, 40))
    }
}
