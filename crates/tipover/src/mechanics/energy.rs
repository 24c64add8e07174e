//! The potential energy of a configuration and its derivatives (MODEL
//! section 10): the weight of every body (liquid settled perpendicular to
//! the effective gravity), and each tyre's radial law.
//!
//! A tyre end's compression is its penetration along the wheel's vertical
//! axis z into the ground, plus the spring's preload: for the end at P and
//! the ground z = h(x, y), s = f / (m . z) with f = h(P) - P_z the depth of
//! P under the surface and m = (-h_x, -h_y, 1) the surface's upward
//! normal there (exact on a plane; on curved ground the tangent plane's
//! intersection). The energy does not hold the contact tangentially: the
//! tyre's force on the body comes out along the ground's normal, and the
//! tangential conditions are the velocity conditions of
//! [`super::constraints`].
//!
//! Everything is differentiated in closed form: the gradient (the
//! generalised force with its sign turned) and the tangent stiffness, the
//! derivative of that gradient in the coordinates of [`super::config`].
//! The stiffness has the material part (each tyre's 2 x 2 law between its
//! ends' gradients), the geometric part of every loaded force (its point
//! and its direction turning with the body; the ground's curvature), and
//! the term that turns, about the origin, the gradient of a rotation
//! (-1/2 [M]x, M the energy's moment about the rear body's origin: the
//! coordinates' increments do not commute), with the ground's curvature
//! and its rate of change.

use glam::{DMat3, DVec2, DVec3};

use super::config::{Config, DirKin, Frames, PointKin};
use super::linalg::{Mat7, Vec7, N, ZERO7, ZERO77};
use super::model::{Model, Rigidity};
use super::tyre_law::{tyre_state, TyreState};
use crate::ground::Ground;

/// Below this cosine between a wheel's vertical axis and the ground's
/// normal (78 degrees) the body lies on its side: no penetration along the
/// axis is taken.
const MIN_COSINE: f64 = 0.2;

/// Why the energy cannot be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum EnergyError {
    /// A tyre end is off the ground's extent.
    OffGround,
    /// A wheel's vertical axis lies nearly along the ground.
    OnItsSide,
}

/// One tyre end against the ground.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct EndEval {
    /// The end, world, m.
    pub(crate) p: DVec3,
    /// The ground's unit normal under it.
    pub(crate) n: DVec3,
    /// The scaled normal m / (m . z).
    pub(crate) mu: DVec3,
    /// Compression, m (negative when lifted).
    pub(crate) c: f64,
    /// Its gradient in the coordinates.
    pub(crate) grad: Vec7,
    /// Where the line along the wheel's vertical axis through the end meets
    /// the ground, world, m: where the spring's force acts (on a plane
    /// exactly; on curved ground but for the couple of [`Self::couple`]).
    pub(crate) ground: DVec3,
    /// The ground's curvature times the penetration, kappa pen: the force
    /// per unit of spring force is mu - kappa pen.
    pub(crate) kappa_pen: DVec3,
}

impl EndEval {
    /// The force on the body per newton of the end's spring force.
    pub(crate) fn force_dir(&self) -> DVec3 {
        self.mu - self.kappa_pen
    }
}

/// One tyre's state.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct TyreEval {
    pub(crate) ends: [EndEval; 2],
    pub(crate) law: TyreState,
}

impl TyreEval {
    /// The tyre's force on the body from the energy (along the ground's
    /// normals), world, N.
    pub(crate) fn normal_force_n(&self) -> DVec3 {
        self.ends[0].force_dir() * self.law.force_n[0]
            + self.ends[1].force_dir() * self.law.force_n[1]
    }

    /// The moment of that force about the world's origin, N m: each end's
    /// force at the end, and the couple of its penetration measured along
    /// the turning wheel axis (pen z x f mu), which puts it at the ground.
    pub(crate) fn normal_moment_nm(&self) -> DVec3 {
        let mut m = DVec3::ZERO;
        for (e, f) in self.ends.iter().zip(self.law.force_n) {
            m += e.p.cross(e.force_dir() * f) + (e.ground - e.p).cross(e.mu * f);
        }
        m
    }

    /// Where the tyre's load acts, world: on the ground, along the segment
    /// the ends' lines to the ground span.
    pub(crate) fn centre_of_pressure_m(&self) -> DVec3 {
        let f = self.law.centre_of_pressure();
        let (a, b) = (self.ends[0].ground, self.ends[1].ground);
        (a + b) * 0.5 + (b - a) * f
    }
}

/// The energy and its derivatives at a configuration.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Eval {
    pub(crate) energy_j: f64,
    /// The gradient (minus the generalised force of weight and tyres).
    pub(crate) grad: Vec7,
    /// The tangent stiffness: the derivative of `grad` (not symmetric).
    pub(crate) stiffness: Mat7,
    pub(crate) tyres: [TyreEval; 4],
    /// Each body's centre of gravity (liquid settled), world, m.
    pub(crate) body_cg_m: [DVec3; 2],
    pub(crate) frames: Frames,
}

/// Accumulates a gradient and a symmetric Hessian (its upper triangle).
struct Acc {
    g: Vec7,
    h: Mat7,
    n: usize,
    /// The joint's axis in the world.
    axis: DVec3,
}

impl Acc {
    fn outer(&mut self, c: f64, u: &Vec7) {
        for i in 0..self.n {
            let cu = c * u[i];
            if cu != 0.0 {
                for j in i..self.n {
                    self.h[i][j] += cu * u[j];
                }
            }
        }
    }

    /// c (u v^T + v u^T).
    fn sym(&mut self, c: f64, u: &Vec7, v: &Vec7) {
        for i in 0..self.n {
            let (cu, cv) = (c * u[i], c * v[i]);
            for j in i..self.n {
                self.h[i][j] += cu * v[j] + cv * u[j];
            }
        }
    }

    /// c times the Hessian terms of a point's (or a direction's) second
    /// variation, for a gradient `a` of the function on it: r is the
    /// vector the rotation turns (from the rear body's origin for a point,
    /// the direction itself), r1 the one the joint turns.
    fn second_variation(&mut self, c: f64, a: DVec3, r: DVec3, r1: DVec3, front: bool) {
        let ar = a.dot(r);
        let ra = [r.x, r.y, r.z];
        let aa = [a.x, a.y, a.z];
        for i in 0..3 {
            for j in i..3 {
                let mut v = 0.5 * (ra[i] * aa[j] + aa[i] * ra[j]);
                if i == j {
                    v -= ar;
                }
                self.h[3 + i][3 + j] += c * v;
            }
        }
        if front && self.n == 7 {
            let ax = self.axis;
            let tq = ax.cross(r1).cross(a);
            self.h[3][6] += c * tq.x;
            self.h[4][6] += c * tq.y;
            self.h[5][6] += c * tq.z;
            self.h[6][6] += c * a.dot(ax.cross(ax.cross(r1)));
        }
    }

    fn point(&mut self, c: f64, k: &PointKin, a: DVec3) {
        let row = k.along(a);
        for i in 0..self.n {
            self.g[i] += c * row[i];
        }
        self.second_variation(c, a, k.r0, k.r1, k.body == 1);
    }
}

/// The ground under a point: height, gradient, curvature.
fn surface<G: Ground + ?Sized>(
    ground: &G,
    p: DVec3,
) -> Result<crate::ground::Surface, EnergyError> {
    ground
        .surface(DVec2::new(p.x, p.y))
        .ok_or(EnergyError::OffGround)
}

/// One end's compression with its chart gradient and Hessian, added
/// (weighted by `force`) into `acc`; returns the end's state.
fn end_eval<G: Ground + ?Sized>(
    ground: &G,
    frames: &Frames,
    body: usize,
    end_m: DVec3,
    z: &DirKin,
    preload_m: f64,
) -> Result<(EndEval, EndJets), EnergyError> {
    let pk = frames.point(body, end_m);
    let s = surface(ground, pk.p)?;
    let m = DVec3::new(-s.gradient.x, -s.gradient.y, 1.0);
    let d = m.dot(z.v);
    let n = m / m.length();
    if !(d > MIN_COSINE * m.length()) {
        return Err(EnergyError::OnItsSide);
    }
    let f = s.height_m - pk.p.z;
    let pen = f / d;
    let mu = m / d;
    let [hxx, hxy, hyy] = s.curvature;
    // kappa = Hh z / D (Hh the ground's curvature in x, y).
    let kappa = DVec3::new(hxx * z.v.x + hxy * z.v.y, hxy * z.v.x + hyy * z.v.y, 0.0) / d;
    let ds_dp = kappa * pen - mu;
    let ds_dz = mu * (-pen);
    let p_mu = pk.along(mu);
    let z_mu = z.along(mu);
    let mut grad = pk.along(ds_dp);
    let zg = z.along(ds_dz);
    for i in 0..N {
        grad[i] += zg[i];
    }
    Ok((
        EndEval {
            p: pk.p,
            n,
            mu,
            c: pen + preload_m,
            grad,
            ground: pk.p + z.v * pen,
            kappa_pen: kappa * pen,
        },
        EndJets {
            pk,
            pen,
            d,
            curvature: s.curvature,
            third: s.third,
            kappa,
            ds_dp,
            ds_dz,
            p_mu,
            z_mu,
        },
    ))
}

/// What an end's Hessian needs besides its state.
#[derive(Clone, Copy)]
struct EndJets {
    pk: PointKin,
    pen: f64,
    d: f64,
    curvature: [f64; 3],
    third: [f64; 4],
    kappa: DVec3,
    ds_dp: DVec3,
    ds_dz: DVec3,
    p_mu: Vec7,
    z_mu: Vec7,
}

/// Add `c` times the chart Hessian of an end's penetration (not its
/// gradient) to `acc`.
fn add_end_hessian(acc: &mut Acc, c: f64, j: &EndJets, z: &DirKin) {
    let s = j.pen;
    // J_z^T S_zz J_z = 2 s z_mu z_mu^T; the cross terms p_mu z_mu^T + z_mu p_mu^T.
    acc.outer(2.0 * s * c, &j.z_mu);
    acc.sym(c, &j.p_mu, &j.z_mu);
    let [hxx, hxy, hyy] = j.curvature;
    if j.curvature.iter().chain(j.third.iter()).any(|x| *x != 0.0) {
        let p_k = j.pk.along(j.kappa);
        let px = j.pk.along(DVec3::X);
        let py = j.pk.along(DVec3::Y);
        let zx = z.along(DVec3::X);
        let zy = z.along(DVec3::Y);
        let id = 1.0 / j.d;
        // J_P^T S_PP J_P: Hh / D - (mu k^T + k mu^T) + 2 s k k^T.
        acc.outer(c * hxx * id, &px);
        acc.sym(c * hxy * id, &px, &py);
        acc.outer(c * hyy * id, &py);
        acc.sym(-c, &j.p_mu, &p_k);
        acc.outer(2.0 * s * c, &p_k);
        // The curvature's change: (s / D) T[z].
        let [t3, t2, t1, t0] = j.third;
        let (zx_, zy_) = (z.v.x, z.v.y);
        let (txx, txy, tyy) = (
            t3 * zx_ + t2 * zy_,
            t2 * zx_ + t1 * zy_,
            t1 * zx_ + t0 * zy_,
        );
        acc.outer(c * s * id * txx, &px);
        acc.sym(c * s * id * txy, &px, &py);
        acc.outer(c * s * id * tyy, &py);
        // Cross terms: -2 s k mu^T + s Hh / D, and their transposes.
        acc.sym(-2.0 * s * c, &p_k, &j.z_mu);
        acc.sym(c * s * hxx * id, &px, &zx);
        acc.sym(c * s * hxy * id, &px, &zy);
        acc.sym(c * s * hxy * id, &py, &zx);
        acc.sym(c * s * hyy * id, &py, &zy);
    }
    acc.second_variation(c, j.ds_dp, j.pk.r0, j.pk.r1, j.pk.body == 1);
    acc.second_variation(c, j.ds_dz, z.v, z.v, z.body == 1);
}

/// The energy of `model` on `ground` under the effective gravity `g` at
/// `c`, with stiffness under `rigidity`.
pub(crate) fn evaluate<G: Ground + ?Sized>(
    model: &Model,
    ground: &G,
    rigidity: Rigidity,
    c: &Config,
    g: DVec3,
) -> Result<Eval, EnergyError> {
    let frames = Frames::new(model, c);
    let n = frames.n;
    let mut acc = Acc {
        g: ZERO7,
        h: ZERO77,
        n,
        axis: frames.axis,
    };
    let mut energy = 0.0;
    let mut body_cg_m = [DVec3::ZERO; 2];
    // Weight: -m g . P at each body's centre of gravity, the liquid
    // settled (its gradient is the settled centroid's weight: the envelope
    // theorem).
    for b in 0..model.bodies().len() {
        let body = &model.bodies[b];
        let m = body.total_mass_kg();
        let g_body = frames.rot[b].transpose() * g;
        let cg = body.cg_under(g_body);
        let pk = frames.point(b, cg);
        body_cg_m[b] = pk.p;
        if m > 0.0 {
            energy -= m * g.dot(pk.p);
            acc.point(1.0, &pk, -g * m);
        }
    }
    if model.joint.is_none() {
        body_cg_m[1] = body_cg_m[0];
    }
    let mut tyres = [TyreEval::default(); 4];
    for (i, t) in model.tyres.iter().enumerate() {
        let z = frames.direction(t.body, DVec3::Z);
        let pre = t.preload_m(rigidity);
        let (e0, j0) = end_eval(ground, &frames, t.body, t.ends_m[0], &z, pre)?;
        let (e1, j1) = end_eval(ground, &frames, t.body, t.ends_m[1], &z, pre)?;
        let law = tyre_state(
            t.law,
            t.stiffness_n_m(rigidity),
            [e0.c, e1.c],
            t.onset_m[rigidity as usize],
        );
        tyres[i] = TyreEval {
            ends: [e0, e1],
            law,
        };
        if law.load_n() <= 0.0 && law.energy_j <= 0.0 {
            continue;
        }
        energy += law.energy_j;
        let grads = [&e0.grad, &e1.grad];
        for e in 0..2 {
            for k in 0..n {
                acc.g[k] += law.force_n[e] * grads[e][k];
            }
        }
        // Material: sum K_ee' grad_e grad_e'^T.
        let k = law.stiffness_n_m;
        acc.outer(k[0][0], grads[0]);
        acc.outer(k[1][1], grads[1]);
        acc.sym(k[0][1], grads[0], grads[1]);
        // Geometric: each end's force times its penetration's Hessian.
        if law.force_n[0] != 0.0 {
            add_end_hessian(&mut acc, law.force_n[0], &j0, &z);
        }
        if law.force_n[1] != 0.0 {
            add_end_hessian(&mut acc, law.force_n[1], &j1, &z);
        }
    }
    // The symmetric Hessian, then the turn of the gradient: -1/2 [M]x in
    // the rotation block.
    let mut k = acc.h;
    for i in 0..n {
        for j in 0..i {
            k[i][j] = k[j][i];
        }
    }
    let m = DVec3::new(acc.g[3], acc.g[4], acc.g[5]);
    let half = DMat3::from_cols(
        DVec3::new(0.0, m.z, -m.y),
        DVec3::new(-m.z, 0.0, m.x),
        DVec3::new(m.y, -m.x, 0.0),
    ) * -0.5;
    for i in 0..3 {
        for j in 0..3 {
            k[3 + i][3 + j] += half.col(j)[i];
        }
    }
    Ok(Eval {
        energy_j: energy,
        grad: acc.g,
        stiffness: k,
        tyres,
        body_cg_m,
        frames,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::{Flat, HeightField};
    use crate::mechanics::ContactSpec;
    use crate::vehicle::{AxleSpec, CgSpec, ConventionalSpec, FrontAxleSpec, PivotSpec, Vehicle};

    fn pivot_tractor(k: Option<f64>) -> Model {
        let v = Vehicle::conventional(ConventionalSpec {
            mass_kg: 950.0,
            wheelbase_m: 1.2,
            max_steer_rad: 0.7,
            cg: CgSpec {
                forward_m: 0.8,
                left_m: 0.05,
                height_m: 0.6,
            },
            front_axle: FrontAxleSpec {
                track_m: 0.6,
                tyre_width_m: 0.26,
                kingpin_offset_m: 0.0,
                pivot: Some(PivotSpec {
                    height_m: 0.45,
                    stop_rad: Some(0.17),
                }),
            },
            rear_axle: AxleSpec {
                track_m: 0.8,
                tyre_width_m: 0.2,
            },
        })
        .unwrap();
        let contacts = ContactSpec {
            stiffness_n_m: [k; 4],
            ..ContactSpec::braked()
        };
        Model::new(&v, v.straight(), &contacts).unwrap()
    }

    fn config() -> Config {
        Config {
            position_m: DVec3::new(0.01, -0.02, -0.004),
            rotation: DMat3::from_euler(glam::EulerRot::ZYX, 0.1, 0.03, -0.04),
            joint_rad: 0.05,
        }
    }

    fn wavy() -> Vec<f64> {
        let (nx, ny) = (41, 41);
        (0..nx * ny)
            .map(|k| {
                let (i, j) = ((k % nx) as f64, (k / nx) as f64);
                0.02 * (0.7 * i).sin() + 0.015 * (0.5 * j).cos() + 0.002 * i
            })
            .collect()
    }

    /// The gradient against central differences of the energy, and the
    /// stiffness against central differences of the gradient (each at the
    /// moved configuration, in its own coordinates), on a plane and on a
    /// curved height field, for the jointed tractor on tyre springs.
    #[test]
    fn gradient_and_stiffness_are_the_derivatives() {
        let model = pivot_tractor(Some(8e4));
        let h = wavy();
        let field =
            HeightField::new(DVec2::new(-2.0, -2.0), DVec2::splat(0.12), 41, 41, &h).unwrap();
        let g = DVec3::new(1.5, -2.0, -9.4);
        for ground in [&Flat as &dyn Ground, &field as &dyn Ground] {
            let c = config();
            let e = evaluate(&model, ground, Rigidity::Plane, &c, g).unwrap();
            let step = 1e-6;
            for j in 0..7 {
                let mut d = ZERO7;
                d[j] = step;
                let up =
                    evaluate(&model, ground, Rigidity::Plane, &c.stepped(&d, true), g).unwrap();
                d[j] = -step;
                let dn =
                    evaluate(&model, ground, Rigidity::Plane, &c.stepped(&d, true), g).unwrap();
                let fd = (up.energy_j - dn.energy_j) / (2.0 * step);
                assert!(
                    (fd - e.grad[j]).abs() < 1e-5 * (1.0 + e.grad[j].abs()),
                    "grad {j}: {fd} {}",
                    e.grad[j]
                );
                for i in 0..7 {
                    let fd = (up.grad[i] - dn.grad[i]) / (2.0 * step);
                    let scale = 1.0 + e.stiffness[i][j].abs();
                    assert!(
                        (fd - e.stiffness[i][j]).abs() < 1e-5 * scale,
                        "plane {} stiffness {i} {j}: {fd} {}",
                        ground.plane().is_some(),
                        e.stiffness[i][j]
                    );
                }
            }
        }
    }
}
