//! A vehicle placed on a DEM at a site and heading (MODEL section 12): its
//! equilibrium from the statics core on the terrain ([`crate::surface`]),
//! and the loads and measures from that equilibrium.
//!
//! Where the terrain under the tyres' contact ends is a plane (within
//! [`PLANAR_TOL_M`]) it is that plane: one rigid body on rigid contacts
//! has the closed forms of the support polygon under the gravity turned
//! into the plane's frame, exactly as `tilt` and `circle` have them; any
//! other vehicle goes through the core on the plane, rigid contacts rigid,
//! held as the core's plane problems are (its rear axle centre on the
//! plane's normal through the site). Elsewhere the core's equilibrium on
//! the terrain gives them, held on the vertical through the site; rigid
//! tyres are then given the stiff default spring of MODEL section 10 (a
//! rigid body on four points of uneven ground has no determinate answer):
//! [`TerrainVehicle::stiff_default_n_m`].
//!
//! The vehicle is set down with its rim plane on the plane fitted under
//! its contact ends, moved along the vertical until the highest ground
//! under an end touches it, and held at the site and heading while it
//! settles ([`tipover::mechanics::Solver::place`]), or started from a
//! neighbouring cell's state (a warm start). Speed enters as the
//! acceleration of the centre of gravity (centripetal and along the path),
//! which turns the effective gravity.

use glam::{DMat3, DVec2, DVec3};
use tipover::ground::Ground;
use tipover::measures::evaluator::{Evaluator, EvaluatorError};
use tipover::measures::loads::WheelLoads;
use tipover::mechanics::friction::{joint_held_by_friction, joint_moment_nm};
use tipover::mechanics::{
    ContactSpec, Equilibrium, EquilibriumError, ModeMeasures, Modes, Placement as Hold, Rigidity,
    Solver, State,
};
use tipover::support::loads::rigid_loads;
use tipover::support::stability::{EdgeSide, StabilityError};
use tipover::vehicle::Vehicle;
use tipover::STANDARD_GRAVITY_M_S2;

use crate::dem::Dem;
pub use crate::surface::PLANAR_TOL_M;
use crate::surface::{fit_plane, FittedPlane, LocalFrame, Site, TerrainGround};

/// A vehicle ready to be placed on terrain many times.
#[derive(Clone, Debug)]
pub struct TerrainVehicle {
    evaluator: Evaluator,
    /// The tyres' contact ends with the vehicle straight, rear body frame, m.
    footprint: [DVec2; 8],
    held: bool,
    /// The centre of gravity at rest, rear body frame, m.
    cg_m: DVec3,
}

/// Why a vehicle cannot be placed on terrain at all.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The core could not build it.
    #[error(transparent)]
    Evaluator(#[from] EvaluatorError),
}

impl TerrainVehicle {
    /// The vehicle, straight, with its wheels' conditions.
    pub fn new(vehicle: &Vehicle, contacts: &ContactSpec) -> Result<Self, VehicleError> {
        let evaluator = Evaluator::new(vehicle, vehicle.straight(), contacts)?;
        let c = &evaluator.stance().contacts;
        let footprint = [
            c[0].a, c[0].b, c[1].a, c[1].b, c[2].a, c[2].b, c[3].a, c[3].b,
        ];
        Ok(Self {
            held: joint_held_by_friction(evaluator.model()),
            cg_m: evaluator.cg_m(),
            evaluator,
            footprint,
        })
    }

    /// The core's evaluator (model, stance, closed-form support).
    pub fn evaluator(&self) -> &Evaluator {
        &self.evaluator
    }

    /// True when a free joint can be held by friction alone (where it
    /// carries a moment there is no friction-free answer).
    pub fn held_by_friction(&self) -> bool {
        self.held
    }

    /// The footprint's contact ends, rear body frame, m.
    pub fn footprint(&self) -> &[DVec2; 8] {
        &self.footprint
    }

    /// Height of the centre of gravity above the ground at rest, m.
    pub fn cg_height_m(&self) -> f64 {
        self.cg_m.z
    }

    /// The centre of gravity at rest in the rear body frame, m.
    pub fn cg_m(&self) -> DVec3 {
        self.cg_m
    }

    /// The stiffness rigid tyres are given on uneven ground, N/m, per tyre
    /// (none when every tyre has its own).
    pub fn stiff_default_n_m(&self) -> Option<[f64; 4]> {
        let t = self.evaluator.model().tyres();
        t.iter()
            .any(|t| t.rigid())
            .then(|| core::array::from_fn(|i| t[i].stiffness_n_m(Rigidity::Uneven)))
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
    /// Wheel loads and LTR, when asked for.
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
    /// The acceleration is not finite or the effective gravity does not press onto the ground.
    #[error("the effective gravity must be finite and press the vehicle onto the ground")]
    Gravity,
    /// The core found no tipping mode of some class (or a measure that is
    /// not a finite number: "finite").
    #[error("no {0} tipping mode")]
    NoMode(&'static str),
}

/// The site, the plane fitted under the footprint, and its frame.
pub fn frame_at(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
) -> Result<(Site, FittedPlane, LocalFrame), PlaceError> {
    if !(p.col.is_finite() && p.row.is_finite() && p.yaw_rad.is_finite()) {
        return Err(PlaceError::NoGround);
    }
    let site = Site::new(dem, p.col, p.row).ok_or(PlaceError::NoGround)?;
    let (s, c) = p.yaw_rad.sin_cos();
    let rot = |q: DVec2| DVec2::new(c * q.x - s * q.y, s * q.x + c * q.y);
    let pts = tv.footprint.map(rot);
    let plane = fit_plane(&TerrainGround::new(dem, site), &pts)
        .filter(|p| p.height_m.is_finite() && p.gradient.is_finite() && p.residual_m.is_finite())
        .ok_or(PlaceError::NoGround)?;
    let frame = LocalFrame::new(&plane, p.yaw_rad);
    Ok((site, plane, frame))
}

/// The vehicle at `p` on `dem`: its equilibrium and measures, and with
/// `with_loads` its wheel loads. `warm` is a state to start the search
/// from (a neighbouring placement's, at the same heading), `None` to set
/// the vehicle down on the fitted plane; the answer is the same either
/// way, to the solver's tolerance. The state reached is returned beside
/// the answer (for the next placement's warm start).
pub fn place(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
    with_loads: bool,
) -> Result<Standing, PlaceError> {
    place_from(dem, tv, p, with_loads, None).0
}

/// [`place`] with a warm start: see there.
pub fn place_from(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
    with_loads: bool,
    warm: Option<&State>,
) -> (Result<Standing, PlaceError>, Option<State>) {
    let mut reached = None;
    let r = place_inner(dem, tv, p, with_loads, warm, &mut reached).and_then(|s| {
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
    });
    (r, reached)
}

/// Where a placement stands: its site, the plane fitted under the
/// footprint and its frame, the effective gravity (site frame and the
/// plane's).
struct Setting {
    site: Site,
    plane: FittedPlane,
    frame: LocalFrame,
    g: DVec3,
    g_local: DVec3,
}

impl Setting {
    fn new(dem: &Dem, tv: &TerrainVehicle, p: &Placement) -> Result<Self, PlaceError> {
        if !p.accel_m_s2.is_finite() {
            return Err(PlaceError::Gravity);
        }
        let (site, plane, frame) = frame_at(dem, tv, p)?;
        let g = DVec3::new(0.0, 0.0, -STANDARD_GRAVITY_M_S2) - p.accel_m_s2;
        let g_local = frame.to_local(g);
        if !(g_local.z < 0.0) {
            return Err(PlaceError::Gravity);
        }
        Ok(Self {
            site,
            plane,
            frame,
            g,
            g_local,
        })
    }

    /// True where the terrain under the footprint is the fitted plane.
    fn planar(&self) -> bool {
        self.plane.residual_m <= PLANAR_TOL_M
    }
}

/// A placement's equilibrium from the statics core (for a vehicle that is
/// not one rigid body on rigid contacts on a plane, which has the closed
/// forms instead).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoreEquilibrium {
    /// The equilibrium, in the site's frame: x east, y north, z up, m, the
    /// site at the origin and heights relative to the site's.
    pub equilibrium: Equilibrium,
    /// The effective gravity it balances, site frame, m/s^2.
    pub gravity_m_s2: DVec3,
    /// How stiff its rigid tyres were: [`Rigidity::Plane`] where the
    /// terrain under the footprint is a plane (within [`PLANAR_TOL_M`]),
    /// the stiff default of [`TerrainVehicle::stiff_default_n_m`] elsewhere.
    pub rigidity: Rigidity,
}

/// The statics core's equilibrium of the vehicle at `p` on `dem`, from
/// `warm` (a neighbouring placement's state at the same heading) or, with
/// `None`, from the vehicle set down with its rim on the fitted plane
/// (`set_down`); also the state reached. This is what [`place`] measures
/// wherever the closed forms do not apply.
pub fn core_equilibrium(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
    warm: Option<&State>,
) -> (Result<CoreEquilibrium, PlaceError>, Option<State>) {
    let mut reached = None;
    let r = Setting::new(dem, tv, p)
        .and_then(|at| solve_at(dem, tv, &at, warm, &mut reached).map(|(eq, _)| eq));
    (r, reached)
}

/// The core's equilibrium at `at` (on the fitted plane where the terrain
/// is planar, else on the terrain) and, when asked, its measures.
fn solve_at(
    dem: &Dem,
    tv: &TerrainVehicle,
    at: &Setting,
    warm: Option<&State>,
    reached: &mut Option<State>,
) -> Result<(CoreEquilibrium, ModeMeasures), PlaceError> {
    if at.planar() {
        on_core(tv, &at.plane.ground(), at, warm, reached)
    } else {
        on_core(tv, &TerrainGround::new(dem, at.site), at, warm, reached)
    }
}

fn on_core<G: Ground>(
    tv: &TerrainVehicle,
    ground: &G,
    at: &Setting,
    warm: Option<&State>,
    reached: &mut Option<State>,
) -> Result<(CoreEquilibrium, ModeMeasures), PlaceError> {
    let model = tv.evaluator.model();
    let solver = Solver::new(model, ground);
    // The rear axle centre held on the plane's normal through its point
    // at the site, the heading in the plane, where the ground is a plane
    // (the problem of `tilt` and the evaluator, turned into the plane's
    // frame); on uneven ground on the vertical through the site, the
    // heading seen from above (the site is a point of the map).
    let hold = if ground.plane().is_some() {
        Hold {
            site_m: at.frame.origin_m,
            up: at.frame.axes.z_axis,
            heading: at.frame.axes.x_axis,
        }
    } else {
        let x = at.frame.axes.x_axis;
        Hold {
            site_m: DVec3::ZERO,
            up: DVec3::Z,
            heading: DVec3::new(x.x, x.y, 0.0).normalize(),
        }
    };
    // A warm start: the neighbour's pose relative to its fitted frame, in
    // this one's, settled by the tyres alone (one search instead of the
    // placement's two); where that finds nothing, the cold start.
    let warmed = warm.and_then(|w| {
        let mut state = State::REFERENCE.at(at.frame.from_relative(&w.config));
        solver.solve(&mut state, at.g).ok().map(|eq| (eq, state))
    });
    let (eq, state) = match warmed {
        Some(done) => done,
        None => {
            let mut state = set_down(tv, ground, &at.frame);
            let eq = solver
                .place_touching(&hold, &mut state, at.g)
                .map_err(|e| match e {
                    EquilibriumError::NoNeighbour { rolls_away, .. } => {
                        PlaceError::NoEquilibrium { rolls_away }
                    }
                    EquilibriumError::Gravity => PlaceError::Gravity,
                    EquilibriumError::OffGround => PlaceError::NoGround,
                })?;
            (eq, state)
        }
    };
    // What the next placement starts from: the pose relative to the
    // fitted frame, the tyres' grips taking hold afresh (a grip's stretch
    // at one site means nothing at another).
    *reached = Some(State::REFERENCE.at(at.frame.relative(&state.config)));
    let rigidity = solver.rigidity();
    if tv.held && held_there(model, ground, rigidity, &eq, at.g) {
        return Err(PlaceError::HeldByFriction);
    }
    let m = Modes::new(model, &eq, at.g).measures();
    Ok((
        CoreEquilibrium {
            equilibrium: eq,
            gravity_m_s2: at.g,
            rigidity,
        },
        m,
    ))
}

fn place_inner(
    dem: &Dem,
    tv: &TerrainVehicle,
    p: &Placement,
    with_loads: bool,
    warm: Option<&State>,
    reached: &mut Option<State>,
) -> Result<Standing, PlaceError> {
    let at = Setting::new(dem, tv, p)?;
    let along = at.frame.axes.x_axis;
    let left = at.frame.axes.y_axis;
    let slope_along_rad = (along.z / along.truncate().length()).atan();
    let cross_slope_rad = (left.z / left.truncate().length()).atan();
    let slope_rad = at.plane.gradient.length().atan();
    let ev = &tv.evaluator;
    let model = ev.model();
    let attitude = |r: DMat3| {
        let (x, y, z) = (r.x_axis, r.y_axis, r.z_axis);
        ((y.z).atan2(z.z), (-x.z).clamp(-1.0, 1.0).asin())
    };
    let g_local = at.g_local;
    if ev.rigid_support().is_some() && at.planar() {
        // A rigid body on rigid contacts on a plane: the closed forms,
        // under the gravity in the plane's frame.
        let st = ev.evaluate(g_local).map_err(|e| match e {
            StabilityError::NoEquilibrium { rolls_away } => {
                PlaceError::NoEquilibrium { rolls_away }
            }
            StabilityError::HeldByFriction => PlaceError::HeldByFriction,
            StabilityError::GravityNotIntoGround { .. } => PlaceError::Gravity,
            _ => PlaceError::NoMode("lateral or longitudinal"),
        })?;
        let (roll_rad, pitch_rad) = attitude(at.frame.axes);
        let loads = if with_loads {
            rigid_loads(ev.stance(), model.mass_kg(), g_local)
                .ok()
                .map(|r| {
                    let x = ev.stance().longitudinal;
                    let wheels = [model.tyres()[0].wheels, model.tyres()[2].wheels];
                    WheelLoads::rigid(
                        &r,
                        wheels,
                        DVec3::new(x.x, x.y, 0.0),
                        model.mass_kg(),
                        g_local,
                    )
                })
        } else {
            None
        };
        return Ok(Standing {
            slope_along_rad,
            cross_slope_rad,
            slope_rad,
            roughness_m: at.plane.residual_m,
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
    let (core, m) = solve_at(dem, tv, &at, warm, reached)?;
    let eq = &core.equilibrium;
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
        roughness_m: at.plane.residual_m,
        roll_rad,
        pitch_rad,
        joint_rad: eq.joint_rad,
        si_roll: roll.si,
        si_pitch: pitch.si,
        roll_margin_rad: m.roll_margin_rad,
        pitch_margin_rad: m.pitch_margin_rad,
        roll_side: roll.side,
        pitch_side: pitch.side,
        loads: with_loads.then(|| WheelLoads::of(model, eq, at.g)),
        method: Method::Core,
    })
}

/// The vehicle set down with its rim on the fitted plane and moved along
/// the vertical until the highest ground under a contact end just
/// touches it: no spring starts compressed beyond its static load. On a
/// plane that is the rim on the plane; on twisted ground the fitted plane
/// alone would start two diagonal tyres deep in the ground (4 cm under a
/// rigid tractor on 16 cm of twist) and the core's search does not
/// recover from that (`tests/all/core_defects.rs`).
fn set_down<G: Ground>(tv: &TerrainVehicle, ground: &G, frame: &LocalFrame) -> State {
    let lift = tv
        .footprint
        .iter()
        .filter_map(|q| {
            let w = frame.origin_m + frame.axes * DVec3::new(q.x, q.y, 0.0);
            ground.height_m(w.truncate()).map(|h| h - w.z)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let lift = if lift.is_finite() { lift } else { 0.0 };
    State::REFERENCE.at(tipover::mechanics::Config {
        position_m: frame.origin_m + DVec3::Z * lift,
        rotation: frame.axes,
        joint_rad: 0.0,
    })
}

/// True when a joint that friction can hold carries a moment at `eq`.
fn held_there<G: Ground>(
    model: &tipover::mechanics::Model,
    ground: &G,
    rigidity: Rigidity,
    eq: &Equilibrium,
    g: DVec3,
) -> bool {
    let w = model.mass_kg() * g.length();
    joint_moment_nm(model, ground, rigidity, eq, g)
        .is_some_and(|m| m.abs() > 1e-6 * w * model.length_m())
}
