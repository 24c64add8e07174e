//! Shared fixtures: vehicles from the repository, synthetic DEMs.

use tipover::file::parse_vehicle;
use tipover::mechanics::ContactSpec;
use tipover::vehicle::Vehicle;
use tipover_terrain::dem::{Crs, Dem, Georef};

pub fn vehicle(rel: &str) -> (Vehicle, ContactSpec) {
    let path = format!("{}/../../vehicles/{rel}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let f = parse_vehicle(&text).unwrap();
    (f.vehicle, f.contacts)
}

/// A DEM of `cols` x `rows` cells of `cell_m` with heights `z(east, north)`
/// at the cell centres, cell (0, 0) at the north-west, projected metres.
pub fn dem_of(cols: usize, rows: usize, cell_m: f64, z: impl Fn(f64, f64) -> f64) -> Dem {
    let h: Vec<f64> = (0..cols * rows)
        .map(|k| {
            let (c, r) = ((k % cols) as f64, (k / cols) as f64);
            z(c * cell_m, -r * cell_m)
        })
        .collect();
    let g = Georef {
        x0: 0.0,
        y0: 0.0,
        dx: cell_m,
        dy: -cell_m,
        crs: Crs::Projected {
            epsg: Some(32632),
            unit_m: 1.0,
        },
        geokeys: None,
    };
    Dem::from_heights("synthetic", cols, rows, &h, g).unwrap()
}

/// A plane of slope `slope_rad` rising toward world azimuth `uphill_rad`
/// (anticlockwise from east).
pub fn plane(slope_rad: f64, uphill_rad: f64) -> Dem {
    let t = slope_rad.tan();
    let (s, c) = uphill_rad.sin_cos();
    // Small relief keeps the f32 heights fine: 21 cells of 0.5 m.
    dem_of(21, 21, 0.5, move |e, n| t * (c * e + s * n))
}

/// Temporary folder for a test.
pub fn tmp(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("tipover-terrain-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A test vehicle with equal tracks: 1.0 m between contact centres, tyres
/// 0.2 m wide, centre of gravity 0.8 m high at mid-wheelbase.
pub fn equal_tracks() -> (tipover::vehicle::Vehicle, tipover::mechanics::ContactSpec) {
    let f = parse_vehicle(
        "kind = \"conventional\"\nname = \"equal tracks\"\nmass_kg = 1000\nwheelbase_m = 1.2\nmax_steer_deg = 40\n\
         [cg]\nforward_m = 0.6\nleft_m = 0.0\nheight_m = 0.8\n\
         [front_axle]\ntrack_m = 1.0\ntyre_width_m = 0.2\n[rear_axle]\ntrack_m = 1.0\ntyre_width_m = 0.2\n",
    )
    .unwrap();
    (f.vehicle, f.contacts)
}
