//! # tipover-plot
//!
//! Figures of tipover results, as PNG or SVG, drawn with `plotters`.
//!
//! Each figure is a value built from the library's result types and checked
//! when it is built ([`TopView`], [`Heatmap`], [`PhiCurves`], [`StabilityMap`]);
//! [`render_png`] and [`render_svg`] draw any of them. Quantities come in SI
//! (m, rad, percent for indices) and are shown in degrees and percent.
//!
//! Text is drawn with an embedded font (DejaVu Sans, `fonts/`), through
//! `ab_glyph`: no system font, no fontconfig. The SVG names the generic
//! `sans-serif` family, so a viewer uses its own sans-serif font.
//!
//! This crate keeps plotting dependencies out of the `tipover` library; it
//! does no I/O of its own: figures come back as bytes or strings.
//!
//! ```
//! use tipover_plot::{render_svg, PhiCurves, CircleGrid, Size};
//! let grid = CircleGrid::new(
//!     vec![0.0, 1.0, 2.0],
//!     vec![0.0, 0.2],
//!     vec![vec![100.0, 100.0, 100.0], vec![80.0, 70.0, 75.0]],
//! )
//! .unwrap();
//! let fig = PhiCurves::new("example", grid, Vec::new()).unwrap();
//! let svg = render_svg(&fig, Size::WIDE).unwrap();
//! assert!(svg.contains("<svg"));
//! ```
#![deny(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod colour;
mod contour;
mod curves;
mod dynamic;
mod font;
mod heatmap;
mod key;
mod platform;
mod polar;
mod profile;
mod riskmap;
mod top_view;

pub use colour::si_colour;
pub use contour::contour_lines;
pub use curves::{PhiCurves, PublishedPoint};
pub use dynamic::{CriticalHeights, DynamicResponse, WheelLoadsTime};
pub use heatmap::{CircleGrid, Heatmap, CONTOUR_LEVELS};
pub use platform::PlatformLoads;
pub use polar::{MapSeries, StabilityMap};
pub use profile::PathProfile;
pub use riskmap::{margin_colour, RiskCell, RiskMapPicture, MAX_PICTURE_CELLS};
pub use top_view::{TopView, TopViewPosition};

use plotters::coord::Shift;
use plotters::prelude::*;

/// Size of a figure in pixels (the SVG's user units too).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    /// Width, px.
    pub width_px: u32,
    /// Height, px.
    pub height_px: u32,
}

impl Size {
    /// 1000 x 650: curves, heatmaps.
    pub const WIDE: Size = Size {
        width_px: 1000,
        height_px: 650,
    };
    /// 900 x 900: the top view, which keeps equal scales.
    pub const SQUARE: Size = Size {
        width_px: 900,
        height_px: 900,
    };
    /// 1100 x 760: the polar stability map with its legend on the right.
    pub const MAP: Size = Size {
        width_px: 1100,
        height_px: 760,
    };
}

/// Largest side of a figure, px: a typo should not ask for gigabytes.
pub const MAX_SIDE_PX: u32 = 8000;
/// Smallest side of a figure, px: below it labels cannot fit.
pub const MIN_SIDE_PX: u32 = 200;

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The data cannot make this figure; the message says what is wrong.
    #[error("cannot plot {figure}: {problem}")]
    BadData {
        /// Which figure.
        figure: &'static str,
        /// What is wrong with its data.
        problem: String,
    },
    /// The size is outside [`MIN_SIDE_PX`, `MAX_SIDE_PX`].
    #[error("figure size {width_px} x {height_px} px: each side must be between {MIN_SIDE_PX} and {MAX_SIDE_PX} px")]
    BadSize {
        /// Width asked for, px.
        width_px: u32,
        /// Height asked for, px.
        height_px: u32,
    },
    /// The drawing back end failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Png(#[from] png::EncodingError),
}

/// A figure that can be drawn on any plotters back end.
pub trait Figure {
    /// Draw the figure on `root`, which is blank.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// The figure as a PNG file (8-bit RGB).
pub fn render_png(figure: &impl Figure, size: Size) -> Result<Vec<u8>, PlotError> {
    check_size(size)?;
    font::ensure()?;
    let (w, h) = (size.width_px, size.height_px);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).drawn()?;
        figure.draw(&root)?;
        root.present().drawn()?;
    }
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// The figure as an SVG document (text as `<text>` in the `sans-serif` family).
pub fn render_svg(figure: &impl Figure, size: Size) -> Result<String, PlotError> {
    check_size(size)?;
    font::ensure()?;
    let mut out = String::new();
    {
        let root =
            SVGBackend::with_string(&mut out, (size.width_px, size.height_px)).into_drawing_area();
        root.fill(&WHITE).drawn()?;
        figure.draw(&root)?;
        root.present().drawn()?;
    }
    Ok(out)
}

fn check_size(size: Size) -> Result<(), PlotError> {
    let ok = |s: u32| (MIN_SIDE_PX..=MAX_SIDE_PX).contains(&s);
    if ok(size.width_px) && ok(size.height_px) {
        Ok(())
    } else {
        Err(PlotError::BadSize {
            width_px: size.width_px,
            height_px: size.height_px,
        })
    }
}

/// Turns a back end's error into a [`PlotError`].
pub(crate) trait Drawn<T> {
    fn drawn(self) -> Result<T, PlotError>;
}

impl<T, E: std::fmt::Display> Drawn<T> for Result<T, E> {
    fn drawn(self) -> Result<T, PlotError> {
        self.map_err(|e| PlotError::Draw(e.to_string()))
    }
}

/// The figure's area below its title, with a small margin above the title.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    root.margin(10, 0, 0, 0)
        .titled(title, (FONT, text::TITLE))
        .drawn()
}

/// The axes of a line chart: descriptions, `x_labels` and `y_labels`
/// ticks labelled in whole numbers, and a faint grid at the ticks.
pub(crate) fn line_chart_mesh<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    x_desc: &str,
    y_desc: &str,
    x_labels: usize,
    y_labels: usize,
) -> Result<(), PlotError> {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(x_labels)
        .y_labels(y_labels)
        .label_style((FONT, text::TICK))
        .axis_desc_style((FONT, text::LABEL))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .drawn()
}

/// Font family name the embedded font is registered under.
pub(crate) const FONT: &str = "sans-serif";

/// Text sizes, px, for a figure about 1000 px wide.
pub(crate) mod text {
    pub const TITLE: u32 = 24;
    pub const LABEL: u32 = 19;
    pub const TICK: u32 = 16;
    pub const NOTE: u32 = 15;
}

/// The embedded font at `size_px`, black, anchored at its top left.
pub(crate) fn style(size_px: u32) -> TextStyle<'static> {
    TextStyle::from((FONT, size_px).into_font())
}

/// A `BadData` error for `figure`.
pub(crate) fn bad(figure: &'static str, problem: impl Into<String>) -> PlotError {
    PlotError::BadData {
        figure,
        problem: problem.into(),
    }
}

/// Check that every value is finite.
pub(crate) fn all_finite(
    figure: &'static str,
    what: &str,
    values: impl IntoIterator<Item = f64>,
) -> Result<(), PlotError> {
    for (i, v) in values.into_iter().enumerate() {
        if !v.is_finite() {
            return Err(bad(
                figure,
                format!("{what} #{i} is {v}, not a finite number"),
            ));
        }
    }
    Ok(())
}

/// Tableau-10: distinct colours for series told apart by a legend.
pub(crate) const SERIES: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];
