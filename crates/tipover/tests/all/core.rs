//! The statics core against closed forms and computations written here,
//! apart from the library: rigid bodies against the support polygon's
//! closed form, the free pivot against its tipping line, tyre springs
//! against the lever rule and against the rigid limit, the equilibrium
//! against its own energy, symmetry, a plane given as a height field, the
//! sliding of a tractor braked on its rear axle only, and the cases with no
//! friction-free answer.

use std::f64::consts::FRAC_PI_2;

use glam::{DVec2, DVec3};
use tipover::ground::{Flat, HeightField};
use tipover::mechanics::continuation::overturn;
use tipover::mechanics::placement::settle;
use tipover::mechanics::LATERAL_GIVE;
use tipover::mechanics::{
    ContactSpec, EventKind, Model, OverturnError, Solver, TyreContact, Wheels,
};
use tipover::scenarios::tilt::{tilt, tilted_gravity, TiltError};
use tipover::support::overturn::static_overturn;
use tipover::vehicle::{ConventionalSpec, PivotSpec, Vehicle};
use tipover::STANDARD_GRAVITY_M_S2 as G;

use crate::common::{core_tip_rad, shipped};
use crate::reference::{plane_loads, Section, Spread};

/// The continuation's tip against a closed form, rad: its bracket is 1e-5
/// degree; rigid contacts are penalty springs that deflect a millionth of
/// the vehicle's size under its weight, which moves angles by about 1e-3
/// degree.
const ANGLE_TOL: f64 = 5e-5;

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// The continuation alone (without the closed form the tilt scenario puts
/// in its place for a rigid body): the tip or roll-away angle.
fn continuation_tip(v: &Vehicle, contacts: &ContactSpec, heading_rad: f64) -> f64 {
    let m = Model::new(v, v.straight(), contacts).unwrap();
    let path = tilted_gravity(DVec2::X, heading_rad);
    let o = overturn(&m, &Flat, &path, None, |_, _| {}).unwrap();
    o.loss().expect("it goes over").angle_rad
}

/// A rigid body on rigid contacts, braked so that it cannot roll away,
/// tips where the closed form of the support polygon says, at every
/// heading: two independent computations of the same physics.
///
/// Known deviation: within a few degrees of heading of a polygon corner
/// (where the tipping edge changes) the continuation holds on a little past
/// the edge, up to 0.06 degree: the corner tyre's grip, at its centre of
/// pressure, resists the first turn about the corner until that centre
/// reaches the tyre's edge. Those headings are held to [`CORNER_TOL`] and
/// listed; the tilt scenario reports the closed form for a rigid body.
#[test]
fn a_rigid_tractor_tips_at_the_closed_form_at_every_heading() {
    let mut corners = Vec::new();
    for name in [
        "mazzetto2013-conventional.toml",
        "mazzetto2013-articulated.toml",
    ] {
        let v = shipped(name);
        let st = v.stance_straight();
        for i in 0..24 {
            let h = (i as f64 * 15.0 + 1.0).to_radians();
            let got = continuation_tip(&v, &ContactSpec::braked(), h);
            let want = static_overturn(&st, h).unwrap();
            let edge_at = |d: f64| static_overturn(&st, h + d.to_radians()).unwrap().edge;
            let corner = edge_at(-8.0) != want.edge || edge_at(8.0) != want.edge;
            let tol = if corner {
                CORNER_TOL
            } else {
                ANGLE_TOL + GIVE_YAW
            };
            if corner {
                corners.push((deg(h), deg(got - want.angle_rad)));
            }
            assert!(
                (got - want.angle_rad).abs() < tol,
                "{name} heading {}: continuation {} closed form {}",
                deg(h),
                deg(got),
                deg(want.angle_rad)
            );
        }
    }
    eprintln!("near a corner (heading, deviation deg): {corners:?}");
}

/// The tyres' sideways give turns a vehicle on an oblique slope by up to
/// about the give (1e-4 rad, as the grips at either axle stretch by
/// different amounts), which turns the heading the slope is tilted at by
/// as much: the tip moves by its slope in the heading, below one (measured
/// 0.0035 degree on the articulated tractor at 46 degrees).
const GIVE_YAW: f64 = tipover::mechanics::LATERAL_GIVE;

/// See [`a_rigid_tractor_tips_at_the_closed_form_at_every_heading`], rad.
const CORNER_TOL: f64 = 0.07 * std::f64::consts::PI / 180.0;

fn with_pivot(height_m: f64, stop_deg: Option<f64>) -> (Vehicle, ConventionalSpec) {
    let Vehicle::Conventional(c) = shipped("mazzetto2013-conventional.toml") else {
        unreachable!()
    };
    let mut s = *c.spec();
    s.front_axle.pivot = Some(PivotSpec {
        height_m,
        stop_rad: stop_deg.map(f64::to_radians),
    });
    (Vehicle::conventional(s).unwrap(), s)
}

/// The onset of a fall about a tyre's edge, rad: the tyre grips at its
/// centre of pressure, moved to the loaded edge once the other end holds
/// less than 1% of the load (equilibrium.rs), about 1e-4 rad of tilt.
const FALL_ONSET_TOL: f64 = 1e-4;

/// A free axle on a pure side slope: the body tips about the line from the
/// downhill rear tyre's outer edge (a_r to the side, on the ground) to the
/// pivot (at the front axle, z_p high); in the section through the centre
/// of gravity (x_g forward, h high) that line is a_r (1 - x_g / l) to the
/// side and z_p x_g / l high: tan(alpha) = a_r (l - x_g) / (l h - z_p x_g).
#[test]
fn a_free_axle_tips_about_the_line_to_the_pivot() {
    for z_p in [0.3, 0.45, 0.55] {
        let (v, s) = with_pivot(z_p, None);
        let a_r = s.rear_axle.track_m / 2.0 + s.rear_axle.tyre_width_m / 2.0;
        let (l, x, h) = (s.wheelbase_m, s.cg.forward_m, s.cg.height_m);
        let want = (a_r * (l - x) / (l * h - z_p * x)).atan();
        for heading in [FRAC_PI_2, 3.0 * FRAC_PI_2] {
            let got = core_tip_rad(&v, &ContactSpec::defaults(&v), heading);
            assert!(
                (got - want).abs() < FALL_ONSET_TOL,
                "pivot {z_p} m heading {}: {} vs closed form {}",
                deg(heading),
                deg(got),
                deg(want)
            );
        }
    }
}

/// Locking adds constraints: a free axle is never more stable than a
/// stopped one, nor a stopped one than the locked (rigid) tractor.
#[test]
fn free_then_stopped_then_locked() {
    let locked = shipped("mazzetto2013-conventional.toml");
    let (free, _) = with_pivot(0.45, None);
    let (stopped, _) = with_pivot(0.45, Some(10.0));
    for heading_deg in [60.0, 90.0, 120.0, 240.0, 270.0, 300.0] {
        let h = f64::to_radians(heading_deg);
        let c = ContactSpec::defaults(&locked);
        let (a, b, r) = (
            core_tip_rad(&free, &c, h),
            core_tip_rad(&stopped, &c, h),
            core_tip_rad(&locked, &c, h),
        );
        assert!(
            a <= b + ANGLE_TOL && b <= r + ANGLE_TOL,
            "heading {heading_deg}: free {} stopped {} locked {}",
            deg(a),
            deg(b),
            deg(r)
        );
    }
}

/// With tyre springs the reference geometry is the loaded one: on level
/// ground each tyre is compressed by its load over its stiffness, and the
/// loads are the lever rule's (a symmetric tractor: each rear tyre carries
/// half of m g (l - x) / l).
#[test]
fn level_ground_deflection_is_load_over_stiffness() {
    let v = shipped("mazzetto2013-conventional.toml");
    let k = [2e5, 2e5, 4e5, 4e5];
    let contacts = ContactSpec {
        stiffness_n_m: k.map(Some),
        ..ContactSpec::braked()
    };
    let m = Model::new(&v, v.straight(), &contacts).unwrap();
    let eq = settle(&m, &Flat, DVec2::X, DVec3::new(0.0, 0.0, -G))
        .unwrap()
        .0;
    let w = 950.0 * G;
    let rear = w * (1.2 - 0.8) / 1.2 / 2.0;
    let front = w * 0.8 / 1.2 / 2.0;
    for (i, want) in [rear, rear, front, front].into_iter().enumerate() {
        assert!(
            (eq.loads_n[i] - want).abs() < 1e-6 * w,
            "tyre {i}: {} vs {want}",
            eq.loads_n[i]
        );
        // The spring takes hold smoothly over its first micron or so
        // (equilibrium.rs), which leaves half that as an offset: 1e-4 of
        // these deflections.
        let deflection = 0.5 * (eq.compression_m[i][0] + eq.compression_m[i][1]);
        assert!(
            (deflection - want / k[i]).abs() < 2e-4 * want / k[i],
            "tyre {i}: deflection {deflection} vs {}",
            want / k[i]
        );
    }
    // And the vehicle stands where its dimensions say.
    assert!(eq.state.config.position_m.length() < 1e-6);
}

/// As the tyres stiffen the overturn angle tends to the rigid one, and
/// softer tyres tip earlier. Each law has its own rate, from its physics:
///
/// - `ends`, two point springs at a tyre's edges: the vehicle tips when
///   the centre of gravity passes over the loaded edge, which the springs'
///   deflection (N / k) lowers: the gap falls as 1 / k.
/// - `bed`, the stiffness spread across the tread: the vehicle rolls onto
///   a triangle of contact whose length L = sqrt(2 N w / (k theta)) at a
///   roll theta relative to the ground, with its centre of pressure L / 3
///   in from the edge. The tilt holding the roll, alpha_rigid - theta -
///   c / sqrt(theta), peaks (a fold) at theta ~ c^(2/3): the gap falls as
///   k^(-1/3), a decade of stiffness taking it down by 10^(-1/3) = 0.46.
#[test]
fn springs_tend_to_the_rigid_answer() {
    let v = shipped("mazzetto2013-conventional.toml");
    // The closed form, not the core's rigid contacts: those are springs
    // too, a million times stiffer than the vehicle's size.
    let rigid = static_overturn(&v.stance_straight(), FRAC_PI_2)
        .unwrap()
        .angle_rad;
    for (law, rate) in [(TyreContact::Ends, 0.1), (TyreContact::Bed, 0.464)] {
        let mut gaps = Vec::new();
        for k in [1e5, 1e6, 1e7, 1e8, 1e9] {
            let c = ContactSpec {
                stiffness_n_m: [Some(k); 4],
                tyre_contact: [law; 2],
                ..ContactSpec::braked()
            };
            let gap = rigid - continuation_tip(&v, &c, FRAC_PI_2);
            assert!(gap > -ANGLE_TOL, "{law:?} k {k}: {} above rigid", deg(-gap));
            gaps.push(gap);
        }
        // The last two decades, where the asymptotic rate holds.
        for w in gaps[2..].windows(2) {
            let ratio = w[1] / w[0];
            assert!(
                (ratio - rate).abs() < 0.1 * rate,
                "{law:?}: gaps {:?} deg, ratio {ratio} against {rate}",
                gaps.iter().map(|g| deg(*g)).collect::<Vec<_>>()
            );
        }
    }
}

/// The equilibrium is a minimum of the potential energy with the tyres'
/// lateral grips (stiff springs): any small displacement the braked wheels
/// allow raises it. Sinking, rolling about the rear axle's centre line and
/// the joint move no contact forward; a pitch would (the braked rear wheels'
/// reaction does work on it), so it is not among them.
#[test]
fn the_equilibrium_is_an_energy_minimum() {
    let (v, _) = with_pivot(0.45, Some(10.0));
    let contacts = ContactSpec {
        stiffness_n_m: [Some(3e5); 4],
        ..ContactSpec::defaults(&v)
    };
    let m = Model::new(&v, v.straight(), &contacts).unwrap();
    let solver = Solver::new(&m, &Flat);
    let g = tilted_gravity(DVec2::X, 1.2)(20f64.to_radians());
    let (eq, state) = settle(&m, &Flat, DVec2::X, g).unwrap();
    let e0 = solver.merit_j(&state, [0.0; 7], g).unwrap();
    assert_eq!(state.config, eq.state.config);
    for i in [2, 3, 6] {
        for sign in [1.0, -1.0] {
            let mut d = [0.0; 7];
            d[i] = sign * 1e-4;
            let e = solver.merit_j(&state, d, g).unwrap();
            assert!(e > e0, "coordinate {i} by {}: {e} <= {e0}", d[i]);
        }
    }
}

/// A symmetric vehicle tips alike at mirrored headings, with joints too.
#[test]
fn mirrored_headings_give_the_same_overturn() {
    let (pivot, _) = with_pivot(0.45, Some(10.0));
    let osc = shipped("examples/articulated-oscillating.toml");
    for v in [pivot, osc] {
        let c = ContactSpec::defaults(&v);
        for heading_deg in [60.0f64, 90.0, 135.0] {
            let a = core_tip_rad(&v, &c, heading_deg.to_radians());
            let b = core_tip_rad(&v, &c, (360.0 - heading_deg).to_radians());
            assert!(
                (a - b).abs() < ANGLE_TOL,
                "heading {heading_deg}: {} vs {}",
                deg(a),
                deg(b)
            );
        }
    }
}

/// Turning the ground and the gravity together changes nothing: the
/// vehicle on a sloped plane given as a height field under vertical
/// gravity carries the same loads as on the flat ground under the tilted
/// gravity.
#[test]
fn a_sloped_height_field_is_the_tilted_gravity() {
    let v = shipped("mazzetto2013-conventional.toml");
    let m = Model::new(&v, v.straight(), &ContactSpec::braked()).unwrap();
    let slope = 15f64.to_radians();
    // Falling toward -y (the vehicle's right side downhill): z = y tan(slope).
    let (nx, ny) = (9, 9);
    let heights: Vec<f64> = (0..nx * ny)
        .map(|k| {
            let j = k / nx;
            let y = -2.0 + j as f64 * 0.5;
            y * slope.tan()
        })
        .collect();
    let field =
        HeightField::new(DVec2::new(-2.0, -2.0), DVec2::splat(0.5), nx, ny, &heights).unwrap();
    // Start the vehicle on the slope: the reference configuration turned
    // into the plane is reached by the solver from level contact.
    let solver = Solver::new(&m, &field);
    let mut s = tipover::mechanics::State::REFERENCE;
    s.config.rotation = glam::DMat3::from_rotation_x(slope);
    let on_field = solver.solve(&mut s, DVec3::new(0.0, 0.0, -G)).unwrap();
    let flat = settle(
        &m,
        &Flat,
        DVec2::X,
        DVec3::new(0.0, -G * slope.sin(), -G * slope.cos()),
    )
    .unwrap()
    .0;
    for i in 0..4 {
        assert!(
            (on_field.loads_n[i] - flat.loads_n[i]).abs() < 1e-3 * 950.0 * G,
            "tyre {i}: {} vs {}",
            on_field.loads_n[i],
            flat.loads_n[i]
        );
    }
}

/// Braked on the rear axle only (rolling front wheels), with friction 0.6,
/// the conventional tractor slides when the rear tyres' grip is used up:
/// nose uphill the rear axle carries m g (cos a (l - x) / l + sin a h / l)
/// and must hold m g sin a, so 0.6 (cos/3 + sin/2) = sin, tan a = 0.2 / 0.7
/// (about 16 degrees); nose downhill tan a = 0.2 / 1.3 (about 9).
#[test]
fn rear_brakes_only_slide_where_the_rear_grip_runs_out() {
    let v = shipped("mazzetto2013-conventional.toml");
    let c = ContactSpec::defaults(&v);
    assert_eq!((c.rear, c.front), (Wheels::Braked, Wheels::Rolling));
    for (heading, want) in [
        (0.0, (0.2f64 / 0.7).atan()),
        (180.0f64, (0.2f64 / 1.3).atan()),
    ] {
        let r = tilt(&v, &c, heading.to_radians(), Some(0.6)).unwrap();
        let slide = r.overturn.first(|k| k == EventKind::Slide).expect("slides");
        assert!(
            (slide.angle_rad - want).abs() < 1e-3f64.to_radians() + ANGLE_TOL,
            "heading {heading}: slides at {} vs {}",
            deg(slide.angle_rad),
            deg(want)
        );
    }
    // Every wheel braked: it slides at atan(mu) whatever the heading.
    let r = tilt(&v, &ContactSpec::braked(), 0.7, Some(0.6)).unwrap();
    let slide = r.overturn.first(|k| k == EventKind::Slide).unwrap();
    assert!((slide.angle_rad - 0.6f64.atan()).abs() < 2e-5);
}

/// No friction-free answer: a free roll joint between braked axles, and a
/// pivoting axle on braked wheels, are held by friction alone; the answer
/// says so instead of giving a number.
#[test]
fn a_joint_held_by_friction_has_no_friction_free_answer() {
    let osc = shipped("examples/articulated-oscillating.toml");
    let (pivot, _) = with_pivot(0.45, None);
    for v in [osc, pivot] {
        let r = tilt(&v, &ContactSpec::braked(), FRAC_PI_2, None);
        assert!(
            matches!(r, Err(TiltError::Overturn(OverturnError::HeldByFriction))),
            "{r:?}"
        );
    }
    // The defaults (differentials; rolling front wheels) are not held.
    let osc = shipped("examples/articulated-oscillating.toml");
    assert!(tilt(&osc, &ContactSpec::defaults(&osc), FRAC_PI_2, None).is_ok());
}

/// Every wheel rolling: on a tilted plane the tractor rolls away at once
/// (it is not an overturn), except broadside, where it tips.
#[test]
fn on_rolling_wheels_it_rolls_away_except_broadside() {
    let v = shipped("mazzetto2013-conventional.toml");
    let rolling = ContactSpec {
        rear: Wheels::Rolling,
        front: Wheels::Rolling,
        ..ContactSpec::braked()
    };
    let r = tilt(&v, &rolling, 0.3, None).unwrap();
    let e = r.overturn.loss().unwrap();
    assert_eq!(e.kind, EventKind::RollsAway);
    assert!(e.angle_rad < 1f64.to_radians());
    assert!(r.overturn.tip.is_none());
    let broadside = tilt(&v, &rolling, FRAC_PI_2, None).unwrap();
    let tip = broadside.overturn.tip.expect("tips broadside");
    let want = static_overturn(&v.stance_straight(), FRAC_PI_2)
        .unwrap()
        .angle_rad;
    assert!((tip.angle_rad - want).abs() < ANGLE_TOL);
}

/// The loads of four linear springs at the contact centres, the vehicle
/// rigid and the ground a plane (written here, apart from the library):
/// F_i = k_i (w + a x_i + b y_i) about P, three equations from the total and
/// the two moments about P.
fn four_springs(c: &[DVec2; 4], p: DVec2, n: f64, k: [f64; 4]) -> [f64; 4] {
    let mut m = [[0.0; 3]; 3];
    for i in 0..4 {
        let q = c[i] - p;
        let r = [1.0, q.x, q.y];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += k[i] * r[a] * r[b];
            }
        }
    }
    let mm = glam::DMat3::from_cols(
        DVec3::new(m[0][0], m[1][0], m[2][0]),
        DVec3::new(m[0][1], m[1][1], m[2][1]),
        DVec3::new(m[0][2], m[1][2], m[2][2]),
    );
    let s = mm.inverse() * DVec3::new(n, 0.0, 0.0);
    core::array::from_fn(|i| {
        let q = c[i] - p;
        k[i] * (s.x + s.y * q.x + s.z * q.y)
    })
}

/// The third reproducer: on the 5 m circle, slope 30, phi 30, the
/// four-spring solution puts the rear left spring into tension, so the rear
/// left wheel is the one that lifts (the old code lifted the rear right and
/// gave 672.3 / 0 / 920.6 / 6475.2 N). With front tyres four times stiffer,
/// again the wheel whose spring would go into tension lifts.
///
/// Rigid contacts are equal springs at the contact centres (MODEL section
/// 10), here [`four_springs`]; stiff tyres follow the bed law, whose own
/// roll stiffness shares the moment too, here [`plane_loads`] with the bed
/// sampled across each segment.
#[test]
fn the_wheel_whose_spring_would_pull_is_the_one_that_lifts() {
    use tipover::scenarios::circle::{CircleSetup, Motion};
    let v = shipped("mazzetto2013-conventional.toml");
    // Rigid contacts (the vehicle file's), then stiff springs.
    for (k, slope_deg, rigid) in [
        ([1.0, 1.0, 1.0, 1.0], 30.0f64, true),
        ([1.0, 1.0, 1.0, 1.0], 30.0, false),
        ([1.0, 1.0, 4.0, 4.0], 10.0, false),
        ([1.0, 1.0, 4.0, 4.0], 30.0, false),
    ] {
        let contacts = ContactSpec {
            stiffness_n_m: k.map(|x| (!rigid).then_some(x * 1e10)),
            ..ContactSpec::defaults(&v)
        };
        let steer = v.steady_turn(5.0).unwrap();
        let c = CircleSetup::with_contacts(&v, 5.0, steer, &contacts).unwrap();
        let (slope, phi) = (slope_deg.to_radians(), 30f64.to_radians());
        let g = c.effective_gravity_m_s2(slope, phi, Motion::STILL).unwrap();
        let loads = c.wheel_loads(slope, phi, Motion::STILL).unwrap().unwrap();
        let st = c.body_stance();
        let centres: [DVec2; 4] =
            core::array::from_fn(|i| (st.contacts[i].a + st.contacts[i].b) / 2.0);
        let p = st.cg_m.truncate() + g.truncate() * (st.cg_m.z / -g.z);
        let n = v.mass_kg() * -g.z;
        let springs = four_springs(&centres, p, n, k);
        let pulled: Vec<usize> = (0..4).filter(|&i| springs[i] < 0.0).collect();
        let lifted: Vec<usize> = (0..4).filter(|&i| loads.lifted[i]).collect();
        assert_eq!(
            lifted, pulled,
            "k {k:?} slope {slope_deg}: lifted {lifted:?}, four springs {springs:?}, core {:?}",
            loads.normal_n
        );
        let total: f64 = loads.normal_n.iter().sum();
        assert!((total - n).abs() < 1e-6 * total);
        let want = if rigid {
            // The springs' with the pulled one taken away (the issue's
            // expected 0 / 672.3 / 1817.1 / 5578.8 N).
            let mut kept = k;
            for &i in &pulled {
                kept[i] = 0.0;
            }
            four_springs(&centres, p, n, kept)
        } else {
            // Each tyre's spring is shortened by its static level load (the
            // springs' at the contact centres) over its stiffness, the same
            // across its width (MODEL section 10).
            let level = four_springs(&centres, st.cg_m.truncate(), v.mass_kg() * G, k);
            let preload = core::array::from_fn(|i| level[i] / k[i]);
            let seg = st.contacts.map(|s| [s.a, s.b]);
            plane_loads(&seg, k, [Spread::Bed; 4], preload, p, n)
        };
        // Rigid contacts are the closed form's, within its weight on the
        // tyres' moments (1e-6). The sprung ones deflect under a
        // micrometre (small displacement holds to about 1e-6 of the load);
        // their grips give sideways (1e-4 of the length under the static
        // load, the core's lateral give), which turns the vehicle on the
        // slope by some 5e-5 rad and moves the loads by 3e-5 of the total
        // (3e-6 with a give ten times smaller): the tolerance is the give.
        let tol = if rigid { 2e-5 } else { LATERAL_GIVE };
        for (i, want) in want.iter().enumerate() {
            assert!(
                (loads.normal_n[i] - want).abs() < tol * total,
                "k {k:?} slope {slope_deg} tyre {i}: {} against {want}",
                loads.normal_n[i],
            );
        }
    }
}

/// Where, between `from` and 90 degrees of tilt along `path`, the foot of
/// the centre of gravity along the gravity crosses the line from `a` to `b`
/// (to the side away from `inside`); bisection, rad (infinite if it does
/// not).
fn crossing(
    cg: DVec3,
    path: &impl Fn(f64) -> DVec3,
    from: f64,
    [a, b]: [DVec2; 2],
    inside: DVec2,
) -> f64 {
    let side = |q: DVec2| (b - a).perp_dot(q - a);
    let s0 = side(inside).signum();
    let out = |ang: f64| {
        let g = path(ang);
        let p = cg.truncate() + g.truncate() * (cg.z / -g.z);
        side(p) * s0 <= 0.0
    };
    let (mut lo, mut hi) = (from, 89.9f64.to_radians());
    assert!(!out(lo));
    if !out(hi) {
        return f64::INFINITY;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if out(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// On open differentials a tractor standing on a slope is held by its
/// drivelines while a wheel of each axle is down; braked, it tips where the
/// support polygon's closed form says.
///
/// Written here, apart from the library, for a rigid tractor at heading 45
/// degrees: four springs at the contact centres say which wheel lifts first
/// and when; on the other three the loads are the lever rule's, so a second
/// wheel lifts where the foot of the centre of gravity crosses the line
/// through the other two's centres; and the three tip where that foot leaves
/// the hull of their contact segments. Whichever comes first decides: a
/// second lift on the other axle frees both differentials and it rolls away;
/// otherwise it tips.
#[test]
fn open_differentials_hold_it_while_a_wheel_of_each_axle_is_down() {
    let v = shipped("mazzetto2013-articulated.toml");
    let h = 45f64.to_radians();
    let path = tilted_gravity(DVec2::X, h);
    let st = v.stance_straight();
    let centres: [DVec2; 4] = core::array::from_fn(|i| (st.contacts[i].a + st.contacts[i].b) / 2.0);
    let cg = st.cg_m;
    let n = |ang: f64| v.mass_kg() * -path(ang).z;
    let foot = |ang: f64| {
        let g = path(ang);
        cg.truncate() + g.truncate() * (cg.z / -g.z)
    };
    // The first lift: the four springs' first to pull.
    let (mut lo, mut hi) = (0.0, 89.0f64.to_radians());
    let first_pull = |ang: f64| {
        let f = four_springs(&centres, foot(ang), n(ang), [1.0; 4]);
        (0..4).find(|&i| f[i] < 0.0)
    };
    assert!(first_pull(hi).is_some() && first_pull(lo).is_none());
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if first_pull(mid).is_some() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let (first_lift, first) = (lo, first_pull(hi).unwrap());
    // The three left: a second lift, or the tip over their hull.
    let rest: Vec<usize> = (0..4).filter(|&i| i != first).collect();
    let inside = (centres[rest[0]] + centres[rest[1]] + centres[rest[2]]) / 3.0;
    let second_lift = rest
        .iter()
        .map(|&k| {
            let o: Vec<usize> = rest.iter().copied().filter(|&j| j != k).collect();
            (
                crossing(
                    cg,
                    &path,
                    first_lift,
                    [centres[o[0]], centres[o[1]]],
                    centres[k],
                ),
                k,
            )
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .unwrap();
    let ends: Vec<DVec2> = rest
        .iter()
        .flat_map(|&i| [st.contacts[i].a, st.contacts[i].b])
        .collect();
    let mut tip = f64::INFINITY;
    for i in 0..ends.len() {
        for j in 0..ends.len() {
            let (a, b) = (ends[i], ends[j]);
            if (b - a).length() < 1e-9 {
                continue;
            }
            // A hull edge: every end on one side.
            let sides: Vec<f64> = ends.iter().map(|&q| (b - a).perp_dot(q - a)).collect();
            if sides.iter().all(|&x| x >= -1e-12) {
                tip = tip.min(crossing(cg, &path, first_lift, [a, b], inside));
            }
        }
    }
    let r = tilt(&v, &ContactSpec::defaults(&v), h, None).unwrap();
    let events: Vec<_> = r.overturn.events().iter().flatten().copied().collect();
    let lift = events
        .iter()
        .find(|e| matches!(e.kind, EventKind::Lift(_)))
        .expect("a wheel lifts");
    assert_eq!(
        lift.kind,
        EventKind::Lift(first),
        "first lift at {}",
        deg(first_lift)
    );
    assert!(
        (lift.angle_rad - first_lift).abs() < 0.01f64.to_radians(),
        "first lift {} vs {}",
        deg(lift.angle_rad),
        deg(first_lift)
    );
    let loss = r.overturn.loss().unwrap();
    let other_axle = second_lift.1 / 2 != first / 2;
    if second_lift.0 < tip && other_axle {
        assert_eq!(
            loss.kind,
            EventKind::RollsAway,
            "second lift {} of {} before the hull {}; {:?}",
            deg(second_lift.0),
            second_lift.1,
            deg(tip),
            events
                .iter()
                .map(|e| (e.kind, deg(e.angle_rad)))
                .collect::<Vec<_>>()
        );
        assert!((loss.angle_rad - second_lift.0).abs() < 0.01f64.to_radians());
    } else {
        assert_eq!(
            loss.kind,
            EventKind::Tip,
            "second lift {} of {}, hull {}; {:?}",
            deg(second_lift.0),
            second_lift.1,
            deg(tip),
            events
                .iter()
                .map(|e| (e.kind, deg(e.angle_rad)))
                .collect::<Vec<_>>()
        );
        let want = if second_lift.0 < tip {
            second_lift.0
        } else {
            tip
        };
        assert!(
            (loss.angle_rad - want).abs() < 0.01f64.to_radians(),
            "tip {} vs {} (hull {}, second lift {} of tyre {})",
            deg(loss.angle_rad),
            deg(want),
            deg(tip),
            deg(second_lift.0),
            second_lift.1
        );
    }
    let braked = core_tip_rad(&v, &ContactSpec::braked(), h);
    let want = static_overturn(&st, h).unwrap().angle_rad;
    assert!((braked - want).abs() < ANGLE_TOL);
    assert!(loss.angle_rad < want);
}

/// Soft tyres on a pure side slope, against [`reference::Section`]: a
/// tractor symmetric fore and aft (equal tracks and tyres, the centre of
/// gravity midway) broadside is a plane problem, solved there in large
/// displacement with the bed integrated numerically across each tread.
/// The core's 3-D answer agrees to within the lateral grip's give (the
/// tread's sideways creep under the grip, which the section takes as nil)
/// and the section's integration: 1e-4 degree from 50 kN/m (a roll of 6
/// degrees at the fold, 8 cm of compression downhill) to 10 MN/m.
#[test]
fn soft_tyres_tip_where_the_section_in_large_displacement_says() {
    let (w_kg, h, t, p) = (950.0, 0.6, 0.8, 0.2);
    let spec = ConventionalSpec {
        mass_kg: w_kg,
        wheelbase_m: 1.2,
        max_steer_rad: 45f64.to_radians(),
        cg: tipover::vehicle::CgSpec {
            forward_m: 0.6,
            left_m: 0.0,
            height_m: h,
        },
        front_axle: tipover::vehicle::FrontAxleSpec {
            track_m: t,
            tyre_width_m: p,
            kingpin_offset_m: 0.0,
            pivot: None,
        },
        rear_axle: tipover::vehicle::AxleSpec {
            track_m: t,
            tyre_width_m: p,
        },
    };
    let v = Vehicle::conventional(spec).unwrap();
    let rigid = ((t / 2.0 + p / 2.0) / h).atan();
    for k in [5e4, 2e5, 1e6, 1e7] {
        let section = Section {
            weight_n: w_kg * G,
            cg_height_m: h,
            half_track_m: t / 2.0,
            width_m: p,
            k_n_m: 2.0 * k,
        };
        let (want, roll) = section.fold();
        let contacts = ContactSpec {
            stiffness_n_m: [Some(k); 4],
            ..ContactSpec::braked()
        };
        let got = continuation_tip(&v, &contacts, FRAC_PI_2);
        eprintln!(
            "k {k}: core {:.4}, section {:.4} (roll {:.3} there); rigid {:.4}",
            deg(got),
            deg(want),
            deg(roll),
            deg(rigid)
        );
        assert!(
            (got - want).abs() < 0.001f64.to_radians(),
            "k {k}: core {} against the section's {}",
            deg(got),
            deg(want)
        );
    }
}
