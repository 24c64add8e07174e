//! The codes' non-continuous rolling calculation (`tipover check
//! rolling`, MODEL section 14.4): the request and its report.

use tipover::checks::rolling::{
    self, from_vehicle, rolling, Outcome, Settings, Side, SLOPE_1_IN_1_5_RAD,
};
use tipover::checks::Procedure;
use tipover::file::VehicleFile;

use super::{refused, CheckError, Item, Report};
use crate::error::RequestError;

/// The codes' restitution of an impact (as recalled; see the clause's note).
pub const CODE_RESTITUTION: f64 = rolling::CODE_RESTITUTION;
/// The codes' allowance for the slope's yield and the structure's
/// deflection, m (as recalled).
pub const CODE_ALLOWANCE_M: f64 = rolling::CODE_ALLOWANCE_M;

/// A rolling calculation on a slope of 1 in 1.5, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingRequest {
    settings: Settings,
}

impl RollingRequest {
    /// With the impacts' `restitution` (0 to 1) and the `allowance_m` (0 to
    /// 1 m) for the slope's yield plus the structure's deflection.
    pub fn new(restitution: f64, allowance_m: f64) -> Result<Self, RequestError> {
        let settings = Settings {
            slope_rad: SLOPE_1_IN_1_5_RAD,
            restitution,
            allowance_m,
        };
        settings.check().map_err(refused)?;
        Ok(Self { settings })
    }

    /// The codes' settings.
    pub const CODE: RollingRequest = RollingRequest {
        settings: Settings::CODE,
    };
}

/// Run the calculation of `request` for the tractor of `file` (a
/// conventional one with the `[check]` roll inertia, tyre heights and
/// structure), each side downhill: a fail when either rolls on.
pub fn run(file: &VehicleFile, request: &RollingRequest) -> Result<Report, CheckError> {
    let st = request.settings;
    let fail = |e: tipover::checks::InputError| CheckError::of(Procedure::Rolling, &e);
    let inputs = vec![
        ("vehicle", Item::text(&file.name)),
        ("slope", Item::text("1 in 1.5 (33.69 degrees)")),
        ("restitution", Item::given(st.restitution)),
        ("allowance_m", Item::given(st.allowance_m)),
    ];
    let mut sides = Vec::new();
    let mut any_continuous = false;
    for side in [Side::Left, Side::Right] {
        let input = from_vehicle(&file.vehicle, &file.check, side, st).map_err(fail)?;
        let r = rolling(&input).map_err(fail)?;
        any_continuous |= r.continuous();
        let impacts = r
            .impacts()
            .map(|i| {
                Item::Record(vec![
                    ("point", Item::text(i.point.name())),
                    ("roll_deg", Item::degrees(i.roll_rad)),
                    ("omega_before_rad_s", Item::number(i.omega_before_rad_s, 5)),
                    ("omega_after_rad_s", Item::number(i.omega_after_rad_s, 5)),
                    ("energy_before_j", Item::number(i.energy_before_j, 3)),
                    ("energy_after_j", Item::number(i.energy_after_j, 3)),
                ])
            })
            .collect();
        let (ends, at) = match r.outcome {
            Outcome::Stops(p) => ("stops", p),
            Outcome::RollsOver(p) => ("rolls-over", p),
        };
        sides.push(Item::Record(vec![
            ("side_downhill", Item::text(side.name())),
            (
                "rolling",
                Item::text(if r.continuous() {
                    "continuous"
                } else {
                    "non-continuous"
                }),
            ),
            ("ends", Item::text(ends)),
            ("at", Item::text(at.name())),
            ("start_roll_deg", Item::degrees(r.start_roll_rad)),
            ("impacts", Item::List(impacts)),
            ("energy_margin_j", Item::number(r.energy_margin_j, 3)),
        ]));
    }
    Ok(Report {
        procedure: Procedure::Rolling,
        title: "Non-continuous rolling",
        clause: rolling::CLAUSE,
        inputs,
        results: vec![("sides", Item::List(sides))],
        verdict: Some(if any_continuous { "fail" } else { "pass" }),
        notes: vec![],
    })
}
