//! The mission depth grid and its operational masks: valid ocean, land, shallow water
//! below a user threshold, and user no-go polygons; plus clearance above the seabed.
//!
//! Depth is positive down. The grid stores seabed depth (m); land is a negative depth
//! (the elevation above sea level with its sign flipped), so the coastline is the zero
//! contour of the bilinear surface and needs no separate mask.

use serde::{Deserialize, Serialize};

use crate::foundation::geo::{GeoError, GeoPoint, LonLat, deg_from_rad};
use crate::foundation::grid::{Grid2, GridError, GridGeometry};
use crate::foundation::provenance::Provenance;

/// Errors building bathymetry or masks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BathymetryError {
    /// The grid is malformed.
    #[error("bathymetry grid: {0}")]
    Grid(#[from] GridError),
    /// A no-go polygon vertex is not a valid coordinate.
    #[error("no-go zone `{zone}`: {source}")]
    BadVertex {
        /// Zone name.
        zone: String,
        /// What is wrong.
        source: GeoError,
    },
    /// A no-go polygon has fewer than three vertices.
    #[error("no-go zone `{zone}` has {vertices} vertices; a polygon needs at least 3")]
    DegeneratePolygon {
        /// Zone name.
        zone: String,
        /// Vertices supplied.
        vertices: usize,
    },
    /// The shallow threshold is negative or not finite.
    #[error("shallow threshold {0} m must be a finite, non-negative depth")]
    BadThreshold(f64),
}

/// Seabed depth on a regular lon/lat grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Bathymetry {
    /// Seabed depth (m, positive down; negative on land).
    pub depth_m: Grid2,
    /// Origin of the grid.
    pub provenance: Provenance,
}

impl Bathymetry {
    /// Creates bathymetry from a validated depth grid.
    pub fn new(depth_m: Grid2, provenance: Provenance) -> Result<Self, BathymetryError> {
        depth_m.validate("bathymetry")?;
        Ok(Self { depth_m, provenance })
    }

    /// Builds bathymetry from an elevation grid (m, positive up), as GEBCO and ETOPO store it.
    pub fn from_elevation(elevation_m: Grid2, provenance: Provenance) -> Result<Self, BathymetryError> {
        let Grid2 { geometry, values } = elevation_m;
        let depth = Grid2::new("bathymetry", geometry, values.into_iter().map(|e| -e).collect())?;
        Self::new(depth, provenance)
    }

    /// Seabed depth at a position (bilinear); `None` outside the grid or at missing data.
    #[inline]
    pub fn depth_at(&self, p: LonLat) -> Option<f64> {
        self.depth_m.bilinear(p)
    }

    /// Horizontal geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.depth_m.geometry
    }

    /// Resamples bilinearly onto another grid (the mission grid). Nodes outside the
    /// source become NaN (no data).
    pub fn resample(&self, geometry: GridGeometry) -> Result<Self, BathymetryError> {
        self.resample_with(geometry, Reconstruction::Bilinear)
    }

    /// Resamples onto another grid with the chosen reconstruction. Nodes outside the
    /// source, or whose stencil touches missing data, become NaN (no data).
    pub fn resample_with(&self, geometry: GridGeometry, method: Reconstruction) -> Result<Self, BathymetryError> {
        geometry.validate("mission grid")?;
        let mut values = Vec::with_capacity(geometry.cells());
        for j in 0..geometry.lat.len {
            for i in 0..geometry.lon.len {
                let p = geometry.node(i, j).to_lonlat("mission grid node").map_err(|source| {
                    BathymetryError::BadVertex {
                        zone: "mission grid".to_owned(),
                        source,
                    }
                })?;
                let d = match method {
                    Reconstruction::Bilinear => self.depth_at(p),
                    Reconstruction::Bicubic => {
                        let (fi, fj) = self.depth_m.geometry.fractional_index(p);
                        self.depth_m.bicubic_fractional(fi, fj)
                    }
                };
                values.push(d.map_or(f32::NAN, |d| d as f32));
            }
        }
        Ok(Self {
            depth_m: Grid2::new("bathymetry", geometry, values)?,
            provenance: Provenance::derived(
                match method {
                    Reconstruction::Bilinear => "bilinear resample to the mission grid",
                    Reconstruction::Bicubic => "bicubic (Catmull-Rom) resample to the mission grid",
                },
                vec![self.provenance.clone()],
            ),
        })
    }
}

/// How the mission grid is reconstructed from the source relief. Both interpolate the
/// source nodes; neither adds detail the source does not have (ETOPO5's 5′ cells stay
/// 5′ features however fine the mission grid).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Reconstruction {
    /// Bilinear: continuous, exact for planes, never overshoots the source.
    #[default]
    Bilinear,
    /// Catmull-Rom bicubic: smooth slopes, exact for quadratics; may overshoot at
    /// steep breaks by a few percent of the step.
    Bicubic,
}

/// A named polygon the vehicle must not enter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct NoGoZone {
    /// Name shown in errors and reports.
    pub name: String,
    /// Vertices in order (degrees); the ring closes itself.
    pub polygon: Vec<GeoPoint>,
}

/// The user's mask definitions, as stored in an episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct MaskSpec {
    /// Water shallower than this (m) is operationally shallow: planners avoid it and the
    /// engine flags it.
    pub shallow_threshold_m: f64,
    /// Polygons the vehicle must not enter.
    #[serde(default)]
    pub no_go: Vec<NoGoZone>,
}

/// What a point is, operationally.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointClass {
    /// Water deeper than the shallow threshold, outside every no-go zone.
    Ocean,
    /// Water shallower than the threshold.
    Shallow,
    /// Seabed at or above sea level.
    Land,
    /// Inside no-go zone number `.0`.
    NoGo(usize),
    /// Outside the bathymetry grid or where it has no data.
    OutOfDomain,
}

/// Masks ready for point queries: the spec with polygons in radians and bounding boxes.
#[derive(Debug, Clone, PartialEq)]
pub struct OperationalMasks {
    spec: MaskSpec,
    polygons: Vec<Polygon>,
}

#[derive(Debug, Clone, PartialEq)]
struct Polygon {
    lon: Vec<f64>,
    lat: Vec<f64>,
    bbox: [f64; 4],
}

impl Polygon {
    /// Even–odd ray casting in degrees: the zones are a few kilometres across, where a
    /// planar test on lon/lat is exact enough for the boundaries users draw.
    fn contains(&self, lon: f64, lat: f64) -> bool {
        let [w, s, e, n] = self.bbox;
        if lon < w || lon > e || lat < s || lat > n {
            return false;
        }
        let mut inside = false;
        let k = self.lon.len();
        let mut j = k - 1;
        for i in 0..k {
            let (xi, yi, xj, yj) = (self.lon[i], self.lat[i], self.lon[j], self.lat[j]);
            if (yi > lat) != (yj > lat) && lon < (xj - xi) * (lat - yi) / (yj - yi) + xi {
                inside = !inside;
            }
            j = i;
        }
        inside
    }
}

impl OperationalMasks {
    /// Validates a mask spec and prepares it for queries.
    pub fn new(spec: MaskSpec) -> Result<Self, BathymetryError> {
        if !spec.shallow_threshold_m.is_finite() || spec.shallow_threshold_m < 0.0 {
            return Err(BathymetryError::BadThreshold(spec.shallow_threshold_m));
        }
        let mut polygons = Vec::with_capacity(spec.no_go.len());
        for zone in &spec.no_go {
            if zone.polygon.len() < 3 {
                return Err(BathymetryError::DegeneratePolygon {
                    zone: zone.name.clone(),
                    vertices: zone.polygon.len(),
                });
            }
            for v in &zone.polygon {
                v.to_lonlat(&zone.name).map_err(|source| BathymetryError::BadVertex {
                    zone: zone.name.clone(),
                    source,
                })?;
            }
            let lon: Vec<f64> = zone.polygon.iter().map(|v| v.lon_deg).collect();
            let lat: Vec<f64> = zone.polygon.iter().map(|v| v.lat_deg).collect();
            let bbox = [
                lon.iter().copied().fold(f64::INFINITY, f64::min),
                lat.iter().copied().fold(f64::INFINITY, f64::min),
                lon.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                lat.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ];
            polygons.push(Polygon { lon, lat, bbox });
        }
        Ok(Self { spec, polygons })
    }

    /// The spec these masks were built from.
    pub fn spec(&self) -> &MaskSpec {
        &self.spec
    }

    /// Index of the first no-go zone containing a position.
    pub fn no_go_at(&self, p: LonLat) -> Option<usize> {
        let (lon, lat) = (deg_from_rad(p.lon_rad), deg_from_rad(p.lat_rad));
        self.polygons.iter().position(|poly| poly.contains(lon, lat))
    }

    /// Classifies a position given the seabed depth there.
    pub fn classify_depth(&self, p: LonLat, seabed_m: Option<f64>) -> PointClass {
        let Some(d) = seabed_m else {
            return PointClass::OutOfDomain;
        };
        if d <= 0.0 {
            return PointClass::Land;
        }
        if let Some(k) = self.no_go_at(p) {
            return PointClass::NoGo(k);
        }
        if d < self.spec.shallow_threshold_m {
            PointClass::Shallow
        } else {
            PointClass::Ocean
        }
    }

    /// Classifies a position against bathymetry.
    ///
    /// ```
    /// use glider_core::world::bathymetry::{Bathymetry, MaskSpec, NoGoZone, OperationalMasks, PointClass};
    /// use glider_core::foundation::grid::{Grid2, GridGeometry, RegularAxis};
    /// use glider_core::foundation::geo::GeoPoint;
    /// use glider_core::foundation::provenance::Provenance;
    /// let geometry = GridGeometry {
    ///     lon: RegularAxis::new("lon", 0.0, 1.0, 2).unwrap(),
    ///     lat: RegularAxis::new("lat", 0.0, 1.0, 2).unwrap(),
    /// };
    /// // Land (-10 m) on the west column, 100 m of water on the east.
    /// let depth = Grid2::new("d", geometry, vec![-10.0, 100.0, -10.0, 100.0]).unwrap();
    /// let bathy = Bathymetry::new(depth, Provenance::generator("doc", &())).unwrap();
    /// let masks = OperationalMasks::new(MaskSpec { shallow_threshold_m: 20.0, no_go: vec![] }).unwrap();
    /// let at = |lon, lat| masks.classify(&bathy, GeoPoint::new(lon, lat).to_lonlat("p").unwrap());
    /// assert_eq!(at(0.05, 0.5), PointClass::Land);
    /// assert_eq!(at(0.2, 0.5), PointClass::Shallow);
    /// assert_eq!(at(0.9, 0.5), PointClass::Ocean);
    /// assert_eq!(at(1.5, 0.5), PointClass::OutOfDomain);
    /// ```
    pub fn classify(&self, bathy: &Bathymetry, p: LonLat) -> PointClass {
        self.classify_depth(p, bathy.depth_at(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::grid::RegularAxis;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn pt(lon: f64, lat: f64) -> LonLat {
        GeoPoint::new(lon, lat).to_lonlat("p").unwrap()
    }

    #[test]
    fn no_go_polygon_contains_its_interior_only() {
        let zone = NoGoZone {
            name: "range".into(),
            polygon: vec![
                GeoPoint::new(-88.2, 29.5),
                GeoPoint::new(-88.0, 29.5),
                GeoPoint::new(-88.0, 29.7),
                GeoPoint::new(-88.2, 29.7),
            ],
        };
        let m = OperationalMasks::new(MaskSpec {
            shallow_threshold_m: 10.0,
            no_go: vec![zone],
        })
        .unwrap();
        assert_eq!(m.no_go_at(pt(-88.1, 29.6)), Some(0));
        assert_eq!(m.no_go_at(pt(-88.3, 29.6)), None);
        assert_eq!(m.classify_depth(pt(-88.1, 29.6), Some(100.0)), PointClass::NoGo(0));
    }

    #[test]
    fn bad_masks_are_named() {
        let zone = NoGoZone {
            name: "sliver".into(),
            polygon: vec![GeoPoint::new(0.0, 0.0); 2],
        };
        let e = OperationalMasks::new(MaskSpec {
            shallow_threshold_m: 10.0,
            no_go: vec![zone],
        })
        .unwrap_err();
        assert!(e.to_string().contains("sliver"));
        assert!(
            OperationalMasks::new(MaskSpec {
                shallow_threshold_m: f64::NAN,
                no_go: vec![]
            })
            .is_err()
        );
    }

    #[test]
    fn elevation_flips_sign_and_resample_keeps_values() {
        let geometry = GridGeometry {
            lon: RegularAxis::new("lon", 0.0, 1.0, 3).unwrap(),
            lat: RegularAxis::new("lat", 0.0, 1.0, 2).unwrap(),
        };
        let elev = Grid2::new("e", geometry, vec![5.0, -50.0, -100.0, 5.0, -50.0, -100.0]).unwrap();
        let b = Bathymetry::from_elevation(elev, Provenance::generator("t", &())).unwrap();
        assert_eq!(b.depth_at(pt(1.0, 0.5)), Some(50.0));
        let fine = GridGeometry {
            lon: RegularAxis::new("lon", 0.0, 0.5, 5).unwrap(),
            lat: RegularAxis::new("lat", 0.0, 0.5, 3).unwrap(),
        };
        let r = b.resample(fine).unwrap();
        assert_eq!(r.depth_m.at(3, 1), 75.0);
        assert!(matches!(r.provenance, Provenance::Derived { .. }));
    }
}
