//! A vehicle placed on a DEM at a site and heading: its equilibrium pose
//! from the statics core on the terrain ([`crate::surface`]), and the loads
//! and measures from that equilibrium (`tipover::measures`).
//!
//! For one rigid body on rigid contacts where the terrain under the tyres'
//! contact ends is a plane (within [`PLANAR_TOL_M`]) the measures are the
//! closed forms of the support polygon under the gravity turned into the
//! plane's frame, exactly as `tilt` and `circle` have them; everywhere else
//! the core's equilibrium on the terrain gives them.
//!
//! The vehicle stands straight (no steering); on a path its heading is the
//! path's. Speed enters as the acceleration of the centre of gravity
//! (centripetal and along the path), which turns the effective gravity.

use glam::{DMat3, DVec2, DVec3};
use tipover::ground::{Flat, Ground};
use tipover::measures::evaluator::{Evaluator, EvaluatorError};
use tipover::measures::loads::WheelLoads;
use tipover::mechanics::modes::Modes;
use tipover::support::stability::{EdgeSide, StabilityError};
use tipover::mechanics::equilibrium::State;
use tipover::mechanics::kinematics::joint_held_by_friction;
use tipover::mechanics::{ContactSpec, Equilibrium, EquilibriumError, Solver};
use tipover::vehicle::Vehicle;
use tipover::STANDARD_GRAVITY_M_S2;

use crate::dem::Dem;
pub use crate::surface::PLANAR_TOL_M;
use crate::surface::{fit_plane, FittedPlane, LocalFrame, LocalGround, Site};

/// The gap under the highest contact end when the vehicle is lowered onto
/// the terrain, m (a micrometre: about where a rigid contact's spring takes
/// hold).
const LOWERING_GAP_M: f64 = 1e-6;
/// The plays of the tyres' rocking, in multiples of the true one, through
/// which a search that stalled is led again ([`settle`]).
const PLAY_HOMOTOPY: [f64; 4] = [1e3, 1e2, 1e1, 1.0];
/// Times a set-down still stalled is lifted and set down again before it
/// has no answer (`PlaceError::Stalled`).
const STALL_RETRIES: usize = 2;
/// How far such a set-down is lifted before it is set down again, m: less
/// than a sprung tyre's compression under its load, more than a Newton
/// step near the kink of the tyre's law.
const RETRY_LIFT_M: f64 = 2e-3;

/// A vehicle ready to be placed on terrain many times.
#[derive(Clone, Debug)]
pub struct TerrainVehicle {
    evaluator: Evaluator,
    /// The equilibrium on level ground, where a placement on a plane starts.
    level: State,
    /// The tyres' contact ends with the vehicle straight, rear body frame, m.
    footprint: [DVec2; 8],
    held: bool,
    /// Height of the system centre of gravity, m.
    cg_m: DVec3,
}

/// Why a vehicle cannot be placed on terrain at all.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The core could not build or settle it.
    #[error(transparent)]
    Evaluator(#[from] EvaluatorError),
    /// No equilibrium on level ground.
    #[error("no equilibrium on level ground: {0}")]
    Level(EquilibriumError),
}

impl TerrainVehicle {
    /// The vehicle, straight, with its wheels' conditions.
    pub fn new(vehicle: &Vehicle, contacts: &ContactSpec) -> Result<Self, VehicleError> {
        let evaluator = Evaluator::new(vehicle, vehicle.straight(), contacts)?;
        let level = Solver::new(evaluator.model(), &Flat)
            .settle(DVec3::new(0.0, 0.0, -STANDARD_GRAVITY_M_S2))
            .map_err(VehicleError::Level)?
            .state;
        let c = &evaluator.stance().contacts;
        let footprint = [
            c[0].a, c[0].b, c[1].a, c[1].b, c[2].a, c[2].b, c[3].a, c[3].b,
        ];
        Ok(Self {
            held: joint_held_by_friction(evaluator.model()),
            cg_m: evaluator.cg_m(),
            evaluator,
            level,
            footprint,
        })
    }

    /// The core's evaluator (model, stance, closed-form support).
    pub fn evaluator(&self) -> &Evaluator {
        &self.evaluator
    }

    /// True when a free joint is held only by friction (no friction-free answer).
    pub fn held_by_friction(&self) -> bool {
        self.held
    }

    /// The footprint's contact ends, rear body frame, m.
    pub fn footprint(&self) -> &[DVec2; 8] {
        &self.footprint
    }
}

/// Where and how the vehicle is placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Fractional column of the rear axle centre.
    pub col: f64,
    /// Fractional row of the rear axle centre.
    pub row: f64,
    /// Heading of the nose, anticlockwise from east (grid x), rad.
    pub yaw_rad: f64,
    /// Acceleration of the centre of gravity in world (east, north, up), m/s^2.
    pub accel_m_s2: DVec3,
}

/// How the measures were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The closed forms of a rigid body on a plane.
    ClosedForm,
    /// The statics core's equilibrium on the terrain.
    Core,
}

/// A vehicle standing on terrain: pose, measures, loads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Standing {
    /// Slope of the plane under the tyres along the heading, rad (positive nose uphill).
    pub slope_along_rad: f64,
    /// Slope of that plane across the heading, rad (positive left side higher).
    pub cross_slope_rad: f64,
    /// Steepest slope of that plane, rad.
    pub slope_rad: f64,
    /// How far the terrain under the tyres is from that plane, m.
    pub roughness_m: f64,
    /// Roll of the (rear) body, rad, ISO 8855: positive lowers the right side.
    pub roll_rad: f64,
    /// Pitch of the (rear) body, rad: positive lowers the nose.
    pub pitch_rad: f64,
    /// Joint angle, rad (0 without a joint).
    pub joint_rad: f64,
    /// SI_roll, percent.
    pub si_roll: f64,
    /// SI_pitch, percent.
    pub si_pitch: f64,
    /// Smallest lateral tilt margin, rad.
    pub roll_margin_rad: f64,
    /// Smallest front or rear tilt margin, rad.
    pub pitch_margin_rad: f64,
    /// The side the weakest lateral mode tips to.
    pub roll_side: EdgeSide,
    /// The end the weakest longitudinal mode tips over.
    pub pitch_side: EdgeSide,
    /// Wheel loads and LTR, when asked for (none for a rigid vehicle on a
    /// plane within about 1e-3 degree of a tipping line, where the core's
    /// penalty contacts have no equilibrium).
    pub loads: Option<WheelLoads>,
    /// Closed form or the core.
    pub method: Method,
}

impl Standing {
    /// The smaller of the two margins, rad.
    pub fn margin_rad(&self) -> f64 {
        self.roll_margin_rad.min(self.pitch_margin_rad)
    }

    /// The smaller of the two indices, percent.
    pub fn si_min(&self) -> f64 {
        self.si_roll.min(self.si_pitch)
    }
}

/// Why a vehicle does not stand at a placement.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PlaceError {
    /// A tyre is over nodata or off the raster.
    #[error("a tyre is over nodata or off the raster")]
    NoGround,
    /// No equilibrium: it tips over or rolls away.
    #[error("no equilibrium: the vehicle {}", if *.rolls_away { "rolls away" } else { "tips over" })]
    NoEquilibrium {
        /// Rolls away on its wheels rather than tipping.
        rolls_away: bool,
    },
    /// A free joint held by friction alone: no friction-free answer.
    #[error("the free joint is held by friction alone: no friction-free answer")]
    HeldByFriction,
    /// The core's search for the equilibrium stalled near its start
    /// without converging: it cannot say whether the vehicle stands.
    #[error("the statics core's search stalled near its start: no answer")]
    Stalled,
    /// The acceleration is not finite or the effective gravity does not press onto the ground.
    #[error("the effective gravity must be finite and press the vehicle onto the ground")]
    Gravity,
    /// The core found no tipping mode of some class (or a measure that is
    /// not a finite number: "finite").
    #[error("no {0} tipping mode")]
    NoMode(&'static str),
}

/// The plane and frame under a placement.
pub fn frame_at(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
) -> Result<(Site, FittedPlane, LocalFrame), PlaceError> {
    if !(p.col.is_finite() && p.row.is_finite() && p.yaw_rad.is_finite()) {
        return Err(PlaceError::NoGround);
    }
    let site = Site::new(dem, p.col, p.row);
    let (s, c) = p.yaw_rad.sin_cos();
    let rot = |q: DVec2| DVec2::new(c * q.x - s * q.y, s * q.x + c * q.y);
    let pts = tv.footprint.map(rot);
    let plane = fit_plane(dem, &site, &pts)
        .filter(|p| p.height_m.is_finite() && p.gradient.is_finite() && p.residual_m.is_finite())
        .ok_or(PlaceError::NoGround)?;
    let frame = LocalFrame::new(&plane, p.yaw_rad);
    Ok((site, plane, frame))
}

/// The vehicle at `p` on `dem`: its equilibrium and measures, and with
/// `with_loads` its wheel loads (for a rigid vehicle on a plane that is
/// one more solve of the core).
pub fn place(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
    with_loads: bool,
) -> Result<Standing, PlaceError> {
    let s = place_unchecked(dem, tv, p, with_loads)?;
    // Never a NaN out: a degenerate case is an error.
    let numbers = [
        s.slope_along_rad,
        s.cross_slope_rad,
        s.slope_rad,
        s.roll_rad,
        s.pitch_rad,
        s.si_roll,
        s.si_pitch,
        s.roll_margin_rad,
        s.pitch_margin_rad,
    ];
    let loads_ok = s
        .loads
        .is_none_or(|l| l.normal_n.iter().all(|x| x.is_finite()) && l.ltr.is_finite());
    if numbers.iter().all(|x| x.is_finite()) && loads_ok {
        Ok(s)
    } else {
        Err(PlaceError::NoMode("finite"))
    }
}

fn place_unchecked(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
    with_loads: bool,
) -> Result<Standing, PlaceError> {
    if !p.accel_m_s2.is_finite() {
        return Err(PlaceError::Gravity);
    }
    let (site, plane, frame) = frame_at(dem, tv, p)?;
    let g_world = DVec3::new(0.0, 0.0, -STANDARD_GRAVITY_M_S2) - p.accel_m_s2;
    let g = frame.to_local(g_world);
    if !(g.z < 0.0) {
        return Err(PlaceError::Gravity);
    }
    let along = frame.axes.x_axis;
    let left = frame.axes.y_axis;
    let grad = plane.gradient;
    let slope_along_rad = (along.z / along.truncate().length()).atan();
    let cross_slope_rad = (left.z / left.truncate().length()).atan();
    let slope_rad = grad.length().atan();
    let ev = &tv.evaluator;
    let model = ev.model();
    let rigid_plane = ev.rigid_support().is_some() && plane.residual_m <= PLANAR_TOL_M;
    if tv.held {
        return Err(PlaceError::HeldByFriction);
    }
    let ground = LocalGround::new(dem, site, frame);
    let solve = || -> Result<_, PlaceError> {
        // Where the terrain under the tyres is a plane the vehicle starts
        // from its level equilibrium in the plane's frame, as the core's
        // evaluator and `tilt` do (the tilt raised from level). Elsewhere it
        // is lowered onto the terrain: level in the frame, its lowest contact
        // end just above the highest ground under an end, each tyre anchored
        // where it touches (starting with ends in the ground would anchor
        // them there and lock the tangential springs against the normal ones).
        let mut s = tv.level;
        if plane.residual_m > PLANAR_TOL_M {
            let mut top = f64::NEG_INFINITY;
            for q in &tv.footprint {
                top = top.max(ground.height_m(*q).ok_or(PlaceError::NoGround)?);
            }
            s = State::REFERENCE;
            s.config.position_m.z = top + LOWERING_GAP_M;
        }
        let solver = Solver::new(model, &ground);
        let lowered = plane.residual_m > PLANAR_TOL_M;
        let result = if lowered {
            // Set down with its brakes on (so that it does not roll off on
            // the wheels that touch first); once down, the grips relax and
            // it settles with its wheels' own conditions.
            settle(Solver::new(model, &ground).braked(), &mut s, g).and_then(|_| {
                s = solver.relaxed(&s);
                settle(solver, &mut s, g)
            })
        } else {
            settle(solver, &mut s, g)
        };
        result.map_err(|e| match e {
            EquilibriumError::NoNeighbour { stuck: true, .. } => PlaceError::Stalled,
            EquilibriumError::NoNeighbour { rolls_away, .. } => {
                PlaceError::NoEquilibrium { rolls_away }
            }
            EquilibriumError::Gravity => PlaceError::Gravity,
            EquilibriumError::OffGround => PlaceError::NoGround,
        })
    };
    let attitude = |r: DMat3| {
        let w = frame.axes * r;
        let (x, y, z) = (w.x_axis, w.y_axis, w.z_axis);
        ((y.z).atan2(z.z), (-x.z).clamp(-1.0, 1.0).asin())
    };
    if rigid_plane {
        let st = ev.evaluate(g).map_err(|e| match e {
            StabilityError::NoEquilibrium { rolls_away } => {
                PlaceError::NoEquilibrium { rolls_away }
            }
            StabilityError::HeldByFriction => PlaceError::HeldByFriction,
            StabilityError::GravityNotIntoGround { .. } => PlaceError::Gravity,
            _ => PlaceError::NoMode("lateral or longitudinal"),
        })?;
        // A rigid body on rigid contacts on a plane lies on it.
        let (roll_rad, pitch_rad) = attitude(DMat3::IDENTITY);
        // The loads from the core; at a tipping line, where the core's
        // penalty contacts lose the equilibrium a little before the closed
        // form does, there are none.
        let loads = if with_loads {
            solve().ok().map(|eq| WheelLoads::of(model, &eq, g))
        } else {
            None
        };
        return Ok(Standing {
            slope_along_rad,
            cross_slope_rad,
            slope_rad,
            roughness_m: plane.residual_m,
            roll_rad,
            pitch_rad,
            joint_rad: 0.0,
            si_roll: st.si_roll,
            si_pitch: st.si_pitch,
            roll_margin_rad: st.roll_margin_rad(),
            pitch_margin_rad: st.pitch_margin_rad(),
            roll_side: st.roll_edge,
            pitch_side: st.pitch_edge,
            loads,
            method: Method::ClosedForm,
        });
    }
    let eq = solve()?;
    let m = modes(model, &eq, g);
    let (Some(roll), Some(pitch)) = (m.roll, m.pitch) else {
        return Err(PlaceError::NoMode(if m.roll.is_none() {
            "lateral"
        } else {
            "front or rear"
        }));
    };
    let (roll_rad, pitch_rad) = attitude(eq.body_rotation[0]);
    Ok(Standing {
        slope_along_rad,
        cross_slope_rad,
        slope_rad,
        roughness_m: plane.residual_m,
        roll_rad,
        pitch_rad,
        joint_rad: eq.joint_rad,
        si_roll: roll.si,
        si_pitch: pitch.si,
        roll_margin_rad: m.roll_margin_rad,
        pitch_margin_rad: m.pitch_margin_rad,
        roll_side: roll.side,
        pitch_side: pitch.side,
        loads: with_loads.then(|| WheelLoads::of(model, &eq, g)),
        method: Method::Core,
    })
}

/// The equilibrium under `g` reached by `solver` from `s`, which is left
/// where the search stopped. A search that stalls near its start (Newton
/// rocking a tyre on and off the edge of its contact segment, where the
/// tyre's law has its kink, or a tyre on a crease of the terrain) is
/// started again: first from the same place, led through ever narrower
/// plays of the tyres' rocking to the true one ([`Solver::with_play`]);
/// then lifted a little from where it stopped, its grips relaxed, and set
/// down again. Only a search stuck after all that has no answer.
fn settle(
    solver: Solver<'_, LocalGround<'_>>,
    s: &mut State,
    g: DVec3,
) -> Result<Equilibrium, EquilibriumError> {
    let stuck =
        |r: &Result<_, _>| matches!(r, Err(EquilibriumError::NoNeighbour { stuck: true, .. }));
    let start = *s;
    let mut r = solver.solve(s, g);
    if !stuck(&r) {
        return r;
    }
    *s = start;
    for factor in PLAY_HOMOTOPY {
        r = solver.with_play(factor).solve(s, g);
        if r.is_err() {
            break;
        }
    }
    for _ in 0..STALL_RETRIES {
        if !stuck(&r) {
            break;
        }
        *s = solver.relaxed(s);
        s.config.position_m.z += RETRY_LIFT_M;
        r = solver.solve(s, g);
    }
    r
}

impl TerrainVehicle {
    /// Height of the centre of gravity above the ground at rest, m.
    pub fn cg_height_m(&self) -> f64 {
        self.cg_m.z
    }

    /// The centre of gravity at rest in the rear body frame, m.
    pub fn cg_m(&self) -> DVec3 {
        self.cg_m
    }
}
