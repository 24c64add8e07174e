//! A vehicle with its steering fixed, as the statics core sees it: bodies,
//! the joint between them, and the tyres (MODEL section 10).
//!
//! Everything is in the model frame: the rear body's frame (conventional:
//! the chassis) on level ground in the reference configuration, origin at
//! the rear axle centre on the ground, x forward, y left, z up. The front
//! body's points are given in that frame at joint angle zero.
//!
//! The reference configuration is the vehicle as its dimensions are
//! measured: standing on level ground with its tyres loaded. Each tyre's
//! static load is the share of the weight that springs of the tyres'
//! stiffness at the contact centres give it (the least of the sum of
//! load^2 / stiffness that balances the weight, and the joint's moment);
//! its spring's free length follows, so that the reference configuration
//! is the exact equilibrium on level ground.

use glam::{DVec2, DVec3};

use super::linalg::{lu_solve, Mat7, Vec7, ZERO7, ZERO77};
use super::tyre_law::TyreContact;
use crate::vehicle::{Body, PlacedTank, Steered, Steering, Vehicle, MAX_TANKS};

/// The tangential condition of an axle's wheels on the ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wheels {
    /// The contact does not move along the ground while loaded.
    Braked,
    /// Free along the wheel's heading, not sideways.
    Rolling,
    /// Driveline locked through an open differential: the axle's two wheels
    /// turn only in opposite directions, equally (not sideways either). A
    /// lifted wheel spins freely, so the other then rolls.
    Differential,
}

impl Wheels {
    /// The name used in vehicle files.
    pub fn name(self) -> &'static str {
        match self {
            Wheels::Braked => "braked",
            Wheels::Rolling => "rolling",
            Wheels::Differential => "differential",
        }
    }
}

/// How the tyres meet the ground: tangential condition and tyre law per
/// axle, radial stiffness per tyre (`None`: rigid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpec {
    /// Rear axle's wheels.
    pub rear: Wheels,
    /// Front axle's wheels.
    pub front: Wheels,
    /// Radial stiffness, N/m: rear left, rear right, front left, front right;
    /// `None` for a rigid contact.
    pub stiffness_n_m: [Option<f64>; 4],
    /// The tyre law of the rear and the front axle's sprung tyres (rigid
    /// ones are rigid segments: [`RIGID_LAW`]).
    pub tyre_contact: [TyreContact; 2],
}

impl ContactSpec {
    /// The documented defaults: a conventional tractor has rolling front and
    /// braked rear wheels, an articulated one differentials on both axles;
    /// rigid contacts.
    pub fn defaults(vehicle: &Vehicle) -> Self {
        let (rear, front) = match vehicle {
            Vehicle::Conventional(_) => (Wheels::Braked, Wheels::Rolling),
            Vehicle::Articulated(_) => (Wheels::Differential, Wheels::Differential),
        };
        Self {
            rear,
            front,
            stiffness_n_m: [None; 4],
            tyre_contact: [TyreContact::Bed; 2],
        }
    }

    /// Every wheel braked, rigid contacts: the vehicle cannot roll away.
    pub fn braked() -> Self {
        Self {
            rear: Wheels::Braked,
            front: Wheels::Braked,
            stiffness_n_m: [None; 4],
            tyre_contact: [TyreContact::Bed; 2],
        }
    }

    /// True when every tyre is rigid.
    pub fn all_rigid(&self) -> bool {
        self.stiffness_n_m.iter().all(Option::is_none)
    }
}

/// Why a model cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The steering does not fit the vehicle.
    #[error(transparent)]
    Kinematics(#[from] crate::vehicle::KinematicsError),
    /// A tyre stiffness that is not positive and finite.
    #[error("tyre stiffness {value} N/m of tyre {index} must be positive and finite")]
    Stiffness {
        /// Tyre (rear left, rear right, front left, front right: 0..4).
        index: usize,
        /// The value, N/m.
        value: f64,
    },
    /// Springs of the tyres' stiffness cannot carry the vehicle on level
    /// ground with every tyre pressing (the stiffnesses are too uneven for
    /// where the centre of gravity is).
    #[error("tyre {index} would carry {load_n:.1} N on level ground: the tyre stiffnesses cannot carry this vehicle with every tyre down")]
    StaticLoad {
        /// Tyre (0..4).
        index: usize,
        /// The load springs of the given stiffness would give it, N.
        load_n: f64,
    },
}

/// A rigid body's mass, in the model frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyModel {
    /// Dry mass, kg (0 for a pivoting axle).
    pub mass_kg: f64,
    /// Dry centre of gravity, m.
    pub cg_m: DVec3,
    pub(crate) tanks: [Option<PlacedTank>; MAX_TANKS],
}

impl BodyModel {
    /// Mass with the liquid, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.mass_kg
            + self
                .tanks
                .iter()
                .flatten()
                .map(|t| t.liquid_kg)
                .sum::<f64>()
    }

    /// Centre of gravity with the liquid settled under `g` (model frame of
    /// the body, the gravity in that frame), m.
    pub(crate) fn cg_under(&self, g_body: DVec3) -> DVec3 {
        let mut m = self.mass_kg;
        let mut s = self.cg_m * self.mass_kg;
        for t in self.tanks.iter().flatten() {
            if t.liquid_kg > 0.0 {
                m += t.liquid_kg;
                s += t.liquid_cg_m(g_body) * t.liquid_kg;
            }
        }
        if m > 0.0 {
            s / m
        } else {
            self.cg_m
        }
    }
}

/// A revolute joint between the rear body (0) and the front body (1): free
/// about its axis between symmetric stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Revolute {
    /// A point of the axis, m.
    pub point_m: DVec3,
    /// Unit direction of the axis.
    pub axis: DVec3,
    /// The largest angle either way, rad; `None` without stops.
    pub stop_rad: Option<f64>,
}

/// How stiff a rigid contact is taken to be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rigidity {
    /// On a plane: a deflection of [`RIGID_DEFLECTION`] of the vehicle's
    /// size under the tyre's static load, the rigid limit within about a
    /// micro-radian.
    Plane,
    /// On uneven ground, where a rigid body on four contacts has no
    /// determinate answer: the stated stiff default, [`STIFF_DEFLECTION_M`]
    /// under the static load.
    Uneven,
}

/// One tyre: its contact segment on a radial spring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TyreModel {
    /// The body carrying it (0 rear, 1 front).
    pub body: usize,
    /// The contact segment's ends, m (z = 0 in the reference configuration).
    pub ends_m: [DVec3; 2],
    /// Unit direction of the wheel's axle (across the tyre, from end 0 to end 1).
    pub lateral: DVec3,
    /// Unit direction of rolling (the wheel's heading).
    pub forward: DVec3,
    /// Tangential condition.
    pub wheels: Wheels,
    /// 0 rear axle, 1 front axle.
    pub axle: usize,
    /// The tyre's radial stiffness from the vehicle file, N/m; `None` when rigid.
    pub given_stiffness_n_m: Option<f64>,
    /// The law: the file's for a sprung tyre, [`RIGID_LAW`] for a rigid one.
    pub law: TyreContact,
    /// Stiffness, N/m, and static load on level ground, N, for each
    /// [`Rigidity`] (the same for a sprung tyre).
    pub(crate) stiffness_n_m: [f64; 2],
    pub(crate) static_load_n: [f64; 2],
    /// The compression over which an `ends` spring takes hold, m, for each
    /// [`Rigidity`].
    pub(crate) onset_m: [f64; 2],
}

impl TyreModel {
    /// Contact centre, m.
    pub fn centre_m(&self) -> DVec3 {
        (self.ends_m[0] + self.ends_m[1]) * 0.5
    }

    /// Width of the contact segment, m.
    pub fn width_m(&self) -> f64 {
        (self.ends_m[1] - self.ends_m[0]).length()
    }

    /// True for a rigid contact.
    pub fn rigid(&self) -> bool {
        self.given_stiffness_n_m.is_none()
    }

    /// Radial stiffness, N/m, under `rigidity`.
    pub fn stiffness_n_m(&self, rigidity: Rigidity) -> f64 {
        self.stiffness_n_m[rigidity as usize]
    }

    /// Static load on level ground, N, under `rigidity`.
    pub fn static_load_n(&self, rigidity: Rigidity) -> f64 {
        self.static_load_n[rigidity as usize]
    }

    /// The spring's compression in the reference configuration, m.
    pub(crate) fn preload_m(&self, rigidity: Rigidity) -> f64 {
        self.static_load_n(rigidity) / self.stiffness_n_m(rigidity)
    }
}

/// A rigid contact on a plane deflects by this fraction of the vehicle's
/// size under a quarter of the weight: small enough that angles are within about
/// a micro-radian of the rigid limit, large enough that the stiffness keeps
/// the systems of seven unknowns well conditioned in f64 (the stiffness
/// over the weight's own is about a million).
pub const RIGID_DEFLECTION: f64 = 1e-6;

/// A rigid contact on uneven ground deflects by this under a quarter of the
/// weight, m (MODEL section 10): a rigid body on four contacts of uneven
/// ground is not determinate, so rigid tyres are given this stated stiff
/// spring there.
pub const STIFF_DEFLECTION_M: f64 = 1e-3;

/// The law of a rigid contact: two point springs at the segment's ends. A
/// rigid segment bears on whichever end touches; the bed converges to it
/// only as the cube root of its deflection (a bed deflecting 1 mm tips a
/// few degrees before the segment's edge), the ends linearly.
pub const RIGID_LAW: TyreContact = TyreContact::Ends;

/// The vehicle for the statics core.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    pub(crate) bodies: [BodyModel; 2],
    pub(crate) joint: Option<Revolute>,
    pub(crate) tyres: [TyreModel; 4],
    /// The vehicle's longitudinal axis (rear to front axle centre).
    pub(crate) longitudinal: DVec3,
    /// A length of the vehicle's size (its longer footprint side), m:
    /// scales rotations against translations in the solver.
    pub(crate) length_m: f64,
    pub(crate) mass_kg: f64,
}

fn v3(p: DVec2, z: f64) -> DVec3 {
    DVec3::new(p.x, p.y, z)
}

fn place_tank(t: &crate::vehicle::TankSpec, origin: DVec2, x: DVec2) -> PlacedTank {
    let y = crate::geometry::math::perp(x);
    let p = origin + x * t.at.forward_m + y * t.at.left_m;
    PlacedTank {
        floor_m: v3(p, t.at.height_m),
        x,
        size_m: DVec3::new(t.length_m, t.width_m, t.height_m),
        shape: t.shape,
        fill_fraction: t.fill_fraction,
        liquid_kg: t.liquid_kg(),
    }
}

/// The bodies and the joint of `vehicle` with `steering`, in the model
/// frame, and which body the front tyres are on.
fn bodies_of(vehicle: &Vehicle, steering: Steering) -> ([BodyModel; 2], Option<Revolute>, usize) {
    let blank = BodyModel {
        mass_kg: 0.0,
        cg_m: DVec3::ZERO,
        tanks: [None; MAX_TANKS],
    };
    let mut bodies = [blank; 2];
    match vehicle {
        Vehicle::Conventional(c) => {
            let s = c.spec();
            bodies[0].mass_kg = s.mass_kg;
            bodies[0].cg_m = DVec3::new(s.cg.forward_m, s.cg.left_m, s.cg.height_m);
            for (n, t) in c.tanks.iter().flatten().enumerate() {
                bodies[0].tanks[n] = Some(place_tank(t, DVec2::ZERO, DVec2::X));
            }
            let Some(p) = s.front_axle.pivot else {
                return (bodies, None, 0);
            };
            // The axle itself is taken as massless.
            let point = DVec3::new(s.wheelbase_m, 0.0, p.height_m);
            bodies[1].cg_m = point;
            let joint = Revolute {
                point_m: point,
                axis: DVec3::X,
                stop_rad: p.stop_rad,
            };
            (bodies, Some(joint), 1)
        }
        Vehicle::Articulated(a) => {
            let s = a.spec();
            let turn = match steering {
                Steering::Articulation { angle_rad } => crate::geometry::math::unit(angle_rad),
                Steering::Wheels(_) => DVec2::X,
            };
            let joint_xy = DVec2::new(s.rear.joint_to_axle_m, 0.0);
            let front_origin = joint_xy + turn * s.front.joint_to_axle_m;
            let fy = crate::geometry::math::perp(turn);
            let cg_f = front_origin + turn * s.front.cg.forward_m + fy * s.front.cg.left_m;
            bodies[0].mass_kg = s.rear.mass_kg;
            bodies[0].cg_m = DVec3::new(s.rear.cg.forward_m, s.rear.cg.left_m, s.rear.cg.height_m);
            let mut front = BodyModel {
                mass_kg: s.front.mass_kg,
                cg_m: v3(cg_f, s.front.cg.height_m),
                ..blank
            };
            let (mut nr, mut nf) = (0, 0);
            for t in a.tanks.iter().flatten() {
                if t.body == Body::Front {
                    front.tanks[nf] = Some(place_tank(t, front_origin, turn));
                    nf += 1;
                } else {
                    bodies[0].tanks[nr] = Some(place_tank(t, DVec2::ZERO, DVec2::X));
                    nr += 1;
                }
            }
            if let Some(rj) = s.roll_joint {
                bodies[1] = front;
                let joint = Revolute {
                    point_m: v3(joint_xy, rj.height_m),
                    axis: DVec3::X,
                    stop_rad: rj.stop_rad,
                };
                return (bodies, Some(joint), 1);
            }
            // Halves locked together: one body.
            let m = bodies[0].mass_kg + front.mass_kg;
            bodies[0].cg_m = (bodies[0].cg_m * bodies[0].mass_kg + front.cg_m * front.mass_kg) / m;
            bodies[0].mass_kg = m;
            for t in front.tanks.iter().flatten() {
                bodies[0].tanks[nr] = Some(*t);
                nr += 1;
            }
            (bodies, None, 0)
        }
    }
}

impl Model {
    /// The vehicle with `steering`, its contacts as `contacts` says.
    pub fn new(
        vehicle: &Vehicle,
        steering: Steering,
        contacts: &ContactSpec,
    ) -> Result<Self, ModelError> {
        for (index, k) in contacts.stiffness_n_m.iter().enumerate() {
            if let Some(value) = *k {
                if !(value.is_finite() && value > 0.0) {
                    return Err(ModelError::Stiffness { index, value });
                }
            }
        }
        let steered = Steered::new(vehicle, steering)?;
        let stance = steered.stance_in(crate::vehicle::stance::Frame2 {
            origin: DVec2::ZERO,
            x: DVec2::X,
        });
        let (bodies, joint, front_body) = bodies_of(vehicle, steering);
        let mass_kg = bodies[0].total_mass_kg() + bodies[1].total_mass_kg();
        let lo = stance
            .contacts
            .iter()
            .map(|s| s.a.min(s.b))
            .fold(DVec2::INFINITY, DVec2::min);
        let hi = stance
            .contacts
            .iter()
            .map(|s| s.a.max(s.b))
            .fold(DVec2::NEG_INFINITY, DVec2::max);
        let size = hi - lo;
        let length_m = size.x.max(size.y);
        let tyres = core::array::from_fn(|i| {
            let seg = stance.contacts[i];
            let lateral2 = (seg.b - seg.a).normalize();
            // The wheel's heading: across the segment, forward.
            let ahead = DVec2::new(-lateral2.y, lateral2.x);
            let forward2 = if ahead.x >= 0.0 { ahead } else { -ahead };
            let axle = i / 2;
            let given = contacts.stiffness_n_m[i];
            TyreModel {
                body: if i >= 2 { front_body } else { 0 },
                ends_m: [v3(seg.a, 0.0), v3(seg.b, 0.0)],
                lateral: v3(lateral2, 0.0),
                forward: v3(forward2, 0.0),
                wheels: if axle == 1 {
                    contacts.front
                } else {
                    contacts.rear
                },
                axle,
                given_stiffness_n_m: given,
                law: if given.is_some() {
                    contacts.tyre_contact[axle]
                } else {
                    RIGID_LAW
                },
                stiffness_n_m: [0.0; 2],
                static_load_n: [0.0; 2],
                onset_m: [0.0; 2],
            }
        });
        let mut model = Self {
            bodies,
            joint,
            tyres,
            longitudinal: v3(stance.longitudinal, 0.0),
            length_m,
            mass_kg,
        };
        model.set_stiffness()?;
        Ok(model)
    }

    /// Each tyre's stiffness and static load under both rigidities: rigid
    /// tyres are equal stiff springs, deflecting by the rigidity's
    /// deflection under an even share of the weight.
    fn set_stiffness(&mut self) -> Result<(), ModelError> {
        let w = self.mass_kg * crate::STANDARD_GRAVITY_M_S2;
        for rigidity in [Rigidity::Plane, Rigidity::Uneven] {
            let k: [f64; 4] = core::array::from_fn(|i| {
                self.tyres[i]
                    .given_stiffness_n_m
                    .unwrap_or(w / 4.0 / self.deflection_m(rigidity))
            });
            let loads = self.static_loads(&k)?;
            for (i, t) in self.tyres.iter_mut().enumerate() {
                t.static_load_n[rigidity as usize] = loads[i];
                t.stiffness_n_m[rigidity as usize] = k[i];
                t.onset_m[rigidity as usize] = super::tyre_law::ENDS_ONSET * (w / 4.0) / k[i];
            }
        }
        Ok(())
    }

    /// A rigid tyre's deflection under its static load, m.
    fn deflection_m(&self, rigidity: Rigidity) -> f64 {
        match rigidity {
            Rigidity::Plane => RIGID_DEFLECTION * self.length_m,
            Rigidity::Uneven => STIFF_DEFLECTION_M,
        }
    }

    /// The static loads on level ground of springs `k`: the least sum of
    /// load^2 / k that balances the weight (its force and moments about x
    /// and y) and, with a joint, the moment about the joint's axis of the
    /// front body's weight. Each tyre's spring is taken at its contact
    /// centre; where that would have a tyre pull (a centre of gravity near
    /// the support's edge, a wide steering), each tyre's two segment ends
    /// are taken instead (k / 2 each), the ends that would pull let go, and
    /// the tyre's load is its ends' sum.
    fn static_loads(&self, k: &[f64; 4]) -> Result<[f64; 4], ModelError> {
        let g = crate::STANDARD_GRAVITY_M_S2;
        let down = DVec3::new(0.0, 0.0, -g);
        let mut weight_moment = DVec3::ZERO;
        let mut w = 0.0;
        for b in self.bodies() {
            let m = b.total_mass_kg();
            w += m * g;
            weight_moment += b.cg_under(down) * (m * g);
        }
        let mut rhs = [w, weight_moment.y, weight_moment.x, 0.0];
        let joint_arm = self.joint.map(|j| {
            // Moment about the joint's axis of body 1's upward loads and
            // downward weight: z . (a x (p - j)).
            move |p: DVec3| DVec3::Z.dot(j.axis.cross(p - j.point_m))
        });
        let nr = if let Some(arm) = joint_arm {
            let b = &self.bodies[1];
            rhs[3] = arm(b.cg_under(down)) * b.total_mass_kg() * g;
            4
        } else {
            3
        };
        // Points: the four centres, or the eight ends.
        let solve = |pts: &[(DVec3, usize, f64)], on: &[bool]| -> Option<[f64; 8]> {
            let row = |p: &(DVec3, usize, f64)| -> [f64; 4] {
                let arm = match (&joint_arm, p.1) {
                    (Some(arm), 1) => arm(p.0),
                    _ => 0.0,
                };
                [1.0, p.0.y, p.0.x, arm]
            };
            let mut m: Mat7 = ZERO77;
            let mut r: Vec7 = ZERO7;
            for (p, &o) in pts.iter().zip(on) {
                if o {
                    let q = row(p);
                    for a in 0..nr {
                        for b in 0..nr {
                            m[a][b] += q[a] * p.2 * q[b];
                        }
                    }
                }
            }
            r[..nr].copy_from_slice(&rhs[..nr]);
            let mu = lu_solve(&m, &r, nr)?;
            let mut out = [0.0; 8];
            for (k, (p, &o)) in pts.iter().zip(on).enumerate() {
                if o {
                    let q = row(p);
                    out[k] = p.2 * (0..nr).map(|a| q[a] * mu[a]).sum::<f64>();
                }
            }
            Some(out)
        };
        let centres: [(DVec3, usize, f64); 4] =
            core::array::from_fn(|i| (self.tyres[i].centre_m(), self.tyres[i].body, k[i]));
        if let Some(n) = solve(&centres, &[true; 4]) {
            if n[..4].iter().all(|&x| x > 1e-6 * w) {
                return Ok([n[0], n[1], n[2], n[3]]);
            }
        }
        let ends: [(DVec3, usize, f64); 8] = core::array::from_fn(|e| {
            let t = &self.tyres[e / 2];
            (t.ends_m[e % 2], t.body, 0.5 * k[e / 2])
        });
        let mut on = [true; 8];
        for _ in 0..16 {
            let Some(n) = solve(&ends, &on) else { break };
            // Drop the end that pulls most; when none pulls, done.
            let worst = (0..8)
                .filter(|&e| on[e])
                .min_by(|&a, &b| n[a].total_cmp(&n[b]))
                .filter(|&e| n[e] < 0.0);
            match worst {
                Some(e) => on[e] = false,
                None => {
                    let loads: [f64; 4] = core::array::from_fn(|i| n[2 * i] + n[2 * i + 1]);
                    for (index, &load_n) in loads.iter().enumerate() {
                        if !(load_n >= 0.0) {
                            return Err(ModelError::StaticLoad { index, load_n });
                        }
                    }
                    return Ok(loads);
                }
            }
        }
        Err(ModelError::StaticLoad {
            index: 0,
            load_n: f64::NAN,
        })
    }

    /// Total mass with liquid, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// The bodies: the rear body (or the whole vehicle), and the front body
    /// when there is a joint.
    pub fn bodies(&self) -> &[BodyModel] {
        if self.joint.is_some() {
            &self.bodies
        } else {
            &self.bodies[..1]
        }
    }

    /// The joint, if the vehicle has one.
    pub fn joint(&self) -> Option<&Revolute> {
        self.joint.as_ref()
    }

    /// The tyres: rear left, rear right, front left, front right.
    pub fn tyres(&self) -> &[TyreModel; 4] {
        &self.tyres
    }

    /// A length of the vehicle's size, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// The vehicle's longitudinal axis in the ground's plane (unit).
    pub fn longitudinal2(&self) -> DVec2 {
        self.longitudinal.truncate()
    }

    /// Number of generalised coordinates: 6, or 7 with a joint.
    pub(crate) fn dof(&self) -> usize {
        if self.joint.is_some() {
            7
        } else {
            6
        }
    }

    /// True for a single rigid body on rigid contacts without liquid: the
    /// case whose tipping has the closed forms of MODEL sections 5-6.
    pub fn is_rigid_body(&self) -> bool {
        self.joint.is_none() && self.tyres.iter().all(|t| t.rigid()) && !self.has_liquid()
    }

    /// True when some tyre is rigid.
    pub fn has_rigid_tyres(&self) -> bool {
        self.tyres.iter().any(|t| t.rigid())
    }

    /// True when a tank carries liquid.
    pub fn has_liquid(&self) -> bool {
        self.bodies
            .iter()
            .any(|b| b.tanks.iter().flatten().any(|t| t.liquid_kg > 0.0))
    }
}
