//! The circle study: the rear axle centre driven round a circle on a plane
//! of each slope, at each angular position (MODEL section 4). The request
//! checks its limits when built; the sweep evaluates its points, through
//! the batch kernel for a rigid vehicle (the same numbers as the per-point
//! path, bit for bit) and point by point on the statics core otherwise.

use tipover::file::VehicleFile;
use tipover::measures::loads::WheelLoads;
use tipover::publication::paper_index::PaperSetup;
use tipover::scenarios::batch::{BatchError, CircleBatch, PhiAxes, SlopeGravity};
use tipover::scenarios::circle::{CircleError, CircleSetup, Motion};
use tipover::support::energy::EnergyMargin;
use tipover::support::stability::RollPart;
use tipover::support::stability::{EdgeSide, SupportPhase};
use tipover::vehicle::Steering;

use crate::codes;
use crate::error::{friction, within, Arg, RequestError};

/// Most points of one circle study: streamed (CSV) or written into arrays.
pub const MAX_POINTS: usize = 10_000_000;
/// Most points of a study held whole before it is written (one JSON document).
pub const MAX_HELD_POINTS: usize = 100_000;
/// Most points of a study on the statics core (a jointed or sprung vehicle,
/// or the wheel loads) in one call that shows no progress, each about 50 us
/// to 1 ms: a few minutes at most.
pub const MAX_CORE_POINTS: usize = 200_000;
/// Most slopes, or positions, of one study.
pub const MAX_AXIS: usize = 1_000_000;
/// Largest circle radius, m.
pub const MAX_RADIUS_M: f64 = 10_000.0;
/// Largest speed either way, m/s (180 km/h, far above any tractor).
pub const MAX_SPEED_M_S: f64 = 50.0;
/// Largest acceleration or braking, m/s^2 (about 5 g).
pub const MAX_ACCEL_M_S2: f64 = 50.0;
/// Largest friction coefficient (rubber on dry concrete is about 1).
pub const MAX_FRICTION: f64 = 10.0;

/// Which stability index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Index {
    /// The physical index: SI_i = 100 d_i(P) / d_i(P0) (MODEL section 6).
    Physical,
    /// The publication's construction (MODEL section 8).
    Paper,
}

impl Index {
    /// `"physical"` or `"paper"`.
    pub fn name(self) -> &'static str {
        match self {
            Index::Physical => "physical",
            Index::Paper => "paper",
        }
    }

    /// The index of its name.
    pub fn parse(name: &str) -> Result<Self, RequestError> {
        match name {
            "physical" => Ok(Index::Physical),
            "paper" => Ok(Index::Paper),
            other => Err(RequestError::text(
                Arg::Index,
                other,
                "the index is \"physical\" or \"paper\"",
            )),
        }
    }
}

/// The radius, checked: above 0, at most [`MAX_RADIUS_M`].
pub fn radius(radius_m: f64) -> Result<f64, RequestError> {
    if radius_m > 0.0 && radius_m <= MAX_RADIUS_M {
        Ok(radius_m)
    } else {
        Err(RequestError::number(
            Arg::Radius,
            radius_m,
            format!("the radius must be above 0 and at most {MAX_RADIUS_M} metres"),
        ))
    }
}

/// Slopes, checked: each at least 0 and below 90 degrees.
pub fn slopes(arg: Arg, slopes_deg: &[f64]) -> Result<(), RequestError> {
    match slopes_deg.iter().position(|s| !(0.0..90.0).contains(s)) {
        Some(i) => Err(RequestError::element(
            arg,
            i,
            slopes_deg[i],
            "each slope must be at least 0 and below 90 degrees",
        )),
        None => Ok(()),
    }
}

/// Every value of a sequence of angles finite, and at most [`MAX_AXIS`] of them.
pub(crate) fn angles(arg: Arg, values: &[f64]) -> Result<(), RequestError> {
    if values.len() > MAX_AXIS {
        return Err(RequestError::whole(
            arg,
            format!("{} values, more than the limit of {MAX_AXIS}", values.len()),
        ));
    }
    match values.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(RequestError::element(
            arg,
            i,
            values[i],
            "every value must be a finite number of degrees",
        )),
        None => Ok(()),
    }
}

/// A circle study, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct CircleRequest {
    radius_m: f64,
    slopes_deg: Vec<f64>,
    phis_deg: Vec<f64>,
    index: Index,
    motion: Motion,
    friction: Option<f64>,
}

impl CircleRequest {
    /// The study on a circle of `radius_m` (above 0, at most
    /// [`MAX_RADIUS_M`]) at each slope of `slopes_deg` (each in [0, 90)) and
    /// each position of `phis_deg` (finite; at most [`MAX_AXIS`] of each and
    /// [`MAX_POINTS`] in all), with `index`, driven at `speed_m_s` (at most
    /// [`MAX_SPEED_M_S`] either way) and `accel_m_s2` (at most
    /// [`MAX_ACCEL_M_S2`] either way; both 0 with the paper index) and,
    /// optionally, a friction coefficient (above 0, at most [`MAX_FRICTION`]).
    pub fn new(
        radius_m: f64,
        slopes_deg: Vec<f64>,
        phis_deg: Vec<f64>,
        index: Index,
        speed_m_s: f64,
        accel_m_s2: f64,
        friction_coefficient: Option<f64>,
    ) -> Result<Self, RequestError> {
        radius(radius_m)?;
        let friction = friction(friction_coefficient)?;
        angles(Arg::Slopes, &slopes_deg)?;
        slopes(Arg::Slopes, &slopes_deg)?;
        angles(Arg::Phis, &phis_deg)?;
        let request = Self {
            radius_m,
            slopes_deg,
            phis_deg,
            index,
            motion: Motion {
                speed_m_s,
                accel_m_s2,
            },
            friction,
        };
        request.check_points(MAX_POINTS, "")?;
        within(Arg::Speed, speed_m_s, -MAX_SPEED_M_S, MAX_SPEED_M_S, || {
            format!("the speed must be from -{MAX_SPEED_M_S} to {MAX_SPEED_M_S} m/s")
        })?;
        within(
            Arg::Accel,
            accel_m_s2,
            -MAX_ACCEL_M_S2,
            MAX_ACCEL_M_S2,
            || format!("the acceleration must be from -{MAX_ACCEL_M_S2} to {MAX_ACCEL_M_S2} m/s^2"),
        )?;
        if index == Index::Paper && request.motion != Motion::STILL {
            return Err(RequestError::text(
                Arg::Index,
                "paper",
                "speed and acceleration apply to the physical index only; the publication's construction is quasi-static",
            ));
        }
        Ok(request)
    }

    /// Slopes times positions within `limit`; `why` says what the limit is
    /// for (empty for the study's own).
    pub fn check_points(&self, limit: usize, why: &str) -> Result<(), RequestError> {
        let (ns, np) = (self.slopes_deg.len(), self.phis_deg.len());
        let points = self.points();
        if points > limit {
            return Err(RequestError::whole(
                Arg::Grid,
                format!(
                    "{ns} slopes times {np} positions make {points} points, more than the limit of {limit} points{why}"
                ),
            ));
        }
        Ok(())
    }

    /// Slopes times positions.
    pub fn points(&self) -> usize {
        self.slopes_deg.len().saturating_mul(self.phis_deg.len())
    }

    /// The radius, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// The slopes, degrees.
    pub fn slopes_deg(&self) -> &[f64] {
        &self.slopes_deg
    }

    /// The positions, degrees.
    pub fn phis_deg(&self) -> &[f64] {
        &self.phis_deg
    }

    /// The index.
    pub fn index(&self) -> Index {
        self.index
    }

    /// Speed and acceleration along the path.
    pub fn motion(&self) -> Motion {
        self.motion
    }

    /// The friction coefficient, if given.
    pub fn friction(&self) -> Option<f64> {
        self.friction
    }
}

/// What a sweep computes beyond SI and the edges.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Needs {
    /// Both tilt margins.
    pub margins: bool,
    /// The energy margins.
    pub energy: bool,
    /// The statics core's equilibrium: wheel loads, LTR, friction demand.
    pub loads: bool,
}

impl Needs {
    /// Everything.
    pub const ALL: Needs = Needs {
        margins: true,
        energy: true,
        loads: true,
    };
}

/// What a point does, with a friction coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// It neither slides nor tips.
    None,
    /// The friction demand exceeds the coefficient.
    Slides,
    /// The index of the support in force is below zero.
    Tips,
    /// Both.
    SlidesAndTips,
}

impl Failure {
    /// `none`, `slides`, `tips` or `slides+tips`.
    pub fn name(self) -> &'static str {
        match self {
            Failure::None => "none",
            Failure::Slides => "slides",
            Failure::Tips => "tips",
            Failure::SlidesAndTips => "slides+tips",
        }
    }
}

/// One point of the study. SI in percent, margins in degrees (NaN unless
/// asked for).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CirclePoint {
    /// Slope, degrees.
    pub slope_deg: f64,
    /// Angular position, degrees.
    pub phi_deg: f64,
    /// SI_roll of the chosen index, percent.
    pub si_roll: f64,
    /// SI_pitch of the chosen index, percent.
    pub si_pitch: f64,
    /// Smallest lateral tilt margin, degrees (physical, of the stance the index uses).
    pub roll_margin_deg: f64,
    /// Smallest front or rear tilt margin, degrees.
    pub pitch_margin_deg: f64,
    /// The lateral edge of the physical SI_roll.
    pub roll_edge: EdgeSide,
    /// The front or rear edge of the physical SI_pitch.
    pub pitch_edge: EdgeSide,
    /// The support in force.
    pub support: SupportPhase,
    /// The part that SI_roll refers to.
    pub roll_part: RollPart,
    /// The energy margins, when asked for and defined.
    pub energy: Option<EnergyMargin>,
    /// The wheel loads, when asked for and the core has an equilibrium.
    pub loads: Option<WheelLoads>,
    /// With a friction coefficient and the loads: whether it slides or tips.
    pub failure: Option<Failure>,
}

impl CirclePoint {
    /// Every number of the point finite (those not asked for aside), but
    /// for an infinite friction demand: no tyre that can carry the force
    /// along the heading bears (no friction holds the vehicle; it slides).
    fn is_finite(&self, needs: Needs) -> bool {
        let margins = !needs.margins
            || (self.roll_margin_deg.is_finite() && self.pitch_margin_deg.is_finite());
        self.si_roll.is_finite()
            && self.si_pitch.is_finite()
            && margins
            && self
                .energy
                .is_none_or(|e| e.roll_m.is_finite() && e.pitch_m.is_finite())
            && self.loads.is_none_or(|l| {
                l.normal_n.iter().all(|x| x.is_finite())
                    && l.ltr.is_finite()
                    && l.friction_demand >= 0.0
            })
    }
}

/// Why a point has no row.
pub const NOT_FINITE: &str = "a result is not a finite number: this point cannot be computed";

/// The outputs of one slope of the kernel: as long as the positions each;
/// margins in degrees.
#[derive(Debug)]
pub struct KernelRow<'a> {
    /// SI_roll, percent.
    pub si_roll: &'a mut [f64],
    /// SI_pitch, percent.
    pub si_pitch: &'a mut [f64],
    /// Codes of the lateral edges ([`codes::EDGE_NAMES`]).
    pub roll_edge: &'a mut [i8],
    /// Codes of the front and rear edges.
    pub pitch_edge: &'a mut [i8],
    /// Both tilt margins, degrees, when asked for.
    pub margins_deg: Option<(&'a mut [f64], &'a mut [f64])>,
}

/// A circle study ready to be evaluated.
#[derive(Debug)]
pub struct CircleSweep<'a> {
    request: &'a CircleRequest,
    physical: CircleSetup,
    paper: Option<PaperSetup>,
    batch: Option<CircleBatch>,
    /// Each position's body axes (for the kernel).
    axes: Vec<PhiAxes>,
    /// Each slope's gravity (for the kernel).
    gravity: Vec<Result<SlopeGravity, CircleError>>,
}

/// A vehicle that cannot be driven round the circle asked for.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The physical index's setup (a radius below the minimum, say).
    #[error(transparent)]
    Circle(#[from] CircleError),
    /// The paper index's setup.
    #[error(transparent)]
    Paper(#[from] tipover::publication::paper_index::PaperError),
    /// The kernel refused the vehicle or the motion.
    #[error(transparent)]
    Batch(#[from] BatchError),
    /// The steering for the radius.
    #[error(transparent)]
    Kinematics(#[from] tipover::vehicle::KinematicsError),
}

impl<'a> CircleSweep<'a> {
    /// The study of `request` for the vehicle of `file` (its contacts as
    /// the file gives them).
    pub fn new(file: &VehicleFile, request: &'a CircleRequest) -> Result<Self, SweepError> {
        let vehicle = &file.vehicle;
        let r = request.radius_m;
        let (physical, paper) = match request.index {
            Index::Physical => (
                CircleSetup::with_contacts(vehicle, r, vehicle.steady_turn(r)?, &file.contacts)?,
                None,
            ),
            Index::Paper => {
                let paper = PaperSetup::new(vehicle, r)?;
                (
                    CircleSetup::with_contacts(vehicle, r, paper.steering(), &file.contacts)?,
                    Some(paper),
                )
            }
        };
        let batch = match CircleBatch::new(&physical, request.motion) {
            Ok(b) => Some(b),
            Err(BatchError::NotRigid) => None,
            Err(e) => return Err(e.into()),
        };
        let (axes, gravity) = if batch.is_some() {
            // The positions are checked finite, so each has its axes.
            let axes = request
                .phis_deg
                .iter()
                .map(|p| PhiAxes::new(p.to_radians()))
                .collect::<Result<_, _>>()?;
            let gravity = request
                .slopes_deg
                .iter()
                .map(|s| SlopeGravity::new(s.to_radians()))
                .collect();
            (axes, gravity)
        } else {
            (Vec::new(), Vec::new())
        };
        Ok(Self {
            request,
            physical,
            paper,
            batch,
            axes,
            gravity,
        })
    }

    /// The request.
    pub fn request(&self) -> &CircleRequest {
        self.request
    }

    /// True when the points go through the batch kernel (a rigid vehicle).
    pub fn is_kernel(&self) -> bool {
        self.batch.is_some()
    }

    /// True when the points need the statics core (a jointed or sprung
    /// vehicle, or the loads).
    pub fn needs_core(&self, needs: Needs) -> bool {
        self.batch.is_none() || needs.loads
    }

    /// The steering used, degrees: (left wheel, right wheel, articulation),
    /// positive left.
    pub fn steering_deg(&self) -> (f64, f64, f64) {
        match self.physical.steering() {
            Steering::Wheels(w) => (w.left_rad.to_degrees(), w.right_rad.to_degrees(), 0.0),
            Steering::Articulation { angle_rad } => (0.0, 0.0, angle_rad.to_degrees()),
        }
    }

    /// The slope `i`'s SI and edges (and margins) at every position, by the
    /// kernel straight into `out`: the plain case, a rigid vehicle's
    /// physical index. Returns `None` when the kernel does not apply (the
    /// caller then evaluates each [`Self::point`]), else whether every
    /// value written is finite.
    pub fn kernel_row(&self, i: usize, out: KernelRow<'_>) -> Option<bool> {
        let (Some(b), None, Some(Ok(g))) = (&self.batch, &self.paper, self.gravity.get(i)) else {
            return None;
        };
        let KernelRow {
            si_roll,
            si_pitch,
            roll_edge,
            pitch_edge,
            margins_deg,
        } = out;
        let mut finite = true;
        match margins_deg {
            Some((roll_margin, pitch_margin)) => {
                let outs = si_roll
                    .iter_mut()
                    .zip(si_pitch.iter_mut())
                    .zip(roll_edge.iter_mut().zip(pitch_edge.iter_mut()))
                    .zip(roll_margin.iter_mut().zip(pitch_margin.iter_mut()));
                for ((((r, p), (re, pe)), (rm, pm)), a) in outs.zip(&self.axes) {
                    let x = b.point_at(g, a);
                    let i = x.index;
                    *r = i.si_roll;
                    *p = i.si_pitch;
                    *re = codes::edge(i.roll_edge);
                    *pe = codes::edge(i.pitch_edge);
                    *rm = x.roll_margin_rad.to_degrees();
                    *pm = x.pitch_margin_rad.to_degrees();
                    finite &= (*r + *p + *rm + *pm).is_finite();
                }
            }
            None => {
                // Zipped, so that no index is bounds-checked in the hot loop.
                let outs = si_roll
                    .iter_mut()
                    .zip(si_pitch.iter_mut())
                    .zip(roll_edge.iter_mut().zip(pitch_edge.iter_mut()));
                for (((r, p), (re, pe)), a) in outs.zip(&self.axes) {
                    let i = b.index_at(g, a);
                    *r = i.si_roll;
                    *p = i.si_pitch;
                    *re = codes::edge(i.roll_edge);
                    *pe = codes::edge(i.pitch_edge);
                    finite &= (*r + *p).is_finite();
                }
            }
        }
        Some(finite)
    }

    /// The point at slope `i` and position `j`, with what `needs` asks
    /// for; a point that cannot be computed is the reason why.
    pub fn point(&self, i: usize, j: usize, needs: Needs) -> Result<CirclePoint, String> {
        let slope_deg = self.request.slopes_deg[i];
        let phi_deg = self.request.phis_deg[j];
        let (slope, phi) = (slope_deg.to_radians(), phi_deg.to_radians());
        let motion = self.request.motion;
        let mut p = match (&self.batch, self.gravity.get(i)) {
            (Some(b), Some(g)) => {
                let g = g.as_ref().map_err(|e| e.to_string())?;
                let (index, roll_margin_rad, pitch_margin_rad) = if needs.margins {
                    let x = b.point_at(g, &self.axes[j]);
                    (x.index, x.roll_margin_rad, x.pitch_margin_rad)
                } else {
                    (b.index_at(g, &self.axes[j]), f64::NAN, f64::NAN)
                };
                CirclePoint {
                    slope_deg,
                    phi_deg,
                    si_roll: index.si_roll,
                    si_pitch: index.si_pitch,
                    roll_margin_deg: roll_margin_rad.to_degrees(),
                    pitch_margin_deg: pitch_margin_rad.to_degrees(),
                    roll_edge: index.roll_edge,
                    pitch_edge: index.pitch_edge,
                    support: SupportPhase::Rigid,
                    roll_part: RollPart::Whole,
                    energy: None,
                    loads: None,
                    failure: None,
                }
            }
            _ => {
                let s = self
                    .physical
                    .evaluate_moving(slope, phi, motion)
                    .map_err(|e| e.to_string())?;
                let margins = |m: f64| {
                    if needs.margins {
                        m.to_degrees()
                    } else {
                        f64::NAN
                    }
                };
                CirclePoint {
                    slope_deg,
                    phi_deg,
                    si_roll: s.si_roll,
                    si_pitch: s.si_pitch,
                    roll_margin_deg: margins(s.roll_margin_rad()),
                    pitch_margin_deg: margins(s.pitch_margin_rad()),
                    roll_edge: s.roll_edge,
                    pitch_edge: s.pitch_edge,
                    support: s.phase,
                    roll_part: s.roll_part,
                    energy: None,
                    loads: None,
                    failure: None,
                }
            }
        };
        let si_min_physical = p.si_roll.min(p.si_pitch);
        if let Some(paper) = &self.paper {
            let i = paper.evaluate(slope, phi).map_err(|e| e.to_string())?;
            p.si_roll = i.si_roll;
            p.si_pitch = i.si_pitch;
        }
        if needs.energy {
            p.energy = self.physical.energy_margin(slope, phi, motion).ok();
        }
        if needs.loads {
            p.loads = self
                .physical
                .wheel_loads(slope, phi, motion)
                .ok()
                .and_then(Result::ok);
            p.failure = self.request.friction.zip(p.loads).map(|(mu, l)| {
                match (l.friction_demand > mu, si_min_physical < 0.0) {
                    (false, false) => Failure::None,
                    (true, false) => Failure::Slides,
                    (false, true) => Failure::Tips,
                    (true, true) => Failure::SlidesAndTips,
                }
            });
        }
        if p.is_finite(needs) {
            Ok(p)
        } else {
            Err(NOT_FINITE.into())
        }
    }
}
