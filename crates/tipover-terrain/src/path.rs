//! Paths across a DEM: CSV (x,y in the DEM's CRS or lon,lat, optional
//! speed and time) and GPX tracks; the path's heading, curvature and speed
//! profile; the vehicle placed at each point with the acceleration they
//! give; danger points merged into intervals with their worst point.
//!
//! The rear axle centre follows the path, heading along it. Curvature is
//! taken in plan over points at least [`CURVATURE_BASE_M`] apart on either
//! side (GPS noise between closer points is not a turn); the centripetal
//! acceleration v^2 kappa points to the inside of the turn and the
//! acceleration along the path is v dv/ds, both horizontal; gravity minus
//! their sum is the effective gravity.

use std::path::Path;

use glam::{DVec2, DVec3};

use crate::dem::{Crs, Dem};
use crate::placement::{place, PlaceError, Placement, Standing, TerrainVehicle};

/// Largest path file, bytes (64 MiB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;
/// Most points in a path.
pub const MAX_POINTS: usize = 1_000_000;
/// Largest speed, m/s.
pub const MAX_SPEED_M_S: f64 = 30.0;
/// Curvature and the speed's derivative are taken over points at least
/// this far apart on either side, m.
pub const CURVATURE_BASE_M: f64 = 2.0;
/// Consecutive points closer than this are one point, m.
pub const SAME_POINT_M: f64 = 1e-3;

/// What a path's coordinates are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coords {
    /// x, y in the DEM's own CRS.
    Crs,
    /// Longitude, latitude in degrees (WGS84).
    LonLat,
}

/// One point as read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    /// x or longitude.
    pub a: f64,
    /// y or latitude.
    pub b: f64,
    /// Speed, m/s, if given.
    pub speed_m_s: Option<f64>,
    /// Time, s, if given.
    pub time_s: Option<f64>,
    /// Line (CSV) or point number (GPX), for messages.
    pub line: usize,
}

/// A path as read.
#[derive(Clone, Debug, PartialEq)]
pub struct PathInput {
    /// The file, for messages.
    pub source: String,
    /// What the coordinates are.
    pub coords: Coords,
    /// The points in order.
    pub points: Vec<PathPoint>,
}

/// A path that cannot be used.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {problem}")]
pub struct PathError {
    /// The file.
    pub file: String,
    /// What is wrong and what would be right.
    pub problem: String,
}

fn perr(file: &str, problem: impl Into<String>) -> PathError {
    PathError {
        file: file.to_string(),
        problem: problem.into(),
    }
}

/// Read a path file: GPX when it ends in `.gpx`, CSV otherwise.
pub fn read(path: &Path) -> Result<PathInput, PathError> {
    let name = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| perr(&name, format!("cannot read it: {e}")))?;
    if !meta.is_file() {
        return Err(perr(&name, "not a regular file (a folder, device or pipe)"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(perr(
            &name,
            format!(
                "{} bytes, more than the limit of {MAX_FILE_BYTES} (64 MiB)",
                meta.len()
            ),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| perr(&name, format!("cannot read it: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|_| perr(&name, "not UTF-8 text"))?;
    let gpx = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gpx"));
    if gpx {
        read_gpx(&name, &text)
    } else {
        read_csv(&name, &text)
    }
}

/// A CSV path: a header naming `x,y` or `lon,lat` (also `longitude`,
/// `latitude`) and optionally `speed_m_s` (or `speed`, m/s) and `time_s`
/// (or `time`, s); other columns are ignored. A UTF-8 byte-order mark
/// before the header is skipped.
pub fn read_csv(name: &str, text: &str) -> Result<PathInput, PathError> {
    // A UTF-8 byte-order mark (Excel writes one) is not part of the header.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(perr(
            name,
            "empty: a header line (x,y or lon,lat) and points are needed",
        ));
    };
    let cols: Vec<String> = header
        .split(',')
        .map(|c| c.trim().to_ascii_lowercase())
        .collect();
    let find = |names: &[&str]| cols.iter().position(|c| names.contains(&c.as_str()));
    let (coords, ia, ib) = match (
        find(&["x"]),
        find(&["y"]),
        find(&["lon", "longitude"]),
        find(&["lat", "latitude"]),
    ) {
        (Some(x), Some(y), _, _) => (Coords::Crs, x, y),
        (_, _, Some(lon), Some(lat)) => (Coords::LonLat, lon, lat),
        _ => {
            return Err(perr(
                name,
                format!("line 1: the header {header:?} names neither x,y nor lon,lat columns"),
            ))
        }
    };
    let is = find(&["speed_m_s", "speed"]);
    let it = find(&["time_s", "time"]);
    let mut points = Vec::new();
    for (k, line) in lines {
        let n = k + 1;
        if points.len() >= MAX_POINTS {
            return Err(perr(name, format!("more than {MAX_POINTS} points")));
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |i: usize, what: &str| -> Result<f64, PathError> {
            let s = f.get(i).copied().unwrap_or("");
            let v: f64 = s
                .parse()
                .map_err(|_| perr(name, format!("line {n}: {what} {s:?} is not a number")))?;
            if !v.is_finite() {
                return Err(perr(name, format!("line {n}: {what} {s:?} is not finite")));
            }
            Ok(v)
        };
        let opt = |i: Option<usize>, what: &str| -> Result<Option<f64>, PathError> {
            match i {
                Some(i) if f.get(i).is_some_and(|s| !s.is_empty()) => num(i, what).map(Some),
                _ => Ok(None),
            }
        };
        points.push(PathPoint {
            a: num(ia, &cols[ia])?,
            b: num(ib, &cols[ib])?,
            speed_m_s: opt(is, "speed")?,
            time_s: opt(it, "time")?,
            line: n,
        });
    }
    check_points(name, coords, &points)?;
    Ok(PathInput {
        source: name.to_string(),
        coords,
        points,
    })
}

fn check_points(name: &str, coords: Coords, points: &[PathPoint]) -> Result<(), PathError> {
    if points.len() < 2 {
        return Err(perr(
            name,
            format!("{} point(s): a path needs at least two", points.len()),
        ));
    }
    for p in points {
        if coords == Coords::LonLat && !(p.a.abs() <= 180.0 && p.b.abs() <= 90.0) {
            return Err(perr(
                name,
                format!("line {}: lon {} lat {} out of range", p.line, p.a, p.b),
            ));
        }
        if let Some(v) = p.speed_m_s {
            if !(0.0..=MAX_SPEED_M_S).contains(&v) {
                return Err(perr(
                    name,
                    format!(
                        "line {}: speed {v} m/s must be 0 to {MAX_SPEED_M_S} m/s",
                        p.line
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A GPX file's track points (`trkpt`), or route points (`rtept`) when it
/// has no track: lon, lat, time (ISO 8601) and GPX 1.0's `speed` (m/s).
pub fn read_gpx(name: &str, text: &str) -> Result<PathInput, PathError> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: 20_000_000,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, opts)
        .map_err(|e| perr(name, format!("not well-formed GPX (XML): {e}")))?;
    if doc.root_element().tag_name().name() != "gpx" {
        return Err(perr(name, "not a GPX file (the root element is not <gpx>)"));
    }
    let mut pts: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "trkpt")
        .collect();
    if pts.is_empty() {
        pts = doc
            .descendants()
            .filter(|n| n.tag_name().name() == "rtept")
            .collect();
    }
    if pts.len() > MAX_POINTS {
        return Err(perr(name, format!("more than {MAX_POINTS} points")));
    }
    let mut points = Vec::with_capacity(pts.len());
    // Line numbers counted on from the previous point (the points come in
    // the order of the text): roxmltree's text_pos_at counts from the
    // start each time, which made reading quadratic in the points.
    let (mut line, mut at) = (1, 0);
    for (k, n) in pts.iter().enumerate() {
        let start = n.range().start.max(at);
        line += text.as_bytes()[at..start]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        at = start;
        let attr = |a: &str| -> Result<f64, PathError> {
            let s = n
                .attribute(a)
                .ok_or_else(|| perr(name, format!("line {line}: point {} has no {a}", k + 1)))?;
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| perr(name, format!("line {line}: {a} {s:?} is not a number")))
        };
        let child = |tag: &str| {
            n.children()
                .find(|c| c.tag_name().name() == tag)
                .and_then(|c| c.text())
                .map(str::trim)
        };
        let time_s = match child("time") {
            Some(t) => Some(crate::iso8601::unix_seconds(t).ok_or_else(|| {
                perr(
                    name,
                    format!("line {line}: time {t:?} is not ISO 8601 (2024-05-01T10:00:00Z)"),
                )
            })?),
            None => None,
        };
        let speed_m_s =
            match child("speed") {
                Some(s) => Some(s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(
                    || perr(name, format!("line {line}: speed {s:?} is not a number")),
                )?),
                None => None,
            };
        points.push(PathPoint {
            a: attr("lon")?,
            b: attr("lat")?,
            speed_m_s,
            time_s,
            line,
        });
    }
    check_points(name, Coords::LonLat, &points)?;
    Ok(PathInput {
        source: name.to_string(),
        coords: Coords::LonLat,
        points,
    })
}

/// The DEM's fractional cell of a path point.
fn to_grid(dem: &Dem, coords: Coords, p: &PathPoint, file: &str) -> Result<(f64, f64), PathError> {
    match (coords, &dem.georef.crs) {
        (Coords::Crs, Crs::Geographic { .. }) => Err(perr(
            file,
            "x,y given but the DEM is in geographic coordinates: give lon,lat",
        )),
        (Coords::Crs, _) => Ok(dem.crs_to_grid(p.a, p.b)),
        (Coords::LonLat, Crs::Geographic { .. }) => Ok(dem.crs_to_grid(p.a, p.b)),
        (Coords::LonLat, Crs::Projected { epsg: Some(e), unit_m }) if (32601..=32660).contains(e) || (32701..=32760).contains(e) => {
            let (x, y) = crate::geodesy::utm(p.a, p.b, e % 100, *e < 32700);
            Ok(dem.crs_to_grid(x / unit_m, y / unit_m))
        }
        (Coords::LonLat, crs) => Err(perr(
            file,
            format!("lon,lat given but the DEM's CRS ({crs:?}) is neither geographic nor WGS84 UTM (EPSG:326zz/327zz): give x,y in the DEM's CRS, or reproject the path (ogr2ogr)"),
        )),
    }
}

/// How danger is judged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathOptions {
    /// Speed where the file gives none (nor times), m/s.
    pub speed_m_s: f64,
    /// A point is dangerous where SI_roll or SI_pitch is below this, percent.
    pub danger_si: f64,
    /// ... or a tilt margin below this, rad.
    pub danger_margin_rad: f64,
}

/// One point of the path, evaluated.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// The point as read.
    pub point: PathPoint,
    /// Distance along the path, m.
    pub distance_m: f64,
    /// Heading, anticlockwise from east (grid x), rad.
    pub yaw_rad: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Curvature in plan, 1/m, positive turning left.
    pub curvature_1_m: f64,
    /// Acceleration along the path, m/s^2.
    pub accel_along_m_s2: f64,
    /// Centripetal acceleration, m/s^2, positive to the left.
    pub accel_lateral_m_s2: f64,
    /// The vehicle there, or why it does not stand.
    pub result: Result<Standing, PlaceError>,
    /// Below a danger threshold, or no equilibrium.
    pub danger: bool,
}

impl Sample {
    /// How bad the point is, for ranking: the smaller SI, minus infinity
    /// where there is no equilibrium.
    pub fn severity(&self) -> f64 {
        match &self.result {
            Ok(s) => s.si_min(),
            Err(PlaceError::NoGround)
            | Err(PlaceError::HeldByFriction)
            | Err(PlaceError::NoMode(_)) => f64::INFINITY,
            Err(_) => f64::NEG_INFINITY,
        }
    }
}

/// A stretch of consecutive dangerous points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// First and last sample.
    pub first: usize,
    /// Last sample.
    pub last: usize,
    /// The worst sample (lowest SI, or no equilibrium).
    pub worst: usize,
    /// Distance where it starts, m.
    pub start_m: f64,
    /// Distance where it ends, m.
    pub end_m: f64,
}

/// The path evaluated.
#[derive(Clone, Debug)]
pub struct PathResult {
    /// Every point kept (repeated points dropped).
    pub samples: Vec<Sample>,
    /// The danger intervals.
    pub intervals: Vec<Interval>,
}

/// A path point may lie off the DEM (it has no ground there), but not
/// farther than this from its edge, m: a point farther off is a mistake
/// (another CRS, a typing slip) and would make every distance after it
/// meaningless.
pub const MAX_OFF_DEM_M: f64 = 10_000.0;

/// The path's points placed on the DEM: their fractional cells, their
/// positions in a local metric frame along the path, the points kept
/// (one of each run of points closer than [`SAME_POINT_M`]).
struct Track {
    grid: Vec<(f64, f64)>,
    xy: Vec<DVec2>,
    kept: Vec<PathPoint>,
}

/// How far (col, row) lies outside the DEM's cell centres, m (0 on it).
fn off_dem_m(dem: &Dem, col: f64, row: f64) -> f64 {
    let (last_c, last_r) = ((dem.cols() - 1) as f64, (dem.rows() - 1) as f64);
    let beyond = |v: f64, last: f64| (-v).max(v - last).max(0.0);
    let (mx, my) = dem.metres_per_cell(row.clamp(0.0, last_r));
    (beyond(col, last_c) * mx).hypot(beyond(row, last_r) * my)
}

/// A number for a message: as written when of ordinary size, in exponent
/// form when very large or small (1e308, not 309 digits).
fn short(x: f64) -> String {
    if x == 0.0 || (1e-4..1e9).contains(&x.abs()) || !x.is_finite() {
        format!("{}", (x * 1e3).round() / 1e3)
    } else {
        format!("{x:.3e}")
    }
}

fn track(dem: &Dem, input: &PathInput) -> Result<Track, PathError> {
    let file = &input.source;
    let mut t = Track {
        grid: Vec::with_capacity(input.points.len()),
        xy: Vec::with_capacity(input.points.len()),
        kept: Vec::with_capacity(input.points.len()),
    };
    for p in &input.points {
        let g = to_grid(dem, input.coords, p, file)?;
        let off_m = off_dem_m(dem, g.0, g.1);
        // Not finite is farther than any limit (and NaN fails the test).
        if !(off_m <= MAX_OFF_DEM_M) {
            return Err(perr(
                file,
                format!(
                    "line {}: the point ({}, {}) is {} km outside the DEM, more than the {} km a path may run off it (is it in the DEM's CRS?)",
                    p.line,
                    short(p.a),
                    short(p.b),
                    short(off_m / 1e3),
                    MAX_OFF_DEM_M / 1e3
                ),
            ));
        }
        let q = match (t.grid.last(), t.xy.last()) {
            (Some(&(c0, r0)), Some(&q0)) => {
                let (mx, my) = dem.metres_per_cell(0.5 * (r0 + g.1));
                q0 + DVec2::new((g.0 - c0) * mx, (g.1 - r0) * my)
            }
            _ => DVec2::ZERO,
        };
        if t.xy
            .last()
            .is_some_and(|q0| (q - *q0).length() < SAME_POINT_M)
        {
            continue;
        }
        t.grid.push(g);
        t.xy.push(q);
        t.kept.push(*p);
    }
    Ok(t)
}

/// For each point i, the points (j, k) at least [`CURVATURE_BASE_M`]
/// along the path before and after it (or the ends): `s` increases, so
/// both move forward with i (linear in the points).
fn bases(s: &[f64]) -> Vec<(usize, usize)> {
    let n = s.len();
    let (mut j, mut k) = (0, 0);
    (0..n)
        .map(|i| {
            // The last point at least the base before i, or the first.
            while j < i && s[i] - s[j + 1] >= CURVATURE_BASE_M {
                j += 1;
            }
            let jj = if s[i] - s[j] >= CURVATURE_BASE_M {
                j
            } else {
                0
            };
            // The first point at least the base after i, or the last.
            k = k.max(i);
            while k + 1 < n && s[k] - s[i] < CURVATURE_BASE_M {
                k += 1;
            }
            (jj, k)
        })
        .collect()
}

/// The heading (a vector along it) and the curvature in plan (1/m, positive
/// turning left) at `b`, between `a` and `c` taken a base before and after
/// it. The curvature is the circle's through the three points (exact on a
/// circle), at most 2 / |ab| and 2 / |bc|, the circle's radius being at
/// least half of each chord; the heading is along ac.
///
/// Where a and c coincide, the path turns back on itself (a U-turn on the
/// spot, a shuttle): no circle passes through a, b and c, and the
/// heading along ac is none. The curvature is then the limit of the
/// circle's as c comes round to a, 2 / |ab| (the tightest turn the base
/// resolves), to the left unless the points turn right; and the heading
/// is the way the path came in, along ab.
fn turn(a: DVec2, b: DVec2, c: DVec2) -> (DVec2, f64) {
    let (ab, bc, ac) = (b - a, c - b, c - a);
    let (lab, lbc, lac) = (ab.length(), bc.length(), ac.length());
    if lab == 0.0 || lbc == 0.0 {
        // An end of the path: straight along what there is.
        return (if lac > 0.0 { ac } else { DVec2::X }, 0.0);
    }
    if lac < SAME_POINT_M {
        let cross = ab.perp_dot(bc);
        let side = if cross < 0.0 { -1.0 } else { 1.0 };
        return (ab, side * 2.0 / lab);
    }
    (ac, 2.0 * ab.perp_dot(ac) / (lab * lbc * lac))
}

/// Evaluate `input` across `dem` for `tv`.
pub fn analyse(
    dem: &Dem,
    tv: &TerrainVehicle,
    input: &PathInput,
    opt: &PathOptions,
) -> Result<PathResult, PathError> {
    let file = &input.source;
    if !(opt.speed_m_s.is_finite() && (0.0..=MAX_SPEED_M_S).contains(&opt.speed_m_s)) {
        return Err(perr(
            file,
            format!("speed {} m/s must be 0 to {MAX_SPEED_M_S}", opt.speed_m_s),
        ));
    }
    let Track { grid, xy, kept } = track(dem, input)?;
    let n = xy.len();
    if n < 2 {
        return Err(perr(file, "fewer than two distinct points"));
    }
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + (xy[i] - xy[i - 1]).length();
    }
    // Every point is near the DEM, whose extent is finite; a DEM as wide
    // as the numbers go could still make the sum overflow.
    if !s[n - 1].is_finite() {
        return Err(perr(
            file,
            "the path's length is not a finite number of metres (is the DEM's cell size right?)",
        ));
    }
    // Times must increase where given.
    for w in kept.windows(2) {
        if let (Some(t0), Some(t1)) = (w[0].time_s, w[1].time_s) {
            if !(t1 > t0) {
                return Err(perr(
                    file,
                    format!(
                        "line {}: time {t1} s does not increase after {t0} s",
                        w[1].line
                    ),
                ));
            }
        }
    }
    let bases = bases(&s);
    let speed: Vec<f64> = (0..n)
        .map(|i| {
            if let Some(v) = kept[i].speed_m_s {
                return v;
            }
            // From the neighbours' times (a central difference: exact for
            // steady acceleration between equally timed points).
            let (j, k) = (i.saturating_sub(1), (i + 1).min(n - 1));
            match (kept[j].time_s, kept[k].time_s) {
                (Some(tj), Some(tk)) if k > j => ((s[k] - s[j]) / (tk - tj)).min(MAX_SPEED_M_S),
                _ => opt.speed_m_s,
            }
        })
        .collect();
    let mut samples = Vec::with_capacity(n);
    for i in 0..n {
        let (j, k) = bases[i];
        let (d, curvature) = turn(xy[j], xy[i], xy[k]);
        let yaw = d.y.atan2(d.x);
        let t = d.normalize();
        let v = speed[i];
        let along = if k > j {
            (speed[k] * speed[k] - speed[j] * speed[j]) / (2.0 * (s[k] - s[j]))
        } else {
            0.0
        };
        let lateral = v * v * curvature;
        let left = t.perp();
        let a = t * along + left * lateral;
        let p = Placement {
            col: grid[i].0,
            row: grid[i].1,
            yaw_rad: yaw,
            accel_m_s2: DVec3::new(a.x, a.y, 0.0),
        };
        let result = place(dem, tv, &p, true);
        let danger = match &result {
            Ok(st) => st.si_min() < opt.danger_si || st.margin_rad() < opt.danger_margin_rad,
            Err(PlaceError::NoEquilibrium { .. })
            | Err(PlaceError::Gravity)
            | Err(PlaceError::NoMode(_)) => true,
            Err(PlaceError::NoGround) | Err(PlaceError::HeldByFriction) => false,
        };
        samples.push(Sample {
            point: kept[i],
            distance_m: s[i],
            yaw_rad: yaw,
            speed_m_s: v,
            curvature_1_m: curvature,
            accel_along_m_s2: along,
            accel_lateral_m_s2: lateral,
            result,
            danger,
        });
    }
    if samples
        .iter()
        .all(|s| s.result == Err(PlaceError::NoGround))
    {
        return Err(perr(
            file,
            "no point of the path has the vehicle on the DEM's data (is the path in the DEM's CRS, and on it?)",
        ));
    }
    let mut intervals: Vec<Interval> = Vec::new();
    for (i, smp) in samples.iter().enumerate() {
        if !smp.danger {
            continue;
        }
        match intervals.last_mut() {
            Some(iv) if iv.last + 1 == i => {
                iv.last = i;
                iv.end_m = smp.distance_m;
                if smp.severity() < samples[iv.worst].severity() {
                    iv.worst = i;
                }
            }
            _ => intervals.push(Interval {
                first: i,
                last: i,
                worst: i,
                start_m: smp.distance_m,
                end_m: smp.distance_m,
            }),
        }
    }
    Ok(PathResult { samples, intervals })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bases found by walking out from each point (the way they were
    /// found before they moved forward with the point).
    fn bases_by_walking(s: &[f64]) -> Vec<(usize, usize)> {
        let n = s.len();
        (0..n)
            .map(|i| {
                let mut j = i;
                while j > 0 && s[i] - s[j] < CURVATURE_BASE_M {
                    j -= 1;
                }
                let mut k = i;
                while k + 1 < n && s[k] - s[i] < CURVATURE_BASE_M {
                    k += 1;
                }
                (j, k)
            })
            .collect()
    }

    #[test]
    fn bases_moving_forward_are_the_bases_walked_out() {
        // Steps from a millimetre to metres (a seeded LCG), and steps of
        // exactly the base and its halves.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut steps = Vec::new();
        for _ in 0..3000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            steps.push(1e-3 * 10f64.powf(3.5 * (state >> 11) as f64 / (1u64 << 53) as f64));
        }
        steps.extend([2.0, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5, 2.0, 2.0]);
        let mut s = vec![0.0];
        for d in steps {
            s.push(s.last().unwrap() + d);
        }
        assert_eq!(bases(&s), bases_by_walking(&s));
        assert_eq!(bases(&s[..2]), bases_by_walking(&s[..2]));
    }

    // Exact: the cases are built to give these numbers.
    #[allow(clippy::float_cmp)]
    #[test]
    fn a_turn_back_on_the_spot_is_the_tightest_turn_of_the_base() {
        let (a, b) = (DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0));
        // c back on a: 2 / |ab|, heading the way the path came.
        let (d, k) = turn(a, b, a);
        assert_eq!((d.normalize(), k), (DVec2::X, 1.0));
        // c coming round to a on the left: the circle's curvature tends to it.
        let near = |eps: f64| turn(a, b, DVec2::new(eps * eps, eps)).1;
        assert!((near(1e-2) - 1.0).abs() < 1e-3, "{}", near(1e-2));
        // On the right, the sign follows.
        assert_eq!(turn(a, b, DVec2::new(0.0, -1e-4)).1, -1.0);
        // Three points of a circle of radius 5.
        let p = |deg: f64| 5.0 * DVec2::new(deg.to_radians().cos(), deg.to_radians().sin());
        let (_, k) = turn(p(0.0), p(30.0), p(70.0));
        assert!((k - 0.2).abs() < 1e-12, "{k}");
    }
}
