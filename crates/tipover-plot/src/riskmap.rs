//! The risk map as a picture: the smallest tilt margin over the headings
//! in a diverging colour scale (red near tipping, yellow, blue with room to
//! spare) over a hillshade, cells where the vehicle cannot stand marked,
//! no data in grey; a colour bar, a legend and a scale bar.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::key::{self, Symbol};
use crate::{bad, style, text, Drawn, Figure, PlotError};

/// What a cell of the picture shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RiskCell {
    /// The smallest margin, degrees, and the hillshade (0 dark to 1 lit).
    Margin(f32, f32),
    /// The vehicle cannot stand (tips or rolls away at some heading).
    CannotStand,
    /// No friction-free answer (a free joint held by friction), or no
    /// answer from the core.
    HeldByFriction,
    /// No data, or the vehicle's footprint leaves the data, with the hillshade where known.
    NoData(f32),
}

/// The risk map picture (PNG only: it is a raster).
#[derive(Clone, Debug, PartialEq)]
pub struct RiskMapPicture {
    title: String,
    cols: usize,
    rows: usize,
    cells: Vec<RiskCell>,
    m_per_px: f64,
    scale_deg: f64,
}

/// Most cells of the picture on a side (a larger map is reduced first).
pub const MAX_PICTURE_CELLS: usize = 2000;
/// Width of the legend's area, px.
const KEY_AREA_PX: u32 = 290;
/// Cannot stand: near black purple.
const CANNOT: RGBColor = RGBColor(45, 0, 40);
/// Held by friction: mid grey-violet.
const HELD: RGBColor = RGBColor(150, 120, 170);

/// The diverging scale: red at 0, yellow at a third, light at the middle,
/// blue at the top of the scale (`top_deg`).
pub fn margin_colour(margin_deg: f64, top_deg: f64) -> RGBColor {
    const STOPS: [(f64, (u8, u8, u8)); 5] = [
        (0.0, (165, 0, 38)),
        (0.25, (244, 109, 67)),
        (0.5, (254, 224, 144)),
        (0.75, (116, 173, 209)),
        (1.0, (49, 54, 149)),
    ];
    let t = (margin_deg / top_deg).clamp(0.0, 1.0);
    for w in STOPS.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            let f = (t - t0) / (t1 - t0);
            let mix =
                |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
            return RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2));
        }
    }
    RGBColor(49, 54, 149)
}

impl RiskMapPicture {
    /// `cols` x `rows` cells (row 0 north), `m_per_px` metres per cell (for
    /// the scale bar), the colour scale from 0 to `scale_deg` degrees.
    pub fn new(
        title: impl Into<String>,
        cols: usize,
        rows: usize,
        cells: Vec<RiskCell>,
        m_per_px: f64,
        scale_deg: f64,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "risk map";
        if cols == 0
            || rows == 0
            || cols > MAX_PICTURE_CELLS
            || rows > MAX_PICTURE_CELLS
            || cells.len() != cols * rows
        {
            return Err(bad(
                WHAT,
                format!("needs 1 to {MAX_PICTURE_CELLS} cells a side and one value per cell"),
            ));
        }
        if !(m_per_px.is_finite() && m_per_px > 0.0 && scale_deg.is_finite() && scale_deg > 0.0) {
            return Err(bad(
                WHAT,
                "the cell size and the colour scale must be positive",
            ));
        }
        Ok(Self {
            title: title.into(),
            cols,
            rows,
            cells,
            m_per_px,
            scale_deg,
        })
    }
}

fn shade(c: RGBColor, s: f32) -> RGBColor {
    let k = 0.55 + 0.45 * f64::from(s.clamp(0.0, 1.0));
    let f = |x: u8| (f64::from(x) * k).round() as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

/// A round length near `target_m`: 1, 2 or 5 times a power of ten.
fn round_length(target_m: f64) -> f64 {
    let p = 10f64.powf(target_m.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * p)
        .filter(|l| *l <= target_m)
        .fold(p, f64::max)
}

impl Figure for RiskMapPicture {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = crate::titled(root, &self.title)?;
        let (w, h) = root.dim_in_pixel();
        let (map, key_area) = root.split_horizontally(w.saturating_sub(KEY_AREA_PX));
        let (mw, mh) = map.dim_in_pixel();
        // Equal scales: whole pixels per cell where the map is small.
        let margin = 16u32;
        let bar_room = 50u32;
        let avail_w = mw.saturating_sub(2 * margin) as f64;
        let avail_h = mh.saturating_sub(2 * margin + bar_room) as f64;
        let px = (avail_w / self.cols as f64).min(avail_h / self.rows as f64);
        if !(px > 0.0) {
            return Err(bad("risk map", "the figure is too small for the map"));
        }
        let (ox, oy) = (margin as i32, margin as i32);
        let (iw, ih) = (
            (self.cols as f64 * px) as i32,
            (self.rows as f64 * px) as i32,
        );
        for y in 0..ih {
            let r = ((y as f64 / px) as usize).min(self.rows - 1);
            for x in 0..iw {
                let c = ((x as f64 / px) as usize).min(self.cols - 1);
                let colour = match self.cells[r * self.cols + c] {
                    RiskCell::Margin(m, s) => shade(margin_colour(f64::from(m), self.scale_deg), s),
                    RiskCell::CannotStand => CANNOT,
                    RiskCell::HeldByFriction => HELD,
                    RiskCell::NoData(s) => shade(RGBColor(225, 225, 225), s),
                };
                map.draw_pixel((ox + x, oy + y), &colour).drawn()?;
            }
        }
        map.draw(&Rectangle::new(
            [(ox, oy), (ox + iw, oy + ih)],
            BLACK.stroke_width(1),
        ))
        .drawn()?;
        // Scale bar under the map, a fifth of its width, north arrow beside it.
        let m_per_screen_px = self.m_per_px / px;
        let len_m = round_length(iw as f64 / 5.0 * m_per_screen_px);
        let len_px = (len_m / m_per_screen_px).round() as i32;
        let by = oy + ih + 22;
        map.draw(&Rectangle::new(
            [(ox, by), (ox + len_px, by + 8)],
            BLACK.filled(),
        ))
        .drawn()?;
        map.draw(&Text::new(
            if len_m >= 1000.0 {
                format!("{} km", len_m / 1000.0)
            } else {
                format!("{len_m} m")
            },
            (ox + len_px + 10, by - 4),
            style(text::NOTE),
        ))
        .drawn()?;
        map.draw(&Text::new(
            "north up",
            (ox + iw - 80, by - 4),
            style(text::NOTE),
        ))
        .drawn()?;
        // Colour bar and legend.
        let (kw, _) = key_area.dim_in_pixel();
        let bar_x = 20;
        let (bar_top, bar_h) = (76i32, (h as i32 - 360).clamp(120, 360));
        key_area
            .draw(&Text::new(
                "smallest tilt margin",
                (bar_x - 6, 16),
                style(text::NOTE),
            ))
            .drawn()?;
        key_area
            .draw(&Text::new(
                "over headings (°)",
                (bar_x - 6, 16 + key::ROW_PX - 6),
                style(text::NOTE),
            ))
            .drawn()?;
        for y in 0..bar_h {
            let m = self.scale_deg * (1.0 - y as f64 / bar_h as f64);
            key_area
                .draw(&Rectangle::new(
                    [(bar_x, bar_top + y), (bar_x + 26, bar_top + y + 1)],
                    margin_colour(m, self.scale_deg).filled(),
                ))
                .drawn()?;
        }
        for k in 0..=5 {
            let m = self.scale_deg * k as f64 / 5.0;
            let y = bar_top + bar_h - (bar_h as f64 * k as f64 / 5.0) as i32;
            let label = if k == 5 {
                format!("{m:.0} and over")
            } else {
                format!("{m:.0}")
            };
            key_area
                .draw(&Text::new(label, (bar_x + 34, y - 8), style(text::NOTE)))
                .drawn()?;
        }
        let entries = vec![
            (
                Symbol::Swatch(CANNOT),
                "cannot stand (tips or rolls away at some heading)".to_string(),
            ),
            (
                Symbol::Swatch(HELD),
                "no answer: held by friction, or none from the core".to_string(),
            ),
            (
                Symbol::Swatch(RGBColor(225, 225, 225)),
                "no data under the vehicle".to_string(),
            ),
            (
                Symbol::None,
                "over a hillshade (light from the north-west)".to_string(),
            ),
        ];
        let _ = kw;
        key::column(&key_area, &entries, (0, bar_top + bar_h + 24))
    }
}
