//! Static overturn angle (SPEC section 6): for a vehicle standing on a plane
//! with a given heading, the slope at which the projection of its centre of
//! gravity reaches an edge of the support polygon. As a function of heading it
//! is the vehicle's stability map.
//!
//! Heading is measured from the uphill direction to the vehicle's longitudinal
//! axis, anticlockwise seen from above: 0 nose uphill, 90 degrees with the
//! left side facing downhill, 180 nose downhill, 270 right side downhill.

use glam::DVec2;

use crate::math::{atan, atan2, perp, unit, wrap_tau};
use crate::stability::{EdgeSide, StabilityError};
use crate::stance::Stance;
use crate::support_polygon::SupportPolygon;

/// Where and how a vehicle tips over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overturn {
    /// Slope of the plane at which it tips, rad.
    pub angle_rad: f64,
    /// The edge it tips about.
    pub edge: EdgeSide,
}

/// The lowest points of the stability map, with their headings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapMinima {
    /// Smallest overturn angle about a lateral edge (a side overturn).
    pub lateral: Overturn,
    /// Heading at which it occurs, rad in [0, 2 pi).
    pub lateral_heading_rad: f64,
    /// Smallest overturn angle about a front or rear edge.
    pub longitudinal: Overturn,
    /// Heading at which it occurs, rad in [0, 2 pi).
    pub longitudinal_heading_rad: f64,
}

/// Below this, an edge's outward normal is taken as level with the contour
/// line: the slope's downhill pull does not move P toward it at all. Relative
/// to the unit normal; any real tipping edge has a component far above it.
const ACROSS_SLOPE: f64 = 1e-12;

/// Static overturn angle for `heading_from_uphill_rad`.
///
/// On a plane of slope alpha the projection moves downhill by h tan(alpha),
/// so edge i is reached at tan(alpha_i) = d_i / (h k_i), where d_i is the
/// inward distance of the centre of gravity's foot and k_i the component of
/// the downhill direction along the edge's outward normal. The vehicle tips at
/// the smallest alpha_i.
pub fn static_overturn(
    stance: &Stance,
    heading_from_uphill_rad: f64,
) -> Result<Overturn, StabilityError> {
    let polygon = SupportPolygon::from_contacts(&stance.contacts)?;
    let h = checked_height(stance)?;
    if !heading_from_uphill_rad.is_finite() {
        return Err(StabilityError::NotFinite("heading"));
    }
    let p0 = stance.cg_m.truncate();
    let l = stance.longitudinal;
    // Uphill is the longitudinal axis turned back by the heading.
    let u = unit(-heading_from_uphill_rad);
    let uphill = l * u.x + perp(l) * u.y;
    let mut best: Option<(f64, EdgeSide)> = None;
    for e in polygon.edges() {
        let d0 = e.distance_m(p0);
        if !(d0 > 0.0) {
            return Err(StabilityError::CgOutsideSupport { outside_m: -d0 });
        }
        let k = e.inward.dot(uphill);
        if k > ACROSS_SLOPE {
            let t = d0 / (h * k);
            if best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, EdgeSide::classify(e.inward, l)));
            }
        }
    }
    let (t, edge) = best.ok_or(StabilityError::NoEdgeOfClass("downhill"))?;
    Ok(Overturn {
        angle_rad: atan(t),
        edge,
    })
}

/// The minima of the stability map, in closed form: the overturn angle about
/// one edge is smallest, atan(d_i / h), when that edge faces straight
/// downhill. The lateral minimum is the smallest over the lateral edges, the
/// longitudinal over the front and rear edges. Each is the slope at which the
/// vehicle tips about that edge taken alone; on level ground it equals that
/// edge's tilt margin.
pub fn map_minima(stance: &Stance) -> Result<MapMinima, StabilityError> {
    let polygon = SupportPolygon::from_contacts(&stance.contacts)?;
    let h = checked_height(stance)?;
    let p0 = stance.cg_m.truncate();
    let l = stance.longitudinal;
    let mut lateral: Option<(f64, EdgeSide, DVec2)> = None;
    let mut longitudinal: Option<(f64, EdgeSide, DVec2)> = None;
    for e in polygon.edges() {
        let d0 = e.distance_m(p0);
        if !(d0 > 0.0) {
            return Err(StabilityError::CgOutsideSupport { outside_m: -d0 });
        }
        let side = EdgeSide::classify(e.inward, l);
        let slot = if side.is_lateral() {
            &mut lateral
        } else {
            &mut longitudinal
        };
        if slot.is_none_or(|(bd, _, _)| d0 < bd) {
            *slot = Some((d0, side, e.inward));
        }
    }
    let heading = |inward: DVec2| {
        // Uphill along the inward normal: heading = angle(l) - angle(inward).
        let a = atan2(l.y, l.x) - atan2(inward.y, inward.x);
        wrap_tau(a)
    };
    let (Some(lat), Some(lon)) = (lateral, longitudinal) else {
        return Err(StabilityError::NoEdgeOfClass(if lateral.is_none() {
            "lateral"
        } else {
            "front or rear"
        }));
    };
    Ok(MapMinima {
        lateral: Overturn {
            angle_rad: atan(lat.0 / h),
            edge: lat.1,
        },
        lateral_heading_rad: heading(lat.2),
        longitudinal: Overturn {
            angle_rad: atan(lon.0 / h),
            edge: lon.1,
        },
        longitudinal_heading_rad: heading(lon.2),
    })
}

fn checked_height(stance: &Stance) -> Result<f64, StabilityError> {
    let h = stance.cg_m.z;
    if h.is_finite() && h > 0.0 {
        Ok(h)
    } else {
        Err(StabilityError::CgNotAboveGround { height_m: h })
    }
}
