//! Geodesics on WGS84: Vincenty's (1975) inverse and direct formulae evaluated with the
//! `libm` crate. We do not call `geographiclib-rs` here because it routes its
//! trigonometry through `std`, whose results may differ in the last bit between the
//! native C library and the wasm build; artifacts must be bit-identical in both.
//! `geographiclib-rs` remains the oracle in the tests (agreement to well under a
//! millimetre at mission scales). Vincenty fails to converge only for nearly antipodal
//! points, which [`GeoError::NoConvergence`] reports.

use super::{GeoError, LonLat, WGS84_A_M, WGS84_B_M, WGS84_F, wrap_pi, wrap_two_pi};

/// A solved geodesic: length and forward azimuths (clockwise from north).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodesic {
    /// Length along the ellipsoid (m).
    pub distance_m: f64,
    /// Azimuth at the start point (radians clockwise from north).
    pub azimuth1_rad: f64,
    /// Forward azimuth at the end point (radians clockwise from north).
    pub azimuth2_rad: f64,
}

/// Solves the inverse geodesic problem (Vincenty 1975).
///
/// ```
/// use glider_core::foundation::geo::{inverse, GeoPoint};
/// let a = GeoPoint::new(-88.0, 29.0).to_lonlat("a").unwrap();
/// let b = GeoPoint::new(-88.0, 30.0).to_lonlat("b").unwrap();
/// let g = inverse(a, b).unwrap();
/// assert!((g.distance_m - 110_857.0).abs() < 50.0); // one degree of meridian near 29.5°N
/// assert!(g.azimuth1_rad.abs() < 1e-12); // due north
/// ```
pub fn inverse(p1: LonLat, p2: LonLat) -> Result<Geodesic, GeoError> {
    let (a, b, f) = (WGS84_A_M, WGS84_B_M, WGS84_F);
    let l = wrap_pi(p2.lon_rad - p1.lon_rad);
    let u1 = libm::atan((1.0 - f) * libm::tan(p1.lat_rad));
    let u2 = libm::atan((1.0 - f) * libm::tan(p2.lat_rad));
    let (su1, cu1) = (libm::sin(u1), libm::cos(u1));
    let (su2, cu2) = (libm::sin(u2), libm::cos(u2));
    let mut lambda = l;
    for _ in 0..200 {
        let (sl, cl) = (libm::sin(lambda), libm::cos(lambda));
        let t1 = cu2 * sl;
        let t2 = cu1 * su2 - su1 * cu2 * cl;
        let sin_sigma = (t1 * t1 + t2 * t2).sqrt();
        if sin_sigma == 0.0 {
            return Ok(Geodesic {
                distance_m: 0.0,
                azimuth1_rad: 0.0,
                azimuth2_rad: 0.0,
            });
        }
        let cos_sigma = su1 * su2 + cu1 * cu2 * cl;
        let sigma = libm::atan2(sin_sigma, cos_sigma);
        let sin_alpha = cu1 * cu2 * sl / sin_sigma;
        let cos2_alpha = 1.0 - sin_alpha * sin_alpha;
        let cos_2sm = if cos2_alpha == 0.0 {
            0.0
        } else {
            cos_sigma - 2.0 * su1 * su2 / cos2_alpha
        };
        let c = f / 16.0 * cos2_alpha * (4.0 + f * (4.0 - 3.0 * cos2_alpha));
        let prev = lambda;
        lambda = l
            + (1.0 - c)
                * f
                * sin_alpha
                * (sigma + c * sin_sigma * (cos_2sm + c * cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)));
        if (lambda - prev).abs() < 1e-13 {
            let u_sq = cos2_alpha * (a * a - b * b) / (b * b);
            let big_a = 1.0 + u_sq / 16384.0 * (4096.0 + u_sq * (-768.0 + u_sq * (320.0 - 175.0 * u_sq)));
            let big_b = u_sq / 1024.0 * (256.0 + u_sq * (-128.0 + u_sq * (74.0 - 47.0 * u_sq)));
            let d_sigma = big_b
                * sin_sigma
                * (cos_2sm
                    + big_b / 4.0
                        * (cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)
                            - big_b / 6.0
                                * cos_2sm
                                * (-3.0 + 4.0 * sin_sigma * sin_sigma)
                                * (-3.0 + 4.0 * cos_2sm * cos_2sm)));
            let (sl, cl) = (libm::sin(lambda), libm::cos(lambda));
            return Ok(Geodesic {
                distance_m: b * big_a * (sigma - d_sigma),
                azimuth1_rad: wrap_two_pi(libm::atan2(cu2 * sl, cu1 * su2 - su1 * cu2 * cl)),
                azimuth2_rad: wrap_two_pi(libm::atan2(cu1 * sl, -su1 * cu2 + cu1 * su2 * cl)),
            });
        }
    }
    Err(GeoError::NoConvergence)
}

/// Solves the direct geodesic problem (Vincenty 1975): the point reached from `p1`
/// after `distance_m` along the initial azimuth `azimuth_rad`.
///
/// ```
/// use glider_core::foundation::geo::{direct, inverse, GeoPoint};
/// let a = GeoPoint::new(-88.0, 29.0).to_lonlat("a").unwrap();
/// let b = direct(a, 1.0, 75_000.0);
/// assert!((inverse(a, b).unwrap().distance_m - 75_000.0).abs() < 1e-6);
/// ```
pub fn direct(p1: LonLat, azimuth_rad: f64, distance_m: f64) -> LonLat {
    let (a, b, f) = (WGS84_A_M, WGS84_B_M, WGS84_F);
    let (sa1, ca1) = (libm::sin(azimuth_rad), libm::cos(azimuth_rad));
    let tan_u1 = (1.0 - f) * libm::tan(p1.lat_rad);
    let cu1 = 1.0 / (1.0 + tan_u1 * tan_u1).sqrt();
    let su1 = tan_u1 * cu1;
    let sigma1 = libm::atan2(tan_u1, ca1);
    let sin_alpha = cu1 * sa1;
    let cos2_alpha = 1.0 - sin_alpha * sin_alpha;
    let u_sq = cos2_alpha * (a * a - b * b) / (b * b);
    let big_a = 1.0 + u_sq / 16384.0 * (4096.0 + u_sq * (-768.0 + u_sq * (320.0 - 175.0 * u_sq)));
    let big_b = u_sq / 1024.0 * (256.0 + u_sq * (-128.0 + u_sq * (74.0 - 47.0 * u_sq)));
    let mut sigma = distance_m / (b * big_a);
    let mut cos_2sm;
    let mut sin_sigma;
    let mut cos_sigma;
    let mut iterations = 0;
    loop {
        cos_2sm = libm::cos(2.0 * sigma1 + sigma);
        sin_sigma = libm::sin(sigma);
        cos_sigma = libm::cos(sigma);
        let d_sigma = big_b
            * sin_sigma
            * (cos_2sm
                + big_b / 4.0
                    * (cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)
                        - big_b / 6.0
                            * cos_2sm
                            * (-3.0 + 4.0 * sin_sigma * sin_sigma)
                            * (-3.0 + 4.0 * cos_2sm * cos_2sm)));
        let next = distance_m / (b * big_a) + d_sigma;
        iterations += 1;
        if (next - sigma).abs() < 1e-14 || iterations > 100 {
            sigma = next;
            break;
        }
        sigma = next;
    }
    cos_2sm = libm::cos(2.0 * sigma1 + sigma);
    sin_sigma = libm::sin(sigma);
    cos_sigma = libm::cos(sigma);
    let tmp = su1 * sin_sigma - cu1 * cos_sigma * ca1;
    let lat2 = libm::atan2(
        su1 * cos_sigma + cu1 * sin_sigma * ca1,
        (1.0 - f) * (sin_alpha * sin_alpha + tmp * tmp).sqrt(),
    );
    let lambda = libm::atan2(sin_sigma * sa1, cu1 * cos_sigma - su1 * sin_sigma * ca1);
    let c = f / 16.0 * cos2_alpha * (4.0 + f * (4.0 - 3.0 * cos2_alpha));
    let l = lambda
        - (1.0 - c)
            * f
            * sin_alpha
            * (sigma + c * sin_sigma * (cos_2sm + c * cos_sigma * (-1.0 + 2.0 * cos_2sm * cos_2sm)));
    LonLat::new(wrap_pi(p1.lon_rad + l), lat2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::geo::{GeoPoint, rad_from_deg};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn vincenty_matches_geographiclib_at_mission_scales() {
        use geographiclib_rs::{Geodesic as Karney, InverseGeodesic};
        let g = Karney::wgs84();
        let cases = [
            (-88.25, 29.95, -87.6, 29.4),
            (-98.0, 18.0, -80.0, 31.0),
            (0.0, 0.0, 0.001, 0.001),
            (10.0, 60.0, 12.0, 61.5),
            (-88.0, 29.0, -88.0, 29.0001),
        ];
        for (lon1, lat1, lon2, lat2) in cases {
            let a = GeoPoint::new(lon1, lat1).to_lonlat("a").unwrap();
            let b = GeoPoint::new(lon2, lat2).to_lonlat("b").unwrap();
            let ours = inverse(a, b).unwrap();
            let (s12, azi1, azi2, _a12): (f64, f64, f64, f64) = g.inverse(lat1, lon1, lat2, lon2);
            assert!((ours.distance_m - s12).abs() < 1e-4, "{s12} vs {}", ours.distance_m);
            let azi1 = wrap_two_pi(rad_from_deg(azi1));
            let azi2 = wrap_two_pi(rad_from_deg(azi2));
            assert!(wrap_pi(ours.azimuth1_rad - azi1).abs() < 1e-9);
            assert!(wrap_pi(ours.azimuth2_rad - azi2).abs() < 1e-9);
        }
    }

    #[test]
    fn direct_matches_geographiclib() {
        use geographiclib_rs::{DirectGeodesic, Geodesic as Karney};
        let g = Karney::wgs84();
        let start = GeoPoint::new(-88.3, 29.9);
        for (azi_deg, s) in [(0.0, 1000.0), (135.0, 75_000.0), (271.0, 250_000.0)] {
            let ours = direct(start.to_lonlat("s").unwrap(), rad_from_deg(azi_deg), s).to_geo();
            let (lat2, lon2): (f64, f64) = g.direct(start.lat_deg, start.lon_deg, azi_deg, s);
            assert!((ours.lat_deg - lat2).abs() < 1e-10);
            assert!((ours.lon_deg - lon2).abs() < 1e-10);
        }
    }
}
