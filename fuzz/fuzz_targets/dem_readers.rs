//! The elevation readers over arbitrary bytes: the first byte picks a
//! GeoTIFF (0), an ESRI ASCII grid without a `.prj` (1) or with one (2:
//! the `.prj`'s text, a NUL byte, then the grid). They never panic, never
//! take more than the cell limit's memory, and a raster they accept has
//! finite heights, coordinates and cell sizes. (The GeoTIFF reader catches
//! its decoder's panics as a last line; libfuzzer-sys's panic hook aborts
//! on any panic all the same, so a panic of the decoder is found here and
//! is to be checked for before decoding.)
#![no_main]

use std::io::Cursor;

use libfuzzer_sys::fuzz_target;
use tipover_terrain::asc::{self, Prj};
use tipover_terrain::dem::Dem;
use tipover::ground::Ground;
use tipover_terrain::geotiff::{self, ReadOptions};
use tipover_terrain::surface::{Site, TerrainGround};

/// At most 4 M cells (16 MB of heights): the readers' own checks decide
/// below that; the default limit would only make slow inputs.
const OPTIONS: ReadOptions = ReadOptions {
    max_cells: 1 << 22,
};

fn check(dem: &Dem) {
    let (cols, rows) = (dem.cols(), dem.rows());
    assert!(cols >= 2 && rows >= 2 && (cols * rows) as u64 <= OPTIONS.max_cells);
    let (lo, hi) = dem.height_range_m();
    assert!(lo.is_finite() && hi.is_finite() && lo <= hi, "{lo} {hi}");
    for (c, r) in [(0, 0), (cols - 1, rows - 1), (cols / 2, rows / 2)] {
        assert!(dem.height_m(c, r).is_none_or(f64::is_finite));
        let (x, y) = dem.grid_to_crs(c as f64, r as f64);
        assert!(x.is_finite() && y.is_finite(), "{x} {y}");
        let (mx, my) = dem.metres_per_cell(r as f64);
        assert!(mx.is_finite() && my.is_finite() && mx != 0.0 && my != 0.0);
        let shade = tipover_terrain::hillshade(dem, c, r);
        assert!((0.0..=1.0).contains(&shade));
    }
    // The bicubic surface between the first nodes, as a placement reads it.
    if let Some(site) = Site::new(dem, 0.5, 0.5) {
        let ground = TerrainGround::new(dem, site);
        if let Some(s) = ground.surface(tipover::DVec2::new(0.1, -0.1)) {
            assert!(s.height_m.is_finite() && s.gradient.is_finite());
            let h = ground.height_m(tipover::DVec2::new(0.1, -0.1)).expect("a height");
            assert!((h - s.height_m).abs() <= 1e-9 * (1.0 + h.abs()), "{h} {}", s.height_m);
        }
    }
    let _ = dem.scale_note();
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let len = rest.len() as u64;
    let dem = match mode {
        0 => geotiff::read_from("fuzz.tif", Cursor::new(rest), len, OPTIONS),
        1 => asc::read_from("fuzz.asc", rest, len, None, OPTIONS),
        2 => {
            let at = rest.iter().position(|&b| b == 0).unwrap_or(rest.len());
            let Ok(wkt) = std::str::from_utf8(&rest[..at]) else {
                return;
            };
            let grid = rest.get(at + 1..).unwrap_or_default();
            let prj = Prj {
                name: "fuzz.prj",
                wkt,
            };
            asc::read_from("fuzz.asc", grid, grid.len() as u64, Some(prj), OPTIONS)
        }
        _ => return,
    };
    match dem {
        Ok(dem) => check(&dem),
        Err(e) => {
            let text = e.to_string();
            assert!(text.starts_with("fuzz."), "{text}");
        }
    }
});
