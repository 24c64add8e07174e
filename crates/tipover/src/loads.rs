//! Static wheel loads, lateral load transfer and the sliding check (SPEC
//! section 9).
//!
//! With four contacts on a rigid chassis the normal loads are statically
//! indeterminate; the tyres' vertical stiffness decides them. Each tyre is a
//! linear spring, the ground a plane, so the deflections are a plane too:
//! F_i = k_i (w + a x_i + b y_i). Force and moment balance about axes in the
//! ground plane (tangential forces at the ground have no moment about them)
//! give three equations: the loads sum to the normal force N and their
//! resultant passes through P, where the line of the effective gravity
//! through the centre of gravity meets the ground. A load that comes out
//! negative means that wheel has lifted: it is set to zero and the other
//! three, now determinate, carry N.

use glam::{DVec2, DVec3};

use crate::stability::project;
use crate::stance::Stance;

/// Normal load on each wheel, N: rear left, rear right, front left, front right.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelLoads {
    /// Loads, N, in the order of the stance's contacts.
    pub normal_n: [f64; 4],
    /// Lateral load transfer ratio (F_right - F_left) / (F_right + F_left):
    /// 0 balanced, +1 or -1 when one side carries everything (lift-off).
    pub ltr: f64,
    /// The ratio of the tangential to the normal component of the effective
    /// gravity: the friction coefficient the tyres must supply not to slide.
    pub friction_demand: f64,
    /// Which wheels have lifted.
    pub lifted: [bool; 4],
}

/// Why wheel loads cannot be given.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// Mass, stiffness or gravity not usable.
    #[error("wheel loads need a positive mass, positive tyre stiffnesses and a gravity that presses into the ground")]
    BadInput,
    /// The projection lies outside the three remaining contacts: the vehicle
    /// is tipping over and no static loads exist.
    #[error("the vehicle is tipping over: no static wheel loads")]
    Tipping,
}

/// Solve the 3x3 system m x = v by Cramer's rule; `None` if singular.
fn solve3(m: [[f64; 3]; 3], v: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    if !(d.abs() > 1e-300) {
        return None;
    }
    let mut out = [0.0; 3];
    for (col, slot) in out.iter_mut().enumerate() {
        let mut mc = m;
        for row in 0..3 {
            mc[row][col] = v[row];
        }
        *slot = det(&mc) / d;
    }
    Some(out)
}

/// Static normal loads on the wheels of `stance` under the effective gravity
/// `gravity_m_s2` (stance frame) for a vehicle of `mass_kg`, with tyre
/// vertical stiffnesses `stiffness_n_m` (rear left, rear right, front left,
/// front right; equal values give the loads of equal tyres).
pub fn wheel_loads(
    stance: &Stance,
    gravity_m_s2: DVec3,
    mass_kg: f64,
    stiffness_n_m: [f64; 4],
) -> Result<WheelLoads, LoadError> {
    let g = gravity_m_s2;
    if !(mass_kg > 0.0
        && g.is_finite()
        && g.z < 0.0
        && stiffness_n_m.iter().all(|k| *k > 0.0 && k.is_finite()))
    {
        return Err(LoadError::BadInput);
    }
    let n = mass_kg * -g.z;
    let p = project(stance.cg_m, g);
    let c: [DVec2; 4] =
        core::array::from_fn(|i| (stance.contacts[i].a + stance.contacts[i].b) / 2.0);
    // Beyond the tyres' outer edges no static loads exist.
    let inside = crate::support_polygon::SupportPolygon::from_contacts(&stance.contacts)
        .is_ok_and(|poly| poly.depth_m(p) >= 0.0);
    if !inside {
        return Err(LoadError::Tipping);
    }
    // Loads this small below zero are rounding, not a lifted wheel.
    let floor = -LOAD_ROUNDING * n;
    let (loads, lifted) = if let Some(joint) = &stance.pivot {
        jointed(&c, p, n, g, joint, floor)?
    } else {
        springs(&c, p, n, stiffness_n_m)
            .filter(|f| f.iter().all(|x| *x >= floor))
            .map(|f| (f, [false; 4]))
            .or_else(|| three_wheels(&c, p, n, floor))
            .or_else(|| two_wheels(&c, p, n))
            .ok_or(LoadError::Tipping)?
    };
    let left = loads[0] + loads[2];
    let right = loads[1] + loads[3];
    Ok(WheelLoads {
        normal_n: loads,
        ltr: (right - left) / (right + left),
        friction_demand: g.truncate().length() / -g.z,
        lifted,
    })
}

/// Loads with a roll joint (a pivoting axle or an oscillating joint): the
/// four loads are determinate. Besides the whole vehicle's balance (the
/// loads sum to N through P), the front part's roll balance about the joint
/// axis: its weight and its contact forces have no net moment about it, the
/// joint passing none. The tangential forces are taken proportional to the
/// normal ones (the same friction used at every tyre). When a wheel comes
/// out lifting, with stops the vehicle rests rigid on the other three; without,
/// it is tipping.
fn jointed(
    c: &[DVec2; 4],
    p: DVec2,
    n: f64,
    g: DVec3,
    joint: &crate::stance::Pivot,
    floor: f64,
) -> Result<([f64; 4], [bool; 4]), LoadError> {
    let t = g.truncate() / g.z; // tangential force per unit normal load
    let u = DVec3::new(joint.axis.x, joint.axis.y, 0.0);
    let j = joint.point_m;
    let arm = |q: DVec3, f: DVec3| (q - j).cross(f).dot(u);
    let contact = DVec3::new(t.x, t.y, 1.0);
    let weight = if joint.front.mass_kg > 0.0 {
        joint.front.mass_kg * arm(joint.front.cg_m, g)
    } else {
        0.0
    };
    // Rows: sum of loads, x and y moments about P, the front part's roll.
    let mut m = [[0.0; 5]; 4];
    for i in 0..4 {
        let q = c[i] - p;
        m[0][i] = 1.0;
        m[1][i] = q.x;
        m[2][i] = q.y;
        m[3][i] = if i >= 2 {
            arm(DVec3::new(c[i].x, c[i].y, 0.0), contact)
        } else {
            0.0
        };
    }
    m[0][4] = n;
    m[3][4] = -weight;
    if let Some(f) = solve4(m) {
        if f.iter().all(|x| *x >= floor) {
            return Ok((f.map(|x| x.max(0.0)), [false; 4]));
        }
    }
    if joint.stop_rad.is_some() {
        if let Some(r) = three_wheels(c, p, n, floor) {
            return Ok(r);
        }
    }
    Err(LoadError::Tipping)
}

/// Gaussian elimination with partial pivoting on a 4x4 system (the last
/// column is the right-hand side); `None` if singular.
fn solve4(mut m: [[f64; 5]; 4]) -> Option<[f64; 4]> {
    for col in 0..4 {
        let pivot = (col..4).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        if !(m[pivot][col].abs() > 1e-300) {
            return None;
        }
        m.swap(col, pivot);
        let pivot_row = m[col];
        for (r, row) in m.iter_mut().enumerate() {
            if r != col {
                let k = row[col] / pivot_row[col];
                for (x, p) in row.iter_mut().zip(pivot_row.iter()).skip(col) {
                    *x -= k * p;
                }
            }
        }
    }
    Some(core::array::from_fn(|i| m[i][4] / m[i][i]))
}

/// Relative size of a negative load taken as rounding (of the total).
const LOAD_ROUNDING: f64 = 1e-9;

/// Four springs: F_i = k_i (w + a x_i + b y_i), in coordinates about P.
fn springs(c: &[DVec2; 4], p: DVec2, n: f64, k: [f64; 4]) -> Option<[f64; 4]> {
    let mut m = [[0.0; 3]; 3];
    for i in 0..4 {
        let q = c[i] - p;
        let row = [1.0, q.x, q.y];
        for r in 0..3 {
            for s in 0..3 {
                m[r][s] += k[i] * row[r] * row[s];
            }
        }
    }
    let [w, a, b] = solve3(m, [n, 0.0, 0.0])?;
    Some(core::array::from_fn(|i| {
        let q = c[i] - p;
        k[i] * (w + a * q.x + b * q.y)
    }))
}

/// One wheel lifted: the other three carry N, determinately. Of the
/// triangles that hold P, the one without the wheel the springs unload most.
fn three_wheels(c: &[DVec2; 4], p: DVec2, n: f64, floor: f64) -> Option<([f64; 4], [bool; 4])> {
    let mut best: Option<([f64; 4], [bool; 4], f64)> = None;
    for drop in 0..4 {
        let idx: [usize; 3] = core::array::from_fn(|k| if k < drop { k } else { k + 1 });
        let m = [
            [1.0, 1.0, 1.0],
            [c[idx[0]].x - p.x, c[idx[1]].x - p.x, c[idx[2]].x - p.x],
            [c[idx[0]].y - p.y, c[idx[1]].y - p.y, c[idx[2]].y - p.y],
        ];
        let Some(f) = solve3(m, [n, 0.0, 0.0]) else {
            continue;
        };
        let low = f.iter().copied().fold(f64::INFINITY, f64::min);
        if low < floor {
            continue;
        }
        let mut loads = [0.0; 4];
        for k in 0..3 {
            loads[idx[k]] = f[k].max(0.0);
        }
        let mut lifted = [false; 4];
        lifted[drop] = true;
        // Prefer the most even distribution: the largest smallest load.
        if best.is_none_or(|(_, _, b)| low > b) {
            best = Some((loads, lifted, low));
        }
    }
    best.map(|(l, w, _)| (l, w))
}

/// Both wheels of one side (or axle) carry everything: P lies between the
/// line through their contact centres and the outer edge of their tyres. The
/// split between the two follows the lever rule along that line; the offset
/// of P across it is taken by the contact patches, whose loads move toward
/// the tyres' outer edges (not modelled further).
fn two_wheels(c: &[DVec2; 4], p: DVec2, n: f64) -> Option<([f64; 4], [bool; 4])> {
    let centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
    let mut best: Option<([f64; 4], [bool; 4], f64)> = None;
    for (i, j) in [(0, 2), (1, 3), (0, 1), (2, 3)] {
        let d = c[j] - c[i];
        let len2 = d.length_squared();
        if !(len2 > 0.0) {
            continue;
        }
        let t = (p - c[i]).dot(d) / len2;
        // P must be on the far side of this line from the centre.
        let side = |q: DVec2| crate::math::cross(d, q - c[i]);
        let beyond = -side(p) * side(centre).signum() / crate::math::sqrt(len2);
        if !(0.0..=1.0).contains(&t) || beyond < 0.0 {
            continue;
        }
        let mut loads = [0.0; 4];
        loads[i] = n * (1.0 - t);
        loads[j] = n * t;
        let lifted = core::array::from_fn(|k| k != i && k != j);
        if best.is_none_or(|(_, _, b)| beyond > b) {
            best = Some((loads, lifted, beyond));
        }
    }
    best.map(|(l, w, _)| (l, w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support_polygon::Segment;

    fn rect(cg_x: f64, cg_y: f64) -> Stance {
        let p = |x: f64, y: f64| Segment {
            a: DVec2::new(x, y),
            b: DVec2::new(x, y),
        };
        Stance {
            contacts: [p(0.0, 0.5), p(0.0, -0.5), p(2.0, 0.5), p(2.0, -0.5)],
            cg_m: DVec3::new(cg_x, cg_y, 0.6),
            longitudinal: DVec2::X,
            pivot: None,
            liquid: None,
        }
    }

    const G: DVec3 = DVec3::new(0.0, 0.0, -10.0);
    const K: [f64; 4] = [1.0; 4];

    #[test]
    fn level_centred_is_a_quarter_each() {
        let l = wheel_loads(&rect(1.0, 0.0), G, 1000.0, K).unwrap();
        for f in l.normal_n {
            assert!((f - 2500.0).abs() < 1e-9);
        }
        assert!(l.ltr.abs() < 1e-12 && l.lifted == [false; 4]);
    }

    #[test]
    fn forward_cg_loads_the_front_axle_by_the_lever_rule() {
        let l = wheel_loads(&rect(1.5, 0.0), G, 1000.0, K).unwrap();
        // Front axle carries 1.5 / 2 of 10 kN.
        assert!((l.normal_n[2] + l.normal_n[3] - 7500.0).abs() < 1e-9);
        assert!((l.normal_n[0] + l.normal_n[1] - 2500.0).abs() < 1e-9);
    }

    #[test]
    fn side_slope_transfers_load_and_ltr_reaches_one_at_the_tipping_point() {
        // Lean the gravity to the left (+y) with tan = d / h = 0.5 / 0.6: P on the left edge.
        let g = DVec3::new(0.0, 10.0 * 0.5 / 0.6, -10.0);
        let l = wheel_loads(&rect(1.0, 0.0), g, 1000.0, K).unwrap();
        assert!((l.ltr + 1.0).abs() < 1e-9, "{}", l.ltr);
        assert!((l.friction_demand - 0.5 / 0.6).abs() < 1e-12);
        let half = DVec3::new(0.0, 10.0 * 0.25 / 0.6, -10.0);
        let l = wheel_loads(&rect(1.0, 0.0), half, 1000.0, K).unwrap();
        assert!((l.ltr + 0.5).abs() < 1e-9, "{}", l.ltr);
    }

    #[test]
    fn a_diagonal_lift_is_solved_on_three_wheels() {
        // CG near the front-left corner: with springs the rear-right load goes negative.
        let l = wheel_loads(&rect(1.9, 0.45), G, 1000.0, K).unwrap();
        assert_eq!(l.lifted, [false, true, false, false]);
        assert!(l.normal_n[1].abs() < 1e-12);
        let total: f64 = l.normal_n.iter().sum();
        assert!((total - 10_000.0).abs() < 1e-6);
        assert!(l.normal_n.iter().all(|f| *f >= 0.0));
    }

    #[test]
    fn beyond_the_contact_centres_one_side_carries_all() {
        // Tyres 0.2 m wide: contact centres at +-0.5 m, outer edges at +-0.6 m.
        let s = |x: f64, y: f64| Segment {
            a: DVec2::new(x, y + 0.1),
            b: DVec2::new(x, y - 0.1),
        };
        let wide = Stance {
            contacts: [s(0.0, 0.5), s(0.0, -0.5), s(2.0, 0.5), s(2.0, -0.5)],
            ..rect(1.0, 0.0)
        };
        // P between the left contact centres' line and the tyres' outer edge.
        let g = DVec3::new(0.0, 10.0 * 0.55 / 0.6, -10.0);
        let l = wheel_loads(&wide, g, 1000.0, K).unwrap();
        assert_eq!(l.lifted, [false, true, false, true]);
        assert!((l.normal_n[0] - 5000.0).abs() < 1e-9 && (l.normal_n[2] - 5000.0).abs() < 1e-9);
        assert!((l.ltr + 1.0).abs() < 1e-12);
    }

    #[test]
    fn tipping_has_no_static_loads() {
        let g = DVec3::new(0.0, 10.0 * 0.7 / 0.6, -10.0);
        assert_eq!(
            wheel_loads(&rect(1.0, 0.0), g, 1000.0, K),
            Err(LoadError::Tipping)
        );
    }
}
