//! ESRI ASCII grids (`.asc`): a header (`ncols`, `nrows`, `xllcorner` or
//! `xllcenter`, `yllcorner` or `yllcenter`, `cellsize` or `dx` and `dy`,
//! optional `NODATA_value`) and the rows from north to south. The CRS comes
//! from a `.prj` beside it (WKT): `PROJCS` is projected (metres, or the
//! unit it names), `GEOGCS` alone geographic; without one, coordinates are
//! taken as metres and the output says so.
//!
//! The values are read a token at a time, so memory is the heights alone.

use std::io::{BufRead, BufReader};
use std::path::Path;

use crate::dem::{check_file_holds, check_size, Crs, Dem, DemBuilder, DemError, Georef};
use crate::geotiff::ReadOptions;

/// Longest token (a number or a header word), bytes.
const MAX_TOKEN: usize = 64;
/// Largest `.prj`, bytes.
const MAX_PRJ_BYTES: u64 = 64 << 10;

/// Read an ESRI ASCII grid, with the `.prj` beside it if there is one.
pub fn read(path: &Path, options: ReadOptions) -> Result<Dem, DemError> {
    let f = crate::dem::open(path)?;
    let prj = read_prj(path, &f.name)?;
    let prj = prj.as_ref().map(|(name, wkt)| Prj { name, wkt });
    read_from(&f.name, BufReader::new(f.file), f.len, prj, options)
}

/// A `.prj` as read: its name (for messages) and its WKT.
#[derive(Clone, Copy, Debug)]
pub struct Prj<'a> {
    /// The file's name.
    pub name: &'a str,
    /// Its text.
    pub wkt: &'a str,
}

/// Read an ESRI ASCII grid of `len` bytes from `reader`, named `name` in
/// errors, its CRS from `prj` (without one, coordinates are metres).
pub fn read_from<R: BufRead>(
    name: &str,
    reader: R,
    len: u64,
    prj: Option<Prj<'_>>,
    options: ReadOptions,
) -> Result<Dem, DemError> {
    let mut t = Tokens {
        r: reader,
        line: 1,
        pos: 0,
        start: 0,
    };
    let (header, first_value) = read_header(&mut t, name)?;
    // Where the values start: the first one was just read.
    let values_at = t.start;
    let grid = Grid::of(name, &header, prj)?;
    let (cols, rows) = (grid.cols as u64, grid.rows as u64);
    check_size(name, cols, rows, options.max_cells)?;
    // Each value takes a character and a separator (the last none).
    check_file_holds(
        name,
        cols,
        rows,
        values_at + 2 * cols * rows - 1,
        len,
        "the header and a digit and a space a value",
    )?;
    grid.georef.check(name, grid.cols, grid.rows)?;
    let b = read_values(&mut t, name, first_value, &grid)?;
    b.finish(name, grid.georef, grid.nodata)
}

/// The header's (key in lower case, value) pairs, and the first value's
/// token after them.
fn read_header<R: BufRead>(
    t: &mut Tokens<R>,
    name: &str,
) -> Result<(Vec<(String, f64)>, String), DemError> {
    let mut header: Vec<(String, f64)> = Vec::new();
    loop {
        let Some(tok) = t.next(name)? else {
            return Err(DemError::format(name, "ends inside the header"));
        };
        if !tok.starts_with(|c: char| c.is_ascii_alphabetic()) {
            return Ok((header, tok));
        }
        let key = tok.to_ascii_lowercase();
        let Some(v) = t.next(name)? else {
            return Err(DemError::format(
                name,
                format!("header `{tok}` has no value"),
            ));
        };
        let v: f64 = v.parse().map_err(|_| {
            DemError::format(
                name,
                format!(
                    "line {}: header `{tok}` value {v:?} is not a number",
                    t.line
                ),
            )
        })?;
        if header.len() > 16 {
            return Err(DemError::format(
                name,
                "the header has more than 16 entries",
            ));
        }
        header.push((key, v));
    }
}

/// What the header says: the size, the georeferencing, the nodata value.
struct Grid {
    cols: usize,
    rows: usize,
    georef: Georef,
    nodata: Option<f64>,
}

impl Grid {
    fn of(name: &str, header: &[(String, f64)], prj: Option<Prj<'_>>) -> Result<Grid, DemError> {
        let get = |k: &str| header.iter().find(|(key, _)| key == k).map(|(_, v)| *v);
        let count = |k: &str| -> Result<usize, DemError> {
            let v =
                get(k).ok_or_else(|| DemError::format(name, format!("the header has no `{k}`")))?;
            if !(v >= 0.0 && v.fract() == 0.0 && v <= 1e12) {
                return Err(DemError::format(
                    name,
                    format!("`{k}` {v} is not a whole number of cells"),
                ));
            }
            Ok(v as usize)
        };
        let (cols, rows) = (count("ncols")?, count("nrows")?);
        let (dx, dy) = match (get("cellsize"), get("dx"), get("dy")) {
            (Some(c), _, _) => (c, c),
            (None, Some(dx), Some(dy)) => (dx, dy),
            _ => {
                return Err(DemError::format(
                    name,
                    "the header has no `cellsize` (nor `dx` and `dy`)",
                ))
            }
        };
        if !(dx.is_finite() && dy.is_finite() && dx > 0.0 && dy > 0.0) {
            return Err(DemError::format(
                name,
                format!("cell size {dx} x {dy} must be positive"),
            ));
        }
        // The lower-left corner or centre, and which.
        let corner = |corner: &str, centre: &str| match (get(corner), get(centre)) {
            (Some(v), _) => Ok((v, false)),
            (None, Some(v)) => Ok((v, true)),
            _ => Err(DemError::format(
                name,
                format!("missing georeferencing: the header has no `{corner}` or `{centre}`"),
            )),
        };
        let (x_ll, x_centre) = corner("xllcorner", "xllcenter")?;
        let (y_ll, y_centre) = corner("yllcorner", "yllcenter")?;
        if !(x_ll.is_finite() && y_ll.is_finite()) {
            return Err(DemError::format(
                name,
                "the lower-left corner is not finite",
            ));
        }
        // Centre of the top-left cell.
        let x0 = if x_centre { x_ll } else { x_ll + 0.5 * dx };
        let y_bottom_centre = if y_centre { y_ll } else { y_ll + 0.5 * dy };
        let y0 = y_bottom_centre + (rows as f64 - 1.0) * dy;
        let crs = match prj {
            Some(p) => prj_crs(p, name)?,
            None => Crs::UnknownMetres,
        };
        Ok(Grid {
            cols,
            rows,
            georef: Georef {
                x0,
                y0,
                dx,
                dy: -dy,
                crs,
                geokeys: None,
            },
            nodata: get("nodata_value"),
        })
    }
}

/// The values, from `first` (the token after the header) on, into a
/// builder of the grid's size: exactly cols x rows of them.
fn read_values<R: BufRead>(
    t: &mut Tokens<R>,
    name: &str,
    first: String,
    grid: &Grid,
) -> Result<DemBuilder, DemError> {
    let (cols, rows) = (grid.cols, grid.rows);
    let mut b = DemBuilder::new(cols, rows, 1.0);
    let mut tok = Some(first);
    for k in 0..cols * rows {
        let Some(s) = tok.take() else {
            return Err(DemError::format(
                name,
                format!("ends after {k} of {} values ({cols} x {rows})", cols * rows),
            ));
        };
        let v: f64 = s.parse().map_err(|_| {
            DemError::format(
                name,
                format!("line {}: value {s:?} is not a number", t.line),
            )
        })?;
        // The nodata value is a marker: equal as written, not nearly.
        #[allow(clippy::float_cmp)]
        let is_nodata = grid.nodata.is_some_and(|n| v == n) || !v.is_finite();
        b.set(k % cols, k / cols, (!is_nodata).then_some(v));
        if k + 1 < cols * rows {
            tok = t.next(name)?;
        }
    }
    if t.next(name)?.is_some() {
        return Err(DemError::format(
            name,
            format!("has more values than {cols} x {rows}"),
        ));
    }
    Ok(b)
}

/// The `.prj` beside the grid (its name and text), if there is one.
fn read_prj(path: &Path, name: &str) -> Result<Option<(String, String)>, DemError> {
    let prj = path.with_extension("prj");
    let Ok(meta) = std::fs::metadata(&prj) else {
        return Ok(None);
    };
    if !meta.is_file() || meta.len() > MAX_PRJ_BYTES {
        return Err(DemError::format(
            name,
            format!(
                "{} is not a small regular file (at most {MAX_PRJ_BYTES} bytes)",
                prj.display()
            ),
        ));
    }
    let text = std::fs::read_to_string(&prj).map_err(|source| DemError::Io {
        file: prj.display().to_string(),
        source,
    })?;
    Ok(Some((prj.display().to_string(), text)))
}

/// The CRS of a `.prj`'s WKT.
fn prj_crs(prj: Prj<'_>, name: &str) -> Result<Crs, DemError> {
    if prj.wkt.len() as u64 > MAX_PRJ_BYTES {
        return Err(DemError::format(
            name,
            format!("{} is larger than {MAX_PRJ_BYTES} bytes", prj.name),
        ));
    }
    let upper = prj.wkt.to_ascii_uppercase();
    let epsg = last_epsg(&upper);
    if upper.contains("PROJCS") || upper.contains("PROJCRS") {
        let unit_m = if upper.contains("FOOT_US") || upper.contains("US SURVEY FOOT") {
            1200.0 / 3937.0
        } else if upper.contains("UNIT[\"FOOT") {
            0.3048
        } else {
            1.0
        };
        Ok(Crs::Projected { epsg, unit_m })
    } else if upper.contains("GEOGCS") || upper.contains("GEOGCRS") {
        Ok(Crs::Geographic { epsg })
    } else {
        Err(DemError::format(
            name,
            format!(
                "{}: not a WKT coordinate system (no PROJCS or GEOGCS)",
                prj.name
            ),
        ))
    }
}

/// The last `AUTHORITY["EPSG","n"]` of a WKT (the CRS's own comes last).
fn last_epsg(wkt: &str) -> Option<u32> {
    let at = wkt.rfind("AUTHORITY[\"EPSG\",\"")?;
    let rest = &wkt[at + 18..];
    rest[..rest.find('"')?].parse().ok()
}

/// Whitespace-separated tokens with the line number, the bytes read and
/// where the last token started.
struct Tokens<R> {
    r: R,
    line: usize,
    pos: u64,
    start: u64,
}

impl<R: BufRead> Tokens<R> {
    fn next(&mut self, name: &str) -> Result<Option<String>, DemError> {
        let mut tok = Vec::new();
        loop {
            let buf = self.r.fill_buf().map_err(|source| DemError::Io {
                file: name.to_string(),
                source,
            })?;
            if buf.is_empty() {
                break;
            }
            let mut used = 0;
            let mut done = false;
            for &c in buf {
                used += 1;
                if c.is_ascii_whitespace() {
                    if c == b'\n' {
                        self.line += 1;
                    }
                    if !tok.is_empty() {
                        done = true;
                        break;
                    }
                } else {
                    if tok.len() >= MAX_TOKEN {
                        return Err(DemError::format(
                            name,
                            format!("line {}: a token longer than {MAX_TOKEN} bytes (not an ASCII grid?)", self.line),
                        ));
                    }
                    if tok.is_empty() {
                        self.start = self.pos + used as u64 - 1;
                    }
                    tok.push(c);
                }
            }
            self.r.consume(used);
            self.pos += used as u64;
            if done {
                break;
            }
        }
        if tok.is_empty() {
            return Ok(None);
        }
        String::from_utf8(tok).map(Some).map_err(|_| {
            DemError::format(
                name,
                format!("line {}: not UTF-8 text (not an ASCII grid?)", self.line),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn tmp(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("tipover-asc-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_grid_reads_with_its_corner_and_nodata() {
        let d = tmp("ok");
        let p = write(
            &d,
            "g.asc",
            "ncols 3\nnrows 2\nxllcorner 100\nyllcorner 200\ncellsize 10\nNODATA_value -9999\n1 2 3\n4 -9999 6\n",
        );
        let dem = read(&p, ReadOptions::DEFAULT).unwrap();
        assert_eq!((dem.cols(), dem.rows()), (3, 2));
        assert_eq!(dem.height_m(0, 0), Some(1.0));
        assert_eq!(dem.height_m(1, 1), None);
        // The centre of the top-left cell: half a cell in from the corner, top row.
        let (x, y) = dem.grid_to_crs(0.0, 0.0);
        assert!((x - 105.0).abs() < 1e-12 && (y - 215.0).abs() < 1e-12);
        assert_eq!(dem.georef.crs, Crs::UnknownMetres);
    }

    #[test]
    fn bad_grids_are_errors_that_name_the_file() {
        let d = tmp("bad");
        for (text, want) in [
            (
                "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n10 20 30\n40 50\n",
                "ends after 5",
            ),
            (
                "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4\n",
                "need at least 62 bytes",
            ),
            (
                "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 x\n",
                "not a number",
            ),
            (
                "ncols 3\nnrows 2\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n",
                "xllcorner",
            ),
            (
                "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2 3\n4 5 6\n",
                "positive",
            ),
            (
                "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1e-300\n1 2\n3 4\n",
                "cells of 1e-300 x 1e-300 m",
            ),
            (
                "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1e6\n1 2\n3 4\n",
                "cells of 1e6 x 1e6 m",
            ),
            (
                "ncols 300000\nnrows 300000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n",
                "too large",
            ),
            (
                "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3 4 5\n",
                "more values",
            ),
        ] {
            let p = write(&d, "b.asc", text);
            let e = read(&p, ReadOptions::DEFAULT).unwrap_err().to_string();
            assert!(e.contains("b.asc") && e.contains(want), "{e}");
        }
    }
}
