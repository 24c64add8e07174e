//! An elevation model in memory: a grid of heights at cell centres, its
//! georeferencing (north-up, no rotation), its nodata cells, and the metres
//! per cell at each row.
//!
//! Heights are kept as `f32` offsets from one base height (`f64`), so a
//! 20000 x 20000 raster takes 1.6 GB and heights keep a resolution of a
//! few hundredths of a millimetre over a relief of hundreds of metres.
//! A nodata cell is NaN inside and never takes part in a height: a vehicle
//! over one has no ground.

use crate::geodesy::metres_per_degree;

/// Largest raster read by default, cells (500 M cells: 2 GB of heights;
/// a 20000 x 20000 raster is 400 M).
pub const MAX_CELLS: u64 = 500_000_000;
/// Largest side of a raster, cells.
pub const MAX_SIDE: u64 = 1_000_000;
/// Bytes each cell takes in memory.
pub const BYTES_PER_CELL: u64 = 4;
/// Smallest side of a cell, m: below it slopes between neighbours are
/// noise (and would overflow).
pub const MIN_CELL_M: f64 = 1e-3;
/// Largest side of a cell, m.
pub const MAX_CELL_M: f64 = 1e5;

/// The coordinate reference system, as far as tipover needs it.
#[derive(Clone, Debug, PartialEq)]
pub enum Crs {
    /// Projected coordinates (easting, northing) in a linear unit.
    Projected {
        /// EPSG code of the projected CRS, when the file gives one.
        epsg: Option<u32>,
        /// Metres per unit of the coordinates (1 for metres).
        unit_m: f64,
    },
    /// Geographic coordinates (longitude, latitude) in degrees.
    Geographic {
        /// EPSG code of the geographic CRS, when the file gives one.
        epsg: Option<u32>,
    },
    /// No CRS given (an ESRI ASCII grid without a `.prj`): coordinates are
    /// taken as metres.
    UnknownMetres,
}

/// Where the raster lies: CRS coordinates of the centre of cell (0, 0) and
/// the step per column and per row (a north-up raster has `dy` < 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Georef {
    /// CRS x of the centre of cell (column 0, row 0).
    pub x0: f64,
    /// CRS y of that centre.
    pub y0: f64,
    /// CRS x step per column.
    pub dx: f64,
    /// CRS y step per row (negative when rows run south).
    pub dy: f64,
    /// The CRS.
    pub crs: Crs,
    /// The GeoTIFF keys of the source, to write back unchanged (the
    /// GeoKeyDirectory, its double and ASCII parameters), when it had them.
    pub geokeys: Option<GeoKeys>,
}

/// GeoTIFF keys as read: the three tags that carry them.
#[derive(Clone, Debug, PartialEq)]
pub struct GeoKeys {
    /// GeoKeyDirectoryTag (34735).
    pub directory: Vec<u16>,
    /// GeoDoubleParamsTag (34736).
    pub doubles: Vec<f64>,
    /// GeoAsciiParamsTag (34737).
    pub ascii: String,
}

/// Why a raster is not a usable elevation model.
#[derive(Debug, thiserror::Error)]
pub enum DemError {
    /// The file could not be read.
    #[error("{file}: cannot read it: {source}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The raster needs more memory than the limit.
    #[error("{file}: the raster of {cols} x {rows} cells is too large for memory: it needs {needed_mb} MB as heights, more than the limit of {limit_mb} MB ({limit_cells} cells)")]
    TooLarge {
        /// The file.
        file: String,
        /// Columns.
        cols: u64,
        /// Rows.
        rows: u64,
        /// Memory the heights need, MB.
        needed_mb: u64,
        /// The limit, MB.
        limit_mb: u64,
        /// The limit, cells.
        limit_cells: u64,
    },
    /// Fewer than 2 x 2 cells.
    #[error("{file}: the raster has {cols} x {rows} cells; a DEM needs at least 2 x 2")]
    TooSmall {
        /// The file.
        file: String,
        /// Columns.
        cols: u64,
        /// Rows.
        rows: u64,
    },
    /// The file's format is wrong or unsupported.
    #[error("{file}: {problem}")]
    Format {
        /// The file.
        file: String,
        /// What is wrong and what would be right.
        problem: String,
    },
}

impl DemError {
    /// A format problem in `file`.
    pub fn format(file: &str, problem: impl Into<String>) -> Self {
        DemError::Format {
            file: file.to_string(),
            problem: problem.into(),
        }
    }
}

/// Check a raster's size against the limits before any cell is read.
pub fn check_size(file: &str, cols: u64, rows: u64, max_cells: u64) -> Result<(), DemError> {
    if cols < 2 || rows < 2 {
        return Err(DemError::TooSmall {
            file: file.to_string(),
            cols,
            rows,
        });
    }
    let cells = cols.saturating_mul(rows);
    if cells > max_cells || cols > MAX_SIDE || rows > MAX_SIDE {
        return Err(DemError::TooLarge {
            file: file.to_string(),
            cols,
            rows,
            needed_mb: cells.saturating_mul(BYTES_PER_CELL).div_ceil(1_000_000),
            limit_mb: max_cells.saturating_mul(BYTES_PER_CELL) / 1_000_000,
            limit_cells: max_cells,
        });
    }
    Ok(())
}

/// An elevation file opened for reading: the readers' shared preamble.
#[derive(Debug)]
pub(crate) struct Opened {
    /// The file's name, for messages.
    pub name: String,
    /// The file, at its start.
    pub file: std::fs::File,
    /// Its length, bytes.
    pub len: u64,
}

/// Open `path` for a reader: a regular file (not a folder, device or
/// pipe), with its length; errors name it.
pub(crate) fn open(path: &std::path::Path) -> Result<Opened, DemError> {
    let name = path.display().to_string();
    let io = |source| DemError::Io {
        file: name.clone(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(DemError::format(
            &name,
            "not a regular file (a folder, device or pipe)",
        ));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    Ok(Opened {
        name,
        file,
        len: meta.len(),
    })
}

/// Check that a file of `file_bytes` can hold the `cols` x `rows` cells its
/// header announces, before the heights are allocated: the cells need at
/// least `needed_bytes` (`how` says why), a bound from below that no
/// valid file breaks. A header that claims more is a damaged or hostile
/// file, and taking the memory it asks for would be the harm.
pub fn check_file_holds(
    file: &str,
    cols: u64,
    rows: u64,
    needed_bytes: u64,
    file_bytes: u64,
    how: &str,
) -> Result<(), DemError> {
    if needed_bytes > file_bytes {
        return Err(DemError::format(
            file,
            format!("the header announces {cols} x {rows} cells, which need at least {needed_bytes} bytes ({how}), but the file has {file_bytes} bytes: it is truncated or its header is wrong"),
        ));
    }
    Ok(())
}

impl Georef {
    /// Check the georeferencing of a raster of `cols` x `rows` cells: its
    /// origin and steps finite, the steps non-zero, its far corner finite
    /// (so that distances across it are finite), a geographic one within
    /// +-90 degrees of latitude, and its cells' sides in metres
    /// [`MIN_CELL_M`] to [`MAX_CELL_M`] everywhere.
    pub fn check(&self, file: &str, cols: usize, rows: usize) -> Result<(), DemError> {
        let (x0, y0, dx, dy) = (self.x0, self.y0, self.dx, self.dy);
        let x_end = x0 + (cols as f64 - 1.0) * dx;
        let y_end = y0 + (rows as f64 - 1.0) * dy;
        if !([x0, y0, dx, dy, x_end, y_end].iter().all(|v| v.is_finite()) && dx != 0.0 && dy != 0.0)
        {
            return Err(DemError::format(
                file,
                format!("bad georeferencing: origin ({x0}, {y0}), cell ({dx}, {dy}) and the far corner ({x_end}, {y_end}) must be finite, the cell non-zero"),
            ));
        }
        if let Crs::Geographic { .. } = self.crs {
            if !(y0.abs() <= 90.0 && y_end.abs() <= 90.0) {
                return Err(DemError::format(
                    file,
                    format!("geographic raster with latitudes {y0} to {y_end} beyond +-90 degrees"),
                ));
            }
        }
        // The cell's sides in metres at the rows where they are least and
        // most (for a geographic raster, its ends and the equator).
        let mut lats = vec![y0, y_end];
        if y0 * y_end < 0.0 {
            lats.push(0.0);
        }
        for lat in lats {
            let (ex, ey) = metres_per_unit(&self.crs, lat);
            let (mx, my) = ((dx * ex).abs(), (dy * ey).abs());
            if !((MIN_CELL_M..=MAX_CELL_M).contains(&mx) && (MIN_CELL_M..=MAX_CELL_M).contains(&my))
            {
                let at = match self.crs {
                    Crs::Geographic { .. } => format!(" at latitude {lat}"),
                    _ => String::new(),
                };
                return Err(DemError::format(
                    file,
                    format!("cells of {mx:e} x {my:e} m{at}: a DEM's cells are {MIN_CELL_M} m to {MAX_CELL_M} m (a geographic raster cannot reach a pole)"),
                ));
            }
        }
        Ok(())
    }
}

/// An elevation model.
#[derive(Clone, Debug)]
pub struct Dem {
    /// The file it came from (for messages).
    pub source: String,
    cols: usize,
    rows: usize,
    base_m: f64,
    rel_m: Vec<f32>,
    /// The georeferencing.
    pub georef: Georef,
    /// The nodata value as the file gives it.
    pub nodata: Option<f64>,
}

/// Builds a [`Dem`] row by row or cell by cell, as a reader decodes it.
#[derive(Debug)]
pub struct DemBuilder {
    cols: usize,
    rows: usize,
    base_m: Option<f64>,
    rel_m: Vec<f32>,
    z_unit_m: f64,
}

impl DemBuilder {
    /// A builder for `cols` x `rows` cells (checked with [`check_size`]
    /// first), all nodata; heights scaled by `z_unit_m` metres per unit.
    pub fn new(cols: usize, rows: usize, z_unit_m: f64) -> Self {
        Self {
            cols,
            rows,
            base_m: None,
            rel_m: vec![f32::NAN; cols * rows],
            z_unit_m,
        }
    }

    /// Columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The builder with heights stored relative to `base_m` (otherwise the
    /// first height set): blocks of one raster given the same base store
    /// the same numbers.
    pub fn with_base(mut self, base_m: f64) -> Self {
        self.base_m = Some(base_m);
        self
    }

    /// Set cell (col, row) to `value` in the file's unit; `None` or a value
    /// that is not finite is nodata.
    #[inline]
    pub fn set(&mut self, col: usize, row: usize, value: Option<f64>) {
        let Some(v) = value.filter(|v| v.is_finite()) else {
            return;
        };
        let h = v * self.z_unit_m;
        let base = *self.base_m.get_or_insert(h);
        self.rel_m[row * self.cols + col] = (h - base) as f32;
    }

    /// The model, with its source, georeferencing and nodata value.
    pub fn finish(
        self,
        source: &str,
        georef: Georef,
        nodata: Option<f64>,
    ) -> Result<Dem, DemError> {
        georef.check(source, self.cols, self.rows)?;
        if self.base_m.is_none() {
            return Err(DemError::format(
                source,
                "every cell is nodata: there is no ground to place a vehicle on",
            ));
        }
        Ok(Dem {
            source: source.to_string(),
            cols: self.cols,
            rows: self.rows,
            base_m: self.base_m.unwrap_or(0.0),
            rel_m: self.rel_m,
            georef,
            nodata,
        })
    }
}

/// Metres per CRS unit along x and y at a latitude (geographic) or
/// everywhere (projected).
fn metres_per_unit(crs: &Crs, lat_deg: f64) -> (f64, f64) {
    match crs {
        Crs::Projected { unit_m, .. } => (*unit_m, *unit_m),
        Crs::UnknownMetres => (1.0, 1.0),
        Crs::Geographic { .. } => metres_per_degree(lat_deg),
    }
}

/// The heights around one cell of the raster for its bicubic surface
/// (`Dem::cubic_near`): nodes -1..=2 of the cell in each direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicCell {
    /// Heights `h[row][col]` of the 4 x 4 nodes about the cell, relative to
    /// the height given to [`Dem::cubic_near`], m (beyond the raster's
    /// edge extended linearly from the two nodes inside it).
    pub rel_m: [[f64; 4]; 4],
    /// The point's fractions within the cell along columns and rows, 0 to 1.
    pub fx: f64,
    /// See `fx`.
    pub fy: f64,
}

/// Offsets from a site, in cells, beyond which a lookup is off any raster
/// (the largest is [`MAX_CELLS`] cells).
const MAX_OFFSET_CELLS: f64 = 1e12;

/// `x.floor()` for |x| < 2^52, by a cast: the core looks the terrain up
/// some hundreds of thousands of times a second, and without SSE4.1 the
/// library's floor is a call of some twenty instructions.
#[inline]
fn floor_small(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

impl Dem {
    /// A model from heights in metres (row-major, row 0 first; NaN nodata).
    pub fn from_heights(
        source: &str,
        cols: usize,
        rows: usize,
        heights_m: &[f64],
        georef: Georef,
    ) -> Result<Dem, DemError> {
        check_size(source, cols as u64, rows as u64, MAX_CELLS)?;
        if heights_m.len() != cols * rows {
            return Err(DemError::format(
                source,
                format!("{} heights for {cols} x {rows} cells", heights_m.len()),
            ));
        }
        let mut b = DemBuilder::new(cols, rows, 1.0);
        for (k, h) in heights_m.iter().enumerate() {
            b.set(k % cols, k / cols, Some(*h));
        }
        b.finish(source, georef, None)
    }

    /// Columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Height of cell (col, row) in metres, `None` for nodata or outside.
    #[inline]
    pub fn height_m(&self, col: usize, row: usize) -> Option<f64> {
        if col >= self.cols || row >= self.rows {
            return None;
        }
        let r = self.rel_m[row * self.cols + col];
        r.is_finite().then_some(self.base_m + r as f64)
    }

    /// The bicubic surface's heights around the point at `dc`, `dr`
    /// cells from cell (`col0`, `row0`) (a site's cell, so that the
    /// numbers do not depend on where the raster begins), relative to the
    /// stored height `rel_site` (a site's: heights relative to the site, so
    /// that the same terrain at any altitude gives the same numbers).
    /// `None` off the raster or where a node of the 4 x 4 block is nodata.
    pub fn cubic_near(
        &self,
        col0: i64,
        row0: i64,
        dc: f64,
        dr: f64,
        rel_site: f64,
    ) -> Option<CubicCell> {
        if !(dc.abs() < MAX_OFFSET_CELLS && dr.abs() < MAX_OFFSET_CELLS)
            || self.cols < 2
            || self.rows < 2
        {
            return None;
        }
        let (fc, fr) = (floor_small(dc), floor_small(dr));
        let (mut i, mut j) = (col0 + fc as i64, row0 + fr as i64);
        let (mut fx, mut fy) = (dc - fc, dr - fr);
        let (last_c, last_r) = (self.cols as i64 - 1, self.rows as i64 - 1);
        // The last centre belongs to the cell before it.
        if i == last_c && fx == 0.0 {
            i -= 1;
            fx = 1.0;
        }
        if j == last_r && fy == 0.0 {
            j -= 1;
            fy = 1.0;
        }
        if !(i >= 0 && j >= 0 && i < last_c && j < last_r) {
            return None;
        }
        let at = |c: i64, r: i64| self.rel_m[(r as usize) * self.cols + c as usize] as f64;
        // A node beyond the edge is extended linearly from the two inside.
        let node = |c: i64, r: i64| {
            let (cc, rr) = (c.clamp(0, last_c), r.clamp(0, last_r));
            let mut h = at(cc, rr);
            if c != cc {
                let inner = if c < 0 { 1 } else { last_c - 1 };
                h += h - at(inner, rr);
            }
            if r != rr {
                let inner = if r < 0 { 1 } else { last_r - 1 };
                h += at(cc, rr) - at(cc, inner);
            }
            h
        };
        let mut rel_m = [[0.0; 4]; 4];
        if i >= 1 && j >= 1 && i + 2 <= last_c && j + 2 <= last_r {
            // The block inside the raster: its rows straight from memory.
            let (i0, j0) = (i as usize - 1, j as usize - 1);
            for (b, row) in rel_m.iter_mut().enumerate() {
                let start = (j0 + b) * self.cols + i0;
                for (v, &h) in row.iter_mut().zip(&self.rel_m[start..start + 4]) {
                    *v = h as f64 - rel_site;
                }
            }
            if !rel_m.iter().flatten().all(|h| h.is_finite()) {
                return None;
            }
            return Some(CubicCell { rel_m, fx, fy });
        }
        for (b, row) in rel_m.iter_mut().enumerate() {
            for (a, v) in row.iter_mut().enumerate() {
                let h = node(i + a as i64 - 1, j + b as i64 - 1);
                if !h.is_finite() {
                    return None;
                }
                *v = h - rel_site;
            }
        }
        Some(CubicCell { rel_m, fx, fy })
    }

    /// The stored height of cell (col, row) relative to the raster's base,
    /// m; `None` for nodata or off the raster.
    pub fn rel_height_m(&self, col: i64, row: i64) -> Option<f64> {
        if !(col >= 0 && row >= 0 && (col as usize) < self.cols && (row as usize) < self.rows) {
            return None;
        }
        let h = self.rel_m[row as usize * self.cols + col as usize] as f64;
        h.is_finite().then_some(h)
    }

    /// CRS coordinates of fractional cell (col, row) (cell centres at whole numbers).
    pub fn grid_to_crs(&self, col: f64, row: f64) -> (f64, f64) {
        let g = &self.georef;
        (g.x0 + col * g.dx, g.y0 + row * g.dy)
    }

    /// Fractional cell of CRS coordinates (x, y).
    pub fn crs_to_grid(&self, x: f64, y: f64) -> (f64, f64) {
        let g = &self.georef;
        ((x - g.x0) / g.dx, (y - g.y0) / g.dy)
    }

    /// Metres per column (east) and per row (north; negative where rows
    /// run south) at fractional row `row`: for a geographic raster at that
    /// row's latitude on the WGS84 ellipsoid.
    pub fn metres_per_cell(&self, row: f64) -> (f64, f64) {
        let (_, lat) = self.grid_to_crs(0.0, row);
        let (ex, ey) = metres_per_unit(&self.georef.crs, lat);
        (self.georef.dx * ex, self.georef.dy * ey)
    }

    /// True when coordinates are in degrees (cell sizes converted to metres).
    pub fn is_geographic(&self) -> bool {
        matches!(self.georef.crs, Crs::Geographic { .. })
    }

    /// How cell sizes were turned into metres, for the output.
    pub fn scale_note(&self) -> String {
        match &self.georef.crs {
            Crs::Projected { epsg, unit_m } => format!(
                "projected CRS {}: coordinates in {}, cell {} x {} m",
                epsg.map_or("(no EPSG code)".to_string(), |e| format!("EPSG:{e}")),
                if (*unit_m - 1.0).abs() < 1e-12 {
                    "metres".to_string()
                } else {
                    format!("units of {unit_m} m")
                },
                shown(self.georef.dx.abs() * unit_m),
                shown(self.georef.dy.abs() * unit_m),
            ),
            Crs::UnknownMetres => format!(
                "no CRS given: coordinates taken as metres, cell {} x {} m",
                shown(self.georef.dx.abs()),
                shown(self.georef.dy.abs())
            ),
            Crs::Geographic { epsg } => {
                let (mid_x, mid_y) = self.metres_per_cell((self.rows / 2) as f64);
                format!(
                    "geographic CRS {}: coordinates in degrees; cell sizes converted to metres at each row's latitude on the WGS84 ellipsoid ({} x {} m at the middle row)",
                    epsg.map_or("(no EPSG code)".to_string(), |e| format!("EPSG:{e}")),
                    shown(mid_x.abs()),
                    shown(mid_y.abs()),
                )
            }
        }
    }

    /// Lowest and highest height, m (over cells with data).
    pub fn height_range_m(&self) -> (f64, f64) {
        let (lo, hi) = self
            .rel_m
            .iter()
            .filter(|h| h.is_finite())
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &h| {
                (a.min(h), b.max(h))
            });
        (self.base_m + lo as f64, self.base_m + hi as f64)
    }

    /// Number of nodata cells.
    pub fn nodata_cells(&self) -> usize {
        self.rel_m.iter().filter(|h| !h.is_finite()).count()
    }
}

/// A number with at most four decimals, trailing zeros dropped.
fn shown(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    // Exactly floor (its value: -0.0 gives 0.0), so compared exactly.
    #[allow(clippy::float_cmp)]
    #[test]
    fn floor_small_is_floor_within_the_offsets_looked_up() {
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.5,
            1e-300,
            -1e-300,
            f64::EPSILON,
            -f64::EPSILON,
            1.0 - f64::EPSILON / 2.0,
            -(1.0 - f64::EPSILON / 2.0),
            MAX_OFFSET_CELLS - 0.5,
            -(MAX_OFFSET_CELLS - 0.5),
        ];
        for k in -2000..2000 {
            let x = k as f64 * 0.37;
            xs.extend([x, x.next_up(), x.next_down()]);
        }
        for x in xs {
            assert_eq!(floor_small(x), x.floor(), "{x:e}");
        }
    }

    fn georef(crs: Crs) -> Georef {
        Georef {
            x0: 500.0,
            y0: 1000.0,
            dx: 2.0,
            dy: -2.0,
            crs,
            geokeys: None,
        }
    }

    #[test]
    fn nodata_is_never_a_height_and_blocks_the_surface() {
        let h = [1.0, 2.0, f64::NAN, 3.0, 4.0, 5.0];
        let d = Dem::from_heights("t", 3, 2, &h, georef(Crs::UnknownMetres)).unwrap();
        assert_eq!(d.height_m(2, 0), None);
        assert_eq!(d.height_m(1, 1), Some(4.0));
        // A point whose 4 x 4 block of nodes holds the nodata cell has no
        // surface; the stored heights relative to the base keep the others.
        assert!(d.cubic_near(1, 0, 0.5, 0.5, 0.0).is_none());
        assert_eq!(d.rel_height_m(2, 0), None);
        let base = d.rel_height_m(0, 0).unwrap();
        assert!((d.rel_height_m(1, 1).unwrap() - base - 3.0).abs() < 1e-6);
        assert_eq!(d.nodata_cells(), 1);
    }

    #[test]
    fn size_limits_name_the_memory_needed() {
        let e = check_size("big.tif", 20_000, 30_000, MAX_CELLS)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("big.tif") && e.contains("2400 MB") && e.contains("20000 x 30000"),
            "{e}"
        );
        assert!(check_size("s.tif", 1, 5, MAX_CELLS).is_err());
        // The 20000 x 20000 raster of the issue fits (1.6 GB of heights).
        assert!(check_size("farm.tif", 20_000, 20_000, MAX_CELLS).is_ok());
    }

    #[test]
    fn geographic_cells_are_metres_at_their_row() {
        let g = Georef {
            x0: 10.0,
            y0: 46.0,
            dx: 0.001,
            dy: -0.001,
            crs: Crs::Geographic { epsg: Some(4326) },
            geokeys: None,
        };
        let d = Dem::from_heights("g", 2, 2, &[0.0; 4], g).unwrap();
        let (ex, ny) = d.metres_per_cell(0.0);
        let (lon, lat) = metres_per_degree(46.0);
        assert!((ex - 0.001 * lon).abs() < 1e-9 && (ny + 0.001 * lat).abs() < 1e-9);
        assert!(d.scale_note().contains("WGS84"));
    }
}
