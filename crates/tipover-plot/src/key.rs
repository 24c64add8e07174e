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
    let (width, _) = area.dim_in_pixel();
    let mut row = 0;
    for (s, label) in entries {
        let row_y = y + row * ROW_PX;
        let text_x = if matches!(s, Symbol::None) { x } else { x + 34 };
        symbol(area, *s, (x + 13, row_y + 9))?;
        // Wrap at spaces so that a long name stays inside the key's area.
        let room = (width as i32 - text_x - 4).max(1) as u32;
        let fits = |t: &str| {
            area.estimate_text_size(t, &font)
                .map_or(true, |(w, _)| w <= room)
        };
        let mut line = String::new();
        let mut lines = Vec::new();
        for word in label.split(' ') {
            let candidate = if line.is_empty() {
                word.to_string()
            } else {
                format!("{line} {word}")
            };
            if fits(&candidate) || line.is_empty() {
                line = candidate;
            } else {
                lines.push(std::mem::replace(&mut line, word.to_string()));
            }
        }
        lines.push(line);
        for (i, l) in lines.into_iter().enumerate() {
            let ly = y + (row + i as i32) * ROW_PX;
            area.draw(&Text::new(l, (text_x, ly), font.clone()))
                .drawn()?;
            if i > 0 {
                row += 1;
            }
        }
        row += 1;
    }
    Ok(())
}
