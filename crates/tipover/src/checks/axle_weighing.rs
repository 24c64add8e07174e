//! The centre of gravity from axle weighing (MODEL section 14.1): the axle
//! (or wheel) loads on level ground give the centre of gravity's position
//! along and across the vehicle; the loads with the front wheels raised on
//! blocks give its height.
//!
//! With the front wheels lifted H on blocks the vehicle turns about the rear
//! axle's centre (its wheels roll), so the line between the axle centres
//! rises by H plus the difference of the loaded radii over the wheelbase L:
//! sin(theta) = (H + r_front - r_rear) / L, which is H / L for equal radii.
//! Moments about the rear contact give, for the front axle's load over the
//! weight, (a - c tan(theta)) / L at every pitch theta, where a and c are
//! the centre of gravity's coordinates along the axle line and across it
//! from the rear axle centre. Two pitches give c and a; the height above the
//! ground is r_rear + a sin(theta0) + c cos(theta0) at the level pitch theta0,
//! which for equal radii is h = r + L (F0 - F1) / (W tan(theta)).
//!
//! Every scale reading is taken to err uniformly within half the scale's
//! resolution E (standard deviation E / sqrt(12)), independently; the lift
//! H to err with a given standard deviation. The uncertainties are
//! propagated to first order (central differences of the solution). The
//! height's goes as 1 / tan(theta): a small lift on a coarse scale gives a
//! height that means little, and the result says so.

use super::{within, Clause, InputError, Procedure, MAX_LENGTH_M, MAX_LOAD_N};

const P: Procedure = Procedure::AxleWeighing;

/// The document and clause followed.
pub const CLAUSE: Clause = Clause {
    document:
        "ISO 16231-2:2015, Self-propelled agricultural machinery - Assessment of stability - Part 2",
    clause: "clause 4, determination of the centre of gravity (axle weighing, one axle raised)",
    status: "the clause's text was not found; the weighing formula is the moment balance of the \
             weighing method as taught for tractor testing (h = r + L (F0 - F1) / (W tan theta), \
             sin theta = H / L); the uncertainty is tipover's own first-order propagation of the \
             scale's resolution and the lift's uncertainty",
};

/// A height uncertain by more than this is flagged as from too small a lift
/// for the scale, m (1 cm: on a tractor 1 m wide at the wheels and 0.8 m
/// high it moves the static overturning angle by about 0.4 degree).
pub const MAX_HEIGHT_SD_M: f64 = 0.01;

/// Least pitch the lift may give, rad (0.5 degree: below it the height is
/// little more than the scale's noise over tan(theta)).
pub const MIN_LIFT_RAD: f64 = 0.5 * core::f64::consts::PI / 180.0;
/// Largest pitch the lift may give, rad (45 degrees).
pub const MAX_LIFT_RAD: f64 = core::f64::consts::FRAC_PI_4;

/// The loads on level ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LevelLoads {
    /// The two axles' loads, N.
    Axles {
        /// Front axle, N.
        front_n: f64,
        /// Rear axle, N.
        rear_n: f64,
    },
    /// Each wheel's load, N, with the tracks between the contact centres
    /// (for the lateral position).
    Wheels {
        /// Rear left, rear right, front left, front right, N.
        loads_n: [f64; 4],
        /// Front track, m.
        front_track_m: f64,
        /// Rear track, m.
        rear_track_m: f64,
    },
}

/// One axle weighing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weighing {
    /// Wheelbase, m.
    pub wheelbase_m: f64,
    /// Loaded radius of the rear wheels, m.
    pub rear_loaded_radius_m: f64,
    /// Loaded radius of the front wheels, m.
    pub front_loaded_radius_m: f64,
    /// Loads on level ground.
    pub level: LevelLoads,
    /// How high the front wheels are lifted on blocks, m.
    pub raised_front_m: f64,
    /// Rear axle load with the front raised, N.
    pub raised_rear_n: f64,
    /// Resolution of the scale, N (0 for an exact one).
    pub scale_resolution_n: f64,
    /// Standard deviation of the lift, m (0 when exact).
    pub lift_sd_m: f64,
}

/// The centre of gravity found, each value with its standard deviation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentreOfGravity {
    /// Weight on level ground, N.
    pub weight_n: f64,
    /// Forward of the rear axle centre, m.
    pub forward_m: f64,
    /// Its standard deviation, m.
    pub forward_sd_m: f64,
    /// Left of the centre line, m (per-wheel loads only).
    pub left_m: Option<f64>,
    /// Its standard deviation, m.
    pub left_sd_m: Option<f64>,
    /// Height above the ground, m.
    pub height_m: f64,
    /// Its standard deviation, m.
    pub height_sd_m: f64,
    /// Pitch of the axle line with the front raised, rad.
    pub lift_rad: f64,
    /// True when the height's standard deviation exceeds
    /// [`MAX_HEIGHT_SD_M`]: the lift is too small for the scale.
    pub lift_too_small: bool,
    /// The lift that would bring the height's standard deviation to
    /// [`MAX_HEIGHT_SD_M`] on the same scale, m (`None` where no lift up to
    /// 45 degrees would).
    pub lift_for_max_sd_m: Option<f64>,
}

/// The readings that err: level loads (two or four), the raised rear load,
/// and the lift.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Readings {
    level_n: [f64; 4],
    raised_rear_n: f64,
    raised_front_m: f64,
}

/// Solve a weighing: the centre of gravity and its uncertainty.
pub fn centre_of_gravity(w: &Weighing) -> Result<CentreOfGravity, InputError> {
    check(w)?;
    let r = readings(w);
    let (forward_m, left_m, height_m, lift_rad) = solve(w, &r)?;
    // First-order propagation: central differences per erring reading.
    let scale_sd = w.scale_resolution_n / libm::sqrt(12.0);
    let n_level = match w.level {
        LevelLoads::Axles { .. } => 2,
        LevelLoads::Wheels { .. } => 4,
    };
    let mut var = [0.0f64; 3];
    let mut add = |r1: Readings, r2: Readings, step: f64, sd: f64| -> Result<(), InputError> {
        if sd <= 0.0 {
            return Ok(());
        }
        let a = solve(w, &r1)?;
        let b = solve(w, &r2)?;
        for (k, (x, y)) in [
            (a.0, b.0),
            (a.1.unwrap_or(0.0), b.1.unwrap_or(0.0)),
            (a.2, b.2),
        ]
        .into_iter()
        .enumerate()
        {
            let d = (x - y) / (2.0 * step);
            var[k] += d * d * sd * sd;
        }
        Ok(())
    };
    let load_step = (r.raised_rear_n.abs() * 1e-6).max(1e-3);
    for i in 0..n_level {
        let (mut up, mut down) = (r, r);
        up.level_n[i] += load_step;
        down.level_n[i] -= load_step;
        add(up, down, load_step, scale_sd)?;
    }
    let (mut up, mut down) = (r, r);
    up.raised_rear_n += load_step;
    down.raised_rear_n -= load_step;
    add(up, down, load_step, scale_sd)?;
    let lift_step = 1e-6 * w.wheelbase_m;
    let (mut up, mut down) = (r, r);
    up.raised_front_m += lift_step;
    down.raised_front_m -= lift_step;
    add(up, down, lift_step, w.lift_sd_m)?;
    let height_sd_m = libm::sqrt(var[2]);
    // The height's deviation goes as 1 / tan(theta) (to first order in the
    // scale's part; the lift's part is scaled alike, which errs on the safe
    // side for the lift asked for).
    let lift_for_max_sd_m = (height_sd_m > 0.0)
        .then(|| {
            let t = libm::tan(lift_rad) * height_sd_m / MAX_HEIGHT_SD_M;
            let theta = libm::atan(t);
            (theta <= MAX_LIFT_RAD).then(|| {
                w.wheelbase_m * libm::sin(theta)
                    - (w.front_loaded_radius_m - w.rear_loaded_radius_m)
            })
        })
        .flatten();
    Ok(CentreOfGravity {
        weight_n: r.level_n.iter().sum(),
        forward_m,
        forward_sd_m: libm::sqrt(var[0]),
        left_m,
        left_sd_m: left_m.map(|_| libm::sqrt(var[1])),
        height_m,
        height_sd_m,
        lift_rad,
        lift_too_small: height_sd_m > MAX_HEIGHT_SD_M,
        lift_for_max_sd_m,
    })
}

fn readings(w: &Weighing) -> Readings {
    let level_n = match w.level {
        // Axle loads as two readings: the first two slots are front and rear.
        LevelLoads::Axles { front_n, rear_n } => [front_n, rear_n, 0.0, 0.0],
        LevelLoads::Wheels { loads_n, .. } => loads_n,
    };
    Readings {
        level_n,
        raised_rear_n: w.raised_rear_n,
        raised_front_m: w.raised_front_m,
    }
}

/// Forward, left (per-wheel loads), height, and the lift's pitch.
fn solve(w: &Weighing, r: &Readings) -> Result<(f64, Option<f64>, f64, f64), InputError> {
    let l = w.wheelbase_m;
    let (front, rear, left) = match w.level {
        LevelLoads::Axles { .. } => (r.level_n[0], r.level_n[1], None),
        LevelLoads::Wheels {
            front_track_m,
            rear_track_m,
            ..
        } => {
            let [rl, rr, fl, fr] = r.level_n;
            let weight = rl + rr + fl + fr;
            let left = ((rl - rr) * rear_track_m + (fl - fr) * front_track_m) / (2.0 * weight);
            (fl + fr, rl + rr, Some(left))
        }
    };
    let weight = front + rear;
    let dr = w.front_loaded_radius_m - w.rear_loaded_radius_m;
    let theta0 = libm::asin(dr / l);
    let s1 = (dr + r.raised_front_m) / l;
    if !(s1.abs() < 1.0) {
        return Err(InputError::Inconsistent {
            procedure: P,
            what: "the lift and the loaded radii put the front axle centre higher above the rear one than the wheelbase",
        });
    }
    let theta1 = libm::asin(s1);
    let raised_front = weight - r.raised_rear_n;
    let (t0, t1) = (libm::tan(theta0), libm::tan(theta1));
    // F / W = (a - c tan(theta)) / L at both pitches.
    let c = l * (front - raised_front) / (weight * (t1 - t0));
    let a = l * front / weight + c * t0;
    let forward = a * libm::cos(theta0) - c * libm::sin(theta0);
    let height = w.rear_loaded_radius_m + a * libm::sin(theta0) + c * libm::cos(theta0);
    Ok((forward, left, height, theta1 - theta0))
}

/// The weighing's inputs checked, as [`centre_of_gravity`] checks them
/// first: each within its range, and together a lift of 0.5 to 45 degrees
/// with the front wheels carrying a part of the weight.
pub fn check(w: &Weighing) -> Result<(), InputError> {
    within(P, "wheelbase_m", w.wheelbase_m, 0.1, MAX_LENGTH_M, "m")?;
    within(P, "loaded_radius_m", w.rear_loaded_radius_m, 0.01, 5.0, "m")?;
    within(
        P,
        "front_loaded_radius_m",
        w.front_loaded_radius_m,
        0.01,
        5.0,
        "m",
    )?;
    within(P, "raised_front_m", w.raised_front_m, 1e-3, 5.0, "m")?;
    within(P, "raised_rear_n", w.raised_rear_n, 1.0, MAX_LOAD_N, "N")?;
    within(P, "scale_resolution_n", w.scale_resolution_n, 0.0, 1e5, "N")?;
    within(P, "lift_sd_m", w.lift_sd_m, 0.0, 0.1, "m")?;
    let weight = match w.level {
        LevelLoads::Axles { front_n, rear_n } => {
            within(P, "level_front_n", front_n, 1.0, MAX_LOAD_N, "N")?;
            within(P, "level_rear_n", rear_n, 1.0, MAX_LOAD_N, "N")?;
            front_n + rear_n
        }
        LevelLoads::Wheels {
            loads_n,
            front_track_m,
            rear_track_m,
        } => {
            const NAMES: [&str; 4] = [
                "level_rear_left_n",
                "level_rear_right_n",
                "level_front_left_n",
                "level_front_right_n",
            ];
            for (name, v) in NAMES.into_iter().zip(loads_n) {
                within(P, name, v, 0.5, MAX_LOAD_N, "N")?;
            }
            within(P, "front_track_m", front_track_m, 0.1, MAX_LENGTH_M, "m")?;
            within(P, "rear_track_m", rear_track_m, 0.1, MAX_LENGTH_M, "m")?;
            loads_n.iter().sum()
        }
    };
    if w.raised_rear_n >= weight {
        return Err(InputError::Inconsistent {
            procedure: P,
            what: "the rear axle's load with the front raised is the whole weight or more: the front wheels carry nothing",
        });
    }
    let dr = w.front_loaded_radius_m - w.rear_loaded_radius_m;
    if dr.abs() >= 0.5 * w.wheelbase_m {
        return Err(InputError::Inconsistent {
            procedure: P,
            what: "the loaded radii differ by half the wheelbase or more",
        });
    }
    let lift = libm::asin(((dr + w.raised_front_m) / w.wheelbase_m).clamp(-1.0, 1.0))
        - libm::asin(dr / w.wheelbase_m);
    if !(MIN_LIFT_RAD..=MAX_LIFT_RAD).contains(&lift) {
        return Err(InputError::OutOfRange {
            procedure: P,
            input: "raised_front_m (as the pitch it gives)",
            value: lift.to_degrees(),
            min: MIN_LIFT_RAD.to_degrees(),
            max: MAX_LIFT_RAD.to_degrees(),
            unit: "degrees",
        });
    }
    Ok(())
}
