//! The coordinate reference systems a raster may use, and the map projections needed to
//! bring projected rasters to longitude/latitude: UTM (transverse Mercator by Krüger's
//! series to sixth order in n, Karney 2011, accurate to well under a millimetre inside a
//! zone) and Web Mercator. Anything else, including datums that need a grid shift to
//! reach WGS 84 (NAD27), is refused with the CRS named, never read as degrees.
//!
//! Written here rather than taken from `proj` because PROJ is a C library that does not
//! build for wasm32; the two projections are closed-form and checked against GDAL's
//! `gdaltransform` (tests/data/formats/oracle/projections.json).

use libm::{asinh, atan, atan2, atanh, cos, cosh, sin, sinh, sqrt};

/// WGS 84 semi-major axis (m) and flattening.
const A_M: f64 = 6_378_137.0;
const F: f64 = 1.0 / 298.257_223_563;
const K0: f64 = 0.9996;

/// What a raster's coordinates are.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Crs {
    /// Longitude/latitude in degrees on a WGS 84-compatible datum.
    Geographic {
        /// EPSG code.
        epsg: u32,
        /// Datum name.
        name: &'static str,
    },
    /// Universal Transverse Mercator on a WGS 84-compatible datum.
    Utm {
        /// EPSG code.
        epsg: u32,
        /// Zone 1..=60.
        zone: u8,
        /// Northern hemisphere (false northing 0) or southern (10 000 km).
        north: bool,
    },
    /// Web (pseudo) Mercator, EPSG:3857.
    WebMercator,
    /// A CRS this reader does not convert.
    Unsupported {
        /// EPSG code, if the file gives one.
        epsg: Option<u32>,
        /// What the file says it is, and why it is refused.
        description: String,
    },
}

impl Crs {
    /// Classifies an EPSG code (or a citation where there is none).
    pub fn from_epsg(epsg: Option<u32>, citation: Option<&str>, model_type: u16) -> Self {
        let Some(code) = epsg else {
            let what = citation.unwrap_or(if model_type == 0 {
                "no CRS at all"
            } else {
                "a user-defined CRS"
            });
            return Self::Unsupported {
                epsg: None,
                description: format!("{what}; georeference it with gdal_translate -a_srs EPSG:4326"),
            };
        };
        match code {
            4326 => Self::Geographic {
                epsg: code,
                name: "WGS 84",
            },
            4269 => Self::Geographic {
                epsg: code,
                name: "NAD83",
            },
            4258 => Self::Geographic {
                epsg: code,
                name: "ETRS89",
            },
            4283 => Self::Geographic {
                epsg: code,
                name: "GDA94",
            },
            32601..=32660 => Self::Utm {
                epsg: code,
                zone: (code - 32600) as u8,
                north: true,
            },
            32701..=32760 => Self::Utm {
                epsg: code,
                zone: (code - 32700) as u8,
                north: false,
            },
            26901..=26923 => Self::Utm {
                epsg: code,
                zone: (code - 26900) as u8,
                north: true,
            },
            25828..=25838 => Self::Utm {
                epsg: code,
                zone: (code - 25800) as u8,
                north: true,
            },
            3857 | 3785 | 900_913 => Self::WebMercator,
            4267 | 26701..=26722 => Self::Unsupported {
                epsg: Some(code),
                description: format!(
                    "EPSG:{code} ({}) is on the NAD27 datum, which needs a grid shift to reach WGS 84; \
                     reproject with gdalwarp -t_srs EPSG:4326",
                    citation.unwrap_or("NAD27")
                ),
            },
            _ => Self::Unsupported {
                epsg: Some(code),
                description: format!(
                    "EPSG:{code} ({}) is not a CRS this reader converts (geographic WGS 84/NAD83/ETRS89/GDA94, \
                     UTM, Web Mercator); reproject with gdalwarp -t_srs EPSG:4326",
                    citation.unwrap_or("unnamed")
                ),
            },
        }
    }

    /// Longitude and latitude (degrees) of map coordinates.
    pub fn to_lonlat(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        match *self {
            Self::Geographic { .. } => Some((x, y)),
            Self::Utm { zone, north, .. } => Some(utm_inverse(zone, north, x, y)),
            Self::WebMercator => Some(((x / A_M).to_degrees(), atan(sinh(y / A_M)).to_degrees())),
            Self::Unsupported { .. } => None,
        }
    }

    /// Map coordinates of a longitude and latitude (degrees).
    pub fn from_lonlat(&self, lon_deg: f64, lat_deg: f64) -> Option<(f64, f64)> {
        match *self {
            Self::Geographic { .. } => Some((lon_deg, lat_deg)),
            Self::Utm { zone, north, .. } => Some(utm_forward(zone, north, lon_deg, lat_deg)),
            Self::WebMercator => Some((A_M * lon_deg.to_radians(), A_M * asinh(libm::tan(lat_deg.to_radians())))),
            Self::Unsupported { .. } => None,
        }
    }

    /// The EPSG code, where there is one.
    pub fn epsg(&self) -> Option<u32> {
        match self {
            Self::Geographic { epsg, .. } | Self::Utm { epsg, .. } => Some(*epsg),
            Self::WebMercator => Some(3857),
            Self::Unsupported { epsg, .. } => *epsg,
        }
    }

    /// Whether coordinates are already degrees.
    pub fn is_geographic(&self) -> bool {
        matches!(self, Self::Geographic { .. })
    }
}

/// Third flattening n and the rectifying radius factor A/a.
fn series() -> (f64, f64, [f64; 6], [f64; 6]) {
    let n = F / (2.0 - F);
    let (n2, n3) = (n * n, n * n * n);
    let (n4, n5, n6) = (n3 * n, n3 * n2, n3 * n3);
    let a_ratio = (1.0 + n2 / 4.0 + n4 / 64.0 + n6 / 256.0) / (1.0 + n);
    let alpha = [
        n / 2.0 - 2.0 * n2 / 3.0 + 5.0 * n3 / 16.0 + 41.0 * n4 / 180.0 - 127.0 * n5 / 288.0 + 7891.0 * n6 / 37800.0,
        13.0 * n2 / 48.0 - 3.0 * n3 / 5.0 + 557.0 * n4 / 1440.0 + 281.0 * n5 / 630.0 - 1_983_433.0 * n6 / 1_935_360.0,
        61.0 * n3 / 240.0 - 103.0 * n4 / 140.0 + 15061.0 * n5 / 26880.0 + 167_603.0 * n6 / 181_440.0,
        49561.0 * n4 / 161_280.0 - 179.0 * n5 / 168.0 + 6_601_661.0 * n6 / 7_257_600.0,
        34729.0 * n5 / 80640.0 - 3_418_889.0 * n6 / 1_995_840.0,
        212_378_941.0 * n6 / 319_334_400.0,
    ];
    let beta = [
        n / 2.0 - 2.0 * n2 / 3.0 + 37.0 * n3 / 96.0 - n4 / 360.0 - 81.0 * n5 / 512.0 + 96199.0 * n6 / 604_800.0,
        n2 / 48.0 + n3 / 15.0 - 437.0 * n4 / 1440.0 + 46.0 * n5 / 105.0 - 1_118_711.0 * n6 / 3_870_720.0,
        17.0 * n3 / 480.0 - 37.0 * n4 / 840.0 - 209.0 * n5 / 4480.0 + 5569.0 * n6 / 90720.0,
        4397.0 * n4 / 161_280.0 - 11.0 * n5 / 504.0 - 830_251.0 * n6 / 7_257_600.0,
        4583.0 * n5 / 161_280.0 - 108_847.0 * n6 / 3_991_680.0,
        20_648_693.0 * n6 / 638_668_800.0,
    ];
    (n, a_ratio, alpha, beta)
}

fn central_meridian_deg(zone: u8) -> f64 {
    f64::from(zone) * 6.0 - 183.0
}

/// UTM easting and northing (m) of a longitude and latitude (degrees).
pub fn utm_forward(zone: u8, north: bool, lon_deg: f64, lat_deg: f64) -> (f64, f64) {
    let (_, a_ratio, alpha, _) = series();
    let e = sqrt(F * (2.0 - F));
    let phi = lat_deg.to_radians();
    let lam = (lon_deg - central_meridian_deg(zone)).to_radians();
    let s = sin(phi);
    let t = sinh(atanh(s) - e * atanh(e * s));
    let xi_p = atan2(t, cos(lam));
    let eta_p = atanh(sin(lam) / sqrt(1.0 + t * t));
    let (mut xi, mut eta) = (xi_p, eta_p);
    for (j, a) in alpha.iter().enumerate() {
        let k = 2.0 * (j + 1) as f64;
        xi += a * sin(k * xi_p) * cosh(k * eta_p);
        eta += a * cos(k * xi_p) * sinh(k * eta_p);
    }
    let scale = K0 * A_M * a_ratio;
    (
        500_000.0 + scale * eta,
        if north { 0.0 } else { 10_000_000.0 } + scale * xi,
    )
}

/// Longitude and latitude (degrees) of a UTM easting and northing (m).
pub fn utm_inverse(zone: u8, north: bool, x: f64, y: f64) -> (f64, f64) {
    let (_, a_ratio, _, beta) = series();
    let e2 = F * (2.0 - F);
    let e = sqrt(e2);
    let scale = K0 * A_M * a_ratio;
    let xi = (y - if north { 0.0 } else { 10_000_000.0 }) / scale;
    let eta = (x - 500_000.0) / scale;
    let (mut xi_p, mut eta_p) = (xi, eta);
    for (j, b) in beta.iter().enumerate() {
        let k = 2.0 * (j + 1) as f64;
        xi_p -= b * sin(k * xi) * cosh(k * eta);
        eta_p -= b * cos(k * xi) * sinh(k * eta);
    }
    let tau_p = sin(xi_p) / sqrt(sinh(eta_p) * sinh(eta_p) + cos(xi_p) * cos(xi_p));
    let lam = atan2(sinh(eta_p), cos(xi_p));
    // Newton's method for tau = tan(phi) from the conformal tau' (Karney 2011, eq. 19-21).
    let mut tau = tau_p / (1.0 - e2);
    for _ in 0..6 {
        let sigma = sinh(e * atanh(e * tau / sqrt(1.0 + tau * tau)));
        let tp = tau * sqrt(1.0 + sigma * sigma) - sigma * sqrt(1.0 + tau * tau);
        let slope = (1.0 - e2) * sqrt(1.0 + tp * tp) * sqrt(1.0 + tau * tau) / (1.0 + (1.0 - e2) * tau * tau);
        let d = (tau_p - tp) / slope;
        tau += d;
        if d.abs() < 1e-14 * tau.abs().max(1.0) {
            break;
        }
    }
    (central_meridian_deg(zone) + lam.to_degrees(), atan(tau).to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utm_round_trips_to_a_micrometre_across_a_zone() {
        for &(lon, lat) in &[
            (-87.0, 0.0),
            (-89.9, 29.5),
            (-84.1, 18.0),
            (-87.0, 84.0),
            (-86.0, -60.0),
        ] {
            let north = lat >= 0.0;
            let (x, y) = utm_forward(16, north, lon, lat);
            let (lo, la) = utm_inverse(16, north, x, y);
            assert!(
                (lo - lon).abs() < 1e-10 && (la - lat).abs() < 1e-10,
                "{lon},{lat} -> {lo},{la}"
            );
        }
        // On the central meridian at the equator: the false easting, zero northing.
        let (x, y) = utm_forward(16, true, -87.0, 0.0);
        assert!((x - 500_000.0).abs() < 1e-6 && y.abs() < 1e-6);
    }
}
