//! Ballast and axle loads with implements (`tipover check ballast`, MODEL
//! section 14.2): the request and its report.

use tipover::checks::ballast::{self, ballast, from_vehicle, BallastInput, Mounted};
use tipover::checks::{Procedure, Verdict};
use tipover::file::VehicleFile;

use super::{refused, CheckError, Item, Note, Report};
use crate::error::{Arg, RequestError};

/// A ballast calculation, checked: the implements given (each replaces the
/// vehicle file's masses on its side) and where ballast would hang.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallastRequest {
    rear: Option<Mounted>,
    front: Option<Mounted>,
    front_ballast_distance_m: Option<f64>,
    rear_ballast_distance_m: Option<f64>,
}

impl BallastRequest {
    /// A raised rear implement of `rear_mass_kg` with its centre of gravity
    /// `rear_distance_m` behind the rear axle, a front one of
    /// `front_mass_kg` `front_distance_m` ahead of the front axle (each
    /// mass with its distance, or neither; masses from 0 to 1e6 kg,
    /// distances from 0 to 100 m), and where front and rear ballast would
    /// hang (m from their axle). None of them: the vehicle file's.
    pub fn new(
        rear_mass_kg: Option<f64>,
        rear_distance_m: Option<f64>,
        front_mass_kg: Option<f64>,
        front_distance_m: Option<f64>,
        front_ballast_distance_m: Option<f64>,
        rear_ballast_distance_m: Option<f64>,
    ) -> Result<Self, RequestError> {
        let pair = |mass: Option<f64>, distance: Option<f64>, args: [Arg; 2], side: &str| match (
            mass, distance,
        ) {
            (Some(mass_kg), Some(distance_m)) => Ok(Some(Mounted {
                mass_kg,
                distance_m,
            })),
            (None, None) => Ok(None),
            (Some(_), None) => Err(RequestError::whole(
                args[1],
                format!("is needed with the {side} implement's mass"),
            )),
            (None, Some(_)) => Err(RequestError::whole(
                args[0],
                format!("is needed with the {side} implement's distance"),
            )),
        };
        let rear = pair(
            rear_mass_kg,
            rear_distance_m,
            [Arg::RearMassKg, Arg::RearDistanceM],
            "rear",
        )?;
        let front = pair(
            front_mass_kg,
            front_distance_m,
            [Arg::FrontMassKg, Arg::FrontDistanceM],
            "front",
        )?;
        ballast::check_implements(
            front,
            rear,
            front_ballast_distance_m,
            rear_ballast_distance_m,
        )
        .map_err(refused)?;
        Ok(Self {
            rear,
            front,
            front_ballast_distance_m,
            rear_ballast_distance_m,
        })
    }

    /// The vehicle file's implements, no ballast distances given.
    pub const FROM_FILE: BallastRequest = BallastRequest {
        rear: None,
        front: None,
        front_ballast_distance_m: None,
        rear_ballast_distance_m: None,
    };
}

fn mounted(m: Option<Mounted>) -> Item {
    m.map_or(Item::Missing, |m| {
        Item::Record(vec![
            ("mass_kg", Item::number(m.mass_kg, 3)),
            ("distance_m", Item::number(m.distance_m, 4)),
        ])
    })
}

/// The manuals' calculation for the tractor of `file` (a conventional one,
/// without its added masses) with the implements of `request`, or else of
/// the file's `[[mass]]` entries.
pub fn run(file: &VehicleFile, request: &BallastRequest) -> Result<Report, CheckError> {
    let fail = |e: tipover::checks::InputError| CheckError::of(Procedure::Ballast, &e);
    let masses: Vec<_> = file.added_masses.iter().map(|m| m.mass).collect();
    let (tractor, file_front, file_rear, carried) =
        from_vehicle(&file.bare, &masses).map_err(fail)?;
    let rear = request.rear.or(file_rear);
    let front = request.front.or(file_front);
    let r = ballast(&BallastInput {
        tractor,
        front,
        rear,
        front_ballast_distance_m: request.front_ballast_distance_m,
        rear_ballast_distance_m: request.rear_ballast_distance_m,
        carried,
        limits: file.check,
    })
    .map_err(fail)?;
    let inputs = vec![
        ("vehicle", Item::text(&file.name)),
        ("unladen_mass_kg", Item::number(tractor.unladen_kg, 3)),
        (
            "unladen_front_axle_kg",
            Item::number(tractor.front_axle_kg, 3),
        ),
        ("wheelbase_m", Item::given(tractor.wheelbase_m)),
        ("front", mounted(front)),
        ("rear", mounted(rear)),
        ("carried_kg", Item::number(carried.mass_kg, 3)),
    ];
    let checks = r
        .checks
        .iter()
        .map(|c| {
            Item::Record(vec![
                ("check", Item::text(c.name)),
                ("actual_kg", Item::number(c.actual_kg, 3)),
                ("limit_kg", Item::maybe(c.limit_kg, 3)),
                ("verdict", Item::text(c.verdict.name())),
                (
                    "missing",
                    match c.verdict {
                        Verdict::NotChecked(f) => Item::text(f),
                        _ => Item::Missing,
                    },
                ),
            ])
        })
        .collect();
    let mut results = vec![
        ("front_axle_share", Item::number(r.front_axle_share, 6)),
        (
            "min_front_ballast_kg",
            Item::maybe(r.min_front_ballast_kg, 3),
        ),
        ("min_rear_ballast_kg", Item::maybe(r.min_rear_ballast_kg, 3)),
        ("front_axle_kg", Item::number(r.front_axle_kg, 3)),
        ("rear_axle_kg", Item::number(r.rear_axle_kg, 3)),
        ("total_kg", Item::number(r.total_kg, 3)),
        ("checks", Item::List(checks)),
    ];
    let mut notes = Vec::new();
    if r.min_front_ballast_kg.is_none() {
        notes.push(Note::naming("min_front_ballast_kg needs where the ballast hangs: {}, or a [[mass]] ahead of the front axle", Arg::FrontBallastDistanceM));
    }
    if r.min_rear_ballast_kg.is_none() {
        notes.push(Note::naming("min_rear_ballast_kg needs where the ballast hangs: {}, or a [[mass]] behind the rear axle", Arg::RearBallastDistanceM));
    }
    // The least ballast as a vehicle file's entry, where it is more than the
    // front carries: so that it can go straight into the stability map.
    if let (Some(least), Some(a)) = (r.min_front_ballast_kg, r.front_distance_m) {
        if least > r.front_used_kg - 1e-9 && least > 0.0 && front.is_none_or(|f| f.mass_kg < least)
        {
            results.push((
                "min_front_ballast_mass_entry",
                Item::text(format!(
                    "[[mass]] name = \"front ballast (least)\", mass_kg = {:.1}, forward_m = {:.3}, left_m = 0.0, height_m = (its height)",
                    least,
                    tractor.wheelbase_m + a
                )),
            ));
        }
    }
    Ok(Report {
        procedure: Procedure::Ballast,
        title: "Ballast and axle loads with implements",
        clause: ballast::CLAUSE,
        inputs,
        results,
        verdict: Some(r.verdict().name()),
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mass_goes_with_its_distance() {
        let e = BallastRequest::new(Some(900.0), None, None, None, None, None).unwrap_err();
        assert_eq!(
            e.for_cli(),
            "--rear-distance-m: is needed with the rear implement's mass"
        );
        let e = BallastRequest::new(Some(-5.0), Some(1.0), None, None, None, None).unwrap_err();
        assert_eq!(
            e.for_python(),
            "rear_mass_kg = -5: must be a finite number in [0, 1000000] kg"
        );
    }
}
