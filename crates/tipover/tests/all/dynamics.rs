//! The dynamic model's checks (MODEL section 11), each against a
//! computation written here from the physics, not from the model's code:
//! energy conservation without damping or friction, the level roll
//! vibration against the linearised two-degree-of-freedom system of
//! laterally pinned contacts (and the one-degree closed form of roll about
//! the rear-contact-to-pivot line), the slow tilt's first lift against a
//! quasi-static solution of the same law, independence from the step,
//! mirror symmetry, and a bump of zero height.

use glam::{DMat3, DQuat, DVec3};
use tipover::dynamics::{
    critical_height, fit_damped_sine, prepare, rk4_step, run, run_prepared, AxleConditions,
    CriticalRequest, DynamicModel, DynamicSpec, Environment, FrictionLaw, Level, NoObserver,
    Observer, RunOptions, Sample, ScenarioKind, ScenarioRequest, SecondBody, Side, SlopeProfile,
    State, Tangential,
};
use tipover::file::{parse_dynamics, parse_vehicle, DynamicsFile, VehicleFile};
use tipover::vehicle::Vehicle;
use tipover::STANDARD_GRAVITY_M_S2 as G;

use crate::common::workspace;

fn read(name: &str) -> (VehicleFile, DynamicsFile) {
    let path = workspace().join("vehicles").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let v = parse_vehicle(&text).unwrap();
    let d = parse_dynamics(&text, &v).unwrap();
    (v, d)
}

/// The shipped pivoting-axle tractor with its dynamic parameters.
fn pivot() -> (Vehicle, DynamicSpec) {
    let (v, d) = read("examples/conventional-pivot-dynamic.toml");
    assert!(
        d.notes.is_empty(),
        "the example gives every field: {:?}",
        d.notes
    );
    (v.vehicle, d.spec)
}

fn model(v: &Vehicle, s: &DynamicSpec) -> DynamicModel {
    DynamicModel::new(v, s).unwrap()
}

/// The issue's numbers, independently: chassis 890 kg at (688, 0, 552) /
/// 890 m, axle 60 kg, k = 50 000 N/m and c = 1500 N s/m a point, and the
/// level static loads by the lever rule, half a tyre's at each point.
#[test]
fn the_shipped_example_is_the_issues_tractor() {
    let (v, s) = pivot();
    let m = model(&v, &s);
    assert!((m.main_mass_kg() - 890.0).abs() < 1e-9);
    let c = m.main_cg_m();
    assert!((c - DVec3::new(688.0 / 890.0, 0.0, 552.0 / 890.0)).length() < 1e-12);
    assert!((s.rear_tyre.stiffness_n_m / 2.0 - 50_000.0).abs() < 1e-9);
    assert!((s.front_tyre.damping_n_s_m / 2.0 - 1500.0).abs() < 1e-9);
    let w = 950.0 * G;
    let n0 = m.preloads_n();
    for i in 0..4 {
        assert!((n0[i] - w * (0.4 / 1.2) / 4.0).abs() < 1e-9, "{n0:?}");
        assert!((n0[4 + i] - w * (0.8 / 1.2) / 4.0).abs() < 1e-9, "{n0:?}");
    }
    let pts = m.points_m();
    for (p, y) in pts
        .iter()
        .zip([0.5, 0.3, -0.5, -0.3, 0.43, 0.17, -0.43, -0.17])
    {
        assert!((p.y - y).abs() < 1e-12, "{pts:?}");
    }
}

/// A vehicle file without `[dynamics]` gets estimates, each with a note,
/// never zeros.
#[test]
fn estimates_are_stated_and_physical() {
    let (v, d) = read("examples/conventional-pivot.toml");
    assert!(d.notes.len() >= 6, "{:?}", d.notes);
    assert!(d.notes.iter().any(|n| n.contains("solid box")));
    let m = model(&v.vehicle, &d.spec);
    assert!(m.main_mass_kg() > 800.0 && m.main_mass_kg() < 950.0);
    let SecondBody::PivotAxle(a) = d.spec.second else {
        panic!("{:?}", d.spec.second)
    };
    assert!(a.mass_kg > 0.0 && a.inertia.xx_kg_m2 > 0.0);
    assert!(d.spec.main_inertia.xx_kg_m2 > 50.0 && d.spec.main_inertia.zz_kg_m2 > 100.0);
    assert!(d.spec.stop.unwrap().stiffness_n_m_rad > 1e4);
    let (v, d) = read("examples/articulated-oscillating.toml");
    let m = model(&v.vehicle, &d.spec);
    assert!(m.has_joint());
}

/// The total mechanical energy of the pivoting tractor, computed here from
/// the state: both bodies' kinetic energy, their weight's potential, and
/// the energy of the eight contact points' springs (the preload at zero
/// deflection, N0 + k d, one-sided).
fn energy_by_hand(s: &State, slope_rad: f64, spec: &DynamicSpec) -> f64 {
    let SecondBody::PivotAxle(axle) = spec.second else {
        unreachable!()
    };
    let (m, ma) = (950.0 - axle.mass_kg, axle.mass_kg);
    let c = DVec3::new(688.0, 0.0, 552.0) / 890.0;
    let p = DVec3::new(1.2, 0.0, 0.45);
    let ca = DVec3::new(1.2, 0.0, 0.3);
    let r = DMat3::from_quat(s.orientation());
    let beta = s.joint_rad();
    let rx = DMat3::from_rotation_x(beta);
    let w = s.angular_velocity_rad_s();
    let v = s.velocity_m_s();
    let x = s.cg_m();
    // The axle's centre of gravity and velocity.
    let arm = p - c + rx * (ca - p);
    let xa = x + r * arm;
    let wa = w + DVec3::X * s.joint_rate_rad_s();
    let va = v + r * (w.cross(arm) + (DVec3::X * s.joint_rate_rad_s()).cross(rx * (ca - p)));
    let ib = spec.main_inertia.matrix();
    let ia = rx * axle.inertia.matrix() * rx.transpose();
    let kinetic = 0.5 * m * v.length_squared()
        + 0.5 * w.dot(ib * w)
        + 0.5 * ma * va.length_squared()
        + 0.5 * wa.dot(ia * wa);
    let g = DVec3::new(0.0, -G * slope_rad.sin(), -G * slope_rad.cos());
    let mut potential = -m * g.dot(x) - ma * g.dot(xa);
    let w_total = 950.0 * G;
    let n_rear = w_total * (0.4 / 1.2) / 4.0;
    let n_front = w_total * (0.8 / 1.2) / 4.0;
    let k = 50_000.0;
    for (y, front) in [
        (0.5, false),
        (0.3, false),
        (-0.5, false),
        (-0.3, false),
        (0.43, true),
        (0.17, true),
        (-0.43, true),
        (-0.17, true),
    ] {
        let (at, n0) = if front {
            (p - c + rx * (DVec3::new(1.2, y, 0.0) - p), n_front)
        } else {
            (DVec3::new(0.0, y, 0.0) - c, n_rear)
        };
        let z = (x + r * at).z;
        let n = (n0 + k * (-z)).max(0.0);
        potential += n * n / (2.0 * k);
    }
    kinetic + potential
}

/// The largest drift of the energy over 2 s of free motion on a 10 degree
/// slope without damping, friction or stops, J, and the largest kinetic
/// energy, J.
fn energy_drift(dt_s: f64) -> (f64, f64) {
    let (v, mut spec) = pivot();
    spec.rear_tyre.damping_n_s_m = 0.0;
    spec.front_tyre.damping_n_s_m = 0.0;
    spec.friction = FrictionLaw {
        mu: 0.0,
        eps_m_s: 0.05,
    };
    spec.stop = None;
    let tipover::vehicle::Vehicle::Conventional(c) = v else {
        unreachable!()
    };
    let mut s = *c.spec();
    s.front_axle.pivot.as_mut().unwrap().stop_rad = None;
    let v = Vehicle::conventional(s).unwrap();
    let m = model(&v, &spec);
    let slope = 10f64.to_radians();
    let env = Environment {
        ground: Level,
        slope: SlopeProfile::Constant { slope_rad: slope },
        axles: AxleConditions {
            rear: Tangential::Braked,
            front: Tangential::Rolling,
        },
    };
    // Roll, pitch and bounce at once, small enough that every tyre stays
    // loaded (the law is smooth there, so the method keeps its order).
    let c = m.main_cg_m();
    let w = DVec3::new(0.12, 0.05, 0.045);
    let mut state = State::new(
        c,
        DQuat::IDENTITY,
        w.cross(c) + DVec3::new(0.0, 0.0, 0.03),
        w,
        0.0,
        -0.12,
    );
    let e0 = energy_by_hand(&state, slope, &spec);
    let (mut drift, mut kin) = (0.0f64, 0.0f64);
    let n = (2.0 / dt_s).round() as usize;
    for i in 0..n {
        let e = rk4_step(&m, &env, i as f64 * dt_s, &mut state, dt_s);
        assert!(e.contacts.normal_n.iter().all(|&n| n > 0.0));
        drift = drift.max((energy_by_hand(&state, slope, &spec) - e0).abs());
        let en = m.energies(&env, (i + 1) as f64 * dt_s, &state);
        kin = kin.max(en.kinetic_j);
        // The model's own account agrees with this one.
        let own = en.kinetic_j + en.potential_j;
        assert!(
            (own - energy_by_hand(&state, slope, &spec)).abs() < 1e-6,
            "{own}"
        );
    }
    (drift, kin)
}

/// With c = 0, mu = 0 and no stops the energy is conserved: its drift is
/// small and falls with the step as RK4's fourth order says (16 times for
/// half the step; 10 to 40 taken, an order of 3.3 to 5.3).
#[test]
fn energy_is_conserved_without_damping_friction_or_stops() {
    let (d1, kin) = energy_drift(1e-3);
    let (d2, _) = energy_drift(5e-4);
    assert!(kin > 1.0, "{kin}");
    let ratio = d1 / d2;
    println!("energy drift over 2 s: {d1:.3e} J at 1 ms, {d2:.3e} J at 0.5 ms (of {kin:.1} J kinetic): ratio {ratio:.1}");
    assert!(d2 / kin < 1e-6, "drift {d2} J of {kin} J over 2 s");
    assert!(
        (10.0..=40.0).contains(&ratio),
        "drift {d1} J at 1 ms, {d2} J at 0.5 ms: ratio {ratio}, RK4 gives 16"
    );
}

/// The same for the articulated tractor with its oscillating joint, by
/// the model's own energy account (its kinematics are not repeated here).
#[test]
fn energy_is_conserved_on_the_articulated_tractor() {
    let (v, d) = read("examples/articulated-oscillating.toml");
    let mut spec = d.spec;
    spec.rear_tyre.damping_n_s_m = 0.0;
    spec.front_tyre.damping_n_s_m = 0.0;
    spec.friction = FrictionLaw {
        mu: 0.0,
        eps_m_s: 0.05,
    };
    let m = model(&v.vehicle, &spec);
    let env = Environment {
        ground: Level,
        slope: SlopeProfile::Constant { slope_rad: 0.1 },
        axles: AxleConditions {
            rear: Tangential::Rolling,
            front: Tangential::Rolling,
        },
    };
    let drift = |dt: f64| {
        let c = m.main_cg_m();
        let w = DVec3::new(0.1, 0.04, 0.03);
        let mut s = State::new(c, DQuat::IDENTITY, w.cross(c), w, 0.0, -0.1);
        let e0 = m.energies(&env, 0.0, &s);
        let e0 = e0.kinetic_j + e0.potential_j;
        let mut worst = 0.0f64;
        for i in 0..(2.0 / dt) as usize {
            rk4_step(&m, &env, i as f64 * dt, &mut s, dt);
            let e = m.energies(&env, (i + 1) as f64 * dt, &s);
            worst = worst.max((e.kinetic_j + e.potential_j - e0).abs());
        }
        worst
    };
    let (d1, d2) = (drift(1e-3), drift(5e-4));
    println!("articulated energy drift over 2 s: {d1:.3e} J at 1 ms, {d2:.3e} J at 0.5 ms");
    assert!(d2 < 1e-5, "{d2} J");
    assert!((10.0..=40.0).contains(&(d1 / d2)), "{d1} {d2}");
}

/// The damped modes of M q'' + C q' + K q = 0 (2 x 2) by the roots of
/// det(l^2 M + l C + K), a quartic solved by Durand-Kerner: the pairs with
/// positive imaginary part as (damped frequency Hz, damping ratio), lowest
/// first.
fn modes_2dof(m: [[f64; 2]; 2], c: [[f64; 2]; 2], k: [[f64; 2]; 2]) -> Vec<(f64, f64)> {
    // det = (m00 l^2 + c00 l + k00)(m11 l^2 + c11 l + k11) - (m01 l^2 + c01 l + k01)^2
    let p = |i: usize, j: usize| [m[i][j], c[i][j], k[i][j]];
    let mul = |a: [f64; 3], b: [f64; 3]| {
        [
            a[0] * b[0],
            a[0] * b[1] + a[1] * b[0],
            a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
            a[1] * b[2] + a[2] * b[1],
            a[2] * b[2],
        ]
    };
    let d1 = mul(p(0, 0), p(1, 1));
    let d2 = mul(p(0, 1), p(1, 0));
    let coef: Vec<f64> = (0..5).map(|i| (d1[i] - d2[i]) / (d1[0] - d2[0])).collect();
    type C = (f64, f64);
    let cm = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let poly = |z: C| {
        let mut acc = (1.0, 0.0);
        for &cf in &coef[1..] {
            acc = cm(acc, z);
            acc.0 += cf;
        }
        acc
    };
    let mut roots: Vec<C> = (0..4)
        .map(|i| {
            let a = 0.4 + i as f64 * 1.3;
            (30.0 * a.cos(), 30.0 * a.sin())
        })
        .collect();
    for _ in 0..2000 {
        for i in 0..4 {
            let mut den = (1.0, 0.0);
            for j in 0..4 {
                if i != j {
                    den = cm(den, (roots[i].0 - roots[j].0, roots[i].1 - roots[j].1));
                }
            }
            let num = poly(roots[i]);
            let d2 = den.0 * den.0 + den.1 * den.1;
            let q = (
                (num.0 * den.0 + num.1 * den.1) / d2,
                (num.1 * den.0 - num.0 * den.1) / d2,
            );
            roots[i] = (roots[i].0 - q.0, roots[i].1 - q.1);
        }
    }
    let mut out: Vec<(f64, f64)> = roots
        .iter()
        .filter(|r| r.1 > 1e-6)
        .map(|r| {
            let wn = (r.0 * r.0 + r.1 * r.1).sqrt();
            (r.1 / (2.0 * std::f64::consts::PI), -r.0 / wn)
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// The level roll vibration of laterally pinned contacts, from the physics
/// written here: the chassis turns about axes through the rear axle centre
/// O on the ground (x by phi, z by psi: the rear contacts cannot move
/// sideways, so O does not), and the axle turns on its pivot by beta with
/// the front contacts held sideways too, which ties beta' = -(p_x / p_z)
/// psi'. The kinetic energy gives M, the potential (weight and the eight
/// springs with their preloads, by finite differences of the exact poses)
/// gives K, the dampers' dissipation gives C. Returns that system, its
/// roll mode (frequency Hz, damping ratio) and the one-degree closed
/// form's (roll about the line e from O to the pivot, the axle level, on
/// the rear springs).
fn roll_closed_forms(spec: &DynamicSpec) -> (Pinned, (f64, f64), (f64, f64)) {
    let SecondBody::PivotAxle(axle) = spec.second else {
        unreachable!()
    };
    let (mb, ma) = (950.0 - axle.mass_kg, axle.mass_kg);
    let cb = DVec3::new(688.0, 0.0, 552.0) / 890.0;
    let p = DVec3::new(1.2, 0.0, 0.45);
    let ca = DVec3::new(1.2, 0.0, 0.3);
    let ib = spec.main_inertia.matrix();
    let ia = axle.inertia.matrix();
    let (k, c) = (50_000.0, 1500.0);
    let rear_y = [0.5, 0.3, -0.5, -0.3];
    let front_y = [0.43, 0.17, -0.43, -0.17];
    let tie = -p.x / p.z;
    // Kinetic energy 1/2 q'^T M q' for q' = (phi', psi').
    let kinetic = |rate: [f64; 2]| {
        let w = DVec3::new(rate[0], 0.0, rate[1]);
        let beta_rate = tie * rate[1];
        let wa = w + DVec3::X * beta_rate;
        let vb = w.cross(cb);
        let va = w.cross(p) + wa.cross(ca - p);
        0.5 * (mb * vb.length_squared()
            + w.dot(ib * w)
            + ma * va.length_squared()
            + wa.dot(ia * wa))
    };
    let quad = |f: &dyn Fn([f64; 2]) -> f64| {
        let m00 = 2.0 * f([1.0, 0.0]);
        let m11 = 2.0 * f([0.0, 1.0]);
        let m01 = f([1.0, 1.0]) - 0.5 * (m00 + m11);
        [[m00, m01], [m01, m11]]
    };
    let mm = quad(&kinetic);
    // Potential at (phi, psi): exact rotations.
    let w_total = 950.0 * G;
    let (n_rear, n_front) = (w_total * (0.4 / 1.2) / 4.0, w_total * (0.8 / 1.2) / 4.0);
    let potential = |q: [f64; 2]| {
        let r = DMat3::from_rotation_z(q[1]) * DMat3::from_rotation_x(q[0]);
        let rx = DMat3::from_rotation_x(tie * q[1]);
        let mut v = mb * G * (r * cb).z + ma * G * (r * (p + rx * (ca - p))).z;
        let spring = |n0: f64, z: f64| (n0 - k * z).max(0.0).powi(2) / (2.0 * k);
        for y in rear_y {
            v += spring(n_rear, (r * DVec3::new(0.0, y, 0.0)).z);
        }
        for y in front_y {
            v += spring(n_front, (r * (p + rx * (DVec3::new(1.2, y, 0.0) - p))).z);
        }
        v
    };
    let h = 1e-4;
    let d2 = |a: [f64; 2], b: [f64; 2]| {
        let at = |sa: f64, sb: f64| {
            potential([sa * a[0] * h + sb * b[0] * h, sa * a[1] * h + sb * b[1] * h])
        };
        (at(1.0, 1.0) - at(1.0, -1.0) - at(-1.0, 1.0) + at(-1.0, -1.0)) / (4.0 * h * h)
    };
    let kk = [
        [d2([1.0, 0.0], [1.0, 0.0]), d2([1.0, 0.0], [0.0, 1.0])],
        [d2([0.0, 1.0], [1.0, 0.0]), d2([0.0, 1.0], [0.0, 1.0])],
    ];
    // Dissipation: the points' vertical speeds through their dampers.
    let dissipation = |rate: [f64; 2]| {
        let w = DVec3::new(rate[0], 0.0, rate[1]);
        let wa = w + DVec3::X * (tie * rate[1]);
        let mut d = 0.0;
        for y in rear_y {
            d += 0.5 * c * w.cross(DVec3::new(0.0, y, 0.0)).z.powi(2);
        }
        for y in front_y {
            let v = w.cross(p) + wa.cross(DVec3::new(1.2, y, 0.0) - p);
            d += 0.5 * c * v.z.powi(2);
        }
        d
    };
    let cc = quad(&dissipation);
    let two = modes_2dof(mm, cc, kk)[0];
    // One degree: roll about e through O, the axle level.
    let e = p.normalize();
    let ie = e.dot(ib * e) + mb * e.cross(cb).length_squared() + ia.z_axis.z * e.z * e.z;
    let sum_y2: f64 = rear_y.iter().map(|y| y * y).sum();
    let ke = e.x * e.x * k * sum_y2 - mb * G * (cb.z - cb.dot(e) * e.z);
    let ce = e.x * e.x * c * sum_y2;
    let wn = (ke / ie).sqrt();
    let zeta = ce / (2.0 * (ke * ie).sqrt());
    let one = (
        wn * (1.0 - zeta * zeta).sqrt() / (2.0 * std::f64::consts::PI),
        zeta,
    );
    (
        Pinned {
            m: mm,
            c: cc,
            k: kk,
        },
        two,
        one,
    )
}

/// The linear pinned-contact system M q'' + C q' + K q = 0, q = (phi, psi).
struct Pinned {
    m: [[f64; 2]; 2],
    c: [[f64; 2]; 2],
    k: [[f64; 2]; 2],
}

impl Pinned {
    /// Its roll phi every `every_s` for `duration_s` from rest at zero with
    /// rates `rate`, by a fine RK4 of its own.
    fn roll(&self, rate: [f64; 2], every_s: f64, duration_s: f64) -> Vec<f64> {
        let (m, c, k) = (self.m, self.c, self.k);
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let minv = [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ];
        let f = |y: [f64; 4]| {
            let rhs: [f64; 2] = core::array::from_fn(|i| {
                -(c[i][0] * y[2] + c[i][1] * y[3] + k[i][0] * y[0] + k[i][1] * y[1])
            });
            [
                y[2],
                y[3],
                minv[0][0] * rhs[0] + minv[0][1] * rhs[1],
                minv[1][0] * rhs[0] + minv[1][1] * rhs[1],
            ]
        };
        let dt = every_s / 10.0;
        let mut y = [0.0, 0.0, rate[0], rate[1]];
        let mut out = Vec::new();
        for i in 0..(duration_s / dt).round() as usize {
            if i % 10 == 0 {
                out.push(y[0]);
            }
            let k1 = f(y);
            let k2 = f(core::array::from_fn(|j| y[j] + 0.5 * dt * k1[j]));
            let k3 = f(core::array::from_fn(|j| y[j] + 0.5 * dt * k2[j]));
            let k4 = f(core::array::from_fn(|j| y[j] + dt * k3[j]));
            for j in 0..4 {
                y[j] += dt / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
            }
        }
        out
    }
}

/// The roll vibration on level ground against the pinned-contact linear
/// system written above, with eps made small (the closed forms assume
/// contacts held sideways), started as the `roll` scenario is (roll about
/// the line e from the rear axle centre to the pivot, the axle not
/// rolling) but at a third of its rate, so that no contact point comes
/// near lifting (at 0.3 rad/s the rear tyres' outer points reach their
/// springs' free length at the first swing, which linear forms leave out).
/// That start is not a mode of the pinned system: its second mode (the
/// chassis yawing as the axle rolls) rides along, so both records, the
/// model's and the linear system's from the same start, are fitted with the
/// same damped sine: frequency within 1 %, damping ratio within 3 %. The
/// roll mode's own frequency (its eigenvalue) is within 1 % too; the
/// one-degree closed form, which leaves out that yaw, within 5 %.
#[test]
fn the_roll_vibration_matches_the_pinned_contact_closed_form() {
    let (v, mut spec) = pivot();
    let (pinned, (f2, z2), (f1, z1)) = roll_closed_forms(&spec);
    spec.friction.eps_m_s = 0.002;
    let m = model(&v, &spec);
    let env = Environment {
        ground: Level,
        slope: SlopeProfile::Constant { slope_rad: 0.0 },
        axles: AxleConditions {
            rear: Tangential::Rolling,
            front: Tangential::Rolling,
        },
    };
    let c = m.main_cg_m();
    let e = DVec3::new(1.2, 0.0, 0.45).normalize();
    let rate = 0.1;
    let w = e * (rate / e.x);
    let mut s = State::new(c, DQuat::IDENTITY, w.cross(c), w, 0.0, -rate);
    let dt = 2e-5;
    let mut roll = Vec::new();
    for i in 0..150_000 {
        if i % 50 == 0 {
            let r = DMat3::from_quat(s.orientation());
            roll.push(r.y_axis.z.atan2(r.z_axis.z));
        }
        let ev = rk4_step(&m, &env, i as f64 * dt, &mut s, dt);
        assert!(ev.contacts.normal_n.iter().all(|&n| n > 0.0));
    }
    let every = 50.0 * dt;
    let fit = fit_damped_sine(&roll, every, 3).unwrap();
    let linear = fit_damped_sine(&pinned.roll([w.x, w.z], every, 3.0), every, 3).unwrap();
    println!("roll: model {:.5} Hz {:.5}, pinned linear {:.5} Hz {:.5}, its mode {f2:.5} Hz {z2:.5}, one-degree {f1:.5} Hz {z1:.5}", fit.frequency_hz, fit.damping_ratio, linear.frequency_hz, linear.damping_ratio);
    assert!(
        (fit.frequency_hz / linear.frequency_hz - 1.0).abs() < 0.01,
        "model {fit:?}, pinned linear system {linear:?}"
    );
    assert!(
        (fit.damping_ratio / linear.damping_ratio - 1.0).abs() < 0.03,
        "model {fit:?}, pinned linear system {linear:?}"
    );
    assert!(
        (fit.frequency_hz / f2 - 1.0).abs() < 0.01,
        "{fit:?}: roll mode {f2} Hz, {z2}"
    );
    assert!(
        (f1 / f2 - 1.0).abs() < 0.05 && (z1 / z2 - 1.0).abs() < 0.05,
        "{f1} {z1}"
    );
}

/// The `roll` scenario itself (0.3 rad/s, eps 0.05 m/s as shipped) gives
/// the fitted damped sine in its summary: near the linear pinned system's
/// mode, the softer lateral grip lowering the frequency and the outer
/// points' brief unloading and the friction's slip adding damping.
#[test]
fn the_roll_scenario_reports_its_frequency_and_damping() {
    let (v, spec) = pivot();
    let (_, (f2, z2), _) = roll_closed_forms(&spec);
    let m = model(&v, &spec);
    let req = ScenarioRequest {
        kind: ScenarioKind::Roll,
        slope_rad: 0.0,
        speed_m_s: 0.0,
        height_m: 0.0,
        side: Side::Left,
        duration_s: None,
        dt_s: 5e-4,
    };
    let s = run(&m, &req, &RunOptions::default(), &mut NoObserver).unwrap();
    let fit = s.roll_fit.unwrap();
    assert!((fit.frequency_hz / f2 - 1.0).abs() < 0.05, "{fit:?} {f2}");
    assert!(
        fit.damping_ratio > z2 && fit.damping_ratio < 1.5 * z2,
        "{fit:?} {z2}"
    );
    assert_eq!(fit.periods, 3);
    assert!(!s.overturn && s.t_first_unload_s.is_none());
}

/// The first lift on a slow tilt against a quasi-static solution of the
/// same law written here: the bodies at rest on the slope, every point's
/// normal force N = max(0, N0 + k d) along Z and its lateral force the
/// uniform-creep limit tan(a) N up the slope, the stop's spring beyond 10
/// degrees. Unknowns: the rear axle centre's height, roll, pitch and the
/// axle's angle; equations: the forces along Z, the moments about X and Y
/// of the whole, and the axle's moment about its pivot.
#[test]
fn the_slow_tilts_first_lift_matches_the_quasi_static_solution() {
    let (v, spec) = pivot();
    let m = model(&v, &spec);
    let req = ScenarioRequest {
        kind: ScenarioKind::TiltRamp,
        slope_rad: 30f64.to_radians(),
        speed_m_s: 0.0,
        height_m: 0.0,
        side: Side::Left,
        duration_s: Some(60.0),
        dt_s: 5e-4,
    };
    let s = run(&m, &req, &RunOptions::default(), &mut NoObserver).unwrap();
    let dynamic = s.first_unload_slope_rad.unwrap().to_degrees();
    let wheel = s.first_unload_wheel.unwrap();
    let (quasi, qwheel) = quasi_static_first_lift(&spec);
    println!("first lift: dynamic {dynamic:.3} deg (wheel {wheel}), quasi-static {quasi:.3} deg (wheel {qwheel})");
    assert_eq!(wheel, qwheel);
    assert!(
        (dynamic - quasi).abs() < 0.25,
        "first lift {dynamic} deg (wheel {wheel}), quasi-static {quasi} deg"
    );
}

/// The quasi-static first lift of the pivoting tractor: (slope deg, wheel).
fn quasi_static_first_lift(spec: &DynamicSpec) -> (f64, usize) {
    let SecondBody::PivotAxle(axle) = spec.second else {
        unreachable!()
    };
    let (mb, ma) = (950.0 - axle.mass_kg, axle.mass_kg);
    let cb = DVec3::new(688.0, 0.0, 552.0) / 890.0;
    let p = DVec3::new(1.2, 0.0, 0.45);
    let ca = DVec3::new(1.2, 0.0, 0.3);
    let k = 50_000.0;
    let stop = 10f64.to_radians();
    let kstop = spec.stop.unwrap().stiffness_n_m_rad;
    let w_total = 950.0 * G;
    let (n_rear, n_front) = (w_total * (0.4 / 1.2) / 4.0, w_total * (0.8 / 1.2) / 4.0);
    let points: Vec<(DVec3, f64, bool, usize)> = [0.5, 0.3, -0.5, -0.3]
        .iter()
        .enumerate()
        .map(|(i, &y)| (DVec3::new(0.0, y, 0.0), n_rear, false, i / 2))
        .chain(
            [0.43, 0.17, -0.43, -0.17]
                .iter()
                .enumerate()
                .map(|(i, &y)| (DVec3::new(1.2, y, 0.0), n_front, true, 2 + i / 2)),
        )
        .collect();
    // Residuals of (z, roll, pitch, beta) at slope a; also the tyre loads.
    let solve_at = |a: f64, q0: [f64; 4]| -> ([f64; 4], [f64; 4], bool) {
        let residual = |q: [f64; 4]| -> ([f64; 4], [f64; 4]) {
            let r = DMat3::from_rotation_x(q[1]) * DMat3::from_rotation_y(q[2]);
            let rx = DMat3::from_rotation_x(q[3]);
            let o = DVec3::new(0.0, 0.0, q[0]);
            let g = DVec3::new(0.0, -G * a.sin(), -G * a.cos());
            let xb = o + r * cb;
            let xa = o + r * (p + rx * (ca - p));
            let xp = o + r * p;
            let mut f = g * (mb + ma);
            let mut mo = xb.cross(g * mb) + xa.cross(g * ma);
            let mut m_axle = (xa - xp).cross(g * ma);
            let mut loads = [0.0; 4];
            for (at, n0, front, wheel) in &points {
                let x = if *front {
                    o + r * (p + rx * (*at - p))
                } else {
                    o + r * *at
                };
                let n = (n0 + k * (-x.z)).max(0.0);
                loads[*wheel] += n;
                let force = DVec3::new(0.0, a.tan() * n, n);
                f += force;
                mo += x.cross(force);
                if *front {
                    m_axle += (x - xp).cross(force);
                }
            }
            let stop_torque = if q[3] > stop {
                -kstop * (q[3] - stop)
            } else if q[3] < -stop {
                -kstop * (q[3] + stop)
            } else {
                0.0
            };
            let axis = r * DVec3::X;
            ([f.z, mo.x, mo.y, m_axle.dot(axis) + stop_torque], loads)
        };
        let mut q = q0;
        for _ in 0..60 {
            let (r0, _) = residual(q);
            let mut jac = [[0.0; 4]; 4];
            for j in 0..4 {
                let mut qh = q;
                qh[j] += 1e-7;
                let (rh, _) = residual(qh);
                for i in 0..4 {
                    jac[i][j] = (rh[i] - r0[i]) / 1e-7;
                }
            }
            let dq = solve4(jac, r0);
            for j in 0..4 {
                q[j] -= dq[j];
            }
            if dq.iter().map(|d| d.abs()).sum::<f64>() < 1e-13 {
                break;
            }
        }
        let (r, loads) = residual(q);
        let converged = r.iter().all(|v| v.abs() < 1e-6 * w_total);
        (q, loads, converged)
    };
    // March up the slope while the equilibrium stands on four tyres, then
    // bisect: beyond the first lift there is no equilibrium near (the
    // chassis swings about the line from the other rear tyre to the pivot).
    let stands = |a: f64, q: [f64; 4]| {
        let (qn, loads, ok) = solve_at(a, q);
        (ok && loads.iter().all(|&l| l > 0.0), qn, loads)
    };
    let (mut q, mut lo, mut hi) = ([0.0; 4], 0.0, 0.0);
    let mut last = [0.0; 4];
    for step in 1..400 {
        let a = f64::from(step) * 0.25f64.to_radians();
        let (ok, qn, loads) = stands(a, q);
        if !ok {
            hi = a;
            break;
        }
        (q, lo, last) = (qn, a, loads);
    }
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        let (ok, qn, loads) = stands(mid, q);
        if ok {
            (q, lo, last) = (qn, mid, loads);
        } else {
            hi = mid;
        }
    }
    let wheel = (0..4).min_by(|&i, &j| last[i].total_cmp(&last[j])).unwrap();
    ((0.5 * (lo + hi)).to_degrees(), wheel)
}

fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> [f64; 4] {
    for c in 0..4 {
        let piv = (c..4)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..4 {
            let f = a[r][c] / a[c][c];
            let pivot_row = a[c];
            for (x, p) in a[r][c..].iter_mut().zip(&pivot_row[c..]) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 4];
    for r in (0..4).rev() {
        let s: f64 = (r + 1..4).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

fn critical(
    m: &DynamicModel,
    kind: ScenarioKind,
    slope_deg: f64,
    side: Side,
    speed: f64,
    dt: f64,
) -> f64 {
    critical_height(
        m,
        &CriticalRequest {
            kind,
            slope_rad: slope_deg.to_radians(),
            speed_m_s: speed,
            side,
            dt_s: dt,
        },
    )
    .unwrap()
    .critical_m
    .unwrap()
}

/// Halving the step changes critical heights by less than 0.5 % and the
/// extreme roll at half the critical height by less than 0.05 degrees.
#[test]
fn halving_the_step_changes_little() {
    let (v, spec) = pivot();
    let m = model(&v, &spec);
    for (kind, slope, side, speed) in [
        (ScenarioKind::Drop, 15.0, Side::Left, 0.0),
        (ScenarioKind::Bump, 15.0, Side::Left, 4.0),
    ] {
        let h1 = critical(&m, kind, slope, side, speed, 5e-4);
        let h2 = critical(&m, kind, slope, side, speed, 2.5e-4);
        println!("{kind:?}: critical {h1:.5} m at 0.5 ms, {h2:.5} m at 0.25 ms");
        // The bracket is 2 mm: compare the search's outcomes within it.
        assert!(
            (h1 - h2).abs() <= (0.005 * h1).max(0.002),
            "{kind:?}: {h1} m at 0.5 ms, {h2} m at 0.25 ms"
        );
        let extreme = |dt: f64| {
            let req = ScenarioRequest {
                kind,
                slope_rad: f64::to_radians(slope),
                speed_m_s: speed,
                height_m: 0.5 * h1,
                side,
                duration_s: None,
                dt_s: dt,
            };
            let s = run(&m, &req, &RunOptions::default(), &mut NoObserver).unwrap();
            (s.max_roll_rad.to_degrees(), s.min_roll_rad.to_degrees())
        };
        let (a, b) = (extreme(5e-4), extreme(2.5e-4));
        println!("{kind:?}: extreme roll at half the critical height {a:?} deg at 0.5 ms, {b:?} at 0.25 ms");
        assert!(
            (a.0 - b.0).abs() < 0.05 && (a.1 - b.1).abs() < 0.05,
            "{kind:?}: extreme roll {a:?} at 0.5 ms, {b:?} at 0.25 ms"
        );
    }
}

/// A tractor symmetric about its centre line: a left drop on a slope,
/// mirrored, is a right drop on the mirrored slope.
#[test]
fn mirror_symmetry() {
    let (v, spec) = pivot();
    let m = model(&v, &spec);
    let trace = |side: Side, slope_deg: f64| {
        let req = ScenarioRequest {
            kind: ScenarioKind::Drop,
            slope_rad: f64::to_radians(slope_deg),
            speed_m_s: 0.0,
            height_m: 0.15,
            side,
            duration_s: None,
            dt_s: 5e-4,
        };
        let mut obs = Loads::default();
        let s = run(&m, &req, &RunOptions::default(), &mut obs).unwrap();
        (s, obs.0)
    };
    let (l, lt) = trace(Side::Left, 12.0);
    let (r, rt) = trace(Side::Right, -12.0);
    assert!((l.max_roll_rad + r.min_roll_rad).abs() < 1e-9);
    assert!((l.min_roll_rad + r.max_roll_rad).abs() < 1e-9);
    assert_eq!(l.overturn, r.overturn);
    assert_eq!(l.t_first_unload_s, r.t_first_unload_s);
    assert!((l.lift_left.max_clearance_m - r.lift_right.max_clearance_m).abs() < 1e-9);
    assert_eq!(lt.len(), rt.len());
    for (a, b) in lt.iter().zip(&rt) {
        assert!((a.0 + b.0).abs() < 1e-9, "roll {} {}", a.0, b.0);
        for (x, y) in [(0, 1), (1, 0), (2, 3), (3, 2)] {
            assert!((a.1[x] - b.1[y]).abs() < 1e-6 * 950.0 * G, "{a:?} {b:?}");
        }
    }
}

#[derive(Default)]
struct Loads(Vec<(f64, [f64; 4])>);

impl Observer for Loads {
    fn sample(&mut self, s: &Sample) {
        self.0.push((s.attitude.roll_rad, s.wheel_normal_n));
    }
}

/// A bump of zero height changes nothing: the run is the one on the plain
/// slope, integrated here from the same start with the ground's bump left
/// out, sample for sample.
#[test]
fn a_bump_of_zero_height_changes_nothing() {
    let (v, spec) = pivot();
    let m = model(&v, &spec);
    let req = ScenarioRequest {
        kind: ScenarioKind::Bump,
        slope_rad: 10f64.to_radians(),
        speed_m_s: 3.0,
        height_m: 0.0,
        side: Side::Left,
        duration_s: None,
        dt_s: 5e-4,
    };
    let options = RunOptions::default();
    let start = prepare(&m, &req, &options, &mut NoObserver).unwrap();
    let mut obs = Loads::default();
    let s = run_prepared(&m, &start, 0.0, &options, &mut obs).unwrap();
    let env = Environment {
        ground: Level,
        slope: req.slope_profile(),
        axles: ScenarioKind::Bump.axles(),
    };
    let mut state = start.state;
    let every = (options.sample_interval_s / req.dt_s).round() as usize;
    for (i, (roll, loads)) in obs.0.iter().enumerate() {
        for k in 0..every {
            let t = start.t0_s + (i * every + k) as f64 * req.dt_s;
            let r = DMat3::from_quat(state.orientation());
            let e = rk4_step(&m, &env, t, &mut state, req.dt_s);
            if k == 0 {
                assert!((r.y_axis.z.atan2(r.z_axis.z) - roll).abs() <= 1e-15);
                let wheels: [f64; 4] = core::array::from_fn(|w| {
                    e.contacts.normal_n[2 * w] + e.contacts.normal_n[2 * w + 1]
                });
                // Bit for bit: the same operations on the same numbers.
                assert!(wheels
                    .iter()
                    .zip(loads)
                    .all(|(a, b)| a.to_bits() == b.to_bits()));
            }
        }
    }
    assert_eq!(s.t_first_unload_s, None);
    assert!(!s.overturn);
    // And a bump does change it.
    let bumped = run_prepared(&m, &start, 0.05, &options, &mut NoObserver).unwrap();
    assert!(bumped.max_roll_rad - s.max_roll_rad > 1f64.to_radians());
}

/// The overturn criterion and the critical height's bracket.
#[test]
fn critical_heights_bracket_the_overturn() {
    let (v, spec) = pivot();
    let m = model(&v, &spec);
    let c = critical_height(
        &m,
        &CriticalRequest {
            kind: ScenarioKind::Drop,
            slope_rad: 15f64.to_radians(),
            speed_m_s: 0.0,
            side: Side::Left,
            dt_s: 5e-4,
        },
    )
    .unwrap();
    let (lo, hi) = (c.lo_m, c.hi_m.unwrap());
    assert!(hi - lo <= 0.002 + 1e-12 && lo < hi);
    assert!((c.critical_m.unwrap() - 0.5 * (lo + hi)).abs() < 1e-12);
    let at = |h: f64| {
        run(
            &m,
            &ScenarioRequest {
                kind: ScenarioKind::Drop,
                slope_rad: 15f64.to_radians(),
                speed_m_s: 0.0,
                height_m: h,
                side: Side::Left,
                duration_s: None,
                dt_s: 5e-4,
            },
            &RunOptions::default(),
            &mut NoObserver,
        )
        .unwrap()
    };
    let (below, above) = (at(lo), at(hi));
    assert!(!below.overturn && above.overturn);
    assert!(above.max_world_roll_rad > 75f64.to_radians());
    assert!(above.t_overturn_s.unwrap() > 0.5);
    // The downhill drop is the dangerous one.
    let down = critical(&m, ScenarioKind::Drop, 15.0, Side::Right, 0.0, 5e-4);
    assert!(down < lo, "{down} {lo}");
}

/// A step too long for the stiffest rate is refused with the figure.
#[test]
fn a_step_beyond_stability_is_refused() {
    let (v, spec) = pivot();
    let m = model(&v, &spec);
    let req = ScenarioRequest {
        kind: ScenarioKind::Drop,
        slope_rad: 0.0,
        speed_m_s: 0.0,
        height_m: 0.1,
        side: Side::Left,
        duration_s: None,
        dt_s: 2e-3,
    };
    let e = run(&m, &req, &RunOptions::default(), &mut NoObserver).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("1/s") && text.contains("take at most"),
        "{text}"
    );
}

/// A wrong `[dynamics]` field is an error naming the field and its line.
#[test]
fn bad_dynamics_fields_are_named_with_their_line() {
    let base = std::fs::read_to_string(
        workspace().join("vehicles/examples/conventional-pivot-dynamic.toml"),
    )
    .unwrap();
    let err = |text: &str| {
        let v = parse_vehicle(text).unwrap();
        parse_dynamics(text, &v).unwrap_err()
    };
    let e = err(&base.replace("friction = 0.9", "frictoin = 0.9"));
    assert!(e.message.contains("frictoin") && e.line.is_some(), "{e}");
    let e = err(&base.replace("mass_kg = 60", "mass_kg = -60"));
    assert_eq!(
        e.field.as_deref(),
        Some("dynamics.front_axle.mass_kg"),
        "{e}"
    );
    assert!(e.line.is_some() && e.to_string().contains("-60"), "{e}");
    let e = err(&base.replace(
        "xx = 160, yy = 380, zz = 420",
        "xx = 160, yy = 380, zz = 900",
    ));
    assert_eq!(
        e.field.as_deref(),
        Some("dynamics.chassis.inertia_kg_m2"),
        "{e}"
    );
    assert!(e.to_string().contains("sum of the other two"), "{e}");
    let e = err(&base.replace("friction_eps_m_s = 0.05", "friction_eps_m_s = 0"));
    assert_eq!(e.field.as_deref(), Some("dynamics.friction_eps_m_s"), "{e}");
    let e = err(&base.replace("stop_deg = 10\n", ""));
    assert!(e.to_string().contains("no stops"), "{e}");
    let e = err(&base
        .replace("[front_axle.pivot]\nheight_m = 0.45\nstop_deg = 10\n", "")
        .replace(
            "[dynamics.stops]\nstiffness_n_m_rad = 2e5\ndamping_n_m_s_rad = 2e3\n",
            "",
        ));
    assert!(e.to_string().contains("no pivot"), "{e}");
}

/// IMU samples of a run at 100 Hz, as the monitor takes them.
#[derive(Default)]
struct Imu(Vec<tipover::monitor::Sample>);

impl Observer for Imu {
    fn sample(&mut self, s: &Sample) {
        self.0.push(tipover::monitor::Sample {
            t_s: s.t_s,
            accel_m_s2: s.imu.specific_force_m_s2,
            gyro_rad_s: s.imu.rate_rad_s,
            speed_m_s: Some(s.speed_m_s),
            articulation_rad: None,
            steer_rad: None,
        });
    }
}

/// The monitor on the dynamic model's IMU (at the chassis's centre of
/// gravity): for the bump (4 m/s, uphill wheels) and the downhill drop on
/// 15 degrees at 1.2 and 1.5 times their critical heights, Danger comes at
/// least 1 s before the overturn (|roll + slope| > 75 degrees), the
/// anchor's lead (a predictive load-transfer indicator in a multibody
/// simulation warned about 1 s ahead). Printed with `--nocapture`.
#[test]
fn the_monitor_warns_a_second_before_the_overturn() {
    use tipover::monitor::{Level, Monitor, MonitorConfig, SensorMounting, SensorRange};
    let (v, spec) = pivot();
    let m = model(&v, &spec);
    let range = SensorRange {
        accel_full_scale_m_s2: 16.0 * G,
        gyro_full_scale_rad_s: 35.0,
    };
    for (kind, side, speed) in [
        (ScenarioKind::Bump, Side::Left, 4.0),
        (ScenarioKind::Drop, Side::Right, 0.0),
    ] {
        let c = critical(&m, kind, 15.0, side, speed, 5e-4);
        for factor in [1.2, 1.5] {
            let req = ScenarioRequest {
                kind,
                slope_rad: 15f64.to_radians(),
                speed_m_s: speed,
                height_m: factor * c,
                side,
                duration_s: None,
                dt_s: 5e-4,
            };
            let options = RunOptions {
                sample_interval_s: 0.01,
                imu_at_m: m.main_cg_m(),
            };
            let mut imu = Imu::default();
            let s = run(&m, &req, &options, &mut imu).unwrap();
            let t_over = s
                .t_overturn_s
                .expect("it overturns above its critical height");
            let mut monitor = Monitor::new(
                &v,
                MonitorConfig::new(SensorMounting::ALIGNED, 100.0, range),
            )
            .unwrap();
            let mut danger = None;
            let mut caution = None;
            for sample in &imu.0 {
                let out = monitor.update(sample);
                if sample.t_s >= 0.0 {
                    if caution.is_none() && out.level >= Level::Caution {
                        caution = Some(sample.t_s);
                    }
                    if danger.is_none() && out.level == Level::Danger {
                        danger = Some(sample.t_s);
                    }
                }
            }
            let danger = danger.expect("Danger before the overturn");
            println!(
                "{} {} x{factor}: height {:.4} m, overturn {t_over:.3} s, first Caution {:?} s (lead {:.3} s), first Danger {danger:.3} s (lead {:.3} s)",
                kind.name(),
                side.name(),
                factor * c,
                caution,
                t_over - caution.unwrap_or(f64::NAN),
                t_over - danger
            );
            assert!(
                t_over - danger >= 1.0,
                "{kind:?} x{factor}: Danger {danger} s, overturn {t_over} s"
            );
        }
    }
}
