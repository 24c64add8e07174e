//! The normalised energy stability margin (Messuri and Klein 1985; Hirose et
//! al. 2001): the height the centre of gravity must rise, rotating about a
//! tipping axis, before it passes over it. Dividing the energy by m g leaves
//! a length; it is reported in metres per class of axis.

use glam::DVec3;

use crate::support::stability::{StabilityError, Support};

/// Energy stability margin, m: the smallest rise over each class of axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyMargin {
    /// Over the lateral axes (roll), m.
    pub roll_m: f64,
    /// Over the front and rear axes (pitch), m.
    pub pitch_m: f64,
}

/// Rise of a point at `r` from an axis through the origin along unit `u`,
/// turning about it until it is straight above the axis with respect to
/// `up`: the radius times the upward component across the axis, less the
/// present height above the axis. Negative past the axis.
#[inline]
pub(crate) fn rise_m(r: DVec3, u: DVec3, up: DVec3) -> f64 {
    let r_perp = r - u * r.dot(u);
    let up_perp = up - u * up.dot(u);
    let h = r_perp.dot(up_perp);
    r_perp.length() * up_perp.length() - h
}

impl Support {
    /// The energy stability margin under the effective gravity `gravity_m_s2`
    /// (stance frame), over the support polygon's edges. Where the projection
    /// is already outside an axis the margin for it is reported as minus the
    /// drop that has happened, so the value crosses zero with the index.
    pub fn energy_margin(&self, gravity_m_s2: DVec3) -> Result<EnergyMargin, StabilityError> {
        let g = gravity_m_s2;
        if !(g.is_finite() && g.length_squared() > 0.0) {
            return Err(StabilityError::NotFinite("effective gravity"));
        }
        let up = -g.normalize();
        let cg = self.cg_m();
        let stab = self.evaluate(g)?;
        let (mut roll, mut pitch) = (f64::INFINITY, f64::INFINITY);
        let mut offer = |lateral: bool, a: DVec3, u: DVec3, inside: bool| {
            let e = rise_m(cg - a, u, up);
            let e = if inside { e } else { -e };
            let slot = if lateral { &mut roll } else { &mut pitch };
            *slot = slot.min(e);
        };
        let p = stab.projected_cg_m;
        for e in self.ground().edges() {
            let a = DVec3::new(e.edge.start.x, e.edge.start.y, 0.0);
            let d = e.edge.direction();
            offer(
                e.side.is_lateral(),
                a,
                DVec3::new(d.x, d.y, 0.0),
                e.edge.distance_m(p) >= 0.0,
            );
        }
        Ok(EnergyMargin {
            roll_m: roll,
            pitch_m: pitch,
        })
    }
}
