//! The centre of gravity from axle weighing (`tipover check cog`, MODEL
//! section 14.1): the request, from arguments or a measurement file; its
//! report; and the vehicle file with the weighed centre of gravity written
//! into it.

use std::path::Path;

use tipover::checks::axle_weighing::{
    self, centre_of_gravity, CentreOfGravity, LevelLoads, Weighing,
};
use tipover::checks::Procedure;
use tipover::vehicle::Vehicle;
use tipover::STANDARD_GRAVITY_M_S2;

use super::{refused, Item, Note, Report};
use crate::error::{Arg, RequestError, Value};
use crate::shown;
use crate::vehicle::{parse, read_text, LoadError};

/// A weighing as given (by flags, keyword arguments or a measurement
/// file): what is needed, and each value's range, is checked by
/// [`CogRequest::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct Weighed {
    /// Wheelbase, m.
    pub wheelbase_m: Option<f64>,
    /// Loaded radius of the rear wheels (and of the front ones unless
    /// given), m.
    pub loaded_radius_m: Option<f64>,
    /// Loaded radius of the front wheels, m.
    pub front_loaded_radius_m: Option<f64>,
    /// Front axle load on level ground, N.
    pub level_front_n: Option<f64>,
    /// Rear axle load on level ground, N.
    pub level_rear_n: Option<f64>,
    /// The wheel loads on level ground instead, N (rear left, rear right,
    /// front left, front right).
    pub level_wheels_n: Option<Vec<f64>>,
    /// Front track, m (with the wheel loads).
    pub front_track_m: Option<f64>,
    /// Rear track, m (with the wheel loads).
    pub rear_track_m: Option<f64>,
    /// How high the front wheels are lifted on blocks, m.
    pub raised_front_m: Option<f64>,
    /// Rear axle load with the front raised, N.
    pub raised_rear_n: Option<f64>,
    /// The scale's resolution, N (0 when not given).
    pub scale_resolution_n: Option<f64>,
    /// Standard deviation of the lift, m (0 when not given).
    pub lift_sd_m: Option<f64>,
}

/// An axle weighing, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CogRequest {
    weighing: Weighing,
}

impl CogRequest {
    /// The weighing of `w`: wheelbase, loaded radius, the lift and the
    /// raised rear load needed; the level loads as both axles' or the four
    /// wheels' (then with both tracks); each value in the range the
    /// procedure takes, and together a lift of 0.5 to 45 degrees with the
    /// front wheels carrying a part of the weight.
    pub fn new(w: &Weighed) -> Result<Self, RequestError> {
        let need = |v: Option<f64>, arg: Arg| {
            v.ok_or_else(|| {
                RequestError::whole(arg, "the weighing needs it (or a measurement file)")
            })
        };
        let level = match (w.level_front_n, w.level_rear_n, &w.level_wheels_n) {
            (Some(front_n), Some(rear_n), None) => LevelLoads::Axles { front_n, rear_n },
            (None, None, Some(loads)) => {
                let &[rl, rr, fl, fr] = loads.as_slice() else {
                    return Err(RequestError::whole(
                        Arg::LevelWheelsN,
                        format!(
                            "four loads are needed (rear left, rear right, front left, front right), {} given",
                            loads.len()
                        ),
                    ));
                };
                let track = |v: Option<f64>, arg| {
                    v.ok_or_else(|| {
                        RequestError::whole(
                            arg,
                            "is needed with the wheel loads (for the lateral position)",
                        )
                    })
                };
                LevelLoads::Wheels {
                    loads_n: [rl, rr, fl, fr],
                    front_track_m: track(w.front_track_m, Arg::FrontTrackM)?,
                    rear_track_m: track(w.rear_track_m, Arg::RearTrackM)?,
                }
            }
            _ => return Err(RequestError::whole(
                Arg::LevelLoads,
                "the loads on level ground are needed: both axles', or the four wheels' instead",
            )),
        };
        let radius = need(w.loaded_radius_m, Arg::LoadedRadiusM)?;
        let weighing = Weighing {
            wheelbase_m: need(w.wheelbase_m, Arg::WheelbaseM)?,
            rear_loaded_radius_m: radius,
            front_loaded_radius_m: w.front_loaded_radius_m.unwrap_or(radius),
            level,
            raised_front_m: need(w.raised_front_m, Arg::RaisedFrontM)?,
            raised_rear_n: need(w.raised_rear_n, Arg::RaisedRearN)?,
            scale_resolution_n: w.scale_resolution_n.unwrap_or(0.0),
            lift_sd_m: w.lift_sd_m.unwrap_or(0.0),
        };
        axle_weighing::check(&weighing).map_err(refused)?;
        Ok(Self { weighing })
    }

    /// The weighing of a measurement file (TOML, at most 1 MiB; see
    /// `vehicles/README.md`), its errors naming the file and its field.
    pub fn read(path: &Path) -> Result<Self, LoadError> {
        let origin = path.display().to_string();
        let text = read_text(path, "measurement file")?;
        let m: MeasureFile = toml::from_str(&text)
            .map_err(|e| LoadError(format!("{origin}: measurement file: {e}")))?;
        let l = &m.level;
        let wheels = [
            l.rear_left_n,
            l.rear_right_n,
            l.front_left_n,
            l.front_right_n,
        ];
        let level_wheels_n = match wheels {
            [None, None, None, None] => None,
            [Some(rl), Some(rr), Some(fl), Some(fr)] => Some(vec![rl, rr, fl, fr]),
            _ => {
                return Err(LoadError(format!(
                    "{origin}: `[level]` takes either `front_n` and `rear_n`, or all four of \
                     `rear_left_n`, `rear_right_n`, `front_left_n`, `front_right_n` with \
                     `front_track_m` and `rear_track_m`"
                )))
            }
        };
        Self::new(&Weighed {
            wheelbase_m: Some(m.wheelbase_m),
            loaded_radius_m: Some(m.loaded_radius_m),
            front_loaded_radius_m: m.front_loaded_radius_m,
            level_front_n: l.front_n,
            level_rear_n: l.rear_n,
            level_wheels_n,
            front_track_m: l.front_track_m,
            rear_track_m: l.rear_track_m,
            raised_front_m: Some(m.raised.front_m),
            raised_rear_n: Some(m.raised.rear_n),
            scale_resolution_n: m.scale_resolution_n,
            lift_sd_m: m.lift_sd_m,
        })
        .map_err(|e| LoadError(in_file(&origin, &e)))
    }

    /// The weighing.
    pub fn weighing(&self) -> &Weighing {
        &self.weighing
    }
}

/// The axle-weighing measurement file.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct MeasureFile {
    wheelbase_m: f64,
    loaded_radius_m: f64,
    front_loaded_radius_m: Option<f64>,
    scale_resolution_n: Option<f64>,
    lift_sd_m: Option<f64>,
    level: LevelFile,
    raised: RaisedFile,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LevelFile {
    front_n: Option<f64>,
    rear_n: Option<f64>,
    rear_left_n: Option<f64>,
    rear_right_n: Option<f64>,
    front_left_n: Option<f64>,
    front_right_n: Option<f64>,
    front_track_m: Option<f64>,
    rear_track_m: Option<f64>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RaisedFile {
    front_m: f64,
    rear_n: f64,
}

/// A request's error as the measurement file `origin` has it: its field.
fn in_file(origin: &str, e: &RequestError) -> String {
    const WHEELS: [&str; 4] = [
        "level.rear_left_n",
        "level.rear_right_n",
        "level.front_left_n",
        "level.front_right_n",
    ];
    let field = match e.arg {
        Arg::WheelbaseM => "wheelbase_m",
        Arg::LoadedRadiusM => "loaded_radius_m",
        Arg::FrontLoadedRadiusM => "front_loaded_radius_m",
        Arg::LevelFrontN => "level.front_n",
        Arg::LevelRearN => "level.rear_n",
        Arg::LevelWheelsN => e.at.map_or("[level]", |i| WHEELS[i.min(3)]),
        Arg::FrontTrackM => "level.front_track_m",
        Arg::RearTrackM => "level.rear_track_m",
        Arg::RaisedFrontM => "raised.front_m",
        Arg::RaisedRearN => "raised.rear_n",
        Arg::ScaleResolutionN => "scale_resolution_n",
        Arg::LiftSdM => "lift_sd_m",
        Arg::LevelLoads => "[level]",
        _ => return format!("{origin}: {}", e.rule),
    };
    match e.value {
        Value::Number(x) => format!("{origin}: `{field}` = {}: {}", shown(x), e.rule),
        _ => format!("{origin}: `{field}`: {}", e.rule),
    }
}

/// A weighing solved: the report, and the centre of gravity to write into a
/// vehicle file.
#[derive(Clone, Debug, PartialEq)]
pub struct CogRun {
    /// What the procedure found.
    pub report: Report,
    /// The centre of gravity, SI.
    pub centre: CentreOfGravity,
}

/// Solve the weighing of `request`.
pub fn run(request: &CogRequest) -> Result<CogRun, RequestError> {
    let w = &request.weighing;
    let c = centre_of_gravity(w).map_err(refused)?;
    let mut inputs = vec![
        ("wheelbase_m", Item::given(w.wheelbase_m)),
        ("loaded_radius_m", Item::given(w.rear_loaded_radius_m)),
        (
            "front_loaded_radius_m",
            Item::given(w.front_loaded_radius_m),
        ),
    ];
    match w.level {
        LevelLoads::Axles { front_n, rear_n } => {
            inputs.push(("level_front_n", Item::given(front_n)));
            inputs.push(("level_rear_n", Item::given(rear_n)));
        }
        LevelLoads::Wheels {
            loads_n,
            front_track_m,
            rear_track_m,
        } => {
            inputs.push((
                "level_wheels_n",
                Item::List(loads_n.into_iter().map(Item::given).collect()),
            ));
            inputs.push(("front_track_m", Item::given(front_track_m)));
            inputs.push(("rear_track_m", Item::given(rear_track_m)));
        }
    }
    inputs.extend([
        ("raised_front_m", Item::given(w.raised_front_m)),
        ("raised_rear_n", Item::given(w.raised_rear_n)),
        ("scale_resolution_n", Item::given(w.scale_resolution_n)),
        ("lift_sd_m", Item::given(w.lift_sd_m)),
    ]);
    let results = vec![
        (
            "mass_kg",
            Item::number(c.weight_n / STANDARD_GRAVITY_M_S2, 3),
        ),
        ("forward_m", Item::number(c.forward_m, 6)),
        ("forward_sd_m", Item::number(c.forward_sd_m, 6)),
        ("left_m", Item::maybe(c.left_m, 6)),
        ("left_sd_m", Item::maybe(c.left_sd_m, 6)),
        ("height_m", Item::number(c.height_m, 6)),
        ("height_sd_m", Item::number(c.height_sd_m, 6)),
        ("lift_deg", Item::degrees(c.lift_rad)),
        ("lift_too_small", Item::Flag(c.lift_too_small)),
        ("lift_for_max_sd_m", Item::maybe(c.lift_for_max_sd_m, 6)),
    ];
    let mut notes = Vec::new();
    if c.lift_too_small {
        notes.push(Note::plain(format!(
            "the lift is too small for the scale: the height's standard deviation is {:.1} mm, more than {:.0} mm (it goes as 1 / tan of the lift angle, {:.2} degrees here){}",
            1e3 * c.height_sd_m,
            1e3 * axle_weighing::MAX_HEIGHT_SD_M,
            c.lift_rad.to_degrees(),
            c.lift_for_max_sd_m.map_or(String::new(), |h| format!("; a lift of about {h:.3} m would do"))
        )));
    }
    Ok(CogRun {
        report: Report {
            procedure: Procedure::AxleWeighing,
            title: "Centre of gravity from axle weighing",
            clause: axle_weighing::CLAUSE,
            inputs,
            results,
            verdict: None,
            notes,
        },
        centre: c,
    })
}

/// The vehicle file `text` (read from `origin`) with its `[cg]` and mass
/// replaced by the weighed ones, checked as a vehicle: a conventional
/// tractor without `[[mass]]` or `[[tank]]` entries (the weighing gives the
/// whole vehicle's centre of gravity).
pub fn with_centre(origin: &str, text: &str, c: &CentreOfGravity) -> Result<String, LoadError> {
    let file = parse(origin, text)?;
    let refuse = |why: &str| Err(LoadError(format!("{origin}: {why}")));
    if !matches!(file.vehicle, Vehicle::Conventional(_)) {
        return refuse("the weighed centre of gravity is written into a conventional tractor's [cg]; an articulated one has a centre of gravity per half");
    }
    if !file.added_masses.is_empty() || !file.tanks.is_empty() {
        return refuse("the vehicle file has [[mass]] or [[tank]] entries: the weighing gives the whole vehicle's centre of gravity; write it into a file without them");
    }
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| LoadError(format!("{origin}: vehicle file: {e}")))?;
    // Four decimals of a metre and two of a kilogram, never -0.
    let round = |x: f64, decimals: i32| {
        let k = 10f64.powi(decimals);
        (x * k).round() / k + 0.0
    };
    let mut cg = toml::Table::new();
    cg.insert(
        "forward_m".into(),
        toml::Value::Float(round(c.forward_m, 4)),
    );
    cg.insert(
        "left_m".into(),
        toml::Value::Float(round(c.left_m.unwrap_or(0.0), 4)),
    );
    cg.insert("height_m".into(), toml::Value::Float(round(c.height_m, 4)));
    table.insert("cg".into(), toml::Value::Table(cg));
    table.insert(
        "mass_kg".into(),
        toml::Value::Float(round(c.weight_n / STANDARD_GRAVITY_M_S2, 2)),
    );
    let written = toml::to_string(&table)
        .map_err(|e| LoadError(format!("{origin}: writing the vehicle file: {e}")))?;
    parse(origin, &written).map_err(|e| {
        LoadError(format!(
            "the vehicle with the weighed centre of gravity is not a valid vehicle: {}",
            e.0
        ))
    })?;
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weighed() -> Weighed {
        Weighed {
            wheelbase_m: Some(2.0),
            loaded_radius_m: Some(0.6),
            front_loaded_radius_m: None,
            level_front_n: Some(8000.0),
            level_rear_n: Some(12000.0),
            level_wheels_n: None,
            front_track_m: None,
            rear_track_m: None,
            raised_front_m: Some(0.3),
            raised_rear_n: Some(12600.0),
            scale_resolution_n: Some(10.0),
            lift_sd_m: None,
        }
    }

    #[test]
    fn what_is_missing_or_out_of_range_is_named() {
        assert!(CogRequest::new(&weighed()).is_ok());
        let e = CogRequest::new(&Weighed {
            loaded_radius_m: None,
            ..weighed()
        })
        .unwrap_err();
        assert_eq!(
            e.for_cli(),
            "--loaded-radius-m: the weighing needs it (or a measurement file)"
        );
        let e = CogRequest::new(&Weighed {
            level_front_n: None,
            ..weighed()
        })
        .unwrap_err();
        assert!(e
            .for_python()
            .starts_with("level_front_n and level_rear_n (or level_wheels_n): "));
        let e = CogRequest::new(&Weighed {
            wheelbase_m: Some(0.0),
            ..weighed()
        })
        .unwrap_err();
        assert_eq!(
            e.for_cli(),
            "--wheelbase-m 0: must be a finite number in [0.1, 100] m"
        );
        let e = CogRequest::new(&Weighed {
            raised_front_m: Some(0.001),
            ..weighed()
        })
        .unwrap_err();
        assert!(
            e.for_cli()
                .starts_with("--raised-front-m: as the pitch it gives, 0.0286"),
            "{}",
            e.for_cli()
        );
        let e = CogRequest::new(&Weighed {
            level_front_n: None,
            level_rear_n: None,
            level_wheels_n: Some(vec![5000.0, 5000.0, 4000.0]),
            ..weighed()
        })
        .unwrap_err();
        assert_eq!(e.arg, Arg::LevelWheelsN);
        let e = CogRequest::new(&Weighed {
            level_front_n: None,
            level_rear_n: None,
            level_wheels_n: Some(vec![5000.0, 5000.0, 4000.0, 4000.0]),
            front_track_m: Some(1.0),
            ..weighed()
        })
        .unwrap_err();
        assert_eq!(
            e.for_python(),
            "rear_track_m: is needed with the wheel loads (for the lateral position)"
        );
    }

    #[test]
    fn a_measurement_files_error_names_its_field() {
        let e = RequestError::number(Arg::RaisedRearN, -5.0, "must be positive");
        assert_eq!(
            in_file("m.toml", &e),
            "m.toml: `raised.rear_n` = -5: must be positive"
        );
    }
}
