//! Grounds of the dynamic model as functions of time and position (MODEL
//! section 11): the height h under a contact point along the base slope's
//! normal Z, at (X, Y) of the ground frame (X along the contour, Y up the
//! slope), with its partial derivatives, so that the penetration's rate
//! dd/dt = dh/dt + (dh/dX) vX + (dh/dY) vY - vZ is exact.
//!
//! An event acts on the points of the named wheels only: a plate under one
//! side's wheels that drops along a C1 cosine ramp ([`PlateDrop`]), a
//! half-sine bump under one side's wheels ([`HalfSineBump`]). A static
//! terrain is any [`crate::ground::Ground`] ([`Terrain`]), its height and
//! normal taken in one lookup.

use glam::DVec2;

use crate::ground::Ground;

/// Which side of the vehicle (body frame: left is +y).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// The left wheels (uphill in the scenarios: the slope rises to +Y).
    Left,
    /// The right wheels (downhill).
    Right,
}

impl Side {
    /// `"left"` or `"right"`.
    pub fn name(&self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// The other side.
    pub fn mirrored(&self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// True for a wheel of this side (wheels: 0 rear left, 1 rear right, 2
    /// front left, 3 front right).
    #[inline]
    pub fn has_wheel(&self, wheel: usize) -> bool {
        (wheel % 2 == 0) == (*self == Side::Left)
    }
}

/// The ground under one contact point at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundSample {
    /// Height along Z, m.
    pub height_m: f64,
    /// dh/dX.
    pub slope_x: f64,
    /// dh/dY.
    pub slope_y: f64,
    /// dh/dt at the fixed point, m/s.
    pub rate_m_s: f64,
}

impl GroundSample {
    /// Height zero, level, still.
    pub const LEVEL: GroundSample = GroundSample {
        height_m: 0.0,
        slope_x: 0.0,
        slope_y: 0.0,
        rate_m_s: 0.0,
    };
}

/// A ground of the dynamic model.
pub trait EventGround {
    /// The ground under the contact point at `xy` (ground frame, m) of
    /// `wheel` (0 rear left, 1 rear right, 2 front left, 3 front right) at
    /// time `t_s`; `None` where there is no ground (outside a height field):
    /// that point carries nothing.
    fn sample(&self, t_s: f64, xy: DVec2, wheel: usize) -> Option<GroundSample>;
}

impl<G: EventGround + ?Sized> EventGround for &G {
    #[inline]
    fn sample(&self, t_s: f64, xy: DVec2, wheel: usize) -> Option<GroundSample> {
        (**self).sample(t_s, xy, wheel)
    }
}

/// The base slope itself: h = 0 everywhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level;

impl EventGround for Level {
    #[inline]
    fn sample(&self, _t_s: f64, _xy: DVec2, _wheel: usize) -> Option<GroundSample> {
        Some(GroundSample::LEVEL)
    }
}

/// Duration of a plate's drop, s (MODEL section 11).
pub const DROP_RAMP_S: f64 = 0.05;
/// Length of a half-sine bump along X, m (MODEL section 11).
pub const BUMP_LENGTH_M: f64 = 0.6;

/// A plate under one side's wheels that falls by `depth_m` along a C1
/// cosine ramp over `ramp_s`, starting at `start_s`:
/// h = -D (1 - cos(pi (t - t0) / T)) / 2 during the ramp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateDrop {
    /// The side whose wheels stand on the plate.
    pub side: Side,
    /// When the fall starts, s.
    pub start_s: f64,
    /// How far it falls, m (>= 0).
    pub depth_m: f64,
    /// How long it takes, s (> 0).
    pub ramp_s: f64,
}

impl EventGround for PlateDrop {
    #[inline]
    fn sample(&self, t_s: f64, _xy: DVec2, wheel: usize) -> Option<GroundSample> {
        if !self.side.has_wheel(wheel) || t_s <= self.start_s {
            return Some(GroundSample::LEVEL);
        }
        let u = (t_s - self.start_s) / self.ramp_s;
        if u >= 1.0 {
            return Some(GroundSample {
                height_m: -self.depth_m,
                ..GroundSample::LEVEL
            });
        }
        let w = core::f64::consts::PI / self.ramp_s;
        let (s, c) = libm::sincos(core::f64::consts::PI * u);
        Some(GroundSample {
            height_m: -0.5 * self.depth_m * (1.0 - c),
            slope_x: 0.0,
            slope_y: 0.0,
            rate_m_s: -0.5 * self.depth_m * w * s,
        })
    }
}

/// A half-sine bump under one side's wheels, across the whole width of
/// that side: h = H sin(pi (X - X0) / L) for X0 <= X <= X0 + L.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSineBump {
    /// The side whose wheels meet it.
    pub side: Side,
    /// Where it starts along X, m.
    pub start_x_m: f64,
    /// Its height, m (>= 0).
    pub height_m: f64,
    /// Its length along X, m (> 0).
    pub length_m: f64,
}

impl EventGround for HalfSineBump {
    #[inline]
    fn sample(&self, _t_s: f64, xy: DVec2, wheel: usize) -> Option<GroundSample> {
        let u = (xy.x - self.start_x_m) / self.length_m;
        if !(self.side.has_wheel(wheel) && u > 0.0 && u < 1.0) {
            return Some(GroundSample::LEVEL);
        }
        let k = core::f64::consts::PI / self.length_m;
        let (s, c) = libm::sincos(core::f64::consts::PI * u);
        Some(GroundSample {
            height_m: self.height_m * s,
            slope_x: self.height_m * k * c,
            slope_y: 0.0,
            rate_m_s: 0.0,
        })
    }
}

/// A static terrain: any statics [`Ground`] in the ground frame, its
/// height along Z and its slopes from the normal (dh/dX = -n_X / n_Z).
#[derive(Clone, Copy, Debug)]
pub struct Terrain<G>(pub G);

impl<G: Ground> EventGround for Terrain<G> {
    #[inline]
    fn sample(&self, _t_s: f64, xy: DVec2, _wheel: usize) -> Option<GroundSample> {
        let (h, n) = self.0.height_and_normal(xy)?;
        if !(n.z > 0.0) {
            return None;
        }
        Some(GroundSample {
            height_m: h,
            slope_x: -n.x / n.z,
            slope_y: -n.y / n.z,
            rate_m_s: 0.0,
        })
    }
}

#[cfg(test)]
// The laws give exact values (zeros, preloads, held slopes): compared exactly.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn the_drop_is_c1_and_only_under_its_side() {
        let d = PlateDrop {
            side: Side::Left,
            start_s: 0.5,
            depth_m: 0.2,
            ramp_s: DROP_RAMP_S,
        };
        let at = |t: f64, w: usize| d.sample(t, DVec2::ZERO, w).unwrap();
        assert_eq!(at(0.6, 1).height_m, 0.0);
        assert_eq!(at(0.6, 3).height_m, 0.0);
        assert_eq!(at(0.5, 0).height_m, 0.0);
        assert!((at(0.525, 0).height_m + 0.1).abs() < 1e-12);
        assert!((at(0.56, 2).height_m + 0.2).abs() < 1e-15);
        // Rate: the derivative of the height, zero at both ends (C1).
        for t in [0.5001, 0.51, 0.53, 0.5499] {
            let h = 1e-7;
            let fd = (at(t + h, 0).height_m - at(t - h, 0).height_m) / (2.0 * h);
            assert!((fd - at(t, 0).rate_m_s).abs() < 1e-5, "{t}");
        }
        assert!(at(0.5 + 1e-9, 0).rate_m_s.abs() < 1e-5);
        assert!(at(0.55 - 1e-9, 0).rate_m_s.abs() < 1e-5);
    }

    #[test]
    fn the_bump_is_a_half_sine_with_its_slope() {
        let b = HalfSineBump {
            side: Side::Left,
            start_x_m: 2.0,
            height_m: 0.1,
            length_m: BUMP_LENGTH_M,
        };
        let at = |x: f64, w: usize| b.sample(0.0, DVec2::new(x, 0.3), w).unwrap();
        assert!((at(2.3, 0).height_m - 0.1).abs() < 1e-15);
        assert_eq!(at(2.3, 1).height_m, 0.0);
        assert_eq!(at(1.9, 2).height_m, 0.0);
        assert_eq!(at(2.7, 2).height_m, 0.0);
        for x in [2.05, 2.2, 2.45] {
            let h = 1e-7;
            let fd = (at(x + h, 2).height_m - at(x - h, 2).height_m) / (2.0 * h);
            assert!((fd - at(x, 2).slope_x).abs() < 1e-6);
        }
    }

    #[test]
    fn a_static_ground_gives_its_slope_from_the_normal() {
        let t = Terrain(crate::ground::Obstacle {
            base: crate::ground::Flat,
            centre_m: DVec2::new(1.0, 0.0),
            half_size_m: DVec2::new(0.5, 0.5),
            height_m: 0.1,
            shape: crate::ground::ObstacleShape::Bump,
        });
        for x in [0.7, 0.9, 1.2] {
            let p = DVec2::new(x, 0.1);
            let s = t.sample(0.0, p, 0).unwrap();
            let h = 1e-6;
            let fx = (t.sample(0.0, p + DVec2::X * h, 0).unwrap().height_m
                - t.sample(0.0, p - DVec2::X * h, 0).unwrap().height_m)
                / (2.0 * h);
            assert!((fx - s.slope_x).abs() < 1e-6, "{x}: {fx} {}", s.slope_x);
        }
    }
}
