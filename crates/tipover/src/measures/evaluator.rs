//! One vehicle with its steering fixed, evaluated under any effective
//! gravity on flat ground: the equilibrium of the statics core, and from it
//! the indices, margins, wheel loads and energy margin. For one rigid body
//! on rigid contacts the indices and margins take the closed forms of the
//! support polygon ([`Support`], exact, about 70 ns), which the core's
//! modes reproduce; otherwise they are the modes of the equilibrium.

use glam::{DVec2, DVec3};

use super::loads::{LoadError, WheelLoads};
use super::modes::modes;
use crate::ground::Flat;
use crate::measures::energy::EnergyMargin;
use crate::measures::stability::{Stability, StabilityError, Support, SupportPhase};
use crate::mechanics::equilibrium::State;
use crate::mechanics::kinematics::joint_held_by_friction;
use crate::mechanics::{ContactSpec, Equilibrium, EquilibriumError, Model, ModelError, Solver};
use crate::vehicle::stance::Stance;
use crate::vehicle::{Steering, Vehicle};

/// A vehicle ready to be evaluated many times (a sweep, a monitor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluator {
    model: Model,
    /// The rigid geometry in the rear body's frame.
    stance: Stance,
    /// The closed-form support, for a rigid body on rigid contacts.
    rigid: Option<Support>,
    /// The equilibrium on level ground, where every other one starts.
    level: State,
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
    /// No equilibrium even on level ground.
    #[error("no equilibrium on level ground: {0}")]
    Level(EquilibriumError),
}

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
        let solver = Solver::new(&model, &Flat);
        let mut level = State::REFERENCE;
        solver
            .solve(
                &mut level,
                DVec3::new(0.0, 0.0, -crate::STANDARD_GRAVITY_M_S2),
            )
            .map_err(EvaluatorError::Level)?;
        Ok(Self {
            held: joint_held_by_friction(&model),
            model,
            stance,
            rigid,
            level,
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

    /// True when a free joint is held by friction alone (no friction-free answer).
    pub fn held_by_friction(&self) -> bool {
        self.held
    }

    /// The equilibrium under `g` (m/s^2, in the rear body's frame on the
    /// ground), reached from level ground.
    pub fn equilibrium(&self, g: DVec3) -> Result<Equilibrium, EquilibriumError> {
        let solver = Solver::new(&self.model, &Flat);
        let mut s = self.level;
        solver.solve(&mut s, g)
    }

    /// Indices and margins under `g`.
    pub fn evaluate(&self, g: DVec3) -> Result<Stability, StabilityError> {
        if let Some(s) = &self.rigid {
            return s.evaluate(g);
        }
        if !(g.is_finite() && g.z < 0.0) {
            return Err(StabilityError::GravityNotIntoGround { normal_m_s2: g.z });
        }
        if self.held {
            return Err(StabilityError::HeldByFriction);
        }
        let eq = self.equilibrium(g).map_err(no_equilibrium)?;
        let m = modes(&self.model, &eq, g);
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
                crate::measures::stability::EdgeSide::Right
            } else {
                crate::measures::stability::EdgeSide::Left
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

    /// Wheel loads under `g`.
    pub fn wheel_loads(&self, g: DVec3) -> Result<WheelLoads, LoadError> {
        if self.held {
            return Err(LoadError::HeldByFriction);
        }
        let eq = self.equilibrium(g).map_err(|_| LoadError::Tipping)?;
        Ok(WheelLoads::of(&self.model, &eq, g))
    }

    /// Energy stability margin under `g`.
    pub fn energy_margin(&self, g: DVec3) -> Result<EnergyMargin, StabilityError> {
        if let Some(s) = &self.rigid {
            return s.energy_margin(g);
        }
        if self.held {
            return Err(StabilityError::HeldByFriction);
        }
        let eq = self.equilibrium(g).map_err(no_equilibrium)?;
        let m = modes(&self.model, &eq, g);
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
