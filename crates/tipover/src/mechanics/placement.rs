//! Setting a vehicle down on a ground: the configuration whose rim plane
//! is the plane fitted under its contacts, and the placement that holds it
//! there while it settles.

use glam::{DMat3, DVec2, DVec3};

use super::config::Config;
use super::model::Model;
use super::solver::{Equilibrium, EquilibriumError, Placement, Solver, State};
use crate::ground::Ground;

/// The vehicle on `ground` with its rear axle centre over the frame's
/// origin and its nose along x: its rim plane (where its contact segments
/// lie) on the plane fitted by least squares to the ground under its
/// eight contact ends, so that on a plane each tyre carries its static
/// load. The reference configuration itself on the plane z = 0.
pub fn set_down<G: Ground + ?Sized>(model: &Model, ground: &G) -> State {
    set_down_heading(model, ground, DVec2::X)
}

/// [`set_down`] with the nose along `heading` (unit, seen from above).
pub fn set_down_heading<G: Ground + ?Sized>(model: &Model, ground: &G, heading: DVec2) -> State {
    if let Some(p) = ground.plane() {
        if p.height_m == 0.0 && p.gradient == DVec2::ZERO && heading == DVec2::X {
            return State::REFERENCE;
        }
    }
    State::REFERENCE
        .at(set_down_at(model, ground, DVec2::ZERO, heading).unwrap_or(Config::REFERENCE))
}

/// The configuration set down with the rear axle centre over `site`
/// (seen from above) and the nose along `heading`: its rim plane on the
/// plane fitted under its contact ends there. `None` where the ground has
/// no height under an end.
pub fn set_down_at<G: Ground + ?Sized>(
    model: &Model,
    ground: &G,
    site: DVec2,
    heading: DVec2,
) -> Option<Config> {
    let (s, c) = (heading.y, heading.x);
    let mut pts = [DVec2::ZERO; 8];
    for (i, t) in model.tyres.iter().enumerate() {
        for e in 0..2 {
            let q = t.ends_m[e].truncate();
            pts[2 * i + e] = site + DVec2::new(c * q.x - s * q.y, s * q.x + c * q.y);
        }
    }
    let (c, grad) = fit_plane(ground, &pts)?;
    let mut config = plane_config(c + grad.dot(site), grad, heading);
    config.position_m.x = site.x;
    config.position_m.y = site.y;
    Some(config)
}

/// The vehicle set down on `ground` with its rear axle centre over the
/// origin and its nose along `heading`, and settled there under `g`: its
/// equilibrium and the state reached.
pub fn settle<G: Ground + ?Sized>(
    model: &Model,
    ground: &G,
    heading: DVec2,
    g: DVec3,
) -> Result<(Equilibrium, State), EquilibriumError> {
    let mut state = set_down_heading(model, ground, heading);
    let hold = Placement {
        site_m: DVec3::ZERO,
        up: DVec3::Z,
        heading: DVec3::new(heading.x, heading.y, 0.0).normalize(),
    };
    let eq = Solver::new(model, ground).place(&hold, &mut state, g)?;
    Ok((eq, state))
}

/// The configuration whose rim plane is the plane z = c + grad . (x, y),
/// origin over (0, 0), nose along `heading` seen from above.
pub fn plane_config(c: f64, grad: DVec2, heading: DVec2) -> Config {
    let z = DVec3::new(-grad.x, -grad.y, 1.0).normalize();
    let x = DVec3::new(heading.x, heading.y, grad.dot(heading)).normalize();
    let y = z.cross(x);
    Config {
        position_m: DVec3::new(0.0, 0.0, c),
        rotation: DMat3::from_cols(x, y, z),
        joint_rad: 0.0,
    }
}

/// The plane z = c + g . (x, y) fitted to the ground's heights at `pts`;
/// `None` where a point has no height or they are degenerate.
pub fn fit_plane<G: Ground + ?Sized>(ground: &G, pts: &[DVec2]) -> Option<(f64, DVec2)> {
    let n = pts.len() as f64;
    let mean = pts.iter().copied().sum::<DVec2>() / n;
    let mut a = DMat3::ZERO;
    let mut b = DVec3::ZERO;
    for p in pts {
        let z = ground.height_m(*p)?;
        let q = *p - mean;
        let r = DVec3::new(1.0, q.x, q.y);
        a += DMat3::from_cols(r * r.x, r * r.y, r * r.z);
        b += r * z;
    }
    let det = a.determinant();
    if !(det.abs() > 1e-12 * (a.x_axis.x * a.x_axis.x * a.x_axis.x).max(1e-300)) {
        return None;
    }
    let k = a.inverse() * b;
    let grad = DVec2::new(k.y, k.z);
    Some((k.x - grad.dot(mean), grad))
}

/// Where [`super::Solver::place`] holds a vehicle set down at `state`:
/// its rear axle centre on the vertical (the ground frame's z) through
/// where it is, its heading seen from above as it is.
pub fn at_origin<G: Ground + ?Sized>(_model: &Model, _ground: &G, state: &State) -> Placement {
    let x = state.config.rotation.x_axis;
    let h = DVec3::new(x.x, x.y, 0.0).normalize();
    Placement {
        site_m: state.config.position_m,
        up: DVec3::Z,
        heading: h,
    }
}
