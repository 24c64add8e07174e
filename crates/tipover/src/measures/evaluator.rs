//! One vehicle with its steering fixed, evaluated under any effective
//! gravity on flat ground: the indices, margins, wheel loads and energy
//! margin. For one rigid body on rigid contacts they take the closed forms
//! of the support polygon ([`Support`], [`rigid_loads`]: exact, no
//! iterations); otherwise they come from the statics core's equilibrium
//! and its tipping modes.

use glam::{DVec2, DVec3};

use super::loads::{LoadError, WheelLoads};
use crate::ground::Flat;
use crate::mechanics::friction::{joint_held_by_friction, joint_moment_nm};
use crate::mechanics::{
    ContactSpec, Equilibrium, EquilibriumError, Model, ModelError, Modes, Placement, Solver, State,
};
use crate::support::energy::EnergyMargin;
use crate::support::loads::rigid_loads;
use crate::support::stability::{EdgeSide, Stability, StabilityError, Support, SupportPhase};
use crate::vehicle::stance::Stance;
use crate::vehicle::{Steering, Vehicle};

/// A warm search (from the last equilibrium of a sequence) whose body turns
/// by more than this has left the equilibrium it started near, rad: the
/// answer is sought from level.
const WARM_TURN_RAD: f64 = 0.1;

/// A vehicle ready to be evaluated many times (a sweep, a monitor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluator {
    model: Model,
    /// The rigid geometry in the rear body's frame.
    stance: Stance,
    /// The closed-form support, for a rigid body on rigid contacts.
    rigid: Option<Support>,
    /// A free joint whose braked wheels alone can hold it.
    held: bool,
}

/// Why a vehicle cannot be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum EvaluatorError {
    /// The model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The vehicle's rigid geometry has no support.
    #[error(transparent)]
    Stability(#[from] StabilityError),
}

/// Where an evaluation holds the vehicle while it settles: its rear axle
/// centre over the origin, its nose along x.
const AT_ORIGIN: Placement = Placement {
    site_m: DVec3::ZERO,
    up: DVec3::Z,
    heading: DVec3::X,
};

impl Evaluator {
    /// The vehicle with `steering` and `contacts`, standing on level ground
    /// in its rear body's frame (rear axle centre at the origin, x forward).
    pub fn new(
        vehicle: &Vehicle,
        steering: Steering,
        contacts: &ContactSpec,
    ) -> Result<Self, EvaluatorError> {
        let model = Model::new(vehicle, steering, contacts)?;
        let stance = vehicle
            .stance(crate::vehicle::stance::Pose::ORIGIN, steering)
            .map_err(ModelError::from)?;
        let rigid = if model.is_rigid_body() {
            Some(Support::new(&stance)?)
        } else {
            None
        };
        Ok(Self {
            held: joint_held_by_friction(&model),
            model,
            stance,
            rigid,
        })
    }

    /// The statics model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The rigid geometry (contacts, centre of gravity with liquid at rest).
    pub fn stance(&self) -> &Stance {
        &self.stance
    }

    /// The closed-form support of a rigid body on rigid contacts.
    pub fn rigid_support(&self) -> Option<&Support> {
        self.rigid.as_ref()
    }

    /// Centre of gravity at rest, m.
    pub fn cg_m(&self) -> DVec3 {
        self.stance.cg_m
    }

    /// True when a free joint is held by friction alone wherever it carries
    /// a moment (no friction-free answer there).
    pub fn held_by_friction(&self) -> bool {
        self.held
    }

    /// The equilibrium under `g` (m/s^2, in the rear body's frame on the
    /// ground), from level ground.
    pub fn equilibrium(&self, g: DVec3) -> Result<Equilibrium, EquilibriumError> {
        let mut s = State::REFERENCE;
        self.equilibrium_from(&mut s, g)
    }

    /// The equilibrium under `g` from `state` (a warm start: the last
    /// equilibrium of a sequence), which is left at it. The answer is that
    /// of a start from level ground, to the solver's tolerance.
    pub fn equilibrium_from(
        &self,
        state: &mut State,
        g: DVec3,
    ) -> Result<Equilibrium, EquilibriumError> {
        Solver::new(&self.model, &Flat).place(&AT_ORIGIN, state, g)
    }

    /// True when the joint at `eq` carries a moment that only friction
    /// holds.
    fn friction_holds(&self, eq: &Equilibrium, g: DVec3) -> bool {
        let w = self.model.mass_kg() * g.length();
        self.held
            && joint_moment_nm(&self.model, &Flat, crate::mechanics::Rigidity::Plane, eq, g)
                .is_some_and(|m| m.abs() > 1e-6 * w * self.model.length_m())
    }

    /// Indices and margins under `g`.
    pub fn evaluate(&self, g: DVec3) -> Result<Stability, StabilityError> {
        self.evaluate_warm(&mut None, g)
    }

    /// [`Self::evaluate`] from `warm`, the state of the last equilibrium of
    /// a sequence under a nearby gravity (a monitor's last sample), left at
    /// this one's: a few Newton iterations where a start from level takes a
    /// placement. Where the search from there finds none (or there is no
    /// last), from level ground.
    pub fn evaluate_warm(
        &self,
        warm: &mut Option<State>,
        g: DVec3,
    ) -> Result<Stability, StabilityError> {
        if let Some(s) = &self.rigid {
            return s.evaluate(g);
        }
        if !(g.is_finite() && g.z < 0.0) {
            return Err(StabilityError::GravityNotIntoGround { normal_m_s2: g.z });
        }
        let near = warm.and_then(|mut s| {
            Solver::new(&self.model, &Flat)
                .with_limits(WARM_TURN_RAD, 0.1)
                .solve(&mut s, g)
                .ok()
                .map(|eq| (eq, s))
        });
        let (eq, state) = match near {
            Some(found) => found,
            None => {
                let mut s = State::REFERENCE;
                let eq = self.equilibrium_from(&mut s, g).map_err(no_equilibrium)?;
                (eq, s)
            }
        };
        *warm = Some(state);
        if self.friction_holds(&eq, g) {
            return Err(StabilityError::HeldByFriction);
        }
        self.measures_of(&eq, g)
    }

    /// Indices and margins of the equilibrium `eq` under `g`.
    pub fn measures_of(&self, eq: &Equilibrium, g: DVec3) -> Result<Stability, StabilityError> {
        let m = Modes::new(&self.model, eq, g).measures();
        let (Some(roll), Some(pitch)) = (m.roll, m.pitch) else {
            return Err(StabilityError::NoEdgeOfClass(if m.roll.is_none() {
                "lateral"
            } else {
                "front or rear"
            }));
        };
        let c = eq.cg_m;
        let p = DVec2::new(c.x, c.y) + DVec2::new(g.x, g.y) * (c.z / -g.z);
        let phase = match (self.model.joint().is_some(), eq.at_stop) {
            (false, _) => SupportPhase::Rigid,
            (true, 0) => SupportPhase::AxleFree,
            (true, s) => SupportPhase::AxleAtStop(if s > 0 {
                EdgeSide::Right
            } else {
                EdgeSide::Left
            }),
        };
        Ok(Stability::from_parts(
            roll.si,
            pitch.si,
            roll.side,
            pitch.side,
            m.roll_margin_rad,
            m.pitch_margin_rad,
            p,
            phase,
            roll.part,
        ))
    }

    fn core_equilibrium(&self, g: DVec3) -> Result<Equilibrium, StabilityError> {
        if !(g.is_finite() && g.z < 0.0) {
            return Err(StabilityError::GravityNotIntoGround { normal_m_s2: g.z });
        }
        let eq = self.equilibrium(g).map_err(no_equilibrium)?;
        if self.friction_holds(&eq, g) {
            return Err(StabilityError::HeldByFriction);
        }
        Ok(eq)
    }

    /// Wheel loads under `g`.
    pub fn wheel_loads(&self, g: DVec3) -> Result<WheelLoads, LoadError> {
        if self.rigid.is_some() {
            let r = rigid_loads(&self.stance, self.model.mass_kg(), g)
                .map_err(|_| LoadError::Tipping)?;
            let wheels = [self.model.tyres()[0].wheels, self.model.tyres()[2].wheels];
            let x = self.stance.longitudinal;
            return Ok(WheelLoads::rigid(
                &r,
                wheels,
                DVec3::new(x.x, x.y, 0.0),
                self.model.mass_kg(),
                g,
            ));
        }
        let eq = self.core_equilibrium(g).map_err(|e| match e {
            StabilityError::HeldByFriction => LoadError::HeldByFriction,
            _ => LoadError::Tipping,
        })?;
        Ok(WheelLoads::of(&self.model, &eq, g))
    }

    /// Energy stability margin under `g`.
    pub fn energy_margin(&self, g: DVec3) -> Result<EnergyMargin, StabilityError> {
        if let Some(s) = &self.rigid {
            return s.energy_margin(g);
        }
        let eq = self.core_equilibrium(g)?;
        let m = Modes::new(&self.model, &eq, g).measures();
        if !m.roll_energy_m.is_finite() {
            return Err(StabilityError::NoEdgeOfClass("lateral"));
        }
        if !m.pitch_energy_m.is_finite() {
            return Err(StabilityError::NoEdgeOfClass("front or rear"));
        }
        Ok(EnergyMargin {
            roll_m: m.roll_energy_m,
            pitch_m: m.pitch_energy_m,
        })
    }
}

fn no_equilibrium(e: EquilibriumError) -> StabilityError {
    match e {
        EquilibriumError::NoNeighbour { rolls_away, .. } => {
            StabilityError::NoEquilibrium { rolls_away }
        }
        EquilibriumError::Gravity => StabilityError::NotFinite("effective gravity"),
        EquilibriumError::OffGround => StabilityError::NotFinite("ground under a tyre"),
    }
}
