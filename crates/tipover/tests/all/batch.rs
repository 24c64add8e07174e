//! The batch kernels against the per-point path: the same numbers, bit for
//! bit (compared on the bits of each f64, so -0.0 and 0.0 differ too).

use proptest::prelude::*;
use tipover::scenarios::batch::{BatchError, CircleBatch, OverturnBatch, PhiAxes, SlopeGravity};
use tipover::scenarios::circle::{CircleSetup, Motion};
use tipover::support::overturn::static_overturn;

use crate::common::{shipped, vehicle};

/// One point of the batch against `CircleSetup::evaluate_moving`.
fn same_point(setup: &CircleSetup, batch: &CircleBatch, motion: Motion, slope: f64, phi: f64) {
    let s = SlopeGravity::new(slope).unwrap();
    let p = PhiAxes::new(phi).unwrap();
    let want = setup.evaluate_moving(slope, phi, motion).unwrap();
    let g = setup.effective_gravity_m_s2(slope, phi, motion).unwrap();
    let got_g = batch.gravity_m_s2(&s, &p);
    for (a, b) in [(got_g.x, g.x), (got_g.y, g.y), (got_g.z, g.z)] {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "gravity at slope {slope}, phi {phi}"
        );
    }
    let index = batch.index_at(&s, &p);
    let full = batch.point_at(&s, &p);
    for i in [index, full.index] {
        assert_eq!(
            i.si_roll.to_bits(),
            want.si_roll.to_bits(),
            "si_roll at slope {slope}, phi {phi}"
        );
        assert_eq!(
            i.si_pitch.to_bits(),
            want.si_pitch.to_bits(),
            "si_pitch at slope {slope}, phi {phi}"
        );
        assert_eq!(i.roll_edge, want.roll_edge);
        assert_eq!(i.pitch_edge, want.pitch_edge);
    }
    assert_eq!(
        full.roll_margin_rad.to_bits(),
        want.roll_margin_rad().to_bits()
    );
    assert_eq!(
        full.pitch_margin_rad.to_bits(),
        want.pitch_margin_rad().to_bits()
    );
}

#[test]
fn shipped_vehicles_on_a_dense_grid_match_the_per_point_path() {
    for name in [
        "mazzetto2013-conventional.toml",
        "mazzetto2013-articulated.toml",
    ] {
        let v = shipped(name);
        for radius in [2.5, 5.0, 40.0] {
            let setup = CircleSetup::new(&v, radius).unwrap();
            for motion in [
                Motion::STILL,
                Motion {
                    speed_m_s: 3.0,
                    accel_m_s2: -1.5,
                },
                Motion {
                    speed_m_s: -2.0,
                    accel_m_s2: 0.0,
                },
            ] {
                let batch = CircleBatch::new(&setup, motion).unwrap();
                for si in 0..=45 {
                    // Up to 88 degrees, and one just below 90.
                    let slope = if si == 45 {
                        core::f64::consts::FRAC_PI_2 - 1e-9
                    } else {
                        (si as f64 * 2.0).to_radians()
                    };
                    for pi in 0..=72 {
                        let phi = (pi as f64 * 5.0 - 7.5).to_radians();
                        same_point(&setup, &batch, motion, slope, phi);
                    }
                }
            }
        }
    }
}

#[test]
fn rows_are_the_points() {
    let v = shipped("mazzetto2013-articulated.toml");
    let setup = CircleSetup::new(&v, 5.0).unwrap();
    let batch = CircleBatch::new(&setup, Motion::STILL).unwrap();
    let phis: Vec<PhiAxes> = (0..360)
        .map(|i| PhiAxes::new((i as f64).to_radians()).unwrap())
        .collect();
    let slope = SlopeGravity::new(0.4).unwrap();
    let (mut roll, mut pitch) = (vec![0.0; 360], vec![0.0; 360]);
    batch
        .index_row(&slope, &phis, &mut roll, &mut pitch)
        .unwrap();
    let mut full = vec![batch.point_at(&slope, &phis[0]); 360];
    batch.point_row(&slope, &phis, &mut full).unwrap();
    for (i, phi) in phis.iter().enumerate() {
        let p = batch.point_at(&slope, phi);
        assert_eq!(p, full[i]);
        assert_eq!(roll[i].to_bits(), p.index.si_roll.to_bits());
        assert_eq!(pitch[i].to_bits(), p.index.si_pitch.to_bits());
    }
    assert!(matches!(
        batch.index_row(&slope, &phis, &mut roll[..10], &mut pitch),
        Err(BatchError::Length {
            got: 10,
            expected: 360,
            ..
        })
    ));
}

#[test]
fn jointed_and_sprung_vehicles_are_refused_not_approximated() {
    for name in [
        "examples/conventional-pivot.toml",
        "examples/articulated-oscillating.toml",
    ] {
        let v = shipped(name);
        let file = std::fs::read_to_string(crate::common::workspace().join("vehicles").join(name))
            .unwrap();
        let contacts = tipover::file::parse_vehicle(&file).unwrap().contacts;
        let setup =
            CircleSetup::with_contacts(&v, 5.0, v.steady_turn(5.0).unwrap(), &contacts).unwrap();
        assert_eq!(
            CircleBatch::new(&setup, Motion::STILL),
            Err(BatchError::NotRigid)
        );
    }
}

#[test]
fn bad_slopes_phis_and_motions_are_errors() {
    assert!(SlopeGravity::new(-0.1).is_err());
    assert!(SlopeGravity::new(core::f64::consts::FRAC_PI_2).is_err());
    assert!(SlopeGravity::new(f64::NAN).is_err());
    assert!(PhiAxes::new(f64::INFINITY).is_err());
    let setup = CircleSetup::new(&shipped("mazzetto2013-conventional.toml"), 5.0).unwrap();
    let nan = Motion {
        speed_m_s: f64::NAN,
        accel_m_s2: 0.0,
    };
    assert!(CircleBatch::new(&setup, nan).is_err());
    // v^2 overflows: the per-point path refuses the resulting gravity too.
    let huge = Motion {
        speed_m_s: 1e200,
        accel_m_s2: 0.0,
    };
    assert!(CircleBatch::new(&setup, huge).is_err());
    assert!(setup.evaluate_moving(0.1, 0.0, huge).is_err());
}

#[test]
fn overturn_batch_is_static_overturn() {
    for name in [
        "mazzetto2013-conventional.toml",
        "mazzetto2013-articulated.toml",
    ] {
        let stance = shipped(name).stance_straight();
        let batch = OverturnBatch::new(&stance).unwrap();
        let headings: Vec<f64> = (0..3600)
            .map(|i| (i as f64 * 0.1 - 3.0).to_radians())
            .collect();
        let mut out = vec![batch.at(0.0).unwrap(); headings.len()];
        batch.row(&headings, &mut out).unwrap();
        for (h, o) in headings.iter().zip(&out) {
            let want = static_overturn(&stance, *h).unwrap();
            assert_eq!(o.angle_rad.to_bits(), want.angle_rad.to_bits());
            assert_eq!(o.edge, want.edge);
        }
        assert!(batch.at(f64::NAN).is_err());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Any valid rigid vehicle, radius, motion, slope and position.
    #[test]
    fn any_vehicle_matches_the_per_point_path(
        v in vehicle(false),
        radius_factor in 1.0..20.0f64,
        speed in -10.0..10.0f64,
        accel in -5.0..5.0f64,
        slope in 0.0..1.5f64,
        phi in -10.0..10.0f64,
    ) {
        let min = match v.steady_turn(1e-3) {
            Err(tipover::vehicle::KinematicsError::RadiusBelowMinimum { min_radius_m, .. }) => min_radius_m,
            _ => 1.0,
        };
        let setup = CircleSetup::new(&v, min * 1.0001 * radius_factor).unwrap();
        let motion = Motion { speed_m_s: speed, accel_m_s2: accel };
        let batch = CircleBatch::new(&setup, motion).unwrap();
        // Points the per-point path refuses (gravity lifting the vehicle)
        // are not compared.
        if setup.evaluate_moving(slope, phi, motion).is_ok() {
            same_point(&setup, &batch, motion, slope, phi);
        }
    }
}
