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
/// (or `time`, s); other columns are ignored.
pub fn read_csv(name: &str, text: &str) -> Result<PathInput, PathError> {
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
    for (k, n) in pts.iter().enumerate() {
        let line = doc.text_pos_at(n.range().start).row as usize;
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
            Some(t) => Some(iso8601_s(t).ok_or_else(|| {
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

/// Seconds since 1970 of an ISO 8601 date-time (`YYYY-MM-DDTHH:MM:SS`,
/// optional fraction, `Z` or `+hh:mm`).
pub fn iso8601_s(s: &str) -> Option<f64> {
    let b = s.as_bytes();
    if b.len() < 19
        || b[4] != b'-'
        || b[7] != b'-'
        || !(b[10] == b'T' || b[10] == b' ')
        || b[13] != b':'
        || b[16] != b':'
    {
        return None;
    }
    let int = |r: std::ops::Range<usize>| -> Option<i64> { s.get(r)?.parse().ok() };
    let (y, mo, d) = (int(0..4)?, int(5..7)?, int(8..10)?);
    let (h, mi, se) = (int(11..13)?, int(14..16)?, int(17..19)?);
    if !(1..=12).contains(&mo) || !(1..=31).contains(&d) || h > 23 || mi > 59 || se > 60 {
        return None;
    }
    let mut rest = &s[19..];
    let mut frac = 0.0;
    if let Some(r) = rest.strip_prefix('.') {
        let digits = r.bytes().take_while(u8::is_ascii_digit).count();
        if digits == 0 || digits > 9 {
            return None;
        }
        frac = format!("0.{}", &r[..digits]).parse().ok()?;
        rest = &r[digits..];
    }
    let offset_s = match rest {
        "Z" | "" => 0,
        r if r.len() == 6 && (r.starts_with('+') || r.starts_with('-')) && &r[3..4] == ":" => {
            let sign = if r.starts_with('-') { -1 } else { 1 };
            sign * (r[1..3].parse::<i64>().ok()? * 3600 + r[4..6].parse::<i64>().ok()? * 60)
        }
        _ => return None,
    };
    // Days from civil (H. Hinnant's algorithm).
    let y2 = if mo <= 2 { y - 1 } else { y };
    let era = y2.div_euclid(400);
    let yoe = y2 - era * 400;
    let mp = (mo + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some((days * 86_400 + h * 3600 + mi * 60 + se - offset_s) as f64 + frac)
}

/// UTM easting and northing of (lon, lat) in degrees, WGS84, zone `zone`
/// (1-60), northern or southern hemisphere (Krueger's series to n^3:
/// better than a millimetre within the zone).
pub fn utm(lon_deg: f64, lat_deg: f64, zone: u32, north: bool) -> (f64, f64) {
    let a = crate::geodesy::WGS84_A_M;
    let f = crate::geodesy::WGS84_F;
    let n = f / (2.0 - f);
    let big_a = a / (1.0 + n) * (1.0 + n * n / 4.0 + n.powi(4) / 64.0);
    let alpha = [
        n / 2.0 - 2.0 * n * n / 3.0 + 5.0 * n.powi(3) / 16.0,
        13.0 * n * n / 48.0 - 3.0 * n.powi(3) / 5.0,
        61.0 * n.powi(3) / 240.0,
    ];
    let lat = lat_deg.to_radians();
    let lon0 = (zone as f64 * 6.0 - 183.0).to_radians();
    let dl = lon_deg.to_radians() - lon0;
    let c = 2.0 * n.sqrt() / (1.0 + n);
    let t = (lat.sin().atanh() - c * (c * lat.sin()).atanh()).sinh();
    let xi = t.atan2(dl.cos());
    let eta = (dl.sin() / (1.0 + t * t).sqrt()).atanh();
    let (mut e, mut nn) = (eta, xi);
    for (j, al) in alpha.iter().enumerate() {
        let k = 2.0 * (j + 1) as f64;
        e += al * (k * xi).cos() * (k * eta).sinh();
        nn += al * (k * xi).sin() * (k * eta).cosh();
    }
    let k0 = 0.9996;
    (
        500_000.0 + k0 * big_a * e,
        if north { 0.0 } else { 10_000_000.0 } + k0 * big_a * nn,
    )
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
            let (x, y) = utm(p.a, p.b, e % 100, *e < 32700);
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
    // Grid positions and a local metric frame along the path.
    let mut grid: Vec<(f64, f64)> = Vec::with_capacity(input.points.len());
    let mut xy: Vec<DVec2> = Vec::with_capacity(input.points.len());
    let mut kept: Vec<PathPoint> = Vec::with_capacity(input.points.len());
    for p in &input.points {
        let g = to_grid(dem, input.coords, p, file)?;
        if !(g.0.is_finite() && g.1.is_finite()) {
            return Err(perr(
                file,
                format!("line {}: the point is not on the DEM's grid", p.line),
            ));
        }
        let q = match (grid.last(), xy.last()) {
            (Some(&(c0, r0)), Some(&q0)) => {
                let (mx, my) = dem.metres_per_cell(0.5 * (r0 + g.1));
                q0 + DVec2::new((g.0 - c0) * mx, (g.1 - r0) * my)
            }
            _ => DVec2::ZERO,
        };
        if xy
            .last()
            .is_some_and(|q0| (q - *q0).length() < SAME_POINT_M)
        {
            continue;
        }
        grid.push(g);
        xy.push(q);
        kept.push(*p);
    }
    let n = xy.len();
    if n < 2 {
        return Err(perr(file, "fewer than two distinct points"));
    }
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + (xy[i] - xy[i - 1]).length();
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
    let base = |i: usize| -> (usize, usize) {
        let mut j = i;
        while j > 0 && s[i] - s[j] < CURVATURE_BASE_M {
            j -= 1;
        }
        let mut k = i;
        while k + 1 < n && s[k] - s[i] < CURVATURE_BASE_M {
            k += 1;
        }
        (j, k)
    };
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
        let (j, k) = base(i);
        let d = xy[k] - xy[j];
        let yaw = d.y.atan2(d.x);
        let curvature = if j < i && i < k {
            let (a, b, c) = (xy[j], xy[i], xy[k]);
            let cross = (b - a).perp_dot(c - a);
            2.0 * cross / ((b - a).length() * (c - b).length() * (c - a).length())
        } else {
            0.0
        };
        let v = speed[i];
        let along = if k > j {
            (speed[k] * speed[k] - speed[j] * speed[j]) / (2.0 * (s[k] - s[j]))
        } else {
            0.0
        };
        let lateral = v * v * curvature;
        let t = d.normalize();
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
