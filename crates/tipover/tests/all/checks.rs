//! The test-station procedures (`tipover::checks`, MODEL section 14) against
//! independent computations written here from the physics.

use proptest::prelude::*;
use tipover::checks::axle_weighing::{centre_of_gravity, LevelLoads, Weighing};
use tipover::checks::ballast::{ballast, BallastInput, Carried, Mounted, Tractor};
use tipover::checks::lateral::{iso_soa_rad, lateral, PlatformOutcome};
use tipover::checks::rolling::{
    rolling, ContactPoint, Outcome, RollingInput, Settings, Side, Wheelset, SLOPE_1_IN_1_5_RAD,
};
use tipover::checks::{ImpactPoint, VehicleData, Verdict};
use tipover::mechanics::ContactSpec;
use tipover::scenarios::platform::platform_test;
use tipover::vehicle::{AxleSpec, CgSpec, ConventionalSpec, FrontAxleSpec, Vehicle};
use tipover::STANDARD_GRAVITY_M_S2 as G;

fn tractor(cg: CgSpec, track_m: f64) -> Vehicle {
    Vehicle::conventional(ConventionalSpec {
        mass_kg: 2000.0,
        wheelbase_m: 2.0,
        max_steer_rad: 0.7,
        cg,
        front_axle: FrontAxleSpec {
            track_m,
            tyre_width_m: 0.2,
            kingpin_offset_m: 0.0,
            pivot: None,
        },
        rear_axle: AxleSpec {
            track_m,
            tyre_width_m: 0.2,
        },
    })
    .unwrap()
}

/// The loads (rl, rr, fl, fr) of the statics core with the wheels on
/// plates, the rear wheels braked and the front ones rolling (as on the
/// weighbridge: the front wheels roll up onto the blocks). With all four
/// braked the core's loads are not the weighing's: the front raised 5 cm
/// gave the rear tyres -160 N and -814 N (reported to the core's owner).
fn core_loads(v: &Vehicle, plates_m: [f64; 4]) -> [f64; 4] {
    let contacts = ContactSpec::defaults(v);
    let mut first = None;
    platform_test(v, &contacts, 0.0, plates_m, None, |s| {
        first.get_or_insert(s);
    })
    .unwrap();
    let s = first.unwrap();
    assert!(s.tilt_rad.abs() < 1e-15, "the first step is level");
    s.loads_n
}

// ---------------------------------------------------------------- axle weighing

/// Recovered to 1 mm, as the procedure is asked to.
const CG_TOLERANCE_M: f64 = 1e-3;

#[test]
fn axle_weighing_recovers_the_centre_of_gravity_the_core_weighs() {
    // The core's contacts are fixed to the body at the ground: raised on
    // blocks its body turns about the rear contact line, which is the
    // weighing formula with a loaded radius of zero.
    let cg = CgSpec {
        forward_m: 0.83,
        left_m: 0.04,
        height_m: 0.71,
    };
    let v = tractor(cg, 1.2);
    let level = core_loads(&v, [0.0; 4]);
    let lift_m = 0.25;
    let raised = core_loads(&v, [0.0, 0.0, lift_m, lift_m]);
    let w = Weighing {
        wheelbase_m: 2.0,
        rear_loaded_radius_m: 0.01,
        front_loaded_radius_m: 0.01,
        level: LevelLoads::Wheels {
            loads_n: level,
            front_track_m: 1.2,
            rear_track_m: 1.2,
        },
        raised_front_m: lift_m,
        raised_rear_n: raised[0] + raised[1],
        scale_resolution_n: 0.0,
        lift_sd_m: 0.0,
    };
    let c = centre_of_gravity(&w).unwrap();
    // Equal radii: the 0.01 m radius is added to the height above the
    // contacts.
    assert!((c.forward_m - cg.forward_m).abs() < CG_TOLERANCE_M, "{c:?}");
    assert!(
        (c.left_m.unwrap() - cg.left_m).abs() < CG_TOLERANCE_M,
        "{c:?}"
    );
    assert!(
        (c.height_m - 0.01 - cg.height_m).abs() < CG_TOLERANCE_M,
        "{c:?}"
    );
    assert!((c.weight_n - 2000.0 * G).abs() < 1e-3 * 2000.0 * G);
}

/// A round-wheeled vehicle weighed by hand: the wheels roll as the front is
/// raised, so the contacts stay under the axle centres, and the loads come
/// from moments about the rear contact, written here in the world frame.
fn round_wheel_loads(
    a_m: f64,
    h_m: f64,
    l_m: f64,
    rr_m: f64,
    rf_m: f64,
    lift_m: f64,
    w_n: f64,
) -> (f64, f64) {
    let pitch = |front_up: f64| ((rf_m + front_up - rr_m) / l_m).asin();
    let front = |theta: f64| {
        // Axle centres: rear at (0, rr), front at (L cos, rr + L sin).
        let (s, c) = theta.sin_cos();
        let cg_x = a_m * c - (h_m - rr_m) * s;
        w_n * cg_x / (l_m * c)
    };
    (front(pitch(0.0)), w_n - front(pitch(lift_m)))
}

#[test]
fn axle_weighing_recovers_a_round_wheeled_vehicle_with_unequal_radii() {
    let (l, rr, rf, w): (f64, f64, f64, f64) = (2.3, 0.75, 0.45, 30_000.0);
    for (a, h) in [(0.9, 0.95), (1.4, 1.3), (0.6, 0.8)] {
        // The centre of gravity given in the level vehicle's frame: the
        // axle line tilts by asin((rf - rr) / L), so convert.
        let t0 = ((rf - rr) / l).asin();
        let (s0, c0) = t0.sin_cos();
        let along = a * c0 + (h - rr) * s0;
        let across = -a * s0 + (h - rr) * c0;
        let front = |theta: f64| {
            let (s, c) = theta.sin_cos();
            w * (along * c - across * s) / (l * c)
        };
        let lift = 0.35;
        let t1 = ((rf + lift - rr) / l).asin();
        let (f0, r1) = (front(t0), w - front(t1));
        let c = centre_of_gravity(&Weighing {
            wheelbase_m: l,
            rear_loaded_radius_m: rr,
            front_loaded_radius_m: rf,
            level: LevelLoads::Axles {
                front_n: f0,
                rear_n: w - f0,
            },
            raised_front_m: lift,
            raised_rear_n: r1,
            scale_resolution_n: 0.0,
            lift_sd_m: 0.0,
        })
        .unwrap();
        assert!((c.forward_m - a).abs() < 1e-9, "{a} {h}: {c:?}");
        assert!((c.height_m - h).abs() < 1e-9, "{a} {h}: {c:?}");
    }
    // Equal radii through the textbook's formula.
    let (f0, r1) = round_wheel_loads(1.0, 1.1, 2.5, 0.7, 0.7, 0.4, 40_000.0);
    let c = centre_of_gravity(&Weighing {
        wheelbase_m: 2.5,
        rear_loaded_radius_m: 0.7,
        front_loaded_radius_m: 0.7,
        level: LevelLoads::Axles {
            front_n: f0,
            rear_n: 40_000.0 - f0,
        },
        raised_front_m: 0.4,
        raised_rear_n: r1,
        scale_resolution_n: 0.0,
        lift_sd_m: 0.0,
    })
    .unwrap();
    let theta = (0.4f64 / 2.5).asin();
    let f1 = 40_000.0 - r1;
    let h = 0.7 + 2.5 * (f0 - f1) / (40_000.0 * theta.tan());
    assert!((c.height_m - h).abs() < 1e-12 && (c.height_m - 1.1).abs() < 1e-9);
}

/// A small deterministic generator (xorshift64*), so that the Monte-Carlo
/// is the same on every run.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn axle_weighing_uncertainty_matches_a_monte_carlo_of_scale_errors() {
    let (f0, r1) = round_wheel_loads(1.0, 1.1, 2.5, 0.7, 0.7, 0.25, 40_000.0);
    let base = Weighing {
        wheelbase_m: 2.5,
        rear_loaded_radius_m: 0.7,
        front_loaded_radius_m: 0.7,
        level: LevelLoads::Axles {
            front_n: f0,
            rear_n: 40_000.0 - f0,
        },
        raised_front_m: 0.25,
        raised_rear_n: r1,
        scale_resolution_n: 50.0,
        lift_sd_m: 0.0,
    };
    let c = centre_of_gravity(&base).unwrap();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let n = 20_000;
    let (mut sum, mut sum2, mut fsum, mut fsum2) = (0.0, 0.0, 0.0, 0.0);
    let e = base.scale_resolution_n;
    for _ in 0..n {
        let mut w = base;
        let mut err = || (rng.uniform() - 0.5) * e;
        w.level = LevelLoads::Axles {
            front_n: f0 + err(),
            rear_n: 40_000.0 - f0 + err(),
        };
        w.raised_rear_n = r1 + err();
        let x = centre_of_gravity(&w).unwrap();
        sum += x.height_m;
        sum2 += x.height_m * x.height_m;
        fsum += x.forward_m;
        fsum2 += x.forward_m * x.forward_m;
    }
    let sd = ((sum2 - sum * sum / n as f64) / (n - 1) as f64).sqrt();
    let fsd = ((fsum2 - fsum * fsum / n as f64) / (n - 1) as f64).sqrt();
    // The sample's standard deviation is within 2 % of the true one at
    // 20 000 draws (its relative error is about 1 / sqrt(2 n) = 0.5 %).
    assert!(
        (sd / c.height_sd_m - 1.0).abs() < 0.02,
        "{sd} against {}",
        c.height_sd_m
    );
    assert!(
        (fsd / c.forward_sd_m - 1.0).abs() < 0.02,
        "{fsd} against {}",
        c.forward_sd_m
    );
}

#[test]
fn axle_weighing_height_uncertainty_goes_as_one_over_tan_of_the_lift() {
    let sd = |lift: f64| {
        let (f0, r1) = round_wheel_loads(1.0, 1.1, 2.5, 0.7, 0.7, lift, 40_000.0);
        centre_of_gravity(&Weighing {
            wheelbase_m: 2.5,
            rear_loaded_radius_m: 0.7,
            front_loaded_radius_m: 0.7,
            level: LevelLoads::Axles {
                front_n: f0,
                rear_n: 40_000.0 - f0,
            },
            raised_front_m: lift,
            raised_rear_n: r1,
            scale_resolution_n: 20.0,
            lift_sd_m: 0.0,
        })
        .unwrap()
    };
    let (a, b) = (sd(0.1), sd(0.4));
    // Written out: h = r + L (R1 - R0) / (W tan(theta)), W = F0 + R0, each
    // reading with sd E / sqrt(12): the part through R1 - R0 goes as
    // 1 / tan(theta), the weight's part (c / W per newton) does not.
    let exact = |lift: f64| {
        let t = (lift / 2.5f64).asin().tan();
        let (k, c) = (2.5 / (40_000.0 * t), 1.1 - 0.7);
        let s = 20.0 / 12f64.sqrt();
        s * (k * k + (k + c / 40_000.0).powi(2) + (c / 40_000.0).powi(2)).sqrt()
    };
    assert!((a.height_sd_m / exact(0.1) - 1.0).abs() < 1e-6, "{a:?}");
    assert!((b.height_sd_m / exact(0.4) - 1.0).abs() < 1e-6, "{b:?}");
    let ta = (0.1f64 / 2.5).asin().tan();
    let tb = (0.4f64 / 2.5).asin().tan();
    assert!(
        (a.height_sd_m * ta / (b.height_sd_m * tb) - 1.0).abs() < 0.02,
        "{a:?} {b:?}"
    );
    assert!(a.lift_too_small && !b.lift_too_small, "{a:?} {b:?}");
    // The lift asked for brings the deviation to the limit (to the 1/tan
    // scaling's accuracy).
    let need = a.lift_for_max_sd_m.unwrap();
    let max = tipover::checks::axle_weighing::MAX_HEIGHT_SD_M;
    assert!((sd(need).height_sd_m / max - 1.0).abs() < 0.02);
}

// ---------------------------------------------------------------- ballast

fn worked() -> BallastInput {
    BallastInput {
        tractor: Tractor {
            unladen_kg: 4000.0,
            front_axle_kg: 1600.0,
            wheelbase_m: 2.5,
        },
        front: None,
        rear: Some(Mounted {
            mass_kg: 2000.0,
            distance_m: 1.5,
        }),
        front_ballast_distance_m: Some(1.5),
        rear_ballast_distance_m: None,
        carried: Carried {
            mass_kg: 0.0,
            forward_m: 0.0,
        },
        limits: VehicleData::unknown(),
    }
}

#[test]
fn ballast_worked_examples_with_round_numbers() {
    // G_V,min = (2000 x 1.5 - 1600 x 2.5 + 0.2 x 4000 x 2.5) / (1.5 + 2.5)
    //         = (3000 - 4000 + 2000) / 4 = 250 kg.
    let r = ballast(&worked()).unwrap();
    assert!((r.min_front_ballast_kg.unwrap() - 250.0).abs() < 1e-9);
    // With it: (250 x 4 + 1600 x 2.5 - 2000 x 1.5) / 2.5 = 800 kg front,
    // 6250 kg in all, 5450 kg rear.
    assert!((r.front_axle_kg - 800.0).abs() < 1e-9);
    assert!((r.total_kg - 6250.0).abs() < 1e-9);
    assert!((r.rear_axle_kg - 5450.0).abs() < 1e-9);
    // Without ballast: (1600 x 2.5 - 2000 x 1.5) / 2.5 = 400 kg of 6000.
    assert!((r.front_axle_share - 400.0 / 6000.0).abs() < 1e-12);
    // A front implement of 2000 kg 1.5 m ahead, rear ballast 0.5 m behind:
    // G_H,min = (2000 x 1.5 - 2400 x 2.5 + 0.45 x 4000 x 2.5) / (2.5 + 0.5)
    //         = (3000 - 6000 + 4500) / 3 = 500 kg.
    let mut i = worked();
    i.rear = None;
    i.front = Some(Mounted {
        mass_kg: 2000.0,
        distance_m: 1.5,
    });
    i.rear_ballast_distance_m = Some(0.5);
    let r = ballast(&i).unwrap();
    assert!((r.min_rear_ballast_kg.unwrap() - 500.0).abs() < 1e-9);
    assert!((r.rear_axle_kg - 0.45 * 4000.0).abs() < 1e-9);
    // A tractor that needs none: the least ballast is zero, not negative.
    let mut i = worked();
    i.rear = Some(Mounted {
        mass_kg: 500.0,
        distance_m: 1.0,
    });
    assert!(ballast(&i).unwrap().min_front_ballast_kg == Some(0.0));
    // The limits: permitted 6000 kg in all fails, 7000 passes.
    let mut i = worked();
    i.limits.permitted_total_kg = Some(6000.0);
    assert_eq!(ballast(&i).unwrap().checks[2].verdict, Verdict::Fail);
    i.limits.permitted_total_kg = Some(7000.0);
    i.limits.rear_tyre_capacity_kg = Some(2800.0);
    let r = ballast(&i).unwrap();
    assert_eq!(r.checks[2].verdict, Verdict::Pass);
    assert_eq!(
        r.checks[6].verdict,
        Verdict::Pass,
        "5450 kg on two 2800 kg tyres"
    );
    assert!(matches!(r.checks[3].verdict, Verdict::NotChecked(_)));
}

proptest! {
    #[test]
    fn at_the_least_front_ballast_the_front_axle_carries_a_fifth(
        tl in 1000.0..10_000.0f64, front_frac in 0.25..0.6f64, b in 1.5..3.5f64,
        gh in 0.0..6000.0f64, cd in 0.5..2.5f64, a in 0.3..2.0f64,
    ) {
        let i = BallastInput {
            tractor: Tractor { unladen_kg: tl, front_axle_kg: front_frac * tl, wheelbase_m: b },
            front: None,
            rear: Some(Mounted { mass_kg: gh, distance_m: cd }),
            front_ballast_distance_m: Some(a),
            rear_ballast_distance_m: None,
            carried: Carried { mass_kg: 0.0, forward_m: 0.0 },
            limits: VehicleData::unknown(),
        };
        let r = ballast(&i).unwrap();
        let least = r.min_front_ballast_kg.unwrap();
        if least > 0.0 {
            prop_assert!((r.front_axle_kg - 0.2 * tl).abs() < 1e-9 * tl);
        } else {
            prop_assert!(r.front_axle_kg >= 0.2 * tl - 1e-9 * tl);
        }
        // Moments about the rear axle, written out: the loads balance.
        let moment = least * (a + b) + i.tractor.front_axle_kg * b - r.rear_used_kg * cd;
        prop_assert!((r.front_axle_kg * b - moment).abs() < 1e-9 * tl * b);
    }
}

// ---------------------------------------------------------------- lateral

#[test]
fn lateral_box_tractor_closed_forms() {
    let (track, h) = (1.0, 0.8);
    let v = tractor(
        CgSpec {
            forward_m: 1.0,
            left_m: 0.0,
            height_m: h,
        },
        track,
    );
    let r = lateral(&v, &ContactSpec::braked(), 38f64.to_radians(), &[]).unwrap();
    // tipover's contact reaches half the tyre beyond its centre.
    let own = ((0.5 * track + 0.1) / h).atan();
    let iso = (0.5 * track / h).atan();
    for s in r.sides {
        let PlatformOutcome::Tips(a) = s.platform else {
            panic!("{s:?}")
        };
        assert!((a - own).abs() < 1e-9, "{} against {own}", a);
        assert!((s.iso_soa_rad - iso).abs() < 1e-12);
        assert_eq!(s.verdict, Verdict::of(own >= 38f64.to_radians()));
    }
}

#[test]
fn lateral_iso_angle_of_a_pivoting_axle_is_about_the_line_to_the_pivot() {
    let v = tipover::file::parse_vehicle(
        &std::fs::read_to_string(
            super::common::workspace().join("vehicles/examples/conventional-pivot.toml"),
        )
        .unwrap(),
    )
    .unwrap()
    .vehicle;
    let Vehicle::Conventional(c) = v else {
        panic!()
    };
    let s = c.spec();
    let p = s.front_axle.pivot.unwrap();
    // Written out: the axis from (0, t/2, 0) to (L, 0, hp); the centre of
    // gravity's distance from it and its height above it, in the plane
    // across the axis.
    let a = glam::DVec3::new(0.0, 0.5 * s.rear_axle.track_m, 0.0);
    let b = glam::DVec3::new(s.wheelbase_m, 0.0, p.height_m);
    let g = glam::DVec3::new(s.cg.forward_m, s.cg.left_m, s.cg.height_m);
    let u = (b - a).normalize();
    let d = (g - a) - u * (g - a).dot(u);
    let up = (glam::DVec3::Z - u * u.z).normalize();
    let expect = (d.length_squared() - d.dot(up).powi(2))
        .sqrt()
        .atan2(d.dot(up));
    assert!((iso_soa_rad(&v, Side::Left) - expect).abs() < 1e-12);
}

// ---------------------------------------------------------------- rolling

fn box_input(track: f64, structure_width: f64, structure_height: f64) -> RollingInput {
    RollingInput {
        mass_kg: 1500.0,
        roll_inertia_kg_m2: 350.0,
        cg_height_m: 0.8,
        cg_forward_m: 0.7,
        cg_downhill_m: 0.0,
        wheelbase_m: 1.8,
        rear: Wheelset {
            track_m: track,
            tyre_width_m: 0.2,
            tyre_height_m: 0.5,
        },
        front: Wheelset {
            track_m: track,
            tyre_width_m: 0.2,
            tyre_height_m: 0.5,
        },
        pivot: None,
        structure: ImpactPoint {
            height_m: structure_height,
            width_m: structure_width,
            forward_m: 0.5,
        },
        bonnet: None,
        settings: Settings::CODE,
    }
}

/// The box tractor rolled by hand: angles of points about the pivot from
/// the slope's downhill direction, energy from the height of the centre of
/// gravity, angular momentum about the new point by the cross product.
struct Hand {
    impacts: Vec<(f64, f64, f64, f64)>, // omega before, after, energy before, after
    continuous: bool,
}

fn roll_by_hand(i: &RollingInput) -> Hand {
    let beta = i.settings.slope_rad;
    let (m, q, u, t) = (
        i.mass_kg,
        i.roll_inertia_kg_m2,
        i.settings.restitution,
        i.settings.allowance_m,
    );
    let height = |p: [f64; 2]| p[1] * beta.cos() - p[0] * beta.sin();
    let angle = |p: [f64; 2], o: [f64; 2]| (p[1] - o[1]).atan2(p[0] - o[0]);
    let dist = |p: [f64; 2], o: [f64; 2]| (p[0] - o[0]).hypot(p[1] - o[1]);
    let rot = |p: [f64; 2], o: [f64; 2], phi: f64| {
        let (d, a) = (dist(p, o), angle(p, o) - phi);
        [o[0] + d * a.cos(), o[1] + d * a.sin()]
    };
    let w = 0.5 * i.rear.track_m;
    let mut pivot = [w, 0.0];
    let mut g = [0.0, i.cg_height_m];
    let mut pts: Vec<([f64; 2], f64, bool)> = vec![
        (
            [w + 0.5 * i.rear.tyre_width_m, i.rear.tyre_height_m],
            0.0,
            false,
        ),
        ([0.5 * i.structure.width_m, i.structure.height_m], -t, true),
    ];
    // To the precarious position: the centre of gravity over the pivot,
    // whose direction from it is 90 degrees plus the slope from downhill.
    let up = core::f64::consts::FRAC_PI_2 + beta;
    let phi0 = angle(g, pivot) - up;
    if phi0 > 0.0 {
        g = rot(g, pivot, phi0);
        for p in &mut pts {
            p.0 = rot(p.0, pivot, phi0);
        }
    }
    let mut kinetic = 0.0;
    let mut out = Hand {
        impacts: vec![],
        continuous: false,
    };
    loop {
        // The next point down to its surface: n_p + d sin(alpha - phi) = s.
        let next = pts
            .iter()
            .enumerate()
            .map(|(k, p)| {
                (
                    k,
                    angle(p.0, pivot) - ((p.1 - pivot[1]) / dist(p.0, pivot)).asin(),
                )
            })
            .filter(|x| x.1 > 1e-12)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let a_g = angle(g, pivot);
        let barrier = a_g - up;
        let i_p = q + m * dist(g, pivot).powi(2);
        if barrier > 0.0 && next.is_none_or(|n| barrier < n.1) {
            let rise = m * G * dist(g, pivot) * (1.0 - barrier.cos());
            out.continuous = kinetic >= rise;
            return out;
        }
        let Some((k, phi)) = next else {
            out.continuous = true;
            return out;
        };
        let h0 = height(g);
        if barrier > phi && m * G * (height(rot(g, pivot, phi)) - h0) > kinetic {
            // It cannot rise as far as the next point: it falls back.
            out.continuous = false;
            return out;
        }
        g = rot(g, pivot, phi);
        for p in &mut pts {
            p.0 = rot(p.0, pivot, phi);
        }
        kinetic += m * G * (h0 - height(g));
        let omega = (2.0 * kinetic / i_p).sqrt();
        let (c, _, structure) = pts.remove(k);
        let c = [c[0], c[1]];
        // Velocity of the centre of gravity turning clockwise at omega about
        // the pivot; angular momentum about C (anticlockwise positive).
        let r = [g[0] - pivot[0], g[1] - pivot[1]];
        let v = [omega * r[1], -omega * r[0]];
        let rc = [g[0] - c[0], g[1] - c[1]];
        let l_c = -q * omega + m * (rc[0] * v[1] - rc[1] * v[0]);
        let i_c = q + m * (rc[0] * rc[0] + rc[1] * rc[1]);
        let omega_p = -l_c / i_c;
        let after = (omega_p - u * (omega - omega_p).max(0.0)).max(0.0);
        let e_after = 0.5 * i_c * after * after;
        out.impacts.push((omega, after, kinetic, e_after));
        kinetic = e_after;
        pivot = c;
        if structure {
            let b = angle(g, pivot) - up;
            out.continuous = b <= 0.0 || kinetic >= m * G * dist(g, pivot) * (1.0 - b.cos());
            return out;
        }
    }
}

fn assert_matches_hand(i: &RollingInput) -> tipover::checks::rolling::RollingResult {
    let r = rolling(i).unwrap();
    let hand = roll_by_hand(i);
    let got: Vec<_> = r.impacts().collect();
    assert_eq!(got.len(), hand.impacts.len(), "{r:?}");
    for (a, b) in got.iter().zip(&hand.impacts) {
        let tol = 1e-9 * (1.0 + b.2);
        assert!((a.omega_before_rad_s - b.0).abs() < 1e-9, "{a:?} {b:?}");
        assert!((a.omega_after_rad_s - b.1).abs() < 1e-9, "{a:?} {b:?}");
        assert!((a.energy_before_j - b.2).abs() < tol, "{a:?} {b:?}");
        assert!((a.energy_after_j - b.3).abs() < tol, "{a:?} {b:?}");
    }
    assert_eq!(r.continuous(), hand.continuous, "{r:?}");
    r
}

#[test]
fn rolling_box_tractor_energies_in_closed_form() {
    // A structure wider than the wheels strikes first, then a narrow one
    // after the tyre; tall and low.
    for (track, width, height) in [
        (1.0, 2.0, 1.6),
        (1.0, 0.8, 1.8),
        (0.9, 0.7, 2.4),
        (1.2, 1.4, 1.3),
    ] {
        assert_matches_hand(&box_input(track, width, height));
    }
}

#[test]
fn rolling_a_narrow_tractor_rolls_on_and_a_tall_wide_structure_stops_it() {
    let mut narrow = box_input(0.7, 0.5, 1.2);
    narrow.cg_height_m = 0.9;
    let narrow = rolling(&narrow).unwrap();
    assert!(narrow.continuous(), "{narrow:?}");
    assert!(narrow.energy_margin_j < 0.0);
    let wide = rolling(&box_input(1.1, 2.2, 2.4)).unwrap();
    assert!(!wide.continuous(), "{wide:?}");
    assert!(
        matches!(wide.outcome, Outcome::Stops(ContactPoint::Structure)),
        "{wide:?}"
    );
    assert!(wide.energy_margin_j > 0.0);
}

#[test]
fn rolling_without_restitution_or_allowance_is_kinder_than_with() {
    // More bounce stops the roll over a point sooner; more allowance lets
    // the tractor lie flatter, so the margin falls.
    let mut i = box_input(1.0, 1.6, 2.0);
    let code = rolling(&i).unwrap().energy_margin_j;
    i.settings.allowance_m = 0.0;
    let stiff = rolling(&i).unwrap().energy_margin_j;
    assert!(stiff > code, "{stiff} {code}");
    i.settings.restitution = 0.0;
    let plastic = rolling(&i).unwrap().energy_margin_j;
    assert!(plastic < stiff, "{plastic} {stiff}");
}

fn any_rolling() -> impl Strategy<Value = RollingInput> {
    (
        (500.0..4000.0f64, 0.1..0.4f64, 0.5..1.2f64, 0.6..1.4f64),
        (0.15..0.5f64, 0.4..1.4f64, 0.3..2.2f64, 1.2..2.8f64),
        (
            -0.05..0.05f64,
            proptest::option::of((0.3..0.7f64, 2.0..15.0f64)),
            0.0..1.0f64,
        ),
    )
        .prop_map(
            |((m, k, h, track), (tyre_w, tyre_h, sw, sh), (offset, pivot, u))| RollingInput {
                mass_kg: m,
                roll_inertia_kg_m2: m * k * 1.5,
                cg_height_m: h,
                cg_forward_m: 0.6,
                cg_downhill_m: offset,
                wheelbase_m: 1.8,
                rear: Wheelset {
                    track_m: track,
                    tyre_width_m: tyre_w,
                    tyre_height_m: tyre_h,
                },
                front: Wheelset {
                    track_m: track * 0.9,
                    tyre_width_m: tyre_w * 0.7,
                    tyre_height_m: tyre_h * 0.7,
                },
                pivot: pivot.map(|(hp, deg)| tipover::checks::rolling::Pivot {
                    height_m: hp,
                    swing_rad: f64::to_radians(deg),
                }),
                structure: ImpactPoint {
                    height_m: sh,
                    width_m: sw,
                    forward_m: 0.2,
                },
                bonnet: Some(ImpactPoint {
                    height_m: 0.6 * sh,
                    width_m: 0.6 * sw,
                    forward_m: 1.5,
                }),
                settings: Settings {
                    slope_rad: SLOPE_1_IN_1_5_RAD,
                    restitution: u,
                    allowance_m: 0.2,
                },
            },
        )
}

proptest! {
    #[test]
    fn rolling_energy_never_increases_and_results_are_finite(i in any_rolling()) {
        let r = rolling(&i).unwrap();
        prop_assert!(r.energy_margin_j.is_finite() && r.start_roll_rad.is_finite());
        // Mechanical energy (kinetic + potential from the start, which is
        // at rest) along the sequence: never above zero, never rising.
        let mut last = 1e-9 * i.mass_kg;
        for x in r.impacts() {
            let before = x.energy_before_j + x.potential_j;
            let after = x.energy_after_j + x.potential_j;
            prop_assert!(x.omega_before_rad_s.is_finite() && x.omega_after_rad_s >= 0.0);
            prop_assert!(before <= last + 1e-6 * i.mass_kg, "{before} after {last}: {r:?}");
            prop_assert!(after <= before + 1e-9 * i.mass_kg, "{x:?}");
            last = after;
        }
    }

}

#[test]
fn rolling_mirror_cases_agree() {
    // A tractor with its centre of gravity to the left, rolled to the
    // left, is its mirror image rolled to the right.
    let data = VehicleData {
        roll_inertia_kg_m2: Some(420.0),
        front_tyre_height_m: Some(0.7),
        rear_tyre_height_m: Some(1.1),
        structure: Some(ImpactPoint {
            height_m: 1.9,
            width_m: 0.9,
            forward_m: 0.3,
        }),
        ..VehicleData::unknown()
    };
    for left in [0.0, 0.03, -0.04] {
        let cg = |l| CgSpec {
            forward_m: 0.9,
            left_m: l,
            height_m: 0.75,
        };
        let a = tipover::checks::rolling::from_vehicle(
            &tractor(cg(left), 1.0),
            &data,
            Side::Left,
            Settings::CODE,
        )
        .unwrap();
        let b = tipover::checks::rolling::from_vehicle(
            &tractor(cg(-left), 1.0),
            &data,
            Side::Right,
            Settings::CODE,
        )
        .unwrap();
        assert_eq!(a, b);
        assert_eq!(rolling(&a).unwrap(), rolling(&b).unwrap());
        // And the two sides of one tractor differ as its offset says.
        let c = tipover::checks::rolling::from_vehicle(
            &tractor(cg(left), 1.0),
            &data,
            Side::Right,
            Settings::CODE,
        )
        .unwrap();
        assert!((c.cg_downhill_m + a.cg_downhill_m).abs() < 1e-15);
    }
}

#[test]
fn rolling_from_a_vehicle_names_the_missing_fields() {
    let v = tractor(
        CgSpec {
            forward_m: 1.0,
            left_m: 0.0,
            height_m: 0.8,
        },
        1.0,
    );
    let e = tipover::checks::rolling::from_vehicle(
        &v,
        &VehicleData::unknown(),
        Side::Left,
        Settings::CODE,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("check.roll_inertia_kg_m2") && e.contains("non-continuous rolling"),
        "{e}"
    );
}
