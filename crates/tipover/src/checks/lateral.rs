//! The lateral stability test of the narrow-track tractor codes (MODEL
//! section 14.3): the tractor on a platform with its front axle's pivot (or
//! an articulated tractor's oscillating joint) free, tilted to the side
//! until it overturns, against the codes' threshold; beside it the static
//! overturning angle as tipover reads ISO 16231-2, and what the tyres'
//! stiffness does to the platform's angle.
//!
//! The platform is [`crate::scenarios::platform`], the statics core: the
//! vehicle straight on the deck, turned 90 degrees (left side downhill) and
//! -90 degrees (right side downhill) from the deck's uphill direction, the
//! deck tilted from level. The angle at overturn is the deck's tilt at the
//! tip.
//!
//! tipover's reading of ISO 16231-2's static overturning angle: the tipping
//! axis runs from the downhill rear tyre's contact centre to the front
//! axle's pivot (or to the downhill front tyre's contact centre on an axle
//! fixed to the chassis; to the oscillating joint of an articulated
//! tractor), and the angle is the turn about that axis that brings the
//! centre of gravity over it, from its height and its distance from the
//! axis, rigid tyres. tipover's own contact is the tyre's width across
//! (MODEL section 3), so its angle is larger by the half tyre's width at the
//! contact.

use glam::DVec3;

use super::rolling::Side;
use super::{Clause, InputError, Procedure, Verdict};
use crate::mechanics::{ContactSpec, EventKind, OverturnError};
use crate::scenarios::platform::{platform_test, PlatformTestError};
use crate::scenarios::tilt::TiltError;
use crate::vehicle::Vehicle;

const P: Procedure = Procedure::Lateral;

/// The document and clause followed for the test.
pub const CLAUSE: Clause = Clause {
    document: "OECD Standard Code 6 (front-mounted roll-over protective structures on narrow-track \
               wheeled tractors; Code 7 for rear-mounted ones), the edition of July 2012 as its table \
               of contents was found",
    clause: "3.1, prior conditions for the strength tests: the lateral stability test",
    status: "found of the clause's text: the tractor placed on a horizontal plane with the front \
             axle's pivot, or an articulated tractor's horizontal pivot between the axles, free to \
             move; the 38 degree threshold is confirmed by a test station's report on the clause \
             (Cavallo 2000), not by the clause's text; the clause lifts one side by a jack or hoist \
             where tipover tilts a platform (test stations report up to 12 degrees between the \
             methods); the positions with the steering at full lock either way are not run: the \
             platform stands the vehicle straight",
};

/// The document followed for the static overturning angle.
pub const ISO_CLAUSE: Clause = Clause {
    document:
        "ISO 16231-2:2015, Self-propelled agricultural machinery - Assessment of stability - Part 2",
    clause: "clause 5, static overturning angle (SOA)",
    status:
        "the clause's text was not found; the angle is tipover's reading: the tipping axis from \
             the downhill rear tyre's contact centre to the front axle's pivot, rigid tyres",
};

/// The codes' threshold: at least 38 degrees at overturn, rad.
pub const CODE_THRESHOLD_RAD: f64 = 38.0 * core::f64::consts::PI / 180.0;
/// Most tyre stiffnesses tried for their effect.
pub const MAX_STIFFNESSES: usize = 4;

/// How the platform test of one side ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlatformOutcome {
    /// It tips at this deck tilt, rad.
    Tips(f64),
    /// It rolls away on its wheels at this tilt, rad (not an overturn).
    RollsAway(f64),
    /// It stands up to the continuation's last tilt (89 degrees).
    Stands,
    /// A free joint held by braked wheels: no friction-free answer.
    HeldByFriction,
}

impl PlatformOutcome {
    /// The angle at overturn, where it tips.
    pub fn tip_rad(self) -> Option<f64> {
        match self {
            PlatformOutcome::Tips(a) => Some(a),
            _ => None,
        }
    }
}

/// One side of the test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideResult {
    /// The side downhill.
    pub side: Side,
    /// The deck's rotation from uphill to the nose, rad.
    pub rotation_rad: f64,
    /// The platform test on the vehicle's own tyres.
    pub platform: PlatformOutcome,
    /// The static overturning angle as tipover reads ISO 16231-2, rad.
    pub iso_soa_rad: f64,
    /// The platform tilt with each tyre stiffness tried (in the order
    /// given).
    pub sprung: [Option<(f64, PlatformOutcome)>; MAX_STIFFNESSES],
    /// The verdict against the threshold: pass when it tips at or above it
    /// (or stands).
    pub verdict: Verdict,
}

/// The test's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LateralResult {
    /// Left side downhill, then right.
    pub sides: [SideResult; 2],
    /// The threshold, rad.
    pub threshold_rad: f64,
}

impl LateralResult {
    /// Pass when both sides pass.
    pub fn verdict(&self) -> Verdict {
        match (self.sides[0].verdict, self.sides[1].verdict) {
            (Verdict::Pass, Verdict::Pass) => Verdict::Pass,
            (Verdict::Fail, _) | (_, Verdict::Fail) => Verdict::Fail,
            (v, _) => v,
        }
    }
}

/// Why the test cannot be run.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LateralError {
    /// An input is wrong.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The platform test could not be run.
    #[error("lateral stability test: {0}")]
    Platform(#[from] PlatformTestError),
}

/// Run the test on both sides: the vehicle on its own tyres (`contacts`),
/// and once for each of `stiffness_n_m` (each tyre on that radial spring;
/// at most [`MAX_STIFFNESSES`]).
pub fn lateral(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    threshold_rad: f64,
    stiffness_n_m: &[f64],
) -> Result<LateralResult, LateralError> {
    check_settings(threshold_rad, stiffness_n_m)?;
    let one = |side: Side| -> Result<SideResult, LateralError> {
        let rotation_rad = match side {
            Side::Left => core::f64::consts::FRAC_PI_2,
            Side::Right => -core::f64::consts::FRAC_PI_2,
        };
        let platform = platform_outcome(vehicle, contacts, rotation_rad)?;
        let mut sprung = [None; MAX_STIFFNESSES];
        for (slot, &k) in sprung.iter_mut().zip(stiffness_n_m) {
            let c = ContactSpec {
                stiffness_n_m: [Some(k); 4],
                ..*contacts
            };
            *slot = Some((k, platform_outcome(vehicle, &c, rotation_rad)?));
        }
        let verdict = match platform {
            PlatformOutcome::Tips(a) => Verdict::of(a >= threshold_rad),
            PlatformOutcome::Stands => Verdict::Pass,
            PlatformOutcome::RollsAway(_) => {
                Verdict::NotChecked("the tractor rolls away on its wheels: brake the rear wheels")
            }
            PlatformOutcome::HeldByFriction => Verdict::NotChecked(
                "the free joint is held by braked wheels: give wheels that roll",
            ),
        };
        Ok(SideResult {
            side,
            rotation_rad,
            platform,
            iso_soa_rad: iso_soa_rad(vehicle, side),
            sprung,
            verdict,
        })
    };
    Ok(LateralResult {
        sides: [one(Side::Left)?, one(Side::Right)?],
        threshold_rad,
    })
}

/// The threshold (1 to 89 degrees) and the tyre stiffnesses (at most
/// [`MAX_STIFFNESSES`], each a tyre's radial stiffness as a vehicle file
/// takes it) checked, as [`lateral`] checks them.
pub fn check_settings(threshold_rad: f64, stiffness_n_m: &[f64]) -> Result<(), InputError> {
    super::within(
        P,
        "threshold",
        threshold_rad.to_degrees(),
        1.0,
        89.0,
        "degrees",
    )?;
    if stiffness_n_m.len() > MAX_STIFFNESSES {
        return Err(InputError::Inconsistent {
            procedure: P,
            what: "at most four tyre stiffnesses are tried",
        });
    }
    for &k in stiffness_n_m {
        super::within(
            P,
            "tyre_stiffness_n_m",
            k,
            crate::vehicle::MIN_TYRE_STIFFNESS_N_M,
            crate::vehicle::MAX_TYRE_STIFFNESS_N_M,
            "N/m",
        )?;
    }
    Ok(())
}

fn platform_outcome(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    rotation_rad: f64,
) -> Result<PlatformOutcome, LateralError> {
    match platform_test(vehicle, contacts, rotation_rad, [0.0; 4], None, |_| {}) {
        Ok(r) => Ok(match r.overturn.loss() {
            Some(e) if e.kind == EventKind::RollsAway => PlatformOutcome::RollsAway(e.angle_rad),
            Some(e) => PlatformOutcome::Tips(e.angle_rad),
            None => PlatformOutcome::Stands,
        }),
        Err(PlatformTestError::Tilt(TiltError::Overturn(OverturnError::HeldByFriction))) => {
            Ok(PlatformOutcome::HeldByFriction)
        }
        Err(e) => Err(e.into()),
    }
}

/// The static overturning angle as tipover reads ISO 16231-2, rad (see the
/// module's text), for the side downhill.
pub fn iso_soa_rad(vehicle: &Vehicle, side: Side) -> f64 {
    let stance = vehicle.stance_straight();
    let centre = |i: usize| {
        let c = stance.contacts[i];
        let m = (c.a + c.b) * 0.5;
        DVec3::new(m.x, m.y, 0.0)
    };
    // Contacts: rear left, rear right, front left, front right.
    let (rear, front) = match side {
        Side::Left => (centre(0), centre(2)),
        Side::Right => (centre(1), centre(3)),
    };
    let front_axle_centre = (centre(2) + centre(3)) * 0.5;
    let rear_axle_centre = (centre(0) + centre(1)) * 0.5;
    let far = match vehicle {
        Vehicle::Conventional(c) => match c.spec().front_axle.pivot {
            Some(p) => front_axle_centre + DVec3::Z * p.height_m,
            None => front,
        },
        Vehicle::Articulated(a) => match a.spec().roll_joint {
            Some(j) => {
                let along = (front_axle_centre - rear_axle_centre).normalize_or_zero();
                rear_axle_centre + along * a.spec().rear.joint_to_axle_m + DVec3::Z * j.height_m
            }
            None => front,
        },
    };
    let u = (far - rear).normalize_or_zero();
    let r = stance.cg_m - rear;
    let r_perp = r - u * r.dot(u);
    let up = (DVec3::Z - u * u.z).normalize_or_zero();
    let out = u.cross(up);
    libm::atan2(r_perp.dot(out).abs(), r_perp.dot(up))
}
