//! Static overturn angle (SPEC section 6): for a vehicle standing on a plane
//! with a given heading, the slope at which the projection of its centre of
//! gravity reaches an edge of the support in force. As a function of heading
//! it is the vehicle's stability map.
//!
//! Heading is measured from the uphill direction to the vehicle's longitudinal
//! axis, anticlockwise seen from above: 0 nose uphill, 90 degrees with the
//! left side facing downhill, 180 nose downhill, 270 right side downhill.
//!
//! With a pivoting front axle the overturn has up to two phases: the axle
//! free (the body tips about a rear-contact-to-pivot axis), then, with stops,
//! body and axle rigid against the stop. The result is the slope at which the
//! vehicle finally goes over, with the first phase's slope beside it.

use glam::DVec2;

use crate::math::{atan, atan2, perp, unit, wrap_tau};
use crate::stability::{EdgeSide, GroundEdges, RollPart, StabilityError, Support};
use crate::stance::Stance;

/// Where and how a vehicle tips over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overturn {
    /// Slope of the plane at which it tips over, rad.
    pub angle_rad: f64,
    /// The edge it finally tips about.
    pub edge: EdgeSide,
    /// With a pivoting axle that has stops, when the free-axle support gave
    /// way first (the body rolled onto the stop): that slope, rad. `None` for
    /// a rigid vehicle, an axle without stops, or a tip about the front or
    /// rear edge.
    pub axle_free_rad: Option<f64>,
    /// With a roll joint, the part that tips first (an articulated tractor's
    /// front or rear half); the whole vehicle otherwise.
    pub part: RollPart,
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
/// so ground edge i is reached at tan(alpha_i) = d_i / (h k_i), where d_i is
/// the inward distance of the centre of gravity's foot and k_i the component
/// of the downhill direction along the edge's outward normal. An axis through
/// a raised pivot is reached when it, the centre of gravity and gravity are
/// coplanar. The vehicle tips at the smallest alpha_i.
pub fn static_overturn(
    stance: &Stance,
    heading_from_uphill_rad: f64,
) -> Result<Overturn, StabilityError> {
    support_overturn(&Support::new(stance)?, heading_from_uphill_rad)
}

/// [`static_overturn`] of a support already built.
pub fn support_overturn(
    support: &Support,
    heading_from_uphill_rad: f64,
) -> Result<Overturn, StabilityError> {
    if !heading_from_uphill_rad.is_finite() {
        return Err(StabilityError::NotFinite("heading"));
    }
    if support.has_liquid() {
        return settled_overturn(support, heading_from_uphill_rad);
    }
    let uphill = turn(support.longitudinal(), -heading_from_uphill_rad);
    let mut best = ground_overturn(support.ground(), uphill).map(|(t, e)| (t, e, None));
    if let Some(pivot) = support.pivot() {
        for (i, ax) in pivot.axes().iter().enumerate() {
            if let Some(t) = ax.overturn_tan(-uphill) {
                if best.is_none_or(|(bt, _, _)| t < bt) {
                    best = Some((t, ax.side, Some(i)));
                }
            }
        }
    }
    let (t, edge, axis) = best.ok_or(StabilityError::NoEdgeOfClass("downhill"))?;
    let part = match (axis, support.pivot()) {
        (Some(i), Some(p)) => p.axes()[i].part,
        _ => RollPart::Whole,
    };
    let free = Overturn {
        angle_rad: atan(t),
        edge,
        axle_free_rad: None,
        part,
    };
    let (Some(i), Some(stops)) = (axis, support.pivot().and_then(|p| p.stops.as_ref())) else {
        return Ok(free);
    };
    // The body rolls onto the stop; the vehicle goes over when the rigid
    // configuration there gives way too, at the same heading.
    let second = stops[i]
        .ground
        .as_ref()
        .and_then(|g| ground_overturn(g, turn(DVec2::X, -heading_from_uphill_rad)));
    Ok(match second {
        Some((t2, edge2)) if atan(t2) > free.angle_rad => Overturn {
            angle_rad: atan(t2),
            edge: edge2,
            axle_free_rad: Some(free.angle_rad),
            part,
        },
        _ => Overturn {
            axle_free_rad: Some(free.angle_rad),
            ..free
        },
    })
}

/// Slope steps of the scan for a vehicle whose centre of gravity moves with
/// the slope (liquid in tanks), rad: a quarter degree, then bisection.
const SETTLED_SCAN_STEP_RAD: f64 = 0.25 * core::f64::consts::PI / 180.0;
const SETTLED_BISECTIONS: usize = 40;

/// Overturn angle with the liquid settling as the slope rises: the smallest
/// slope at which the index of the support in force reaches zero, found by a
/// scan and bisection (the centre of gravity has no closed form then).
fn settled_overturn(
    support: &Support,
    heading_from_uphill_rad: f64,
) -> Result<Overturn, StabilityError> {
    let downhill = -turn(support.longitudinal(), -heading_from_uphill_rad);
    let g_at = |slope: f64| {
        let (s, c) = libm::sincos(slope);
        let g = crate::STANDARD_GRAVITY_M_S2;
        glam::DVec3::new(downhill.x * g * s, downhill.y * g * s, -g * c)
    };
    let min_si = |slope: f64| -> Result<(f64, EdgeSide), StabilityError> {
        let r = support.evaluate(g_at(slope))?;
        Ok(if r.si_roll <= r.si_pitch {
            (r.si_roll, r.roll_edge)
        } else {
            (r.si_pitch, r.pitch_edge)
        })
    };
    let top = core::f64::consts::FRAC_PI_2 - SETTLED_SCAN_STEP_RAD;
    let mut lo = 0.0;
    let mut hi = None;
    let mut a = SETTLED_SCAN_STEP_RAD;
    while a < top {
        // The liquid can leave the polygon while settling: that is tipping.
        let tipped = match min_si(a) {
            Ok((si, _)) => si < 0.0,
            Err(StabilityError::CgOutsideSupport { .. }) => true,
            Err(e) => return Err(e),
        };
        if tipped {
            hi = Some(a);
            break;
        }
        lo = a;
        a += SETTLED_SCAN_STEP_RAD;
    }
    let Some(mut hi) = hi else {
        return Err(StabilityError::NoEdgeOfClass("downhill"));
    };
    for _ in 0..SETTLED_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        match min_si(mid) {
            Ok((si, _)) if si >= 0.0 => lo = mid,
            _ => hi = mid,
        }
    }
    let r = support.evaluate(g_at(lo))?;
    let (edge, part) = if r.si_roll <= r.si_pitch {
        (r.roll_edge, r.roll_part)
    } else {
        (r.pitch_edge, RollPart::Whole)
    };
    Ok(Overturn {
        angle_rad: 0.5 * (lo + hi),
        edge,
        axle_free_rad: None,
        part,
    })
}

/// `v` turned anticlockwise by `angle_rad`.
fn turn(v: DVec2, angle_rad: f64) -> DVec2 {
    let u = unit(angle_rad);
    v * u.x + perp(v) * u.y
}

/// Smallest tan(alpha) over the ground edges for a plane rising along `uphill`.
fn ground_overturn(ground: &GroundEdges, uphill: DVec2) -> Option<(f64, EdgeSide)> {
    let h = ground.cg_m.z;
    let mut best: Option<(f64, EdgeSide)> = None;
    for e in ground.edges() {
        let k = e.edge.inward.dot(uphill);
        if k > ACROSS_SLOPE {
            let t = e.d0_m / (h * k);
            if best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, e.side));
            }
        }
    }
    best
}

/// Headings scanned for the minima of a map with a pivoting axle, and the
/// golden-section refinement after the scan (rad).
const MINIMA_SCAN_STEPS: usize = 720;
const MINIMA_REFINE_TOL_RAD: f64 = 1e-9;

/// The minima of the stability map: the smallest overturn angle over the
/// headings at which the vehicle tips sideways first, and the same for
/// tipping forward or backward.
///
/// For a rigid vehicle they are usually exact: the overturn angle about one
/// edge is smallest, atan(d_i / h), when that edge faces straight downhill
/// (on level ground, that edge's tilt margin); that value is taken when the
/// vehicle does tip about that edge first at that heading. Otherwise (a short
/// vehicle that tips backward before sideways there) and with a pivoting axle
/// they are found numerically: a scan every half degree, then golden-section
/// refinement around the lowest point of each class.
pub fn map_minima(stance: &Stance) -> Result<MapMinima, StabilityError> {
    let support = Support::new(stance)?;
    if support.pivot().is_some() || support.has_liquid() {
        return numeric_minima(&support);
    }
    let h = support.cg_m().z;
    let l = support.longitudinal();
    let mut lateral: Option<(f64, EdgeSide, DVec2)> = None;
    let mut longitudinal: Option<(f64, EdgeSide, DVec2)> = None;
    for e in support.ground().edges() {
        let slot = if e.side.is_lateral() {
            &mut lateral
        } else {
            &mut longitudinal
        };
        if slot.is_none_or(|(bd, _, _)| e.d0_m < bd) {
            *slot = Some((e.d0_m, e.side, e.edge.inward));
        }
    }
    let heading = |inward: DVec2| {
        // Uphill along the inward normal: heading = angle(l) - angle(inward).
        wrap_tau(atan2(l.y, l.x) - atan2(inward.y, inward.x))
    };
    let (Some(lat), Some(lon)) = (lateral, longitudinal) else {
        return Err(StabilityError::NoEdgeOfClass(if lateral.is_none() {
            "lateral"
        } else {
            "front or rear"
        }));
    };
    let at = |(d, edge, _): (f64, EdgeSide, DVec2)| Overturn {
        angle_rad: atan(d / h),
        edge,
        axle_free_rad: None,
        part: RollPart::Whole,
    };
    let exact = MapMinima {
        lateral: at(lat),
        lateral_heading_rad: heading(lat.2),
        longitudinal: at(lon),
        longitudinal_heading_rad: heading(lon.2),
    };
    // Each candidate holds if the vehicle really tips about that edge first there.
    let holds = |o: &Overturn, h: f64| {
        support_overturn(&support, h)
            .is_ok_and(|r| r.edge == o.edge && r.angle_rad >= o.angle_rad - EXACT_TOL_RAD)
    };
    if holds(&exact.lateral, exact.lateral_heading_rad)
        && holds(&exact.longitudinal, exact.longitudinal_heading_rad)
    {
        Ok(exact)
    } else {
        numeric_minima(&support)
    }
}

/// Rounding allowed between the closed-form minimum and the overturn angle
/// recomputed at its heading (a few operations on angles of order one).
const EXACT_TOL_RAD: f64 = 1e-12;

fn numeric_minima(support: &Support) -> Result<MapMinima, StabilityError> {
    let step = core::f64::consts::TAU / MINIMA_SCAN_STEPS as f64;
    let mut lateral: Option<(f64, f64)> = None; // (angle, heading)
    let mut longitudinal: Option<(f64, f64)> = None;
    for i in 0..MINIMA_SCAN_STEPS {
        let h = i as f64 * step;
        let o = support_overturn(support, h)?;
        let slot = if o.edge.is_lateral() {
            &mut lateral
        } else {
            &mut longitudinal
        };
        if slot.is_none_or(|(a, _)| o.angle_rad < a) {
            *slot = Some((o.angle_rad, h));
        }
    }
    let refine = |(_, h0): (f64, f64), lateral: bool| -> Result<(Overturn, f64), StabilityError> {
        // Golden section on [h0 - step, h0 + step], keeping to the class.
        let f = |h: f64| -> Result<f64, StabilityError> {
            let o = support_overturn(support, h)?;
            Ok(if o.edge.is_lateral() == lateral {
                o.angle_rad
            } else {
                f64::INFINITY
            })
        };
        let r = 0.618_033_988_749_894_9;
        let (mut a, mut b) = (h0 - step, h0 + step);
        let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
        let (mut fc, mut fd) = (f(c)?, f(d)?);
        while b - a > MINIMA_REFINE_TOL_RAD {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - r * (b - a);
                fc = f(c)?;
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + r * (b - a);
                fd = f(d)?;
            }
        }
        let mut h = wrap_tau(0.5 * (a + b));
        let mut o = support_overturn(support, h)?;
        if o.edge.is_lateral() != lateral
            || o.angle_rad > support_overturn(support, wrap_tau(h0))?.angle_rad
        {
            h = wrap_tau(h0);
            o = support_overturn(support, h)?;
        }
        Ok((o, h))
    };
    let (Some(lat), Some(lon)) = (lateral, longitudinal) else {
        return Err(StabilityError::NoEdgeOfClass(if lateral.is_none() {
            "lateral"
        } else {
            "front or rear"
        }));
    };
    let (lat_o, lat_h) = refine(lat, true)?;
    let (lon_o, lon_h) = refine(lon, false)?;
    Ok(MapMinima {
        lateral: lat_o,
        lateral_heading_rad: lat_h,
        longitudinal: lon_o,
        longitudinal_heading_rad: lon_h,
    })
}
