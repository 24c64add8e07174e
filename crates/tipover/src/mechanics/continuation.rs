//! Overturn by continuation (MODEL section 10): the tilt (or slope) raised
//! from level, the equilibrium followed from each step to the next, and the
//! events found where smooth functions of the equilibrium reach zero:
//! - a tyre lifts where its spring's force does;
//! - the joint reaches its stop where its distance to it does;
//! - the vehicle slides where the friction it needs reaches the
//!   coefficient given;
//! - the vehicle tips where the weakest tipping mode's margin reaches zero,
//!   or, on soft tyres, where its equilibrium loses its stiffness (the
//!   smallest eigenvalue of the stiffness in the motions the conditions
//!   allow reaches zero: a fold), whichever comes first.
//!
//! Each zero is found by the secant (regula falsi, Illinois) on the values
//! either side, and where the far side has no equilibrium, by the secant
//! through the last two values before it; no solve is taken as an answer
//! past the loss of equilibrium. Between events the vehicle moves as a
//! mechanism (rolling wheels, a joint), and its path is followed in steps
//! short enough that the rolling is integrated. A fall that a joint's stop
//! catches is led through in joint steps, the joint held at each, and the
//! vehicle goes on from the stop.

use glam::DVec3;

use super::config::angle_between;
use super::friction::{friction_demand, joint_held_by_friction};
use super::model::Model;
use super::modes::Modes;
use super::solver::{Equilibrium, EquilibriumError, Solver, State};
use crate::ground::Ground;
use crate::support::stability::RollPart;

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A tyre (rear left, rear right, front left, front right: 0..4) lifted.
    Lift(usize),
    /// The joint reached its stop (-1 or +1: which way).
    Stop(i8),
    /// The friction needed exceeded the coefficient given.
    Slide,
    /// No neighbouring equilibrium: the vehicle tips over.
    Tip,
    /// The vehicle rolls away on its wheels: not an overturn.
    RollsAway,
}

impl EventKind {
    /// Lower-case name, for tables.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Lift(_) => "lift",
            EventKind::Stop(_) => "stop",
            EventKind::Slide => "slide",
            EventKind::Tip => "tip",
            EventKind::RollsAway => "rolls-away",
        }
    }
}

/// How a tip comes about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TipCause {
    /// The effective gravity's line through the centre of gravity reached
    /// a tipping axis of the support: the weakest mode's margin is zero.
    Edge,
    /// The equilibrium lost its stiffness first (a fold: tyres so soft that
    /// the vehicle rolls over on them before its support's edge is reached).
    Fold,
}

/// An event, found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// Tilt at which it happened, rad.
    pub angle_rad: f64,
    /// Which tyres carried load just before it (the support in force).
    pub loaded: [bool; 4],
    /// Joint angle just before it, rad.
    pub joint_rad: f64,
    /// For a tip: the part that goes first.
    pub part: RollPart,
    /// For a tip: how.
    pub cause: Option<TipCause>,
    /// The weakest mode's margin just before it, rad.
    pub margin_rad: f64,
    /// The state just before it (to evaluate the support in force there).
    pub state: State,
}

/// Most events recorded.
pub const MAX_EVENTS: usize = 24;

/// The result of raising the tilt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overturn {
    events: [Option<Event>; MAX_EVENTS],
    count: usize,
    /// The tip, if the vehicle tips below [`MAX_TILT_RAD`].
    pub tip: Option<Event>,
    /// True when it rolls away instead (no overturn).
    pub rolls_away: bool,
}

impl Overturn {
    /// Events in the order they happened (the tip or roll-away last).
    pub fn events(&self) -> &[Option<Event>] {
        &self.events[..self.count]
    }

    /// The loss of equilibrium that ended the continuation (a tip or a
    /// roll-away), if any.
    pub fn loss(&self) -> Option<Event> {
        self.first(|k| matches!(k, EventKind::Tip | EventKind::RollsAway))
    }

    /// Replace the loss of equilibrium (and its entry among the events) by
    /// `e`, a tip or a roll-away.
    pub(crate) fn set_loss(&mut self, e: Event) {
        self.tip = (e.kind == EventKind::Tip).then_some(e);
        self.rolls_away = e.kind == EventKind::RollsAway;
        for x in self.events[..self.count].iter_mut().flatten() {
            if matches!(x.kind, EventKind::Tip | EventKind::RollsAway) {
                *x = e;
            }
        }
    }

    /// The first event of a kind.
    pub fn first(&self, pred: impl Fn(EventKind) -> bool) -> Option<Event> {
        self.events()
            .iter()
            .flatten()
            .copied()
            .find(|e| pred(e.kind))
    }

    /// No events yet.
    pub(crate) const EMPTY: Overturn = Overturn {
        events: [None; MAX_EVENTS],
        count: 0,
        tip: None,
        rolls_away: false,
    };

    pub(crate) fn push(&mut self, e: Event) {
        if self.count < MAX_EVENTS {
            self.events[self.count] = Some(e);
            self.count += 1;
        } else if matches!(e.kind, EventKind::Tip | EventKind::RollsAway) {
            self.events[MAX_EVENTS - 1] = Some(e);
        }
        match e.kind {
            EventKind::Tip => self.tip = Some(e),
            EventKind::RollsAway => self.rolls_away = true,
            _ => {}
        }
    }
}

/// Why no overturn angle can be given.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum OverturnError {
    /// A free joint held only by friction: no friction-free answer.
    #[error("the joint is held by friction alone (braked wheels on both sides of it): there is no friction-free answer; give the wheels that roll, or lock the joint")]
    HeldByFriction,
    /// The vehicle found no equilibrium even level.
    #[error("no equilibrium on level ground: {0}")]
    Level(EquilibriumError),
    /// The ground ran out under a tyre, or gravity was not usable.
    #[error(transparent)]
    Equilibrium(EquilibriumError),
}

/// The first tilt step, rad (two degrees).
pub const TILT_STEP_RAD: f64 = 2.0 * core::f64::consts::PI / 180.0;
/// The longest tilt step, rad (five degrees).
const MAX_STEP_RAD: f64 = 5.0 * core::f64::consts::PI / 180.0;
/// The tilt is raised to this, rad (89 degrees).
pub const MAX_TILT_RAD: f64 = 89.0 * core::f64::consts::PI / 180.0;
/// A step that turns a body by more than this is retried shorter, so that
/// a mechanism's path (rolling wheels) is followed, rad.
const MOTION_PER_STEP_RAD: f64 = 0.01;
/// A step that turns a body by more than this has fallen (rad), or carried
/// it this far (in its lengths): not a neighbouring equilibrium.
const FALL: f64 = 0.05;
/// Newton iterations a step of the continuation may take (all its passes):
/// a step from a near equilibrium, predicted, takes a few.
const STEP_ITERATIONS: usize = 30;
/// A loss of equilibrium with the weakest margin below this is a tip at an
/// edge, rad; with more left, a fold.
const EDGE_MARGIN_RAD: f64 = 1e-3;
/// The shortest step; a loss within it is the loss, rad.
const MIN_STEP_RAD: f64 = 1e-4;
/// Events are found to within this tilt, rad (1e-5 degree).
pub const EVENT_TOL_RAD: f64 = 1e-5 * core::f64::consts::PI / 180.0;
/// A fall onto a stop is led through in joint steps of this, rad.
const LEAD_STEP_RAD: f64 = 0.5 * core::f64::consts::PI / 180.0;

/// A path of gravities: the effective gravity in the ground's frame for a
/// tilt, m/s^2.
pub trait TiltPath {
    /// Effective gravity at tilt `angle_rad`.
    fn gravity_m_s2(&self, angle_rad: f64) -> DVec3;
}

impl<F: Fn(f64) -> DVec3> TiltPath for F {
    fn gravity_m_s2(&self, angle_rad: f64) -> DVec3 {
        self(angle_rad)
    }
}

/// A point of the path: tilt, state, equilibrium, and its weakest mode.
#[derive(Clone, Copy, Debug)]
struct Point {
    a: f64,
    state: State,
    eq: Equilibrium,
    margin_rad: f64,
    /// The weakest margin of the modes that end in an overturn, rad.
    tip_margin_rad: f64,
    part: RollPart,
}

/// The smooth functions whose zeros are the events.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Watch {
    /// Tyre i's spring force, N.
    Load(usize),
    /// The joint's distance to its stop, rad.
    Stop,
    /// The friction coefficient given less the demand.
    Slide(f64),
    /// The weakest mode's margin, rad.
    Margin,
    /// The stability (squared, signed, so that it falls linearly into a
    /// fold).
    Stiffness,
}

/// How far the path moved between two equilibria: the most a body turned,
/// rad, or the travel in lengths.
fn moved(model: &Model, a: &Equilibrium, b: &Equilibrium) -> f64 {
    let t = angle_between(a.body_rotation[0], b.body_rotation[0])
        .max(angle_between(a.body_rotation[1], b.body_rotation[1]));
    let travel = (b.state.config.position_m - a.state.config.position_m).length() / model.length_m;
    t.max(travel)
}

/// A step whose loads leave the line through the last two points by more
/// than this fraction of the weight has left the branch it followed (a
/// tyre that would lift found loaded again, another lifted instead): it is
/// taken again shorter. The loads are smooth along a branch between
/// events, and a step that reaches an event ends near it.
const LOAD_JUMP: f64 = 0.03;

/// True when `p`'s loads are off the secant through `prev` and `lo` (or,
/// without `prev`, off `lo`'s by more than four times as much), or a load
/// falling to near zero into `lo` rises again in the step (the tyre let go
/// and the vehicle rocked back onto it).
fn jumped(model: &Model, prev: Option<&Point>, lo: &Point, p: &Point) -> bool {
    let w = model.mass_kg * crate::STANDARD_GRAVITY_M_S2;
    (0..4).any(|i| {
        let (l0, l1) = (lo.eq.loads_n[i], p.eq.loads_n[i]);
        match prev {
            Some(q) if lo.a > q.a => {
                let slope = (l0 - q.eq.loads_n[i]) / (lo.a - q.a);
                // A lift on the way cuts the line at zero.
                let want = (l0 + slope * (p.a - lo.a)).max(0.0);
                (l1 - want).abs() > LOAD_JUMP * w || rocked(l0, slope, l1, w)
            }
            _ => (l1 - l0).abs() > 4.0 * LOAD_JUMP * w,
        }
    })
}

/// A load `l0` near zero, falling at `slope` per radian, found at `l1`
/// above it a step later: let go and borne again.
fn rocked(l0: f64, slope: f64, l1: f64, w: f64) -> bool {
    l0 > 0.0 && l0 < LOAD_JUMP * w && slope < 0.0 && l1 > l0 + 1e-3 * w
}

/// The following of one tilt path.
struct Follow<'a, G: ?Sized, P> {
    model: &'a Model,
    ground: &'a G,
    solver: Solver<'a, G>,
    path: &'a P,
    friction: Option<f64>,
    held: bool,
}

impl<'a, G: Ground + ?Sized, P: TiltPath> Follow<'a, G, P> {
    fn point(&self, a: f64, state: State, eq: Equilibrium) -> Point {
        let m = Modes::new(self.model, &eq, self.path.gravity_m_s2(a)).measures();
        Point {
            a,
            state,
            eq,
            margin_rad: m.margin_rad(),
            tip_margin_rad: m.tip_margin_rad,
            part: m.weakest().map_or(RollPart::Whole, |w| w.part),
        }
    }

    /// The equilibrium at `a` from `from`, if it is a neighbouring one.
    fn step(&self, from: &Point, a: f64) -> Result<Point, EquilibriumError> {
        self.step_on(from, None, a)
    }

    /// [`Self::step`] from `from` predicted along the path from `before`
    /// (the pose and the grips' stretch extrapolated, where the holding
    /// set is the same): Newton then starts within the step's square.
    fn step_on(
        &self,
        from: &Point,
        before: Option<&Point>,
        a: f64,
    ) -> Result<Point, EquilibriumError> {
        let mut s = from.state;
        if let Some(b) = before.filter(|b| {
            b.a < from.a && b.state.active == from.state.active && b.state.stop == from.state.stop
        }) {
            let ratio = (a - from.a) / (from.a - b.a);
            if ratio <= 2.0 {
                s.config = from.state.config.extrapolated(&b.state.config, ratio);
                for (x, (now, was)) in s
                    .slip_m
                    .iter_mut()
                    .zip(from.state.slip_m.iter().zip(&b.state.slip_m))
                {
                    *x = now + (now - was) * ratio;
                }
            }
        }
        let eq = self.solver.solve(&mut s, self.path.gravity_m_s2(a))?;
        if moved(self.model, &from.eq, &eq) > FALL {
            let t = angle_between(from.eq.body_rotation[0], eq.body_rotation[0]);
            let travel = (eq.state.config.position_m - from.eq.state.config.position_m).length()
                / self.model.length_m;
            return Err(EquilibriumError::NoNeighbour {
                rolls_away: t < super::solver::ROLL_TURN * travel,
                turned_rad: [t; 2],
            });
        }
        Ok(self.point(a, s, eq))
    }

    fn value(&self, w: Watch, p: &Point) -> f64 {
        match w {
            // The deeper end's compression: it reaches zero where the tyre
            // lifts, at a rate (unlike the load, whose tail is quadratic),
            // so that the secant converges in a few steps.
            Watch::Load(i) => p.eq.compression_m[i][0].max(p.eq.compression_m[i][1]),
            Watch::Stop => {
                let stop = self
                    .model
                    .joint
                    .and_then(|j| j.stop_rad)
                    .unwrap_or(f64::INFINITY);
                if p.eq.at_stop != 0 {
                    0.0
                } else {
                    stop - p.eq.joint_rad.abs()
                }
            }
            Watch::Slide(mu) => {
                mu - friction_demand(self.model, &p.eq, self.path.gravity_m_s2(p.a))
            }
            Watch::Margin => p.tip_margin_rad,
            Watch::Stiffness => p.eq.stability * p.eq.stability.abs(),
        }
    }

    /// True when `w` has reached its event at `p`.
    fn reached(&self, w: Watch, p: &Point) -> bool {
        match w {
            Watch::Load(i) => p.eq.lifted[i],
            Watch::Stop => p.eq.at_stop != 0,
            _ => !(self.value(w, p) > 0.0),
        }
    }

    /// Where `w` reaches zero between `lo` (before it) and `hi` (where it
    /// has, or where there is no equilibrium: `None`), with `prev` a point
    /// before `lo` for the secant when `hi` has no value: the tilt and the
    /// last point before it.
    fn find(
        &self,
        w: Watch,
        mut lo: Point,
        mut prev: Option<Point>,
        hi: (f64, Option<Point>),
    ) -> (f64, Point) {
        let (mut ha, mut hv) = (hi.0, hi.1.map(|p| self.value(w, &p)));
        let mut lv = self.value(w, &lo);
        // Illinois: a side kept twice has its value halved.
        let mut kept_hi = 0;
        for _ in 0..60 {
            if ha - lo.a <= EVENT_TOL_RAD {
                break;
            }
            let secant = match hv {
                Some(v) if lv - v != 0.0 => Some(lo.a + (ha - lo.a) * lv / (lv - v)),
                _ => prev.and_then(|p| {
                    let pv = self.value(w, &p);
                    (pv - lv != 0.0 && pv > lv).then(|| lo.a + (lo.a - p.a) * lv / (pv - lv))
                }),
            };
            let mid = 0.5 * (lo.a + ha);
            let margin = 0.01 * (ha - lo.a);
            let t = match secant {
                Some(t) if t > lo.a + margin && t < ha - margin => t,
                Some(t) if t >= ha - margin && t < ha => ha - margin,
                Some(t) if t <= lo.a + margin && t > lo.a => lo.a + margin,
                _ => mid,
            };

            match self.step(&lo, t) {
                Ok(p) if !self.reached(w, &p) => {
                    prev = Some(lo);
                    lo = p;
                    lv = self.value(w, &lo);
                    if kept_hi > 0 {
                        if let Some(v) = hv.as_mut() {
                            *v *= 0.5;
                        }
                    }
                    kept_hi += 1;
                    if lv.abs() <= 1e-12 {
                        break;
                    }
                }
                Ok(p) => {
                    ha = t;
                    hv = Some(self.value(w, &p));
                    kept_hi = 0;
                }
                Err(_) => {
                    ha = t;
                    hv = None;
                    kept_hi = 0;
                }
            }
        }
        (0.5 * (lo.a + ha), lo)
    }

    fn event(&self, kind: EventKind, at: f64, before: &Point, cause: Option<TipCause>) -> Event {
        Event {
            kind,
            angle_rad: at,
            loaded: before.eq.lifted.map(|x| !x),
            joint_rad: before.eq.joint_rad,
            part: before.part,
            cause,
            margin_rad: before.margin_rad,
            state: before.state,
        }
    }

    /// The watches in force at `p` (no slide once it has slid).
    fn watches(&self, p: &Point, slid: bool) -> ([Option<Watch>; 8], usize) {
        let mut w = [None; 8];
        let mut n = 0;
        for i in 0..4 {
            if !p.eq.lifted[i] {
                w[n] = Some(Watch::Load(i));
                n += 1;
            }
        }
        if self.model.joint.is_some_and(|j| j.stop_rad.is_some()) && p.eq.at_stop == 0 {
            w[n] = Some(Watch::Stop);
            n += 1;
        }
        if let (Some(mu), false) = (self.friction, slid) {
            w[n] = Some(Watch::Slide(mu));
            n += 1;
        }
        w[n] = Some(Watch::Margin);
        w[n + 1] = Some(Watch::Stiffness);
        (w, n + 2)
    }

    fn kind_of(w: Watch, hi: Option<&Point>) -> EventKind {
        match w {
            Watch::Load(i) => EventKind::Lift(i),
            Watch::Stop => EventKind::Stop(hi.map_or(1, |p| p.eq.at_stop)),
            Watch::Slide(_) => EventKind::Slide,
            Watch::Margin | Watch::Stiffness => EventKind::Tip,
        }
    }

    /// Raise the tilt from `level`.
    fn run(
        &self,
        level: Point,
        mut on_step: impl FnMut(f64, &Equilibrium),
    ) -> Result<Overturn, OverturnError> {
        let mut out = Overturn::EMPTY;
        on_step(0.0, &level.eq);
        let (mut lo, mut prev) = (level, None::<Point>);
        let mut step = TILT_STEP_RAD;
        let mut let_go = [false; 4];
        let mut slid = self
            .friction
            .is_some_and(|mu| self.value(Watch::Slide(mu), &level) <= 0.0);
        loop {
            if lo.a >= MAX_TILT_RAD {
                return Ok(out);
            }
            let a = (lo.a + step).min(MAX_TILT_RAD);
            match self.step_on(&lo, prev.as_ref(), a) {
                Ok(p)
                    if step > MIN_STEP_RAD
                        && (moved(self.model, &lo.eq, &p.eq) > MOTION_PER_STEP_RAD
                            || jumped(self.model, prev.as_ref(), &lo, &p)) =>
                {
                    // Shorter: to what keeps the motion within its bound
                    // (it grows about linearly with the step), at least by
                    // half.
                    let m = moved(self.model, &lo.eq, &p.eq);
                    let fit = if m > MOTION_PER_STEP_RAD {
                        0.8 * MOTION_PER_STEP_RAD / m
                    } else {
                        0.5
                    };
                    step *= fit.clamp(0.1, 0.5);
                }
                Ok(p) => {
                    if self.held && self.joint_needs_holding(&p) {
                        return Err(OverturnError::HeldByFriction);
                    }
                    // The watched functions that reached their zeros within
                    // the step, in the order they did.
                    let (ws, nw) = self.watches(&lo, slid);
                    let mut found: [(f64, Option<Event>); 8] = [(f64::INFINITY, None); 8];
                    let mut nf = 0;
                    // A step this short that still jumps: the equilibrium
                    // followed ended as a tyre let go, and the vehicle
                    // rocked onto another (it lands loaded again). The
                    // tyre's lift is where its load reached zero.
                    let snapped = jumped(self.model, prev.as_ref(), &lo, &p).then(|| {
                        let w = self.model.mass_kg * crate::STANDARD_GRAVITY_M_S2;
                        (0..4).find(|&i| {
                            let l = lo.eq.loads_n[i];
                            l < LOAD_JUMP * w && !lo.eq.lifted[i] && p.eq.loads_n[i] > l
                        })
                    });
                    if let Some(Some(i)) = snapped {
                        // Where the load's line from before reaches zero.
                        let l = lo.eq.loads_n[i];
                        let at = match &prev {
                            Some(q) if lo.a > q.a && q.eq.loads_n[i] > l => {
                                let slope = (l - q.eq.loads_n[i]) / (lo.a - q.a);
                                (lo.a - l / slope).min(a)
                            }
                            _ => lo.a,
                        };
                        found[nf] = (at, Some(self.event(EventKind::Lift(i), at, &lo, None)));
                        nf += 1;
                    }
                    for w in ws[..nw].iter().flatten() {
                        if matches!(snapped, Some(Some(i)) if *w == Watch::Load(i)) {
                            continue;
                        }
                        if self.reached(*w, &p) {
                            let (at, before) = self.find(*w, lo, prev, (a, Some(p)));
                            let kind = Self::kind_of(*w, Some(&p));
                            let cause = (kind == EventKind::Tip).then(|| Self::cause(*w));
                            found[nf] = (at, Some(self.event(kind, at, &before, cause)));
                            nf += 1;
                        }
                    }
                    found[..nf].sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
                    let mut tipped = false;
                    for (_, e) in found[..nf].iter() {
                        let Some(e) = e else { continue };
                        if tipped {
                            break;
                        }
                        if e.kind == EventKind::Slide {
                            slid = true;
                        }
                        tipped = e.kind == EventKind::Tip;
                        // A tyre rocking at its lift (let go, borne again
                        // by a little, let go) lifts once: again only once
                        // it has come down and borne a share.
                        if let EventKind::Lift(i) = e.kind {
                            if let_go[i] {
                                continue;
                            }
                            let_go[i] = true;
                        }
                        out.push(*e);
                    }
                    if tipped {
                        return Ok(out);
                    }
                    let w = self.model.mass_kg * crate::STANDARD_GRAVITY_M_S2;
                    for (i, g) in let_go.iter_mut().enumerate() {
                        if p.eq.loads_n[i] > LOAD_JUMP * w {
                            *g = false;
                        }
                    }
                    on_step(a, &p.eq);
                    prev = Some(lo);
                    lo = p;
                    step = if nf > 0 {
                        TILT_STEP_RAD
                    } else {
                        (step * 1.5).min(MAX_STEP_RAD)
                    };
                }
                Err(_) if step > MIN_STEP_RAD => step *= 0.5,
                Err(e) => {
                    // The equilibrium is lost within the last short step.
                    if let Some((next, kind)) = self.catch_on_stop(&lo, a) {
                        out.push(self.event(kind, lo.a, &lo, None));
                        on_step(next.a, &next.eq);
                        prev = None;
                        lo = next;
                        step = TILT_STEP_RAD;
                        continue;
                    }
                    if let EquilibriumError::NoNeighbour {
                        rolls_away: true, ..
                    } = e
                    {
                        out.push(self.event(EventKind::RollsAway, lo.a, &lo, None));
                        return Ok(out);
                    }
                    let EquilibriumError::NoNeighbour { .. } = e else {
                        return Err(OverturnError::Equilibrium(e));
                    };
                    // A tip, within the shortest step: at an edge where the
                    // weakest margin is gone there, else a fold (the
                    // stiffness gone first, the margin still open); where
                    // the margin or the stiffness reaches zero.
                    let why = if lo.tip_margin_rad < EDGE_MARGIN_RAD {
                        TipCause::Edge
                    } else {
                        TipCause::Fold
                    };
                    let w = match why {
                        TipCause::Edge => Watch::Margin,
                        TipCause::Fold => Watch::Stiffness,
                    };
                    // At an edge the equilibria hold up to the margin's
                    // zero, which the search may not reach (the stiffness
                    // falls with the margin): the zero of its line from the
                    // two last points.
                    let edge_zero = match (&prev, why) {
                        (Some(q), TipCause::Edge)
                            if q.a < lo.a && q.tip_margin_rad > lo.tip_margin_rad =>
                        {
                            let slope = (lo.tip_margin_rad - q.tip_margin_rad) / (lo.a - q.a);
                            Some(lo.a - lo.tip_margin_rad / slope)
                        }
                        _ => None,
                    };
                    let at = match edge_zero {
                        Some(z) if z >= lo.a && z <= lo.a + 2.0 * EDGE_MARGIN_RAD => z,
                        _ => self.find(w, lo, prev, (a, None)).0.min(a),
                    };
                    out.push(self.event(EventKind::Tip, at, &lo, Some(why)));
                    return Ok(out);
                }
            }
        }
    }

    fn cause(w: Watch) -> TipCause {
        if w == Watch::Stiffness {
            TipCause::Fold
        } else {
            TipCause::Edge
        }
    }

    /// True when the joint at `p` carries a moment (about its axis, from
    /// the weight and the springs) that only the braked wheels' grip holds.
    fn joint_needs_holding(&self, p: &Point) -> bool {
        let w = self.model.mass_kg * crate::STANDARD_GRAVITY_M_S2;
        let g = self.path.gravity_m_s2(p.a);
        super::friction::joint_moment_nm(self.model, self.ground, self.solver.rigidity, &p.eq, g)
            .is_some_and(|m| m.abs() > 1e-6 * w * self.model.length_m)
    }

    /// The equilibrium that a fall from `from` reaches at tilt `a` when a
    /// joint's stop catches it, if it does: the fall led from where it
    /// starts to either stop in joint steps, the joint held at each, so
    /// that the rolling is integrated along the way; then the joint let go
    /// on its stop. The way down in energy is taken.
    fn catch_on_stop(&self, from: &Point, a: f64) -> Option<(Point, EventKind)> {
        let j = self.model.joint?;
        let stop = j.stop_rad?;
        if from.eq.at_stop != 0 {
            return None;
        }
        let g = self.path.gravity_m_s2(a);
        let e0 = self.solver.energy_j(&from.state.config, g)?;
        let mut best: Option<(Point, f64, i8)> = None;
        for sign in [1i8, -1] {
            let (q0, q1) = (from.eq.joint_rad, f64::from(sign) * stop);
            // Led in steps of LEAD_STEP_RAD, a step that finds no
            // equilibrium halved (to a sixteenth) and tried again.
            let mut st = from.state;
            let (mut q, mut dq) = (q0, LEAD_STEP_RAD);
            let mut led = true;
            while (q1 - q).abs() > 1e-12 {
                let next_q = if (q1 - q).abs() <= dq {
                    q1
                } else {
                    q + dq * (q1 - q).signum()
                };
                let mut next = st;
                if self
                    .solver
                    .with_joint_held(Some(next_q))
                    .solve(&mut next, g)
                    .is_ok()
                {
                    st = next;
                    q = next_q;
                } else if dq > LEAD_STEP_RAD / 16.0 {
                    dq *= 0.5;
                } else {
                    led = false;
                    break;
                }
            }
            if !led {
                continue;
            }
            st.stop = sign;
            let Ok(eq) = self.solver.solve(&mut st, g) else {
                continue;
            };
            let Some(e) = self.solver.energy_j(&st.config, g) else {
                continue;
            };
            if eq.at_stop != 0 && e < e0 && best.as_ref().is_none_or(|b| e < b.1) {
                best = Some((self.point(a, st, eq), e, eq.at_stop));
            }
        }
        best.map(|(p, _, s)| (p, EventKind::Stop(s)))
    }
}

/// Raise the tilt from level along `path`, following the equilibrium of
/// `model` on `ground`, the vehicle set down on it at level; with
/// `friction`, report where sliding starts. `on_step` sees every
/// equilibrium of the steps (tilt, equilibrium).
pub fn overturn<G: Ground + ?Sized>(
    model: &Model,
    ground: &G,
    path: &impl TiltPath,
    friction: Option<f64>,
    on_step: impl FnMut(f64, &Equilibrium),
) -> Result<Overturn, OverturnError> {
    overturn_with(Solver::new(model, ground), path, friction, on_step)
}

/// [`overturn`] with the equilibria found by `solver` (for tests that
/// its settings do not move the answers).
pub fn overturn_with<G: Ground + ?Sized>(
    solver: Solver<'_, G>,
    path: &impl TiltPath,
    friction: Option<f64>,
    on_step: impl FnMut(f64, &Equilibrium),
) -> Result<Overturn, OverturnError> {
    let (model, ground) = (solver.model, solver.ground);
    let g0 = path.gravity_m_s2(0.0);
    let mut state = super::placement::set_down(model, ground);
    let level = solver
        .place(
            &super::placement::at_origin(model, ground, &state),
            &mut state,
            g0,
        )
        .map_err(OverturnError::Level)?;
    let follow = Follow {
        model,
        ground,
        solver: solver
            .with_limits(3.0 * FALL, 0.2)
            .with_max_iterations(STEP_ITERATIONS),
        path,
        friction,
        held: joint_held_by_friction(model),
    };
    let start = follow.point(0.0, state, level);
    if follow.held && follow.joint_needs_holding(&start) {
        return Err(OverturnError::HeldByFriction);
    }
    follow.run(start, on_step)
}
