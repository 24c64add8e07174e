//! A rigid vehicle straddling the crest of a roof: the core against an
//! independent solution of the same contact law, written here in the
//! vehicle's cross-section.
//!
//! The vehicle (`equal_tracks`: contact centres 1.0 m apart, tyres 0.2 m
//! wide, centre of gravity 0.8 m up at mid-wheelbase) heads east 0.1 m
//! north (left) of the crest of z = -s |n - n0|, on 0.1 m cells with the
//! crest on a grid line, so that every contact end is at least 0.3 m from
//! the crest, where the bicubic surface is the roof's face exactly. Its
//! tyres are rigid, and a rigid body on four contacts of uneven ground is
//! not determinate: it gets the stiff default of MODEL section 10, the
//! `ends` law (two springs of K / 2, K deflecting 1 mm under the tyre's
//! static load of W / 4). Its equilibrium is then a cross-section problem
//! (front and rear axles alike, no pitch): the body's height and roll and
//! the total sideways grip, from the balance of forces and of moments
//! about the centre of gravity, each end's force along its face's normal
//! with the component K / 2 (c - onset / 2) along the body's z (c the
//! compression along z: the preload plus the depth below the face
//! measured along z), the grips along the body's y at ground level.
//!
//! The tipping axes are lines through loaded ends (MODEL section 10): the
//! lateral margin about a line along the body's x through the body point
//! at y_a is atan(|y_a| / 0.8) plus or minus the roll.

use glam::DVec3;
use tipover_terrain::placement::{place, Method, Placement, TerrainVehicle};

use crate::common::{dem_of, equal_tracks};

/// The independent solution: Newton's method on three balances converges
/// to rounding; the one thing it leaves out is where along the body's y
/// the sideways grips act (their total, tens of newtons, tilted by the
/// roll, over a lever of some tenths of a metre: 0.1 N m of the 200 N m
/// the roll comes from). Angles agree to this.
const CROSS_SECTION_TOL_RAD: f64 = 2e-6;
/// Each axle side's normal load: the grips' share of the faces' normals
/// (tens of newtons times the slope) is left out.
const SIDE_LOAD_TOL_N: f64 = 10.0;

const H_CG_M: f64 = 0.8;
/// Body y of the ends: left outer, left inner, right inner, right outer.
const ENDS_Y_M: [f64; 4] = [0.6, 0.4, -0.4, -0.6];
/// The body's centre line is this far left of the crest, m.
const OFFSET_M: f64 = 0.1;

/// What the cross-section gives: the roll (rad, positive lowering the
/// right side), each end's compression (m) and each side's normal load
/// per axle (left, right), N.
struct Section {
    roll_rad: f64,
    compression_m: [f64; 4],
    side_load_n: [f64; 2],
}

/// The cross-section's equilibrium on the roof of slope `s` under an axle's
/// share of the weight, `w_axle_n`, each tyre of stiffness `k_n_m`.
fn cross_section(s: f64, w_axle_n: f64, k_n_m: f64) -> Section {
    let preload = (w_axle_n / 2.0) / k_n_m;
    let onset = tipover::mechanics::tyre_law::ENDS_ONSET * preload;
    let end_force = |c: f64| {
        let q = 0.25 * k_n_m;
        if c <= 0.0 {
            0.0
        } else if c < onset {
            q * c * c / onset
        } else {
            q * (2.0 * c - onset)
        }
    };
    // Unknowns: the body origin's height z0 (m), the roll phi (rad) and the
    // total sideways grip f (N, along the body's y). In the (y, z) plane of
    // the section, y left from the crest.
    let residual = |x: [f64; 3]| -> ([f64; 3], [f64; 4], [f64; 2]) {
        let [z0, phi, f] = x;
        let (sn, cs) = phi.sin_cos();
        let yb = (cs, sn);
        let zb = (-sn, cs);
        let g = (OFFSET_M - H_CG_M * sn, z0 + H_CG_M * cs);
        let (mut fy, mut fz, mut m) = (0.0, 0.0, 0.0);
        let mut comp = [0.0; 4];
        let mut side = [0.0; 2];
        for (e, &y) in ENDS_Y_M.iter().enumerate() {
            let p = (OFFSET_M + y * cs, z0 + y * sn);
            let h = -s * p.0.abs();
            let slope = -s * p.0.signum();
            let normal = (-slope, 1.0);
            let d = normal.0 * zb.0 + normal.1 * zb.1;
            let pen = (h - p.1) / d;
            let c = pen + preload;
            comp[e] = c;
            let fe = end_force(c);
            // Along the face's normal, its component along z_body fe.
            let force = (fe * normal.0 / d, fe * normal.1 / d);
            let at = (p.0 - pen * zb.0, p.1 - pen * zb.1);
            fy += force.0;
            fz += force.1;
            m += (at.0 - g.0) * force.1 - (at.1 - g.1) * force.0;
            side[usize::from(y < 0.0)] += fe * (normal.0 * normal.0 + 1.0).sqrt() / d;
        }
        // The grips at the body origin's point on the ground.
        let grip = (f * yb.0, f * yb.1);
        fy += grip.0;
        fz += grip.1;
        m += (OFFSET_M - g.0) * grip.1 - (z0 - g.1) * grip.0;
        ([fy, fz - w_axle_n, m], comp, side)
    };
    // From the rigid body's pose: on its inner ends, rolled by atan(s / 4).
    let mut x = [-s * 0.4, -(s / 4.0).atan(), 0.0];
    for _ in 0..60 {
        let (r, _, _) = residual(x);
        let mut j = [[0.0; 3]; 3];
        for (k, h) in [1e-9, 1e-9, 1e-3].into_iter().enumerate() {
            let mut xp = x;
            xp[k] += h;
            let mut xm = x;
            xm[k] -= h;
            let (rp, _, _) = residual(xp);
            let (rm, _, _) = residual(xm);
            for i in 0..3 {
                j[i][k] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let step = solve3(j, r);
        for k in 0..3 {
            x[k] -= step[k];
        }
    }
    let (r, compression_m, side_load_n) = residual(x);
    assert!(
        r.iter().all(|v| v.abs() < 1e-6 * w_axle_n),
        "the cross-section did not converge: {r:?}"
    );
    Section {
        roll_rad: x[1],
        compression_m,
        side_load_n,
    }
}

/// Cramer's rule for a 3 x 3 system.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    core::array::from_fn(|k| {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        det(m) / d
    })
}

/// The core on the roof of slope `s` against the cross-section: the
/// lateral side and margin, the pitch margin, the roll, the loads.
fn on_a_ridge(s: f64) {
    let (v, c) = equal_tracks();
    let tv = TerrainVehicle::new(&v, &c).unwrap();
    let n0 = -2.0; // the crest, on the grid line of row 20
    let dem = dem_of(41, 41, 0.1, |_, n| -s * (n - n0).abs());
    let p = Placement {
        col: 10.0,
        row: 19.0, // 0.1 m north (left) of the crest
        yaw_rad: 0.0,
        accel_m_s2: DVec3::ZERO,
    };
    let got = place(&dem, &tv, &p, true).unwrap();
    assert_eq!(got.method, Method::Core);
    let w = v.mass_kg() * tipover::STANDARD_GRAVITY_M_S2;
    let k = tv.stiff_default_n_m().unwrap();
    assert!(k.iter().all(|&x| (x - w / 4.0 / 1e-3).abs() < 1e-9 * x));
    let want = cross_section(s, w / 2.0, k[0]);
    let roll = want.roll_rad;
    // The outermost loaded end on each side carries the tipping line.
    let outer = |side: &[usize]| {
        side.iter()
            .filter(|&&e| want.compression_m[e] > 0.0)
            .map(|&e| ENDS_Y_M[e].abs())
            .fold(0.0, f64::max)
    };
    let left = (outer(&[0, 1]) / H_CG_M).atan() + roll;
    let right = (outer(&[2, 3]) / H_CG_M).atan() - roll;
    let side = if left < right {
        tipover::support::stability::EdgeSide::Left
    } else {
        tipover::support::stability::EdgeSide::Right
    };
    assert_eq!(got.roll_side, side, "s = {s}");
    assert!(
        (got.roll_rad - roll).abs() < CROSS_SECTION_TOL_RAD,
        "s = {s}: roll {} against {roll}",
        got.roll_rad
    );
    assert!(
        (got.roll_margin_rad - left.min(right)).abs() < CROSS_SECTION_TOL_RAD,
        "s = {s}: margin {} against {}",
        got.roll_margin_rad,
        left.min(right)
    );
    assert!((got.pitch_margin_rad - (0.6f64 / H_CG_M).atan()).abs() < CROSS_SECTION_TOL_RAD);
    let loads = got.loads.unwrap().normal_n;
    for (tyre, side) in [(0, 0), (1, 1), (2, 0), (3, 1)] {
        assert!(
            (loads[tyre] - want.side_load_n[side]).abs() < SIDE_LOAD_TOL_N,
            "s = {s}: tyre {tyre} {} against {}",
            loads[tyre],
            want.side_load_n[side]
        );
    }
}

/// On a 1 % ridge a tyre's outer end is 2 mm below its inner one, about
/// the stiff default's deflection: each left tyre bears on both its ends
/// (the outer one lightly), each right one on its inner end, and the
/// weakest lateral line is the right one, through the right inner ends
/// (a rigid body would rest on the inner ends alone and tip left).
#[test]
fn on_a_gentle_ridge_the_core_gives_the_stiff_default_s_answer() {
    on_a_ridge(0.01);
}

/// On a 10 % ridge every tyre bears on its inner end alone (the outer ends
/// 15 mm up), as a rigid body would: it rolls left by about atan(s / 4)
/// and tips left about the left inner ends; the loads differ from side to
/// side by the roll's sideways weight over the grips' lever.
#[test]
fn on_a_ridge_the_core_gives_the_stiff_default_s_answer() {
    on_a_ridge(0.1);
}
