//! The sloped plane seen from above, the circle and the vehicle's support
//! polygon at successive positions, each coloured by its SI_roll: the
//! publication's Fig. 3.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use tipover::geometry::support_polygon::SupportPolygon;
use tipover::vehicle::stance::Stance;
use tipover::DVec2;

use crate::colour::si_colour;
use crate::heatmap::colour_bar;
use crate::key::{self, Symbol};
use crate::{all_finite, bad, text, Drawn, Figure, PlotError, FONT};

/// The vehicle at one position on the circle.
#[derive(Clone, Debug, PartialEq)]
pub struct TopViewPosition {
    polygon_m: Vec<DVec2>,
    contacts_m: [(DVec2, DVec2); 4],
    cg_foot_m: DVec2,
    projected_cg_m: DVec2,
    si_roll: f64,
}

impl TopViewPosition {
    /// The vehicle standing as `stance` (plane coordinates), with its
    /// projected centre of gravity P (plane coordinates, m) and SI_roll
    /// (percent) there.
    pub fn new(stance: &Stance, projected_cg_m: DVec2, si_roll: f64) -> Result<Self, PlotError> {
        const WHAT: &str = "top view";
        let polygon = SupportPolygon::from_contacts(&stance.contacts)
            .map_err(|e| bad(WHAT, format!("support polygon: {e}")))?;
        all_finite(
            WHAT,
            "coordinate",
            [
                projected_cg_m.x,
                projected_cg_m.y,
                si_roll,
                stance.cg_m.x,
                stance.cg_m.y,
            ],
        )?;
        Ok(Self {
            polygon_m: polygon.vertices().to_vec(),
            contacts_m: stance.contacts.map(|s| (s.a, s.b)),
            cg_foot_m: stance.cg_m.truncate(),
            projected_cg_m,
            si_roll,
        })
    }

    /// Vertices of the support polygon, plane coordinates, m.
    pub fn polygon_m(&self) -> &[DVec2] {
        &self.polygon_m
    }
}

/// The plane from above (plane coordinates: circle centre at the origin,
/// downhill along +Y), the circle of the rear axle centre, and the vehicle
/// at each position: support polygon filled with the colour of its SI_roll,
/// tyre contacts, centre of gravity's foot P0 (black dot) and projected
/// centre of gravity P (white dot).
#[derive(Clone, Debug, PartialEq)]
pub struct TopView {
    title: String,
    slope_rad: f64,
    radius_m: f64,
    positions: Vec<TopViewPosition>,
}

impl TopView {
    /// `slope_rad` in [0, 90) degrees; `radius_m` > 0; at least one position.
    pub fn new(
        title: impl Into<String>,
        slope_rad: f64,
        radius_m: f64,
        positions: Vec<TopViewPosition>,
    ) -> Result<Self, PlotError> {
        const WHAT: &str = "top view";
        if !(0.0..core::f64::consts::FRAC_PI_2).contains(&slope_rad) {
            return Err(bad(
                WHAT,
                format!("slope {slope_rad} rad is not in [0, 90) degrees"),
            ));
        }
        if !(radius_m > 0.0 && radius_m.is_finite()) {
            return Err(bad(WHAT, format!("radius {radius_m} m must be positive")));
        }
        if positions.is_empty() {
            return Err(bad(WHAT, "needs at least one position"));
        }
        Ok(Self {
            title: title.into(),
            slope_rad,
            radius_m,
            positions,
        })
    }

    /// The positions drawn.
    pub fn positions(&self) -> &[TopViewPosition] {
        &self.positions
    }

    /// Extent of everything drawn, m: (min, max) corners, with a margin.
    fn extent(&self) -> (DVec2, DVec2) {
        let mut lo = DVec2::splat(-self.radius_m);
        let mut hi = DVec2::splat(self.radius_m);
        for p in &self.positions {
            for v in p.polygon_m.iter().chain([&p.projected_cg_m]) {
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
        }
        let pad = 0.08 * (hi - lo).max_element();
        (lo - DVec2::splat(pad), hi + DVec2::splat(pad))
    }
}

/// Width of the colour bar's area, px.
const BAR_AREA_PX: u32 = 110;
/// Height of the legend's area under the plot, px.
const KEY_AREA_PX: u32 = 90;

impl Figure for TopView {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let full = root;
        let root = crate::titled(root, &self.title)?;
        let (w, h) = root.dim_in_pixel();
        let (main, key_area) = root.split_vertically(h.saturating_sub(KEY_AREA_PX));
        let (plot, bar) = main.split_horizontally(w.saturating_sub(BAR_AREA_PX));
        let (lo, hi) = self.extent();
        let build = |x: std::ops::Range<f64>, y: std::ops::Range<f64>| {
            ChartBuilder::on(&plot)
                .margin(12)
                .margin_right(80)
                .x_label_area_size(55)
                .y_label_area_size(70)
                .build_cartesian_2d(x, y)
        };
        // Equal scales on both axes: widen whichever range is short for its pixels.
        let (pw, ph) = build(lo.x..hi.x, lo.y..hi.y)
            .drawn()?
            .plotting_area()
            .dim_in_pixel();
        let m_per_px = ((hi.x - lo.x) / f64::from(pw)).max((hi.y - lo.y) / f64::from(ph));
        let c = (lo + hi) / 2.0;
        let half = DVec2::new(f64::from(pw), f64::from(ph)) * m_per_px / 2.0;
        let (lo, hi) = (c - half, c + half);
        let mut chart = build(lo.x..hi.x, lo.y..hi.y).drawn()?;
        chart
            .configure_mesh()
            .x_desc("X (m)")
            .y_desc("Y (m), downhill →")
            .label_style((FONT, text::TICK))
            .axis_desc_style((FONT, text::LABEL))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.08))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .drawn()?;

        self.draw_contours(full, &mut chart, lo, hi)?;

        // The circle of the rear axle centre.
        let circle: Vec<(f64, f64)> = (0..=360)
            .map(|k| {
                let a = f64::from(k).to_radians();
                (self.radius_m * a.cos(), self.radius_m * a.sin())
            })
            .collect();
        chart
            .draw_series(std::iter::once(PathElement::new(
                circle,
                BLACK.mix(0.6).stroke_width(1),
            )))
            .drawn()?;
        chart
            .draw_series(std::iter::once(Cross::new((0.0, 0.0), 5, BLACK.mix(0.6))))
            .drawn()?;

        for p in &self.positions {
            let pts: Vec<(f64, f64)> = p.polygon_m.iter().map(|v| (v.x, v.y)).collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    pts.clone(),
                    si_colour(p.si_roll).mix(0.85).filled(),
                )))
                .drawn()?;
            let mut outline = pts;
            outline.push(outline[0]);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    outline,
                    BLACK.stroke_width(1),
                )))
                .drawn()?;
            chart
                .draw_series(p.contacts_m.iter().map(|(a, b)| {
                    PathElement::new(vec![(a.x, a.y), (b.x, b.y)], BLACK.stroke_width(4))
                }))
                .drawn()?;
            chart
                .draw_series([
                    Circle::new((p.cg_foot_m.x, p.cg_foot_m.y), 3, BLACK.filled()),
                    Circle::new((p.projected_cg_m.x, p.projected_cg_m.y), 4, WHITE.filled()),
                    Circle::new(
                        (p.projected_cg_m.x, p.projected_cg_m.y),
                        4,
                        BLACK.stroke_width(1),
                    ),
                ])
                .drawn()?;
        }
        self.draw_phi_labels(&mut chart)?;
        draw_key(&key_area)?;
        colour_bar(&bar)
    }
}

impl TopView {
    /// Contour lines of the plane (level lines, Y constant) every metre of
    /// height, and a downhill arrow with the slope.
    fn draw_contours<'a, DB: DrawingBackend + 'a>(
        &self,
        full: &DrawingArea<DB, Shift>,
        chart: &mut Chart<'a, DB>,
        lo: DVec2,
        hi: DVec2,
    ) -> Result<(), PlotError> {
        let tan = self.slope_rad.tan();
        let grey = BLACK.mix(0.6);
        let font = crate::style(text::TICK).color(&grey);
        let (px, py) = chart.backend_coord(&(hi.x, hi.y));
        full.draw(&Text::new(
            "height z (m)",
            (px + 8, py - 14),
            crate::style(text::NOTE),
        ))
        .drawn()?;
        if tan > 0.0 {
            // Height above the circle centre is -Y tan(alpha); a line every
            // 0.5 m of height, or sparser so that at most about 12 are drawn.
            let mut dz = 0.5;
            while (hi.y - lo.y) * tan / dz > 12.0 {
                dz *= 2.0;
            }
            let dy = dz / tan;
            let mut k = (lo.y / dy).ceil() as i64;
            while (k as f64) * dy <= hi.y {
                let y = k as f64 * dy;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(lo.x, y), (hi.x, y)],
                        BLACK.mix(0.25).stroke_width(1),
                    )))
                    .drawn()?;
                // Heights on the right, outside the plot, where no data is.
                let z = -y * tan + 0.0; // + 0.0 turns -0 into 0
                let (px, py) = chart.backend_coord(&(hi.x, y));
                full.draw(&Text::new(
                    format!("{z:+.1}"),
                    (px + 8, py),
                    font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .drawn()?;
                k += 1;
            }
        }
        // Downhill arrow, top right, pointing to +Y.
        let len = 0.12 * (hi.y - lo.y);
        let (ax, ay) = (
            hi.x - 0.07 * (hi.x - lo.x),
            hi.y - 0.04 * (hi.y - lo.y) - len,
        );
        let head = 0.25 * len;
        let style = BLACK.stroke_width(3);
        chart
            .draw_series([
                PathElement::new(vec![(ax, ay), (ax, ay + len)], style),
                PathElement::new(
                    vec![
                        (ax - head * 0.5, ay + len - head),
                        (ax, ay + len),
                        (ax + head * 0.5, ay + len - head),
                    ],
                    style,
                ),
            ])
            .drawn()?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("downhill, α = {:.0}°", self.slope_rad.to_degrees()),
                (ax - 0.02 * (hi.x - lo.x), ay + len / 2.0),
                crate::style(text::NOTE).pos(Pos::new(HPos::Right, VPos::Center)),
            )))
            .drawn()?;
        Ok(())
    }

    /// Angular positions named inside the circle, where nothing else is drawn.
    fn draw_phi_labels<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut Chart<'a, DB>,
    ) -> Result<(), PlotError> {
        let font = crate::style(text::NOTE);
        for (deg, name) in [
            (0.0f64, "φ = 0°"),
            (90.0, "φ = 90° (lowest)"),
            (180.0, "φ = 180°"),
            (270.0, "φ = 270° (highest)"),
        ] {
            let a = deg.to_radians();
            let r = 0.62 * self.radius_m;
            let pos = (r * a.cos(), r * a.sin());
            let style = font.clone().pos(Pos::new(HPos::Center, VPos::Center));
            chart
                .draw_series(std::iter::once(Text::new(name, pos, style)))
                .drawn()?;
        }
        Ok(())
    }
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// What the marks mean, in two columns under the plot.
fn draw_key<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
    let left = [
        (
            Symbol::Swatch(si_colour(60.0)),
            "support polygon, coloured by its SI_roll",
        ),
        (Symbol::Line(BLACK, 4), "tyre contacts"),
        (
            Symbol::Line(RGBColor(102, 102, 102), 1),
            "path of the rear axle centre",
        ),
    ];
    let right = [
        (Symbol::Dot(BLACK, 3), "P0: foot of the centre of gravity"),
        (Symbol::Dot(WHITE, 4), "P: projected centre of gravity"),
        (
            Symbol::Line(RGBColor(191, 191, 191), 1),
            "level lines of the plane",
        ),
    ];
    let owned = |e: &[(Symbol, &str)]| -> Vec<(Symbol, String)> {
        e.iter().map(|(s, t)| (*s, (*t).to_string())).collect()
    };
    key::column(area, &owned(&left), (90, 8))?;
    key::column(area, &owned(&right), (480, 8))
}
