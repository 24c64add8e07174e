//! Scalar maths through `libm`, so that the same code runs with and without `std`.

#[inline]
pub(crate) fn sin(x: f64) -> f64 {
    libm::sin(x)
}
#[inline]
pub(crate) fn cos(x: f64) -> f64 {
    libm::cos(x)
}
#[inline]
pub(crate) fn tan(x: f64) -> f64 {
    libm::tan(x)
}
#[inline]
pub(crate) fn atan(x: f64) -> f64 {
    libm::atan(x)
}
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}
#[inline]
pub(crate) fn asin(x: f64) -> f64 {
    libm::asin(x)
}
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// Unit vector at `angle_rad` from the x axis, anticlockwise.
#[inline]
pub(crate) fn unit(angle_rad: f64) -> glam::DVec2 {
    let (s, c) = libm::sincos(angle_rad);
    glam::DVec2::new(c, s)
}

/// The vector turned a quarter turn anticlockwise.
#[inline]
pub(crate) fn perp(v: glam::DVec2) -> glam::DVec2 {
    glam::DVec2::new(-v.y, v.x)
}

/// z component of the cross product of two plane vectors.
#[inline]
pub(crate) fn cross(a: glam::DVec2, b: glam::DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The angle brought into [0, 2 pi).
#[inline]
pub(crate) fn wrap_tau(angle_rad: f64) -> f64 {
    let tau = core::f64::consts::TAU;
    let r = libm::fmod(angle_rad, tau);
    let r = if r < 0.0 { r + tau } else { r };
    // fmod of a value just below a multiple can round up to tau.
    if r >= tau {
        0.0
    } else {
        r
    }
}
