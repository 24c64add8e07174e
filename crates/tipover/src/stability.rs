//! Stability measures of a stance under an effective gravity (SPEC section 6):
//! the physical stability index per edge and the tilt margin (force-angle).

use glam::{DVec2, DVec3};

use crate::math::{atan2, cross};
use crate::stance::Stance;
use crate::support_polygon::{Edge, PolygonError, SupportPolygon, MAX_VERTICES};

/// Which side of the vehicle a support-polygon edge is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EdgeSide {
    /// A lateral edge on the vehicle's left.
    Left,
    /// A lateral edge on the vehicle's right.
    Right,
    /// A front edge.
    Front,
    /// A rear edge.
    Rear,
}

impl EdgeSide {
    /// True for left and right edges (roll).
    pub fn is_lateral(self) -> bool {
        matches!(self, EdgeSide::Left | EdgeSide::Right)
    }

    /// Lower-case name, for files and tables.
    pub fn name(self) -> &'static str {
        match self {
            EdgeSide::Left => "left",
            EdgeSide::Right => "right",
            EdgeSide::Front => "front",
            EdgeSide::Rear => "rear",
        }
    }

    /// The side of an edge with this inward normal, for a vehicle whose
    /// longitudinal axis is `longitudinal`. An edge is lateral when it is
    /// closer to the longitudinal axis than 45 degrees, that is when its normal
    /// is closer than 45 degrees to the lateral axis.
    pub fn classify(inward: DVec2, longitudinal: DVec2) -> EdgeSide {
        let along = inward.dot(longitudinal);
        let across = cross(longitudinal, inward); // inward . left
        if across.abs() >= along.abs() {
            // The inward normal of a left edge points right.
            if across < 0.0 {
                EdgeSide::Left
            } else {
                EdgeSide::Right
            }
        } else if along < 0.0 {
            EdgeSide::Front
        } else {
            EdgeSide::Rear
        }
    }
}

/// Stability of a stance: indices in percent, margins in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stability {
    /// SI_roll, percent: the smallest SI_i over the lateral edges.
    pub si_roll: f64,
    /// SI_pitch, percent: the smallest SI_i over the front and rear edges.
    pub si_pitch: f64,
    /// The lateral edge that gives `si_roll`.
    pub roll_edge: EdgeSide,
    /// The front or rear edge that gives `si_pitch`.
    pub pitch_edge: EdgeSide,
    /// Smallest tilt margin over the lateral edges, as (dot, cross) of the
    /// angle; [`Stability::roll_margin_rad`] turns it into radians.
    roll_margin: (f64, f64),
    /// Same over the front and rear edges.
    pitch_margin: (f64, f64),
    /// P: where the line through the centre of gravity along the effective
    /// gravity meets the plane, plane coordinates, m.
    pub projected_cg_m: DVec2,
    /// The support the values refer to.
    pub phase: SupportPhase,
    /// The part whose tipping gives `si_roll`.
    pub roll_part: RollPart,
}

impl Stability {
    /// Smallest tilt margin over the lateral edges, rad. Computed on demand
    /// (one atan2), so that a caller who needs only the indices does not pay.
    pub fn roll_margin_rad(&self) -> f64 {
        atan2(self.roll_margin.1, self.roll_margin.0)
    }

    /// Smallest tilt margin over the front and rear edges, rad.
    pub fn pitch_margin_rad(&self) -> f64 {
        atan2(self.pitch_margin.1, self.pitch_margin.0)
    }

    /// The smaller of the two indices, percent.
    pub fn si_min(&self) -> f64 {
        self.si_roll.min(self.si_pitch)
    }
}

/// Why a stance has no stability measures.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum StabilityError {
    /// The support polygon could not be built.
    #[error(transparent)]
    Polygon(#[from] PolygonError),
    /// The effective gravity is not finite or does not press into the plane,
    /// so the centre of gravity has no projection on it.
    #[error("the effective gravity does not press the vehicle onto the ground (normal component {normal_m_s2} m/s^2 must be negative)")]
    GravityNotIntoGround {
        /// Component along the plane's upward normal, m/s^2.
        normal_m_s2: f64,
    },
    /// The centre of gravity is not above the plane or not finite.
    #[error("the centre of gravity is {height_m} m above the plane; it must be above it")]
    CgNotAboveGround {
        /// Height, m.
        height_m: f64,
    },
    /// The foot of the centre of gravity lies outside the support polygon, so
    /// the vehicle would tip even on level ground.
    #[error("the centre of gravity's foot lies {outside_m} m outside the support polygon")]
    CgOutsideSupport {
        /// Distance outside, m.
        outside_m: f64,
    },
    /// An input is NaN or infinite.
    #[error("the {0} is not finite")]
    NotFinite(&'static str),
    /// The polygon has no edge of one class (lateral or front/rear).
    #[error("the support polygon has no {0} edge")]
    NoEdgeOfClass(&'static str),
}

/// SI_i and tilt margin for every edge, then the minima per class.
///
/// `gravity_m_s2` is the effective gravity in plane coordinates (gravity minus
/// the acceleration of the centre of gravity); its `z` must be negative.
/// Builds the support polygon; to evaluate one stance under many gravities,
/// build a [`Support`] once.
pub fn evaluate(stance: &Stance, gravity_m_s2: DVec3) -> Result<Stability, StabilityError> {
    Support::new(stance)?.evaluate(gravity_m_s2)
}

/// One ground edge of a [`Support`], with what does not change with gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SupportEdge {
    pub(crate) edge: Edge,
    pub(crate) side: EdgeSide,
    /// d_i(P0): inward distance of the centre of gravity's foot, m (> 0).
    pub(crate) d0_m: f64,
}

/// The ground edges in force and the centre of gravity they hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GroundEdges {
    edges: [SupportEdge; MAX_VERTICES],
    len: usize,
    pub(crate) cg_m: DVec3,
}

impl GroundEdges {
    /// The edges of `polygon` for which `keep(side)`, checked to have the
    /// centre of gravity's foot strictly inside.
    pub(crate) fn new(
        polygon: &SupportPolygon,
        cg_m: DVec3,
        longitudinal: DVec2,
        keep: impl Fn(EdgeSide) -> bool,
    ) -> Result<Self, StabilityError> {
        let p0 = cg_m.truncate();
        let blank = SupportEdge {
            edge: Edge {
                start: DVec2::ZERO,
                end: DVec2::ZERO,
                inward: DVec2::X,
            },
            side: EdgeSide::Left,
            d0_m: 1.0,
        };
        let mut edges = [blank; MAX_VERTICES];
        let mut len = 0;
        for edge in polygon.edges() {
            let side = EdgeSide::classify(edge.inward, longitudinal);
            if !keep(side) {
                continue;
            }
            let d0_m = edge.distance_m(p0);
            if !(d0_m > 0.0) {
                return Err(StabilityError::CgOutsideSupport { outside_m: -d0_m });
            }
            edges[len] = SupportEdge { edge, side, d0_m };
            len += 1;
        }
        Ok(Self { edges, len, cg_m })
    }

    pub(crate) fn edges(&self) -> &[SupportEdge] {
        &self.edges[..self.len]
    }

    /// Offer every edge's SI and margin for the projection `p` under `g`.
    #[inline]
    fn scan(&self, p: DVec2, g: DVec3, roll: &mut Best, pitch: &mut Best) {
        let h = self.cg_m.z;
        for e in self.edges() {
            let target = if e.side.is_lateral() {
                &mut *roll
            } else {
                &mut *pitch
            };
            let gw = g.truncate().dot(e.edge.inward);
            target.offer(
                e.edge.distance_m(p),
                e.d0_m,
                e.side,
                None,
                margin_vectors(e.d0_m, h, gw, g.z),
            );
        }
    }

    /// Indices and margins of these edges alone under `g`.
    pub(crate) fn evaluate(
        &self,
        g: DVec3,
        phase: SupportPhase,
    ) -> Result<Stability, StabilityError> {
        check_gravity(g)?;
        let p = project(self.cg_m, g);
        let (mut roll, mut pitch) = (Best::new(), Best::new());
        self.scan(p, g, &mut roll, &mut pitch);
        finish(&roll, &pitch, p, phase)
    }
}

/// Which part of the vehicle an index refers to (SPEC section 9: with a roll
/// joint each part tips about its own axes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollPart {
    /// The whole vehicle.
    Whole,
    /// The part on the rear wheels (an articulated tractor's rear half).
    Rear,
    /// The part on the front wheels (an articulated tractor's front half).
    Front,
}

impl RollPart {
    /// Lower-case name, for tables.
    pub fn name(self) -> &'static str {
        match self {
            RollPart::Whole => "whole",
            RollPart::Rear => "rear-half",
            RollPart::Front => "front-half",
        }
    }
}

/// Which support is in force (SPEC section 9: a pivoting front axle or a
/// roll joint; "axle" below stands for either).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SupportPhase {
    /// A rigid chassis on four wheels (no pivot).
    Rigid,
    /// The front axle free on its pivot: the rear contacts, the pivot and the
    /// front axle line.
    AxleFree,
    /// The front axle against its stop after the body rolled toward this side:
    /// that side's rear wheel and both front wheels.
    AxleAtStop(EdgeSide),
}

/// A stance's support with everything the indices need that does not depend
/// on gravity: the support polygon, its edges classified, the centre of
/// gravity's distances to them and, with a pivoting front axle, the tipping
/// axes through the pivot and the configurations at the axle's stops. A
/// stance moved rigidly on the plane keeps it, so a sweep or a monitor builds
/// it once per steering state and evaluates it in the stance's own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    polygon: SupportPolygon,
    longitudinal: DVec2,
    ground: GroundEdges,
    pivot: Option<crate::pivot::PivotSupport>,
    /// With liquid in tanks, the stance: the centre of gravity then depends
    /// on gravity, and the support is rebuilt for each evaluation.
    liquid: Option<Stance>,
}

impl Support {
    /// Build and check: the centre of gravity above the plane and its foot
    /// strictly inside the support, which has lateral and front/rear edges.
    pub fn new(stance: &Stance) -> Result<Self, StabilityError> {
        let polygon = SupportPolygon::from_contacts(&stance.contacts)?;
        let h = stance.cg_m.z;
        if !(h.is_finite() && h > 0.0) {
            return Err(StabilityError::CgNotAboveGround { height_m: h });
        }
        // With a free front axle the pair of axes through the pivot bounds the
        // support as well. The four-wheel polygon's edges stay: body and axle
        // can still tip together about them (the uphill front wheel lifting
        // with the rear), which binds first when the pivot is so high that
        // its axes lean far inward above the centre of gravity's section.
        let ground = GroundEdges::new(&polygon, stance.cg_m, stance.longitudinal, |_| true)?;
        let pivot = match &stance.pivot {
            Some(p) => Some(crate::pivot::PivotSupport::new(stance, p)?),
            None => None,
        };
        let lateral = ground.edges().iter().any(|e| e.side.is_lateral());
        let other = ground.edges().iter().any(|e| !e.side.is_lateral());
        if !(lateral && other) {
            return Err(StabilityError::NoEdgeOfClass(if lateral {
                "front or rear"
            } else {
                "lateral"
            }));
        }
        Ok(Self {
            polygon,
            longitudinal: stance.longitudinal,
            ground,
            pivot,
            liquid: stance.liquid.is_some().then_some(*stance),
        })
    }

    /// The four-wheel support polygon (with a free pivot, the support in force
    /// is narrower: see [`SupportPhase`]).
    pub fn polygon(&self) -> &SupportPolygon {
        &self.polygon
    }

    /// Centre of gravity, m, in the stance's frame (z its height); with
    /// liquid in tanks, with the liquid at rest.
    pub fn cg_m(&self) -> DVec3 {
        self.ground.cg_m
    }

    /// True when the centre of gravity depends on gravity (liquid in tanks).
    pub fn has_liquid(&self) -> bool {
        self.liquid.is_some()
    }

    /// Evaluation with the liquid settled first (kept out of the hot path).
    #[cold]
    #[inline(never)]
    fn evaluate_settled(&self, g: DVec3) -> Result<Stability, StabilityError> {
        match self.settled(g)? {
            Some(settled) => settled.evaluate(g),
            None => Err(StabilityError::NotFinite("liquid")),
        }
    }

    /// With liquid in tanks: the support with the liquid settled under `g`
    /// (free surface perpendicular to it). `None` without liquid.
    pub fn settled(&self, g: DVec3) -> Result<Option<Support>, StabilityError> {
        let Some(stance) = &self.liquid else {
            return Ok(None);
        };
        let Some(liquid) = &stance.liquid else {
            return Ok(None);
        };
        let moved = Stance {
            cg_m: liquid.cg_m(g),
            liquid: None,
            ..*stance
        };
        Support::new(&moved).map(Some)
    }

    /// Unit vector along the vehicle's longitudinal axis, in the stance's frame.
    pub fn longitudinal(&self) -> DVec2 {
        self.longitudinal
    }

    pub(crate) fn ground(&self) -> &GroundEdges {
        &self.ground
    }

    pub(crate) fn pivot(&self) -> Option<&crate::pivot::PivotSupport> {
        self.pivot.as_ref()
    }

    /// Indices and margins under `gravity_m_s2`, in the stance's frame, for the
    /// support in force: with a pivoting axle, the free-axle support until the
    /// projection crosses an axis through the pivot, then (with stops) the
    /// configuration at the stop.
    pub fn evaluate(&self, gravity_m_s2: DVec3) -> Result<Stability, StabilityError> {
        let g = gravity_m_s2;
        check_gravity(g)?;
        if self.liquid.is_some() {
            return self.evaluate_settled(g);
        }
        let p = project(self.ground.cg_m, g);
        let (mut roll, mut pitch) = (Best::new(), Best::new());
        self.ground.scan(p, g, &mut roll, &mut pitch);
        let Some(pivot) = &self.pivot else {
            return finish(&roll, &pitch, p, SupportPhase::Rigid);
        };
        for (i, a) in pivot.axes().iter().enumerate() {
            roll.parts[i] = a.part;
        }
        pivot.scan(g, &mut roll);
        if roll.d < 0.0 {
            if let Some(side) = roll.axis {
                if let Some(r) = pivot.at_stop(side, g) {
                    return r;
                }
            }
        }
        finish(&roll, &pitch, p, SupportPhase::AxleFree)
    }
}

fn check_gravity(g: DVec3) -> Result<(), StabilityError> {
    if g.is_finite() && g.z < 0.0 {
        Ok(())
    } else {
        Err(StabilityError::GravityNotIntoGround { normal_m_s2: g.z })
    }
}

/// P: the centre of gravity projected along `g` onto the plane.
#[inline]
pub(crate) fn project(cg_m: DVec3, g: DVec3) -> DVec2 {
    cg_m.truncate() + g.truncate() * (cg_m.z / -g.z)
}

fn finish(
    roll: &Best,
    pitch: &Best,
    p: DVec2,
    phase: SupportPhase,
) -> Result<Stability, StabilityError> {
    let (Some(roll_edge), Some(pitch_edge)) = (roll.side, pitch.side) else {
        return Err(StabilityError::NoEdgeOfClass(if roll.side.is_none() {
            "lateral"
        } else {
            "front or rear"
        }));
    };
    Ok(Stability {
        si_roll: roll.si(),
        si_pitch: pitch.si(),
        roll_edge,
        pitch_edge,
        roll_margin: (roll.margin_dot, roll.margin_cross),
        pitch_margin: (pitch.margin_dot, pitch.margin_cross),
        projected_cg_m: p,
        phase,
        roll_part: roll.axis.map_or(RollPart::Whole, |i| roll.part_of(i)),
    })
}

/// Tilt margin of one edge (force-angle, Papadopoulos and Rey 1996), rad: the
/// angle through which the effective gravity must turn about the edge for the
/// line of action through the centre of gravity to pass through the edge.
/// Positive while the projection is inside. `d0_m` is the inward distance of the
/// centre of gravity's foot from the edge and `h_m` its height.
pub fn tilt_margin_rad(edge: &Edge, d0_m: f64, h_m: f64, gravity_m_s2: DVec3) -> f64 {
    let gw = gravity_m_s2.truncate().dot(edge.inward);
    let (dot, crs) = margin_vectors(d0_m, h_m, gw, gravity_m_s2.z);
    atan2(crs, dot)
}

/// In the plane across a tipping axis, with coordinates (w inward, z up): the
/// centre of gravity is at (rw, rz) from the axis and gravity is (gw, gz). The
/// margin is the signed angle from gravity to the vector from the centre of
/// gravity to the axis, (-rw, -rz); returns its (dot, cross).
#[inline]
pub(crate) fn margin_vectors(rw: f64, rz: f64, gw: f64, gz: f64) -> (f64, f64) {
    let (ew, ez) = (-rw, -rz);
    // Positive when gravity must turn outward to reach the axis: stable.
    let dot = gw * ew + gz * ez;
    let crs = gz * ew - gw * ez;
    (dot, crs)
}

/// A value monotone in atan2(y, x) on (-pi, pi], without trigonometry
/// ("diamond angle"), to find the smallest margin before one atan2.
#[inline]
fn pseudo_angle(x: f64, y: f64) -> f64 {
    let s = x.abs() + y.abs();
    if s == 0.0 {
        return 0.0;
    }
    let inv = 1.0 / s;
    let (ax, ay) = (x * inv, y * inv);
    if ay >= 0.0 {
        if ax >= 0.0 {
            ay
        } else {
            1.0 - ax
        }
    } else if ax >= 0.0 {
        ay
    } else {
        -1.0 + ax
    }
}

/// Running minimum of SI and margin over one class of edges. SI_i is kept as
/// the ratio d_i(P) / d_i(P0) in two parts and compared by cross-multiplying
/// (the denominators are positive), so that only the minimum is divided.
pub(crate) struct Best {
    pub(crate) d: f64,
    d0: f64,
    side: Option<EdgeSide>,
    /// Which axis through the joint gave the minimum, if one did.
    pub(crate) axis: Option<usize>,
    /// The part each axis through the joint belongs to.
    pub(crate) parts: [RollPart; 4],
    margin_key: f64,
    margin_dot: f64,
    margin_cross: f64,
}

impl Best {
    pub(crate) fn new() -> Self {
        Self {
            d: 0.0,
            d0: 1.0,
            side: None,
            axis: None,
            parts: [RollPart::Whole; 4],
            margin_key: f64::INFINITY,
            margin_dot: 0.0,
            margin_cross: 0.0,
        }
    }

    #[inline]
    pub(crate) fn offer(
        &mut self,
        d: f64,
        d0: f64,
        side: EdgeSide,
        axis: Option<usize>,
        margin: (f64, f64),
    ) {
        if self.side.is_none() || d * self.d0 < self.d * d0 {
            self.d = d;
            self.d0 = d0;
            self.side = Some(side);
            self.axis = axis;
        }
        let (dot, crs) = margin;
        let key = pseudo_angle(dot, crs);
        if key < self.margin_key {
            self.margin_key = key;
            self.margin_dot = dot;
            self.margin_cross = crs;
        }
    }

    fn part_of(&self, axis: usize) -> RollPart {
        self.parts.get(axis).copied().unwrap_or(RollPart::Whole)
    }

    pub(crate) fn si(&self) -> f64 {
        100.0 * self.d / self.d0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support_polygon::Segment;

    const TOL: f64 = 1e-12;

    /// A 1 m by 2 m rectangle, centre of gravity over its centre at height h.
    fn box_stance(h: f64) -> Stance {
        let seg = |x: f64, y0: f64, y1: f64| Segment {
            a: DVec2::new(x, y0),
            b: DVec2::new(x, y1),
        };
        Stance {
            contacts: [
                seg(0.0, 0.5, 0.3),
                seg(0.0, -0.3, -0.5),
                seg(2.0, 0.5, 0.3),
                seg(2.0, -0.3, -0.5),
            ],
            cg_m: DVec3::new(1.0, 0.0, h),
            longitudinal: DVec2::X,
            pivot: None,
            liquid: None,
        }
    }

    #[test]
    fn pseudo_angle_is_monotone_in_the_angle() {
        let mut last = f64::NEG_INFINITY;
        for i in 1..2000 {
            let a = -core::f64::consts::PI + i as f64 * core::f64::consts::TAU / 2000.0;
            let k = pseudo_angle(a.cos(), a.sin());
            assert!(k > last, "at {a}");
            last = k;
        }
    }

    #[test]
    fn level_ground_gives_100_and_atan_margins() {
        let s = box_stance(0.8);
        let r = evaluate(&s, DVec3::new(0.0, 0.0, -9.8)).unwrap();
        assert!((r.si_roll - 100.0).abs() < TOL);
        assert!((r.si_pitch - 100.0).abs() < TOL);
        assert!((r.roll_margin_rad() - (0.5f64 / 0.8).atan()).abs() < TOL);
        assert!((r.pitch_margin_rad() - (1.0f64 / 0.8).atan()).abs() < TOL);
    }

    #[test]
    fn sideways_gravity_to_the_left_tips_about_the_left_edge() {
        let s = box_stance(0.5);
        // Gravity leaning to +y (the vehicle's left) by tan = d / h = 0.5 / 0.5: P on the edge.
        let r = evaluate(&s, DVec3::new(0.0, 1.0, -1.0)).unwrap();
        assert_eq!(r.roll_edge, EdgeSide::Left);
        assert!(r.si_roll.abs() < 1e-9);
        assert!(r.roll_margin_rad().abs() < 1e-12);
        let beyond = evaluate(&s, DVec3::new(0.0, 1.2, -1.0)).unwrap();
        assert!(beyond.si_roll < 0.0 && beyond.roll_margin_rad() < 0.0);
    }

    #[test]
    fn forward_gravity_tips_about_the_front_edge() {
        let s = box_stance(0.5);
        // tan = d / h = 1.0 / 0.5.
        let r = evaluate(&s, DVec3::new(2.0, 0.0, -1.0)).unwrap();
        assert_eq!(r.pitch_edge, EdgeSide::Front);
        assert!(r.si_pitch.abs() < 1e-9);
    }

    #[test]
    fn upward_gravity_is_an_error_not_a_nan() {
        let s = box_stance(0.5);
        assert!(matches!(
            evaluate(&s, DVec3::new(0.0, 0.0, 1.0)),
            Err(StabilityError::GravityNotIntoGround { .. })
        ));
        assert!(evaluate(&s, DVec3::new(f64::NAN, 0.0, -1.0)).is_err());
    }

    #[test]
    fn cg_outside_is_an_error() {
        let mut s = box_stance(0.5);
        s.cg_m.x = 3.0;
        assert!(matches!(
            evaluate(&s, DVec3::new(0.0, 0.0, -9.8)),
            Err(StabilityError::CgOutsideSupport { .. })
        ));
    }
}
