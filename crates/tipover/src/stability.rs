//! Stability measures of a stance under an effective gravity (SPEC section 6):
//! the physical stability index per edge and the tilt margin (force-angle).

use glam::{DVec2, DVec3};

use crate::math::{atan2, cross};
use crate::stance::Stance;
use crate::support_polygon::{Edge, PolygonError, SupportPolygon};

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
    /// Smallest tilt margin over the lateral edges, rad.
    pub roll_margin_rad: f64,
    /// Smallest tilt margin over the front and rear edges, rad.
    pub pitch_margin_rad: f64,
    /// P: where the line through the centre of gravity along the effective
    /// gravity meets the plane, plane coordinates, m.
    pub projected_cg_m: DVec2,
}

impl Stability {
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
pub fn evaluate(stance: &Stance, gravity_m_s2: DVec3) -> Result<Stability, StabilityError> {
    let polygon = SupportPolygon::from_contacts(&stance.contacts)?;
    evaluate_on(&polygon, stance, gravity_m_s2)
}

/// [`evaluate`] with a polygon already built from `stance.contacts`.
pub fn evaluate_on(
    polygon: &SupportPolygon,
    stance: &Stance,
    gravity_m_s2: DVec3,
) -> Result<Stability, StabilityError> {
    let g = gravity_m_s2;
    if !(g.is_finite() && g.z < 0.0) {
        return Err(StabilityError::GravityNotIntoGround { normal_m_s2: g.z });
    }
    let h = stance.cg_m.z;
    if !(h.is_finite() && h > 0.0) {
        return Err(StabilityError::CgNotAboveGround { height_m: h });
    }
    let p0 = stance.cg_m.truncate();
    let p = p0 + g.truncate() * (h / -g.z);

    let mut roll = Best::new();
    let mut pitch = Best::new();
    for edge in polygon.edges() {
        let d0 = edge.distance_m(p0);
        if d0.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            return Err(StabilityError::CgOutsideSupport { outside_m: -d0 });
        }
        let si = 100.0 * edge.distance_m(p) / d0;
        let side = EdgeSide::classify(edge.inward, stance.longitudinal);
        let target = if side.is_lateral() {
            &mut roll
        } else {
            &mut pitch
        };
        target.offer(si, side, &edge, d0, h, g);
    }
    let (Some(roll_edge), Some(pitch_edge)) = (roll.side, pitch.side) else {
        return Err(StabilityError::NoEdgeOfClass(if roll.side.is_none() {
            "lateral"
        } else {
            "front or rear"
        }));
    };
    Ok(Stability {
        si_roll: roll.si,
        si_pitch: pitch.si,
        roll_edge,
        pitch_edge,
        roll_margin_rad: roll.margin_rad(),
        pitch_margin_rad: pitch.margin_rad(),
        projected_cg_m: p,
    })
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
    let (ax, ay) = (x / s, y / s);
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

/// Running minimum of SI and margin over one class of edges.
struct Best {
    si: f64,
    side: Option<EdgeSide>,
    margin_key: f64,
    margin_dot: f64,
    margin_cross: f64,
}

impl Best {
    fn new() -> Self {
        Self {
            si: f64::INFINITY,
            side: None,
            margin_key: f64::INFINITY,
            margin_dot: 0.0,
            margin_cross: 0.0,
        }
    }

    #[inline]
    fn offer(&mut self, si: f64, side: EdgeSide, edge: &Edge, d0: f64, h: f64, g: DVec3) {
        if self.side.is_none() || si < self.si {
            self.si = si;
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

    fn margin_rad(&self) -> f64 {
        atan2(self.margin_cross, self.margin_dot)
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
        assert!((r.roll_margin_rad - (0.5f64 / 0.8).atan()).abs() < TOL);
        assert!((r.pitch_margin_rad - (1.0f64 / 0.8).atan()).abs() < TOL);
    }

    #[test]
    fn sideways_gravity_to_the_left_tips_about_the_left_edge() {
        let s = box_stance(0.5);
        // Gravity leaning to +y (the vehicle's left) by tan = d / h = 0.5 / 0.5: P on the edge.
        let r = evaluate(&s, DVec3::new(0.0, 1.0, -1.0)).unwrap();
        assert_eq!(r.roll_edge, EdgeSide::Left);
        assert!(r.si_roll.abs() < 1e-9);
        assert!(r.roll_margin_rad.abs() < 1e-12);
        let beyond = evaluate(&s, DVec3::new(0.0, 1.2, -1.0)).unwrap();
        assert!(beyond.si_roll < 0.0 && beyond.roll_margin_rad < 0.0);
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
