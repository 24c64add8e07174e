//! Liquid tanks: the free surface settles perpendicular to the effective
//! gravity; closed form for a box tank and the invariants around it.

use std::f64::consts::FRAC_PI_2;

use glam::DVec3;
use tipover::ground::GroundPlane;
use tipover::measures::evaluator::Evaluator;
use tipover::mechanics::ContactSpec;
use tipover::support::stability::evaluate;
use tipover::vehicle::{AddedMass, Body, CgSpec, TankShape, TankSpec, Vehicle};

use crate::common::{core_tip_rad, shipped};

/// The statics core against a closed form: rigid contacts are stiff
/// penalty springs (a millionth of the vehicle's size under its weight),
/// so indices agree to about 1e-3 percent.
const TOL: f64 = 1e-3;
/// Overturn angles of the core's continuation: its bracket and the penalty
/// contacts, rad (about 0.003 degree).
const ANGLE_TOL: f64 = 5e-5;

fn static_overturn_core(v: &Vehicle, heading_rad: f64) -> f64 {
    core_tip_rad(v, &ContactSpec::braked(), heading_rad)
}

fn sprayer(fill: f64) -> TankSpec {
    TankSpec {
        body: Body::Chassis,
        shape: TankShape::Box,
        at: CgSpec {
            forward_m: 0.5,
            left_m: 0.0,
            height_m: 0.5,
        },
        length_m: 0.6,
        width_m: 0.7,
        height_m: 0.5,
        fill_fraction: fill,
        density_kg_m3: 1000.0,
    }
}

fn tractor_with(fill: f64) -> Vehicle {
    shipped("mazzetto2013-conventional.toml")
        .with_tanks(&[sprayer(fill)])
        .unwrap()
}

/// The same liquid mass frozen at its level-ground position.
fn tractor_frozen(fill: f64) -> Vehicle {
    let t = sprayer(fill);
    let m = AddedMass {
        mass_kg: t.liquid_kg(),
        body: Body::Chassis,
        at: CgSpec {
            forward_m: t.at.forward_m,
            left_m: t.at.left_m,
            height_m: t.at.height_m + fill * t.height_m / 2.0,
        },
    };
    shipped("mazzetto2013-conventional.toml")
        .with_added_masses(&[m])
        .unwrap()
}

#[test]
fn side_slope_closed_form_for_a_box_tank() {
    // On a side slope the surface tilts by the slope across the tank: the
    // liquid's centroid moves b W^2 / (12 c) sideways and rises by
    // b^2 W^2 / (24 c), b = tan(slope) (within the walls: 0.175 of 0.35 m).
    let fill = 0.5;
    let v = tractor_with(fill);
    let st = v.stance_straight();
    let slope = 12f64.to_radians();
    let g = GroundPlane::new(slope, FRAC_PI_2).unwrap().gravity_m_s2();
    let t = sprayer(fill);
    let (w, c, b) = (t.width_m, fill * t.height_m, slope.tan());
    let liquid = DVec3::new(
        t.at.forward_m,
        b * w * w / (12.0 * c),
        t.at.height_m + c / 2.0 + b * b * w * w / (24.0 * c),
    );
    let dry = shipped("mazzetto2013-conventional.toml");
    let dry_cg = dry.stance_straight().cg_m;
    let (md, ml) = (dry.mass_kg(), t.liquid_kg());
    let cg = (dry_cg * md + liquid * ml) / (md + ml);
    let expected = evaluate(&tipover::vehicle::stance::Stance { cg_m: cg, ..st }, g).unwrap();
    let got = Evaluator::new(&v, v.straight(), &ContactSpec::braked())
        .unwrap()
        .evaluate(g)
        .unwrap();
    assert!(
        (got.si_roll - expected.si_roll).abs() < TOL,
        "{} vs {}",
        got.si_roll,
        expected.si_roll
    );
    assert!((got.roll_margin_rad() - expected.roll_margin_rad()).abs() < 1e-5);
}

#[test]
fn a_half_full_tank_is_less_stable_than_the_same_liquid_frozen() {
    let (wet, frozen) = (tractor_with(0.5), tractor_frozen(0.5));
    for heading_deg in [60.0f64, 90.0, 120.0, 180.0, 270.0] {
        let h = heading_deg.to_radians();
        let a = static_overturn_core(&wet, h);
        let b = static_overturn_core(&frozen, h);
        assert!(a < b, "heading {heading_deg}: sloshing {a} vs frozen {b}");
    }
}

#[test]
fn a_full_or_an_empty_tank_does_not_slosh() {
    for fill in [0.0, 1.0] {
        let frozen = if fill > 0.0 {
            tractor_frozen(fill)
        } else {
            shipped("mazzetto2013-conventional.toml")
        };
        let wet = tractor_with(fill);
        let h = FRAC_PI_2;
        let a = static_overturn_core(&wet, h);
        let b = static_overturn_core(&frozen, h);
        assert!((a - b).abs() < ANGLE_TOL, "fill {fill}: {a} vs {b}");
    }
    assert_eq!(
        shipped("mazzetto2013-conventional.toml")
            .with_tanks(&[])
            .unwrap(),
        shipped("mazzetto2013-conventional.toml")
    );
}

#[test]
fn level_ground_is_100_with_liquid() {
    let v = tractor_with(0.4);
    let r = Evaluator::new(&v, v.straight(), &ContactSpec::braked())
        .unwrap()
        .evaluate(GroundPlane::level().gravity_m_s2())
        .unwrap();
    assert!((r.si_roll - 100.0).abs() < TOL && (r.si_pitch - 100.0).abs() < TOL);
    assert!((v.mass_kg() - (950.0 + 0.4 * 0.6 * 0.7 * 0.5 * 1000.0)).abs() < 1e-9);
}

#[test]
fn bad_tanks_are_refused() {
    let v = shipped("mazzetto2013-conventional.toml");
    let e = v
        .with_tanks(&[TankSpec {
            fill_fraction: 1.2,
            ..sprayer(0.5)
        }])
        .unwrap_err();
    assert_eq!(e.error.field, "fill_fraction");
    let e = v
        .with_tanks(&[TankSpec {
            width_m: -1.0,
            ..sprayer(0.5)
        }])
        .unwrap_err();
    assert_eq!(e.error.field, "width_m");
    let e = v
        .with_tanks(&[TankSpec {
            body: Body::Front,
            ..sprayer(0.5)
        }])
        .unwrap_err();
    assert_eq!(e.error.field, "body");
    let e = v.with_tanks(&[sprayer(0.5); 5]).unwrap_err();
    assert!(e.to_string().contains("at most 4"));
}

#[test]
fn tanks_in_a_vehicle_file() {
    let base = std::fs::read_to_string(
        crate::common::workspace().join("vehicles/mazzetto2013-conventional.toml"),
    )
    .unwrap();
    let text = format!("{base}\n[[tank]]\nname = \"sprayer\"\nforward_m = 0.5\nleft_m = 0\nfloor_m = 0.5\nlength_m = 0.6\nwidth_m = 0.7\nheight_m = 0.5\nfill = 0.5\ndensity_kg_m3 = 1000\n");
    let f = tipover::file::parse_vehicle(&text).unwrap();
    assert_eq!(f.vehicle, tractor_with(0.5));
    let bad = text.replace("fill = 0.5", "fill = 1.5");
    let e = tipover::file::parse_vehicle(&bad).unwrap_err().to_string();
    assert!(e.contains("tank[0].fill") && e.contains("sprayer"), "{e}");
}

#[test]
fn a_horizontal_cylinder_sprayer_tank() {
    let cyl = TankSpec {
        shape: TankShape::HorizontalCylinder,
        width_m: 0.6,
        height_m: 0.6,
        ..sprayer(0.5)
    };
    let v = shipped("mazzetto2013-conventional.toml")
        .with_tanks(&[cyl])
        .unwrap();
    let liquid = 1000.0 * 0.5 * std::f64::consts::PI * 0.09 * 0.6;
    assert!((v.mass_kg() - 950.0 - liquid).abs() < 1e-9);
    // Sloshing lowers the side-slope overturn angle against the frozen liquid.
    let frozen_at = CgSpec {
        forward_m: 0.5,
        left_m: 0.0,
        height_m: 0.5 + 0.3 - 4.0 * 0.3 / (3.0 * std::f64::consts::PI),
    };
    let frozen = shipped("mazzetto2013-conventional.toml")
        .with_added_masses(&[AddedMass {
            mass_kg: liquid,
            body: Body::Chassis,
            at: frozen_at,
        }])
        .unwrap();
    let a = static_overturn_core(&v, FRAC_PI_2);
    let b = static_overturn_core(&frozen, FRAC_PI_2);
    assert!(a < b, "{a} vs {b}");
    // Level ground: the same as frozen, to the quadrature's accuracy.
    let level = GroundPlane::level().gravity_m_s2();
    let r = Evaluator::new(&v, v.straight(), &ContactSpec::braked())
        .unwrap()
        .evaluate(level)
        .unwrap();
    assert!((r.si_roll - 100.0).abs() < TOL);
    let bad = TankSpec {
        width_m: 0.5,
        ..cyl
    };
    assert_eq!(
        shipped("mazzetto2013-conventional.toml")
            .with_tanks(&[bad])
            .unwrap_err()
            .error
            .field,
        "width_m"
    );
    // From a file.
    let base = std::fs::read_to_string(
        crate::common::workspace().join("vehicles/mazzetto2013-conventional.toml"),
    )
    .unwrap();
    let text = format!("{base}\n[[tank]]\nname = \"drum\"\nshape = \"cylinder\"\nforward_m = 0.5\nleft_m = 0\nfloor_m = 0.5\nlength_m = 0.6\ndiameter_m = 0.6\nfill = 0.5\ndensity_kg_m3 = 1000\n");
    assert_eq!(tipover::file::parse_vehicle(&text).unwrap().vehicle, v);
    let e = tipover::file::parse_vehicle(&text.replace("\"cylinder\"", "\"sphere\""))
        .unwrap_err()
        .to_string();
    assert!(e.contains("tank[0].shape"), "{e}");
}

/// A full tank cannot slosh: on the front half of an articulated tractor
/// with an oscillating joint it is the same as the same mass fixed there as
/// a `[[mass]]` (the fourth reproducer: it was counted with the
/// rear half and differed by up to 9.3 degrees).
#[test]
fn a_full_tank_on_the_front_half_is_a_mass_on_the_front_half() {
    let base = shipped("examples/articulated-oscillating.toml");
    let tank = TankSpec {
        body: Body::Front,
        shape: TankShape::Box,
        at: CgSpec {
            forward_m: 0.2,
            left_m: 0.0,
            height_m: 0.6,
        },
        length_m: 0.4,
        width_m: 0.5,
        height_m: 0.4,
        fill_fraction: 1.0,
        density_kg_m3: 1000.0,
    };
    let wet = base.with_tanks(&[tank]).unwrap();
    let fixed = base
        .with_added_masses(&[AddedMass {
            mass_kg: tank.liquid_kg(),
            body: Body::Front,
            at: CgSpec {
                forward_m: 0.2,
                left_m: 0.0,
                height_m: 0.6 + 0.2,
            },
        }])
        .unwrap();
    let contacts = ContactSpec::defaults(&base);
    // The equilibrium, loads and indices at a few tilts and headings.
    let ew = Evaluator::new(&wet, wet.straight(), &contacts).unwrap();
    let ef = Evaluator::new(&fixed, fixed.straight(), &contacts).unwrap();
    for (heading_deg, tilt_deg) in [
        (45.0f64, 30.0f64),
        (90.0, 35.0),
        (135.0, 30.0),
        (200.0, 25.0),
    ] {
        let g = tipover::scenarios::tilt::tilted_gravity(glam::DVec2::X, heading_deg.to_radians())(
            tilt_deg.to_radians(),
        );
        let (a, b) = (ew.wheel_loads(g).unwrap(), ef.wheel_loads(g).unwrap());
        for i in 0..4 {
            assert!(
                (a.normal_n[i] - b.normal_n[i]).abs() < 1e-3 * wet.mass_kg() * 9.80665,
                "heading {heading_deg} tilt {tilt_deg} tyre {i}: tank {} vs mass {}",
                a.normal_n[i],
                b.normal_n[i]
            );
        }
        let (sa, sb) = (ew.evaluate(g).unwrap(), ef.evaluate(g).unwrap());
        assert!(
            (sa.si_roll - sb.si_roll).abs() < 1e-2,
            "{} vs {}",
            sa.si_roll,
            sb.si_roll
        );
    }
    // And the overturn angle where the front half goes over first.
    for heading_deg in [135.0f64, 180.0] {
        let h = heading_deg.to_radians();
        let a = core_tip_rad(&wet, &contacts, h);
        let b = core_tip_rad(&fixed, &contacts, h);

        assert!(
            (a - b).abs() < ANGLE_TOL,
            "heading {heading_deg}: tank {} vs mass {}",
            a.to_degrees(),
            b.to_degrees()
        );
    }
}
