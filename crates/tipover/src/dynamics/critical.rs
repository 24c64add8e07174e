//! The critical height of a drop or a bump (MODEL section 11): doubling
//! from 0.05 m until the vehicle overturns, then bisecting on overturn /
//! no overturn to a bracket of 2 mm or less; the midpoint is the critical
//! height, and the bracket is reported. The start (the slope ramped in and
//! the settled creep) does not depend on the height: it is computed once.

use super::ground::Side;
use super::model::DynamicModel;
use super::output::NoObserver;
use super::scenario::{prepare, run_prepared, RunError, RunOptions, ScenarioKind, ScenarioRequest};

/// The first height tried, m.
pub const START_HEIGHT_M: f64 = 0.05;
/// The bracket the search ends at, m.
pub const BRACKET_M: f64 = 0.002;
/// The largest height tried, m (0.05 m doubled six times): beyond it the
/// search reports no overturn.
pub const MAX_HEIGHT_M: f64 = 3.2;

/// A critical height asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalRequest {
    /// [`ScenarioKind::Drop`] or [`ScenarioKind::Bump`].
    pub kind: ScenarioKind,
    /// The slope, rad.
    pub slope_rad: f64,
    /// The speed (bump), m/s.
    pub speed_m_s: f64,
    /// The side of the drop or bump.
    pub side: Side,
    /// The step, s.
    pub dt_s: f64,
}

/// A critical height found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Critical {
    /// The midpoint of the bracket, m; `None` when no height up to
    /// [`MAX_HEIGHT_M`] overturns the vehicle.
    pub critical_m: Option<f64>,
    /// The highest height that did not overturn it, m.
    pub lo_m: f64,
    /// The lowest that did, m.
    pub hi_m: Option<f64>,
    /// Runs made.
    pub runs: u32,
}

/// Find the critical height of `request` for `model`.
pub fn critical_height(
    model: &DynamicModel,
    request: &CriticalRequest,
) -> Result<Critical, RunError> {
    let scenario = ScenarioRequest {
        kind: request.kind,
        slope_rad: request.slope_rad,
        speed_m_s: request.speed_m_s,
        height_m: 0.0,
        side: request.side,
        duration_s: None,
        dt_s: request.dt_s,
    };
    if !matches!(request.kind, ScenarioKind::Drop | ScenarioKind::Bump) {
        return Err(RunError::Request(
            super::scenario::RequestError::OutOfRange {
                field: "scenario",
                value: f64::NAN,
                expected: "a critical height is that of a drop or a bump",
            },
        ));
    }
    let options = RunOptions::default();
    let start = prepare(model, &scenario, &options, &mut NoObserver)?;
    let mut runs = 0u32;
    let mut overturns = |h: f64| -> Result<bool, RunError> {
        runs += 1;
        Ok(run_prepared(model, &start, h, &options, &mut NoObserver)?.overturn)
    };
    let (mut lo, mut hi) = (0.0, START_HEIGHT_M);
    loop {
        if overturns(hi)? {
            break;
        }
        lo = hi;
        if hi >= MAX_HEIGHT_M {
            return Ok(Critical {
                critical_m: None,
                lo_m: lo,
                hi_m: None,
                runs,
            });
        }
        hi *= 2.0;
    }
    while hi - lo > BRACKET_M {
        let mid = 0.5 * (lo + hi);
        if overturns(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Critical {
        critical_m: Some(0.5 * (lo + hi)),
        lo_m: lo,
        hi_m: Some(hi),
        runs,
    })
}
