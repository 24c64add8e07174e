//! The circle study of one vehicle at one radius with one index, as the
//! figures and the report draw it: SI_roll over a grid of slopes and
//! positions, the vehicle every 30 degrees round the circle, the lowest
//! SI_roll per slope and the slope at which the circle first tips.

use glam::DVec2;
use tipover::publication::paper_index::PaperSetup;
use tipover::scenarios::circle::{CircleError, CircleSetup};
use tipover::support::stability::{Stability, StabilityError};
use tipover::vehicle::stance::Stance;
use tipover::vehicle::Vehicle;

use crate::circle::{radius, Index, SweepError};
use crate::error::{Arg, RequestError};

/// Smallest step of angular position or heading in a figure, degrees:
/// 3600 steps a turn, finer than any figure shows.
pub const MIN_FIGURE_STEP_DEG: f64 = 0.1;
/// Largest step of angular position or heading in a figure, degrees.
pub const MAX_FIGURE_STEP_DEG: f64 = 90.0;

/// 0 to 360 degrees inclusive in steps of `step_deg`, which must be in
/// [`MIN_FIGURE_STEP_DEG`, `MAX_FIGURE_STEP_DEG`].
pub fn full_turn(step_deg: f64, arg: Arg) -> Result<Vec<f64>, RequestError> {
    if !(MIN_FIGURE_STEP_DEG..=MAX_FIGURE_STEP_DEG).contains(&step_deg) {
        return Err(RequestError::number(
            arg,
            step_deg,
            format!(
                "the step must be at least {MIN_FIGURE_STEP_DEG} and at most {MAX_FIGURE_STEP_DEG} degrees (at most 3600 steps a turn)"
            ),
        ));
    }
    let n = (360.0 / step_deg + 1e-6).floor() as usize + 1;
    let mut v: Vec<f64> = (0..n).map(|i| i as f64 * step_deg).collect();
    if v.last().is_some_and(|l| 360.0 - l > 1e-9) {
        v.push(360.0);
    }
    Ok(v)
}

/// SI_roll on a grid: a row per slope, a value per position.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Positions, rad.
    pub phis_rad: Vec<f64>,
    /// Slopes, rad.
    pub slopes_rad: Vec<f64>,
    /// SI_roll, percent, `[slope][phi]`; NaN where there is no index (the
    /// vehicle tips over or rolls away, or stands with no lateral tipping
    /// mode).
    pub si_roll: Vec<Vec<f64>>,
}

impl Grid {
    /// The lowest SI_roll of row `k` and its position's index (NaN at the
    /// first position with no index, if there is one).
    pub fn lowest(&self, k: usize) -> (usize, f64) {
        // No index (NaN: a tip) is below every index.
        let key = |s: f64| if s.is_nan() { f64::NEG_INFINITY } else { s };
        self.si_roll[k]
            .iter()
            .enumerate()
            .fold((0, f64::INFINITY), |b, (i, s)| {
                if key(*s) < key(b.1) {
                    (i, *s)
                } else {
                    b
                }
            })
    }
}

/// The vehicle at one position on the circle, for the top view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position {
    /// Where it stands, plane coordinates.
    pub stance: Stance,
    /// The centre of gravity projected along gravity, plane coordinates, m.
    pub projected_cg_m: DVec2,
    /// SI_roll of the chosen index, percent.
    pub si_roll: f64,
}

/// A point of the study that could not be evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("slope {slope_deg} deg, phi {phi_deg} deg: {message}")]
pub struct PointError {
    /// Slope, degrees.
    pub slope_deg: f64,
    /// Position, degrees.
    pub phi_deg: f64,
    /// Why.
    pub message: String,
}

/// The circle study of one vehicle at one radius with one index.
#[derive(Debug)]
pub struct Study {
    physical: CircleSetup,
    paper: Option<PaperSetup>,
}

impl Study {
    /// With `Index::Paper` the stance is the one the publication's
    /// construction uses (its articulation), as in the circle study. The
    /// radius is checked as the circle study's.
    pub fn new(vehicle: &Vehicle, radius_m: f64, index: Index) -> Result<Self, StudyError> {
        radius(radius_m)?;
        Ok(match index {
            Index::Physical => Study {
                physical: CircleSetup::new(vehicle, radius_m).map_err(SweepError::from)?,
                paper: None,
            },
            Index::Paper => {
                let paper = PaperSetup::new(vehicle, radius_m).map_err(SweepError::from)?;
                Study {
                    physical: CircleSetup::with_steering(vehicle, radius_m, paper.steering())
                        .map_err(SweepError::from)?,
                    paper: Some(paper),
                }
            }
        })
    }

    /// The radius, m.
    pub fn radius_m(&self) -> f64 {
        self.physical.radius_m()
    }

    /// The physical evaluation and the SI_roll of the chosen index.
    pub fn evaluate(&self, slope_rad: f64, phi_rad: f64) -> Result<(Stability, f64), String> {
        match self.evaluate_or_tip(slope_rad, phi_rad)? {
            Some(found) => Ok(found),
            None => Err(StabilityError::NoEquilibrium { rolls_away: false }.to_string()),
        }
    }

    /// [`Self::evaluate`], `None` where the point has no index: the statics
    /// core finds no static equilibrium there (it tips over or rolls away),
    /// or an equilibrium with no tipping mode of a class (on its last
    /// wheels). A result, not an error.
    fn evaluate_or_tip(
        &self,
        slope_rad: f64,
        phi_rad: f64,
    ) -> Result<Option<(Stability, f64)>, String> {
        let s = match self.physical.evaluate(slope_rad, phi_rad) {
            Ok(s) => s,
            Err(CircleError::Stability(
                StabilityError::NoEquilibrium { .. } | StabilityError::NoEdgeOfClass(_),
            )) => return Ok(None),
            Err(e) => return Err(e.to_string()),
        };
        let si_roll = match &self.paper {
            None => s.si_roll,
            Some(p) => {
                p.evaluate(slope_rad, phi_rad)
                    .map_err(|e| e.to_string())?
                    .si_roll
            }
        };
        Ok(Some((s, si_roll)))
    }

    /// SI_roll on a grid of slopes and positions (degrees); `progress` is
    /// told each row's points as they are done.
    pub fn grid(
        &self,
        slopes_deg: &[f64],
        phis_deg: &[f64],
        mut progress: impl FnMut(u64),
    ) -> Result<Grid, PointError> {
        let mut rows = Vec::with_capacity(slopes_deg.len());
        for &slope_deg in slopes_deg {
            let row = phis_deg
                .iter()
                .map(|&phi_deg| {
                    self.evaluate_or_tip(slope_deg.to_radians(), phi_deg.to_radians())
                        .map(|found| found.map_or(f64::NAN, |(_, si)| si))
                        .map_err(|message| PointError {
                            slope_deg,
                            phi_deg,
                            message,
                        })
                })
                .collect::<Result<Vec<f64>, _>>()?;
            progress(phis_deg.len() as u64);
            rows.push(row);
        }
        Ok(Grid {
            phis_rad: phis_deg.iter().map(|p| p.to_radians()).collect(),
            slopes_rad: slopes_deg.iter().map(|s| s.to_radians()).collect(),
            si_roll: rows,
        })
    }

    /// The vehicle every 30 degrees of position on slope `slope_deg`.
    pub fn positions(&self, slope_deg: f64) -> Result<Vec<Position>, PointError> {
        let slope = slope_deg.to_radians();
        (0..12)
            .map(|k| {
                let phi_deg = 30.0 * f64::from(k);
                let phi = phi_deg.to_radians();
                let fail = |message: String| PointError {
                    slope_deg,
                    phi_deg,
                    message,
                };
                let (s, si_roll) = self.evaluate(slope, phi).map_err(fail)?;
                let stance = self
                    .physical
                    .stance_at(phi)
                    .map_err(|e| fail(e.to_string()))?;
                Ok(Position {
                    stance,
                    projected_cg_m: s.projected_cg_m,
                    si_roll,
                })
            })
            .collect()
    }

    /// The smallest slope (degrees, on a grid of `slope_step_deg`, below
    /// 90) at which SI_roll reaches 0 somewhere on the circle (positions
    /// every `phi_step_deg`), and the position where it is lowest there.
    pub fn critical_slope(
        &self,
        slope_step_deg: f64,
        phi_step_deg: f64,
    ) -> Result<Option<(f64, f64)>, StudyError> {
        let phis = full_turn(phi_step_deg, Arg::PhiStep)?;
        let n = (89.5 / slope_step_deg) as usize;
        for k in 1..=n {
            let slope_deg = k as f64 * slope_step_deg;
            let mut lowest = (f64::INFINITY, 0.0);
            for &phi_deg in &phis {
                let si = self
                    .evaluate_or_tip(slope_deg.to_radians(), phi_deg.to_radians())
                    .map_err(|message| PointError {
                        slope_deg,
                        phi_deg,
                        message,
                    })?
                    // No index (a tip): below every index.
                    .map_or(f64::NEG_INFINITY, |(_, si)| si);
                if si < lowest.0 {
                    lowest = (si, phi_deg);
                }
            }
            if lowest.0 <= 0.0 {
                return Ok(Some((slope_deg, lowest.1)));
            }
        }
        Ok(None)
    }
}

/// A study that cannot be set up or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// An argument out of its limits.
    #[error("{}", .0.for_cli())]
    Request(#[from] RequestError),
    /// The vehicle on that circle.
    #[error(transparent)]
    Setup(#[from] SweepError),
    /// A point.
    #[error(transparent)]
    Point(#[from] PointError),
}
