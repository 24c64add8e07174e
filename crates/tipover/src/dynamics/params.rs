//! The dynamic parameters of a vehicle (MODEL section 11): each body's
//! inertia, the pivoting axle's own mass, the tyres' damping, the stops'
//! law and the friction law. Checked once, when the model is built
//! ([`super::DynamicModel::new`]); a wrong value is a [`ParamError`] naming
//! the field.
//!
//! Estimates for values a user will not know are here too, each stated
//! with the rule it follows ([`Inertia::solid_box`], [`estimate`]): a caller
//! that uses one says so (the vehicle file's reader returns a note).

use glam::{DMat3, DVec3};

use crate::vehicle::{CgSpec, Vehicle, MAX_LENGTH_M, MAX_MASS_KG, MIN_MASS_KG};
use crate::STANDARD_GRAVITY_M_S2;

/// Largest principal moment of inertia accepted, kg m^2: a 1000 t body
/// 100 m long.
pub const MAX_INERTIA_KG_M2: f64 = 1e10;
/// Smallest principal moment of inertia accepted, kg m^2 (a gram at a
/// millimetre): below it the rotation of that body is faster than any step.
pub const MIN_INERTIA_KG_M2: f64 = 1e-9;
/// Largest tyre or stop stiffness or damping accepted (N/m, N s/m, N m/rad,
/// N m s/rad): far beyond any tyre or rubber stop.
pub const MAX_LAW_COEFFICIENT: f64 = 1e10;
/// Largest friction coefficient accepted (rubber on dry concrete is about 1).
pub const MAX_FRICTION_COEFFICIENT: f64 = 5.0;
/// Smallest regularising speed of the friction law accepted, m/s: below it
/// the law's slope mu N / eps asks for steps far below a microsecond.
pub const MIN_FRICTION_EPS_M_S: f64 = 1e-5;
/// Largest regularising speed accepted, m/s: beyond it the law is no
/// friction at all at a vehicle's speeds.
pub const MAX_FRICTION_EPS_M_S: f64 = 10.0;

/// An inertia tensor about a body's centre of gravity, in that body's
/// axes, kg m^2. The off-diagonal entries are the tensor's own (minus the
/// products of inertia: `xy_kg_m2` = -integral of x y dm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// About the body's x axis, kg m^2.
    pub xx_kg_m2: f64,
    /// About y, kg m^2.
    pub yy_kg_m2: f64,
    /// About z, kg m^2.
    pub zz_kg_m2: f64,
    /// Tensor entry xy, kg m^2.
    pub xy_kg_m2: f64,
    /// Tensor entry xz, kg m^2.
    pub xz_kg_m2: f64,
    /// Tensor entry yz, kg m^2.
    pub yz_kg_m2: f64,
}

impl Inertia {
    /// A diagonal tensor (principal axes along the body's), kg m^2.
    pub fn diagonal(xx_kg_m2: f64, yy_kg_m2: f64, zz_kg_m2: f64) -> Self {
        Self {
            xx_kg_m2,
            yy_kg_m2,
            zz_kg_m2,
            xy_kg_m2: 0.0,
            xz_kg_m2: 0.0,
            yz_kg_m2: 0.0,
        }
    }

    /// A uniform solid box of `mass_kg` with sides `length_m` (x),
    /// `width_m` (y) and `height_m` (z): I_xx = m (w^2 + h^2) / 12 and so on.
    pub fn solid_box(mass_kg: f64, length_m: f64, width_m: f64, height_m: f64) -> Self {
        let (l2, w2, h2) = (length_m * length_m, width_m * width_m, height_m * height_m);
        let k = mass_kg / 12.0;
        Self::diagonal(k * (w2 + h2), k * (l2 + h2), k * (l2 + w2))
    }

    /// The tensor as a matrix, kg m^2.
    pub fn matrix(&self) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(self.xx_kg_m2, self.xy_kg_m2, self.xz_kg_m2),
            DVec3::new(self.xy_kg_m2, self.yy_kg_m2, self.yz_kg_m2),
            DVec3::new(self.xz_kg_m2, self.yz_kg_m2, self.zz_kg_m2),
        )
    }

    /// This tensor plus a point mass `mass_kg` at `offset_m` from the
    /// centre of gravity it is about (parallel axes), kg m^2.
    pub fn plus_point(&self, mass_kg: f64, offset_m: DVec3) -> Self {
        let d = offset_m;
        Self {
            xx_kg_m2: self.xx_kg_m2 + mass_kg * (d.y * d.y + d.z * d.z),
            yy_kg_m2: self.yy_kg_m2 + mass_kg * (d.x * d.x + d.z * d.z),
            zz_kg_m2: self.zz_kg_m2 + mass_kg * (d.x * d.x + d.y * d.y),
            xy_kg_m2: self.xy_kg_m2 - mass_kg * d.x * d.y,
            xz_kg_m2: self.xz_kg_m2 - mass_kg * d.x * d.z,
            yz_kg_m2: self.yz_kg_m2 - mass_kg * d.y * d.z,
        }
    }

    /// Check the tensor of a rigid body: finite, positive definite within
    /// [`MIN_INERTIA_KG_M2`, `MAX_INERTIA_KG_M2`], and its principal
    /// moments obeying the triangle inequality (each at most the sum of the
    /// other two, which every real mass distribution does).
    pub fn check(&self, field: &'static str) -> Result<(), ParamError> {
        let entries = [
            self.xx_kg_m2,
            self.yy_kg_m2,
            self.zz_kg_m2,
            self.xy_kg_m2,
            self.xz_kg_m2,
            self.yz_kg_m2,
        ];
        for v in entries {
            if !v.is_finite() {
                return Err(ParamError::new(field, v, ParamProblem::NotFinite));
            }
        }
        let m = self.matrix();
        let (lo, hi) = principal_bounds(&m);
        if !(lo >= MIN_INERTIA_KG_M2 && hi <= MAX_INERTIA_KG_M2) {
            return Err(ParamError::new(
                field,
                if lo < MIN_INERTIA_KG_M2 { lo } else { hi },
                ParamProblem::InertiaOutOfRange,
            ));
        }
        // The triangle inequality on the diagonal in any axes: I_xx <= I_yy
        // + I_zz and the others (with a rounding allowance).
        let tol = 1e-9 * (self.xx_kg_m2 + self.yy_kg_m2 + self.zz_kg_m2);
        let (a, b, c) = (self.xx_kg_m2, self.yy_kg_m2, self.zz_kg_m2);
        if a > b + c + tol || b > a + c + tol || c > a + b + tol {
            return Err(ParamError::new(
                field,
                a.max(b).max(c),
                ParamProblem::NotRigidBody,
            ));
        }
        Ok(())
    }
}

/// Smallest and largest eigenvalue of a symmetric 3 x 3 matrix (the
/// trigonometric closed form).
fn principal_bounds(m: &DMat3) -> (f64, f64) {
    let (a, b, c) = (m.x_axis.x, m.y_axis.y, m.z_axis.z);
    let (d, e, f) = (m.y_axis.x, m.z_axis.x, m.z_axis.y);
    let p1 = d * d + e * e + f * f;
    if p1 <= 1e-30 * (a * a + b * b + c * c) {
        return (a.min(b).min(c), a.max(b).max(c));
    }
    let q = (a + b + c) / 3.0;
    let p2 = (a - q) * (a - q) + (b - q) * (b - q) + (c - q) * (c - q) + 2.0 * p1;
    let p = libm::sqrt(p2 / 6.0);
    let bm = (*m - DMat3::from_diagonal(DVec3::splat(q))) * (1.0 / p);
    let r = (bm.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = libm::acos(r) / 3.0;
    let e1 = q + 2.0 * p * libm::cos(phi);
    let e3 = q + 2.0 * p * libm::cos(phi + 2.0 * core::f64::consts::PI / 3.0);
    (e3, e1)
}

/// A rigid body carried by a joint: its own mass, centre of gravity and
/// inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxleBody {
    /// Mass, kg; part of the vehicle's total mass (the chassis has the rest).
    pub mass_kg: f64,
    /// Centre of gravity in the chassis frame with the axle level, m.
    pub cg: CgSpec,
    /// Inertia about that centre of gravity, axle axes (the chassis's when
    /// level), kg m^2.
    pub inertia: Inertia,
}

/// A tyre's normal law: the whole tyre's coefficients; each of its two
/// contact points (at the ends of its contact segment) takes half.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TyreLaw {
    /// Radial stiffness of the tyre, N/m (each point: half).
    pub stiffness_n_m: f64,
    /// Radial damping of the tyre, N s/m (each point: half); zero allowed.
    pub damping_n_s_m: f64,
}

/// A joint's stops: one-sided spring and damper beyond the stop angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopLaw {
    /// Stiffness beyond the stop, N m/rad.
    pub stiffness_n_m_rad: f64,
    /// Damping while beyond the stop, N m s/rad; zero allowed.
    pub damping_n_m_s_rad: f64,
}

/// The regularised Coulomb law of the tyres' tangential forces:
/// F = -mu N tanh(v / eps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionLaw {
    /// Friction coefficient; zero allowed (no tangential force).
    pub mu: f64,
    /// Regularising slip speed, m/s.
    pub eps_m_s: f64,
}

/// The second body and what it needs beyond the vehicle's own data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SecondBody {
    /// A conventional tractor without a pivoting axle: one body.
    None,
    /// A conventional tractor's pivoting front axle.
    PivotAxle(AxleBody),
    /// An articulated tractor's front half (its mass and centre of gravity
    /// are the vehicle's): its inertia about its centre of gravity, front
    /// half axes, kg m^2.
    FrontHalf(Inertia),
}

/// Everything the dynamic model needs beyond the checked [`Vehicle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicSpec {
    /// Inertia of the main body about its own centre of gravity, its axes,
    /// kg m^2: the chassis of a conventional tractor (without a pivoting
    /// axle, which is [`SecondBody::PivotAxle`]), the rear half of an
    /// articulated one. Added masses included.
    pub main_inertia: Inertia,
    /// The body on the joint.
    pub second: SecondBody,
    /// Rear tyres.
    pub rear_tyre: TyreLaw,
    /// Front tyres.
    pub front_tyre: TyreLaw,
    /// The joint's stops; needed when the joint has a stop angle.
    pub stop: Option<StopLaw>,
    /// Friction at every contact point.
    pub friction: FrictionLaw,
}

/// What is wrong with a dynamic parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ParamProblem {
    /// NaN or infinite.
    #[error("must be a finite number")]
    NotFinite,
    /// Negative where zero or more is needed.
    #[error("must not be negative")]
    Negative,
    /// Zero or negative.
    #[error("must be greater than zero")]
    NotPositive,
    /// Beyond [`MAX_LAW_COEFFICIENT`].
    #[error("must be at most 1e10")]
    TooLarge,
    /// A principal moment outside [`MIN_INERTIA_KG_M2`, `MAX_INERTIA_KG_M2`].
    #[error("the tensor's principal moments must lie from 1e-9 to 1e10 kg m^2 (it must be positive definite)")]
    InertiaOutOfRange,
    /// Principal moments that no mass distribution has.
    #[error("no rigid body has these moments: each must be at most the sum of the other two")]
    NotRigidBody,
    /// A mass outside the vehicle's limits, or not less than the vehicle's.
    #[error("must be at least 0.001 kg and less than the vehicle's total mass")]
    MassOutOfRange,
    /// A position beyond [`MAX_LENGTH_M`].
    #[error("must be between -100 m and 100 m")]
    CoordinateOutOfRange,
    /// A friction coefficient beyond [`MAX_FRICTION_COEFFICIENT`].
    #[error("must be at most 5")]
    FrictionTooLarge,
    /// A regularising speed outside its limits.
    #[error("must be from 1e-5 m/s to 10 m/s")]
    EpsOutOfRange,
    /// The body does not fit the vehicle (a pivoting axle's data for a
    /// vehicle without one, none for a vehicle with one).
    #[error("does not fit the vehicle: a conventional tractor with a pivoting axle needs the axle's mass, centre of gravity and inertia, one without none; an articulated tractor needs its front half's inertia")]
    WrongBody,
    /// Stops needed (the joint has a stop angle) but not given.
    #[error("the joint has stops: their stiffness and damping are needed")]
    StopsMissing,
    /// The chassis left after taking the axle away has its centre of
    /// gravity at or below the ground.
    #[error("leaves the chassis (the vehicle less the axle) with its centre of gravity at or below the ground")]
    ChassisBelowGround,
    /// Level static loads that pull: the vehicle cannot stand on its wheels.
    #[error("gives a tyre a negative load on level ground: the vehicle does not stand on its four wheels")]
    NegativeLoad,
}

/// A dynamic parameter that cannot describe a vehicle.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("`{field}` = {value}: {problem}")]
pub struct ParamError {
    /// Field path (`dynamics.front_axle.mass_kg` in a file).
    pub field: &'static str,
    /// The value, SI.
    pub value: f64,
    /// What is wrong.
    pub problem: ParamProblem,
}

impl ParamError {
    pub(crate) fn new(field: &'static str, value: f64, problem: ParamProblem) -> Self {
        Self {
            field,
            value,
            problem,
        }
    }
}

/// A law coefficient: finite, in [0, MAX] (or (0, MAX] when `positive`).
pub(crate) fn coefficient(field: &'static str, v: f64, positive: bool) -> Result<f64, ParamError> {
    if !v.is_finite() {
        return Err(ParamError::new(field, v, ParamProblem::NotFinite));
    }
    if positive && v <= 0.0 {
        return Err(ParamError::new(field, v, ParamProblem::NotPositive));
    }
    if v < 0.0 {
        return Err(ParamError::new(field, v, ParamProblem::Negative));
    }
    if v > MAX_LAW_COEFFICIENT {
        return Err(ParamError::new(field, v, ParamProblem::TooLarge));
    }
    Ok(v)
}

impl DynamicSpec {
    /// Check every field that needs no vehicle.
    pub(crate) fn check_laws(&self) -> Result<(), ParamError> {
        self.main_inertia.check("main_inertia")?;
        for (law, k, c) in [
            (
                &self.rear_tyre,
                "rear_tyre.stiffness_n_m",
                "rear_tyre.damping_n_s_m",
            ),
            (
                &self.front_tyre,
                "front_tyre.stiffness_n_m",
                "front_tyre.damping_n_s_m",
            ),
        ] {
            coefficient(k, law.stiffness_n_m, true)?;
            coefficient(c, law.damping_n_s_m, false)?;
        }
        if let Some(s) = &self.stop {
            coefficient("stop.stiffness_n_m_rad", s.stiffness_n_m_rad, true)?;
            coefficient("stop.damping_n_m_s_rad", s.damping_n_m_s_rad, false)?;
        }
        let f = &self.friction;
        if !f.mu.is_finite() {
            return Err(ParamError::new(
                "friction.mu",
                f.mu,
                ParamProblem::NotFinite,
            ));
        }
        if f.mu < 0.0 {
            return Err(ParamError::new("friction.mu", f.mu, ParamProblem::Negative));
        }
        if f.mu > MAX_FRICTION_COEFFICIENT {
            return Err(ParamError::new(
                "friction.mu",
                f.mu,
                ParamProblem::FrictionTooLarge,
            ));
        }
        if !(MIN_FRICTION_EPS_M_S..=MAX_FRICTION_EPS_M_S).contains(&f.eps_m_s) {
            return Err(ParamError::new(
                "friction.eps_m_s",
                f.eps_m_s,
                ParamProblem::EpsOutOfRange,
            ));
        }
        match &self.second {
            SecondBody::None => {}
            SecondBody::FrontHalf(i) => i.check("front_half.inertia")?,
            SecondBody::PivotAxle(a) => {
                if !(a.mass_kg.is_finite() && (MIN_MASS_KG..=MAX_MASS_KG).contains(&a.mass_kg)) {
                    return Err(ParamError::new(
                        "front_axle.mass_kg",
                        a.mass_kg,
                        ParamProblem::MassOutOfRange,
                    ));
                }
                for (field, v) in [
                    ("front_axle.cg.forward_m", a.cg.forward_m),
                    ("front_axle.cg.left_m", a.cg.left_m),
                    ("front_axle.cg.height_m", a.cg.height_m),
                ] {
                    if !v.is_finite() {
                        return Err(ParamError::new(field, v, ParamProblem::NotFinite));
                    }
                    if v.abs() > MAX_LENGTH_M {
                        return Err(ParamError::new(
                            field,
                            v,
                            ParamProblem::CoordinateOutOfRange,
                        ));
                    }
                }
                a.inertia.check("front_axle.inertia")?;
            }
        }
        Ok(())
    }
}

/// Estimates of dynamic parameters a user is not likely to know, each a
/// stated rule (MODEL section 11). Each gives a physical value, never zero.
pub mod estimate {
    use super::*;

    /// Static deflection of a tyre under its share of the weight that the
    /// stiffness estimate is made for, m (25 mm: a loaded agricultural
    /// tyre's radial deflection is 15 to 40 mm).
    pub const TYRE_DEFLECTION_M: f64 = 0.025;
    /// Damping ratio of the vertical bounce on the tyres that the damping
    /// estimate is made for (0.3: pneumatic tyres give 0.05 to 0.1 alone,
    /// the seats and the structure more; the shipped example is 0.31).
    pub const TYRE_DAMPING_RATIO: f64 = 0.3;
    /// Share of a conventional tractor's mass taken by its pivoting front
    /// axle with its wheels when not given (6 %, the shipped example's 60
    /// of 950 kg).
    pub const AXLE_MASS_FRACTION: f64 = 0.06;
    /// Stop stiffness for a joint whose stops are not given, as a multiple
    /// of the vehicle's weight times its (rear) track, N m/rad per N m: a
    /// stiff rubber stop (the shipped example's 2e5 N m/rad is 27 times its
    /// 9316 N times 0.8 m).
    pub const STOP_STIFFNESS_PER_WEIGHT_TRACK: f64 = 25.0;
    /// Stop damping as a fraction of the stop stiffness, s (the example's
    /// 2e3 / 2e5 = 0.01 s).
    pub const STOP_DAMPING_TIME_S: f64 = 0.01;

    /// Radial stiffness of each tyre, N/m: the stiffness that deflects it by
    /// [`TYRE_DEFLECTION_M`] under a quarter of the vehicle's weight (the
    /// same for all four tyres).
    pub fn tyre_stiffness_n_m(vehicle: &Vehicle) -> f64 {
        vehicle.mass_kg() * STANDARD_GRAVITY_M_S2 / 4.0 / TYRE_DEFLECTION_M
    }

    /// Radial damping of each tyre, N s/m: [`TYRE_DAMPING_RATIO`] of the
    /// critical damping of a quarter of the vehicle's mass on one tyre of
    /// `stiffness_n_m`.
    pub fn tyre_damping_n_s_m(vehicle: &Vehicle, stiffness_n_m: f64) -> f64 {
        2.0 * TYRE_DAMPING_RATIO * libm::sqrt(stiffness_n_m * vehicle.mass_kg() / 4.0)
    }

    /// The stops' law when not given: [`STOP_STIFFNESS_PER_WEIGHT_TRACK`]
    /// times the weight times the rear track, damped over
    /// [`STOP_DAMPING_TIME_S`].
    pub fn stop(vehicle: &Vehicle) -> StopLaw {
        let track = match vehicle {
            Vehicle::Conventional(c) => c.spec().rear_axle.track_m,
            Vehicle::Articulated(a) => a.spec().rear.track_m,
        };
        let k = STOP_STIFFNESS_PER_WEIGHT_TRACK * vehicle.mass_kg() * STANDARD_GRAVITY_M_S2 * track;
        StopLaw {
            stiffness_n_m_rad: k,
            damping_n_m_s_rad: k * STOP_DAMPING_TIME_S,
        }
    }

    /// A body's inertia as a uniform solid box of its mass: as long as its
    /// axles are apart plus a tyre's width (wheelbase + the wider tyre's
    /// width, or for a half twice its joint-to-axle distance), as wide as
    /// its widest track plus that tyre's width, and twice its centre of
    /// gravity's height high.
    pub fn box_inertia(mass_kg: f64, length_m: f64, width_m: f64, cg_height_m: f64) -> Inertia {
        Inertia::solid_box(mass_kg, length_m, width_m, 2.0 * cg_height_m)
    }

    /// A conventional tractor's chassis (the whole vehicle less
    /// `axle_mass_kg`) as a box ([`box_inertia`]), with the chassis's own
    /// centre of gravity height.
    pub fn chassis_inertia(
        spec: &crate::vehicle::ConventionalSpec,
        chassis_mass_kg: f64,
        chassis_cg_height_m: f64,
    ) -> Inertia {
        let f = &spec.front_axle;
        let r = &spec.rear_axle;
        let length = spec.wheelbase_m + f.tyre_width_m.max(r.tyre_width_m);
        let width = (f.track_m + f.tyre_width_m).max(r.track_m + r.tyre_width_m);
        box_inertia(chassis_mass_kg, length, width, chassis_cg_height_m)
    }

    /// An articulated tractor's half as a box ([`box_inertia`]) twice its
    /// joint-to-axle distance long.
    pub fn half_inertia(half: &crate::vehicle::HalfSpec) -> Inertia {
        box_inertia(
            half.mass_kg,
            2.0 * half.joint_to_axle_m,
            half.track_m + half.tyre_width_m,
            half.cg.height_m,
        )
    }

    /// A conventional tractor's pivoting front axle when not given:
    /// [`AXLE_MASS_FRACTION`] of the mass, its centre of gravity on the
    /// front axle's centre line at two thirds of the pivot's height, and
    /// the inertia of a bar as long as the front track plus a tyre's width
    /// and as deep (along x and z) as twice that height.
    pub fn pivot_axle(spec: &crate::vehicle::ConventionalSpec, pivot_height_m: f64) -> AxleBody {
        let mass_kg = AXLE_MASS_FRACTION * spec.mass_kg;
        let h = 2.0 * pivot_height_m / 3.0;
        let length = spec.front_axle.track_m + spec.front_axle.tyre_width_m;
        let depth = 2.0 * h;
        AxleBody {
            mass_kg,
            cg: CgSpec {
                forward_m: spec.wheelbase_m,
                left_m: 0.0,
                height_m: h,
            },
            inertia: Inertia::solid_box(mass_kg, depth, length, depth),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_has_the_textbook_moments() {
        let i = Inertia::solid_box(12.0, 1.0, 2.0, 3.0);
        assert!((i.xx_kg_m2 - 13.0).abs() < 1e-12);
        assert!((i.yy_kg_m2 - 10.0).abs() < 1e-12);
        assert!((i.zz_kg_m2 - 5.0).abs() < 1e-12);
        assert!(i.check("i").is_ok());
    }

    #[test]
    fn impossible_tensors_are_refused() {
        let flat = Inertia::diagonal(1.0, 1.0, 3.0);
        assert_eq!(
            flat.check("i").unwrap_err().problem,
            ParamProblem::NotRigidBody
        );
        let mut indefinite = Inertia::diagonal(1.0, 1.0, 1.0);
        indefinite.xy_kg_m2 = 2.0;
        assert_eq!(
            indefinite.check("i").unwrap_err().problem,
            ParamProblem::InertiaOutOfRange
        );
        let nan = Inertia::diagonal(f64::NAN, 1.0, 1.0);
        assert_eq!(nan.check("i").unwrap_err().problem, ParamProblem::NotFinite);
    }

    #[test]
    fn principal_moments_of_a_turned_tensor() {
        // diag(1, 2, 3) turned about z by 30 degrees.
        let r = DMat3::from_rotation_z(core::f64::consts::FRAC_PI_6);
        let m = r * DMat3::from_diagonal(DVec3::new(1.0, 2.0, 3.0)) * r.transpose();
        let (lo, hi) = principal_bounds(&m);
        assert!((lo - 1.0).abs() < 1e-12 && (hi - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_point_mass_adds_its_parallel_axis_terms() {
        let i = Inertia::diagonal(1.0, 1.0, 1.0).plus_point(2.0, DVec3::new(1.0, 2.0, 0.0));
        assert!((i.xx_kg_m2 - 9.0).abs() < 1e-12);
        assert!((i.yy_kg_m2 - 3.0).abs() < 1e-12);
        assert!((i.zz_kg_m2 - 11.0).abs() < 1e-12);
        assert!((i.xy_kg_m2 + 4.0).abs() < 1e-12);
    }
}
