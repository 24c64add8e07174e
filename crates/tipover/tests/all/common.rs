//! Fixtures and strategies shared by the tests.

use std::path::PathBuf;

use proptest::prelude::*;
use tipover::file::parse_vehicle;
use tipover::vehicle::{
    ArticulatedSpec, AxleSpec, CgSpec, ConventionalSpec, FrontAxleSpec, HalfSpec, PivotSpec,
    Vehicle,
};

/// Root of the workspace.
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A shipped vehicle file, parsed.
pub fn shipped(name: &str) -> Vehicle {
    let path = workspace().join("vehicles").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_vehicle(&text)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .vehicle
}

/// Plausible conventional tractors: wheelbase 1 to 3.5 m, tracks 0.6 to 2 m,
/// centre of gravity 0.3 to 1.5 m high within the middle of the wheelbase.
/// `symmetric` puts the centre of gravity on the centre line.
pub fn conventional_spec(symmetric: bool) -> impl Strategy<Value = ConventionalSpec> {
    (
        (100.0..8000.0f64, 1.0..3.5f64, 20.0..60.0f64, 0.25..0.75f64),
        (-0.05..0.05f64, 0.3..1.5f64),
        (0.6..2.0f64, 0.15..0.5f64, 0.0..0.1f64),
        (0.6..2.0f64, 0.15..0.5f64),
    )
        .prop_map(
            move |(
                (mass, wb, steer_deg, cg_frac),
                (left_frac, h),
                (tf, pf_frac, ko),
                (tr, pr_frac),
            )| {
                ConventionalSpec {
                    mass_kg: mass,
                    wheelbase_m: wb,
                    max_steer_rad: steer_deg.to_radians(),
                    cg: CgSpec {
                        forward_m: cg_frac * wb,
                        left_m: if symmetric {
                            0.0
                        } else {
                            left_frac * tr.min(tf)
                        },
                        height_m: h,
                    },
                    front_axle: FrontAxleSpec {
                        track_m: tf,
                        tyre_width_m: pf_frac * tf,
                        kingpin_offset_m: ko * tf,
                        pivot: None,
                    },
                    rear_axle: AxleSpec {
                        track_m: tr,
                        tyre_width_m: pr_frac * tr,
                    },
                }
            },
        )
}

/// Plausible articulated tractors: joint to axle 0.4 to 1.5 m each, tracks
/// 0.6 to 2 m, half-frame centres of gravity near their axles.
pub fn articulated_spec(symmetric: bool) -> impl Strategy<Value = ArticulatedSpec> {
    let half = move || {
        (
            (150.0..4000.0f64, 0.4..1.5f64, -0.2..0.2f64),
            (-0.05..0.05f64, 0.3..1.2f64, 0.6..2.0f64, 0.15..0.5f64),
        )
            .prop_map(move |((mass, l, fwd), (left, h, t, p))| HalfSpec {
                mass_kg: mass,
                joint_to_axle_m: l,
                track_m: t,
                tyre_width_m: p * t,
                cg: CgSpec {
                    forward_m: fwd * l,
                    left_m: if symmetric { 0.0 } else { left * t },
                    height_m: h,
                },
            })
    };
    (half(), half(), 20.0..50.0f64).prop_map(|(front, rear, art)| ArticulatedSpec {
        front,
        rear,
        max_articulation_rad: art.to_radians(),
        roll_joint: None,
    })
}

/// Any valid vehicle, of either kind.
pub fn vehicle(symmetric: bool) -> impl Strategy<Value = Vehicle> {
    prop_oneof![
        conventional_spec(symmetric)
            .prop_filter_map("invalid conventional", |s| Vehicle::conventional(s).ok()),
        articulated_spec(symmetric)
            .prop_filter_map("invalid articulated", |s| Vehicle::articulated(s).ok()),
    ]
}

/// Every length of a vehicle multiplied by `k`.
pub fn scaled(v: &Vehicle, k: f64) -> Vehicle {
    let cg = |c: CgSpec| CgSpec {
        forward_m: c.forward_m * k,
        left_m: c.left_m * k,
        height_m: c.height_m * k,
    };
    match v {
        Vehicle::Conventional(c) => {
            let s = *c.spec();
            Vehicle::conventional(ConventionalSpec {
                wheelbase_m: s.wheelbase_m * k,
                cg: cg(s.cg),
                front_axle: FrontAxleSpec {
                    track_m: s.front_axle.track_m * k,
                    tyre_width_m: s.front_axle.tyre_width_m * k,
                    kingpin_offset_m: s.front_axle.kingpin_offset_m * k,
                    pivot: s.front_axle.pivot.map(|p| PivotSpec {
                        height_m: p.height_m * k,
                        ..p
                    }),
                },
                rear_axle: AxleSpec {
                    track_m: s.rear_axle.track_m * k,
                    tyre_width_m: s.rear_axle.tyre_width_m * k,
                },
                ..s
            })
            .unwrap()
        }
        Vehicle::Articulated(a) => {
            let s = *a.spec();
            let half = |h: HalfSpec| HalfSpec {
                joint_to_axle_m: h.joint_to_axle_m * k,
                track_m: h.track_m * k,
                tyre_width_m: h.tyre_width_m * k,
                cg: cg(h.cg),
                ..h
            };
            Vehicle::articulated(ArticulatedSpec {
                front: half(s.front),
                rear: half(s.rear),
                roll_joint: s.roll_joint.map(|p| PivotSpec {
                    height_m: p.height_m * k,
                    ..p
                }),
                ..s
            })
            .unwrap()
        }
    }
}

/// The overturn angle of the statics core's continuation at a heading, rad
/// (the tip, or where it rolls away); panics when there is none.
pub fn core_tip_rad(
    v: &Vehicle,
    contacts: &tipover::mechanics::ContactSpec,
    heading_rad: f64,
) -> f64 {
    let r = tipover::scenarios::tilt::tilt(v, contacts, heading_rad, None)
        .unwrap_or_else(|e| panic!("heading {}: {e}", heading_rad.to_degrees()));
    r.overturn
        .loss()
        .unwrap_or_else(|| panic!("heading {}: no overturn", heading_rad.to_degrees()))
        .angle_rad
}
