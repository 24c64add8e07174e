//! Metres per degree on the WGS84 ellipsoid, for rasters in geographic
//! coordinates (cell sizes in degrees of longitude and latitude).

/// WGS84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

fn e2() -> f64 {
    WGS84_F * (2.0 - WGS84_F)
}

/// Metres per radian of longitude (east) and of latitude (north) at
/// geodetic latitude `lat_rad`: N cos(lat) and M, the prime-vertical and
/// meridional radii of curvature.
pub fn metres_per_radian(lat_rad: f64) -> (f64, f64) {
    let s = lat_rad.sin();
    let w = 1.0 - e2() * s * s;
    let n = WGS84_A_M / w.sqrt();
    let m = WGS84_A_M * (1.0 - e2()) / (w * w.sqrt());
    (n * lat_rad.cos(), m)
}

/// Metres per degree of longitude and of latitude at `lat_deg`.
pub fn metres_per_degree(lat_deg: f64) -> (f64, f64) {
    let (e, n) = metres_per_radian(lat_deg.to_radians());
    let k = core::f64::consts::PI / 180.0;
    (e * k, n * k)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Metres per radian by the chord between two nearby points of the
    /// ellipsoid in Earth-centred coordinates (geodetic to ECEF:
    /// (N cos(lat) cos(lon), N cos(lat) sin(lon), N (1 - e2) sin(lat))),
    /// an independent route to the same radii of curvature.
    fn by_chord(lat: f64) -> (f64, f64) {
        let ecef = |lat: f64, lon: f64| {
            let n = WGS84_A_M / (1.0 - e2() * lat.sin().powi(2)).sqrt();
            glam::DVec3::new(
                n * lat.cos() * lon.cos(),
                n * lat.cos() * lon.sin(),
                n * (1.0 - e2()) * lat.sin(),
            )
        };
        let h = 1e-6;
        let east = (ecef(lat, h) - ecef(lat, -h)).length() / (2.0 * h);
        let north = (ecef(lat + h, 0.0) - ecef(lat - h, 0.0)).length() / (2.0 * h);
        (east, north)
    }

    /// At the equator a degree of longitude is the equator's arc, a pi / 180;
    /// elsewhere the radii agree with the chord in Earth-centred
    /// coordinates (to 1e-6 relative: the chord's step of 1e-6 rad and
    /// rounding in differences of 6e6 m).
    #[test]
    fn a_degree_on_wgs84_has_its_length() {
        const CHORD_REL_TOL: f64 = 1e-6;
        let (lon0, _) = metres_per_degree(0.0);
        assert!((lon0 - WGS84_A_M * core::f64::consts::PI / 180.0).abs() < 1e-6);
        for lat_deg in [0.0, 15.0, 30.0, 45.0, 46.5, 60.0, 75.0, 89.0] {
            let (e, n) = metres_per_radian(f64::to_radians(lat_deg));
            let (ce, cn) = by_chord(f64::to_radians(lat_deg));
            assert!((e - ce).abs() <= CHORD_REL_TOL * ce, "{lat_deg}: {e} {ce}");
            assert!((n - cn).abs() <= CHORD_REL_TOL * cn, "{lat_deg}: {n} {cn}");
        }
        // The familiar rounded figures: 111.32 km and 110.57 km at the
        // equator, 78.85 and 111.13 km at 45 degrees (to 10 m).
        let (lon45, lat45) = metres_per_degree(45.0);
        let (_, lat0) = metres_per_degree(0.0);
        assert!((lon45 - 78_850.0).abs() < 10.0 && (lat45 - 111_130.0).abs() < 10.0);
        assert!((lat0 - 110_570.0).abs() < 10.0);
    }
}
