//! Hostile vehicle files (issue 9, items 8 and 11): ordinary and extreme
//! numbers give an error that names the field, never a panic; lengths, masses
//! and densities outside physical bounds are refused.

use tipover::file::{parse_vehicle, FileError};

use crate::vehicle_files::{ARTICULATED, CONVENTIONAL};

const TANK: &str = "\n[[tank]]\nname = \"sprayer\"\nforward_m = -0.25\nleft_m = 0\nfloor_m = 0.55\nlength_m = 0.5\nwidth_m = 0.7\nheight_m = 0.6\nfill = 0.5\ndensity_kg_m3 = 1000\n";

const MASS: &str =
    "\n[[mass]]\nname = \"ballast\"\nmass_kg = 50\nforward_m = 1.0\nleft_m = 0\nheight_m = 0.5\n";

/// `text` with the line starting `key =` (the first after `[section]` when
/// given) set to `key = value`.
fn set(text: &str, section: Option<&str>, key: &str, value: &str) -> String {
    let mut inside = section.is_none();
    let mut done = false;
    let mut out = String::new();
    for l in text.lines() {
        if let Some(s) = section {
            if l.starts_with('[') {
                inside = l.trim() == format!("[{s}]") || l.trim() == format!("[[{s}]]");
            }
        }
        if inside && !done && l.starts_with(&format!("{key} =")) {
            out.push_str(&format!("{key} = {value}\n"));
            done = true;
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    assert!(done, "no `{key}` in {section:?}");
    out
}

fn refused(text: &str) -> FileError {
    match std::panic::catch_unwind(|| parse_vehicle(text)) {
        Ok(Ok(_)) => panic!("accepted:\n{text}"),
        Ok(Err(e)) => e,
        Err(_) => panic!("parse_vehicle panicked on:\n{text}"),
    }
}

fn names(e: &FileError, field: &str) {
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    assert!(e.to_string().contains(field), "{e}");
    assert!(e.line.is_some(), "no line: {e}");
}

/// Item 8: a mass of 7 kg and a centre of gravity on the edge of the support
/// polygon made the (empty) added-mass list recompute the centre of gravity,
/// rounding moved it out, and the error indexed the empty list.
#[test]
fn a_centre_of_gravity_on_the_edge_without_added_masses_does_not_panic() {
    let text = set(CONVENTIONAL, None, "mass_kg", "7");
    let text = set(&text, Some("cg"), "left_m", "0.4219720619212748");
    let result = std::panic::catch_unwind(|| parse_vehicle(&text));
    let parsed = result.expect("parse_vehicle panicked");
    // The bare vehicle was accepted, so the file is: no added masses change it.
    let f = parsed.unwrap();
    assert_eq!(f.vehicle, f.bare);
    // The same tractor with a tank: the tank's check names the tank, not a panic.
    let with_tank = format!("{text}{TANK}");
    let _ = std::panic::catch_unwind(|| parse_vehicle(&with_tank)).expect("panicked with a tank");
}

/// Item 8, as the fuzzer minimised it.
#[test]
fn subnormal_mass_and_position_are_refused_by_name() {
    let text = set(CONVENTIONAL, None, "mass_kg", "1e-308");
    let text = set(&text, Some("cg"), "forward_m", "1e-308");
    names(&refused(&text), "mass_kg");
}

#[test]
fn masses_below_a_gram_or_above_a_thousand_tonnes_are_refused() {
    for v in ["0.0009", "1e-308", "1000001", "1e308"] {
        let e = refused(&set(CONVENTIONAL, None, "mass_kg", v));
        names(&e, "mass_kg");
        assert!(e.to_string().contains("1000000 kg"), "{e}");
        names(
            &refused(&set(ARTICULATED, Some("front"), "mass_kg", v)),
            "front.mass_kg",
        );
        names(
            &refused(&set(
                &format!("{CONVENTIONAL}{MASS}"),
                Some("mass"),
                "mass_kg",
                v,
            )),
            "mass[0].mass_kg",
        );
    }
    // A gram and a thousand tonnes are accepted where the rest allows.
    parse_vehicle(&set(
        &format!("{CONVENTIONAL}{MASS}"),
        Some("mass"),
        "mass_kg",
        "0.001",
    ))
    .unwrap();
}

#[test]
fn the_total_mass_is_bounded_too() {
    // Two halves of 600 t each: each is allowed, the vehicle is not.
    let text = set(ARTICULATED, Some("front"), "mass_kg", "600000");
    let text = set(&text, Some("rear"), "mass_kg", "600000");
    let e = refused(&text);
    names(&e, "rear.mass_kg");
    assert!(e.to_string().contains("total mass"), "{e}");
    // A full tank of mercury 10 m on a side: 13 534 t.
    let mut text = format!("{CONVENTIONAL}{TANK}");
    for key in ["length_m", "width_m", "height_m"] {
        text = set(&text, Some("tank"), key, "10");
    }
    let text = set(&text, Some("tank"), "fill", "1");
    let text = set(&text, Some("tank"), "density_kg_m3", "13534");
    let e = refused(&text);
    assert!(e.to_string().contains("total mass"), "{e}");
}

/// Item 11: a joint 2.2e-322 m from its axle gave SI 97.78 on level ground.
#[test]
fn subnormal_and_sub_millimetre_lengths_are_refused_by_name() {
    for v in ["2.2e-322", "0.0009"] {
        let e = refused(&set(ARTICULATED, Some("front"), "joint_to_axle_m", v));
        names(&e, "front.joint_to_axle_m");
        assert!(e.to_string().contains("1 mm"), "{e}");
    }
    for (section, key, field) in [
        (None, "wheelbase_m", "wheelbase_m"),
        (Some("cg"), "height_m", "cg.height_m"),
        (Some("front_axle"), "track_m", "front_axle.track_m"),
        (Some("rear_axle"), "tyre_width_m", "rear_axle.tyre_width_m"),
    ] {
        for v in ["1e-308", "0.0005", "101", "1e300"] {
            names(&refused(&set(CONVENTIONAL, section, key, v)), field);
        }
    }
}

/// Item 11: a tank 1e-308 m high made `tilt` take 42 s.
#[test]
fn tank_sizes_and_density_are_bounded() {
    let base = format!("{CONVENTIONAL}{TANK}");
    parse_vehicle(&base).unwrap();
    for (key, v) in [
        ("height_m", "1e-308"),
        ("width_m", "0.0001"),
        ("length_m", "1000"),
        ("floor_m", "1e-308"),
        ("density_kg_m3", "1e-300"),
        ("density_kg_m3", "30000"),
        ("forward_m", "1e6"),
    ] {
        names(
            &refused(&set(&base, Some("tank"), key, v)),
            &format!("tank[0].{key}"),
        );
    }
}

#[test]
fn positions_far_from_the_frame_origin_are_refused() {
    let e = refused(&set(CONVENTIONAL, Some("cg"), "left_m", "1e300"));
    names(&e, "cg.left_m");
    let with_mass = format!("{CONVENTIONAL}{MASS}");
    names(
        &refused(&set(&with_mass, Some("mass"), "forward_m", "-1e200")),
        "mass[0].forward_m",
    );
    names(
        &refused(&set(&with_mass, Some("mass"), "height_m", "1e-320")),
        "mass[0].height_m",
    );
}

#[test]
fn limit_angles_are_bounded_away_from_0_and_90_degrees() {
    for v in ["1e-300", "0.05", "89.95"] {
        let e = refused(&set(CONVENTIONAL, None, "max_steer_deg", v));
        names(&e, "max_steer_deg");
        assert!(e.to_string().contains("0.1 to 89.9 degrees"), "{e}");
    }
    parse_vehicle(&set(CONVENTIONAL, None, "max_steer_deg", "0.1")).unwrap();
}

#[test]
fn tyre_stiffness_is_bounded() {
    let text = CONVENTIONAL.replace(
        "tyre_width_m = 0.20",
        "tyre_width_m = 0.20\ntyre_stiffness_n_m = 200000",
    );
    parse_vehicle(&text).unwrap();
    for v in ["1e-300", "10", "1e300"] {
        let e = refused(&text.replace("200000", v));
        names(&e, "rear_axle.tyre_stiffness_n_m");
    }
}
