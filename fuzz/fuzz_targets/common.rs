//! Shared by the fuzz targets: the shipped vehicles and the check that an
//! output is all finite.

use tipover::file::parse_vehicle;
use tipover::monitor::{IndexReading, Output};
use tipover::vehicle::Vehicle;

/// Parsed once per process.
pub fn vehicles() -> [Vehicle; 2] {
    static V: std::sync::OnceLock<[Vehicle; 2]> = std::sync::OnceLock::new();
    *V.get_or_init(|| [
        parse_vehicle(include_str!("../../vehicles/mazzetto2013-articulated.toml"))
            .unwrap()
            .vehicle,
        parse_vehicle(include_str!("../../vehicles/mazzetto2013-conventional.toml"))
            .unwrap()
            .vehicle,
    ])
}

pub fn assert_finite(o: &Output) {
    let idx = |i: Option<IndexReading>| i.is_none_or(|i| i.is_finite());
    let opt = |x: Option<f64>| x.is_none_or(f64::is_finite);
    assert!(
        o.t_s.is_finite()
            && o.tilt
                .is_none_or(|t| t.roll_rad.is_finite() && t.pitch_rad.is_finite())
            && idx(o.static_index)
            && idx(o.dynamic_index)
            && opt(o.si_pct)
            && opt(o.si_rate_pct_s)
            && opt(o.time_to_danger_s)
            && o.gyro_bias_rad_s.is_finite(),
        "not finite: {o:?}"
    );
}
