//! Colours for stability indices: red at tipping, through yellow, to blue at
//! full stability (a diverging red-yellow-blue scale, readable with the common
//! colour-vision deficiencies), dark red beyond tipping.

use plotters::style::RGBColor;

/// Colour stops: SI_roll (percent) and colour.
const STOPS: [(f64, (u8, u8, u8)); 5] = [
    (0.0, (215, 48, 39)),
    (25.0, (252, 141, 89)),
    (50.0, (254, 224, 144)),
    (75.0, (145, 191, 219)),
    (100.0, (69, 117, 180)),
];

/// Colour of a point past tipping (SI below 0).
pub const TIPPED: RGBColor = RGBColor(103, 0, 13);

/// Colour of a stability index, percent: [`TIPPED`] below 0, the scale from
/// 0 (red) to 100 (blue), blue above 100.
pub fn si_colour(si_percent: f64) -> RGBColor {
    if !(si_percent >= 0.0) {
        return TIPPED;
    }
    for w in STOPS.windows(2) {
        let ((s0, c0), (s1, c1)) = (w[0], w[1]);
        if si_percent <= s1 {
            let t = (si_percent - s0) / (s1 - s0);
            let mix =
                |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
            return RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2));
        }
    }
    let (_, c) = STOPS[STOPS.len() - 1];
    RGBColor(c.0, c.1, c.2)
}

/// Width of a colour band in banded plots and the colour bar, percent.
pub const BAND_PERCENT: f64 = 5.0;

/// The band an index falls in: its lower bound, percent (-5 for everything
/// below 0, 100 for everything from 100 up).
pub fn band(si_percent: f64) -> f64 {
    if !(si_percent >= 0.0) {
        -BAND_PERCENT
    } else if si_percent >= 100.0 {
        100.0
    } else {
        (si_percent / BAND_PERCENT).floor() * BAND_PERCENT
    }
}

/// Colour of a band given by its lower bound: the colour of its middle.
pub fn band_colour(lower_percent: f64) -> RGBColor {
    if lower_percent < 0.0 {
        TIPPED
    } else if lower_percent >= 100.0 {
        si_colour(100.0)
    } else {
        si_colour(lower_percent + BAND_PERCENT / 2.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_ends_and_beyond() {
        assert_eq!(si_colour(0.0), RGBColor(215, 48, 39));
        assert_eq!(si_colour(100.0), RGBColor(69, 117, 180));
        assert_eq!(si_colour(150.0), RGBColor(69, 117, 180));
        assert_eq!(si_colour(-1.0), TIPPED);
        assert_eq!(si_colour(f64::NAN), TIPPED);
        assert_eq!(si_colour(50.0), RGBColor(254, 224, 144));
    }

    #[test]
    fn bands() {
        assert!((band(12.3) - 10.0).abs() < 1e-12);
        assert!((band(-0.1) + BAND_PERCENT).abs() < 1e-12);
        assert!((band(100.0) - 100.0).abs() < 1e-12);
        assert_eq!(band_colour(-5.0), TIPPED);
    }
}
