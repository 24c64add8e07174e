//! The test-station and field procedures of `tipover check` (MODEL section
//! 14) over `tipover::checks`: for each a request that checks its
//! arguments when it is built ([`cog::CogRequest`],
//! [`ballast::BallastRequest`], [`lateral::LateralRequest`],
//! [`rolling::RollingRequest`]), its run, and the one [`Report`] that both
//! front ends show (the CLI as JSON, `name: value` lines and the rows of an
//! HTML page; Python as a dictionary), with the decimals the CLI prints.
//!
//! The ranges of the procedures' inputs are the library's (each procedure
//! checks its own); a request runs that check when it is built and says
//! what is wrong as a [`RequestError`] naming the argument. What the
//! vehicle lacks for a procedure is a [`CheckError`] naming the file's field.

pub mod ballast;
pub mod cog;
pub mod lateral;
pub mod rolling;

use tipover::checks::{Clause, InputError, Procedure};
use tipover::file::VehicleFile;
use tipover::support::stability::StabilityError;

use crate::error::{Arg, RequestError};
use crate::shown;

/// One value of a report.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A number, with the decimals the CLI shows it to (`None`: as given).
    Number {
        /// The number, unrounded.
        value: f64,
        /// Decimals shown by the CLI.
        decimals: Option<i32>,
    },
    /// A word or a sentence.
    Text(String),
    /// Yes or no.
    Flag(bool),
    /// Not known or not applicable (JSON's null, Python's None).
    Missing,
    /// A sequence.
    List(Vec<Item>),
    /// Named values, in order.
    Record(Vec<(&'static str, Item)>),
}

impl Item {
    /// A number as given (an input).
    pub fn given(value: f64) -> Self {
        Item::Number {
            value,
            decimals: None,
        }
    }

    /// A number shown to `decimals`.
    pub fn number(value: f64, decimals: i32) -> Self {
        Item::Number {
            value,
            decimals: Some(decimals),
        }
    }

    /// A number shown to `decimals` where there is one.
    pub fn maybe(value: Option<f64>, decimals: i32) -> Self {
        value.map_or(Item::Missing, |v| Item::number(v, decimals))
    }

    /// An angle in radians, shown in degrees to 3 decimals.
    pub fn degrees(rad: f64) -> Self {
        Item::number(rad.to_degrees(), 3)
    }

    /// A text.
    pub fn text(s: impl Into<String>) -> Self {
        Item::Text(s.into())
    }
}

/// A warning or a note of a report. Where it names an argument, each front
/// end spells it its own way.
#[derive(Clone, Debug, PartialEq)]
pub struct Note {
    text: String,
    arg: Option<Arg>,
}

impl Note {
    /// A note that names no argument.
    pub fn plain(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            arg: None,
        }
    }

    /// A note that names `arg` where `text` has `{}`.
    pub fn naming(text: impl Into<String>, arg: Arg) -> Self {
        Self {
            text: text.into(),
            arg: Some(arg),
        }
    }

    /// As the command line says it (`--front-ballast-distance-m`).
    pub fn for_cli(&self) -> String {
        self.spelled(Arg::flag)
    }

    /// As the Python package says it (`front_ballast_distance_m`).
    pub fn for_python(&self) -> String {
        self.spelled(Arg::keyword)
    }

    fn spelled(&self, name: fn(Arg) -> &'static str) -> String {
        match self.arg {
            Some(a) => self.text.replacen("{}", name(a), 1),
            None => self.text.clone(),
        }
    }
}

/// What one procedure found: its inputs, results and verdict, with the
/// document and clause it follows.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The procedure.
    pub procedure: Procedure,
    /// The heading.
    pub title: &'static str,
    /// The clause followed.
    pub clause: Clause,
    /// Inputs, in order.
    pub inputs: Vec<(&'static str, Item)>,
    /// Results, in order.
    pub results: Vec<(&'static str, Item)>,
    /// `pass`, `fail` or `not-checked` (none for the centre of gravity).
    pub verdict: Option<&'static str>,
    /// Warnings and notes.
    pub notes: Vec<Note>,
}

impl Report {
    /// True when the verdict is a fail.
    pub fn failed(&self) -> bool {
        self.verdict == Some("fail")
    }

    /// The report as one record, as the CLI's JSON and Python's dictionary
    /// have it: `procedure`, `document`, `clause`, `clause_status`, the
    /// results, `verdict`, `inputs` and `notes` (spelled by `note`).
    pub fn document(&self, note: fn(&Note) -> String) -> Vec<(&'static str, Item)> {
        let mut d = vec![
            ("procedure", Item::text(self.procedure.name())),
            ("document", Item::text(self.clause.document)),
            ("clause", Item::text(self.clause.clause)),
            ("clause_status", Item::text(self.clause.status)),
        ];
        d.extend(self.results.iter().cloned());
        d.push(("verdict", self.verdict.map_or(Item::Missing, Item::text)));
        d.push(("inputs", Item::Record(self.inputs.clone())));
        d.push((
            "notes",
            Item::List(self.notes.iter().map(|n| Item::Text(note(n))).collect()),
        ));
        d
    }
}

/// A procedure that cannot run on a vehicle: a `[check]` field it needs is
/// missing, the vehicle is of a kind it is not written for, or its test
/// fails there. The message names the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("check {}: {message}", .procedure.name())]
pub struct CheckError {
    /// The procedure.
    pub procedure: Procedure,
    /// What is wrong.
    pub message: String,
    /// True when an edge of the support is missing (a joint too high).
    pub missing_edge: bool,
}

impl CheckError {
    fn of(procedure: Procedure, e: &(dyn std::error::Error + 'static)) -> Self {
        let mut missing_edge = false;
        let mut cause = Some(e);
        while let Some(c) = cause {
            missing_edge |= c
                .downcast_ref::<StabilityError>()
                .is_some_and(crate::vehicle::is_missing_edge);
            cause = c.source();
        }
        Self {
            procedure,
            message: e.to_string(),
            missing_edge,
        }
    }

    /// As both front ends say it for the vehicle of `file` read from
    /// `origin`: the file, the procedure, what is wrong and, where a joint's
    /// height is the cause of a missing edge, the field to change.
    pub fn for_vehicle(&self, origin: &str, file: &VehicleFile) -> String {
        crate::vehicle::explain(
            origin,
            file,
            &format!("check {}", self.procedure.name()),
            &self.message,
            self.missing_edge,
        )
    }
}

/// The argument, and the element of it, of a procedure's input name.
fn arg_of(input: &str) -> Option<(Arg, Option<usize>)> {
    Some(match input {
        "wheelbase_m" => (Arg::WheelbaseM, None),
        "loaded_radius_m" => (Arg::LoadedRadiusM, None),
        "front_loaded_radius_m" => (Arg::FrontLoadedRadiusM, None),
        "level_front_n" => (Arg::LevelFrontN, None),
        "level_rear_n" => (Arg::LevelRearN, None),
        "level_rear_left_n" => (Arg::LevelWheelsN, Some(0)),
        "level_rear_right_n" => (Arg::LevelWheelsN, Some(1)),
        "level_front_left_n" => (Arg::LevelWheelsN, Some(2)),
        "level_front_right_n" => (Arg::LevelWheelsN, Some(3)),
        "front_track_m" => (Arg::FrontTrackM, None),
        "rear_track_m" => (Arg::RearTrackM, None),
        "raised_front_m" => (Arg::RaisedFrontM, None),
        "raised_rear_n" => (Arg::RaisedRearN, None),
        "scale_resolution_n" => (Arg::ScaleResolutionN, None),
        "lift_sd_m" => (Arg::LiftSdM, None),
        "rear_mass_kg" => (Arg::RearMassKg, None),
        "rear_distance_m" => (Arg::RearDistanceM, None),
        "front_mass_kg" => (Arg::FrontMassKg, None),
        "front_distance_m" => (Arg::FrontDistanceM, None),
        "front_ballast_distance_m" => (Arg::FrontBallastDistanceM, None),
        "rear_ballast_distance_m" => (Arg::RearBallastDistanceM, None),
        "threshold" => (Arg::ThresholdDeg, None),
        "tyre_stiffness_n_m" => (Arg::TyreStiffness, None),
        "restitution" => (Arg::Restitution, None),
        "allowance_m" => (Arg::AllowanceM, None),
        _ => return None,
    })
}

/// A request's argument refused by its procedure's own check, as the
/// request's error: the argument named, its range said.
pub(crate) fn refused(e: InputError) -> RequestError {
    let whole =
        |procedure: Procedure, rule: String| RequestError::whole(Arg::Check(procedure), rule);
    match e {
        InputError::OutOfRange {
            procedure,
            input,
            value,
            min,
            max,
            unit,
        } => {
            // An input may be named with what of it is checked:
            // `raised_front_m (as the pitch it gives)`.
            let (name, what) = match input.split_once(" (") {
                Some((n, w)) => (n, Some(w.trim_end_matches(')'))),
                None => (input, None),
            };
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            let range = format!("[{}, {}]{unit}", shown(min), shown(max));
            match (arg_of(name), what) {
                (Some((arg, at)), None) => RequestError {
                    arg,
                    at,
                    value: crate::error::Value::Number(value),
                    rule: format!("must be a finite number in {range}"),
                },
                (Some((arg, _)), Some(what)) => RequestError::whole(
                    arg,
                    format!("{what}, {}{unit}, must be in {range}", shown(value)),
                ),
                (None, _) => whole(procedure, e.to_string()),
            }
        }
        InputError::Inconsistent { procedure, what } => whole(procedure, what.to_string()),
        InputError::Missing { procedure, .. } | InputError::Unsupported { procedure, .. } => {
            whole(procedure, e.to_string())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_procedures_range_is_said_for_the_argument() {
        let e = refused(InputError::OutOfRange {
            procedure: Procedure::Rolling,
            input: "restitution",
            value: 1.5,
            min: 0.0,
            max: 1.0,
            unit: "",
        });
        assert_eq!(
            e.for_cli(),
            "--restitution 1.5: must be a finite number in [0, 1]"
        );
        assert_eq!(
            e.for_python(),
            "restitution = 1.5: must be a finite number in [0, 1]"
        );
        let e = refused(InputError::OutOfRange {
            procedure: Procedure::AxleWeighing,
            input: "level_front_left_n",
            value: 0.0,
            min: 0.5,
            max: 1e7,
            unit: "N",
        });
        assert_eq!(
            e.for_python(),
            "level_wheels_n[2] = 0: must be a finite number in [0.5, 10000000] N"
        );
        let e = refused(InputError::Inconsistent {
            procedure: Procedure::AxleWeighing,
            what: "the loaded radii differ by half the wheelbase or more",
        });
        assert_eq!(
            e.for_cli(),
            "check cog: the loaded radii differ by half the wheelbase or more"
        );
    }

    #[test]
    fn a_note_names_the_argument_as_each_front_end_spells_it() {
        let n = Note::naming("give {}", Arg::FrontBallastDistanceM);
        assert_eq!(n.for_cli(), "give --front-ballast-distance-m");
        assert_eq!(n.for_python(), "give front_ballast_distance_m");
    }
}
