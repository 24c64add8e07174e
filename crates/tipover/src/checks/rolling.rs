//! Non-continuous rolling (MODEL section 14.4): whether a narrow-track
//! tractor that overturns laterally on a slope of 1 in 1.5 stops once its
//! protective structure strikes the slope, or rolls on.
//!
//! The calculation is planar, in the plane across the tractor through its
//! centre of gravity, and is a sequence of rotations of one rigid body
//! about successive points of contact with the slope:
//!
//! 1. From rest at its precarious equilibrium (the codes take the tractor
//!    to overturn from standing), the tractor turns with its front axle's
//!    pivot free, about the axis from the downhill rear contact to the
//!    pivot, until the axle reaches its stop (the swing); then about the
//!    line through the downhill wheels' contacts.
//! 2. Further points strike the slope in turn: the tyres' outer top edges,
//!    the bonnet and the protective structure. The structure and the bonnet
//!    strike a surface lying the codes' allowance (the slope's yield plus
//!    the structure's deflection) below the slope.
//! 3. Between impacts the energy balances: (1/2) I_P omega^2 + m g z_G is
//!    constant, I_P = Q + m |G - P|^2 about the point P turned about.
//! 4. At an impact at C the angular momentum about C balances (the impulse
//!    acts at C): I_C omega_p = omega (Q + m (G - C) . (G - P)). The impact
//!    is partly elastic: the restitution impulse, U times the compression's
//!    (Poisson's hypothesis), takes U (omega - omega_p) more off the
//!    rotation onto C, which never turns backward (a rebound stops the roll
//!    over C; the tractor falls back).
//! 5. About each point the centre of gravity must rise over the point's
//!    vertical to roll on: the rise m g R (1 - cos(psi + beta)) against the
//!    kinetic energy. The tractor's rolling is continuous when it rolls
//!    over the protective structure's point of impact (or, with none that
//!    reaches the slope, over everything), non-continuous when it stops.
//!
//! `no_std`, no allocation: the impacts are a fixed array.

use super::{
    within, Clause, ImpactPoint, InputError, Procedure, VehicleData, MAX_LENGTH_M, MAX_MASS_KG,
};
use crate::vehicle::Vehicle;

const P: Procedure = Procedure::Rolling;

/// The document and clause followed.
pub const CLAUSE: Clause = Clause {
    document: "OECD Standard Code 6 (front-mounted roll-over protective structures on narrow-track \
               wheeled tractors; Code 7 likewise for rear-mounted ones), the edition of July 2012 as \
               its table of contents was found",
    clause: "3.1, prior conditions for the strength tests: the non-continuous rolling test, \
             demonstration by calculation (the slope of gradient 1 in 1.5, the overturn from rest \
             about an axis parallel to the tractor's longitudinal axis through the tyres' contacts, \
             the front axle swung to its stop, partly elastic impacts, the allowance for the slope's \
             penetration and the structure's deformation)",
    status: "the clause's own text was not found: the slope of 1 in 1.5 and the calculation's \
             existence are confirmed; the coefficient U = 0.2 and the allowance T = 0.2 m are the \
             values as recalled from the code, not checked against its text here, and are inputs; \
             the codes' computer program was not available, so the mechanics are tipover's planar \
             reading of the stated assumptions",
};

/// The slope of the calculation: 1 in 1.5, rad (33.69 degrees).
pub const SLOPE_1_IN_1_5_RAD: f64 = 0.588_002_603_547_567_8;
/// The restitution of an impact on the slope, as recalled from the code
/// (U = 0.2; see [`CLAUSE`]).
pub const CODE_RESTITUTION: f64 = 0.2;
/// The allowance for the slope's penetration and the structure's
/// deformation together, m, as recalled from the code (T = 0.2 m; see
/// [`CLAUSE`]).
pub const CODE_ALLOWANCE_M: f64 = 0.2;
/// Most impacts recorded.
pub const MAX_IMPACTS: usize = 8;

/// A wheel set (axle): track between the contact centres, tyre width and
/// tyre height (loaded outside diameter).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheelset {
    /// Track, m (the codes' S for the rear).
    pub track_m: f64,
    /// Tyre width, m (the codes' B0 for the rear).
    pub tyre_width_m: f64,
    /// Tyre height, m (the codes' D3 rear, D2 front).
    pub tyre_height_m: f64,
}

/// The front axle's pivot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pivot {
    /// Height of the pivot above the ground, m (the codes' H0).
    pub height_m: f64,
    /// Swing from level to the stop, rad (the codes' D0).
    pub swing_rad: f64,
}

/// The side that faces downhill.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The left side downhill.
    Left,
    /// The right side downhill.
    Right,
}

impl Side {
    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// The calculation's settings: the slope, the restitution and the
/// allowance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Slope, rad.
    pub slope_rad: f64,
    /// Restitution U of impacts on the slope, in [0, 1].
    pub restitution: f64,
    /// Allowance T, m.
    pub allowance_m: f64,
}

impl Settings {
    /// The codes' settings: 1 in 1.5, U = 0.2, T = 0.2 m (see [`CLAUSE`]).
    pub const CODE: Settings = Settings {
        slope_rad: SLOPE_1_IN_1_5_RAD,
        restitution: CODE_RESTITUTION,
        allowance_m: CODE_ALLOWANCE_M,
    };

    /// Checked, as [`rolling`] checks them: the slope 1 to 60 degrees, the
    /// restitution and the allowance (m) each from 0 to 1.
    pub fn check(&self) -> Result<(), InputError> {
        within(
            P,
            "slope",
            self.slope_rad.to_degrees(),
            1.0,
            60.0,
            "degrees",
        )?;
        within(P, "restitution", self.restitution, 0.0, 1.0, "")?;
        within(P, "allowance_m", self.allowance_m, 0.0, 1.0, "m")?;
        Ok(())
    }
}

/// The tractor as the calculation sees it, with the codes' names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingInput {
    /// Mass, kg (Mc).
    pub mass_kg: f64,
    /// Moment of inertia about the longitudinal axis through the centre of
    /// gravity, kg m^2 (Q).
    pub roll_inertia_kg_m2: f64,
    /// Centre of gravity's height, m (H1).
    pub cg_height_m: f64,
    /// Centre of gravity forward of the rear axle, m (L3; L2 is the
    /// wheelbase less it).
    pub cg_forward_m: f64,
    /// Centre of gravity's offset toward the downhill side, m.
    pub cg_downhill_m: f64,
    /// Wheelbase, m.
    pub wheelbase_m: f64,
    /// Rear wheels (S, B0, D3).
    pub rear: Wheelset,
    /// Front wheels (D2).
    pub front: Wheelset,
    /// The front axle's pivot (H0, D0); `None` for an axle fixed to the
    /// chassis.
    pub pivot: Option<Pivot>,
    /// The protective structure's point of impact (H6, B6).
    pub structure: ImpactPoint,
    /// The bonnet's point of impact (H7, B7), if it can strike.
    pub bonnet: Option<ImpactPoint>,
    /// Slope, restitution, allowance.
    pub settings: Settings,
}

/// A point the tractor turns about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactPoint {
    /// The axis from the downhill rear contact to the front axle's pivot.
    PivotAxis,
    /// The line through the downhill wheels' contacts.
    Wheels,
    /// The downhill rear tyre's outer top edge.
    RearTyre,
    /// The downhill front tyre's outer top edge.
    FrontTyre,
    /// The bonnet's point of impact.
    Bonnet,
    /// The protective structure's point of impact.
    Structure,
}

impl ContactPoint {
    /// Name for tables.
    pub fn name(self) -> &'static str {
        match self {
            ContactPoint::PivotAxis => "pivot-axis",
            ContactPoint::Wheels => "wheels",
            ContactPoint::RearTyre => "rear-tyre",
            ContactPoint::FrontTyre => "front-tyre",
            ContactPoint::Bonnet => "bonnet",
            ContactPoint::Structure => "structure",
        }
    }
}

/// One impact (or the front axle reaching its stop).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// The point that strikes (the new point turned about).
    pub point: ContactPoint,
    /// The tractor's roll from standing on the slope, rad.
    pub roll_rad: f64,
    /// Angular velocity just before, rad/s.
    pub omega_before_rad_s: f64,
    /// Angular velocity just after, rad/s (0: the roll over this point is
    /// stopped by the rebound).
    pub omega_after_rad_s: f64,
    /// Kinetic energy just before, J.
    pub energy_before_j: f64,
    /// Kinetic energy just after, J.
    pub energy_after_j: f64,
    /// Potential energy at the impact, from that at the start, J.
    pub potential_j: f64,
}

/// How the rolling ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// It stops, turning back short of rolling over this point.
    Stops(ContactPoint),
    /// It rolls over this point (the structure's, or the last one that
    /// reached the slope): continuous rolling.
    RollsOver(ContactPoint),
}

/// The result of the calculation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingResult {
    impacts: [Option<Impact>; MAX_IMPACTS],
    count: usize,
    /// The roll from standing at which the tractor starts to fall (its
    /// precarious equilibrium), rad.
    pub start_roll_rad: f64,
    /// How it ends.
    pub outcome: Outcome,
    /// The energy margin at the point where it ends, J: the rise of the
    /// centre of gravity over that point's vertical, times m g, less the
    /// kinetic energy the tractor has there. Positive: it stops with that
    /// much to spare; negative: it rolls over with that much too much.
    pub energy_margin_j: f64,
}

impl RollingResult {
    /// The impacts in order.
    pub fn impacts(&self) -> impl Iterator<Item = &Impact> {
        self.impacts[..self.count].iter().flatten()
    }

    /// True when the rolling is continuous (the tractor rolls on).
    pub fn continuous(&self) -> bool {
        matches!(self.outcome, RollsOver(_))
    }
}

use Outcome::{RollsOver, Stops};

/// The inputs from a vehicle and its file's `[check]` data, for the side
/// that faces downhill: a conventional tractor (its pivot's height and
/// stop are H0 and D0).
pub fn from_vehicle(
    vehicle: &Vehicle,
    data: &VehicleData,
    side: Side,
    settings: Settings,
) -> Result<RollingInput, InputError> {
    let Vehicle::Conventional(c) = vehicle else {
        return Err(InputError::Unsupported {
            procedure: P,
            kind: "articulated",
            why:
                "the planar calculation is written for a rigid chassis with a front axle on a pivot",
        });
    };
    let s = c.spec();
    let stance = vehicle.stance_straight();
    let missing = |input, why| InputError::Missing {
        procedure: P,
        input,
        why,
    };
    let pivot = match s.front_axle.pivot {
        None => None,
        Some(p) => Some(Pivot {
            height_m: p.height_m,
            swing_rad: p.stop_rad.ok_or(missing(
                "front_axle.pivot.stop_deg",
                "the front axle's swing to its stop (the codes' D0)",
            ))?,
        }),
    };
    let sign = match side {
        Side::Left => 1.0,
        Side::Right => -1.0,
    };
    Ok(RollingInput {
        mass_kg: vehicle.mass_kg(),
        roll_inertia_kg_m2: data.roll_inertia_kg_m2.ok_or(missing(
            "check.roll_inertia_kg_m2",
            "the moment of inertia about the longitudinal axis through the centre of gravity (the codes' Q)",
        ))?,
        cg_height_m: stance.cg_m.z,
        cg_forward_m: stance.cg_m.x,
        cg_downhill_m: sign * stance.cg_m.y,
        wheelbase_m: s.wheelbase_m,
        rear: Wheelset {
            track_m: s.rear_axle.track_m,
            tyre_width_m: s.rear_axle.tyre_width_m,
            tyre_height_m: data.rear_tyre_height_m.ok_or(missing(
                "check.rear_tyre_height_m",
                "the rear tyres' loaded height (the codes' D3)",
            ))?,
        },
        front: Wheelset {
            track_m: s.front_axle.track_m,
            tyre_width_m: s.front_axle.tyre_width_m,
            tyre_height_m: data.front_tyre_height_m.ok_or(missing(
                "check.front_tyre_height_m",
                "the front tyres' loaded height (the codes' D2)",
            ))?,
        },
        pivot,
        structure: data.structure.ok_or(missing(
            "check.structure",
            "the protective structure's points of impact: height_m, width_m, forward_m (the codes' H6, B6, L6)",
        ))?,
        bonnet: data.bonnet,
        settings,
    })
}

/// A point in the plane: `s` along the slope (downhill positive), `n`
/// along its normal. In the body, `s` is toward the downhill side and `n`
/// up, standing.
#[derive(Clone, Copy, Debug, PartialEq)]
struct V2 {
    s: f64,
    n: f64,
}

impl V2 {
    fn sub(self, o: V2) -> V2 {
        V2 {
            s: self.s - o.s,
            n: self.n - o.n,
        }
    }
    fn add(self, o: V2) -> V2 {
        V2 {
            s: self.s + o.s,
            n: self.n + o.n,
        }
    }
    fn dot(self, o: V2) -> f64 {
        self.s * o.s + self.n * o.n
    }
    fn len(self) -> f64 {
        libm::hypot(self.s, self.n)
    }
    /// Turned by `phi` toward downhill (the roll's sense).
    fn turned(self, phi: f64) -> V2 {
        let (sn, cs) = libm::sincos(phi);
        V2 {
            s: self.s * cs + self.n * sn,
            n: -self.s * sn + self.n * cs,
        }
    }
}

/// A candidate point: the body point and the surface it strikes (0 for the
/// slope, minus the allowance for the structure and the bonnet).
#[derive(Clone, Copy, Debug)]
struct Candidate {
    point: ContactPoint,
    body: V2,
    surface_n: f64,
}

/// The body's pose: roll from standing, and where the body origin is.
#[derive(Clone, Copy, Debug)]
struct Pose {
    roll_rad: f64,
    origin: V2,
}

impl Pose {
    fn at(&self, b: V2) -> V2 {
        b.turned(self.roll_rad).add(self.origin)
    }
    /// Turned by `phi` about the fixed point `pivot`.
    fn turned_about(&self, pivot: V2, phi: f64) -> Pose {
        Pose {
            roll_rad: self.roll_rad + phi,
            origin: pivot.add(self.origin.sub(pivot).turned(phi)),
        }
    }
}

/// The smallest turn about `pivot`, in (EPS, pi], that brings the point at
/// `q` down to the surface at normal coordinate `surface_n`.
fn turn_to_surface(pivot: V2, q: V2, surface_n: f64) -> Option<f64> {
    let r = q.sub(pivot);
    let len = r.len();
    if len < 1e-12 || q.n < surface_n - TOUCH_M {
        return None;
    }
    let k = (surface_n - pivot.n) / len;
    if k.abs() > 1.0 {
        return None;
    }
    let psi = libm::atan2(r.s, r.n);
    let base = libm::acos(k);
    let tau = 2.0 * core::f64::consts::PI;
    [base - psi, -base - psi]
        .into_iter()
        .map(|p| {
            let r = libm::fmod(p, tau);
            if r < 0.0 {
                r + tau
            } else {
                r
            }
        })
        .filter(|&p| p > EPS_RAD && p <= core::f64::consts::PI)
        .min_by(f64::total_cmp)
}

/// A point counts as touching its surface within this, m.
const TOUCH_M: f64 = 1e-9;
/// Turns shorter than this are no turn, rad.
const EPS_RAD: f64 = 1e-12;

/// Run the codes' calculation.
pub fn rolling(input: &RollingInput) -> Result<RollingResult, InputError> {
    check(input)?;
    let m = input.mass_kg;
    let q = input.roll_inertia_kg_m2;
    let st = input.settings;
    let (sb, cb) = libm::sincos(st.slope_rad);
    let mg = m * crate::STANDARD_GRAVITY_M_S2;
    let g_body = V2 {
        s: input.cg_downhill_m,
        n: input.cg_height_m,
    };
    let (wheels, pivot_axis) = axes(input);
    let mut candidates = candidates(input);
    let potential = |g: V2| mg * (cb * g.n - sb * g.s);
    // The potential at the start, where the tractor is at rest (set there).
    let mut v0 = potential(g_body);

    let mut pose = Pose {
        roll_rad: 0.0,
        origin: V2 { s: 0.0, n: 0.0 },
    };
    let (mut about, mut kind, mut swing_left) = match (pivot_axis, input.pivot) {
        (Some(a), Some(p)) => (a, ContactPoint::PivotAxis, p.swing_rad),
        _ => (wheels, ContactPoint::Wheels, f64::INFINITY),
    };
    let mut kinetic = 0.0f64;
    let mut started = false;
    let mut start_roll_rad = 0.0;
    let mut out = RollingResult {
        impacts: [None; MAX_IMPACTS],
        count: 0,
        start_roll_rad: 0.0,
        outcome: Stops(kind),
        energy_margin_j: 0.0,
    };
    let inertia_about = |g: V2, p: V2| q + m * g.sub(p).dot(g.sub(p));
    loop {
        let g = pose.at(g_body);
        let r = g.sub(about);
        let x = libm::atan2(r.s, r.n) + st.slope_rad;
        let barrier = (x < 0.0).then(|| (-x, mg * r.len() * (1.0 - libm::cos(x))));
        // The next point to strike, or the stop of the swing.
        let mut next: Option<(f64, Option<Candidate>)> =
            swing_left.is_finite().then_some((swing_left, None));
        for c in candidates.iter().flatten() {
            if let Some(phi) = turn_to_surface(about, pose.at(c.body), c.surface_n) {
                if next.is_none_or(|(best, _)| phi < best) {
                    next = Some((phi, Some(*c)));
                }
            }
        }
        let structure_pivot = matches!(kind, ContactPoint::Structure);
        if let (Some((phi_top, _)), Some((phi, _))) = (barrier, next) {
            if started && phi < phi_top {
                // The centre of gravity rises all the way to the next point.
                let rise_j = potential(pose.turned_about(about, phi).at(g_body)) - potential(g);
                if kinetic < rise_j {
                    out.outcome = Stops(kind);
                    out.energy_margin_j = rise_j - kinetic;
                    break;
                }
            }
        }
        if let (false, Some((phi_top, _))) = (started, barrier) {
            // The codes' tractor overturns from standing: it is taken, at
            // rest, to its precarious equilibrium, over the points it comes
            // to rest on on the way.
            match next {
                Some((phi, hit)) if phi <= phi_top => {
                    pose = pose.turned_about(about, phi);
                    swing_left = if hit.is_none() {
                        f64::INFINITY
                    } else {
                        swing_left - phi
                    };
                    (about, kind) = next_pivot(&pose, hit, wheels, &mut candidates);
                }
                _ => {
                    pose = pose.turned_about(about, phi_top);
                    swing_left -= phi_top;
                    start_roll_rad = pose.roll_rad;
                    v0 = potential(pose.at(g_body));
                    started = true;
                }
            }
            continue;
        }
        if let Some((phi_top, rise_j)) = barrier {
            if next.is_none_or(|(phi, _)| phi_top < phi) {
                if kinetic < rise_j {
                    out.outcome = Stops(kind);
                    out.energy_margin_j = rise_j - kinetic;
                    break;
                }
                if structure_pivot || next.is_none() {
                    out.outcome = RollsOver(kind);
                    out.energy_margin_j = rise_j - kinetic;
                    break;
                }
            }
        } else if structure_pivot || next.is_none() {
            // Already beyond the point's vertical: nothing holds it.
            out.outcome = RollsOver(kind);
            out.energy_margin_j = -kinetic;
            break;
        }
        if !started {
            // Beyond the first axis from standing: it falls from there.
            started = true;
            start_roll_rad = pose.roll_rad;
            v0 = potential(pose.at(g_body));
        }
        let Some((phi, hit)) = next else {
            // Unreachable: a missing next point ends the loop above.
            break;
        };
        let i_before = inertia_about(g, about);
        let v_before = potential(g);
        pose = pose.turned_about(about, phi);
        swing_left -= phi;
        let g = pose.at(g_body);
        // Energy balance of the turn: the fall of the centre of gravity.
        kinetic = (kinetic + v_before - potential(g)).max(0.0);
        // The axle's stop is plastic; impacts on the slope have the
        // codes' restitution.
        let restitution = if hit.is_some() { st.restitution } else { 0.0 };
        let (new_about, new_kind) = next_pivot(&pose, hit, wheels, &mut candidates);
        let omega = libm::sqrt(2.0 * kinetic / i_before);
        let omega_after = strike(q, m, g, about, new_about, omega, restitution);
        let after = 0.5 * inertia_about(g, new_about) * omega_after * omega_after;
        if out.count < MAX_IMPACTS {
            out.impacts[out.count] = Some(Impact {
                point: new_kind,
                roll_rad: pose.roll_rad,
                omega_before_rad_s: omega,
                omega_after_rad_s: omega_after,
                energy_before_j: kinetic,
                energy_after_j: after,
                potential_j: potential(g) - v0,
            });
            out.count += 1;
        }
        kinetic = after;
        about = new_about;
        kind = new_kind;
        if hit.is_none() {
            swing_left = f64::INFINITY;
        }
        if out.count >= MAX_IMPACTS {
            out.outcome = Stops(kind);
            break;
        }
    }
    out.start_roll_rad = start_roll_rad;
    Ok(out)
}

/// The axes turned about first, at the centre of gravity's station: the
/// line through the downhill wheels' contacts, and the axis from the
/// downhill rear contact to the front axle's pivot.
fn axes(input: &RollingInput) -> (V2, Option<V2>) {
    let f = input.cg_forward_m / input.wheelbase_m;
    let wheels = V2 {
        s: 0.5 * input.rear.track_m * (1.0 - f) + 0.5 * input.front.track_m * f,
        n: 0.0,
    };
    let pivot_axis = input.pivot.map(|p| V2 {
        s: 0.5 * input.rear.track_m * (1.0 - f),
        n: p.height_m * f,
    });
    (wheels, pivot_axis)
}

/// The points that can strike: the tyres' outer top edges on the slope,
/// the structure and the bonnet on the slope less the allowance.
fn candidates(input: &RollingInput) -> [Option<Candidate>; 4] {
    let tyre = |point, w: &Wheelset| Candidate {
        point,
        body: V2 {
            s: 0.5 * (w.track_m + w.tyre_width_m),
            n: w.tyre_height_m,
        },
        surface_n: 0.0,
    };
    let impact = |point, p: &ImpactPoint| Candidate {
        point,
        body: V2 {
            s: 0.5 * p.width_m,
            n: p.height_m,
        },
        surface_n: -input.settings.allowance_m,
    };
    [
        Some(tyre(ContactPoint::RearTyre, &input.rear)),
        Some(tyre(ContactPoint::FrontTyre, &input.front)),
        Some(impact(ContactPoint::Structure, &input.structure)),
        input.bonnet.map(|b| impact(ContactPoint::Bonnet, &b)),
    ]
}

/// The point turned about next after striking `hit` (the wheels' line at
/// the end of the swing), and its kind; `hit` is struck off the list.
fn next_pivot(
    pose: &Pose,
    hit: Option<Candidate>,
    wheels: V2,
    candidates: &mut [Option<Candidate>; 4],
) -> (V2, ContactPoint) {
    match hit {
        None => (wheels, ContactPoint::Wheels),
        Some(c) => {
            if let Some(slot) = candidates
                .iter_mut()
                .find(|x| x.is_some_and(|x| x.point == c.point))
            {
                *slot = None;
            }
            let mut at = pose.at(c.body);
            at.n = c.surface_n;
            (at, c.point)
        }
    }
}

/// The angular velocity just after striking `c` while turning about `p`
/// at `omega` (the centre of gravity at `g`): angular momentum about `c`
/// balances; the restitution `u` takes `u (omega - omega_p)` more off,
/// and a rebound stops the roll over `c`.
fn strike(q: f64, m: f64, g: V2, p: V2, c: V2, omega: f64, u: f64) -> f64 {
    let i_c = q + m * g.sub(c).dot(g.sub(c));
    let omega_p = omega * (q + m * g.sub(c).dot(g.sub(p))) / i_c;
    (omega_p - u * (omega - omega_p).max(0.0)).max(0.0)
}

fn check(i: &RollingInput) -> Result<(), InputError> {
    within(P, "mass_kg", i.mass_kg, 1.0, MAX_MASS_KG, "kg")?;
    within(
        P,
        "check.roll_inertia_kg_m2",
        i.roll_inertia_kg_m2,
        1e-3,
        1e8,
        "kg m^2",
    )?;
    within(P, "cg.height_m", i.cg_height_m, 1e-3, MAX_LENGTH_M, "m")?;
    within(P, "wheelbase_m", i.wheelbase_m, 0.1, MAX_LENGTH_M, "m")?;
    within(P, "cg.forward_m", i.cg_forward_m, 0.0, i.wheelbase_m, "m")?;
    within(
        P,
        "rear_axle.track_m",
        i.rear.track_m,
        0.1,
        MAX_LENGTH_M,
        "m",
    )?;
    within(
        P,
        "front_axle.track_m",
        i.front.track_m,
        0.1,
        MAX_LENGTH_M,
        "m",
    )?;
    within(
        P,
        "rear_axle.tyre_width_m",
        i.rear.tyre_width_m,
        1e-3,
        MAX_LENGTH_M,
        "m",
    )?;
    within(
        P,
        "front_axle.tyre_width_m",
        i.front.tyre_width_m,
        1e-3,
        MAX_LENGTH_M,
        "m",
    )?;
    within(
        P,
        "check.rear_tyre_height_m",
        i.rear.tyre_height_m,
        0.05,
        10.0,
        "m",
    )?;
    within(
        P,
        "check.front_tyre_height_m",
        i.front.tyre_height_m,
        0.05,
        10.0,
        "m",
    )?;
    let half = 0.5 * i.rear.track_m.min(i.front.track_m);
    within(
        P,
        "cg offset toward the downhill side",
        i.cg_downhill_m,
        -half,
        half,
        "m",
    )?;
    if let Some(p) = i.pivot {
        within(
            P,
            "front_axle.pivot.height_m",
            p.height_m,
            1e-3,
            MAX_LENGTH_M,
            "m",
        )?;
        within(
            P,
            "front_axle.pivot.stop_deg",
            p.swing_rad.to_degrees(),
            0.0,
            45.0,
            "degrees",
        )?;
    }
    within(
        P,
        "check.structure.height_m",
        i.structure.height_m,
        0.1,
        20.0,
        "m",
    )?;
    within(
        P,
        "check.structure.width_m",
        i.structure.width_m,
        0.01,
        20.0,
        "m",
    )?;
    if let Some(b) = i.bonnet {
        within(P, "check.bonnet.height_m", b.height_m, 0.05, 20.0, "m")?;
        within(P, "check.bonnet.width_m", b.width_m, 0.01, 20.0, "m")?;
    }
    let st = i.settings;
    st.check()?;
    if i.structure.height_m <= st.allowance_m {
        return Err(InputError::Inconsistent {
            procedure: P,
            what: "the allowance is as large as the structure's height",
        });
    }
    Ok(())
}
