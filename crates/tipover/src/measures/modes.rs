//! Tipping modes of an equilibrium and the measures per mode.
//!
//! A tipping mode is a motion the vehicle can start from its equilibrium
//! with some loaded contacts lifting and the others kept, under every
//! condition of the kept ones (normal, and the tangential condition of
//! their wheels) and of the joint: a one-dimensional null space of the
//! kept constraints, beyond the free motions (rolling away) of the whole
//! support. For a rigid body on a plane the modes are the rotations about
//! the support polygon's edges; with a joint they include the mechanisms
//! through it (the body turning about the line from a rear contact to the
//! pivot, the axle following).
//!
//! Per mode, with v the velocity of the system centre of gravity and g the
//! effective gravity: the index is 100 (g . v) / (g0 . v), g0 the part of
//! g along the ground's normal (on a plane with rigid contacts this is
//! d(P) / d(P0) of SPEC section 6, exactly); the margin is the force-angle
//! about the mode's axis (the mass-weighted angular velocity), the angle
//! through which g must turn for g . v to vanish; the part is the body that
//! turns most.

#![allow(clippy::needless_range_loop)]

use glam::{DMat3, DVec3};

use crate::measures::stability::EdgeSide;
use crate::mechanics::continuation::RollPart;
use crate::mechanics::equilibrium::{body_rotation, world, Equilibrium};
use crate::mechanics::kinematics::{add_contact, add_differential, row, NULL_TOL};
use crate::mechanics::linalg::{add_outer, dot, null_space, Mat7, Vec7, N};
use crate::mechanics::model::{Model, Wheels};

/// One tipping mode's measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// Index, percent.
    pub si: f64,
    /// Force-angle margin, rad.
    pub margin_rad: f64,
    /// Which side it tips toward.
    pub side: EdgeSide,
    /// The part that turns most.
    pub part: RollPart,
    /// A point of the tipping axis and its direction.
    pub axis: (DVec3, DVec3),
    /// Energy margin: the rise of the centre of gravity over the axis, m.
    pub energy_m: f64,
}

/// The smallest index and margin over the lateral and the longitudinal
/// modes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeMeasures {
    /// The lateral mode with the smallest index.
    pub roll: Option<Mode>,
    /// The front or rear mode with the smallest index.
    pub pitch: Option<Mode>,
    /// Smallest margin over lateral modes, rad.
    pub roll_margin_rad: f64,
    /// Smallest margin over longitudinal modes, rad.
    pub pitch_margin_rad: f64,
    /// Smallest energy margin over lateral modes, m.
    pub roll_energy_m: f64,
    /// Smallest energy margin over longitudinal modes, m.
    pub pitch_energy_m: f64,
}

/// Most loaded contact ends considered (two per tyre).
const ENDS: usize = 8;

/// The modes of `eq` under the effective gravity `g` (ground frame).
pub fn modes(model: &Model, eq: &Equilibrium, g: DVec3) -> ModeMeasures {
    let c = &eq.state.config;
    let dof = model.dof();
    let l = model.length_m;
    // Loaded ends.
    let mut pts = [(0usize, 0usize, DVec3::ZERO); ENDS];
    let mut np = 0;
    for i in 0..4 {
        for e in 0..2 {
            if eq.end_loads_n[i][e] > 0.0 {
                pts[np] = (i, e, eq.end_m(model, i, e));
                np += 1;
            }
        }
    }
    let n = DVec3::Z;
    let rows_of = |keep: u32| -> Mat7 {
        let mut gm: Mat7 = [[0.0; N]; N];
        let mut kept_tyre = [0u8; 4];
        let mut grip = [DVec3::ZERO; 4];
        for (k, &(i, _, p)) in pts[..np].iter().enumerate() {
            if keep & (1 << k) != 0 {
                add_outer(&mut gm, &row(model, c, model.tyres[i].body, p, n), 1.0);
                kept_tyre[i] += 1;
                grip[i] += p;
            }
        }
        for i in 0..4 {
            if kept_tyre[i] == 0 {
                continue;
            }
            let p = if kept_tyre[i] == 2 {
                let lam = eq.state.anchors_cop(i);
                eq.end_m(model, i, 0) * (1.0 - lam) + eq.end_m(model, i, 1) * lam
            } else {
                grip[i]
            };
            grip[i] = p;
            // Tangential rows only (the normal ones are the ends').
            let mut t: Mat7 = [[0.0; N]; N];
            add_contact(&mut t, model, c, i, p, n);
            let nrow = row(model, c, model.tyres[i].body, p, n);
            let mut nn: Mat7 = [[0.0; N]; N];
            add_outer(&mut nn, &nrow, 1.0);
            for a in 0..N {
                for b in 0..N {
                    gm[a][b] += t[a][b] - nn[a][b];
                }
            }
        }
        for axle in 0..2 {
            let (li, ri) = (2 * axle, 2 * axle + 1);
            if model.tyres[li].wheels == Wheels::Differential
                && kept_tyre[li] > 0
                && kept_tyre[ri] > 0
            {
                add_differential(&mut gm, model, c, axle, [grip[li], grip[ri]], n);
            }
        }
        if eq.at_stop != 0 {
            let mut r = [0.0; N];
            r[6] = 1.0;
            add_outer(&mut gm, &r, 1.0);
        }
        gm
    };
    let all = if np == 0 { 0 } else { (1u32 << np) - 1 };
    let (free, nfree) = null_space(&rows_of(all), dof, NULL_TOL);
    let rot0 = eq.body_rotation[0];
    let long = {
        let x = model.longitudinal;
        let v = rot0 * x;
        (v - n * v.dot(n)).normalize()
    };
    let left = n.cross(long);
    let masses = [
        model.bodies[0].total_mass_kg(),
        if model.joint.is_some() {
            model.bodies[1].total_mass_kg()
        } else {
            0.0
        },
    ];
    let mtot = masses[0] + masses[1];
    let cg = eq.cg_m;
    let g0 = n * g.dot(n);
    let up = -g.normalize();
    let mut out = ModeMeasures {
        roll: None,
        pitch: None,
        roll_margin_rad: f64::INFINITY,
        pitch_margin_rad: f64::INFINITY,
        roll_energy_m: f64::INFINITY,
        pitch_energy_m: f64::INFINITY,
    };
    for keep in 1..all {
        if keep.count_ones() < 2 {
            continue;
        }
        let gram = rows_of(keep);
        // Most kept sets hold the vehicle fast (no null space): a Cholesky
        // factorisation, with a small shift for rounding, says so cheaply.
        if nfree == 0 {
            let scale = (0..dof).map(|i| gram[i][i]).fold(0.0f64, f64::max);
            let mut shifted = gram;
            for (i, row) in shifted.iter_mut().enumerate().take(dof) {
                row[i] -= NULL_TOL * 10.0 * scale;
            }
            if crate::mechanics::linalg::cholesky_solve(&shifted, &[0.0; N], dof).is_some() {
                continue;
            }
        }
        let (basis, count) = null_space(&gram, dof, NULL_TOL);
        if count <= nfree || count > nfree + 3 {
            continue;
        }
        // The motions beyond the free ones; where several remain (a tip
        // that also lets the vehicle roll), the one that turns most.
        let mut sub = [[0.0; N]; 4];
        let mut k = 0;
        for b in &basis[..count] {
            let mut v = *b;
            for f in free[..nfree].iter().chain(sub[..k].iter()) {
                let d = dot(&v, f);
                for (x, y) in v.iter_mut().zip(f) {
                    *x -= d * y;
                }
            }
            let norm = libm::sqrt(dot(&v, &v));
            if norm > 1e-6 && k < 4 {
                for x in v.iter_mut() {
                    *x /= norm;
                }
                sub[k] = v;
                k += 1;
            }
        }
        if k == 0 {
            continue;
        }
        let mut u: Vec7 = sub[0];
        if k > 1 {
            let mut rg: Mat7 = [[0.0; N]; N];
            for i in 0..k {
                for j in 0..k {
                    // Tipping turns about axes in the ground's plane (and the joint).
                    rg[i][j] = [3, 4, 6].iter().map(|&r| sub[i][r] * sub[j][r]).sum();
                }
            }
            let (vals, vecs) = crate::mechanics::linalg::eigen_sym(&rg, k);
            let top = (0..k)
                .max_by(|&a, &b| vals[a].total_cmp(&vals[b]))
                .unwrap_or(0);
            u = [0.0; N];
            for i in 0..k {
                for (x, y) in u.iter_mut().zip(sub[i]) {
                    *x += vecs[top][i] * y;
                }
            }
        }
        if [3, 4, 6].iter().map(|&r| u[r] * u[r]).sum::<f64>() < 1e-12 {
            continue;
        }
        // The released loaded ends must lift.
        let vel = |p: DVec3, body: usize| dot(&row(model, c, body, p, n), &u);
        let mut up_count = 0;
        let mut down_count = 0;
        for (k, &(i, _, p)) in pts[..np].iter().enumerate() {
            if keep & (1 << k) == 0 {
                let vz = vel(p, model.tyres[i].body);
                if vz > 1e-9 {
                    up_count += 1;
                } else if vz < -1e-9 {
                    down_count += 1;
                }
            }
        }
        let sign = match (up_count > 0, down_count > 0) {
            (true, false) => 1.0,
            (false, true) => -1.0,
            _ => continue,
        };
        for x in u.iter_mut() {
            *x *= sign;
        }
        // Velocities of the bodies' centres of gravity, angular velocities.
        let w0 = DVec3::new(u[3], u[4], u[5]) / l;
        let tvel = DVec3::new(u[0], u[1], u[2]);
        let mut v = DVec3::ZERO;
        let mut omega = w0 * masses[0];
        let mut spins = [w0.length(), 0.0];
        for (b, &mb) in masses.iter().enumerate() {
            if mb <= 0.0 {
                continue;
            }
            let p = eq.body_cg_m[b];
            let mut vb = tvel + w0.cross(p - c.position_m);
            if b == 1 {
                if let Some(j) = &model.joint {
                    let jw = c.rotation * j.point_m + c.position_m;
                    let aw = c.rotation * j.axis;
                    let q = u[6] / l;
                    vb += aw.cross(p - jw) * q;
                    omega += aw * (q * mb);
                    spins[1] = (w0 + aw * q).length();
                }
            }
            v += vb * mb;
        }
        v /= mtot;
        omega /= mtot;
        let g0v = g0.dot(v);
        // A mode that does not raise the centre of gravity under the
        // normal part of gravity is no tipping (a yaw, a roll along).
        if !(g0v < -1e-3 * g0.length() * v.length()) {
            continue;
        }
        let vh = v.normalize();
        let e = omega - vh * omega.dot(vh);
        if e.length() < 1e-12 {
            continue;
        }
        let e = e.normalize();
        let si = 100.0 * g.dot(v) / g0v;
        let margin = libm::atan2(-g.dot(vh), g.dot(e.cross(vh)));
        let om2 = omega.length_squared();
        let a = cg + omega.cross(v) / om2.max(1e-300);
        let r = cg - a;
        let r_perp = r - e * r.dot(e);
        let up_perp = up - e * up.dot(e);
        let energy = r_perp.length() * up_perp.length() - r_perp.dot(up_perp);
        let energy = if g.dot(v) < 0.0 { energy } else { -energy };
        let lateral = e.dot(long).abs() >= core::f64::consts::FRAC_1_SQRT_2;
        let side = if lateral {
            if v.dot(left) > 0.0 {
                EdgeSide::Left
            } else {
                EdgeSide::Right
            }
        } else if v.dot(long) > 0.0 {
            EdgeSide::Front
        } else {
            EdgeSide::Rear
        };
        let part = if masses[1] <= 0.0 {
            RollPart::Whole
        } else if spins[1] > 1.5 * spins[0] {
            RollPart::Front
        } else if spins[0] > 1.5 * spins[1] {
            RollPart::Rear
        } else {
            RollPart::Whole
        };
        let mode = Mode {
            si,
            margin_rad: margin,
            side,
            part,
            axis: (a, e),
            energy_m: energy,
        };
        let (slot, m_slot, e_slot) = if lateral {
            (
                &mut out.roll,
                &mut out.roll_margin_rad,
                &mut out.roll_energy_m,
            )
        } else {
            (
                &mut out.pitch,
                &mut out.pitch_margin_rad,
                &mut out.pitch_energy_m,
            )
        };
        if slot.is_none_or(|s| si < s.si) {
            *slot = Some(mode);
        }
        *m_slot = m_slot.min(margin);
        *e_slot = e_slot.min(energy);
    }
    let _ = (body_rotation, world, DMat3::IDENTITY);
    out
}
