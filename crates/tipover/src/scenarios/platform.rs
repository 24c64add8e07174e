//! A tilting-platform test (as in ISO 16231-2 and at test stations): the
//! vehicle stands straight on the platform's deck, optionally on four
//! plates at different heights, rotated on the deck so that its heading
//! from the platform's uphill direction is `rotation`; the deck tilts from
//! level. Every step's wheel loads and joint angle, the events and the
//! overturn come from the statics core.

use glam::DVec2;

use super::tilt::{tilt_on, TiltError, TiltResult, TiltStep};
use crate::ground::{Platform, PlatformError};
use crate::mechanics::ContactSpec;
use crate::vehicle::Vehicle;

/// Why a platform test cannot be run.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PlatformTestError {
    /// The plates are out of range.
    #[error(transparent)]
    Platform(#[from] PlatformError),
    /// The tilt could not be followed.
    #[error(transparent)]
    Tilt(#[from] TiltError),
}

/// The test at the deck tilt `tilt_rad`, from the steps of the
/// continuation (in rising order): the step at that tilt, or loads and joint
/// angle interpolated linearly between the two steps around it (the lifted
/// tyres of the later one). `None` beyond the last step (past the overturn).
/// `tipover platform` and the Python package print these.
pub fn step_at(steps: &[TiltStep], tilt_rad: f64) -> Option<TiltStep> {
    let a = tilt_rad;
    let k = steps.iter().position(|s| s.tilt_rad >= a - 1e-12)?;
    Some(if k == 0 || (steps[k].tilt_rad - a).abs() < 1e-12 {
        steps[k]
    } else {
        let (p, q) = (steps[k - 1], steps[k]);
        let f = (a - p.tilt_rad) / (q.tilt_rad - p.tilt_rad);
        TiltStep {
            tilt_rad: a,
            loads_n: core::array::from_fn(|i| p.loads_n[i] + f * (q.loads_n[i] - p.loads_n[i])),
            joint_rad: p.joint_rad + f * (q.joint_rad - p.joint_rad),
            lifted: q.lifted,
        }
    })
}

/// Run the test: `plates_m` are the plates' heights under the rear left,
/// rear right, front left and front right wheel (zero for a plain deck).
/// `on_step` sees each step of the continuation.
pub fn platform_test(
    vehicle: &Vehicle,
    contacts: &ContactSpec,
    rotation_from_uphill_rad: f64,
    plates_m: [f64; 4],
    friction: Option<f64>,
    on_step: impl FnMut(TiltStep),
) -> Result<TiltResult, PlatformTestError> {
    let centre = vehicle_centre(vehicle);
    let deck = Platform::new(centre, DVec2::X, plates_m)?;
    Ok(tilt_on(
        vehicle,
        contacts,
        &deck,
        rotation_from_uphill_rad,
        friction,
        on_step,
    )?)
}

/// The middle of the four contact centres, standing straight (where the
/// plates meet).
fn vehicle_centre(vehicle: &Vehicle) -> DVec2 {
    let s = vehicle.stance_straight();
    s.contacts.iter().map(|c| (c.a + c.b) * 0.5).sum::<DVec2>() / 4.0
}
