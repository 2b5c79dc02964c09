//! Geodesy on the WGS84 ellipsoid: positions, bounding boxes, radii of curvature, the
//! local metric (east/north) frame, and geodesic distance and bearing (the private
//! `geodesic` module).
//!
//! Positions inside the core are [`LonLat`] in radians; degrees appear only in the
//! serialized I/O types ([`GeoPoint`], [`BoundingBox`]).

mod geodesic;

pub use geodesic::{Geodesic, direct, inverse};

use serde::{Deserialize, Serialize};

/// WGS84 semi-major axis (m).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS84 semi-minor axis (m).
pub const WGS84_B_M: f64 = WGS84_A_M * (1.0 - WGS84_F);
/// First eccentricity squared.
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);

const RAD_PER_DEG: f64 = core::f64::consts::PI / 180.0;
const DEG_PER_RAD: f64 = 180.0 / core::f64::consts::PI;

/// Converts degrees to radians (one multiplication, identical on every target).
#[inline]
pub fn rad_from_deg(deg: f64) -> f64 {
    deg * RAD_PER_DEG
}

/// Converts radians to degrees.
#[inline]
pub fn deg_from_rad(rad: f64) -> f64 {
    rad * DEG_PER_RAD
}

/// Errors from geographic inputs and the geodesic solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeoError {
    /// A coordinate is NaN or infinite.
    #[error("{what}: coordinate ({lon_deg}, {lat_deg}) is not finite")]
    NonFinite {
        /// Which input carried the coordinate.
        what: String,
        /// Longitude as given (degrees).
        lon_deg: f64,
        /// Latitude as given (degrees).
        lat_deg: f64,
    },
    /// Latitude outside [-90, 90] or longitude outside [-180, 360].
    #[error("{what}: coordinate ({lon_deg}, {lat_deg}) is outside the valid longitude/latitude range")]
    OutOfRange {
        /// Which input carried the coordinate.
        what: String,
        /// Longitude as given (degrees).
        lon_deg: f64,
        /// Latitude as given (degrees).
        lat_deg: f64,
    },
    /// A bounding box whose edges are not finite or not ordered west < east, south < north.
    #[error(
        "bounding box {west_deg}, {south_deg}, {east_deg}, {north_deg} is not ordered west<east, south<north with finite edges"
    )]
    BadBox {
        /// West edge (degrees).
        west_deg: f64,
        /// South edge (degrees).
        south_deg: f64,
        /// East edge (degrees).
        east_deg: f64,
        /// North edge (degrees).
        north_deg: f64,
    },
    /// Vincenty's iteration did not converge (nearly antipodal points).
    #[error("geodesic between nearly antipodal points did not converge")]
    NoConvergence,
}

/// A geographic point as it appears in files: longitude and latitude in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GeoPoint {
    /// Longitude east of Greenwich (degrees).
    pub lon_deg: f64,
    /// Latitude north of the equator (degrees).
    pub lat_deg: f64,
}

impl GeoPoint {
    /// Creates a point from degrees (not validated; see [`GeoPoint::to_lonlat`]).
    pub const fn new(lon_deg: f64, lat_deg: f64) -> Self {
        Self { lon_deg, lat_deg }
    }

    /// Validates the point and converts it to the core's radian position.
    ///
    /// ```
    /// use glider_core::foundation::geo::GeoPoint;
    /// assert!(GeoPoint::new(-88.0, 29.5).to_lonlat("deployment").is_ok());
    /// let err = GeoPoint::new(f64::NAN, 29.5).to_lonlat("deployment").unwrap_err();
    /// assert!(err.to_string().contains("deployment"));
    /// ```
    pub fn to_lonlat(self, what: &str) -> Result<LonLat, GeoError> {
        if !self.lon_deg.is_finite() || !self.lat_deg.is_finite() {
            return Err(GeoError::NonFinite {
                what: what.to_owned(),
                lon_deg: self.lon_deg,
                lat_deg: self.lat_deg,
            });
        }
        if !(-90.0..=90.0).contains(&self.lat_deg) || !(-180.0..=360.0).contains(&self.lon_deg) {
            return Err(GeoError::OutOfRange {
                what: what.to_owned(),
                lon_deg: self.lon_deg,
                lat_deg: self.lat_deg,
            });
        }
        Ok(LonLat::new(rad_from_deg(self.lon_deg), rad_from_deg(self.lat_deg)))
    }
}

/// A position on the ellipsoid in radians: the core's working coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LonLat {
    /// Longitude (radians, east positive).
    pub lon_rad: f64,
    /// Geodetic latitude (radians, north positive).
    pub lat_rad: f64,
}

impl LonLat {
    /// Creates a position from radians.
    pub const fn new(lon_rad: f64, lat_rad: f64) -> Self {
        Self { lon_rad, lat_rad }
    }

    /// Converts back to the I/O type in degrees.
    pub fn to_geo(self) -> GeoPoint {
        GeoPoint::new(deg_from_rad(self.lon_rad), deg_from_rad(self.lat_rad))
    }
}

/// A geographic bounding box in degrees (no antimeridian crossing).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct BoundingBox {
    /// West edge (degrees east).
    pub west_deg: f64,
    /// South edge (degrees north).
    pub south_deg: f64,
    /// East edge (degrees east).
    pub east_deg: f64,
    /// North edge (degrees north).
    pub north_deg: f64,
}

impl BoundingBox {
    /// Creates and validates a box.
    ///
    /// ```
    /// use glider_core::foundation::geo::BoundingBox;
    /// let b = BoundingBox::new(-89.0, 29.0, -87.0, 30.5).unwrap();
    /// assert!(b.contains_deg(-88.0, 29.5));
    /// assert!(BoundingBox::new(-87.0, 29.0, -89.0, 30.5).is_err());
    /// ```
    pub fn new(west_deg: f64, south_deg: f64, east_deg: f64, north_deg: f64) -> Result<Self, GeoError> {
        let b = Self {
            west_deg,
            south_deg,
            east_deg,
            north_deg,
        };
        b.validate()?;
        Ok(b)
    }

    /// Checks that the edges are finite, ordered, and within latitude bounds.
    pub fn validate(&self) -> Result<(), GeoError> {
        let ok = [self.west_deg, self.south_deg, self.east_deg, self.north_deg]
            .iter()
            .all(|v| v.is_finite())
            && self.west_deg < self.east_deg
            && self.south_deg < self.north_deg
            && self.south_deg >= -90.0
            && self.north_deg <= 90.0;
        if ok {
            Ok(())
        } else {
            Err(GeoError::BadBox {
                west_deg: self.west_deg,
                south_deg: self.south_deg,
                east_deg: self.east_deg,
                north_deg: self.north_deg,
            })
        }
    }

    /// Whether a point in degrees lies inside the box (edges included).
    pub fn contains_deg(&self, lon_deg: f64, lat_deg: f64) -> bool {
        (self.west_deg..=self.east_deg).contains(&lon_deg) && (self.south_deg..=self.north_deg).contains(&lat_deg)
    }

    /// Whether a radian position lies inside the box.
    pub fn contains(&self, p: LonLat) -> bool {
        self.contains_deg(deg_from_rad(p.lon_rad), deg_from_rad(p.lat_rad))
    }

    /// The box centre.
    pub fn center(&self) -> GeoPoint {
        GeoPoint::new(
            0.5 * (self.west_deg + self.east_deg),
            0.5 * (self.south_deg + self.north_deg),
        )
    }
}

/// Meridional radius of curvature M(φ) (m).
#[inline]
pub fn meridional_radius_m(lat_rad: f64) -> f64 {
    let s = libm::sin(lat_rad);
    let w2 = 1.0 - WGS84_E2 * s * s;
    WGS84_A_M * (1.0 - WGS84_E2) / (w2 * w2.sqrt())
}

/// Prime-vertical radius of curvature N(φ) (m).
#[inline]
pub fn prime_vertical_radius_m(lat_rad: f64) -> f64 {
    let s = libm::sin(lat_rad);
    WGS84_A_M / (1.0 - WGS84_E2 * s * s).sqrt()
}

/// Metres per radian east and north at a latitude: the local metric of the ellipsoid.
///
/// A velocity (u east, v north) in m/s moves a position at
/// dλ/dt = u / east_m_per_rad, dφ/dt = v / north_m_per_rad.
#[inline]
pub fn metres_per_rad(lat_rad: f64) -> (f64, f64) {
    let s = libm::sin(lat_rad);
    let c = libm::cos(lat_rad);
    let w2 = 1.0 - WGS84_E2 * s * s;
    let w = w2.sqrt();
    let n = WGS84_A_M / w;
    let m = WGS84_A_M * (1.0 - WGS84_E2) / (w2 * w);
    (n * c, m)
}

/// The ellipsoid's local metric at a latitude and its first derivative, so that nearby
/// latitudes (within one integration step, a few microradians) get their metric without
/// trigonometry: the linearisation error is about ½·Δφ² relative, 5e-13 at the
/// microradian an integration step spans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalMetric {
    lat_rad: f64,
    east_m_per_rad: f64,
    north_m_per_rad: f64,
    d_east: f64,
    d_north: f64,
}

impl LocalMetric {
    /// The metric at `lat_rad`.
    #[inline]
    pub fn new(lat_rad: f64) -> Self {
        let s = libm::sin(lat_rad);
        let c = libm::cos(lat_rad);
        let w2 = 1.0 - WGS84_E2 * s * s;
        let w = w2.sqrt();
        let n = WGS84_A_M / w;
        let m = WGS84_A_M * (1.0 - WGS84_E2) / (w2 * w);
        let q = WGS84_E2 * s * c / w2;
        Self {
            lat_rad,
            east_m_per_rad: n * c,
            north_m_per_rad: m,
            d_east: n * q * c - n * s,
            d_north: 3.0 * m * q,
        }
    }

    /// Metres per radian (east, north) at a latitude near this one.
    #[inline]
    pub fn at(&self, lat_rad: f64) -> (f64, f64) {
        let d = lat_rad - self.lat_rad;
        (
            self.east_m_per_rad + self.d_east * d,
            self.north_m_per_rad + self.d_north * d,
        )
    }

    /// East/north offset (m) of `to` from `from`, with the metric at their mid latitude
    /// as [`local_offset_m`] takes it (to 1e-11 within a step; 1e-4 at 50 km).
    #[inline]
    pub fn offset_m(&self, from: LonLat, to: LonLat) -> (f64, f64) {
        let (e, n) = self.at(0.5 * (from.lat_rad + to.lat_rad));
        (wrap_pi(to.lon_rad - from.lon_rad) * e, (to.lat_rad - from.lat_rad) * n)
    }
}

/// Wraps an angle to (-π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    let pi = core::f64::consts::PI;
    // Differences of two wrapped angles need at most one turn; fmod handles the rest.
    if a > -pi && a <= pi {
        return a;
    }
    if a > pi && a <= 3.0 * pi {
        return a - 2.0 * pi;
    }
    if a <= -pi && a > -3.0 * pi {
        return a + 2.0 * pi;
    }
    let two_pi = 2.0 * core::f64::consts::PI;
    let mut x = libm::fmod(a + core::f64::consts::PI, two_pi);
    if x <= 0.0 {
        x += two_pi;
    }
    x - core::f64::consts::PI
}

/// Wraps an angle to [0, 2π).
#[inline]
pub fn wrap_two_pi(a: f64) -> f64 {
    let two_pi = 2.0 * core::f64::consts::PI;
    if (0.0..two_pi).contains(&a) {
        return a;
    }
    if (-two_pi..0.0).contains(&a) {
        return a + two_pi;
    }
    let mut x = libm::fmod(a, two_pi);
    if x < 0.0 {
        x += two_pi;
    }
    x
}

/// Short-range east/north offset (m) of `to` relative to `from`, using the ellipsoid's
/// radii at the mid latitude. Accurate to parts per million over a few kilometres;
/// used for steering, acceptance radii and step lengths where a full geodesic is wasteful.
#[inline]
pub fn local_offset_m(from: LonLat, to: LonLat) -> (f64, f64) {
    let (e_per_rad, n_per_rad) = metres_per_rad(0.5 * (from.lat_rad + to.lat_rad));
    (
        wrap_pi(to.lon_rad - from.lon_rad) * e_per_rad,
        (to.lat_rad - from.lat_rad) * n_per_rad,
    )
}

/// A local east/north tangent frame at an origin, in metres, with the ellipsoid's radii
/// of curvature taken at the origin (an equirectangular map).
///
/// Analytic generators (eddies, jets, shears) and the evaluator's kernel are defined in
/// this frame. Its scale error grows with north–south distance from the origin (about
/// 0.3 % at 40 km at 29°N), which is why the engine does not integrate in it: the engine
/// moves positions with the exact local metric of [`metres_per_rad`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    origin: LonLat,
    east_m_per_rad: f64,
    north_m_per_rad: f64,
}

impl LocalFrame {
    /// A frame with its origin at `origin`.
    pub fn new(origin: LonLat) -> Self {
        let (e, n) = metres_per_rad(origin.lat_rad);
        Self {
            origin,
            east_m_per_rad: e,
            north_m_per_rad: n,
        }
    }

    /// The frame origin.
    pub fn origin(&self) -> LonLat {
        self.origin
    }

    /// East and north coordinates (m) of a position.
    #[inline]
    pub fn to_local(&self, p: LonLat) -> (f64, f64) {
        (
            wrap_pi(p.lon_rad - self.origin.lon_rad) * self.east_m_per_rad,
            (p.lat_rad - self.origin.lat_rad) * self.north_m_per_rad,
        )
    }

    /// The position at east/north coordinates (m).
    #[inline]
    pub fn from_local(&self, x_m: f64, y_m: f64) -> LonLat {
        LonLat::new(
            self.origin.lon_rad + x_m / self.east_m_per_rad,
            self.origin.lat_rad + y_m / self.north_m_per_rad,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn local_frame_round_trips_and_is_metric_at_origin() {
        let o = GeoPoint::new(-88.0, 29.5).to_lonlat("o").unwrap();
        let f = LocalFrame::new(o);
        let p = f.from_local(1234.5, -678.9);
        let (x, y) = f.to_local(p);
        // Radian longitudes near -1.5 carry about 1e-9 m of rounding at this scale.
        assert!((x - 1234.5).abs() < 1e-8 && (y + 678.9).abs() < 1e-8);
        // 1 km east of the origin is 1 km of geodesic to within the flattening of a parallel.
        let g = inverse(o, f.from_local(1000.0, 0.0)).unwrap();
        assert!((g.distance_m - 1000.0).abs() < 1e-3);
    }

    #[test]
    fn linearised_metric_matches_the_exact_one_nearby() {
        let lat = rad_from_deg(29.5);
        let m = LocalMetric::new(lat);
        for d in [0.0, 1e-6, -3e-6, 1e-5] {
            let (e, n) = m.at(lat + d);
            let (e0, n0) = metres_per_rad(lat + d);
            let bound = 1e-12 + d * d;
            assert!(((e - e0) / e0).abs() < bound && ((n - n0) / n0).abs() < bound, "{d}");
        }
    }

    #[test]
    fn wrap_keeps_angles_in_range() {
        assert!((wrap_pi(3.0 * core::f64::consts::PI) - core::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_pi(-0.5) + 0.5).abs() < 1e-15);
        assert!((wrap_two_pi(-0.5) - (2.0 * core::f64::consts::PI - 0.5)).abs() < 1e-12);
    }

    #[test]
    fn bad_points_and_boxes_are_named() {
        let e = GeoPoint::new(-88.0, 95.0).to_lonlat("recovery").unwrap_err();
        assert!(matches!(e, GeoError::OutOfRange { .. }));
        assert!(e.to_string().starts_with("recovery"));
        assert!(BoundingBox::new(f64::NAN, 0.0, 1.0, 1.0).is_err());
    }
}
