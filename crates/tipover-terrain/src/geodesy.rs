//! The WGS84 ellipsoid: metres per degree, for rasters in geographic
//! coordinates (cell sizes in degrees of longitude and latitude), and the
//! UTM projection, for paths in longitude and latitude on a UTM raster.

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

/// UTM easting and northing of (lon, lat) in degrees, WGS84, zone `zone`
/// (1-60), northern or southern hemisphere (Krueger's series to n^3:
/// better than a millimetre within the zone).
pub fn utm(lon_deg: f64, lat_deg: f64, zone: u32, north: bool) -> (f64, f64) {
    let a = WGS84_A_M;
    let f = WGS84_F;
    let n = f / (2.0 - f);
    let big_a = a / (1.0 + n) * (1.0 + n * n / 4.0 + n.powi(4) / 64.0);
    let alpha = [
        n / 2.0 - 2.0 * n * n / 3.0 + 5.0 * n.powi(3) / 16.0,
        13.0 * n * n / 48.0 - 3.0 * n.powi(3) / 5.0,
        61.0 * n.powi(3) / 240.0,
    ];
    let lat = lat_deg.to_radians();
    let lon0 = (zone as f64 * 6.0 - 183.0).to_radians();
    let dl = lon_deg.to_radians() - lon0;
    let c = 2.0 * n.sqrt() / (1.0 + n);
    let t = (lat.sin().atanh() - c * (c * lat.sin()).atanh()).sinh();
    let xi = t.atan2(dl.cos());
    let eta = (dl.sin() / (1.0 + t * t).sqrt()).atanh();
    let (mut e, mut nn) = (eta, xi);
    for (j, al) in alpha.iter().enumerate() {
        let k = 2.0 * (j + 1) as f64;
        e += al * (k * xi).cos() * (k * eta).sinh();
        nn += al * (k * xi).sin() * (k * eta).cosh();
    }
    let k0 = 0.9996;
    (
        500_000.0 + k0 * big_a * e,
        if north { 0.0 } else { 10_000_000.0 } + k0 * big_a * nn,
    )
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
