//! The vehicle's energy (MODEL section 11): kinetic, gravitational
//! potential under the current gravity, and the elastic energy stored in
//! the tyres' and the stops' springs. With the dissipated energy and the
//! ground's work carried in the state, kinetic + potential + dissipated -
//! ground work stays constant while gravity does not turn.

use glam::DVec3;

use super::environment::Environment;
use super::forces;
use super::ground::EventGround;
use super::model::{DynamicModel, POINTS, POINT_WHEEL};
use super::state::{self, State};

/// The energies of a state, J.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energies {
    /// Kinetic energy of both bodies, J.
    pub kinetic_j: f64,
    /// Gravitational potential (relative to the ground frame's origin)
    /// plus the tyres' and the stops' elastic energy, J.
    pub potential_j: f64,
}

impl DynamicModel {
    /// The energies of `s` at `t_s` under `env`.
    pub fn energies<G: EventGround>(&self, env: &Environment<G>, t_s: f64, s: &State) -> Energies {
        let y = &s.y;
        let k = self.kinematics(y);
        let x = state::vec3(y, state::POS);
        let v = state::vec3(y, state::VEL);
        let w = state::vec3(y, state::OMEGA);
        let g = env.slope.gravity_m_s2(t_s);
        let mut kinetic =
            0.5 * self.main.mass_kg * v.length_squared() + 0.5 * w.dot(self.main.inertia * w);
        let mut potential = -self.main.mass_kg * g.dot(x);
        if let Some(sec) = &self.second {
            let beta_rate = if sec.free { y[state::BETA_RATE] } else { 0.0 };
            let rel = DVec3::X * beta_rate;
            let big_w = w + rel;
            let v2 = v + k.r * (w.cross(k.s) + rel.cross(k.d));
            kinetic +=
                0.5 * sec.body.mass_kg * v2.length_squared() + 0.5 * big_w.dot(k.i_2 * big_w);
            potential -= sec.body.mass_kg * g.dot(x + k.r * k.s);
        }
        for i in 0..POINTS {
            let p = &self.points[i];
            let xw = x + self.point_offset(&k, i);
            if let Some(gs) = env
                .ground
                .sample(t_s, glam::DVec2::new(xw.x, xw.y), POINT_WHEEL[i])
            {
                potential +=
                    forces::normal_energy_j(p.preload_n, p.stiffness_n_m, gs.height_m - xw.z);
            }
        }
        if let (Some(st), true) = (&self.stops, self.has_joint()) {
            potential +=
                forces::stop_energy_j(y[state::BETA], st.angle_rad, st.law.stiffness_n_m_rad);
        }
        Energies {
            kinetic_j: kinetic,
            potential_j: potential,
        }
    }
}
