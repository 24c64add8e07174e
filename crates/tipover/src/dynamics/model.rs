//! The bodies of the dynamic model and their reduced coordinates (MODEL
//! section 11).
//!
//! The main body (a conventional tractor's chassis, an articulated
//! tractor's rear half) is free: 6 degrees of freedom. A second body hangs
//! on it: a conventional tractor's pivoting front axle, on a hinge along
//! the chassis's x axis through the pivot (1 more degree of freedom); an
//! articulated tractor's front half, turned by the articulation (fixed
//! here) about the steering joint's vertical axis and, with an oscillating
//! joint, rolling about the rear half's x axis at the joint's height (1
//! more). A conventional tractor without a pivot is one body.
//!
//! Frames: the main body's is the vehicle's body frame (origin at the rear
//! axle centre on the ground, x forward, y left, z up). The second body's
//! frame is the one its own data are given in: for the pivoting axle the
//! chassis's frame when the axle is level, for the front half its own
//! frame (origin at its axle centre on the ground). A point `r` of the
//! second body is at `p + R_x(beta) R_z(theta) (r - p_own)` in the main
//! body's frame, `p` the joint's point in the main frame, `p_own` in the
//! second's, `theta` the articulation.

use glam::{DMat3, DVec3};

use super::params::{
    DynamicSpec, FrictionLaw, ParamError, ParamProblem, SecondBody, StopLaw, TyreLaw,
};
use crate::vehicle::{CgSpec, Vehicle};
use crate::STANDARD_GRAVITY_M_S2;

/// Contact points of the model: two per tyre (the ends of its contact
/// segment), rear left (outer, inner), rear right (outer, inner), front
/// left, front right.
pub const POINTS: usize = 8;

/// The wheel of each contact point: 0 rear left, 1 rear right, 2 front
/// left, 3 front right.
pub const POINT_WHEEL: [usize; POINTS] = [0, 0, 1, 1, 2, 2, 3, 3];

/// An axle's tangential condition in the dynamic model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tangential {
    /// Braked: friction along the wheel's heading too.
    Braked,
    /// Rolling: no force along the heading.
    Rolling,
}

/// Each axle's tangential condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct AxleConditions {
    /// Rear axle.
    pub rear: Tangential,
    /// Front axle.
    pub front: Tangential,
}

/// A rigid body: mass, centre of gravity in its own frame, inertia about
/// that centre in its own axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Body {
    pub(crate) mass_kg: f64,
    pub(crate) cg_m: DVec3,
    pub(crate) inertia: DMat3,
}

/// The second body and its joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Second {
    pub(crate) body: Body,
    /// The joint's point in the main body's frame.
    pub(crate) joint_main_m: DVec3,
    /// The same point in the second body's frame.
    pub(crate) joint_own_m: DVec3,
    /// True when the joint's roll is a degree of freedom (pivot or
    /// oscillating joint); false for a front half fixed to the rear one.
    pub(crate) free: bool,
    /// The articulation's turn, R_z(theta).
    pub(crate) steer: DMat3,
    /// The second body's inertia turned by the articulation,
    /// R_z I R_z^T (its axes with the joint's roll at zero).
    pub(crate) steered_inertia: DMat3,
}

/// A contact point: one end of a tyre's contact segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Point {
    /// 0 the main body, 1 the second.
    pub(crate) body: usize,
    /// Position in that body's frame, m (on the ground in the level pose).
    pub(crate) at_m: DVec3,
    /// k, N/m.
    pub(crate) stiffness_n_m: f64,
    /// c, N s/m.
    pub(crate) damping_n_s_m: f64,
    /// N0, N.
    pub(crate) preload_n: f64,
    /// The point relative to its body's reference: the main body's centre
    /// of gravity, or the joint's point in the second body's frame, m.
    pub(crate) arm_m: DVec3,
    /// N0 / k: how far the spring is compressed at zero deflection, m.
    pub(crate) free_m: f64,
}

/// A joint's stops: angle and law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Stops {
    pub(crate) angle_rad: f64,
    pub(crate) law: StopLaw,
}

/// Why a dynamic model cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter is wrong.
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// A vehicle's dynamic model: its bodies, joint, contact points and laws,
/// checked. Build once; run many scenarios on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicModel {
    pub(crate) main: Body,
    pub(crate) second: Option<Second>,
    pub(crate) points: [Point; POINTS],
    pub(crate) stops: Option<Stops>,
    pub(crate) friction: FrictionLaw,
    pub(crate) mass_kg: f64,
    /// The front axle's distance ahead of the main frame's origin, m (the
    /// wheelbase; for an articulated tractor both joint-to-axle distances).
    pub(crate) front_axle_x_m: f64,
    /// Tyre centres' lateral positions (rear left, rear right, front
    /// left, front right), m.
    pub(crate) tyre_y_m: [f64; 4],
    /// The joint's axis and point, for the `roll` scenario: the line from
    /// the rear axle centre on the ground to the joint.
    pub(crate) roll_line: DVec3,
}

impl Body {
    /// The body with a point mass added at `at_m` (its frame): mass, centre
    /// of gravity and inertia (parallel axes) of the composite.
    fn add_point(&mut self, mass_kg: f64, at_m: DVec3) {
        if !(mass_kg > 0.0) {
            return;
        }
        let m = self.mass_kg + mass_kg;
        let cg = (self.cg_m * self.mass_kg + at_m * mass_kg) / m;
        let shift = |i: DMat3, mass: f64, d: DVec3| {
            i + (DMat3::from_diagonal(DVec3::splat(d.length_squared()))
                - DMat3::from_cols(d * d.x, d * d.y, d * d.z))
                * mass
        };
        self.inertia = shift(
            shift(self.inertia, self.mass_kg, self.cg_m - cg),
            mass_kg,
            at_m - cg,
        );
        self.mass_kg = m;
        self.cg_m = cg;
    }
}

/// The liquid of all tanks, kg.
fn liquid_kg(vehicle: &Vehicle) -> f64 {
    vehicle
        .tanks()
        .iter()
        .flatten()
        .map(crate::vehicle::TankSpec::liquid_kg)
        .sum()
}

/// A tank's liquid at rest on level ground: its centroid in its body's
/// frame, m. The dynamic model carries it there as a point mass (MODEL
/// section 11: the liquid's own motion is not modelled).
fn liquid_at_rest_m(t: &crate::vehicle::TankSpec) -> DVec3 {
    let down = DVec3::new(0.0, 0.0, -STANDARD_GRAVITY_M_S2);
    let c = match t.shape {
        crate::vehicle::TankShape::Box => crate::vehicle::box_liquid_centroid(
            DVec3::new(t.length_m, t.width_m, t.height_m),
            t.fill_fraction,
            down,
        ),
        crate::vehicle::TankShape::HorizontalCylinder => crate::vehicle::cylinder_liquid_centroid(
            t.length_m,
            t.height_m / 2.0,
            t.fill_fraction,
            down,
        ),
    };
    DVec3::new(t.at.forward_m, t.at.left_m, t.at.height_m) + c
}

fn body(mass_kg: f64, cg: CgSpec, inertia: DMat3) -> Body {
    Body {
        mass_kg,
        cg_m: DVec3::new(cg.forward_m, cg.left_m, cg.height_m),
        inertia,
    }
}

impl DynamicModel {
    /// The model of `vehicle` (straight ahead, added masses in its bodies)
    /// with the dynamic parameters `spec`, checked.
    pub fn new(vehicle: &Vehicle, spec: &DynamicSpec) -> Result<Self, ModelError> {
        spec.check_laws()?;
        let wrong = |field| ParamError::new(field, f64::NAN, ParamProblem::WrongBody);
        let total = vehicle.mass_kg() - liquid_kg(vehicle);
        let (mut main, mut second, stop_angle, layout) = match vehicle {
            Vehicle::Conventional(c) => {
                let s = c.spec();
                let cg = DVec3::new(s.cg.forward_m, s.cg.left_m, s.cg.height_m);
                let layout = Layout {
                    rear: (0.0, s.rear_axle.track_m, s.rear_axle.tyre_width_m, 0),
                    front: (
                        s.wheelbase_m,
                        s.front_axle.track_m,
                        s.front_axle.tyre_width_m,
                        usize::from(s.front_axle.pivot.is_some()),
                    ),
                };
                match (s.front_axle.pivot, spec.second) {
                    (None, SecondBody::None) => (
                        body(total, s.cg, spec.main_inertia.matrix()),
                        None,
                        None,
                        layout,
                    ),
                    (Some(p), SecondBody::PivotAxle(a)) => {
                        if !(a.mass_kg < total) {
                            return Err(ParamError::new(
                                "front_axle.mass_kg",
                                a.mass_kg,
                                ParamProblem::MassOutOfRange,
                            )
                            .into());
                        }
                        let ca = DVec3::new(a.cg.forward_m, a.cg.left_m, a.cg.height_m);
                        let mc = total - a.mass_kg;
                        let cc = (cg * total - ca * a.mass_kg) / mc;
                        if !(cc.z > 0.0) {
                            return Err(ParamError::new(
                                "front_axle.mass_kg",
                                a.mass_kg,
                                ParamProblem::ChassisBelowGround,
                            )
                            .into());
                        }
                        let joint = DVec3::new(s.wheelbase_m, 0.0, p.height_m);
                        (
                            Body {
                                mass_kg: mc,
                                cg_m: cc,
                                inertia: spec.main_inertia.matrix(),
                            },
                            Some(Second {
                                body: body(a.mass_kg, a.cg, a.inertia.matrix()),
                                joint_main_m: joint,
                                joint_own_m: joint,
                                free: true,
                                steer: DMat3::IDENTITY,
                                steered_inertia: a.inertia.matrix(),
                            }),
                            p.stop_rad,
                            layout,
                        )
                    }
                    (None, _) => return Err(wrong("dynamics.front_axle").into()),
                    (Some(_), _) => return Err(wrong("dynamics.front_axle").into()),
                }
            }
            Vehicle::Articulated(a) => {
                let s = a.spec();
                let SecondBody::FrontHalf(front_inertia) = spec.second else {
                    return Err(wrong("dynamics.front").into());
                };
                let h = s.roll_joint.map_or(0.0, |j| j.height_m);
                let (lb, lf) = (s.rear.joint_to_axle_m, s.front.joint_to_axle_m);
                let layout = Layout {
                    rear: (0.0, s.rear.track_m, s.rear.tyre_width_m, 0),
                    front: (0.0, s.front.track_m, s.front.tyre_width_m, 1),
                };
                (
                    body(s.rear.mass_kg, s.rear.cg, spec.main_inertia.matrix()),
                    Some(Second {
                        body: body(s.front.mass_kg, s.front.cg, front_inertia.matrix()),
                        joint_main_m: DVec3::new(lb, 0.0, h),
                        joint_own_m: DVec3::new(-lf, 0.0, h),
                        free: s.roll_joint.is_some(),
                        steer: DMat3::IDENTITY,
                        steered_inertia: front_inertia.matrix(),
                    }),
                    s.roll_joint.and_then(|j| j.stop_rad),
                    layout,
                )
            }
        };
        for t in vehicle.tanks().iter().flatten() {
            let on_second = t.body == crate::vehicle::Body::Front;
            let target = match (on_second, second.as_mut()) {
                (true, Some(s)) => &mut s.body,
                _ => &mut main,
            };
            target.add_point(t.liquid_kg(), liquid_at_rest_m(t));
        }
        if let Some(s) = second.as_mut() {
            s.steered_inertia = s.steer * s.body.inertia * s.steer.transpose();
        }
        let stops = match (stop_angle, spec.stop) {
            (None, _) => None,
            (Some(angle_rad), Some(law)) => Some(Stops { angle_rad, law }),
            (Some(a), None) => {
                return Err(ParamError::new("dynamics.stops", a, ParamProblem::StopsMissing).into())
            }
        };
        let mut m = Self {
            main,
            second,
            points: [Point {
                body: 0,
                at_m: DVec3::ZERO,
                stiffness_n_m: 0.0,
                damping_n_s_m: 0.0,
                preload_n: 0.0,
                arm_m: DVec3::ZERO,
                free_m: 0.0,
            }; POINTS],
            stops,
            friction: spec.friction,
            mass_kg: vehicle.mass_kg(),
            front_axle_x_m: 0.0,
            tyre_y_m: [0.0; 4],
            roll_line: DVec3::X,
        };
        m.place_points(&layout, &spec.rear_tyre, &spec.front_tyre);
        m.front_axle_x_m = m.point_main(4).x;
        m.roll_line = match &m.second {
            Some(s) if s.free => s.joint_main_m.normalize(),
            _ => DVec3::X,
        };
        m.set_preloads()?;
        Ok(m)
    }

    /// Contact points from the axles' layout.
    fn place_points(&mut self, layout: &Layout, rear: &TyreLaw, front: &TyreLaw) {
        let mut i = 0;
        for (axle, law) in [(layout.rear, rear), (layout.front, front)] {
            let (x, track, width, body) = axle;
            for side in [1.0, -1.0] {
                let yc = side * track / 2.0;
                self.tyre_y_m[i / 2] = yc;
                for end in [1.0, -1.0] {
                    self.points[i] = Point {
                        body,
                        at_m: DVec3::new(x, yc + side * end * width / 2.0, 0.0),
                        stiffness_n_m: law.stiffness_n_m / 2.0,
                        damping_n_s_m: law.damping_n_s_m / 2.0,
                        preload_n: 0.0,
                        arm_m: DVec3::ZERO,
                        free_m: 0.0,
                    };
                    let p = &mut self.points[i];
                    p.arm_m = match (&self.second, body) {
                        (Some(s), 1) => p.at_m - s.joint_own_m,
                        _ => p.at_m - self.main.cg_m,
                    };
                    i += 1;
                }
            }
        }
    }

    /// Point `i` in the main body's frame in the level pose.
    pub(crate) fn point_main(&self, i: usize) -> DVec3 {
        let p = &self.points[i];
        match (p.body, &self.second) {
            (1, Some(s)) => s.joint_main_m + s.steer * (p.at_m - s.joint_own_m),
            _ => p.at_m,
        }
    }

    /// The second body's centre of gravity in the main frame, level pose.
    fn second_cg_main(&self) -> Option<(f64, DVec3)> {
        self.second.as_ref().map(|s| {
            (
                s.body.mass_kg,
                s.joint_main_m + s.steer * (s.body.cg_m - s.joint_own_m),
            )
        })
    }

    /// The exact level static loads of the tyres (each point half its
    /// tyre's): the loads that balance the weight, its moments about the x
    /// and y axes and, with a free joint, the second body's moment about
    /// the joint's axis; of those, the least-squares one (equal springs'
    /// loads) where four tyres leave one free.
    fn set_preloads(&mut self) -> Result<(), ModelError> {
        let w = self.mass_kg * STANDARD_GRAVITY_M_S2;
        let mut cg = self.main.cg_m * self.main.mass_kg;
        if let Some((m, c)) = self.second_cg_main() {
            cg += c * m;
        }
        let cg = cg / self.mass_kg;
        let tyres: [DVec3; 4] =
            core::array::from_fn(|t| (self.point_main(2 * t) + self.point_main(2 * t + 1)) / 2.0);
        let mut rows = [[0.0; 4]; 4];
        let mut rhs = [0.0; 4];
        for t in 0..4 {
            rows[0][t] = 1.0;
            rows[1][t] = tyres[t].x;
            rows[2][t] = tyres[t].y;
        }
        rhs[0] = w;
        rhs[1] = w * cg.x;
        rhs[2] = w * cg.y;
        let mut n_rows = 3;
        if let Some(s) = self.second.filter(|s| s.free) {
            // Moments about the joint's x axis through its point, on the
            // second body (tyres 2 and 3): sum N (y - p_y) = m g (y_c - p_y).
            let (m, c) = self.second_cg_main().unwrap_or((0.0, DVec3::ZERO));
            for t in 2..4 {
                rows[3][t] = tyres[t].y - s.joint_main_m.y;
            }
            rhs[3] = m * STANDARD_GRAVITY_M_S2 * (c.y - s.joint_main_m.y);
            n_rows = 4;
        }
        let loads = min_norm(&rows, &rhs, n_rows);
        for (t, &n) in loads.iter().enumerate() {
            if !(n >= 0.0) {
                return Err(ParamError::new("cg", n, ParamProblem::NegativeLoad).into());
            }
            for p in &mut self.points[2 * t..2 * t + 2] {
                p.preload_n = n / 2.0;
                p.free_m = p.preload_n / p.stiffness_n_m;
            }
        }
        Ok(())
    }

    /// The vehicle's total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Each contact point's level static load N0, N.
    pub fn preloads_n(&self) -> [f64; POINTS] {
        core::array::from_fn(|i| self.points[i].preload_n)
    }

    /// Each contact point's position in the main body's frame in the level
    /// pose, m.
    pub fn points_m(&self) -> [DVec3; POINTS] {
        core::array::from_fn(|i| self.point_main(i))
    }

    /// True when the model has the joint's degree of freedom.
    pub fn has_joint(&self) -> bool {
        self.second.is_some_and(|s| s.free)
    }

    /// The joint's stop angle, rad, when it has stops.
    pub fn stop_rad(&self) -> Option<f64> {
        self.stops.map(|s| s.angle_rad)
    }

    /// The main body's centre of gravity in its frame, m.
    pub fn main_cg_m(&self) -> DVec3 {
        self.main.cg_m
    }

    /// The main body's mass, kg.
    pub fn main_mass_kg(&self) -> f64 {
        self.main.mass_kg
    }

    /// The joint's point in the main frame, m, when there is a second body.
    pub fn joint_m(&self) -> Option<DVec3> {
        self.second.map(|s| s.joint_main_m)
    }

    /// The friction law.
    pub fn friction(&self) -> FrictionLaw {
        self.friction
    }

    /// The same model with another friction law (checked).
    pub fn with_friction(&self, friction: FrictionLaw) -> Result<Self, ModelError> {
        let probe = DynamicSpec {
            main_inertia: super::params::Inertia::diagonal(1.0, 1.0, 1.0),
            second: SecondBody::None,
            rear_tyre: TyreLaw {
                stiffness_n_m: 1.0,
                damping_n_s_m: 0.0,
            },
            front_tyre: TyreLaw {
                stiffness_n_m: 1.0,
                damping_n_s_m: 0.0,
            },
            stop: None,
            friction,
        };
        probe.check_laws()?;
        Ok(Self { friction, ..*self })
    }

    /// The front axle's distance ahead of the rear axle centre, m.
    pub fn front_axle_x_m(&self) -> f64 {
        self.front_axle_x_m
    }
}

/// Where the axles are: (x of the axle centre in its body's frame, track,
/// tyre width, body).
struct Layout {
    rear: (f64, f64, f64, usize),
    front: (f64, f64, f64, usize),
}

/// The least-norm solution of the first `n` rows of `a x = b` (4 unknowns):
/// x = A^T (A A^T)^-1 b.
fn min_norm(a: &[[f64; 4]; 4], b: &[f64; 4], n: usize) -> [f64; 4] {
    let mut g = [[0.0; 4]; 4];
    for i in 0..n {
        for j in 0..n {
            g[i][j] = (0..4).map(|k| a[i][k] * a[j][k]).sum();
        }
    }
    let lambda = super::linalg::solve_spd_n::<4>(&g, b, n);
    core::array::from_fn(|k| (0..n).map(|i| a[i][k] * lambda[i]).sum())
}
