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

/// One edge of a [`Support`], with what does not change with gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SupportEdge {
    edge: Edge,
    side: EdgeSide,
    /// d_i(P0): inward distance of the centre of gravity's foot, m (> 0).
    d0_m: f64,
}

/// A stance's support polygon with its edges classified and the centre of
/// gravity's distances to them: everything the indices need that does not
/// depend on gravity. A rigid stance moved on the plane keeps it, so a sweep
/// or a monitor builds it once per steering state and evaluates it in the
/// stance's own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    polygon: SupportPolygon,
    edges: [SupportEdge; MAX_VERTICES],
    cg_m: DVec3,
}

impl Support {
    /// Build and check: the centre of gravity above the plane and its foot
    /// strictly inside the polygon, which has lateral and front/rear edges.
    pub fn new(stance: &Stance) -> Result<Self, StabilityError> {
        let polygon = SupportPolygon::from_contacts(&stance.contacts)?;
        let h = stance.cg_m.z;
        if !(h.is_finite() && h > 0.0) {
            return Err(StabilityError::CgNotAboveGround { height_m: h });
        }
        let p0 = stance.cg_m.truncate();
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
        let (mut lateral, mut other) = (false, false);
        for (slot, edge) in edges.iter_mut().zip(polygon.edges()) {
            let d0_m = edge.distance_m(p0);
            if !(d0_m > 0.0) {
                return Err(StabilityError::CgOutsideSupport { outside_m: -d0_m });
            }
            let side = EdgeSide::classify(edge.inward, stance.longitudinal);
            lateral |= side.is_lateral();
            other |= !side.is_lateral();
            *slot = SupportEdge { edge, side, d0_m };
        }
        if !(lateral && other) {
            return Err(StabilityError::NoEdgeOfClass(if lateral {
                "front or rear"
            } else {
                "lateral"
            }));
        }
        Ok(Self {
            polygon,
            edges,
            cg_m: stance.cg_m,
        })
    }

    /// The support polygon.
    pub fn polygon(&self) -> &SupportPolygon {
        &self.polygon
    }

    /// Centre of gravity, m, in the stance's frame (z its height).
    pub fn cg_m(&self) -> DVec3 {
        self.cg_m
    }

    /// Indices and margins under `gravity_m_s2`, in the stance's frame.
    pub fn evaluate(&self, gravity_m_s2: DVec3) -> Result<Stability, StabilityError> {
        let g = gravity_m_s2;
        if !(g.is_finite() && g.z < 0.0) {
            return Err(StabilityError::GravityNotIntoGround { normal_m_s2: g.z });
        }
        let h = self.cg_m.z;
        let p0 = self.cg_m.truncate();
        let p = p0 + g.truncate() * (h / -g.z);
        let mut roll = Best::new();
        let mut pitch = Best::new();
        for e in &self.edges[..self.polygon.vertices().len()] {
            let target = if e.side.is_lateral() {
                &mut roll
            } else {
                &mut pitch
            };
            target.offer(e.edge.distance_m(p), e.d0_m, e.side, &e.edge, h, g);
        }
        // Both classes are present: checked in `new`.
        Ok(Stability {
            si_roll: roll.si(),
            si_pitch: pitch.si(),
            roll_edge: roll.side.unwrap_or(EdgeSide::Left),
            pitch_edge: pitch.side.unwrap_or(EdgeSide::Front),
            roll_margin: (roll.margin_dot, roll.margin_cross),
            pitch_margin: (pitch.margin_dot, pitch.margin_cross),
            projected_cg_m: p,
        })
    }
}

/// Tilt margin of one edge (force-angle, Papadopoulos and Rey 1996), rad: the
/// angle through which the effective gravity must turn about the edge for the
/// line of action through the centre of gravity to pass through the edge.
/// Positive while the projection is inside. `d0_m` is the inward distance of the
/// centre of gravity's foot from the edge and `h_m` its height.
pub fn tilt_margin_rad(edge: &Edge, d0_m: f64, h_m: f64, gravity_m_s2: DVec3) -> f64 {
    let (dot, crs) = margin_vectors(edge, d0_m, h_m, gravity_m_s2);
    atan2(crs, dot)
}

/// In the plane across the edge, with coordinates (w inward, z up): gravity is
/// (g_w, g_z) and the vector from the centre of gravity to the edge is
/// (-d0, -h). The margin is the signed angle from the first to the second;
/// returns (dot, cross) of the two.
#[inline]
fn margin_vectors(edge: &Edge, d0_m: f64, h_m: f64, g: DVec3) -> (f64, f64) {
    let gw = g.truncate().dot(edge.inward);
    let gz = g.z;
    let (ew, ez) = (-d0_m, -h_m);
    // Angle measured positive when gravity turns outward toward the edge, so
    // that the margin is positive inside.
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
struct Best {
    d: f64,
    d0: f64,
    side: Option<EdgeSide>,
    margin_key: f64,
    margin_dot: f64,
    margin_cross: f64,
}

impl Best {
    fn new() -> Self {
        Self {
            d: 0.0,
            d0: 1.0,
            side: None,
            margin_key: f64::INFINITY,
            margin_dot: 0.0,
            margin_cross: 0.0,
        }
    }

    #[inline]
    fn offer(&mut self, d: f64, d0: f64, side: EdgeSide, edge: &Edge, h: f64, g: DVec3) {
        if self.side.is_none() || d * self.d0 < self.d * d0 {
            self.d = d;
            self.d0 = d0;
            self.side = Some(side);
        }
        let (dot, crs) = margin_vectors(edge, d0, h, g);
        let key = pseudo_angle(dot, crs);
        if key < self.margin_key {
            self.margin_key = key;
            self.margin_dot = dot;
            self.margin_cross = crs;
        }
    }

    fn si(&self) -> f64 {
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
