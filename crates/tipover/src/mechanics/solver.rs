//! The equilibrium (MODEL section 10): for an effective gravity, the pose
//! of every body, the joint angle and every contact's load and force.
//!
//! The configuration moves only as the tangential conditions of the loaded
//! tyres and the joint's stops let it (their rows' null space); in those
//! motions the generalised force of the weight and the tyres' springs must
//! vanish, and whatever the conditions hold is their reaction. Newton's
//! method on that reduced force, with its exact derivative (the energy's
//! stiffness and the reactions' own), converges in a few steps; where the
//! reduced stiffness is not positive definite (past a lift, near a tip) the
//! step is the modified Cholesky one, which goes down in energy; a line
//! search on the energy and a trust region keep every step sound. A search
//! that runs off (a body turned by more than [`MAX_EXCURSION_RAD`], the
//! vehicle carried more than [`MAX_TRAVEL`] of its length) has found no
//! neighbouring equilibrium: the vehicle tips over or rolls away.
//!
//! The set of tyres that hold tangentially is the set that carries load: a
//! search keeps its set; a tyre that ends it lifted lets go, one that ends
//! it pressing takes hold, and the search goes on from there.
//!
//! [`Solver::place`] first holds the vehicle where it is asked to be (its
//! rear axle centre on a line, its heading seen along that line) instead
//! of by the tyres: those conditions are of positions, so the pose it
//! finds does not depend on where the search started; then the tyres' own
//! conditions take over for the last, small correction.

use glam::{DMat3, DVec3};

use super::config::{angle_between, Config};
use super::constraints::{
    add_force_jacobian, grips, grips_of, joint_row, Conditions, Grip, Source, GRIPS,
};
use super::energy::{evaluate, EnergyError, Eval};
use super::linalg::{
    dot, eigen_sym, eigenvalues_sym, is_positive_definite, lowest_eigenvalue, lu_solve, mul,
    shifted_cholesky_solve, smallest_eigen, split, weighted_multipliers, Mat7, Vec7, MAX_ROWS,
    ZERO7, ZERO77,
};
use super::model::{Model, Rigidity, Wheels};
use crate::ground::Ground;

/// Where the vehicle is and what holds it: what carries from one solve to
/// the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// The pose.
    pub config: Config,
    /// Which contact ends hold tangentially (those that bore).
    pub(crate) active: [[bool; 2]; 4],
    /// How far each grip has given since it took hold, m (slots as
    /// [`GRIPS`]).
    pub(crate) slip_m: [f64; GRIPS],
    /// -1 or +1 when the joint rests on its stop that way, else 0.
    pub(crate) stop: i8,
}

impl State {
    /// The reference configuration, every tyre down and holding: the
    /// equilibrium on level ground.
    pub const REFERENCE: State = State {
        config: Config::REFERENCE,
        active: [[true; 2]; 4],
        slip_m: [0.0; GRIPS],
        stop: 0,
    };

    /// The same state at another pose.
    pub fn at(&self, config: Config) -> State {
        State { config, ..*self }
    }
}

/// An equilibrium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium {
    /// The state reached.
    pub state: State,
    /// Normal load on each tyre: its ground force's component along the
    /// ground's normal, N (rear left, rear right, front left, front right).
    pub loads_n: [f64; 4],
    /// The same per contact-segment end.
    pub end_loads_n: [[f64; 2]; 4],
    /// The whole force of the ground on each tyre, world, N.
    pub ground_force_n: [DVec3; 4],
    /// Its moment about the world's origin, N m: the spring's force at the
    /// centre of pressure (on curved ground with a couple of the
    /// penetration squared times the curvature), the grips' on the tread.
    pub ground_moment_nm: [DVec3; 4],
    /// Where each tyre's load acts (its centre of pressure), on the ground,
    /// world, m.
    pub centre_of_pressure_m: [DVec3; 4],
    /// Tangential part of each ground force, N (world).
    pub tangential_n: [DVec3; 4],
    /// Spring compression per end, m (negative when lifted).
    pub compression_m: [[f64; 2]; 4],
    /// The ground's normal under each end.
    pub end_normals: [[DVec3; 2]; 4],
    /// Each tyre's radial spring force (along the wheel's vertical axis), N.
    pub radial_n: [f64; 4],
    /// Which tyres carry no load.
    pub lifted: [bool; 4],
    /// Joint angle, rad (0 without a joint).
    pub joint_rad: f64,
    /// -1 or +1 when the joint rests on its stop that way, else 0.
    pub at_stop: i8,
    /// The moment the stop (or a held joint) exerts about the joint's
    /// axis on the front body, N m.
    pub joint_torque_nm: f64,
    /// System centre of gravity (liquid settled), world, m.
    pub cg_m: DVec3,
    /// Each body's centre of gravity (liquid settled), world, m.
    pub body_cg_m: [DVec3; 2],
    /// Each body's rotation.
    pub body_rotation: [DMat3; 2],
    /// The smallest eigenvalue of the reduced stiffness (the stiffness in
    /// the motions the conditions allow), over the weight times the
    /// vehicle's length: positive for a stable equilibrium, zero where the
    /// equilibrium is lost by a fold.
    pub stability: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

impl Equilibrium {
    /// Where tyre `i`'s contact end `e` is, world, m.
    pub fn end_m(&self, model: &Model, i: usize, e: usize) -> DVec3 {
        let t = &model.tyres[i];
        super::config::Frames::new(model, &self.state.config).world(t.body, t.ends_m[e])
    }

    /// World position of a model-frame point of body `body`.
    pub fn point_m(&self, model: &Model, body: usize, p: DVec3) -> DVec3 {
        super::config::Frames::new(model, &self.state.config).world(body, p)
    }
}

/// Why no equilibrium was found.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// The effective gravity is not finite or does not press into the ground.
    #[error("the effective gravity must be finite and press the vehicle onto the ground")]
    Gravity,
    /// A contact left the ground's extent (off a height field).
    #[error("a tyre is off the ground's extent (outside the height field)")]
    OffGround,
    /// No equilibrium near the start: the vehicle tips over (tyres lifting,
    /// bodies turning) or rolls away (carried off with its tyres loaded).
    #[error("no equilibrium near the start: the vehicle {}", if *.rolls_away { "rolls away" } else { "tips over" })]
    NoNeighbour {
        /// True when it is carried off on loaded tyres rather than tipping.
        rolls_away: bool,
        /// How far each body turned from the start before the search stopped, rad.
        turned_rad: [f64; 2],
    },
}

/// A body turned this far from the start has left the equilibrium it
/// started near, rad (a fall onto a stop turns less).
pub const MAX_EXCURSION_RAD: f64 = 0.6;
/// The vehicle carried this far (in its own lengths) has rolled away.
pub const MAX_TRAVEL: f64 = 1.0;
/// Converged when the reduced force is below this fraction of the weight
/// (moments over the vehicle's length).
pub const FORCE_TOL: f64 = 1e-9;
/// A search whose force no longer falls and is below this fraction of the
/// weight has reached rounding: converged.
const ROUNDING_TOL: f64 = 1e-7;
/// Steps of the gravity's turn from a placement's down where a placement
/// from its start finds no equilibrium ([`Solver::place`]).
const RAMP_STEPS: usize = 8;
/// Newton iterations before the search gives up.
const MAX_ITERATIONS: usize = 200;
/// Times the holding set may change in one search.
const MAX_PASSES: usize = 12;
/// The largest step: a rotation, rad, or a translation, in vehicle lengths.
const TRUST: f64 = 0.1;
/// A jump that turns the vehicle by less than this many radians per vehicle
/// length it moves is rolling away, not tipping.
pub(crate) const ROLL_TURN: f64 = 0.2;

/// A reduced stiffness within this fraction of the weight over the length
/// (N/m in scaled coordinates) is neutral, neither stable nor unstable: a
/// motion the vehicle makes freely, as rolling wheels broadside to the fall
/// line roll either way. The lateral grips' give (a spring, where the
/// physics has a rigid grip) couples such a motion to the forces the grips
/// carry, which turn with the wheels: a stiffness of -give W / l sin^2 of
/// the tilt at most, an artefact of the give, which this bound (ten times
/// it) keeps from reading as a fall.
const NEUTRAL: f64 = 10.0 * super::constraints::LATERAL_GIVE;

/// The force along the neutral motions of the reduced stiffness `sym` (the
/// first `k` rows), within [`NEUTRAL`] of the weight (`w`) over the length
/// (`l`) each, dropped from `r` where it is within [`NEUTRAL`] of the
/// weight, and those motions' stiffness (in `sym` and `kr`) set to the
/// neutral bound: a step then leaves them alone.
fn drop_neutral(sym: &mut Mat7, kr: &mut Mat7, r: &mut Vec7, k: usize, w: f64, l: f64) {
    let (vals, vecs) = eigen_sym(sym, k);
    for (lam, v) in vals[..k].iter().zip(&vecs[..k]) {
        if lam.abs() >= NEUTRAL * w / l {
            continue;
        }
        let f = dot(v, r);
        if f.abs() >= NEUTRAL * w {
            continue;
        }
        let shift = NEUTRAL * w / l - lam;
        for a in 0..k {
            r[a] -= f * v[a];
            for b in 0..k {
                sym[a][b] += shift * v[a] * v[b];
                kr[a][b] += shift * v[a] * v[b];
            }
        }
    }
}

/// The smallest non-neutral eigenvalue of the reduced stiffness `sym` (the
/// first `k` rows) over the weight `w`, 1/m; infinite when none is. Only a
/// vehicle on free-rolling wheels has neutral motions (`neutral`).
fn stability_of(sym: &Mat7, k: usize, w: f64, l: f64, neutral: bool) -> f64 {
    if k == 0 {
        return f64::INFINITY;
    }
    if !neutral {
        return lowest_eigenvalue(sym, k) / w;
    }
    eigenvalues_sym(sym, k)[..k]
        .iter()
        .copied()
        .find(|x| x.abs() > NEUTRAL * w / l)
        .map_or(f64::INFINITY, |x| x / w)
}

/// Where [`Solver::place`] holds the vehicle while it settles: its rear
/// axle centre (the model frame's origin) on the line through `site_m`
/// along `up`, and its x axis, seen along `up`, at `heading` (a unit
/// vector perpendicular to `up`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// A point of the line, world, m.
    pub site_m: DVec3,
    /// The line's direction (unit): the ground's normal on a plane, the
    /// vertical on terrain.
    pub up: DVec3,
    /// The heading, a unit vector perpendicular to `up`.
    pub heading: DVec3,
}

/// The equilibrium solver for a model on a ground.
#[derive(Debug)]
pub struct Solver<'a, G: ?Sized> {
    pub(crate) model: &'a Model,
    pub(crate) ground: &'a G,
    pub(crate) rigidity: Rigidity,
    held_joint_rad: Option<f64>,
    braked: bool,
    /// Every wheel rolling: the vehicle may have a neutral motion.
    free_rolling: bool,
    excursion_rad: f64,
    travel: f64,
    tol: f64,
    max_iterations: usize,
}

// By hand: a derive would ask the ground to be `Clone`.
impl<G: ?Sized> Clone for Solver<'_, G> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<G: ?Sized> Copy for Solver<'_, G> {}

/// How a search is held.
#[derive(Clone, Copy)]
enum Hold<'p> {
    /// By the tyres' tangential conditions.
    Tyres,
    /// By a placement's conditions.
    Placed(&'p Placement),
}

/// A converged search.
struct Converged {
    ev: Eval,
    conds: Conditions,
    lambda: [f64; MAX_ROWS],
    grips: [Option<Grip>; GRIPS],
    stability: f64,
    iterations: usize,
}

impl<'a, G: Ground + ?Sized> Solver<'a, G> {
    /// A solver for `model` on `ground`: rigid contacts near-rigid on a
    /// plane, the stiff default elsewhere.
    pub fn new(model: &'a Model, ground: &'a G) -> Self {
        Self {
            model,
            ground,
            rigidity: if ground.plane().is_some() {
                Rigidity::Plane
            } else {
                Rigidity::Uneven
            },
            held_joint_rad: None,
            braked: false,
            free_rolling: model.tyres.iter().all(|t| t.wheels == Wheels::Rolling),
            excursion_rad: MAX_EXCURSION_RAD,
            travel: MAX_TRAVEL,
            tol: FORCE_TOL,
            max_iterations: MAX_ITERATIONS,
        }
    }

    /// The same solver giving up sooner: a body turned by more than
    /// `excursion_rad` or the vehicle carried by `travel` of its length has
    /// left the equilibrium it started near.
    pub fn with_limits(mut self, excursion_rad: f64, travel: f64) -> Self {
        self.excursion_rad = excursion_rad.min(MAX_EXCURSION_RAD);
        self.travel = travel.min(MAX_TRAVEL);
        self
    }

    /// The same solver giving up after `n` Newton iterations: a step of a
    /// continuation from a near equilibrium, predicted, needs a few; one
    /// that needs many has no neighbour to find.
    pub(crate) fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n.min(MAX_ITERATIONS);
        self
    }

    /// The same solver with its force tolerance `factor` times the default
    /// (for tests that the answers do not depend on it).
    pub fn with_tolerance_factor(mut self, factor: f64) -> Self {
        self.tol = FORCE_TOL * factor;
        self
    }

    /// The same solver with the joint held at `q` rad: a mechanism led
    /// through its path step by step.
    pub(crate) fn with_joint_held(mut self, q: Option<f64>) -> Self {
        self.held_joint_rad = q;
        self
    }

    /// The same solver with every wheel held as if braked.
    pub fn braked(mut self) -> Self {
        self.braked = true;
        self.free_rolling = false;
        self
    }

    /// The model.
    pub fn model(&self) -> &Model {
        self.model
    }

    /// How stiff its rigid contacts are.
    pub fn rigidity(&self) -> Rigidity {
        self.rigidity
    }

    fn weight_n(&self, g: DVec3) -> f64 {
        self.model.mass_kg * g.length()
    }

    /// The energy at `config` under `g`, J (for tests that perturb an
    /// equilibrium).
    pub fn energy_j(&self, config: &Config, g: DVec3) -> Option<f64> {
        evaluate(self.model, self.ground, self.rigidity, config, g)
            .ok()
            .map(|e| e.energy_j)
    }

    /// The energy at `state` moved by `d` (as [`Config::moved`]) together
    /// with the tyres' grips, springs stretched by the move: the quantity
    /// each search descends, J. An equilibrium is its minimum (for tests
    /// that perturb an equilibrium).
    pub fn merit_j(&self, state: &State, d: [f64; 7], g: DVec3) -> Option<f64> {
        let ev = self.eval(&state.config, g).ok()?;
        let grips = self.grips_at(&ev, state);
        let e = self.energy_j(&state.config.moved(d), g)?;
        let springs: f64 = grips
            .iter()
            .zip(state.slip_m)
            .filter_map(|(gr, s)| {
                gr.as_ref().map(|gr| {
                    let x = s + dot(&gr.row, &d);
                    0.5 * gr.k * x * x
                })
            })
            .sum();
        Some(e + springs)
    }

    /// The equilibrium under `g` reached from `state` under the tyres'
    /// conditions; `state` is left where the search stopped.
    pub fn solve(&self, state: &mut State, g: DVec3) -> Result<Equilibrium, EquilibriumError> {
        self.check_gravity(g)?;
        let start = state.config;
        self.search(state, g, Hold::Tyres, &start)
    }

    /// The vehicle settled at `placement` under `g` from `state`: held
    /// there while it settles, then by its tyres (see the module's notes).
    /// Where that finds nothing, the same with the gravity turned from the
    /// placement's down to `g` in steps; `state` is left at the answer, or
    /// at its start where there is none.
    pub fn place(
        &self,
        placement: &Placement,
        state: &mut State,
        g: DVec3,
    ) -> Result<Equilibrium, EquilibriumError> {
        self.place_with(placement, state, g, true)
    }

    /// [`Self::place`] from `state`, a pose where the vehicle just touches
    /// the ground (lowered onto it): the grips take hold there rather than
    /// on the plane fitted under the contacts, which on twisted ground has
    /// two diagonal tyres deep in it.
    pub fn place_touching(
        &self,
        placement: &Placement,
        state: &mut State,
        g: DVec3,
    ) -> Result<Equilibrium, EquilibriumError> {
        self.place_with(placement, state, g, false)
    }

    fn place_with(
        &self,
        placement: &Placement,
        state: &mut State,
        g: DVec3,
        at_reference: bool,
    ) -> Result<Equilibrium, EquilibriumError> {
        self.check_gravity(g)?;
        let start = *state;
        let direct = self.place_directly(placement, state, g, at_reference);
        if direct.is_ok() {
            return direct;
        }
        // Where Newton's search from the start finds nothing (a start just
        // past a wheel's lift, say), the gravity turned in steps from the
        // placement's down to `g`, each placement from the last one's pose.
        let down = -placement.up * g.length();
        let Some(axis) = down.cross(g).try_normalize() else {
            *state = start;
            return direct;
        };
        let angle = down.angle_between(g);
        *state = start;
        let mut last = direct;
        for k in 1..=RAMP_STEPS {
            let turn = glam::DQuat::from_axis_angle(axis, angle * k as f64 / RAMP_STEPS as f64);
            last = self.place_directly(placement, state, turn * down, at_reference);
            if last.is_err() {
                *state = start;
                break;
            }
        }
        last
    }

    fn place_directly(
        &self,
        placement: &Placement,
        state: &mut State,
        g: DVec3,
        at_reference: bool,
    ) -> Result<Equilibrium, EquilibriumError> {
        self.seat(state, placement, g)?;
        if at_reference {
            self.take_hold_at_reference(state, placement, g)?;
        } else {
            state.slip_m = [0.0; GRIPS];
        }
        let start = state.config;
        self.search(state, g, Hold::Placed(placement), &start)?;
        // The tyres take hold where the placement left them: their grips
        // unstretched there, so that the answer does not depend on how the
        // placement shared the load with them.
        state.slip_m = [0.0; GRIPS];
        self.search(state, g, Hold::Tyres, &start)
    }

    /// The grips of a placement take hold where the vehicle set down at it
    /// would touch (the plane fitted under its contacts there), whatever the
    /// start (a neighbour's pose, warm): each grip starts stretched by its
    /// points' displacement from there, so that the placement's answer
    /// does not depend on where the search began.
    fn take_hold_at_reference(
        &self,
        state: &mut State,
        placement: &Placement,
        g: DVec3,
    ) -> Result<(), EquilibriumError> {
        let h = placement
            .heading
            .truncate()
            .try_normalize()
            .unwrap_or(glam::DVec2::X);
        let Some(reference) =
            super::placement::set_down_at(self.model, self.ground, placement.site_m.truncate(), h)
        else {
            state.slip_m = [0.0; GRIPS];
            return Ok(());
        };
        let ev = self.eval(&state.config, g)?;
        let now = super::config::Frames::new(self.model, &state.config);
        let then = super::config::Frames::new(self.model, &reference);
        let grips = self.grips_at(&ev, state);
        for (slot, gr) in grips.iter().enumerate() {
            state.slip_m[slot] = gr.as_ref().map_or(0.0, |gr| {
                gr.points()
                    .iter()
                    .map(|&(tyre, body, _, dir)| {
                        let c = self.model.tyres[tyre].centre_m();
                        dir.dot(now.world(body, c) - then.world(body, c))
                    })
                    .sum()
            });
        }
        Ok(())
    }

    /// Raise a start whose tyres press into the ground by more than twice
    /// their static compression (a neighbour's pose on steeper or rougher
    /// ground) along the placement's line until none does, so that Newton's
    /// method starts from forces of the weight's order.
    fn seat(
        &self,
        state: &mut State,
        placement: &Placement,
        g: DVec3,
    ) -> Result<(), EquilibriumError> {
        let ev = self.eval(&state.config, g)?;
        let mut over = 0.0f64;
        for (t, te) in self.model.tyres.iter().zip(&ev.tyres) {
            let c0 = t.static_load_n(self.rigidity) / t.stiffness_n_m(self.rigidity);
            for e in &te.ends {
                over = over.max(e.c - 2.0 * c0);
            }
        }
        if over > 0.0 {
            state.config.position_m += placement.up * over;
        }
        Ok(())
    }

    fn check_gravity(&self, g: DVec3) -> Result<(), EquilibriumError> {
        if !(g.is_finite() && g.length() > 0.0) {
            return Err(EquilibriumError::Gravity);
        }
        let up = self
            .ground
            .plane()
            .map(|p| DVec3::new(-p.gradient.x, -p.gradient.y, 1.0).normalize())
            .unwrap_or(DVec3::Z);
        if !(g.dot(up) < 0.0) {
            return Err(EquilibriumError::Gravity);
        }
        Ok(())
    }

    fn eval(&self, c: &Config, g: DVec3) -> Result<Eval, EquilibriumError> {
        evaluate(self.model, self.ground, self.rigidity, c, g).map_err(|e| match e {
            EnergyError::OffGround => EquilibriumError::OffGround,
            // On its side: well past any tip.
            EnergyError::OnItsSide => EquilibriumError::NoNeighbour {
                rolls_away: false,
                turned_rad: [MAX_EXCURSION_RAD; 2],
            },
        })
    }

    /// The conditions in force at `ev` for `state`.
    fn conditions(&self, ev: &Eval, state: &State, hold: Hold<'_>) -> Conditions {
        let mut c = Conditions::EMPTY;
        let w = self.model.mass_kg * crate::STANDARD_GRAVITY_M_S2;
        if let Hold::Placed(p) = hold {
            place_rows(p, ev, &mut c);
        }
        if let Some(j) = &self.model.joint {
            let q = state.config.joint_rad;
            let target = match (self.held_joint_rad, state.stop, j.stop_rad) {
                (Some(h), _, _) => Some(h),
                (None, s, Some(stop)) if s != 0 => Some(stop * f64::from(s)),
                _ => None,
            };
            if let Some(t) = target {
                c.push(joint_row(), w, Source::Joint(q - t));
            }
        }
        c
    }

    /// Newton's search until converged, the holding set updated between
    /// passes.
    fn search(
        &self,
        state: &mut State,
        g: DVec3,
        hold: Hold<'_>,
        start: &Config,
    ) -> Result<Equilibrium, EquilibriumError> {
        let mut iterations = 0;
        let iterations = &mut iterations;
        for _ in 0..MAX_PASSES {
            let done = self.newton(state, g, hold, start, iterations)?;
            if !self.update_holding(state, &done) {
                return Ok(self.finish(state, &done));
            }
        }
        let turned = self.turned(start, &state.config);
        Err(EquilibriumError::NoNeighbour {
            rolls_away: false,
            turned_rad: turned,
        })
    }

    /// Ends that lifted let go, pressing ones take hold; the joint comes
    /// onto its stop or off it. True if anything changed.
    fn update_holding(&self, state: &mut State, done: &Converged) -> bool {
        let mut changed = false;
        for i in 0..4 {
            for e in 0..2 {
                let bears = done.ev.tyres[i].ends[e].c > 0.0;
                if state.active[i][e] != bears {
                    state.active[i][e] = bears;
                    changed = true;
                }
            }
            if !(state.active[i][0] || state.active[i][1]) {
                // A tyre that lifted lets go: it takes hold afresh where it
                // comes down.
                for k in grips_of(i) {
                    state.slip_m[k] = 0.0;
                }
            }
        }
        let Some(j) = &self.model.joint else {
            return changed;
        };
        if self.held_joint_rad.is_some() {
            return changed;
        }
        let Some(stop) = j.stop_rad else {
            return changed;
        };
        let q = state.config.joint_rad;
        if state.stop == 0 {
            if q.abs() > stop {
                // Onto the stop: its condition brings the joint there.
                state.stop = if q > 0.0 { 1 } else { -1 };
                changed = true;
            }
        } else {
            // The stop pushes back (its torque against the side it holds);
            // one that would pull lets go.
            let torque = joint_torque(done);
            if torque * f64::from(state.stop) > 0.0 {
                state.stop = 0;
                changed = true;
            }
        }
        changed
    }

    /// The grips in force at `ev`. They hold while a placement does too:
    /// a placement's line and heading alone leave the vehicle free to swing
    /// sideways about them (a free axle's end slides downhill).
    fn grips_at(&self, ev: &Eval, state: &State) -> [Option<Grip>; GRIPS] {
        grips(self.model, ev, &state.active, self.rigidity, self.braked)
    }

    /// Newton's method with the holding set fixed.
    fn newton(
        &self,
        state: &mut State,
        g: DVec3,
        hold: Hold<'_>,
        start: &Config,
        iterations: &mut usize,
    ) -> Result<Converged, EquilibriumError> {
        let model = self.model;
        let n = model.dof();
        let l = model.length_m;
        let w = self.weight_n(g);
        let mut ev = self.eval(&state.config, g)?;
        let mut best = (f64::INFINITY, 0usize);
        loop {
            let conds = self.conditions(&ev, state, hold);
            // In scaled coordinates (rotations times the length): units of
            // force throughout.
            let sc = scale(l);
            let rows: [Vec7; MAX_ROWS] = core::array::from_fn(|k| {
                if k < conds.rows.len() {
                    let r = conds.rows.as_slice()[k];
                    core::array::from_fn(|i| r[i] / sc[i])
                } else {
                    ZERO7
                }
            });
            let nr = conds.rows.len();
            let sp = split(&rows[..nr], n);
            // The tyres' grips: stiff springs on the motion of their
            // contacts (their forces -k d), turning with the bodies.
            let lat = self.grips_at(&ev, state);
            let mut grad_t = ev.grad;
            let mut kt = ev.stiffness;
            let mut geo = ZERO77;
            for (slot, gr) in lat.iter().enumerate() {
                let Some(gr) = gr else { continue };
                let d = state.slip_m[slot];
                for &(_, body, at, dir) in gr.points() {
                    let pk = ev.frames.point_at(body, at);
                    add_force_jacobian(&mut geo, &ev.frames, &pk, dir * (-gr.k * d), true);
                }
                for a in 0..n {
                    let ka = gr.k * gr.row[a];
                    grad_t[a] += ka * d;
                    for b in 0..n {
                        kt[a][b] += ka * gr.row[b];
                    }
                }
            }
            for a in 0..n {
                for b in 0..n {
                    kt[a][b] -= geo[a][b];
                }
            }
            let grad_s: Vec7 = core::array::from_fn(|i| grad_t[i] / sc[i]);
            let lambda = if nr == 0 {
                [0.0; MAX_ROWS]
            } else {
                weighted_multipliers(&rows[..nr], &conds.weight[..nr], &grad_s, n)
            };
            // The unbalanced force in the allowed motions, and for a
            // placement the conditions' values to drive to zero.
            let k = sp.nullity;
            let mut r = ZERO7;
            if nr == 0 {
                for a in 0..k {
                    r[a] = -grad_s[a];
                }
            } else {
                for a in 0..k {
                    r[a] = -dot(&sp.null[a], &grad_s);
                }
            }
            let drift = place_drift(&conds);
            // The tangent stiffness: the energy's and the grips' (the
            // conditions of positions are fixed rows: no reaction term).
            for i in 0..n {
                for j in 0..n {
                    kt[i][j] /= sc[i] * sc[j];
                }
            }
            // In the allowed motions (all of them without conditions).
            let mut kr: Mat7 = if nr == 0 { kt } else { ZERO77 };
            if nr > 0 {
                for a in 0..k {
                    let kn = mul(&kt, &sp.null[a], n);
                    for b in 0..k {
                        kr[b][a] = dot(&sp.null[b], &kn);
                    }
                }
            }
            let mut sym = kr;
            for a in 0..k {
                for b in 0..k {
                    sym[a][b] = 0.5 * (kr[a][b] + kr[b][a]);
                }
            }
            // Every wheel rolling: a motion may be neutral (broadside, the
            // rolling itself). Where the force along it is within the
            // grips' resolution it is not taken (its stiffness and force
            // are the give's artefacts and rounding, the step along it
            // arbitrary): the force is dropped from it and it gets the
            // neutral stiffness. A larger one carries the vehicle off.
            // Free to roll: every wheel rolling, or no grip along a heading
            // holds (no braked tyre bears, no differential has both wheels
            // down: broadside on the downhill wheels alone).
            let free_rolling = self.free_rolling || lat[4..].iter().all(Option::is_none);
            let unshifted = sym;
            if free_rolling {
                drop_neutral(&mut sym, &mut kr, &mut r, k, w, l);
            }
            let rmax = r[..k].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if rmax < self.tol * w && drift < 1e-12 * l {
                let stability = stability_of(&unshifted, k, w, l, free_rolling);
                return Ok(Converged {
                    ev,
                    conds,
                    lambda,
                    grips: lat,
                    stability: if k == 0 { f64::INFINITY } else { stability },
                    iterations: *iterations,
                });
            }
            *iterations += 1;
            if *iterations > self.max_iterations {
                return Err(self.ran_off(state, start));
            }
            if rmax < 0.5 * best.0 {
                best = (rmax, *iterations);
            } else if *iterations - best.1 > 20 {
                if rmax < ROUNDING_TOL * w {
                    let stability = stability_of(&unshifted, k, w, l, free_rolling);
                    return Ok(Converged {
                        ev,
                        conds,
                        lambda,
                        grips: lat,
                        stability,
                        iterations: *iterations,
                    });
                }
                return Err(self.ran_off(state, start));
            }
            // Conditions of positions (a placement, a held joint) not yet
            // met: the least step onto them, and with it the Newton step of
            // the other motions for the forces that step brings (a joint
            // led on by half a degree presses one front tyre into the
            // ground: the body follows), taken whole.
            if drift > 1e-12 * l {
                let mut step = ZERO7;
                add_drift_correction(&mut step, &rows[..nr], &conds, &sp, n);
                let kd = mul(&kt, &step, n);
                let mut r2 = r;
                for a in 0..k {
                    r2[a] -= dot(&sp.null[a], &kd);
                }
                let y = if is_positive_definite(&sym, k) {
                    lu_solve(&kr, &r2, k).unwrap_or(ZERO7)
                } else {
                    shifted_cholesky_solve(&sym, &r2, k).0
                };
                for a in 0..k {
                    for i in 0..n {
                        step[i] += y[a] * sp.null[a][i];
                    }
                }
                let norm = libm::sqrt(dot(&step, &step));
                if norm > TRUST * l {
                    for x in step.iter_mut() {
                        *x *= TRUST * l / norm;
                    }
                }
                let raw: Vec7 = core::array::from_fn(|i| step[i] / sc[i]);
                let trial = state.config.stepped(&raw, model.joint.is_some());
                ev = self.eval(&trial, g)?;
                for (slot, gr) in lat.iter().enumerate() {
                    if let Some(gr) = gr {
                        state.slip_m[slot] += dot(&gr.row, &raw);
                    }
                }
                state.config = trial;
                continue;
            }
            // Newton where the reduced stiffness is positive definite, the
            // modified Cholesky step (down in energy) otherwise.
            let y = if is_positive_definite(&sym, k) {
                match lu_solve(&kr, &r, k) {
                    Some(y) if dot(&y, &r) > 0.0 => y,
                    _ => shifted_cholesky_solve(&sym, &r, k).0,
                }
            } else {
                // Off a saddle: the modified Cholesky step, and along the
                // direction of most negative curvature (down in energy) as
                // far as the trust region lets it go.
                let (mut y, _) = shifted_cholesky_solve(&sym, &r, k);
                let (lowest, v) = smallest_eigen(&sym, k);
                if lowest < -NEUTRAL * w / l {
                    let sign = if dot(&v, &r) >= 0.0 { 1.0 } else { -1.0 };
                    for a in 0..k {
                        y[a] += sign * TRUST * l * v[a];
                    }
                }
                y
            };
            let mut step = ZERO7;
            for a in 0..k {
                for i in 0..n {
                    step[i] += y[a] * sp.null[a][i];
                }
            }
            let norm = libm::sqrt(dot(&step, &step));
            let limit = TRUST * l;
            if norm > limit {
                for x in step.iter_mut() {
                    *x *= limit / norm;
                }
            }
            let mut raw: Vec7 = core::array::from_fn(|i| step[i] / sc[i]);
            let slope = dot(&grad_t, &raw);
            let curvature = dot(&step, &mul(&kt, &step, n));
            let t = kink_fraction(model, self.rigidity, &ev, &raw, slope, curvature);
            if t < 1.0 {
                for x in raw.iter_mut() {
                    *x *= t;
                }
            }
            ev = self.line_search(state, g, &ev, &lat, raw, slope * t)?;
            // A tyre that came down without holding: the pass ends so that
            // it takes hold (a contact that touches grips).
            if (0..4).any(|i| {
                !(state.active[i][0] || state.active[i][1]) && ev.tyres[i].law.load_n() > 0.0
            }) {
                let neg: Vec7 = core::array::from_fn(|i| ev.grad[i] / sc[i]);
                let conds = self.conditions(&ev, state, hold);
                let lambda = weighted_multipliers(
                    conds.rows.as_slice(),
                    &conds.weight[..conds.rows.len()],
                    &neg,
                    n,
                );
                let grips = self.grips_at(&ev, state);
                return Ok(Converged {
                    ev,
                    conds,
                    lambda,
                    grips,
                    stability: f64::NAN,
                    iterations: *iterations,
                });
            }
            let turned = self.turned(start, &state.config);
            let travel = (state.config.position_m - start.position_m).length() / l;
            if turned[0] > self.excursion_rad
                || turned[1] > self.excursion_rad
                || travel > self.travel
            {
                return Err(self.ran_off(state, start));
            }
        }
    }

    /// Backtracking along `step` (raw coordinates) from `state`: the first
    /// of the halvings whose energy falls enough (or, near the minimum,
    /// whose force falls within rounding). Moves `state`.
    fn line_search(
        &self,
        state: &mut State,
        g: DVec3,
        ev: &Eval,
        lat: &[Option<Grip>; GRIPS],
        mut step: Vec7,
        slope: f64,
    ) -> Result<Eval, EquilibriumError> {
        let joint = self.model.joint.is_some();
        let scale_j = self.weight_n(g) * self.model.length_m;
        // The merit: the energy and the grips' springs.
        let given = |step: &Vec7| -> [f64; GRIPS] {
            core::array::from_fn(|i| match &lat[i] {
                Some(gr) => state.slip_m[i] + dot(&gr.row, step),
                None => 0.0,
            })
        };
        let springs = |d: &[f64; GRIPS]| -> f64 {
            lat.iter()
                .zip(d)
                .map(|(gr, d)| gr.as_ref().map_or(0.0, |gr| 0.5 * gr.k * d * d))
                .sum()
        };
        let merit0 = ev.energy_j + springs(&state.slip_m);
        let mut last = None;
        let mut t = 1.0;
        for _ in 0..40 {
            let trial = state.config.stepped(&step, joint);
            match self.eval(&trial, g) {
                Ok(e2) => {
                    let d = given(&step);
                    let merit = e2.energy_j + springs(&d);
                    let slack = 1e-12 * scale_j + 4.0 * f64::EPSILON * merit0.abs();
                    if merit <= merit0 + 1e-4 * t * slope.min(0.0) + slack {
                        state.config = trial;
                        state.slip_m = d;
                        return Ok(e2);
                    }
                    last = Some((trial, e2, d));
                }
                Err(EquilibriumError::OffGround) => return Err(EquilibriumError::OffGround),
                Err(_) => {}
            }
            for x in step.iter_mut() {
                *x *= 0.5;
            }
            t *= 0.5;
        }
        // Rounding hides the descent: take the shortest trial.
        match last {
            Some((c, e, d)) => {
                state.config = c;
                state.slip_m = d;
                Ok(e)
            }
            None => Err(EquilibriumError::NoNeighbour {
                rolls_away: false,
                turned_rad: [0.0; 2],
            }),
        }
    }

    fn turned(&self, a: &Config, b: &Config) -> [f64; 2] {
        let r = |c: &Config| {
            let f = super::config::Frames::new(self.model, c);
            f.rot
        };
        let (ra, rb) = (r(a), r(b));
        [angle_between(ra[0], rb[0]), angle_between(ra[1], rb[1])]
    }

    /// The failure of a search that ran off from `start` to `state`.
    fn ran_off(&self, state: &State, start: &Config) -> EquilibriumError {
        let travel = (state.config.position_m - start.position_m).length() / self.model.length_m;
        let turned_rad = self.turned(start, &state.config);
        let turned = turned_rad[0].max(turned_rad[1]);
        EquilibriumError::NoNeighbour {
            rolls_away: travel > 1e-6 && turned < ROLL_TURN * travel,
            turned_rad,
        }
    }

    /// The equilibrium's report from a converged search.
    fn finish(&self, state: &State, done: &Converged) -> Equilibrium {
        let model = self.model;
        let ev = &done.ev;
        // Each tyre's ground force: its spring's (along the ground's
        // normals) and its grips'.
        let mut force: [DVec3; 4] = core::array::from_fn(|i| ev.tyres[i].normal_force_n());
        let mut moment: [DVec3; 4] = core::array::from_fn(|i| ev.tyres[i].normal_moment_nm());
        let mut joint_torque_nm = 0.0;
        for (k, src) in done.conds.source[..done.conds.rows.len()]
            .iter()
            .enumerate()
        {
            if let Source::Joint(_) = src {
                joint_torque_nm = done.lambda[k];
            }
        }
        for (slot, gr) in done.grips.iter().enumerate() {
            if let Some(gr) = gr {
                for &(tyre, _, at, dir) in gr.points() {
                    let f = dir * (-gr.k * state.slip_m[slot]);
                    force[tyre] += f;
                    moment[tyre] += at.cross(f);
                }
            }
        }
        let mut loads_n = [0.0; 4];
        let mut end_loads_n = [[0.0; 2]; 4];
        let mut tangential_n = [DVec3::ZERO; 4];
        let mut end_normals = [[DVec3::Z; 2]; 4];
        let mut compression_m = [[0.0; 2]; 4];
        let mut radial_n = [0.0; 4];
        let mut lifted = [true; 4];
        let mut cop = [DVec3::ZERO; 4];
        for i in 0..4 {
            let t = &ev.tyres[i];
            let f = t.law.force_n;
            let total = f[0] + f[1];
            let nrm = if total > 0.0 {
                (t.ends[0].n * f[0] + t.ends[1].n * f[1]).normalize()
            } else {
                (t.ends[0].n + t.ends[1].n).normalize()
            };
            loads_n[i] = force[i].dot(nrm);
            tangential_n[i] = force[i] - nrm * loads_n[i];
            for e in 0..2 {
                end_normals[i][e] = t.ends[e].n;
                compression_m[i][e] = t.ends[e].c;
                end_loads_n[i][e] = if total > 0.0 {
                    loads_n[i] * f[e] / total
                } else {
                    0.0
                };
            }
            radial_n[i] = total;
            lifted[i] = !(total > 0.0);
            cop[i] = t.centre_of_pressure_m();
        }
        let mut mass = 0.0;
        let mut first = DVec3::ZERO;
        for (b, body) in model.bodies().iter().enumerate() {
            let m = body.total_mass_kg();
            mass += m;
            first += ev.body_cg_m[b] * m;
        }
        Equilibrium {
            state: *state,
            loads_n,
            end_loads_n,
            ground_force_n: force,
            ground_moment_nm: moment,
            centre_of_pressure_m: cop,
            tangential_n,
            compression_m,
            end_normals,
            radial_n,
            lifted,
            joint_rad: if model.joint.is_some() {
                state.config.joint_rad
            } else {
                0.0
            },
            at_stop: state.stop,
            joint_torque_nm,
            cg_m: first / mass,
            body_cg_m: ev.body_cg_m,
            body_rotation: ev.frames.rot,
            stability: done.stability,
            iterations: done.iterations,
        }
    }
}

/// The joint's torque at a converged search: the multiplier of its row.
fn joint_torque(done: &Converged) -> f64 {
    done.conds.source[..done.conds.rows.len()]
        .iter()
        .zip(done.lambda)
        .find(|(s, _)| matches!(s, Source::Joint(_)))
        .map_or(0.0, |(_, l)| l)
}

/// Scale of each coordinate: 1 for translations, the length for rotations.
fn scale(l: f64) -> Vec7 {
    [1.0, 1.0, 1.0, l, l, l, l]
}

/// A placement's rows at `ev`: the rear axle centre's position across
/// `up` (two rows) and the heading seen along `up` (one), each with its
/// value.
fn place_rows(p: &Placement, ev: &Eval, out: &mut Conditions) {
    let f = &ev.frames;
    let e2 = p.up.cross(p.heading);
    let origin = f.point(0, DVec3::ZERO);
    let d = origin.p - p.site_m;
    for e in [p.heading, e2] {
        out.push(origin.along(e), 1.0, Source::Place(d.dot(e)));
    }
    // The heading: atan2(x . e2, x . heading) of the body's x axis.
    let x = f.rot[0].x_axis;
    let (u, v) = (x.dot(p.heading), x.dot(e2));
    let rho2 = u * u + v * v;
    let gdir = x.cross(e2 * u - p.heading * v) / rho2;
    let mut row = ZERO7;
    row[3] = gdir.x;
    row[4] = gdir.y;
    row[5] = gdir.z;
    out.push(row, 1.0, Source::Place(libm::atan2(v, u)));
}

/// How far the conditions of positions are from holding (m, or rad).
fn place_drift(c: &Conditions) -> f64 {
    c.source[..c.rows.len()]
        .iter()
        .map(|s| s.value().abs())
        .fold(0.0, f64::max)
}

/// Add to `step` (scaled) the least step that brings the conditions of
/// positions to hold and keeps the conditions of velocities (the tyres').
fn add_drift_correction(
    step: &mut Vec7,
    rows: &[Vec7],
    c: &Conditions,
    sp: &super::linalg::Split,
    n: usize,
) {
    // d = sum_a range_a alpha_a with rows . d = -value (least squares).
    let mut ata: Mat7 = ZERO77;
    let mut atb = ZERO7;
    for (k, s) in c.source[..c.rows.len()].iter().enumerate() {
        let m: Vec7 = core::array::from_fn(|a| {
            if a < sp.rank {
                dot(&rows[k], &sp.range[a])
            } else {
                0.0
            }
        });
        let target = -s.value();
        for a in 0..sp.rank {
            for b in 0..sp.rank {
                ata[a][b] += m[a] * m[b];
            }
            atb[a] += m[a] * target;
        }
    }
    if let Some(alpha) = lu_solve(&ata, &atb, sp.rank) {
        for a in 0..sp.rank {
            for i in 0..n {
                step[i] += alpha[a] * sp.range[a][i];
            }
        }
    }
}
/// Where along a Newton step `raw` (the energy's slope `slope` and
/// curvature `curvature` along it) the energy is least, when the step takes
/// a point spring of the `ends` law across its kink (an end lifting or
/// coming down): the energy along the step is then piecewise quadratic in
/// the ends' compressions, and its least is found exactly (the model's
/// quadratic elsewhere); 1 when no end crosses.
fn kink_fraction(
    model: &Model,
    rigidity: Rigidity,
    ev: &Eval,
    raw: &Vec7,
    slope: f64,
    curvature: f64,
) -> f64 {
    let mut brk = [(0.0f64, 0.0f64, 0.0f64); 8];
    let mut nb = 0;
    let (mut g0, mut q0) = (slope, curvature);
    let mut crosses = false;
    for (i, t) in model.tyres.iter().enumerate() {
        if t.law != super::tyre_law::TyreContact::Ends {
            continue;
        }
        let k = 0.5 * t.stiffness_n_m(rigidity);
        for e in &ev.tyres[i].ends {
            let (a, b) = (e.c, dot(&e.grad, raw));
            if a > 0.0 {
                // Its part in the quadratic model, taken out.
                g0 -= k * a * b;
                q0 -= k * b * b;
            }
            if (a > 0.0) != (a + b > 0.0) {
                crosses = true;
            }
            brk[nb] = (a, b, k);
            nb += 1;
        }
    }
    if !crosses {
        return 1.0;
    }
    // phi'(t) = g0 + q0 t + sum k b max(0, a + b t): piecewise linear.
    let dphi = |t: f64| {
        g0 + q0 * t
            + brk[..nb]
                .iter()
                .map(|&(a, b, k)| k * b * (a + b * t).max(0.0))
                .sum::<f64>()
    };
    if dphi(1.0) <= 0.0 {
        return 1.0;
    }
    // The breakpoints in (0, 1), in order, and the root of the segment
    // where phi' changes sign.
    let mut ts = [1.0f64; 9];
    let mut m = 0;
    for &(a, b, _) in &brk[..nb] {
        if b != 0.0 {
            let t = -a / b;
            if t > 0.0 && t < 1.0 {
                ts[m] = t;
                m += 1;
            }
        }
    }
    ts[m] = 1.0;
    m += 1;
    ts[..m].sort_unstable_by(f64::total_cmp);
    let mut lo = 0.0;
    let mut dlo = dphi(0.0);
    for &hi in &ts[..m] {
        let dhi = dphi(hi);
        if dhi >= 0.0 && dlo < 0.0 {
            let t = lo + (hi - lo) * (-dlo) / (dhi - dlo);
            return t.clamp(1e-6, 1.0);
        }
        lo = hi;
        dlo = dhi;
    }
    1.0
}
