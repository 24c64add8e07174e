//! Ballast and axle loads with implements (MODEL section 14.2): the
//! calculation printed in tractor and implement operator manuals ("combination
//! of tractor and mounted implement"). With the manuals' names:
//!
//! - T_L the tractor's unladen mass, T_V and T_H its unladen front and rear
//!   axle loads, b the wheelbase;
//! - G_V a front-mounted implement or ballast, its centre of gravity a ahead
//!   of the front axle; G_H a rear-mounted one, its centre of gravity c + d
//!   behind the rear axle (c to the lower links' balls, d from there);
//!
//! the least front ballast for the front axle to keep 20 % of T_L with the
//! rear implement raised is
//! G_V,min = (G_H (c + d) - T_V b + 0.2 T_L b) / (a + b),
//! the least rear ballast for the rear axle to keep 45 % of T_L with a front
//! implement G_H,min = (G_V a - T_H b + 0.45 T_L b) / (b + c + d), and with
//! the ballast in place (a front implement lighter than G_V,min made up to
//! it, a rear one likewise) the front axle carries
//! T_V,act = (G_V (a + b) + T_V b - G_H (c + d)) / b, the whole
//! G_act = G_V + T_L + G_H, the rear axle G_act - T_V,act. Each is checked
//! against the permitted loads and twice a tyre's load capacity.
//!
//! Masses carried between the axles (an operator, a tank: the vehicle file's
//! other `[[mass]]` entries) are added to the axle loads by the lever rule;
//! they are not part of T_L, on which the 20 % and 45 % rules are stated.

use super::{
    within, Clause, InputError, Procedure, VehicleData, Verdict, MAX_LENGTH_M, MAX_MASS_KG,
};
use crate::vehicle::{AddedMass, Body, Vehicle};

const P: Procedure = Procedure::Ballast;

/// The document and clause followed.
pub const CLAUSE: Clause = Clause {
    document: "tractor and mounted-implement operator manuals, the sheet \"combination of tractor and mounted implement\"",
    clause: "calculation of the minimum front and rear ballast, the actual axle loads and total mass, and the tyre load capacity",
    status: "the formulas were found as printed in several manuals and are followed as printed",
};

/// Share of the tractor's unladen mass the front axle must keep (20 %).
pub const MIN_FRONT_SHARE: f64 = 0.20;
/// Share of the tractor's unladen mass the rear axle must keep (45 %).
pub const MIN_REAR_SHARE: f64 = 0.45;

/// The tractor without implements or ballast.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tractor {
    /// Unladen mass T_L, kg.
    pub unladen_kg: f64,
    /// Front axle load unladen T_V, kg.
    pub front_axle_kg: f64,
    /// Wheelbase b, m.
    pub wheelbase_m: f64,
}

/// An implement or ballast on the three-point linkage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mounted {
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Its centre of gravity's distance from the axle it hangs off, m:
    /// ahead of the front axle (a) for a front one, behind the rear axle
    /// (c + d) for a rear one.
    pub distance_m: f64,
}

/// Mass carried between the axles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Carried {
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Its centre of gravity forward of the rear axle, m.
    pub forward_m: f64,
}

/// A ballast calculation's inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallastInput {
    /// The tractor.
    pub tractor: Tractor,
    /// The front implement or ballast G_V, if any.
    pub front: Option<Mounted>,
    /// The rear implement or ballast G_H, if any.
    pub rear: Option<Mounted>,
    /// Where a front ballast would go (a), when there is no front
    /// implement, m ahead of the front axle.
    pub front_ballast_distance_m: Option<f64>,
    /// Where a rear ballast would go (c + d), when there is no rear
    /// implement, m behind the rear axle.
    pub rear_ballast_distance_m: Option<f64>,
    /// Carried between the axles (0 kg when nothing).
    pub carried: Carried,
    /// Permitted loads and tyre capacities.
    pub limits: VehicleData,
}

/// One check against a limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitCheck {
    /// What is checked.
    pub name: &'static str,
    /// The actual value, kg.
    pub actual_kg: f64,
    /// The limit, kg, where known.
    pub limit_kg: Option<f64>,
    /// True for a least value, false for a largest one.
    pub at_least: bool,
    /// The verdict.
    pub verdict: Verdict,
}

/// A ballast calculation's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallastResult {
    /// The front axle's load without front ballast or implement, with the
    /// rear implement raised, over the mass of tractor and implement.
    pub front_axle_share: f64,
    /// Least front ballast (G_V,min, at least 0), kg; `None` where its
    /// distance is not known.
    pub min_front_ballast_kg: Option<f64>,
    /// Where the front ballast is taken to be (a), m.
    pub front_distance_m: Option<f64>,
    /// Least rear ballast (G_H,min, at least 0), kg; `None` where its
    /// distance is not known.
    pub min_rear_ballast_kg: Option<f64>,
    /// Where the rear ballast is taken to be (c + d), m.
    pub rear_distance_m: Option<f64>,
    /// Front mass used for the actual loads: the implement, made up to the
    /// least ballast, kg.
    pub front_used_kg: f64,
    /// Rear mass used for the actual loads, kg.
    pub rear_used_kg: f64,
    /// Actual front axle load T_V,act, kg.
    pub front_axle_kg: f64,
    /// Actual rear axle load, kg.
    pub rear_axle_kg: f64,
    /// Actual total mass G_act, kg.
    pub total_kg: f64,
    /// The checks: front axle share, rear axle share, total, front axle,
    /// rear axle, front tyres, rear tyres.
    pub checks: [LimitCheck; 7],
}

impl BallastResult {
    /// Pass when every check made passes, fail when one fails.
    pub fn verdict(&self) -> Verdict {
        Verdict::of(self.checks.iter().all(|c| c.verdict != Verdict::Fail))
    }
}

/// The tractor, its front and rear implements and what it carries, from a
/// conventional vehicle without its added masses and the vehicle file's
/// `[[mass]]` entries: an entry ahead of the front axle is a front
/// implement or ballast, one behind the rear axle a rear one (several on
/// one side add up, at their common centre of gravity), the others are
/// carried.
pub fn from_vehicle(
    bare: &Vehicle,
    masses: &[AddedMass],
) -> Result<(Tractor, Option<Mounted>, Option<Mounted>, Carried), InputError> {
    let Vehicle::Conventional(c) = bare else {
        return Err(InputError::Unsupported {
            procedure: P,
            kind: "articulated",
            why: "the manuals' calculation is for a rigid tractor with a front and a rear axle; give the axle loads of the articulated tractor to `ballast` directly",
        });
    };
    let spec = c.spec();
    let l = spec.wheelbase_m;
    let tractor = Tractor {
        unladen_kg: spec.mass_kg,
        front_axle_kg: spec.mass_kg * spec.cg.forward_m / l,
        wheelbase_m: l,
    };
    let (mut front, mut rear, mut carried) = ([0.0f64; 2], [0.0f64; 2], [0.0f64; 2]);
    for m in masses {
        if m.body != Body::Chassis {
            continue;
        }
        let x = m.at.forward_m;
        let slot = if x > l {
            &mut front
        } else if x < 0.0 {
            &mut rear
        } else {
            &mut carried
        };
        slot[0] += m.mass_kg;
        slot[1] += m.mass_kg * x;
    }
    let mounted = |s: [f64; 2], from: f64, sign: f64| {
        (s[0] > 0.0).then(|| Mounted {
            mass_kg: s[0],
            distance_m: sign * (s[1] / s[0] - from),
        })
    };
    Ok((
        tractor,
        mounted(front, l, 1.0),
        mounted(rear, 0.0, -1.0),
        Carried {
            mass_kg: carried[0],
            forward_m: if carried[0] > 0.0 {
                carried[1] / carried[0]
            } else {
                0.0
            },
        },
    ))
}

/// The manuals' calculation.
pub fn ballast(input: &BallastInput) -> Result<BallastResult, InputError> {
    check(input)?;
    let t = input.tractor;
    let (tl, tv, b) = (t.unladen_kg, t.front_axle_kg, t.wheelbase_m);
    let th = tl - tv;
    let (gh, cd) = input.rear.map_or((0.0, 0.0), |m| (m.mass_kg, m.distance_m));
    let (gv, a) = input
        .front
        .map_or((0.0, 0.0), |m| (m.mass_kg, m.distance_m));
    let carried = input.carried;
    let carried_front = carried.mass_kg * carried.forward_m / b;
    let front_distance_m = input
        .front
        .map(|m| m.distance_m)
        .or(input.front_ballast_distance_m);
    let rear_distance_m = input
        .rear
        .map(|m| m.distance_m)
        .or(input.rear_ballast_distance_m);
    let min_front_ballast_kg = front_distance_m
        .map(|a| ((gh * cd - tv * b + MIN_FRONT_SHARE * tl * b) / (a + b)).max(0.0));
    let min_rear_ballast_kg =
        rear_distance_m.map(|cd| ((gv * a - th * b + MIN_REAR_SHARE * tl * b) / (b + cd)).max(0.0));
    let front_used_kg = gv.max(min_front_ballast_kg.unwrap_or(0.0));
    let rear_used_kg = gh.max(min_rear_ballast_kg.unwrap_or(0.0));
    let (a_used, cd_used) = (
        front_distance_m.unwrap_or(0.0),
        rear_distance_m.unwrap_or(0.0),
    );
    let front_axle_kg =
        (front_used_kg * (a_used + b) + tv * b - rear_used_kg * cd_used) / b + carried_front;
    let total_kg = front_used_kg + tl + rear_used_kg + carried.mass_kg;
    let rear_axle_kg = total_kg - front_axle_kg;
    let front_axle_share = ((tv * b - gh * cd) / b + carried_front) / (tl + gh + carried.mass_kg);
    let lim = input.limits;
    let largest = |name, actual_kg, limit: Option<f64>, field| LimitCheck {
        name,
        actual_kg,
        limit_kg: limit,
        at_least: false,
        verdict: limit.map_or(Verdict::NotChecked(field), |l| Verdict::of(actual_kg <= l)),
    };
    let least = |name, actual_kg, limit_kg: f64| LimitCheck {
        name,
        actual_kg,
        limit_kg: Some(limit_kg),
        at_least: true,
        verdict: Verdict::of(actual_kg >= limit_kg * (1.0 - 1e-12)),
    };
    let checks = [
        least(
            "front axle at least 20 % of the unladen mass",
            front_axle_kg,
            MIN_FRONT_SHARE * tl,
        ),
        least(
            "rear axle at least 45 % of the unladen mass",
            rear_axle_kg,
            MIN_REAR_SHARE * tl,
        ),
        largest(
            "total mass",
            total_kg,
            lim.permitted_total_kg,
            "check.permitted_total_kg",
        ),
        largest(
            "front axle load",
            front_axle_kg,
            lim.permitted_front_axle_kg,
            "check.permitted_front_axle_kg",
        ),
        largest(
            "rear axle load",
            rear_axle_kg,
            lim.permitted_rear_axle_kg,
            "check.permitted_rear_axle_kg",
        ),
        largest(
            "front tyres' load capacity (two tyres)",
            front_axle_kg,
            lim.front_tyre_capacity_kg.map(|c| 2.0 * c),
            "check.front_tyre_capacity_kg",
        ),
        largest(
            "rear tyres' load capacity (two tyres)",
            rear_axle_kg,
            lim.rear_tyre_capacity_kg.map(|c| 2.0 * c),
            "check.rear_tyre_capacity_kg",
        ),
    ];
    Ok(BallastResult {
        front_axle_share,
        min_front_ballast_kg,
        front_distance_m,
        min_rear_ballast_kg,
        rear_distance_m,
        front_used_kg,
        rear_used_kg,
        front_axle_kg,
        rear_axle_kg,
        total_kg,
        checks,
    })
}

/// The implements and the ballast's distances checked, as [`ballast`]
/// checks them: masses from 0 to [`MAX_MASS_KG`], distances from 0 to
/// [`MAX_LENGTH_M`].
pub fn check_implements(
    front: Option<Mounted>,
    rear: Option<Mounted>,
    front_ballast_distance_m: Option<f64>,
    rear_ballast_distance_m: Option<f64>,
) -> Result<(), InputError> {
    if let Some(m) = rear {
        within(P, "rear_mass_kg", m.mass_kg, 0.0, MAX_MASS_KG, "kg")?;
        within(P, "rear_distance_m", m.distance_m, 0.0, MAX_LENGTH_M, "m")?;
    }
    if let Some(m) = front {
        within(P, "front_mass_kg", m.mass_kg, 0.0, MAX_MASS_KG, "kg")?;
        within(P, "front_distance_m", m.distance_m, 0.0, MAX_LENGTH_M, "m")?;
    }
    if let Some(d) = front_ballast_distance_m {
        within(P, "front_ballast_distance_m", d, 0.0, MAX_LENGTH_M, "m")?;
    }
    if let Some(d) = rear_ballast_distance_m {
        within(P, "rear_ballast_distance_m", d, 0.0, MAX_LENGTH_M, "m")?;
    }
    Ok(())
}

fn check(i: &BallastInput) -> Result<(), InputError> {
    let t = i.tractor;
    within(P, "mass_kg (unladen)", t.unladen_kg, 1.0, MAX_MASS_KG, "kg")?;
    within(
        P,
        "front axle load (unladen)",
        t.front_axle_kg,
        0.0,
        t.unladen_kg,
        "kg",
    )?;
    within(P, "wheelbase_m", t.wheelbase_m, 0.1, MAX_LENGTH_M, "m")?;
    check_implements(
        i.front,
        i.rear,
        i.front_ballast_distance_m,
        i.rear_ballast_distance_m,
    )?;
    within(P, "carried mass", i.carried.mass_kg, 0.0, MAX_MASS_KG, "kg")?;
    within(
        P,
        "carried mass forward_m",
        i.carried.forward_m,
        0.0,
        t.wheelbase_m,
        "m",
    )?;
    let l = i.limits;
    for (name, v) in [
        ("check.permitted_total_kg", l.permitted_total_kg),
        ("check.permitted_front_axle_kg", l.permitted_front_axle_kg),
        ("check.permitted_rear_axle_kg", l.permitted_rear_axle_kg),
        ("check.front_tyre_capacity_kg", l.front_tyre_capacity_kg),
        ("check.rear_tyre_capacity_kg", l.rear_tyre_capacity_kg),
    ] {
        if let Some(v) = v {
            within(P, name, v, 1.0, MAX_MASS_KG, "kg")?;
        }
    }
    Ok(())
}
