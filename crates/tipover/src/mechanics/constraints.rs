//! The tyres' grips, the joint's stops, and the conditions that place a
//! vehicle (MODEL section 10).
//!
//! A tyre holds the ground tangentially through stiff springs on the
//! motion of its contact since it took hold (its grips): across its wheel
//! (every loaded tyre), along it (a braked one, where it bears: at its
//! centre of pressure), and an open differential's two wheels rolling
//! equally and oppositely (a spring on the sum of their motions along).
//! Each gives by [`LATERAL_GIVE`] of the vehicle's length under its static
//! load, so that where several hold one motion (two braked axles; two
//! differentials; a braked axle on uneven ground, whose contacts at
//! different heights would lock the body's pitch) they share it as their
//! stiffnesses do, as real tyres' compliances share it, and no reaction
//! rests on a small difference of geometry. The grips are on velocities:
//! a rolling wheel's contact moves along freely, so the configuration a
//! path reaches integrates them. A grip's force is along its direction at
//! its point, turning with the body.
//!
//! The joint's stop (or a joint held at an angle) and a placement are
//! conditions of positions: rows the search holds exactly.

use glam::DVec3;

use super::config::{Frames, PointKin};
use super::energy::Eval;
use super::linalg::{Mat7, Rows, Vec7, MAX_ROWS, ZERO7};
use super::model::{Model, Wheels};

/// What a row is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Source {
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
    /// How far the condition is from holding.
    pub(crate) fn value(&self) -> f64 {
        match *self {
            Source::Joint(v) | Source::Place(v) => v,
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

/// A tyre gives sideways by this fraction of the vehicle's length under a
/// sideways force equal to its static load: enough that a pivoting axle
/// swings on rigid contacts (its tyres scrub a few micrometres across the
/// ground as it does), small enough that no result moves by it (a contact
/// creeps a tenth of a millimetre at a friction demand of one).
pub const LATERAL_GIVE: f64 = 1e-4;

/// A braked tyre (or an open differential's pair) gives along its wheel
/// by this fraction of the vehicle's length under its static load: ten
/// times more stiffly than across, as a tyre's longitudinal slip stiffness
/// exceeds its cornering stiffness. The ratio matters where a mechanism
/// rests on the grips: a pivoting axle on one tyre is held by that tyre's
/// sideways grip, which the vehicle's yaw on its braked axle relieves; at
/// equal gives the yaw lets the axle fall past its stop's catch (heading
/// 300 on the pivoting tractor: tip 38.18 degrees, where the axle on its
/// stop and the tractor's three contacts give 37.49).
pub const ALONG_GIVE: f64 = 0.1 * LATERAL_GIVE;

/// The grips' slots: across each tyre's wheel (0-3), along a braked
/// tyre's (4-7), an open differential's two wheels together (8, 9: rear,
/// front axle).
pub(crate) const GRIPS: usize = 10;

/// One grip: a stiff spring on the motion along its row (the velocity of
/// its points along their directions, summed), its force -k d along each
/// direction at each point for a stretch d.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grip {
    pub(crate) row: Vec7,
    /// Stiffness, N/m.
    pub(crate) k: f64,
    /// Where it acts: (tyre, body, world point, world direction), one or
    /// two of them.
    pub(crate) at: [(usize, usize, DVec3, DVec3); 2],
    pub(crate) points: usize,
}

impl Grip {
    /// Its points.
    pub(crate) fn points(&self) -> &[(usize, usize, DVec3, DVec3)] {
        &self.at[..self.points]
    }
}

/// The grips in force at `ev` for the tyres whose contact ends `active`
/// bear (every wheel taken as braked when `braked`).
pub(crate) fn grips(
    model: &Model,
    ev: &Eval,
    active: &[[bool; 2]; 4],
    rigidity: super::model::Rigidity,
    braked: bool,
) -> [Option<Grip>; GRIPS] {
    let f = &ev.frames;
    let mut out = [None; GRIPS];
    let bears = |i: usize| active[i][0] || active[i][1];
    let k_of = |i: usize| model.tyres[i].static_load_n(rigidity) / (LATERAL_GIVE * model.length_m);
    let k_along = |i: usize| model.tyres[i].static_load_n(rigidity) / (ALONG_GIVE * model.length_m);
    let mut along: [Option<(Vec7, DVec3, DVec3)>; 4] = [None; 4];
    for (i, t) in model.tyres.iter().enumerate() {
        if !bears(i) {
            continue;
        }
        let rot = f.rot[t.body];
        // On the tread, where the tyre bears: at its centre of pressure
        // along the segment (across the wheel every point of the segment
        // moves alike; along it a braked tyre turns about where it bears).
        let share = ev.tyres[i].law.centre_of_pressure();
        let (a, b) = (ev.tyres[i].ends[0].p, ev.tyres[i].ends[1].p);
        let at = (a + b) * 0.5 + (b - a) * share;
        let pk = f.point_at(t.body, at);
        let lat = rot * t.lateral;
        out[i] = Some(Grip {
            row: pk.along(lat),
            k: k_of(i),
            at: [(i, t.body, at, lat); 2],
            points: 1,
        });
        let fwd = rot * t.forward;
        along[i] = Some((pk.along(fwd), at, fwd));
        if braked || t.wheels == Wheels::Braked {
            out[4 + i] = Some(Grip {
                row: pk.along(fwd),
                k: k_along(i),
                at: [(i, t.body, at, fwd); 2],
                points: 1,
            });
        }
    }
    if braked {
        return out;
    }
    for axle in 0..2 {
        let (l, r) = (2 * axle, 2 * axle + 1);
        if model.tyres[l].wheels != Wheels::Differential {
            continue;
        }
        let (Some(a), Some(b)) = (along[l], along[r]) else {
            continue;
        };
        let mut row = a.0;
        for (x, y) in row.iter_mut().zip(b.0) {
            *x += y;
        }
        // Against a roll of both wheels along by d the spring stretches by
        // 2 d and pushes each by 2 k d: the two wheels' own stiffness.
        out[8 + axle] = Some(Grip {
            row,
            k: 0.25 * (k_along(l) + k_along(r)),
            at: [
                (l, model.tyres[l].body, a.1, a.2),
                (r, model.tyres[r].body, b.1, b.2),
            ],
            points: 2,
        });
    }
    out
}

/// The grips that let go when tyre `i` lifts: its own two, and its axle's
/// differential.
pub(crate) fn grips_of(i: usize) -> [usize; 3] {
    [i, 4 + i, 8 + i / 2]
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
