//! Terrain: the vehicle readied for an elevation model, a path's request
//! and its output row, a risk map's request and a block's overlap
//! (MODEL section 12).

use serde::Serialize;
use tipover::file::VehicleFile;
use tipover_terrain::path::{PathOptions, Sample};
use tipover_terrain::placement::{Method, PlaceError, Standing, TerrainVehicle};
use tipover_terrain::riskmap::RiskOptions;

use crate::error::{Arg, RequestError};

/// The vehicle of `file` ready for terrain, with a note when it has rigid
/// tyres: on uneven ground they are given the stiff default spring of
/// MODEL section 10 (a rigid body on four points of uneven ground has no
/// determinate answer).
pub fn terrain_vehicle(
    file: &VehicleFile,
) -> Result<(TerrainVehicle, Option<String>), tipover_terrain::placement::VehicleError> {
    let tv = TerrainVehicle::new(&file.vehicle, &file.contacts)?;
    let note = tv.stiff_default_n_m().map(|k| {
        let k: Vec<String> = k.iter().map(|x| format!("{:.3e}", x)).collect();
        format!(
            "rigid tyre contacts: where the ground under the tyres is not a plane they are given the stiff default spring, {} mm under the static load ({} N/m rear left, rear right, front left, front right), since a rigid body on four contacts of uneven ground has no determinate answer; give tyre_stiffness_n_m for the tyres' own (MODEL section 10)",
            tipover::mechanics::model::STIFF_DEFLECTION_M * 1e3,
            k.join(", ")
        )
    });
    Ok((tv, note))
}

/// A path's analysis, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathRequest {
    /// The options of the analysis.
    pub options: PathOptions,
    /// The danger threshold of SI, percent.
    pub danger_si: f64,
    /// The danger threshold of tilt margin, degrees.
    pub danger_margin_deg: f64,
}

impl PathRequest {
    /// Speed where the path gives none (0 to
    /// `tipover_terrain::path::MAX_SPEED_M_S`), and a point dangerous with
    /// SI below `danger_si` (-100 to 100 percent) or a margin below
    /// `danger_margin_deg` (0 to 45 degrees).
    pub fn new(
        speed_m_s: f64,
        danger_si: f64,
        danger_margin_deg: f64,
    ) -> Result<Self, RequestError> {
        let max = tipover_terrain::path::MAX_SPEED_M_S;
        if !(0.0..=max).contains(&speed_m_s) {
            return Err(RequestError::number(
                Arg::Speed,
                speed_m_s,
                format!("must be 0 to {max} m/s"),
            ));
        }
        if !(-100.0..=100.0).contains(&danger_si) {
            return Err(RequestError::number(
                Arg::DangerSi,
                danger_si,
                "must be -100 to 100 percent",
            ));
        }
        if !(0.0..=45.0).contains(&danger_margin_deg) {
            return Err(RequestError::number(
                Arg::DangerMargin,
                danger_margin_deg,
                "must be 0 to 45 degrees",
            ));
        }
        Ok(Self {
            options: PathOptions {
                speed_m_s,
                danger_si,
                danger_margin_rad: danger_margin_deg.to_radians(),
            },
            danger_si,
            danger_margin_deg,
        })
    }
}

/// Bearing, degrees clockwise from grid north, of a yaw anticlockwise from east.
pub fn bearing_deg(yaw_rad: f64) -> f64 {
    (90.0 - yaw_rad.to_degrees()).rem_euclid(360.0)
}

/// The status of a placement, for tables.
pub fn status(r: &Result<Standing, PlaceError>) -> &'static str {
    match r {
        Ok(_) => "ok",
        Err(PlaceError::NoEquilibrium { rolls_away: true }) => "rolls-away",
        Err(PlaceError::NoEquilibrium { rolls_away: false }) => "tips",
        Err(PlaceError::NoGround) => "no-data",
        Err(PlaceError::HeldByFriction) => "held-by-friction",
        Err(PlaceError::Gravity) => "gravity-off-ground",
        Err(PlaceError::NoMode(_)) => "no-tipping-mode",
    }
}

/// One point of a path, as shown: angles in degrees, SI in percent.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PathRow {
    /// Along the path, m.
    pub distance_m: f64,
    /// As given.
    pub x: f64,
    /// As given.
    pub y: f64,
    /// Clockwise from grid north.
    pub bearing_deg: f64,
    /// m/s.
    pub speed_m_s: f64,
    /// Positive left, 1/m.
    pub curvature_1_m: f64,
    /// m/s^2.
    pub accel_along_m_s2: f64,
    /// m/s^2.
    pub accel_lateral_m_s2: f64,
    /// Slope under the vehicle.
    pub slope_deg: Option<f64>,
    /// Nose up positive.
    pub slope_along_deg: Option<f64>,
    /// Left side up positive.
    pub cross_slope_deg: Option<f64>,
    /// ISO: positive lowers the right side.
    pub roll_deg: Option<f64>,
    /// Positive nose down.
    pub pitch_deg: Option<f64>,
    /// A pivoting axle's or an oscillating joint's angle.
    pub joint_deg: Option<f64>,
    /// Percent.
    pub si_roll: Option<f64>,
    /// Percent.
    pub si_pitch: Option<f64>,
    /// Degrees.
    pub roll_margin_deg: Option<f64>,
    /// Degrees.
    pub pitch_margin_deg: Option<f64>,
    /// N: rl, rr, fl, fr.
    pub loads_n: Option<[f64; 4]>,
    /// (right - left) / total.
    pub ltr: Option<f64>,
    /// `closed-form` or `core`.
    pub method: Option<&'static str>,
    /// See [`status`].
    pub status: &'static str,
    /// A danger point.
    pub danger: bool,
}

impl PathRow {
    /// The row of one sample.
    pub fn of(s: &Sample) -> Self {
        let ok = s.result.as_ref().ok();
        let deg = |f: fn(&Standing) -> f64| ok.map(|st| f(st).to_degrees());
        Self {
            distance_m: s.distance_m,
            x: s.point.a,
            y: s.point.b,
            bearing_deg: bearing_deg(s.yaw_rad),
            speed_m_s: s.speed_m_s,
            curvature_1_m: s.curvature_1_m,
            accel_along_m_s2: s.accel_along_m_s2,
            accel_lateral_m_s2: s.accel_lateral_m_s2,
            slope_deg: deg(|st| st.slope_rad),
            slope_along_deg: deg(|st| st.slope_along_rad),
            cross_slope_deg: deg(|st| st.cross_slope_rad),
            roll_deg: deg(|st| st.roll_rad),
            pitch_deg: deg(|st| st.pitch_rad),
            joint_deg: deg(|st| st.joint_rad),
            si_roll: ok.map(|st| st.si_roll),
            si_pitch: ok.map(|st| st.si_pitch),
            roll_margin_deg: deg(|st| st.roll_margin_rad),
            pitch_margin_deg: deg(|st| st.pitch_margin_rad),
            loads_n: ok.and_then(|st| st.loads.map(|l| l.normal_n)),
            ltr: ok.and_then(|st| st.loads.map(|l| l.ltr)),
            method: ok.map(|st| match st.method {
                Method::ClosedForm => "closed-form",
                Method::Core => "core",
            }),
            status: status(&s.result),
            danger: s.danger,
        }
    }
}

/// A risk map, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiskmapRequest {
    /// The options of each cell.
    pub options: RiskOptions,
}

impl RiskmapRequest {
    /// `headings` per cell, and with a speed a turn of `turn_radius_m`
    /// either way (the terrain crate's limits).
    pub fn new(
        headings: usize,
        speed_m_s: f64,
        turn_radius_m: Option<f64>,
    ) -> Result<Self, RequestError> {
        let options = RiskOptions {
            headings,
            speed_m_s,
            turn_radius_m,
        };
        options.check().map_err(|e| {
            use tipover_terrain::riskmap::OptionsError;
            let arg = match e {
                OptionsError::Headings(_) => Arg::Headings,
                OptionsError::Speed(_) => Arg::Speed,
                _ => Arg::TurnRadius,
            };
            RequestError::whole(arg, e.to_string())
        })?;
        Ok(Self { options })
    }
}

/// Top of a risk-map picture's scale, checked: 1 to 90 degrees of margin.
pub fn scale_deg(scale_deg: f64) -> Result<f64, RequestError> {
    if (1.0..=90.0).contains(&scale_deg) {
        Ok(scale_deg)
    } else {
        Err(RequestError::number(
            Arg::ScaleDeg,
            scale_deg,
            "must be 1 to 90 degrees",
        ))
    }
}

/// Most cells of one block of heights.
pub const MAX_BLOCK_CELLS: usize = 4_000_000;

/// A block's cell size, checked: 0.01 to 1000 m.
pub fn cell_size(cell_size_m: f64) -> Result<f64, RequestError> {
    if (0.01..=1000.0).contains(&cell_size_m) {
        Ok(cell_size_m)
    } else {
        Err(RequestError::number(
            Arg::CellSize,
            cell_size_m,
            "must be 0.01 to 1000 m",
        ))
    }
}

/// How many cells a block needs around it so that every cell's vehicle
/// (at all headings) stands on heights inside the block: the footprint's
/// reach from the rear axle centre, two cells for the bicubic surface's
/// 4 x 4 block of nodes (a node either side of a point's cell), one more
/// for the vehicle's motion as it settles and rolls.
pub fn block_depth(tv: &TerrainVehicle, cell_size_m: f64) -> usize {
    let reach_m = tv.footprint().iter().fold(0.0f64, |a, p| a.max(p.length()));
    (reach_m / cell_size_m).ceil() as usize + 3
}
