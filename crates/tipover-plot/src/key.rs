//! Legends drawn by hand in an area of their own, so that they never cover data.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{style, text, Drawn, PlotError};

/// What stands before a legend entry's text.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Symbol {
    /// A line of this colour and width, px.
    Line(RGBColor, u32),
    /// A filled box.
    Swatch(RGBColor),
    /// A filled dot with a black outline.
    Dot(RGBColor, i32),
    /// A filled square with a black outline.
    Square(RGBColor),
    /// A filled triangle with a black outline.
    Triangle(RGBColor),
    /// Nothing: a heading or a note.
    None,
}

/// Height of one entry, px.
pub(crate) const ROW_PX: i32 = 26;

/// Draw `symbol` centred at `(x, y)` in `area`'s pixels.
pub(crate) fn symbol<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: Symbol,
    (x, y): (i32, i32),
) -> Result<(), PlotError> {
    match s {
        Symbol::Line(c, w) => area
            .draw(&PathElement::new(
                vec![(x - 13, y), (x + 13, y)],
                c.stroke_width(w),
            ))
            .drawn(),
        Symbol::Swatch(c) => area
            .draw(&Rectangle::new(
                [(x - 12, y - 7), (x + 12, y + 7)],
                c.filled(),
            ))
            .drawn(),
        Symbol::Dot(c, r) => {
            area.draw(&Circle::new((x, y), r + 1, BLACK.filled()))
                .drawn()?;
            area.draw(&Circle::new((x, y), r, c.filled())).drawn()
        }
        Symbol::Square(c) => {
            area.draw(&Rectangle::new(
                [(x - 7, y - 7), (x + 7, y + 7)],
                BLACK.filled(),
            ))
            .drawn()?;
            area.draw(&Rectangle::new(
                [(x - 5, y - 5), (x + 5, y + 5)],
                c.filled(),
            ))
            .drawn()
        }
        Symbol::Triangle(c) => {
            area.draw(&TriangleMarker::new((x, y), 10, BLACK.filled()))
                .drawn()?;
            area.draw(&TriangleMarker::new((x, y), 7, c.filled()))
                .drawn()
        }
        Symbol::None => Ok(()),
    }
}

/// Entries one under the other from `(x, y)`: symbol, then text.
pub(crate) fn column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(Symbol, String)],
    (x, y): (i32, i32),
) -> Result<(), PlotError> {
    let font = style(text::NOTE);
    for (k, (s, label)) in entries.iter().enumerate() {
        let row_y = y + k as i32 * ROW_PX;
        let text_x = if matches!(s, Symbol::None) { x } else { x + 34 };
        symbol(area, *s, (x + 13, row_y + 9))?;
        area.draw(&Text::new(label.clone(), (text_x, row_y), font.clone()))
            .drawn()?;
    }
    Ok(())
}
