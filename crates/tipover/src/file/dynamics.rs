//! The `[dynamics]` table of a vehicle file (MODEL section 11): what the
//! time-domain model needs beyond the statics, documented field by field
//! in `vehicles/README.md`.
//!
//! ```toml
//! [dynamics]
//! friction = 0.9               # mu of the tyres' regularised Coulomb law
//! friction_eps_m_s = 0.05      # its regularising slip speed
//! [dynamics.chassis]           # articulated: [dynamics.rear] and [dynamics.front]
//! inertia_kg_m2 = { xx = 160, yy = 380, zz = 420 }   # optional xy, xz, yz
//! [dynamics.front_axle]        # a pivoting axle's own body, and the front tyres
//! mass_kg = 60
//! cg = { forward_m = 1.20, left_m = 0.0, height_m = 0.30 }
//! inertia_kg_m2 = { xx = 4.65, yy = 1.0, zz = 4.65 }
//! tyre_damping_n_s_m = 3000    # per tyre (each of its two contact points: half)
//! [dynamics.rear_axle]
//! tyre_damping_n_s_m = 3000
//! [dynamics.stops]             # the pivot's or the oscillating joint's stops
//! stiffness_n_m_rad = 2e5
//! damping_n_m_s_rad = 2e3
//! ```
//!
//! Every field is optional: what is not given is estimated by a stated
//! rule ([`crate::dynamics::estimate`]) and a note says so. Inertias are
//! about each body's own centre of gravity without the `[[mass]]` entries
//! (those are added as point masses) and without tanks' liquid (which the
//! model adds as point masses at its resting centroid).

use std::string::String;
use std::vec::Vec;

use glam::DVec3;
use serde::Deserialize;
use toml::Spanned;

use super::{located, toml_error, FileError, VehicleFile};
use crate::dynamics::{
    estimate, AxleBody, DynamicModel, DynamicSpec, FrictionLaw, Inertia, SecondBody, StopLaw,
    TyreLaw,
};
use crate::vehicle::{Body, CgSpec, Vehicle};

/// The dynamic parameters read from a vehicle file.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsFile {
    /// The parameters, estimates filled in.
    pub spec: DynamicSpec,
    /// One note for each value estimated rather than given: the field and
    /// the rule followed, for a person.
    pub notes: Vec<String>,
}

/// Friction coefficient when not given (a tractor tyre on firm dry soil
/// or grass: 0.5 to 0.8).
pub const DEFAULT_FRICTION: f64 = 0.6;
/// Regularising slip speed of the friction law when not given, m/s (MODEL
/// section 11).
pub const DEFAULT_FRICTION_EPS_M_S: f64 = 0.05;

type Num = Spanned<f64>;

#[derive(Deserialize)]
struct Outer {
    dynamics: Option<DynamicsToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DynamicsToml {
    friction: Option<Num>,
    friction_eps_m_s: Option<Num>,
    chassis: Option<BodyToml>,
    rear: Option<BodyToml>,
    front: Option<BodyToml>,
    front_axle: Option<AxleToml>,
    rear_axle: Option<TyreToml>,
    stops: Option<StopsToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InertiaToml {
    xx: Num,
    yy: Num,
    zz: Num,
    xy: Option<Num>,
    xz: Option<Num>,
    yz: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BodyToml {
    inertia_kg_m2: Option<Spanned<InertiaToml>>,
    tyre_damping_n_s_m: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CgToml {
    forward_m: Num,
    left_m: Num,
    height_m: Num,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxleToml {
    mass_kg: Option<Num>,
    cg: Option<Spanned<CgToml>>,
    inertia_kg_m2: Option<Spanned<InertiaToml>>,
    tyre_damping_n_s_m: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TyreToml {
    tyre_damping_n_s_m: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StopsToml {
    stiffness_n_m_rad: Num,
    damping_n_m_s_rad: Num,
}

impl InertiaToml {
    fn inertia(&self) -> Inertia {
        let v = |n: &Option<Num>| n.as_ref().map_or(0.0, |x| *x.get_ref());
        Inertia {
            xx_kg_m2: *self.xx.get_ref(),
            yy_kg_m2: *self.yy.get_ref(),
            zz_kg_m2: *self.zz.get_ref(),
            xy_kg_m2: v(&self.xy),
            xz_kg_m2: v(&self.xz),
            yz_kg_m2: v(&self.yz),
        }
    }
}

/// Read the `[dynamics]` table of the vehicle file `text` already read as
/// `file`, estimating what it does not give, and check the model it
/// makes.
pub fn parse_dynamics(text: &str, file: &VehicleFile) -> Result<DynamicsFile, FileError> {
    let outer: Outer = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
    let d = outer.dynamics.unwrap_or(DynamicsToml {
        friction: None,
        friction_eps_m_s: None,
        chassis: None,
        rear: None,
        front: None,
        front_axle: None,
        rear_axle: None,
        stops: None,
    });
    let mut notes = Vec::new();
    let vehicle = &file.vehicle;
    let bad = |span: Option<core::ops::Range<usize>>, field: &str, why: &str| {
        located(text, span, Some(field), format!("`{field}`: {why}"))
    };

    let friction = FrictionLaw {
        mu: match &d.friction {
            Some(n) => *n.get_ref(),
            None => {
                notes.push(format!("dynamics.friction not given: {DEFAULT_FRICTION} (a tractor tyre on firm dry soil or grass)"));
                DEFAULT_FRICTION
            }
        },
        eps_m_s: match &d.friction_eps_m_s {
            Some(n) => *n.get_ref(),
            None => {
                notes.push(format!("dynamics.friction_eps_m_s not given: {DEFAULT_FRICTION_EPS_M_S} m/s (MODEL section 11)"));
                DEFAULT_FRICTION_EPS_M_S
            }
        },
    };

    // Tyres: the statics' stiffness per axle, the damping here.
    let stiffness = file.contacts.stiffness_n_m;
    let (rear_k, front_k) = match (stiffness[0], stiffness[2]) {
        (Some(r), Some(f)) => (r, f),
        _ => {
            let k = estimate::tyre_stiffness_n_m(vehicle);
            notes.push(format!(
                "tyre_stiffness_n_m not given: {k:.0} N/m per tyre, deflecting each tyre by {} mm under a quarter of the weight",
                estimate::TYRE_DEFLECTION_M * 1e3
            ));
            (k, k)
        }
    };
    let (rear_name, front_name) = match vehicle {
        Vehicle::Conventional(_) => ("dynamics.rear_axle", "dynamics.front_axle"),
        Vehicle::Articulated(_) => ("dynamics.rear", "dynamics.front"),
    };
    let rear_c = match vehicle {
        Vehicle::Conventional(_) => d
            .rear_axle
            .as_ref()
            .and_then(|t| t.tyre_damping_n_s_m.as_ref()),
        Vehicle::Articulated(_) => d.rear.as_ref().and_then(|t| t.tyre_damping_n_s_m.as_ref()),
    };
    let front_c = match vehicle {
        Vehicle::Conventional(_) => d
            .front_axle
            .as_ref()
            .and_then(|t| t.tyre_damping_n_s_m.as_ref()),
        Vehicle::Articulated(_) => d.front.as_ref().and_then(|t| t.tyre_damping_n_s_m.as_ref()),
    };
    let mut damping = |given: Option<&Num>, name: &str, k: f64| -> f64 {
        match given {
            Some(n) => *n.get_ref(),
            None => {
                let c = estimate::tyre_damping_n_s_m(vehicle, k);
                notes.push(format!(
                    "{name}.tyre_damping_n_s_m not given: {c:.0} N s/m per tyre, a damping ratio of {} of the vertical bounce on a quarter of the mass",
                    estimate::TYRE_DAMPING_RATIO
                ));
                c
            }
        }
    };
    let rear_tyre = TyreLaw {
        stiffness_n_m: rear_k,
        damping_n_s_m: damping(rear_c, rear_name, rear_k),
    };
    let front_tyre = TyreLaw {
        stiffness_n_m: front_k,
        damping_n_s_m: damping(front_c, front_name, front_k),
    };

    // Bodies.
    let (main_inertia, second) = match (vehicle, &file.bare) {
        (Vehicle::Conventional(c), Vehicle::Conventional(bare)) => {
            if d.rear.is_some() || d.front.is_some() {
                return Err(bad(None, "dynamics.rear", "a conventional tractor has [dynamics.chassis], not [dynamics.rear] or [dynamics.front]"));
            }
            let s = c.spec();
            let axle = match (s.front_axle.pivot, d.front_axle.as_ref()) {
                (None, Some(a))
                    if a.mass_kg.is_some() || a.cg.is_some() || a.inertia_kg_m2.is_some() =>
                {
                    let span = a.mass_kg.as_ref().map(|m| m.span());
                    return Err(bad(span, "dynamics.front_axle", "the front axle has no pivot (`[front_axle.pivot]`): its mass is part of the chassis's, and only `tyre_damping_n_s_m` may be given"));
                }
                (None, _) => None,
                (Some(p), given) => Some(axle_body(s, p.height_m, given, &mut notes)?),
            };
            // The chassis: the vehicle less the axle, bare and with masses.
            let (bare_m, bare_cg) = less(bare.spec().mass_kg, bare.spec().cg, axle.as_ref());
            let (comp_m, comp_cg) = less(s.mass_kg, s.cg, axle.as_ref());
            let inertia = match d.chassis.as_ref().and_then(|b| b.inertia_kg_m2.as_ref()) {
                Some(i) => with_masses(
                    i.get_ref().inertia(),
                    bare_m,
                    bare_cg,
                    comp_cg,
                    file,
                    Body::Chassis,
                ),
                None => {
                    let i = estimate::chassis_inertia(s, comp_m, comp_cg.z);
                    notes.push(format!(
                        "dynamics.chassis.inertia_kg_m2 not given: a solid box of the chassis's {comp_m:.0} kg, the wheelbase plus a tyre long, the widest track plus its tyre wide, twice its centre of gravity's height high: xx {:.1}, yy {:.1}, zz {:.1} kg m^2",
                        i.xx_kg_m2, i.yy_kg_m2, i.zz_kg_m2
                    ));
                    i
                }
            };
            if let Some(b) = &d.chassis {
                if let Some(n) = &b.tyre_damping_n_s_m {
                    return Err(bad(Some(n.span()), "dynamics.chassis.tyre_damping_n_s_m", "tyre damping belongs to `[dynamics.rear_axle]` and `[dynamics.front_axle]`"));
                }
            }
            let second = match axle {
                Some(a) => SecondBody::PivotAxle(a),
                None => SecondBody::None,
            };
            (inertia, second)
        }
        (Vehicle::Articulated(a), Vehicle::Articulated(bare)) => {
            if d.chassis.is_some() || d.front_axle.is_some() || d.rear_axle.is_some() {
                return Err(bad(None, "dynamics.chassis", "an articulated tractor has [dynamics.rear] and [dynamics.front], not [dynamics.chassis], [dynamics.front_axle] or [dynamics.rear_axle]"));
            }
            let s = a.spec();
            let half = |given: Option<&BodyToml>,
                        name: &str,
                        comp: &crate::vehicle::HalfSpec,
                        bare: &crate::vehicle::HalfSpec,
                        body: Body,
                        notes: &mut Vec<String>| {
                match given.and_then(|b| b.inertia_kg_m2.as_ref()) {
                    Some(i) => with_masses(
                        i.get_ref().inertia(),
                        bare.mass_kg,
                        cg_vec(bare.cg),
                        cg_vec(comp.cg),
                        file,
                        body,
                    ),
                    None => {
                        let i = estimate::half_inertia(comp);
                        notes.push(format!(
                            "{name}.inertia_kg_m2 not given: a solid box of its {:.0} kg, twice its joint-to-axle distance long, its track plus its tyre wide, twice its centre of gravity's height high: xx {:.1}, yy {:.1}, zz {:.1} kg m^2",
                            comp.mass_kg, i.xx_kg_m2, i.yy_kg_m2, i.zz_kg_m2
                        ));
                        i
                    }
                }
            };
            let rear = half(
                d.rear.as_ref(),
                "dynamics.rear",
                &s.rear,
                &bare.spec().rear,
                Body::Rear,
                &mut notes,
            );
            let front = half(
                d.front.as_ref(),
                "dynamics.front",
                &s.front,
                &bare.spec().front,
                Body::Front,
                &mut notes,
            );
            (rear, SecondBody::FrontHalf(front))
        }
        _ => {
            return Err(bad(
                None,
                "kind",
                "the vehicle's kind changed with its added masses",
            ))
        }
    };

    // Stops.
    let stop_angle = match vehicle {
        Vehicle::Conventional(c) => c.spec().front_axle.pivot.and_then(|p| p.stop_rad),
        Vehicle::Articulated(a) => a.spec().roll_joint.and_then(|j| j.stop_rad),
    };
    let stop = match (&d.stops, stop_angle) {
        (Some(st), Some(_)) => Some(StopLaw {
            stiffness_n_m_rad: *st.stiffness_n_m_rad.get_ref(),
            damping_n_m_s_rad: *st.damping_n_m_s_rad.get_ref(),
        }),
        (Some(st), None) => {
            return Err(bad(
                Some(st.stiffness_n_m_rad.span()),
                "dynamics.stops",
                "the vehicle's joint has no stops (`stop_deg`), or it has no joint",
            ));
        }
        (None, Some(_)) => {
            let s = estimate::stop(vehicle);
            notes.push(format!(
                "dynamics.stops not given: stiffness {:.3e} N m/rad ({} times the weight times the rear track), damping {:.3e} N m s/rad ({} s of the stiffness)",
                s.stiffness_n_m_rad,
                estimate::STOP_STIFFNESS_PER_WEIGHT_TRACK,
                s.damping_n_m_s_rad,
                estimate::STOP_DAMPING_TIME_S
            ));
            Some(s)
        }
        (None, None) => None,
    };

    let spec = DynamicSpec {
        main_inertia,
        second,
        rear_tyre,
        front_tyre,
        stop,
        friction,
    };
    DynamicModel::new(vehicle, &spec).map_err(|e| {
        let crate::dynamics::ModelError::Param(p) = e;
        let span = span_of(&d, p.field);
        let value = span
            .clone()
            .and_then(|s| text.get(s))
            .map(str::to_string)
            .unwrap_or_else(|| p.value.to_string());
        let field = file_field(p.field, rear_name, front_name);
        located(
            text,
            span,
            Some(&field),
            format!("`{field}` = {value}: {}", p.problem),
        )
    })?;
    Ok(DynamicsFile { spec, notes })
}

fn cg_vec(c: CgSpec) -> DVec3 {
    DVec3::new(c.forward_m, c.left_m, c.height_m)
}

/// Mass and centre of gravity of `mass_kg` at `cg` less a pivoting axle.
fn less(mass_kg: f64, cg: CgSpec, axle: Option<&AxleBody>) -> (f64, DVec3) {
    match axle {
        Some(a) => {
            let m = mass_kg - a.mass_kg;
            (m, (cg_vec(cg) * mass_kg - cg_vec(a.cg) * a.mass_kg) / m)
        }
        None => (mass_kg, cg_vec(cg)),
    }
}

/// The inertia `bare` (about the bare body's centre of gravity `bare_cg`,
/// mass `bare_m`) with the file's `[[mass]]` entries on `body` added as
/// point masses, about the composite's centre of gravity `comp_cg`.
fn with_masses(
    bare: Inertia,
    bare_m: f64,
    bare_cg: DVec3,
    comp_cg: DVec3,
    file: &VehicleFile,
    body: Body,
) -> Inertia {
    let mut i = bare.plus_point(bare_m, bare_cg - comp_cg);
    for m in file.added_masses.iter().filter(|m| m.mass.body == body) {
        i = i.plus_point(m.mass.mass_kg, cg_vec(m.mass.at) - comp_cg);
    }
    i
}

/// A pivoting axle's body: as given, or estimated (with a note).
fn axle_body(
    s: &crate::vehicle::ConventionalSpec,
    pivot_height_m: f64,
    given: Option<&AxleToml>,
    notes: &mut Vec<String>,
) -> Result<AxleBody, FileError> {
    let est = estimate::pivot_axle(s, pivot_height_m);
    let g = given;
    let mass_kg = match g.and_then(|a| a.mass_kg.as_ref()) {
        Some(m) => *m.get_ref(),
        None => {
            notes.push(format!(
                "dynamics.front_axle.mass_kg not given: {:.1} kg ({} % of the tractor's mass)",
                est.mass_kg,
                estimate::AXLE_MASS_FRACTION * 100.0
            ));
            est.mass_kg
        }
    };
    let cg = match g.and_then(|a| a.cg.as_ref()) {
        Some(c) => {
            let c = c.get_ref();
            CgSpec {
                forward_m: *c.forward_m.get_ref(),
                left_m: *c.left_m.get_ref(),
                height_m: *c.height_m.get_ref(),
            }
        }
        None => {
            notes.push(format!(
                "dynamics.front_axle.cg not given: on the front axle's centre line at two thirds of the pivot's height ({:.3} m)",
                est.cg.height_m
            ));
            est.cg
        }
    };
    let inertia = match g.and_then(|a| a.inertia_kg_m2.as_ref()) {
        Some(i) => i.get_ref().inertia(),
        None => {
            let i = Inertia::solid_box(
                mass_kg,
                2.0 * cg.height_m,
                s.front_axle.track_m + s.front_axle.tyre_width_m,
                2.0 * cg.height_m,
            );
            notes.push(format!(
                "dynamics.front_axle.inertia_kg_m2 not given: a bar of its {mass_kg:.1} kg as long as the front track plus a tyre and twice its centre of gravity's height deep: xx {:.2}, yy {:.2}, zz {:.2} kg m^2",
                i.xx_kg_m2, i.yy_kg_m2, i.zz_kg_m2
            ));
            i
        }
    };
    Ok(AxleBody {
        mass_kg,
        cg,
        inertia,
    })
}

/// The file's name of a model's parameter field.
fn file_field(field: &str, rear: &str, front: &str) -> String {
    match field {
        "main_inertia" => match rear {
            "dynamics.rear" => "dynamics.rear.inertia_kg_m2".into(),
            _ => "dynamics.chassis.inertia_kg_m2".into(),
        },
        "front_half.inertia" => "dynamics.front.inertia_kg_m2".into(),
        "front_axle.inertia" => "dynamics.front_axle.inertia_kg_m2".into(),
        "rear_tyre.stiffness_n_m" | "front_tyre.stiffness_n_m" => "tyre_stiffness_n_m".into(),
        "rear_tyre.damping_n_s_m" => format!("{rear}.tyre_damping_n_s_m"),
        "front_tyre.damping_n_s_m" => format!("{front}.tyre_damping_n_s_m"),
        "stop.stiffness_n_m_rad" => "dynamics.stops.stiffness_n_m_rad".into(),
        "stop.damping_n_m_s_rad" => "dynamics.stops.damping_n_m_s_rad".into(),
        "friction.mu" => "dynamics.friction".into(),
        "friction.eps_m_s" => "dynamics.friction_eps_m_s".into(),
        other if other.starts_with("dynamics.") => other.into(),
        other => format!("dynamics.{other}"),
    }
}

/// Where a model's parameter field is written.
fn span_of(d: &DynamicsToml, field: &str) -> Option<core::ops::Range<usize>> {
    let body = |b: &Option<BodyToml>| b.as_ref()?.inertia_kg_m2.as_ref().map(|i| i.span());
    match field {
        "main_inertia" => body(&d.chassis).or_else(|| body(&d.rear)),
        "front_half.inertia" => body(&d.front),
        "front_axle.inertia" => d
            .front_axle
            .as_ref()?
            .inertia_kg_m2
            .as_ref()
            .map(|i| i.span()),
        "front_axle.mass_kg" => d.front_axle.as_ref()?.mass_kg.as_ref().map(|m| m.span()),
        "front_axle.cg.forward_m" => Some(
            d.front_axle
                .as_ref()?
                .cg
                .as_ref()?
                .get_ref()
                .forward_m
                .span(),
        ),
        "front_axle.cg.left_m" => Some(d.front_axle.as_ref()?.cg.as_ref()?.get_ref().left_m.span()),
        "front_axle.cg.height_m" => Some(
            d.front_axle
                .as_ref()?
                .cg
                .as_ref()?
                .get_ref()
                .height_m
                .span(),
        ),
        "rear_tyre.damping_n_s_m" => d
            .rear_axle
            .as_ref()
            .and_then(|t| t.tyre_damping_n_s_m.as_ref())
            .or(d.rear.as_ref().and_then(|t| t.tyre_damping_n_s_m.as_ref()))
            .map(|n| n.span()),
        "front_tyre.damping_n_s_m" => d
            .front_axle
            .as_ref()
            .and_then(|t| t.tyre_damping_n_s_m.as_ref())
            .or(d.front.as_ref().and_then(|t| t.tyre_damping_n_s_m.as_ref()))
            .map(|n| n.span()),
        "stop.stiffness_n_m_rad" => Some(d.stops.as_ref()?.stiffness_n_m_rad.span()),
        "stop.damping_n_m_s_rad" => Some(d.stops.as_ref()?.damping_n_m_s_rad.span()),
        "friction.mu" => d.friction.as_ref().map(|n| n.span()),
        "friction.eps_m_s" => d.friction_eps_m_s.as_ref().map(|n| n.span()),
        _ => None,
    }
}
