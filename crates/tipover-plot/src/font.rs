//! The embedded font: DejaVu Sans (fonts/DejaVuSans.ttf, licence in
//! fonts/LICENSE-DejaVu.txt), registered with plotters once per process.

use std::sync::OnceLock;

use plotters::style::FontStyle;

use crate::{PlotError, FONT};

static DEJAVU_SANS: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Register the font unless done already.
pub(crate) fn ensure() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw(
            "the embedded font fonts/DejaVuSans.ttf could not be read".into(),
        ))
    }
}
