//! The configuration of the vehicle and its increments (MODEL section 10).
//!
//! A configuration is the rear body's rotation R and translation t (a
//! model-frame point p of the rear body is at R p + t) and the joint angle
//! q; a front-body point p (given in the model frame at q = 0) is at
//! R (j + Q(q) (p - j)) + t, with Q(q) the turn by q about the joint's
//! axis through its point j.
//!
//! An increment is eps = (eps_t, eps_theta, eps_q): t + eps_t,
//! Exp(eps_theta) R (a turn about the world's axes, the rear body turning
//! about its origin t), q + eps_q. Rows and gradients are in these
//! coordinates: a point's velocity is v = eps_t + eps_theta x (P - t) +
//! eps_q A x (P - J) (the last for a front-body point, A and J the
//! joint's axis and point in the world).

use glam::{DMat3, DVec3};

use super::linalg::{Vec7, N, ZERO7};
use super::model::Model;

/// The pose of the vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Translation of the rear body, m.
    pub position_m: DVec3,
    /// Rotation of the rear body.
    pub rotation: DMat3,
    /// Joint angle, rad (positive turning the front body about the joint's
    /// axis anticlockwise, seen from behind along it).
    pub joint_rad: f64,
}

impl Config {
    /// The reference configuration: the model frame itself.
    pub const REFERENCE: Config = Config {
        position_m: DVec3::ZERO,
        rotation: DMat3::IDENTITY,
        joint_rad: 0.0,
    };

    /// The configuration moved by `d`: a translation (m), a turn about the
    /// world's axes through the rear body's origin (a rotation vector,
    /// rad), and the joint's angle (rad).
    pub fn moved(&self, d: [f64; 7]) -> Config {
        self.stepped(&d, true)
    }

    /// The configuration moved by the increment `d` (the joint's entry
    /// only with a joint).
    pub(crate) fn stepped(&self, d: &Vec7, joint: bool) -> Config {
        let w = DVec3::new(d[3], d[4], d[5]);
        let angle = w.length();
        let rotation = if angle > 0.0 {
            orthonormal(DMat3::from_axis_angle(w / angle, angle) * self.rotation)
        } else {
            self.rotation
        };
        Config {
            position_m: self.position_m + DVec3::new(d[0], d[1], d[2]),
            rotation,
            joint_rad: self.joint_rad + if joint { d[6] } else { 0.0 },
        }
    }
}

/// `m` made orthonormal (Gram-Schmidt on its columns), so that rounding
/// does not accumulate over many steps.
impl Config {
    /// The configuration `ratio` of the way on from `self` past `before`:
    /// its motion from `before` to `self`, extrapolated (the translation
    /// and the joint linearly, the turn about its axis by the same share).
    pub(crate) fn extrapolated(&self, before: &Config, ratio: f64) -> Config {
        let turn = self.rotation * before.rotation.transpose();
        let q = glam::DQuat::from_mat3(&turn);
        let (axis, angle) = q.to_axis_angle();
        let rotation = if angle.is_finite() && angle.abs() > 0.0 {
            orthonormal(DMat3::from_axis_angle(axis, angle * ratio) * self.rotation)
        } else {
            self.rotation
        };
        Config {
            position_m: self.position_m + (self.position_m - before.position_m) * ratio,
            rotation,
            joint_rad: self.joint_rad + (self.joint_rad - before.joint_rad) * ratio,
        }
    }
}

fn orthonormal(m: DMat3) -> DMat3 {
    let x = m.x_axis.normalize();
    let y = (m.y_axis - x * x.dot(m.y_axis)).normalize();
    DMat3::from_cols(x, y, x.cross(y))
}

/// The angle between two rotations, rad.
pub(crate) fn angle_between(a: DMat3, b: DMat3) -> f64 {
    let m = b * a.transpose();
    libm::acos(((m.x_axis.x + m.y_axis.y + m.z_axis.z - 1.0) / 2.0).clamp(-1.0, 1.0))
}

/// The bodies' frames at a configuration, and the kinematics of their
/// points: where they are, and their velocity rows.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frames {
    /// The rear body's origin, m.
    pub(crate) t: DVec3,
    /// Each body's rotation.
    pub(crate) rot: [DMat3; 2],
    /// The joint's axis and point in the world (zero without a joint).
    pub(crate) axis: DVec3,
    pub(crate) joint: DVec3,
    /// The model-frame joint point and the turn of the front body.
    j_model: DVec3,
    turn: DMat3,
    /// Coordinates: 6, or 7 with a joint.
    pub(crate) n: usize,
}

/// A point of a body: where it is and its velocity in the coordinates.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PointKin {
    pub(crate) body: usize,
    /// World position, m.
    pub(crate) p: DVec3,
    /// From the rear body's origin, m.
    pub(crate) r0: DVec3,
    /// From the joint's point (front body), m.
    pub(crate) r1: DVec3,
    /// The velocity's rows: `rows[k] . eps` is component k of the
    /// point's displacement.
    pub(crate) rows: [Vec7; 3],
}

/// A direction fixed in a body, and its rate of turning.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DirKin {
    pub(crate) body: usize,
    /// World direction.
    pub(crate) v: DVec3,
    /// `rows[k] . eps` is component k of its change.
    pub(crate) rows: [Vec7; 3],
}

impl Frames {
    pub(crate) fn new(model: &Model, c: &Config) -> Self {
        let (axis, j_model, turn, n) = match &model.joint {
            Some(j) => (
                c.rotation * j.axis,
                j.point_m,
                DMat3::from_axis_angle(j.axis, c.joint_rad),
                7,
            ),
            None => (DVec3::ZERO, DVec3::ZERO, DMat3::IDENTITY, 6),
        };
        Self {
            t: c.position_m,
            rot: [c.rotation, c.rotation * turn],
            axis,
            joint: c.rotation * j_model + c.position_m,
            j_model,
            turn,
            n,
        }
    }

    /// World position of the model-frame point `p` of body `body`.
    pub(crate) fn world(&self, body: usize, p: DVec3) -> DVec3 {
        if body == 1 && self.n == 7 {
            self.rot[0] * (self.j_model + self.turn * (p - self.j_model)) + self.t
        } else {
            self.rot[0] * p + self.t
        }
    }

    /// The kinematics of the model-frame point `p` of body `body`.
    pub(crate) fn point(&self, body: usize, p: DVec3) -> PointKin {
        self.point_at(body, self.world(body, p))
    }

    /// The kinematics of the body point at world position `p`.
    pub(crate) fn point_at(&self, body: usize, p: DVec3) -> PointKin {
        let r0 = p - self.t;
        let front = body == 1 && self.n == 7;
        let r1 = if front { p - self.joint } else { DVec3::ZERO };
        let q = if front {
            self.axis.cross(r1)
        } else {
            DVec3::ZERO
        };
        // Component k of eps_theta x r0 is eps_theta . (r0 x e_k).
        let e = [DVec3::X, DVec3::Y, DVec3::Z];
        let rows = core::array::from_fn(|k| {
            let w = r0.cross(e[k]);
            let mut row = ZERO7;
            row[k] = 1.0;
            row[3] = w.x;
            row[4] = w.y;
            row[5] = w.z;
            row[6] = q[k];
            row
        });
        PointKin {
            body: if front { 1 } else { 0 },
            p,
            r0,
            r1,
            rows,
        }
    }

    /// The kinematics of the model-frame direction `v` of body `body`.
    pub(crate) fn direction(&self, body: usize, v: DVec3) -> DirKin {
        let front = body == 1 && self.n == 7;
        let w = self.rot[if front { 1 } else { 0 }] * v;
        let q = if front {
            self.axis.cross(w)
        } else {
            DVec3::ZERO
        };
        let e = [DVec3::X, DVec3::Y, DVec3::Z];
        let rows = core::array::from_fn(|k| {
            let c = w.cross(e[k]);
            let mut row = ZERO7;
            row[3] = c.x;
            row[4] = c.y;
            row[5] = c.z;
            row[6] = q[k];
            row
        });
        DirKin {
            body: if front { 1 } else { 0 },
            v: w,
            rows,
        }
    }
}

impl PointKin {
    /// The row of the displacement along `d` (world).
    pub(crate) fn along(&self, d: DVec3) -> Vec7 {
        let mut r = ZERO7;
        for i in 0..N {
            r[i] = self.rows[0][i] * d.x + self.rows[1][i] * d.y + self.rows[2][i] * d.z;
        }
        r
    }
}

impl DirKin {
    /// The row of the change of the direction along `d` (world).
    pub(crate) fn along(&self, d: DVec3) -> Vec7 {
        let mut r = ZERO7;
        for i in 3..N {
            r[i] = self.rows[0][i] * d.x + self.rows[1][i] * d.y + self.rows[2][i] * d.z;
        }
        r
    }
}
