//! The codes' lateral stability test (`tipover check lateral`, MODEL
//! section 14.3): the request and its report.

use tipover::checks::lateral::{self, lateral, PlatformOutcome, ISO_CLAUSE};
use tipover::checks::{Procedure, Verdict};
use tipover::file::VehicleFile;

use super::{refused, CheckError, Item, Note, Report};
use crate::error::{Arg, RequestError};

/// The codes' threshold, degrees.
pub const CODE_THRESHOLD_DEG: f64 = 38.0;
/// The tyre stiffnesses tried unless others are asked for, N/m.
pub const DEFAULT_STIFFNESSES_N_M: [f64; 2] = [1e6, 2e5];
/// Most tyre stiffnesses tried.
pub const MAX_STIFFNESSES: usize = lateral::MAX_STIFFNESSES;

/// A lateral stability test, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct LateralRequest {
    threshold_deg: f64,
    stiffness_n_m: Vec<f64>,
}

impl LateralRequest {
    /// The test against `threshold_deg` (1 to 89 degrees), and again with
    /// each of `stiffness_n_m` on every tyre (at most [`MAX_STIFFNESSES`],
    /// each a tyre's radial stiffness as a vehicle file takes it, N/m).
    pub fn new(threshold_deg: f64, stiffness_n_m: Vec<f64>) -> Result<Self, RequestError> {
        lateral::check_settings(threshold_deg.to_radians(), &stiffness_n_m).map_err(|e| {
            let mut e = refused(e);
            match e.arg {
                // As given, not the degrees of its radians.
                Arg::ThresholdDeg => e.value = crate::error::Value::Number(threshold_deg),
                Arg::TyreStiffness => {
                    if let crate::error::Value::Number(k) = e.value {
                        e.at = stiffness_n_m
                            .iter()
                            .position(|x| x.to_bits() == k.to_bits());
                    }
                }
                // The count, said for the argument.
                Arg::Check(_) => {
                    e = RequestError::whole(
                        Arg::TyreStiffness,
                        format!(
                            "at most {MAX_STIFFNESSES} values, {} given",
                            stiffness_n_m.len()
                        ),
                    )
                }
                _ => {}
            }
            e
        })?;
        Ok(Self {
            threshold_deg,
            stiffness_n_m,
        })
    }

    /// The codes' test: 38 degrees, the default stiffnesses.
    pub fn code() -> Self {
        Self {
            threshold_deg: CODE_THRESHOLD_DEG,
            stiffness_n_m: DEFAULT_STIFFNESSES_N_M.to_vec(),
        }
    }
}

fn outcome(o: PlatformOutcome) -> Vec<(&'static str, Item)> {
    let (name, angle) = match o {
        PlatformOutcome::Tips(a) => ("tips", Some(a)),
        PlatformOutcome::RollsAway(a) => ("rolls-away", Some(a)),
        PlatformOutcome::Stands => ("stands", None),
        PlatformOutcome::HeldByFriction => ("held-by-friction", None),
    };
    vec![
        ("outcome", Item::text(name)),
        ("angle_deg", angle.map_or(Item::Missing, Item::degrees)),
    ]
}

/// Run the test of `request` on the vehicle of `file`, each side downhill.
pub fn run(file: &VehicleFile, request: &LateralRequest) -> Result<Report, CheckError> {
    let r = lateral(
        &file.vehicle,
        &file.contacts,
        request.threshold_deg.to_radians(),
        &request.stiffness_n_m,
    )
    .map_err(|e| CheckError::of(Procedure::Lateral, &e))?;
    let inputs = vec![
        ("vehicle", Item::text(&file.name)),
        ("threshold_deg", Item::given(request.threshold_deg)),
        (
            "tyre_stiffness_n_m",
            Item::List(
                request
                    .stiffness_n_m
                    .iter()
                    .map(|&k| Item::given(k))
                    .collect(),
            ),
        ),
        (
            "tyres",
            Item::text(if file.contacts.stiffness_n_m.iter().any(Option::is_some) {
                "the file's tyre springs"
            } else {
                "rigid"
            }),
        ),
    ];
    let mut notes = Vec::new();
    let sides = r
        .sides
        .iter()
        .map(|s| {
            let platform = s.platform.tip_rad();
            let sprung = s
                .sprung
                .iter()
                .flatten()
                .map(|&(k, o)| {
                    let mut v = outcome(o);
                    v.push(("tyre_stiffness_n_m", Item::given(k)));
                    if let (Some(a), Some(p)) = (o.tip_rad(), platform) {
                        v.push(("change_percent", Item::number(100.0 * (a - p) / p, 2)));
                    }
                    Item::Record(v)
                })
                .collect();
            if let Verdict::NotChecked(why) = s.verdict {
                notes.push(Note::plain(format!(
                    "{} side downhill: {why}",
                    s.side.name()
                )));
            }
            Item::Record(vec![
                ("side_downhill", Item::text(s.side.name())),
                ("platform", Item::Record(outcome(s.platform))),
                ("iso_16231_2_soa_deg", Item::degrees(s.iso_soa_rad)),
                (
                    "difference_deg",
                    platform.map_or(Item::Missing, |p| Item::degrees(p - s.iso_soa_rad)),
                ),
                (
                    "difference_percent",
                    Item::maybe(
                        platform.map(|p| 100.0 * (p - s.iso_soa_rad) / s.iso_soa_rad),
                        2,
                    ),
                ),
                ("sprung", Item::List(sprung)),
                ("verdict", Item::text(s.verdict.name())),
            ])
        })
        .collect();
    let results = vec![
        ("sides", Item::List(sides)),
        (
            "published_comparison",
            Item::text("measured static overturning angles of a sub-compact tractor exceeded the ISO 16231-2 calculation by 2.4-4.0 % rigid and by 0.9-2.6 % with the tyres' deformation modelled (Majdan et al. 2021); tipover's tyre springs lower its angle instead: see `sprung`"),
        ),
        (
            "iso_clause",
            Item::text(format!(
                "{}, {}: {}",
                ISO_CLAUSE.document, ISO_CLAUSE.clause, ISO_CLAUSE.status
            )),
        ),
    ];
    Ok(Report {
        procedure: Procedure::Lateral,
        title: "Lateral stability test",
        clause: lateral::CLAUSE,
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
    fn the_threshold_and_the_stiffnesses_are_named() {
        assert!(LateralRequest::new(38.0, vec![1e6]).is_ok());
        let e = LateralRequest::new(95.0, vec![]).unwrap_err();
        assert_eq!(
            e.for_cli(),
            "--threshold-deg 95: must be a finite number in [1, 89] degrees"
        );
        let e = LateralRequest::new(38.0, vec![1e6, 10.0]).unwrap_err();
        assert!(
            e.for_python().starts_with("tyre_stiffness[1] = 10: "),
            "{e}"
        );
        let e = LateralRequest::new(38.0, vec![1e6; 5]).unwrap_err();
        assert_eq!(e.for_cli(), "--tyre-stiffness: at most 4 values, 5 given");
    }
}
