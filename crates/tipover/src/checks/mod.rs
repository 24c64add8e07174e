//! Test-station and field procedures (MODEL section 14): the calculations
//! people who decide whether a tractor is safe to sell or to use on a slope
//! do by hand or in spreadsheets, each with its inputs named as its
//! procedure names them, its result and, where the procedure has one, its
//! verdict.
//!
//! - [`axle_weighing`]: the centre of gravity from axle loads on level
//!   ground and with one axle raised, with its uncertainty.
//! - [`ballast`]: the operator manuals' ballast and axle-load calculation
//!   for front- and rear-mounted implements.
//! - [`lateral`]: the narrow-track tractor codes' lateral stability test on
//!   the tilting platform of the statics core, beside the static
//!   overturning angle as tipover reads ISO 16231-2.
//! - [`rolling`]: the codes' non-continuous rolling calculation, a planar
//!   sequence of rotations about successive contact points (`no_std`,
//!   allocation-free).
//!
//! No I/O: every procedure takes numbers and returns numbers. Each states
//! the document and clause it follows ([`Clause`]) and whether the clause's
//! text was at hand when it was written: where it was not, the output says
//! so rather than pass a reading off as the text.

pub mod axle_weighing;
pub mod ballast;
pub mod lateral;
pub mod rolling;

/// Which procedure an input or a result belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Procedure {
    /// Centre of gravity from axle weighing.
    AxleWeighing,
    /// Ballast and axle loads with implements.
    Ballast,
    /// Lateral stability on the tilting platform.
    Lateral,
    /// Non-continuous rolling.
    Rolling,
}

impl Procedure {
    /// Name as the CLI's subcommand gives it.
    pub fn name(self) -> &'static str {
        match self {
            Procedure::AxleWeighing => "cog",
            Procedure::Ballast => "ballast",
            Procedure::Lateral => "lateral",
            Procedure::Rolling => "rolling",
        }
    }
}

impl core::fmt::Display for Procedure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Procedure::AxleWeighing => "centre of gravity from axle weighing",
            Procedure::Ballast => "ballast and axle loads",
            Procedure::Lateral => "lateral stability test",
            Procedure::Rolling => "non-continuous rolling",
        })
    }
}

/// The document and clause a procedure follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Clause {
    /// The document and its edition.
    pub document: &'static str,
    /// The clause.
    pub clause: &'static str,
    /// What was found of the clause's text when the procedure was written,
    /// and what is tipover's reading rather than the text.
    pub status: &'static str,
}

/// An input that is missing, out of its range, or inconsistent with the
/// others; each names the input (as the vehicle file, the measurement file
/// or the CLI calls it) and the procedure that needs it.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A needed input is not given.
    #[error("{procedure} needs `{input}`: {why}")]
    Missing {
        /// The procedure.
        procedure: Procedure,
        /// The input's name.
        input: &'static str,
        /// What it is and where it is given.
        why: &'static str,
    },
    /// An input outside its range (or not finite).
    #[error(
        "{procedure}: `{input}` = {value}: it must be a finite number in [{min}, {max}] {unit}"
    )]
    OutOfRange {
        /// The procedure.
        procedure: Procedure,
        /// The input's name.
        input: &'static str,
        /// The value given, in the unit below.
        value: f64,
        /// Least value allowed.
        min: f64,
        /// Largest value allowed.
        max: f64,
        /// The unit of the three numbers.
        unit: &'static str,
    },
    /// Inputs that cannot hold together.
    #[error("{procedure}: {what}")]
    Inconsistent {
        /// The procedure.
        procedure: Procedure,
        /// What does not hold together.
        what: &'static str,
    },
    /// The procedure is not written for this kind of vehicle.
    #[error("{procedure} is not written for {kind} tractors: {why}")]
    Unsupported {
        /// The procedure.
        procedure: Procedure,
        /// The vehicle's kind.
        kind: &'static str,
        /// Why.
        why: &'static str,
    },
}

/// Check that `value` is finite and within `[min, max]`.
pub(crate) fn within(
    procedure: Procedure,
    input: &'static str,
    value: f64,
    min: f64,
    max: f64,
    unit: &'static str,
) -> Result<f64, InputError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(InputError::OutOfRange {
            procedure,
            input,
            value,
            min,
            max,
            unit,
        })
    }
}

/// Largest load on a scale or an axle, N (a 1000 t vehicle's weight).
pub const MAX_LOAD_N: f64 = 1e7;
/// Largest length any procedure takes, m.
pub const MAX_LENGTH_M: f64 = 100.0;
/// Largest mass any procedure takes, kg (as [`crate::vehicle::MAX_MASS_KG`]).
pub const MAX_MASS_KG: f64 = crate::vehicle::MAX_MASS_KG;

/// A point of the vehicle that strikes the slope when it overturns (the
/// protective structure's or the bonnet's), in the vehicle's frame: its
/// height above the ground, its width between the left and right points of
/// impact, and its position forward of the rear axle centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactPoint {
    /// Height of the point of impact above the ground, m.
    pub height_m: f64,
    /// Width between the right and left points of impact, m.
    pub width_m: f64,
    /// Forward of the rear axle centre, m (negative behind it).
    pub forward_m: f64,
}

/// What the procedures need beyond the vehicle's geometry and masses: the
/// `[check]` table of a vehicle file (`vehicles/README.md`). Each is
/// optional there; a procedure that needs one that is missing says which.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleData {
    /// Permitted front axle load, kg.
    pub permitted_front_axle_kg: Option<f64>,
    /// Permitted rear axle load, kg.
    pub permitted_rear_axle_kg: Option<f64>,
    /// Permitted total mass, kg.
    pub permitted_total_kg: Option<f64>,
    /// Load capacity of one front tyre, kg.
    pub front_tyre_capacity_kg: Option<f64>,
    /// Load capacity of one rear tyre, kg.
    pub rear_tyre_capacity_kg: Option<f64>,
    /// Moment of inertia about the longitudinal axis through the centre of
    /// gravity, kg m^2 (the codes' Q).
    pub roll_inertia_kg_m2: Option<f64>,
    /// Height (outside diameter, loaded) of the front tyres, m (the codes' D2).
    pub front_tyre_height_m: Option<f64>,
    /// Height (outside diameter, loaded) of the rear tyres, m (the codes' D3).
    pub rear_tyre_height_m: Option<f64>,
    /// The protective structure's points of impact (the codes' H6, B6, L6).
    pub structure: Option<ImpactPoint>,
    /// The bonnet's points of impact (the codes' H7, B7, L7).
    pub bonnet: Option<ImpactPoint>,
}

impl VehicleData {
    /// Nothing known beyond the vehicle itself.
    pub const fn unknown() -> Self {
        Self {
            permitted_front_axle_kg: None,
            permitted_rear_axle_kg: None,
            permitted_total_kg: None,
            front_tyre_capacity_kg: None,
            rear_tyre_capacity_kg: None,
            roll_inertia_kg_m2: None,
            front_tyre_height_m: None,
            rear_tyre_height_m: None,
            structure: None,
            bonnet: None,
        }
    }
}

/// The pass or fail of one check, or why it was not made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The requirement is met.
    Pass,
    /// The requirement is not met.
    Fail,
    /// Not checked, and why (the missing input, where one is missing).
    NotChecked(&'static str),
}

impl Verdict {
    /// `pass`, `fail` or `not-checked`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::NotChecked(_) => "not-checked",
        }
    }

    /// Pass when `ok`, fail otherwise.
    pub fn of(ok: bool) -> Self {
        if ok {
            Verdict::Pass
        } else {
            Verdict::Fail
        }
    }
}
