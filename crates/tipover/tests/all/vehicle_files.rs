//! Vehicle-file errors: one test per rule, each asserting that the message
//! names the field (and the line, where the parser knows it).

use tipover::file::{parse_vehicle, FileError};

/// A minimal conventional tractor file (the publication's).
pub const CONVENTIONAL: &str = r#"kind = "conventional"
name = "test"
mass_kg = 950
wheelbase_m = 1.20
max_steer_deg = 45

[cg]
forward_m = 0.80
left_m = 0.0
height_m = 0.60

[front_axle]
track_m = 0.60
tyre_width_m = 0.26

[rear_axle]
track_m = 0.80
tyre_width_m = 0.20
"#;

/// A minimal articulated tractor file (the publication's).
pub const ARTICULATED: &str = r#"kind = "articulated"
name = "test"
max_articulation_deg = 40

[front]
mass_kg = 570
joint_to_axle_m = 0.60
track_m = 0.70
tyre_width_m = 0.20

[front.cg]
forward_m = 0.0
left_m = 0.0
height_m = 0.35

[rear]
mass_kg = 380
joint_to_axle_m = 0.60
track_m = 0.70
tyre_width_m = 0.20

[rear.cg]
forward_m = 0.0
left_m = 0.0
height_m = 0.35
"#;

/// `base` with the first line starting with `key =` (after `section`, if
/// given) replaced by `key = value`.
fn with(base: &str, section: Option<&str>, key: &str, value: &str) -> String {
    let mut in_section = section.is_none();
    let mut done = false;
    base.lines()
        .map(|l| {
            if let Some(s) = section {
                if l.trim() == format!("[{s}]") {
                    in_section = true;
                } else if l.starts_with('[') {
                    in_section = false;
                }
            }
            if in_section && !done && l.starts_with(&format!("{key} =")) {
                done = true;
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn error(text: &str) -> FileError {
    match parse_vehicle(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

/// The error names `field` and the line on which `line_text` stands.
fn assert_names(e: &FileError, field: &str, line_text: Option<&str>, text: &str) {
    let msg = e.to_string();
    assert!(
        msg.contains(field),
        "message does not name `{field}`: {msg}"
    );
    if let Some(lt) = line_text {
        let expected = text.lines().position(|l| l.starts_with(lt)).unwrap() + 1;
        assert_eq!(e.line, Some(expected), "line of `{lt}` in: {msg}");
    }
}

#[test]
fn the_fixtures_are_valid() {
    parse_vehicle(CONVENTIONAL).unwrap();
    parse_vehicle(ARTICULATED).unwrap();
}

#[test]
fn unknown_field_is_named_with_its_line() {
    let text = CONVENTIONAL.replace("track_m = 0.60", "trak_m = 0.60");
    let e = error(&text);
    assert_names(&e, "trak_m", Some("trak_m"), &text);
}

#[test]
fn missing_field_is_named() {
    let text = CONVENTIONAL.replace("height_m = 0.60\n", "");
    let e = error(&text);
    assert_names(&e, "height_m", None, &text);
    assert!(e.to_string().contains("missing"));
}

#[test]
fn missing_or_unknown_kind_is_named() {
    let e = error(&CONVENTIONAL.replace("kind = \"conventional\"\n", ""));
    assert_names(&e, "kind", None, "");
    let text = CONVENTIONAL.replace("\"conventional\"", "\"tricycle\"");
    let e = error(&text);
    assert_names(&e, "kind", Some("kind"), &text);
    assert!(e.to_string().contains("tricycle"));
}

#[test]
fn wrong_type_points_at_the_line() {
    let text = with(CONVENTIONAL, None, "mass_kg", "\"heavy\"");
    let e = error(&text);
    assert_eq!(
        e.line,
        Some(text.lines().position(|l| l.starts_with("mass_kg")).unwrap() + 1)
    );
}

#[test]
fn zero_or_negative_mass() {
    for value in ["0", "-950"] {
        let text = with(CONVENTIONAL, None, "mass_kg", value);
        let e = error(&text);
        assert_names(&e, "mass_kg", Some("mass_kg"), &text);
        assert!(e.to_string().contains("greater than zero"), "{e}");
    }
    let text = with(ARTICULATED, Some("rear"), "mass_kg", "-1");
    let e = error(&text);
    assert_names(&e, "rear.mass_kg", Some("mass_kg = -1"), &text);
}

#[test]
fn zero_or_negative_track() {
    let text = with(CONVENTIONAL, Some("front_axle"), "track_m", "-0.6");
    let e = error(&text);
    assert_names(&e, "front_axle.track_m", Some("track_m = -0.6"), &text);
    let text = with(ARTICULATED, Some("front"), "track_m", "0");
    assert_names(&error(&text), "front.track_m", Some("track_m = 0"), &text);
}

#[test]
fn tyre_as_wide_as_the_track() {
    let text = with(CONVENTIONAL, Some("rear_axle"), "tyre_width_m", "0.80");
    let e = error(&text);
    assert_names(
        &e,
        "rear_axle.tyre_width_m",
        Some("tyre_width_m = 0.80"),
        &text,
    );
    assert!(e.to_string().contains("overlap"));
}

#[test]
fn centre_of_gravity_at_or_below_the_ground() {
    for value in ["0", "-0.2"] {
        let text = with(CONVENTIONAL, Some("cg"), "height_m", value);
        let e = error(&text);
        assert_names(
            &e,
            "cg.height_m",
            Some(&format!("height_m = {value}")),
            &text,
        );
        assert!(e.to_string().contains("above the ground"));
    }
    let text = with(ARTICULATED, Some("front.cg"), "height_m", "0");
    assert_names(
        &error(&text),
        "front.cg.height_m",
        Some("height_m = 0"),
        &text,
    );
}

#[test]
fn centre_of_gravity_outside_the_support() {
    let text = with(CONVENTIONAL, Some("cg"), "forward_m", "1.5");
    let e = error(&text);
    assert_names(&e, "cg.forward_m", Some("forward_m = 1.5"), &text);
    assert!(e.to_string().contains("outside the support polygon"));
}

#[test]
fn steering_limit_outside_0_90() {
    for value in ["0", "90", "95", "-5"] {
        let text = with(CONVENTIONAL, None, "max_steer_deg", value);
        let e = error(&text);
        assert_names(&e, "max_steer_deg", Some("max_steer_deg"), &text);
        assert!(e.to_string().contains("between 0 and 90 degrees"), "{e}");
        assert!(
            e.to_string().contains(&format!("= {value}")),
            "value as written: {e}"
        );
    }
}

#[test]
fn articulation_limit_outside_0_90() {
    for value in ["0", "120"] {
        let text = with(ARTICULATED, None, "max_articulation_deg", value);
        assert_names(
            &error(&text),
            "max_articulation_deg",
            Some("max_articulation_deg"),
            &text,
        );
    }
}

#[test]
fn kingpin_offset_out_of_range() {
    for value in ["-0.01", "0.30"] {
        let text = CONVENTIONAL.replace(
            "tyre_width_m = 0.26",
            &format!("tyre_width_m = 0.26\nkingpin_offset_m = {value}"),
        );
        assert_names(
            &error(&text),
            "front_axle.kingpin_offset_m",
            Some("kingpin_offset_m"),
            &text,
        );
    }
}

#[test]
fn joint_to_axle_must_be_positive() {
    let text = with(ARTICULATED, Some("front"), "joint_to_axle_m", "0");
    assert_names(
        &error(&text),
        "front.joint_to_axle_m",
        Some("joint_to_axle_m = 0"),
        &text,
    );
}

#[test]
fn nan_and_infinity_are_refused() {
    for value in ["nan", "inf"] {
        let text = with(CONVENTIONAL, None, "wheelbase_m", value);
        let e = error(&text);
        assert_names(&e, "wheelbase_m", Some("wheelbase_m"), &text);
        assert!(e.to_string().contains("finite"), "{e}");
    }
}

#[test]
fn integers_are_accepted_for_numbers() {
    let text = with(CONVENTIONAL, None, "wheelbase_m", "2");
    parse_vehicle(&text).unwrap();
}

#[test]
fn every_shipped_vehicle_file_is_valid() {
    let root = crate::common::workspace().join("vehicles");
    let mut n = 0;
    for dir in [root.clone(), root.join("examples")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let text = std::fs::read_to_string(&path).unwrap();
                parse_vehicle(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                n += 1;
            }
        }
    }
    assert!(n >= 4, "found {n} vehicle files");
}

#[test]
fn tyre_stiffness_per_axle() {
    let text = CONVENTIONAL.replace(
        "tyre_width_m = 0.20",
        "tyre_width_m = 0.20\ntyre_stiffness_n_m = 200000",
    );
    let f = parse_vehicle(&text).unwrap();
    // Read from the file as written: exact, within one rounding.
    let same = |a: [Option<f64>; 4], b: f64| {
        a.iter()
            .all(|x| x.is_some_and(|x| (x - b).abs() <= 1e-12 * b))
    };
    assert!(
        same(f.contacts.stiffness_n_m, 2e5),
        "the front axle takes the rear's"
    );
    // Without stiffness the contacts are rigid.
    assert_eq!(
        parse_vehicle(CONVENTIONAL).unwrap().contacts.stiffness_n_m,
        [None; 4]
    );
    let bad = text.replace("200000", "-5");
    let e = error(&bad);
    assert_names(
        &e,
        "rear_axle.tyre_stiffness_n_m",
        Some("tyre_stiffness_n_m"),
        &bad,
    );
}

#[test]
fn wheels_per_axle_with_documented_defaults() {
    use tipover::mechanics::Wheels;
    let f = parse_vehicle(CONVENTIONAL).unwrap();
    assert_eq!(
        (f.contacts.rear, f.contacts.front),
        (Wheels::Braked, Wheels::Rolling)
    );
    let text = CONVENTIONAL.replace(
        "tyre_width_m = 0.20",
        "tyre_width_m = 0.20\nwheels = \"rolling\"",
    );
    assert_eq!(parse_vehicle(&text).unwrap().contacts.rear, Wheels::Rolling);
    let bad = text.replace("\"rolling\"", "\"locked\"");
    let e = error(&bad);
    assert_names(&e, "rear_axle.wheels", Some("wheels"), &bad);
    assert!(e.message.contains("differential"), "{}", e.message);
}
