//! Gridded fields: the horizontal geometry, 2-D lon/lat grids with bilinear sampling, and
//! 4-D (time, depth, lat, lon) axes and fields (their multilinear interpolation is in
//! `interpolate`).

use serde::{Deserialize, Serialize};

use super::axis::bracket_fractional;
use super::{AxisName, Bracket, GridError, PointsAxis, RegularAxis, SampleError, Support, check_cells, f32_values};
use crate::foundation::geo::{BoundingBox, GeoPoint, LonLat, deg_from_rad};

/// Horizontal geometry of a regular geographic grid (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct GridGeometry {
    /// Longitude axis (degrees east), increasing.
    pub lon: RegularAxis,
    /// Latitude axis (degrees north), increasing.
    pub lat: RegularAxis,
}

impl GridGeometry {
    /// A grid of `step` degrees from the box's south-west corner, its last node at or
    /// beyond the box's edge.
    ///
    /// ```
    /// use glider_core::foundation::{geo::BoundingBox, grid::GridGeometry};
    /// let g = GridGeometry::covering(&BoundingBox::new(-88.0, 29.0, -87.0, 29.45).unwrap(), 0.1).unwrap();
    /// assert_eq!((g.lon.len, g.lat.len), (11, 6));
    /// ```
    pub fn covering(domain: &BoundingBox, step: f64) -> Result<Self, GridError> {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = |span: f64| (span / step - 1e-9).ceil() as usize + 1;
        Ok(Self {
            lon: RegularAxis::new("lon", domain.west_deg, step, n(domain.east_deg - domain.west_deg))?,
            lat: RegularAxis::new("lat", domain.south_deg, step, n(domain.north_deg - domain.south_deg))?,
        })
    }

    /// Validates both axes and the cell count.
    pub fn validate(&self, name: &str) -> Result<(), GridError> {
        self.lon.validate("lon")?;
        self.lat.validate("lat")?;
        check_cells(name, &[self.lon.len, self.lat.len])?;
        if self.lat.start < -90.0 || self.lat.end() > 90.0 {
            return Err(GridError::BadAxis {
                axis: "lat",
                reason: format!("latitudes {}..{} leave [-90, 90]", self.lat.start, self.lat.end()),
            });
        }
        Ok(())
    }

    /// Number of horizontal cells.
    pub fn cells(&self) -> usize {
        self.lon.len * self.lat.len
    }

    /// Geographic position of node (i lon, j lat).
    pub fn node(&self, i: usize, j: usize) -> GeoPoint {
        GeoPoint::new(self.lon.value(i), self.lat.value(j))
    }

    /// Fractional (lon, lat) index of a position.
    #[inline]
    pub fn fractional_index(&self, p: LonLat) -> (f64, f64) {
        (
            self.lon.fractional_index(deg_from_rad(p.lon_rad)),
            self.lat.fractional_index(deg_from_rad(p.lat_rad)),
        )
    }

    /// Nearest node to a position, if inside the grid.
    pub fn nearest_node(&self, p: LonLat) -> Option<(usize, usize)> {
        let (fi, fj) = self.fractional_index(p);
        let (i, j) = (fi.round(), fj.round());
        (i >= 0.0 && j >= 0.0 && (i as usize) < self.lon.len && (j as usize) < self.lat.len)
            .then_some((i as usize, j as usize))
    }
}

/// A scalar field on a regular lon/lat grid (row-major, longitude fastest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Grid2 {
    /// Horizontal geometry.
    pub geometry: GridGeometry,
    /// Values, `lat.len × lon.len`; NaN marks missing data.
    #[serde(with = "f32_values")]
    #[cfg_attr(feature = "schema", schemars(with = "Vec<Option<f64>>"))]
    pub values: Vec<f32>,
}

impl Grid2 {
    /// Creates a validated grid.
    pub fn new(name: &str, geometry: GridGeometry, values: Vec<f32>) -> Result<Self, GridError> {
        let g = Self { geometry, values };
        g.validate(name)?;
        Ok(g)
    }

    /// Checks geometry and value count.
    pub fn validate(&self, name: &str) -> Result<(), GridError> {
        self.geometry.validate(name)?;
        let expected = self.geometry.cells();
        if self.values.len() != expected {
            return Err(GridError::ShapeMismatch {
                name: name.to_owned(),
                expected,
                got: self.values.len(),
            });
        }
        Ok(())
    }

    /// Value at node (i lon, j lat).
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> f32 {
        self.values[j * self.geometry.lon.len + i]
    }

    /// Bilinear sample at a position; `None` outside the grid or next to missing data.
    ///
    /// ```
    /// use glider_core::foundation::grid::{Grid2, GridGeometry, RegularAxis};
    /// use glider_core::foundation::geo::GeoPoint;
    /// let geometry = GridGeometry {
    ///     lon: RegularAxis::new("lon", 0.0, 1.0, 2).unwrap(),
    ///     lat: RegularAxis::new("lat", 0.0, 1.0, 2).unwrap(),
    /// };
    /// let g = Grid2::new("demo", geometry, vec![0.0, 10.0, 20.0, 30.0]).unwrap();
    /// let centre = GeoPoint::new(0.5, 0.5).to_lonlat("p").unwrap();
    /// assert!((g.bilinear(centre).unwrap() - 15.0).abs() < 1e-9);
    /// assert!(g.bilinear(GeoPoint::new(2.0, 0.5).to_lonlat("p").unwrap()).is_none());
    /// ```
    #[inline]
    pub fn bilinear(&self, p: LonLat) -> Option<f64> {
        let (fi, fj) = self.geometry.fractional_index(p);
        self.bilinear_fractional(fi, fj)
    }

    /// Bilinear sample at a fractional index.
    #[inline]
    pub fn bilinear_fractional(&self, fi: f64, fj: f64) -> Option<f64> {
        let nx = self.geometry.lon.len;
        let ny = self.geometry.lat.len;
        let bi = bracket_fractional(fi, nx, Support::Error, AxisName::Lon, fi, 0.0, 0.0).ok()?;
        let bj = bracket_fractional(fj, ny, Support::Error, AxisName::Lat, fj, 0.0, 0.0).ok()?;
        let (Bracket::At { i0, w: wx }, Bracket::At { i0: j0, w: wy }) = (bi, bj) else {
            return None;
        };
        let i1 = (i0 + 1).min(nx - 1);
        let j1 = (j0 + 1).min(ny - 1);
        let v00 = f64::from(self.values[j0 * nx + i0]);
        let v10 = f64::from(self.values[j0 * nx + i1]);
        let v01 = f64::from(self.values[j1 * nx + i0]);
        let v11 = f64::from(self.values[j1 * nx + i1]);
        let v = (1.0 - wy) * ((1.0 - wx) * v00 + wx * v10) + wy * ((1.0 - wx) * v01 + wx * v11);
        v.is_finite().then_some(v)
    }

    /// Bicubic (Catmull-Rom, Keys a = −½) sample at a fractional index: interpolating,
    /// C¹, and exact for quadratics. Edge nodes are repeated beyond the grid; `None`
    /// outside it or when any of the 16 nodes is missing.
    ///
    /// ```
    /// use glider_core::foundation::grid::{Grid2, GridGeometry, RegularAxis};
    /// let geometry = GridGeometry { lon: RegularAxis::new("lon", 0.0, 1.0, 5).unwrap(), lat: RegularAxis::new("lat", 0.0, 1.0, 5).unwrap() };
    /// let values = (0..25).map(|k| { let (i, j) = ((k % 5) as f32, (k / 5) as f32); i * i + 2.0 * j }).collect();
    /// let g = Grid2::new("q", geometry, values).unwrap();
    /// let v = g.bicubic_fractional(1.5, 2.25).unwrap();
    /// assert!((v - (1.5f64 * 1.5 + 4.5)).abs() < 1e-9);
    /// ```
    pub fn bicubic_fractional(&self, fi: f64, fj: f64) -> Option<f64> {
        let (nx, ny) = (self.geometry.lon.len, self.geometry.lat.len);
        let inside = |f: f64, n: usize| f.is_finite() && f >= -1e-9 && f <= (n - 1) as f64 + 1e-9;
        if !inside(fi, nx) || !inside(fj, ny) {
            return None;
        }
        let (i0, wx) = cell(fi, nx);
        let (j0, wy) = cell(fj, ny);
        let (kx, ky) = (keys_weights(wx), keys_weights(wy));
        let clamp = |k: isize, n: usize| k.clamp(0, n as isize - 1) as usize;
        let mut v = 0.0;
        for (b, wyb) in ky.iter().enumerate() {
            let j = clamp(j0 as isize + b as isize - 1, ny);
            let mut row = 0.0;
            for (a, wxa) in kx.iter().enumerate() {
                let i = clamp(i0 as isize + a as isize - 1, nx);
                row += wxa * f64::from(self.values[j * nx + i]);
            }
            v += wyb * row;
        }
        v.is_finite().then_some(v)
    }
}

/// The lower node and weight of a fractional index known to lie in the grid.
fn cell(f: f64, n: usize) -> (usize, f64) {
    if n == 1 {
        return (0, 0.0);
    }
    let i0 = (f.floor().max(0.0) as usize).min(n - 2);
    (i0, (f - i0 as f64).clamp(0.0, 1.0))
}

/// Catmull-Rom weights of the nodes at −1, 0, 1, 2 for a weight `t` in [0, 1].
fn keys_weights(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

/// Axes of a 4D field: time (s since the mission epoch), depth (m, positive down),
/// and a regular lon/lat grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Axes4 {
    /// Times (s since the mission epoch), strictly increasing.
    pub time_s: PointsAxis,
    /// Depths (m, positive down), strictly increasing.
    pub depth_m: PointsAxis,
    /// Horizontal grid.
    pub geometry: GridGeometry,
}

/// Out-of-support policy per axis group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct SupportPolicy {
    /// Before the first or after the last time.
    pub time: Support,
    /// Above the first or below the last depth level.
    pub depth: Support,
    /// Outside the lon/lat grid.
    pub horizontal: Support,
}

impl Axes4 {
    /// Calls `f(position, depth_m, t_s)` at every node, in [`Axes4::index`] order (time,
    /// depth, latitude, longitude fastest).
    pub fn for_each_node(&self, mut f: impl FnMut(LonLat, f64, f64)) -> Result<(), GridError> {
        for &t in &self.time_s.values {
            for &z in &self.depth_m.values {
                for j in 0..self.geometry.lat.len {
                    for i in 0..self.geometry.lon.len {
                        let p = self
                            .geometry
                            .node(i, j)
                            .to_lonlat("grid node")
                            .map_err(|e| GridError::BadAxis {
                                axis: "lat",
                                reason: e.to_string(),
                            })?;
                        f(p, z, t);
                    }
                }
            }
        }
        Ok(())
    }

    /// Validates all axes and the total size.
    pub fn validate(&self, name: &str) -> Result<usize, GridError> {
        self.time_s.validate("time")?;
        self.depth_m.validate("depth")?;
        self.geometry.validate(name)?;
        check_cells(
            name,
            &[
                self.time_s.len(),
                self.depth_m.len(),
                self.geometry.lat.len,
                self.geometry.lon.len,
            ],
        )
    }

    /// Number of values a field on these axes holds.
    pub fn cells(&self) -> usize {
        self.time_s.len() * self.depth_m.len() * self.geometry.cells()
    }

    /// Flat index of node (t, z, lat, lon).
    #[inline]
    pub fn index(&self, it: usize, iz: usize, j: usize, i: usize) -> usize {
        ((it * self.depth_m.len() + iz) * self.geometry.lat.len + j) * self.geometry.lon.len + i
    }
}

/// A scalar field on 4D axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Field4 {
    /// Axes.
    pub axes: Axes4,
    /// Values in [`Axes4::index`] order; NaN marks missing data.
    #[serde(with = "f32_values")]
    #[cfg_attr(feature = "schema", schemars(with = "Vec<Option<f64>>"))]
    pub values: Vec<f32>,
}

impl Field4 {
    /// Creates a validated field.
    pub fn new(name: &str, axes: Axes4, values: Vec<f32>) -> Result<Self, GridError> {
        let f = Self { axes, values };
        f.validate(name)?;
        Ok(f)
    }

    /// Checks axes and value count.
    pub fn validate(&self, name: &str) -> Result<(), GridError> {
        let expected = self.axes.validate(name)?;
        if self.values.len() != expected {
            return Err(GridError::ShapeMismatch {
                name: name.to_owned(),
                expected,
                got: self.values.len(),
            });
        }
        Ok(())
    }

    /// Fills a field by evaluating `f(position, depth_m, t_s)` at every node.
    pub fn from_fn(name: &str, axes: Axes4, mut f: impl FnMut(LonLat, f64, f64) -> f64) -> Result<Self, GridError> {
        let n = axes.validate(name)?;
        let mut values = Vec::with_capacity(n);
        axes.for_each_node(|p, z, t| values.push(f(p, z, t) as f32))?;
        Ok(Self { axes, values })
    }

    /// Linear interpolation in all four axes under `policy`.
    #[inline]
    pub fn sample(&self, p: LonLat, depth_m: f64, t_s: f64, policy: SupportPolicy) -> Result<f64, SampleError> {
        Ok(self
            .axes
            .interpolate(p, depth_m, t_s, policy, [&self.values])?
            .map_or(0.0, |[v]| v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::geo::GeoPoint;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn axes() -> Axes4 {
        Axes4 {
            time_s: PointsAxis::new("time", vec![0.0, 100.0]).unwrap(),
            depth_m: PointsAxis::new("depth", vec![0.0, 10.0, 50.0]).unwrap(),
            geometry: GridGeometry {
                lon: RegularAxis::new("lon", -89.0, 0.5, 5).unwrap(),
                lat: RegularAxis::new("lat", 29.0, 0.25, 5).unwrap(),
            },
        }
    }

    /// A field linear in every axis is reproduced exactly by multilinear interpolation.
    #[test]
    fn multilinear_reproduces_linear_field() {
        let lin = |p: LonLat, z: f64, t: f64| {
            let g = p.to_geo();
            2.0 * g.lon_deg - 3.0 * g.lat_deg + 0.1 * z + 0.01 * t
        };
        let f = Field4::from_fn("lin", axes(), lin).unwrap();
        let p = GeoPoint::new(-88.3, 29.61).to_lonlat("p").unwrap();
        let got = f.sample(p, 27.0, 42.0, SupportPolicy::default()).unwrap();
        // f32 storage limits agreement to about 1e-5 on values of order 250.
        assert!((got - lin(p, 27.0, 42.0)).abs() < 1e-4, "{got}");
    }

    #[test]
    fn support_policies_differ_outside() {
        let f = Field4::from_fn("one", axes(), |_, _, _| 1.0).unwrap();
        let p = GeoPoint::new(-88.0, 29.5).to_lonlat("p").unwrap();
        let clamp = SupportPolicy::default();
        let zero = SupportPolicy {
            time: Support::Zero,
            ..clamp
        };
        let error = SupportPolicy {
            time: Support::Error,
            ..clamp
        };
        assert_eq!(f.sample(p, 5.0, 500.0, clamp).unwrap(), 1.0);
        assert_eq!(f.sample(p, 5.0, 500.0, zero).unwrap(), 0.0);
        let e = f.sample(p, 5.0, 500.0, error).unwrap_err();
        assert!(matches!(
            e,
            SampleError::OutOfSupport {
                axis: AxisName::Time,
                ..
            }
        ));
        assert!(e.to_string().contains("time 500"));
        // Depth below the deepest level clamps to it by default.
        assert_eq!(f.sample(p, 900.0, 50.0, clamp).unwrap(), 1.0);
    }

    #[test]
    fn absurd_dimensions_are_refused() {
        let g = GridGeometry {
            lon: RegularAxis::new("lon", 0.0, 1e-6, 1 << 20).unwrap(),
            lat: RegularAxis::new("lat", 0.0, 1e-6, 1 << 20).unwrap(),
        };
        assert!(matches!(g.validate("huge"), Err(GridError::TooLarge { .. })));
        assert!(RegularAxis::new("lon", 0.0, 0.0, 3).is_err());
        assert!(PointsAxis::new("depth", vec![0.0, 0.0]).is_err());
    }

    #[test]
    fn missing_data_is_reported() {
        let mut f = Field4::from_fn("nan", axes(), |_, _, _| 1.0).unwrap();
        f.values[0] = f32::NAN;
        let corner = GeoPoint::new(-89.0, 29.0).to_lonlat("p").unwrap();
        assert_eq!(
            f.sample(corner, 0.0, 0.0, SupportPolicy::default()),
            Err(SampleError::Missing)
        );
    }
}
