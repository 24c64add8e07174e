//! Vehicle files (TOML), feature `file`: one vehicle a file, `kind =
//! "conventional"` or `kind = "articulated"`, lengths in metres, masses in
//! kilograms, angles in degrees. The format is documented field by field in
//! `vehicles/README.md`.
//!
//! Parsing gives a checked [`Vehicle`] or a [`FileError`] that names the
//! field, the line where it is known and what is wrong. This module reads no
//! file: it takes the text.

mod dynamics;

pub use dynamics::{parse_dynamics, DynamicsFile, DEFAULT_FRICTION, DEFAULT_FRICTION_EPS_M_S};

use core::ops::Range;
use std::string::{String, ToString};

use serde::Deserialize;
use toml::Spanned;

use crate::checks::VehicleData;
use crate::mechanics::{ContactSpec, TyreContact, Wheels};

mod check_table;
pub use check_table::parse_check_data;

use crate::vehicle::{
    AddedMass, AddedMassError, ArticulatedSpec, AxleSpec, Body, CgSpec, ConventionalSpec,
    FrontAxleSpec, HalfSpec, PivotSpec, TankShape, TankSpec, Vehicle, VehicleError,
    MAX_TYRE_STIFFNESS_N_M, MIN_TYRE_STIFFNESS_N_M,
};

/// A vehicle read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleFile {
    /// The `name` field.
    pub name: String,
    /// The optional `source` field: where the numbers come from.
    pub source: Option<String>,
    /// The checked vehicle, its added masses included in the bodies' masses
    /// and centres of gravity.
    pub vehicle: Vehicle,
    /// The vehicle as described before the added masses.
    pub bare: Vehicle,
    /// The `[[mass]]` entries, in file order.
    pub added_masses: Vec<NamedMass>,
    /// The `[[tank]]` entries, in file order.
    pub tanks: Vec<NamedTank>,
    /// How the tyres meet the ground: each axle's `wheels` (braked,
    /// rolling, differential; defaults by kind) and the tyres' radial
    /// stiffness (rigid when the file gives none).
    pub contacts: ContactSpec,
    /// The `[check]` table: what the test-station procedures need.
    pub check: VehicleData,
}

/// A tank with its name from the file.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedTank {
    /// The `name` field.
    pub name: String,
    /// The tank.
    pub tank: TankSpec,
}

/// An added mass with its name from the file.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMass {
    /// The `name` field.
    pub name: String,
    /// The mass.
    pub mass: AddedMass,
}

/// What is wrong with a vehicle file, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileError {
    /// Line, from 1, where known.
    pub line: Option<usize>,
    /// Column, from 1, where known.
    pub column: Option<usize>,
    /// Field path (`front_axle.track_m`) where known.
    pub field: Option<String>,
    /// What is wrong, for a person.
    pub message: String,
    /// The text of the line, where known.
    pub source_line: Option<String>,
}

impl core::fmt::Display for FileError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "line {l}, column {c}: ")?,
            (Some(l), None) => write!(f, "line {l}: ")?,
            _ => {}
        }
        f.write_str(&self.message)?;
        if let (Some(l), Some(text)) = (self.line, &self.source_line) {
            write!(f, "\n  {l:>4} | {text}")?;
        }
        Ok(())
    }
}

impl std::error::Error for FileError {}

/// Read a vehicle from the text of a vehicle file.
pub fn parse_vehicle(text: &str) -> Result<VehicleFile, FileError> {
    #[derive(Deserialize)]
    struct KindOnly {
        kind: Option<Spanned<String>>,
    }
    let kind: KindOnly = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
    let Some(kind) = kind.kind else {
        return Err(FileError {
            line: None,
            column: None,
            field: Some("kind".into()),
            message: "missing field `kind`: it must be \"conventional\" or \"articulated\"".into(),
            source_line: None,
        });
    };
    match kind.get_ref().as_str() {
        "conventional" => {
            let f: ConventionalFile = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
            let bare = Vehicle::conventional(f.spec())
                .map_err(|e| vehicle_error(text, &e, f.span_of(e.field)))?;
            let stiffness = tyre_stiffness(
                text,
                [
                    (
                        "rear_axle.tyre_stiffness_n_m",
                        f.rear_axle.tyre_stiffness_n_m.as_ref(),
                    ),
                    (
                        "front_axle.tyre_stiffness_n_m",
                        f.front_axle.tyre_stiffness_n_m.as_ref(),
                    ),
                ],
            )?;
            let defaults = ContactSpec::defaults(&bare);
            let contacts = ContactSpec {
                rear: wheels(
                    text,
                    "rear_axle.wheels",
                    f.rear_axle.wheels.as_ref(),
                    defaults.rear,
                )?,
                front: wheels(
                    text,
                    "front_axle.wheels",
                    f.front_axle.wheels.as_ref(),
                    defaults.front,
                )?,
                stiffness_n_m: stiffness,
                tyre_contact: [
                    tyre_contact(
                        text,
                        "rear_axle.tyre_contact",
                        f.rear_axle.tyre_contact.as_ref(),
                    )?,
                    tyre_contact(
                        text,
                        "front_axle.tyre_contact",
                        f.front_axle.tyre_contact.as_ref(),
                    )?,
                ],
            };
            finish(text, f.name, f.source, bare, &f.mass, &f.tank, contacts)
        }
        "articulated" => {
            let f: ArticulatedFile = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
            let bare = Vehicle::articulated(f.spec())
                .map_err(|e| vehicle_error(text, &e, f.span_of(e.field)))?;
            let stiffness = tyre_stiffness(
                text,
                [
                    (
                        "rear.tyre_stiffness_n_m",
                        f.rear.tyre_stiffness_n_m.as_ref(),
                    ),
                    (
                        "front.tyre_stiffness_n_m",
                        f.front.tyre_stiffness_n_m.as_ref(),
                    ),
                ],
            )?;
            let defaults = ContactSpec::defaults(&bare);
            let contacts = ContactSpec {
                rear: wheels(text, "rear.wheels", f.rear.wheels.as_ref(), defaults.rear)?,
                front: wheels(
                    text,
                    "front.wheels",
                    f.front.wheels.as_ref(),
                    defaults.front,
                )?,
                stiffness_n_m: stiffness,
                tyre_contact: [
                    tyre_contact(text, "rear.tyre_contact", f.rear.tyre_contact.as_ref())?,
                    tyre_contact(text, "front.tyre_contact", f.front.tyre_contact.as_ref())?,
                ],
            };
            finish(text, f.name, f.source, bare, &f.mass, &f.tank, contacts)
        }
        other => Err(located(
            text,
            Some(kind.span()),
            Some("kind"),
            format!("`kind` = \"{other}\": it must be \"conventional\" or \"articulated\""),
        )),
    }
}

/// Add the `[[mass]]` entries to a checked bare vehicle.
fn finish(
    text: &str,
    name: String,
    source: Option<String>,
    bare: Vehicle,
    masses: &[MassFile],
    tanks: &[TankFile],
    contacts: ContactSpec,
) -> Result<VehicleFile, FileError> {
    let mut added = Vec::with_capacity(masses.len());
    for (i, m) in masses.iter().enumerate() {
        let body = body_of(text, &bare, "mass", i, m.body.as_ref(), m.mass_kg.span())?;
        added.push(NamedMass {
            name: m.name.clone(),
            mass: AddedMass {
                mass_kg: *m.mass_kg.get_ref(),
                body,
                at: CgSpec {
                    forward_m: *m.forward_m.get_ref(),
                    left_m: *m.left_m.get_ref(),
                    height_m: *m.height_m.get_ref(),
                },
            },
        });
    }
    let list: Vec<AddedMass> = added.iter().map(|n| n.mass).collect();
    let with_masses = bare.with_added_masses(&list).map_err(|e: AddedMassError| {
        // An error always names an entry of a non-empty list; should one
        // ever not, it is still an error about the vehicle, never a panic.
        let Some(m) = masses.get(e.index) else {
            return located(text, None, Some(e.error.field), e.to_string());
        };
        let key = e.error.field.trim_start_matches("at.");
        let span = match key {
            "mass_kg" => Some(m.mass_kg.span()),
            "forward_m" => Some(m.forward_m.span()),
            "left_m" => Some(m.left_m.span()),
            "height_m" => Some(m.height_m.span()),
            "body" => m.body.as_ref().map(|b| b.span()).or(Some(m.mass_kg.span())),
            _ => None,
        };
        entry_error(text, "mass", e.index, key, span, &m.name, &e)
    })?;
    let mut named_tanks = Vec::with_capacity(tanks.len());
    for (i, t) in tanks.iter().enumerate() {
        let body = body_of(text, &bare, "tank", i, t.body.as_ref(), t.length_m.span())?;
        named_tanks.push(NamedTank {
            name: t.name.clone(),
            tank: TankSpec {
                body,
                shape: match t.shape.as_deref() {
                    None | Some("box") => TankShape::Box,
                    Some("cylinder") => TankShape::HorizontalCylinder,
                    Some(other) => {
                        return Err(located(
                            text,
                            Some(t.length_m.span()),
                            Some(&format!("tank[{i}].shape")),
                            format!(
                            "`tank[{i}].shape` = \"{other}\": it must be \"box\" or \"cylinder\""
                        ),
                        ))
                    }
                },
                at: CgSpec {
                    forward_m: *t.forward_m.get_ref(),
                    left_m: *t.left_m.get_ref(),
                    height_m: *t.floor_m.get_ref(),
                },
                length_m: *t.length_m.get_ref(),
                width_m: t
                    .width_m
                    .as_ref()
                    .or(t.diameter_m.as_ref())
                    .map_or(f64::NAN, |v| *v.get_ref()),
                height_m: t
                    .height_m
                    .as_ref()
                    .or(t.diameter_m.as_ref())
                    .map_or(f64::NAN, |v| *v.get_ref()),
                fill_fraction: *t.fill.get_ref(),
                density_kg_m3: *t.density_kg_m3.get_ref(),
            },
        });
    }
    let specs: Vec<TankSpec> = named_tanks.iter().map(|n| n.tank).collect();
    let vehicle = with_masses
        .with_tanks(&specs)
        .map_err(|e: AddedMassError| {
            let index = e.index.min(tanks.len().saturating_sub(1));
            let Some(t) = tanks.get(index) else {
                return located(text, None, Some(e.error.field), e.to_string());
            };
            let key = match e.error.field {
                "at.forward_m" => "forward_m",
                "at.left_m" => "left_m",
                "at.height_m" => "floor_m",
                "fill_fraction" => "fill",
                other => other,
            };
            let span = match key {
                "forward_m" => Some(t.forward_m.span()),
                "left_m" => Some(t.left_m.span()),
                "floor_m" => Some(t.floor_m.span()),
                "length_m" => Some(t.length_m.span()),
                "width_m" => t
                    .width_m
                    .as_ref()
                    .or(t.diameter_m.as_ref())
                    .map(|v| v.span()),
                "height_m" => t
                    .height_m
                    .as_ref()
                    .or(t.diameter_m.as_ref())
                    .map(|v| v.span()),
                "fill" => Some(t.fill.span()),
                "density_kg_m3" => Some(t.density_kg_m3.span()),
                _ => t
                    .body
                    .as_ref()
                    .map(|b| b.span())
                    .or(Some(t.length_m.span())),
            };
            entry_error(text, "tank", index, key, span, &t.name, &e)
        })?;
    Ok(VehicleFile {
        name,
        source,
        vehicle,
        bare,
        added_masses: added,
        tanks: named_tanks,
        contacts,
        check: parse_check_data(text)?,
    })
}

/// An axle's `wheels` field: `"braked"`, `"rolling"` or `"differential"`.
fn wheels(
    text: &str,
    field: &str,
    value: Option<&Spanned<String>>,
    default: Wheels,
) -> Result<Wheels, FileError> {
    let Some(v) = value else {
        return Ok(default);
    };
    match v.get_ref().as_str() {
        "braked" => Ok(Wheels::Braked),
        "rolling" => Ok(Wheels::Rolling),
        "differential" => Ok(Wheels::Differential),
        other => Err(located(
            text,
            Some(v.span()),
            Some(field),
            format!(
                "`{field}` = \"{other}\": it must be \"braked\", \"rolling\" or \"differential\""
            ),
        )),
    }
}

/// An axle's `tyre_contact` field: `"bed"` (the default) or `"ends"`.
fn tyre_contact(
    text: &str,
    field: &str,
    value: Option<&Spanned<String>>,
) -> Result<TyreContact, FileError> {
    let Some(v) = value else {
        return Ok(TyreContact::Bed);
    };
    match v.get_ref().as_str() {
        "bed" => Ok(TyreContact::Bed),
        "ends" => Ok(TyreContact::Ends),
        other => Err(located(
            text,
            Some(v.span()),
            Some(field),
            format!("`{field}` = \"{other}\": it must be \"bed\" or \"ends\""),
        )),
    }
}

/// Tyre radial stiffness per wheel (rear left, rear right, front left,
/// front right), N/m, from the optional per-axle fields: an axle without one
/// takes the other's; with neither, the contacts are rigid.
fn tyre_stiffness(
    text: &str,
    axles: [(&str, Option<&Num>); 2],
) -> Result<[Option<f64>; 4], FileError> {
    let mut k = [None, None];
    for (slot, (field, value)) in k.iter_mut().zip(axles) {
        if let Some(v) = value {
            let x = *v.get_ref();
            if !(x.is_finite() && x > 0.0) {
                let shown = text.get(v.span()).unwrap_or("");
                return Err(located(
                    text,
                    Some(v.span()),
                    Some(field),
                    format!("`{field}` = {shown}: must be greater than zero"),
                ));
            }
            if !(MIN_TYRE_STIFFNESS_N_M..=MAX_TYRE_STIFFNESS_N_M).contains(&x) {
                let shown = text.get(v.span()).unwrap_or("");
                return Err(located(
                    text,
                    Some(v.span()),
                    Some(field),
                    format!("`{field}` = {shown}: must be at least {MIN_TYRE_STIFFNESS_N_M} N/m and at most {MAX_TYRE_STIFFNESS_N_M} N/m"),
                ));
            }
            *slot = Some(x);
        }
    }
    let (rear, front) = match k {
        [Some(r), Some(f)] => (Some(r), Some(f)),
        [Some(r), None] => (Some(r), Some(r)),
        [None, Some(f)] => (Some(f), Some(f)),
        [None, None] => (None, None),
    };
    Ok([rear, rear, front, front])
}

/// The body an entry of a `[[mass]]` or `[[tank]]` list is fixed to.
fn body_of(
    text: &str,
    bare: &Vehicle,
    list: &str,
    i: usize,
    body: Option<&Spanned<String>>,
    near: Range<usize>,
) -> Result<Body, FileError> {
    let field = format!("{list}[{i}].body");
    match body.map(|b| b.get_ref().as_str()) {
        None => match bare {
            Vehicle::Conventional(_) => Ok(Body::Chassis),
            Vehicle::Articulated(_) => Err(located(
                text,
                Some(near),
                Some(&field),
                format!("`{field}` is missing: on an articulated tractor it must say `body = \"front\"` or `body = \"rear\"`"),
            )),
        },
        Some("chassis") => Ok(Body::Chassis),
        Some("front") => Ok(Body::Front),
        Some("rear") => Ok(Body::Rear),
        Some(other) => Err(located(
            text,
            body.map(|b| b.span()),
            Some(&field),
            format!("`{field}` = \"{other}\": it must be \"chassis\", \"front\" or \"rear\""),
        )),
    }
}

/// An error in entry `index` of a `[[mass]]` or `[[tank]]` list.
fn entry_error(
    text: &str,
    list: &str,
    index: usize,
    key: &str,
    span: Option<Range<usize>>,
    name: &str,
    e: &AddedMassError,
) -> FileError {
    let field = format!("{list}[{index}].{key}");
    let value = span
        .clone()
        .and_then(|s| text.get(s))
        .map(str::to_string)
        .unwrap_or_default();
    let shown = if value.is_empty() {
        String::new()
    } else {
        format!(" = {value}")
    };
    located(
        text,
        span,
        Some(&field),
        format!("`{field}`{shown} (\"{name}\"): {}", e.error.problem),
    )
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TankFile {
    name: String,
    body: Option<Spanned<String>>,
    shape: Option<String>,
    forward_m: Num,
    left_m: Num,
    floor_m: Num,
    length_m: Num,
    width_m: Option<Num>,
    height_m: Option<Num>,
    diameter_m: Option<Num>,
    fill: Num,
    density_kg_m3: Num,
}

type Num = Spanned<f64>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MassFile {
    name: String,
    mass_kg: Num,
    body: Option<Spanned<String>>,
    forward_m: Num,
    left_m: Num,
    height_m: Num,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CgFile {
    forward_m: Num,
    left_m: Num,
    height_m: Num,
}

impl CgFile {
    fn spec(&self) -> CgSpec {
        CgSpec {
            forward_m: *self.forward_m.get_ref(),
            left_m: *self.left_m.get_ref(),
            height_m: *self.height_m.get_ref(),
        }
    }
    fn span_of(&self, field: &str) -> Option<Range<usize>> {
        Some(match field {
            "forward_m" => self.forward_m.span(),
            "left_m" => self.left_m.span(),
            "height_m" => self.height_m.span(),
            _ => return None,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxleFile {
    track_m: Num,
    tyre_width_m: Num,
    kingpin_offset_m: Option<Num>,
    pivot: Option<PivotFile>,
    tyre_stiffness_n_m: Option<Num>,
    wheels: Option<Spanned<String>>,
    tyre_contact: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PivotFile {
    height_m: Num,
    stop_deg: Option<Num>,
}

impl PivotFile {
    fn spec(&self) -> PivotSpec {
        PivotSpec {
            height_m: *self.height_m.get_ref(),
            stop_rad: self.stop_deg.as_ref().map(|d| d.get_ref().to_radians()),
        }
    }
}

impl AxleFile {
    fn span_of(&self, field: &str) -> Option<Range<usize>> {
        Some(match field {
            "track_m" => self.track_m.span(),
            "tyre_width_m" => self.tyre_width_m.span(),
            "kingpin_offset_m" => self.kingpin_offset_m.as_ref()?.span(),
            "pivot.height_m" => self.pivot.as_ref()?.height_m.span(),
            "pivot.stop_rad" => self.pivot.as_ref()?.stop_deg.as_ref()?.span(),
            _ => return None,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConventionalFile {
    #[allow(dead_code)]
    kind: String,
    /// Read by `check_table`.
    #[allow(dead_code)]
    check: Option<toml::Table>,
    name: String,
    source: Option<String>,
    mass_kg: Num,
    wheelbase_m: Num,
    max_steer_deg: Num,
    cg: CgFile,
    front_axle: AxleFile,
    rear_axle: RearAxleFile,
    #[serde(default)]
    mass: Vec<MassFile>,
    #[serde(default)]
    tank: Vec<TankFile>,
    /// Read by [`parse_dynamics`].
    #[allow(dead_code)]
    dynamics: Option<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RearAxleFile {
    track_m: Num,
    tyre_width_m: Num,
    tyre_stiffness_n_m: Option<Num>,
    wheels: Option<Spanned<String>>,
    tyre_contact: Option<Spanned<String>>,
}

impl ConventionalFile {
    fn spec(&self) -> ConventionalSpec {
        ConventionalSpec {
            mass_kg: *self.mass_kg.get_ref(),
            wheelbase_m: *self.wheelbase_m.get_ref(),
            max_steer_rad: self.max_steer_deg.get_ref().to_radians(),
            cg: self.cg.spec(),
            front_axle: FrontAxleSpec {
                track_m: *self.front_axle.track_m.get_ref(),
                tyre_width_m: *self.front_axle.tyre_width_m.get_ref(),
                kingpin_offset_m: self
                    .front_axle
                    .kingpin_offset_m
                    .as_ref()
                    .map_or(0.0, |v| *v.get_ref()),
                pivot: self.front_axle.pivot.as_ref().map(PivotFile::spec),
            },
            rear_axle: AxleSpec {
                track_m: *self.rear_axle.track_m.get_ref(),
                tyre_width_m: *self.rear_axle.tyre_width_m.get_ref(),
            },
        }
    }

    fn span_of(&self, field: &str) -> Option<Range<usize>> {
        let (head, rest) = field.split_once('.').unwrap_or((field, ""));
        match head {
            "mass_kg" => Some(self.mass_kg.span()),
            "wheelbase_m" => Some(self.wheelbase_m.span()),
            "max_steer_rad" => Some(self.max_steer_deg.span()),
            "cg" => self.cg.span_of(rest),
            "front_axle" => self.front_axle.span_of(rest),
            "rear_axle" => match rest {
                "track_m" => Some(self.rear_axle.track_m.span()),
                "tyre_width_m" => Some(self.rear_axle.tyre_width_m.span()),
                _ => None,
            },
            _ => None,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HalfFile {
    mass_kg: Num,
    joint_to_axle_m: Num,
    track_m: Num,
    tyre_width_m: Num,
    tyre_stiffness_n_m: Option<Num>,
    wheels: Option<Spanned<String>>,
    tyre_contact: Option<Spanned<String>>,
    cg: CgFile,
}

impl HalfFile {
    fn spec(&self) -> HalfSpec {
        HalfSpec {
            mass_kg: *self.mass_kg.get_ref(),
            joint_to_axle_m: *self.joint_to_axle_m.get_ref(),
            track_m: *self.track_m.get_ref(),
            tyre_width_m: *self.tyre_width_m.get_ref(),
            cg: self.cg.spec(),
        }
    }
    fn span_of(&self, field: &str) -> Option<Range<usize>> {
        let (head, rest) = field.split_once('.').unwrap_or((field, ""));
        Some(match head {
            "mass_kg" => self.mass_kg.span(),
            "joint_to_axle_m" => self.joint_to_axle_m.span(),
            "track_m" => self.track_m.span(),
            "tyre_width_m" => self.tyre_width_m.span(),
            "cg" => return self.cg.span_of(rest),
            _ => return None,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArticulatedFile {
    #[allow(dead_code)]
    kind: String,
    /// Read by `check_table`.
    #[allow(dead_code)]
    check: Option<toml::Table>,
    name: String,
    source: Option<String>,
    max_articulation_deg: Num,
    roll_joint: Option<PivotFile>,
    front: HalfFile,
    rear: HalfFile,
    #[serde(default)]
    mass: Vec<MassFile>,
    #[serde(default)]
    tank: Vec<TankFile>,
    /// Read by [`parse_dynamics`].
    #[allow(dead_code)]
    dynamics: Option<toml::Value>,
}

impl ArticulatedFile {
    fn spec(&self) -> ArticulatedSpec {
        ArticulatedSpec {
            front: self.front.spec(),
            rear: self.rear.spec(),
            max_articulation_rad: self.max_articulation_deg.get_ref().to_radians(),
            roll_joint: self.roll_joint.as_ref().map(PivotFile::spec),
        }
    }
    fn span_of(&self, field: &str) -> Option<Range<usize>> {
        let (head, rest) = field.split_once('.').unwrap_or((field, ""));
        match head {
            "max_articulation_rad" => Some(self.max_articulation_deg.span()),
            "roll_joint" => match rest {
                "height_m" => Some(self.roll_joint.as_ref()?.height_m.span()),
                "stop_rad" => Some(self.roll_joint.as_ref()?.stop_deg.as_ref()?.span()),
                _ => None,
            },
            "front" => self.front.span_of(rest),
            "rear" => self.rear.span_of(rest),
            _ => None,
        }
    }
}

/// The file's name for a spec field: angles are in degrees there.
fn file_field(spec_field: &str) -> String {
    match spec_field.strip_suffix("_rad") {
        Some(stem) => format!("{stem}_deg"),
        None => spec_field.to_string(),
    }
}

fn vehicle_error(text: &str, e: &VehicleError, span: Option<Range<usize>>) -> FileError {
    let field = file_field(e.field);
    let value = span
        .clone()
        .and_then(|s| text.get(s))
        .map(str::to_string)
        .unwrap_or_else(|| e.value.to_string());
    located(
        text,
        span,
        Some(&field),
        format!("`{field}` = {value}: {}", e.problem),
    )
}

fn toml_error(text: &str, e: &toml::de::Error) -> FileError {
    located(text, e.span(), None, e.message().trim_end().to_string())
}

fn located(
    text: &str,
    span: Option<Range<usize>>,
    field: Option<&str>,
    message: String,
) -> FileError {
    let (line, column, source_line) = match span {
        Some(s) if s.start <= text.len() => {
            let before = &text[..s.start];
            let line = before.matches('\n').count() + 1;
            let line_start = before.rfind('\n').map_or(0, |i| i + 1);
            let column = before[line_start..].chars().count() + 1;
            let line_text = text[line_start..].lines().next().unwrap_or("").to_string();
            (Some(line), Some(column), Some(line_text))
        }
        _ => (None, None, None),
    };
    FileError {
        line,
        column,
        field: field.map(str::to_string),
        message,
        source_line,
    }
}
