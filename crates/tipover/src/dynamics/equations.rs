//! The equations of motion of the dynamic model (MODEL section 11): exact
//! rigid-body dynamics of the main body and the body on its joint, in the
//! reduced coordinates of [`super::state`], by Newton-Euler per body
//! projected on the generalised speeds (Kane's form).
//!
//! Unknowns z = (a, w', beta''): a the main body's centre of gravity's
//! acceleration in its own axes, w' its angular acceleration, beta'' the
//! joint's. With s the vector from the main body's centre of gravity to
//! the second's, d from the joint's point to the second's centre of
//! gravity, u the joint's axis, D = u x d, I_2 the second body's inertia
//! turned into the main body's axes, m_2 its mass and M the total (all in
//! the main body's axes):
//!
//! ```text
//! M a        - m_2 s x w'              + m_2 D beta''            = F - m_2 k
//! m_2 s x a  + (I_1 + I_2 - m_2 [s]^2) w' + (I_2 u + m_2 s x D) beta''
//!            = T - w x I_1 w - W x I_2 W - m_2 s x k - I_2 (w x u beta')
//! m_2 D . a  + (I_2 u + m_2 s x D) . w' + (u . I_2 u + m_2 D . D) beta''
//!            = Q - u . (W x I_2 W) - u . I_2 (w x u beta') - m_2 D . k
//! ```
//!
//! with W = w + u beta' the second body's angular velocity,
//! k = w x (w x s) + 2 beta' w x D + beta'^2 u x (u x d) the part of its centre of
//! gravity's acceleration not proportional to z, F the total external
//! force, T the external moments about the main body's centre of gravity,
//! and Q the moment about the joint's axis of the forces on the second
//! body plus the stop's torque. The matrix is symmetric positive definite;
//! a is eliminated (its block is M times the identity: the reduced block
//! has the reduced mass m_1 m_2 / M) and the remaining 4 x 4 system solved
//! by Cholesky. Without the joint's freedom beta'' = 0 and the system is
//! 3 x 3.

use glam::{DMat3, DVec2, DVec3};

use super::environment::Environment;
use super::forces;
use super::ground::EventGround;
use super::linalg::{solve_spd, solve_spd4};
use super::model::{DynamicModel, Tangential, POINTS, POINT_WHEEL};
use super::state::{self, State, STATE_LEN};

/// The contact forces of one evaluation, per point (in the order of
/// [`super::model::POINTS`]), N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForces {
    /// Normal force along Z, N.
    pub normal_n: [f64; POINTS],
    /// Lateral force along the wheel's lateral direction l = Z x h_w, N.
    pub lateral_n: [f64; POINTS],
    /// Longitudinal force along the wheel's heading h_w, N.
    pub longitudinal_n: [f64; POINTS],
    /// How far the point is above where its tyre's spring reaches its free
    /// length (Z - h - N0 / k), m: positive when the tyre is off the ground.
    pub clearance_m: [f64; POINTS],
}

/// One evaluation of the equations of motion at a time and state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    pub(crate) rate: [f64; STATE_LEN],
    /// The contact forces.
    pub contacts: ContactForces,
    /// The stop's torque on the second body about the joint's axis, N m.
    pub stop_torque_n_m: f64,
    /// The main body's centre of gravity's acceleration, ground frame, m/s^2.
    pub accel_m_s2: DVec3,
    /// The main body's angular acceleration, its axes, rad/s^2.
    pub angular_accel_rad_s2: DVec3,
    /// Gravity, ground frame, m/s^2.
    pub gravity_m_s2: DVec3,
}

/// The pose of both bodies at a state.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kinematics {
    /// Main body to ground.
    pub(crate) r: DMat3,
    /// Second body to ground.
    pub(crate) r_2: DMat3,
    /// Main CG to second CG, main axes.
    pub(crate) s: DVec3,
    /// Joint point to second CG, main axes.
    pub(crate) d: DVec3,
    /// Second body's inertia in main axes.
    pub(crate) i_2: DMat3,
    /// Joint point relative to the main CG, ground axes.
    pub(crate) joint_g: DVec3,
}

/// The rotation about x by the angle whose sine and cosine are `s`, `c`.
#[inline]
fn rot_x(s: f64, c: f64) -> DMat3 {
    DMat3::from_cols(DVec3::X, DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c))
}

/// R_x i R_x^T for a symmetric `i`, R_x the rotation about x whose sine and
/// cosine are `s`, `c`, in closed form.
#[inline]
fn turned_about_x(i: &DMat3, s: f64, c: f64) -> DMat3 {
    let (a, b, g) = (i.x_axis.x, i.y_axis.y, i.z_axis.z);
    let (d, e, f) = (i.y_axis.x, i.z_axis.x, i.z_axis.y);
    let xy = c * d - s * e;
    let xz = s * d + c * e;
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let yy = cc * b - 2.0 * cs * f + ss * g;
    let zz = ss * b + 2.0 * cs * f + cc * g;
    let yz = cs * (b - g) + (cc - ss) * f;
    DMat3::from_cols(
        DVec3::new(a, xy, xz),
        DVec3::new(xy, yy, yz),
        DVec3::new(xz, yz, zz),
    )
}

impl DynamicModel {
    /// The pose of both bodies at `y`.
    #[inline]
    pub(crate) fn kinematics(&self, y: &[f64; STATE_LEN]) -> Kinematics {
        let r = DMat3::from_quat(state::quat(y).normalize());
        match &self.second {
            Some(sec) => {
                let (sb, cb) = libm::sincos(y[state::BETA]);
                let r_21 = rot_x(sb, cb) * sec.steer;
                let c2 = sec.joint_main_m + r_21 * (sec.body.cg_m - sec.joint_own_m);
                Kinematics {
                    r,
                    r_2: r * r_21,
                    s: c2 - self.main.cg_m,
                    d: c2 - sec.joint_main_m,
                    i_2: turned_about_x(&sec.steered_inertia, sb, cb),
                    joint_g: r * (sec.joint_main_m - self.main.cg_m),
                }
            }
            None => Kinematics {
                r,
                r_2: r,
                s: DVec3::ZERO,
                d: DVec3::ZERO,
                i_2: DMat3::ZERO,
                joint_g: DVec3::ZERO,
            },
        }
    }

    /// Point `i` relative to the main body's centre of gravity, ground axes.
    #[inline]
    pub(crate) fn point_offset(&self, k: &Kinematics, i: usize) -> DVec3 {
        let p = &self.points[i];
        if p.body == 1 {
            k.joint_g + k.r_2 * p.arm_m
        } else {
            k.r * p.arm_m
        }
    }

    /// The equations of motion at time `t_s` and state `y` under `env`:
    /// the state's rate and the forces.
    pub fn evaluate<G: EventGround>(
        &self,
        env: &Environment<G>,
        t_s: f64,
        s: &State,
    ) -> Evaluation {
        self.evaluate_raw(env, t_s, &s.y)
    }

    pub(crate) fn evaluate_raw<G: EventGround>(
        &self,
        env: &Environment<G>,
        t_s: f64,
        y: &[f64; STATE_LEN],
    ) -> Evaluation {
        let k = self.kinematics(y);
        let x = state::vec3(y, state::POS);
        let v = state::vec3(y, state::VEL);
        let w = state::vec3(y, state::OMEGA);
        let free = self.has_joint();
        let beta_rate = if free { y[state::BETA_RATE] } else { 0.0 };
        let g = env.slope.gravity_m_s2(t_s);
        let w_g = k.r * w;
        let axis_g = k.r.x_axis; // the joint's axis, u = x of the main body
        let rel_g = axis_g * beta_rate;
        let (m1, m2) = (
            self.main.mass_kg,
            self.second.map_or(0.0, |s| s.body.mass_kg),
        );
        let mu = self.friction.mu;
        let inv_eps = 1.0 / self.friction.eps_m_s;

        // Contact forces, ground axes; totals and moments about the main
        // CG; on the second body, its total and moment.
        let mut contacts = ContactForces {
            normal_n: [0.0; POINTS],
            lateral_n: [0.0; POINTS],
            longitudinal_n: [0.0; POINTS],
            clearance_m: [0.0; POINTS],
        };
        let (mut f_tot, mut m_tot) = (DVec3::ZERO, DVec3::ZERO);
        let (mut f_2, mut m_2) = (DVec3::ZERO, DVec3::ZERO);
        let (mut dissipation, mut ground_power) = (0.0, 0.0);
        let heading = |m: &DMat3| {
            let h = DVec2::new(m.x_axis.x, m.x_axis.y);
            let n = h.length();
            if n > 0.0 {
                h / n
            } else {
                DVec2::X
            }
        };
        let headings = [heading(&k.r), heading(&k.r_2)];
        for i in 0..POINTS {
            let p = &self.points[i];
            let rho = self.point_offset(&k, i);
            let xw = x + rho;
            let mut vel = v + w_g.cross(rho);
            if p.body == 1 {
                vel += rel_g.cross(rho - k.joint_g);
            }
            let wheel = POINT_WHEEL[i];
            let Some(gs) = env.ground.sample(t_s, DVec2::new(xw.x, xw.y), wheel) else {
                contacts.clearance_m[i] = f64::INFINITY;
                continue;
            };
            let h_rate = gs.rate_m_s + gs.slope_x * vel.x + gs.slope_y * vel.y;
            let pen = gs.height_m - xw.z;
            let pen_rate = h_rate - vel.z;
            let n = forces::normal_n(p.preload_n, p.stiffness_n_m, p.damping_n_s_m, pen, pen_rate);
            let n_el = forces::normal_elastic_n(p.preload_n, p.stiffness_n_m, pen);
            contacts.clearance_m[i] = -pen - p.free_m;
            contacts.normal_n[i] = n;
            if n == 0.0 {
                dissipation += -n_el * pen_rate;
                continue;
            }
            let hw = headings[p.body];
            let lat = DVec2::new(-hw.y, hw.x);
            let v_lat = vel.x * lat.x + vel.y * lat.y;
            let f_lat = forces::friction_per_eps_n(mu, n, v_lat, inv_eps);
            let braked = mu != 0.0 && axle_of_point(i, env.axles) == Tangential::Braked;
            let (f_lon, v_lon) = if braked {
                let v_lon = vel.x * hw.x + vel.y * hw.y;
                (forces::friction_per_eps_n(mu, n, v_lon, inv_eps), v_lon)
            } else {
                (0.0, 0.0)
            };
            contacts.lateral_n[i] = f_lat;
            contacts.longitudinal_n[i] = f_lon;
            let f = DVec3::new(
                f_lon * hw.x + f_lat * lat.x,
                f_lon * hw.y + f_lat * lat.y,
                n,
            );
            let m = rho.cross(f);
            f_tot += f;
            m_tot += m;
            if p.body == 1 {
                f_2 += f;
                m_2 += m;
            }
            dissipation += (n - n_el) * pen_rate - (f_lat * v_lat + f_lon * v_lon);
            ground_power += n * h_rate;
        }

        // The stop.
        let (beta, mut stop) = (y[state::BETA], 0.0);
        if let (Some(st), true) = (&self.stops, free) {
            let l = &st.law;
            stop = forces::stop_torque_n_m(
                beta,
                beta_rate,
                st.angle_rad,
                l.stiffness_n_m_rad,
                l.damping_n_m_s_rad,
            );
            let el = forces::stop_elastic_n_m(beta, st.angle_rad, l.stiffness_n_m_rad);
            dissipation -= (stop - el) * beta_rate;
        }

        // Forces and moments in the main body's axes.
        let rt = k.r.transpose();
        let g_b = rt * g;
        let force_b = rt * (f_tot + g * self.mass_kg);
        let moment_b = rt * m_tot + k.s.cross(g_b * m2);
        let u = DVec3::X;
        let d_vec = u.cross(k.d);
        let q_beta = if free {
            axis_g.dot(m_2 - k.joint_g.cross(f_2)) + u.dot(k.d.cross(g_b * m2)) + stop
        } else {
            0.0
        };

        // Velocity-dependent terms.
        let i1 = self.main.inertia;
        let rel = u * beta_rate;
        let sdot = d_vec * beta_rate;
        let kappa = w.cross(w.cross(k.s)) + 2.0 * w.cross(sdot) + rel.cross(rel.cross(k.d));
        let big_w = w + rel;
        let gyro_2 = big_w.cross(k.i_2 * big_w);
        let transport = k.i_2 * w.cross(rel);
        let rhs_a = force_b - kappa * m2;
        let rhs_w = moment_b - w.cross(i1 * w) - gyro_2 - k.s.cross(kappa) * m2 - transport;
        let rhs_b = q_beta - u.dot(gyro_2) - u.dot(transport) - m2 * d_vec.dot(kappa);

        // Eliminate a (block M I): the reduced 4 x 4 system.
        let total = self.mass_kg;
        let reduced = m1 * m2 / total;
        let ratio = m2 / total;
        let ss = skew_sq(k.s);
        let m_ww = i1 + k.i_2 - ss * reduced;
        let m_wb = k.i_2 * u + k.s.cross(d_vec) * reduced;
        let m_bb = u.dot(k.i_2 * u) + reduced * d_vec.dot(d_vec);
        let r_w = rhs_w - k.s.cross(rhs_a) * ratio;
        let r_b = rhs_b - ratio * d_vec.dot(rhs_a);
        let mut a4 = [[0.0; 4]; 4];
        let cols = [m_ww.x_axis, m_ww.y_axis, m_ww.z_axis];
        for (j, c) in cols.iter().enumerate() {
            a4[0][j] = c.x;
            a4[1][j] = c.y;
            a4[2][j] = c.z;
        }
        let z = if free {
            for (i, v) in m_wb.to_array().into_iter().enumerate() {
                a4[i][3] = v;
                a4[3][i] = v;
            }
            a4[3][3] = m_bb;
            solve_spd4(&a4, &[r_w.x, r_w.y, r_w.z, r_b])
        } else {
            let a3: [[f64; 3]; 3] = core::array::from_fn(|i| [a4[i][0], a4[i][1], a4[i][2]]);
            let z = solve_spd(&a3, &[r_w.x, r_w.y, r_w.z]);
            [z[0], z[1], z[2], 0.0]
        };
        let w_dot = DVec3::new(z[0], z[1], z[2]);
        let beta_acc = z[3];
        let a_b = (rhs_a + k.s.cross(w_dot) * m2 - d_vec * (m2 * beta_acc)) / total;
        let accel = k.r * a_b;

        let mut rate = [0.0; STATE_LEN];
        state::set3(&mut rate, state::POS, v);
        let q = state::quat(y);
        let qd = q * glam::DQuat::from_xyzw(w.x, w.y, w.z, 0.0);
        rate[state::QUAT] = 0.5 * qd.x;
        rate[state::QUAT + 1] = 0.5 * qd.y;
        rate[state::QUAT + 2] = 0.5 * qd.z;
        rate[state::QUAT + 3] = 0.5 * qd.w;
        state::set3(&mut rate, state::VEL, accel);
        state::set3(&mut rate, state::OMEGA, w_dot);
        if free {
            rate[state::BETA] = beta_rate;
            rate[state::BETA_RATE] = beta_acc;
        }
        rate[state::DISSIPATED] = dissipation;
        rate[state::GROUND_WORK] = ground_power;
        Evaluation {
            rate,
            contacts,
            stop_torque_n_m: stop,
            accel_m_s2: accel,
            angular_accel_rad_s2: w_dot,
            gravity_m_s2: g,
        }
    }
}

/// The tangential condition of point `i`'s axle (points 0 to 3 rear).
#[inline]
fn axle_of_point(i: usize, a: super::model::AxleConditions) -> Tangential {
    if i < 4 {
        a.rear
    } else {
        a.front
    }
}

/// [s]^2, the square of the cross-product matrix of `s`: s s^T - |s|^2 I.
#[inline]
fn skew_sq(s: DVec3) -> DMat3 {
    DMat3::from_cols(s * s.x, s * s.y, s * s.z)
        - DMat3::from_diagonal(DVec3::splat(s.length_squared()))
}
