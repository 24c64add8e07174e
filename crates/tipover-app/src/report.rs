//! What the report says about one vehicle: its data, the minima of its
//! stability map and of its circle study and where they occur, and the
//! grids its circle figures draw; and what the page of the test-station
//! procedures (`tipover check all`) says.

use tipover::file::VehicleFile;
use tipover::measures::evaluator::Evaluator;
use tipover::vehicle::Vehicle;
use tipover::{DVec3, STANDARD_GRAVITY_M_S2};

use crate::check::{self, cog::CogRequest, Report};
use crate::circle::{radius, Index};
use crate::error::{Arg, RequestError};
use crate::study::{full_turn, Grid, Study, StudyError};
use crate::tilt::{minima, TiltPoint};

/// Slopes of the circle curves and of the minima table, degrees.
pub const CURVE_SLOPES_DEG: [f64; 5] = [0.0, 10.0, 20.0, 30.0, 40.0];
/// Step of position of the curves, degrees.
pub const CURVE_PHI_STEP_DEG: f64 = 2.0;
/// The heatmap's grid: coarser than the figures' so the page stays small.
pub const HEAT_PHI_STEP_DEG: f64 = 5.0;
/// See [`HEAT_PHI_STEP_DEG`].
pub const HEAT_SLOPE_STEP_DEG: f64 = 1.0;
/// The heatmap's largest slope, degrees.
pub const HEAT_MAX_SLOPE_DEG: f64 = 40.0;
/// Steps of the search for the slope at which the circle first tips.
pub const CRITICAL_SLOPE_STEP_DEG: f64 = 0.5;
/// See [`CRITICAL_SLOPE_STEP_DEG`].
pub const CRITICAL_PHI_STEP_DEG: f64 = 2.0;
/// Radius used when every vehicle can turn on it (the publication's), m.
pub const DEFAULT_RADIUS_M: f64 = 5.0;
/// Step of heading of the report's stability map, degrees.
pub const MAP_HEADING_STEP_DEG: f64 = 2.0;

/// One number shown, SI converted for display.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// What it is.
    pub label: String,
    /// Its unit as shown.
    pub unit: &'static str,
    /// Its value in that unit; NaN for an index where there is none (the
    /// vehicle tips over there).
    pub value: f64,
    /// Decimals shown.
    pub decimals: usize,
}

impl Quantity {
    /// The value with its decimals (and the unit when `with_unit`), or
    /// "no index" where there is none.
    pub fn shown(&self, with_unit: bool) -> String {
        if self.value.is_nan() {
            "no index".to_string()
        } else if with_unit {
            format!("{:.*} {}", self.decimals, self.value, self.unit)
        } else {
            format!("{:.*}", self.decimals, self.value)
        }
    }
}

fn q(label: impl Into<String>, unit: &'static str, value: f64, decimals: usize) -> Quantity {
    Quantity {
        label: label.into(),
        unit,
        value,
        decimals,
    }
}

/// Everything the report shows about one vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct Assessment {
    /// The vehicle's name.
    pub name: String,
    /// `conventional` or `articulated`.
    pub kind: &'static str,
    /// The file's `source`.
    pub source: Option<String>,
    /// Masses, lengths, limits.
    pub data: Vec<Quantity>,
    /// Minima of the map and of the circle study.
    pub minima: Vec<Quantity>,
    /// Where each minimum occurs, by the label of its quantity.
    pub where_: Vec<(String, String)>,
    /// SI_roll per slope of [`CURVE_SLOPES_DEG`].
    pub curves: Grid,
    /// SI_roll over slope and position.
    pub heatmap: Grid,
}

/// The report's radius: `given` checked, or 5 m, or 1.25 times the largest
/// minimum turning radius rounded up to 0.5 m where a vehicle cannot turn
/// on 5 m.
pub fn radius_for<'a>(
    given: Option<f64>,
    vehicles: impl Iterator<Item = &'a Vehicle>,
) -> Result<f64, RequestError> {
    if let Some(r) = given {
        return radius(r);
    }
    let min = vehicles
        .map(Vehicle::min_turn_radius_m)
        .fold(0.0f64, f64::max);
    Ok(if min <= DEFAULT_RADIUS_M {
        DEFAULT_RADIUS_M
    } else {
        (min * 1.25 * 2.0).ceil() / 2.0
    })
}

/// Why a vehicle cannot be assessed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AssessError {
    /// The circle study.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// The map's minima, or the level ground's margins.
    #[error(transparent)]
    Stability(#[from] tipover::support::stability::StabilityError),
    /// The vehicle's evaluator.
    #[error(transparent)]
    Evaluator(#[from] tipover::measures::evaluator::EvaluatorError),
    /// It does not tip both ways on the map.
    #[error("it does not tip both sideways and lengthwise at every heading (it rolls away or is held by friction): no minima to report")]
    NoMinima,
}

/// The vehicle's data, SI converted for display.
fn data(file: &VehicleFile) -> Vec<Quantity> {
    let v = &file.vehicle;
    let stance = v.stance_straight();
    let mut data = vec![q("total mass", "kg", v.mass_kg(), 0)];
    match v {
        Vehicle::Conventional(c) => {
            let s = c.spec();
            data.push(q("wheelbase", "m", s.wheelbase_m, 3));
            data.push(q("front track", "m", s.front_axle.track_m, 3));
            data.push(q("rear track", "m", s.rear_axle.track_m, 3));
            data.push(q("front tyre width", "m", s.front_axle.tyre_width_m, 3));
            data.push(q("rear tyre width", "m", s.rear_axle.tyre_width_m, 3));
            data.push(q("steering limit", "°", s.max_steer_rad.to_degrees(), 1));
        }
        Vehicle::Articulated(a) => {
            let s = a.spec();
            data.push(q("front half mass", "kg", s.front.mass_kg, 0));
            data.push(q("rear half mass", "kg", s.rear.mass_kg, 0));
            // Straight: rear axle to joint to front axle.
            data.push(q(
                "wheelbase",
                "m",
                s.front.joint_to_axle_m + s.rear.joint_to_axle_m,
                3,
            ));
            data.push(q("front track", "m", s.front.track_m, 3));
            data.push(q("rear track", "m", s.rear.track_m, 3));
            data.push(q("front tyre width", "m", s.front.tyre_width_m, 3));
            data.push(q("rear tyre width", "m", s.rear.tyre_width_m, 3));
            data.push(q(
                "articulation limit",
                "°",
                s.max_articulation_rad.to_degrees(),
                1,
            ));
        }
    }
    let joint = match v {
        Vehicle::Conventional(c) => c.spec().front_axle.pivot.map(|p| ("front axle pivot", p)),
        Vehicle::Articulated(a) => a.spec().roll_joint.map(|p| ("oscillating joint", p)),
    };
    if let Some((name, p)) = joint {
        data.push(q(format!("{name}, height"), "m", p.height_m, 3));
        if let Some(stop) = p.stop_rad {
            data.push(q(
                format!("{name}, stop either way"),
                "°",
                stop.to_degrees(),
                1,
            ));
        }
    }
    if !file.added_masses.is_empty() {
        let added: f64 = file.added_masses.iter().map(|m| m.mass.mass_kg).sum();
        data.push(q(
            format!("added masses ({})", file.added_masses.len()),
            "kg",
            added,
            0,
        ));
    }
    if !file.tanks.is_empty() {
        let liquid: f64 = file.tanks.iter().map(|t| t.tank.liquid_kg()).sum();
        data.push(q(
            format!("liquid in tanks ({})", file.tanks.len()),
            "kg",
            liquid,
            0,
        ));
    }
    data.push(q(
        "centre of gravity, forward of the rear axle",
        "m",
        stance.cg_m.x,
        3,
    ));
    data.push(q(
        "centre of gravity, left of the centre line",
        "m",
        stance.cg_m.y,
        3,
    ));
    data.push(q("centre of gravity, height", "m", stance.cg_m.z, 3));
    data.push(q(
        "minimum turning radius (rear axle centre)",
        "m",
        v.min_turn_radius_m(),
        2,
    ));
    data
}

/// Assess the vehicle of `file` with its stability `map` already computed,
/// on the circle of `radius_m`; `progress` is told the circle's points as
/// they are done.
pub fn assess(
    file: &VehicleFile,
    radius_m: f64,
    map: &[TiltPoint],
    mut progress: impl FnMut(u64),
) -> Result<Assessment, AssessError> {
    let v = &file.vehicle;
    let m = minima(file, map)?.both().ok_or(AssessError::NoMinima)?;
    let level = Evaluator::new(v, v.straight(), &file.contacts)?.evaluate(DVec3::new(
        0.0,
        0.0,
        -STANDARD_GRAVITY_M_S2,
    ))?;
    let mut minima = vec![
        q(
            "lateral static overturn angle",
            "°",
            m.lateral.angle_rad.to_degrees(),
            1,
        ),
        q(
            "longitudinal static overturn angle",
            "°",
            m.longitudinal.angle_rad.to_degrees(),
            1,
        ),
        q(
            "roll tilt margin, level ground",
            "°",
            level.roll_margin_rad().to_degrees(),
            1,
        ),
        q(
            "pitch tilt margin, level ground",
            "°",
            level.pitch_margin_rad().to_degrees(),
            1,
        ),
    ];
    let mut where_ = vec![
        (
            minima[0].label.clone(),
            format!(
                "heading {:.0}° from uphill, about the {} edge",
                m.lateral_heading_rad.to_degrees(),
                m.lateral.edge.name()
            ),
        ),
        (
            minima[1].label.clone(),
            format!(
                "heading {:.0}° from uphill, about the {} edge",
                m.longitudinal_heading_rad.to_degrees(),
                m.longitudinal.edge.name()
            ),
        ),
    ];

    let study = Study::new(v, radius_m, Index::Physical)?;
    let curve_phis = full_turn(CURVE_PHI_STEP_DEG, Arg::PhiStep).map_err(StudyError::from)?;
    let curves = study
        .grid(&CURVE_SLOPES_DEG, &curve_phis, &mut progress)
        .map_err(StudyError::from)?;
    for (k, slope) in CURVE_SLOPES_DEG.iter().enumerate().skip(1) {
        let (i, si) = curves.lowest(k);
        let label = format!("lowest SI_roll on the circle, α = {slope:.0}°");
        let at = curves.phis_rad[i].to_degrees();
        where_.push((
            label.clone(),
            if si.is_nan() {
                format!(
                    "from φ = {at:.0}°: no static equilibrium (tips over or rolls away), \
                     or no lateral tipping mode left"
                )
            } else {
                format!("φ = {at:.0}°")
            },
        ));
        minima.push(q(label, "%", si, 1));
    }
    let label = "slope at which the circle first tips (SI_roll 0)".to_string();
    match study.critical_slope(CRITICAL_SLOPE_STEP_DEG, CRITICAL_PHI_STEP_DEG)? {
        Some((slope, phi)) => {
            where_.push((label.clone(), format!("φ = {phi:.0}°")));
            minima.push(q(label, "°", slope, 1));
        }
        None => where_.push((label, "not below 89.5°".into())),
    }
    let heat_slopes: Vec<f64> = (0..=(HEAT_MAX_SLOPE_DEG / HEAT_SLOPE_STEP_DEG) as usize)
        .map(|k| k as f64 * HEAT_SLOPE_STEP_DEG)
        .collect();
    let heat_phis = full_turn(HEAT_PHI_STEP_DEG, Arg::PhiStep).map_err(StudyError::from)?;
    let heatmap = study
        .grid(&heat_slopes, &heat_phis, &mut progress)
        .map_err(StudyError::from)?;
    Ok(Assessment {
        name: file.name.clone(),
        kind: v.kind_name(),
        source: file.source.clone(),
        data: data(file),
        minima,
        where_,
        curves,
        heatmap,
    })
}

/// One procedure's section of the page of `tipover check all`: what it
/// found, or why it could not run.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckSection {
    /// The procedure.
    pub procedure: tipover::checks::Procedure,
    /// Its report, or why it did not run (the file and the field named).
    pub report: Result<Report, String>,
}

/// The page of `tipover check all` for the vehicle of `file`, read from
/// `origin`: the centre of gravity of `weighing` (when there is one), the
/// ballast with the file's implements, the lateral stability test and the
/// rolling calculation with the codes' settings, in that order. A
/// procedure that cannot run is a section that says why, and never stops
/// the others.
pub fn check_sections(
    origin: &str,
    file: &VehicleFile,
    weighing: Option<&CogRequest>,
) -> Vec<CheckSection> {
    use tipover::checks::Procedure;
    let said = |e: check::CheckError| e.for_vehicle(origin, file);
    let mut sections = Vec::new();
    if let Some(w) = weighing {
        sections.push(CheckSection {
            procedure: Procedure::AxleWeighing,
            report: check::cog::run(w)
                .map(|r| r.report)
                // The page is the command line's: its spelling.
                .map_err(|e| e.for_cli()),
        });
    }
    sections.push(CheckSection {
        procedure: Procedure::Ballast,
        report: check::ballast::run(file, &check::ballast::BallastRequest::FROM_FILE).map_err(said),
    });
    sections.push(CheckSection {
        procedure: Procedure::Lateral,
        report: check::lateral::run(file, &check::lateral::LateralRequest::code()).map_err(said),
    });
    sections.push(CheckSection {
        procedure: Procedure::Rolling,
        report: check::rolling::run(file, &check::rolling::RollingRequest::CODE).map_err(said),
    });
    sections
}
