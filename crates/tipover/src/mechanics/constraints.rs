//! The tangential conditions of the tyres, the joint's stops, and the
//! conditions that place a vehicle (MODEL section 10).
//!
//! A tyre's tangential condition holds its contact in the plane of its
//! own body's rim (the body's x-y plane, where the contact segments lie):
//! the velocity of its segment has no component across the wheel (every
//! loaded tyre), nor along it at the ends that bear (braked), and a
//! differential's two wheels roll equally and oppositely. The conditions are on velocities: a rolling
//! wheel's contact moves along, so the configuration a path reaches
//! integrates them; and since every contact lies in its body's rim plane,
//! the conditions never lock the springs against each other (they leave
//! the body free to sink and turn about any line in that plane).
//!
//! A condition's reaction is a force along the condition's direction at
//! its point, turning with the body; the reactions of a set of conditions
//! that hold more than they need (two braked axles) are shared in
//! proportion to the tyres' loads.

use glam::DVec3;

use super::config::{Frames, PointKin};
use super::energy::Eval;
use super::linalg::{Mat7, Rows, Vec7, MAX_ROWS, ZERO7};
use super::model::{Model, Wheels};

/// What a row is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Source {
    /// Tyre `tyre`, along the world direction `dir` at its point `at`.
    Tyre { tyre: usize, dir: DVec3, at: DVec3 },
    /// A differential: both wheels of `axle` along their headings.
    Differential {
        axle: usize,
        dirs: [DVec3; 2],
        at: [DVec3; 2],
    },
    /// The joint held at its stop or at an angle: how far it is from it, rad.
    Joint(f64),
    /// A placement condition, with how far it is from holding.
    Place(f64),
}

/// The rows of the conditions in force, each with its weight (for sharing
/// reactions) and source.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Conditions {
    pub(crate) rows: Rows,
    pub(crate) weight: [f64; MAX_ROWS],
    pub(crate) source: [Source; MAX_ROWS],
}

impl Source {
    /// How far a condition of positions is from holding (0 for a condition
    /// of velocities).
    pub(crate) fn value(&self) -> f64 {
        match *self {
            Source::Joint(v) | Source::Place(v) => v,
            _ => 0.0,
        }
    }
}

impl Conditions {
    pub(crate) const EMPTY: Conditions = Conditions {
        rows: Rows::EMPTY,
        weight: [0.0; MAX_ROWS],
        source: [Source::Joint(0.0); MAX_ROWS],
    };

    pub(crate) fn push(&mut self, row: Vec7, weight: f64, source: Source) {
        let k = self.rows.len();
        if k < MAX_ROWS {
            self.weight[k] = weight;
            self.source[k] = source;
            self.rows.push(row);
        }
    }
}

/// The tyres' tangential rows along their wheels at `ev` for the tyres
/// whose contact ends `active` bear, every wheel taken as braked when
/// `braked`: at a braked tyre's centre of pressure (so that the vehicle can
/// turn about where a braked tyre bears, its edge once it rolls onto it);
/// a differential's rolling at its two tyres' centres of pressure too. Across the wheel a
/// tyre gives a little ([`lateral_grips`]).
pub(crate) fn tyre_rows(
    model: &Model,
    ev: &Eval,
    active: &[[bool; 2]; 4],
    braked: bool,
    out: &mut Conditions,
) {
    let f = &ev.frames;
    let mut fwd_row = [ZERO7; 4];
    let mut fwd_at = [(DVec3::ZERO, DVec3::ZERO); 4];
    for (i, t) in model.tyres.iter().enumerate() {
        if !(active[i][0] || active[i][1]) {
            continue;
        }
        let law = &ev.tyres[i].law;
        let load = law.load_n().max(0.0);
        let rot = f.rot[t.body];
        let fwd = rot * t.forward;
        let wheels = if braked { Wheels::Braked } else { t.wheels };
        // Along the wheel the ground holds the tyre where it bears, at its
        // centre of pressure (a braked tyre turns about that; the forces
        // there balance with the load's).
        let at = ev.tyres[i].centre_of_pressure_m();
        let pk = f.point_at(t.body, at);
        if wheels == Wheels::Braked {
            out.push(
                pk.along(fwd),
                load,
                Source::Tyre {
                    tyre: i,
                    dir: fwd,
                    at,
                },
            );
        }
        fwd_row[i] = pk.along(fwd);
        fwd_at[i] = (fwd, at);
    }
    if braked {
        return;
    }
    let bears = |i: usize| active[i][0] || active[i][1];
    for axle in 0..2 {
        let (l, r) = (2 * axle, 2 * axle + 1);
        if model.tyres[l].wheels != Wheels::Differential || !(bears(l) && bears(r)) {
            continue;
        }
        let mut row = fwd_row[l];
        for (x, y) in row.iter_mut().zip(fwd_row[r]) {
            *x += y;
        }
        let w = 2.0
            * ev.tyres[l]
                .law
                .load_n()
                .min(ev.tyres[r].law.load_n())
                .max(0.0);
        out.push(
            row,
            w,
            Source::Differential {
                axle,
                dirs: [fwd_at[l].0, fwd_at[r].0],
                at: [fwd_at[l].1, fwd_at[r].1],
            },
        );
    }
}

/// The row that holds the joint.
pub(crate) fn joint_row() -> Vec7 {
    let mut r = ZERO7;
    r[6] = 1.0;
    r
}

/// `k` += the derivative of the generalised force of the force `f` at the
/// body point `pk` (the force turning with the body when `follower`, fixed
/// in the world otherwise) in the coordinates.
pub(crate) fn add_force_jacobian(
    k: &mut Mat7,
    fr: &Frames,
    pk: &PointKin,
    f: DVec3,
    follower: bool,
) {
    let r0 = pk.r0;
    let rf = r0.dot(f);
    // Translation rows: d F = eps_theta x F (+ eps_q A x F).
    // Rotation rows: d(r0 x F).
    for i in 0..3 {
        for j in 0..3 {
            let e = |v: DVec3, a: usize| v[a];
            let id = if i == j { 1.0 } else { 0.0 };
            // r0 F^T - (r0 . F) I, and for a follower + (r0 . F) I - F r0^T.
            let mut th = e(r0, i) * e(f, j) - rf * id;
            if follower {
                th += rf * id - e(f, i) * e(r0, j);
                // -[F]x: row i, column j.
                let cross = DVec3::new(
                    [0.0, -f.z, f.y][j],
                    [f.z, 0.0, -f.x][j],
                    [-f.y, f.x, 0.0][j],
                );
                k[i][3 + j] -= cross[i];
            }
            k[3 + i][3 + j] += th;
        }
    }
    if !(pk.body == 1 && fr.n == 7) {
        return;
    }
    let a = fr.axis;
    let r1 = pk.r1;
    // Column of eps_q.
    let dq_t = if follower { a.cross(f) } else { DVec3::ZERO };
    let mut dq_th = a.cross(r1).cross(f);
    if follower {
        dq_th += r0.cross(a.cross(f));
    }
    for i in 0..3 {
        k[i][6] += dq_t[i];
        k[3 + i][6] += dq_th[i];
    }
    // Row of the joint's generalised force (A x r1) . F.
    let r1f = r1.dot(f);
    let mut row_th = a.cross(r1.cross(f)) + f * a.dot(r1) - a * r1f;
    let mut qq = a.dot(a.cross(r1).cross(f));
    if follower {
        row_th += a * r1f - r1 * a.dot(f);
        qq += a.dot(r1.cross(a.cross(f)));
    }
    for j in 0..3 {
        k[6][3 + j] += row_th[j];
    }
    k[6][6] += qq;
}

/// `k` += the derivative of the reactions `lambda` of the conditions
/// `conds` (their generalised force sum lambda_k row_k, at fixed lambda
/// and fixed points of application). A braked tyre's row sits at its
/// centre of pressure, which a stiff tyre moves across its segment with a
/// turn of nanoradians: that shift's term (the reaction times the centre's
/// sensitivity) would dominate the stiffness with nothing physical behind
/// it, so it is left out, and Newton's method converges linearly there
/// rather than wander.
pub(crate) fn add_reaction_jacobian(
    k: &mut Mat7,
    model: &Model,
    ev: &Eval,
    conds: &Conditions,
    lambda: &[f64; MAX_ROWS],
) {
    let fr = &ev.frames;
    for (c, &l) in conds.source[..conds.rows.len()].iter().zip(lambda) {
        if l == 0.0 {
            continue;
        }
        match *c {
            Source::Tyre { tyre, dir, at } => {
                let pk = fr.point_at(model.tyres[tyre].body, at);
                add_force_jacobian(k, fr, &pk, dir * l, true);
            }
            Source::Differential { axle, dirs, at } => {
                for s in 0..2 {
                    let pk = fr.point_at(model.tyres[2 * axle + s].body, at[s]);
                    add_force_jacobian(k, fr, &pk, dirs[s] * l, true);
                }
            }
            Source::Joint(_) | Source::Place(_) => {}
        }
    }
}

/// A tyre gives sideways by this fraction of the vehicle's length under a
/// sideways force equal to its static load: enough that a pivoting axle
/// swings on rigid contacts (its tyres scrub a few micrometres across the
/// ground as it does), small enough that no result moves by it (a contact
/// creeps a tenth of a millimetre at a friction demand of one).
pub const LATERAL_GIVE: f64 = 1e-4;

/// One tyre's grip across its wheel: a stiff spring on the velocity of its
/// segment across the wheel (the same at every point of the segment, so
/// it is taken at the centre).
#[derive(Clone, Copy, Debug)]
pub(crate) struct LateralGrip {
    pub(crate) row: Vec7,
    /// Stiffness, N/m: the tyre's static load over [`LATERAL_GIVE`] of the
    /// vehicle's length.
    pub(crate) k: f64,
    pub(crate) dir: DVec3,
    pub(crate) at: DVec3,
    pub(crate) body: usize,
}

/// The lateral grips of the tyres `active` at `ev` (`None` for the others).
pub(crate) fn lateral_grips(
    model: &Model,
    ev: &Eval,
    active: &[[bool; 2]; 4],
    rigidity: super::model::Rigidity,
) -> [Option<LateralGrip>; 4] {
    let f = &ev.frames;
    core::array::from_fn(|i| {
        let t = &model.tyres[i];
        if !(active[i][0] || active[i][1]) {
            return None;
        }
        let centre = f.point(t.body, t.centre_m());
        let dir = f.rot[centre.body] * t.lateral;
        Some(LateralGrip {
            row: centre.along(dir),
            k: t.static_load_n(rigidity) / (LATERAL_GIVE * model.length_m),
            dir,
            at: centre.p,
            body: centre.body,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::config::Config;
    use glam::DMat3;

    fn pivot() -> Model {
        use crate::vehicle::{
            AxleSpec, CgSpec, ConventionalSpec, FrontAxleSpec, PivotSpec, Vehicle,
        };
        let v = Vehicle::conventional(ConventionalSpec {
            mass_kg: 950.0,
            wheelbase_m: 1.2,
            max_steer_rad: 0.7,
            cg: CgSpec {
                forward_m: 0.8,
                left_m: 0.0,
                height_m: 0.6,
            },
            front_axle: FrontAxleSpec {
                track_m: 0.6,
                tyre_width_m: 0.26,
                kingpin_offset_m: 0.0,
                pivot: Some(PivotSpec {
                    height_m: 0.45,
                    stop_rad: None,
                }),
            },
            rear_axle: AxleSpec {
                track_m: 0.8,
                tyre_width_m: 0.2,
            },
        })
        .unwrap();
        Model::new(&v, v.straight(), &crate::mechanics::ContactSpec::braked()).unwrap()
    }

    /// The generalised force of a force at a body point: its derivative
    /// against central differences (each at the moved configuration), for
    /// a fixed and a turning force, on both bodies.
    #[test]
    fn the_force_jacobian_is_the_derivative_of_the_generalised_force() {
        let model = pivot();
        let c = Config {
            position_m: DVec3::new(0.1, -0.2, 0.05),
            rotation: DMat3::from_euler(glam::EulerRot::ZYX, 0.3, -0.1, 0.2),
            joint_rad: 0.15,
        };
        let p_model = DVec3::new(1.1, 0.25, 0.1);
        let f_model = DVec3::new(0.3, -1.0, 0.7);
        for body in [0, 1] {
            for follower in [false, true] {
                let q_of = |c: &Config| {
                    let fr = Frames::new(&model, c);
                    let pk = fr.point(body, p_model);
                    let f = if follower {
                        fr.rot[pk.body] * f_model
                    } else {
                        f_model
                    };
                    (pk.along(f), fr, pk, f)
                };
                let (_, fr, pk, f) = q_of(&c);
                let mut k = [[0.0; 7]; 7];
                add_force_jacobian(&mut k, &fr, &pk, f, follower);
                let h = 1e-6;
                for j in 0..7 {
                    let mut d = ZERO7;
                    d[j] = h;
                    let up = q_of(&c.stepped(&d, true)).0;
                    d[j] = -h;
                    let dn = q_of(&c.stepped(&d, true)).0;
                    for i in 0..7 {
                        let fd = (up[i] - dn[i]) / (2.0 * h);
                        assert!(
                            (fd - k[i][j]).abs() < 1e-7,
                            "body {body} follower {follower} [{i}][{j}]: {fd} {}",
                            k[i][j]
                        );
                    }
                }
            }
        }
    }
}
