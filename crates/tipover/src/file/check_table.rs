//! The `[check]` table of a vehicle file: what the test-station procedures
//! ([`crate::checks`]) need beyond the vehicle's geometry and masses
//! (permitted loads, tyre capacities and heights, the roll inertia, the
//! protective structure's and the bonnet's points of impact). Every field
//! is optional; a procedure that needs a missing one names it.

use serde::Deserialize;
use toml::Spanned;

use super::{located, toml_error, FileError};
use crate::checks::{ImpactPoint, VehicleData};

type Num = Spanned<f64>;

#[derive(Deserialize)]
struct Outer {
    check: Option<CheckFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckFile {
    permitted_front_axle_kg: Option<Num>,
    permitted_rear_axle_kg: Option<Num>,
    permitted_total_kg: Option<Num>,
    front_tyre_capacity_kg: Option<Num>,
    rear_tyre_capacity_kg: Option<Num>,
    roll_inertia_kg_m2: Option<Num>,
    front_tyre_height_m: Option<Num>,
    rear_tyre_height_m: Option<Num>,
    structure: Option<PointFile>,
    bonnet: Option<PointFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointFile {
    height_m: Num,
    width_m: Num,
    forward_m: Num,
}

/// A value's bounds: (least, largest, unit).
type Bounds = (f64, f64, &'static str);

const MASS: Bounds = (1.0, crate::vehicle::MAX_MASS_KG, "kg");
const HEIGHT: Bounds = (0.01, 20.0, "m");

/// Read the `[check]` table of a vehicle file's text (nothing known where
/// there is none).
pub fn parse_check_data(text: &str) -> Result<VehicleData, FileError> {
    let outer: Outer = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
    let Some(c) = outer.check else {
        return Ok(VehicleData::unknown());
    };
    let num =
        |name: &str, v: &Option<Num>, (min, max, unit): Bounds| -> Result<Option<f64>, FileError> {
            let Some(v) = v else { return Ok(None) };
            let x = *v.get_ref();
            if x.is_finite() && (min..=max).contains(&x) {
                Ok(Some(x))
            } else {
                Err(located(
                    text,
                    Some(v.span()),
                    Some(&format!("check.{name}")),
                    format!(
                        "`check.{name}` = {x}: it must be a finite number in [{min}, {max}] {unit}"
                    ),
                ))
            }
        };
    let point = |name: &str, p: &Option<PointFile>| -> Result<Option<ImpactPoint>, FileError> {
        let Some(p) = p else { return Ok(None) };
        let f = |k: &str, v: &Num, b: Bounds| {
            num(&format!("{name}.{k}"), &Some(v.clone()), b).map(|x| x.unwrap_or(f64::NAN))
        };
        Ok(Some(ImpactPoint {
            height_m: f("height_m", &p.height_m, HEIGHT)?,
            width_m: f("width_m", &p.width_m, (0.01, 20.0, "m"))?,
            forward_m: f("forward_m", &p.forward_m, (-100.0, 100.0, "m"))?,
        }))
    };
    Ok(VehicleData {
        permitted_front_axle_kg: num("permitted_front_axle_kg", &c.permitted_front_axle_kg, MASS)?,
        permitted_rear_axle_kg: num("permitted_rear_axle_kg", &c.permitted_rear_axle_kg, MASS)?,
        permitted_total_kg: num("permitted_total_kg", &c.permitted_total_kg, MASS)?,
        front_tyre_capacity_kg: num("front_tyre_capacity_kg", &c.front_tyre_capacity_kg, MASS)?,
        rear_tyre_capacity_kg: num("rear_tyre_capacity_kg", &c.rear_tyre_capacity_kg, MASS)?,
        roll_inertia_kg_m2: num(
            "roll_inertia_kg_m2",
            &c.roll_inertia_kg_m2,
            (1e-3, 1e8, "kg m^2"),
        )?,
        front_tyre_height_m: num("front_tyre_height_m", &c.front_tyre_height_m, HEIGHT)?,
        rear_tyre_height_m: num("rear_tyre_height_m", &c.rear_tyre_height_m, HEIGHT)?,
        structure: point("structure", &c.structure)?,
        bonnet: point("bonnet", &c.bonnet)?,
    })
}
