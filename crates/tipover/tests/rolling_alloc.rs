//! The non-continuous rolling calculation (`checks::rolling`) allocates
//! nothing: counted with a global allocator that counts. Its own test
//! binary, so that the allocator affects no other test.

use std::alloc::System;

use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use tipover::checks::rolling::{rolling, Pivot, RollingInput, Settings, Wheelset};
use tipover::checks::ImpactPoint;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// One test only (the counter is global); the same deterministic run is
/// measured up to three times, as the harness's own thread may allocate.
#[test]
fn rolling_allocates_nothing() {
    let region = Region::new(GLOBAL);
    let v = std::hint::black_box(vec![1u8; 64]);
    assert!(region.change().allocations >= 1);
    drop(v);
    let input = RollingInput {
        mass_kg: 1800.0,
        roll_inertia_kg_m2: 380.0,
        cg_height_m: 0.75,
        cg_forward_m: 0.75,
        cg_downhill_m: 0.0,
        wheelbase_m: 1.9,
        rear: Wheelset {
            track_m: 1.05,
            tyre_width_m: 0.33,
            tyre_height_m: 1.1,
        },
        front: Wheelset {
            track_m: 1.0,
            tyre_width_m: 0.25,
            tyre_height_m: 0.72,
        },
        pivot: Some(Pivot {
            height_m: 0.45,
            swing_rad: 10f64.to_radians(),
        }),
        structure: ImpactPoint {
            height_m: 2.25,
            width_m: 0.9,
            forward_m: 0.45,
        },
        bonnet: Some(ImpactPoint {
            height_m: 1.15,
            width_m: 0.7,
            forward_m: 2.1,
        }),
        settings: Settings::CODE,
    };
    let mut allocations = usize::MAX;
    for _ in 0..3 {
        let region = Region::new(GLOBAL);
        let mut impacts = 0;
        for k in 0..200 {
            let mut i = input;
            i.structure.height_m = 1.5 + 0.005 * k as f64;
            let r = std::hint::black_box(rolling(&i)).unwrap();
            impacts += r.impacts().count();
        }
        assert!(impacts > 200);
        allocations = allocations.min(region.change().allocations);
        if allocations == 0 {
            break;
        }
    }
    assert_eq!(allocations, 0);
}
