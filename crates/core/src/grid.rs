//! Regular longitude/latitude grids and 4D (time, depth, lat, lon) grids with linear
//! interpolation along every axis and a declared policy outside the support.
//!
//! Grids keep their georeference in degrees, as their source files do; sampling takes
//! the core's radian positions. Values are stored as `f32` (the precision of the files
//! they come from) and interpolated in `f64`. Layout is row-major with longitude
//! fastest: index = ((t·nz + z)·nlat + lat)·nlon + lon.

use serde::{Deserialize, Serialize};

use crate::geo::{GeoPoint, LonLat, deg_from_rad};

/// Serde for `f32` value arrays: each value as the shortest decimal that reads back to
/// the same `f32` (so packs stay small and exact), NaN (missing data) as `null`.
pub mod f32_values {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes values as numbers or `null`.
    pub fn serialize<S: Serializer>(values: &[f32], s: S) -> Result<S::Ok, S::Error> {
        let short: Vec<Option<f64>> = values
            .iter()
            .map(|v| {
                v.is_finite()
                    .then(|| v.to_string().parse::<f64>().unwrap_or(f64::from(*v)))
            })
            .collect();
        short.serialize(s)
    }

    /// Reads numbers or `null` (NaN).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f32>, D::Error> {
        let raw: Vec<Option<f32>> = Vec::deserialize(d)?;
        Ok(raw.into_iter().map(|v| v.unwrap_or(f32::NAN)).collect())
    }
}

/// Largest number of cells a grid may hold (256 Mi). Larger requests are refused
/// instead of exhausting the memory of a browser tab.
pub const MAX_GRID_CELLS: usize = 1 << 28;

/// Errors in grid geometry or contents.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// An axis has no points, a non-finite or zero step, or non-increasing values.
    #[error("axis `{axis}` is invalid: {reason}")]
    BadAxis {
        /// Axis name.
        axis: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The value array does not match the axes.
    #[error("grid `{name}` has {got} values but its axes need {expected}")]
    ShapeMismatch {
        /// Grid name.
        name: String,
        /// Values required by the axes.
        expected: usize,
        /// Values supplied.
        got: usize,
    },
    /// More cells than [`MAX_GRID_CELLS`].
    #[error("grid `{name}` would hold {cells} cells, more than the limit of {limit}")]
    TooLarge {
        /// Grid name.
        name: String,
        /// Cells requested.
        cells: u128,
        /// The limit.
        limit: usize,
    },
}

/// What a sampler does outside an axis's support.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Support {
    /// Use the nearest edge value.
    #[default]
    Clamp,
    /// The field is zero outside the support.
    Zero,
    /// Sampling outside the support is an error.
    Error,
}

/// Names of the four axes, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisName {
    /// Time since the mission epoch.
    Time,
    /// Depth below the surface.
    Depth,
    /// Latitude.
    Lat,
    /// Longitude.
    Lon,
}

impl core::fmt::Display for AxisName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Time => "time",
            Self::Depth => "depth",
            Self::Lat => "latitude",
            Self::Lon => "longitude",
        })
    }
}

/// A sample requested outside a grid's support under [`Support::Error`], or where the
/// grid holds no data (NaN).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SampleError {
    /// Outside an axis's support.
    #[error("{axis} {value} is outside the field support [{min}, {max}]")]
    OutOfSupport {
        /// Which axis.
        axis: AxisName,
        /// The requested coordinate (degrees, metres or seconds).
        value: f64,
        /// Support start.
        min: f64,
        /// Support end.
        max: f64,
    },
    /// The grid holds NaN at a contributing node.
    #[error("the field has no data at this point")]
    Missing,
}

/// A regular axis: value(i) = start + i·step for i in 0..len.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegularAxis {
    /// First coordinate.
    pub start: f64,
    /// Spacing (non-zero; negative for descending files, which readers flip).
    pub step: f64,
    /// Number of points.
    pub len: usize,
}

impl RegularAxis {
    /// Creates a validated axis.
    pub fn new(axis: &'static str, start: f64, step: f64, len: usize) -> Result<Self, GridError> {
        let a = Self { start, step, len };
        a.validate(axis)?;
        Ok(a)
    }

    /// Checks finiteness, positive step and non-zero length.
    pub fn validate(&self, axis: &'static str) -> Result<(), GridError> {
        let reason = if self.len == 0 {
            Some("it has no points".to_owned())
        } else if !self.start.is_finite() || !self.step.is_finite() {
            Some(format!("start {} or step {} is not finite", self.start, self.step))
        } else if self.step <= 0.0 {
            Some(format!("step {} must be positive", self.step))
        } else {
            None
        };
        reason.map_or(Ok(()), |reason| Err(GridError::BadAxis { axis, reason }))
    }

    /// Coordinate of point `i`.
    #[inline]
    pub fn value(&self, i: usize) -> f64 {
        self.start + i as f64 * self.step
    }

    /// Last coordinate.
    #[inline]
    pub fn end(&self) -> f64 {
        self.value(self.len - 1)
    }

    /// Fractional index of a coordinate (may fall outside `0..len-1`).
    #[inline]
    pub fn fractional_index(&self, x: f64) -> f64 {
        // The reciprocal is loop-invariant where a batch samples one grid, so it hoists.
        (x - self.start) * (1.0 / self.step)
    }
}

/// An axis given by strictly increasing coordinates (depth levels, forcing times).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointsAxis {
    /// Strictly increasing coordinates.
    pub values: Vec<f64>,
}

impl PointsAxis {
    /// Creates a validated axis.
    pub fn new(axis: &'static str, values: Vec<f64>) -> Result<Self, GridError> {
        let a = Self { values };
        a.validate(axis)?;
        Ok(a)
    }

    /// A one-point axis (a field constant along this axis).
    pub fn single(value: f64) -> Self {
        Self { values: vec![value] }
    }

    /// Checks the axis is non-empty, finite and strictly increasing.
    pub fn validate(&self, axis: &'static str) -> Result<(), GridError> {
        let reason = if self.values.is_empty() {
            Some("it has no points".to_owned())
        } else if self.values.iter().any(|v| !v.is_finite()) {
            Some("it has non-finite coordinates".to_owned())
        } else if self.values.windows(2).any(|w| w[1] <= w[0]) {
            Some("coordinates are not strictly increasing".to_owned())
        } else {
            None
        };
        reason.map_or(Ok(()), |reason| Err(GridError::BadAxis { axis, reason }))
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether the axis is empty (never true for a validated axis).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// Interpolation bracket along one axis: value = (1-w)·v[i0] + w·v[i0+1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Bracket {
    /// Inside (or clamped to) the support.
    At { i0: usize, w: f64 },
    /// Outside the support under [`Support::Zero`].
    Zero,
}

#[inline(always)]
fn bracket_fractional(
    f: f64,
    len: usize,
    policy: Support,
    axis: AxisName,
    coord: f64,
    min: f64,
    max: f64,
) -> Result<Bracket, SampleError> {
    if !f.is_finite() {
        return Err(SampleError::OutOfSupport {
            axis,
            value: coord,
            min,
            max,
        });
    }
    let last = (len - 1) as f64;
    // A tolerance of a few ulps keeps points on the last node inside.
    let inside = f >= -1e-9 && f <= last + 1e-9;
    if !inside {
        match policy {
            Support::Zero => return Ok(Bracket::Zero),
            Support::Error => {
                return Err(SampleError::OutOfSupport {
                    axis,
                    value: coord,
                    min,
                    max,
                });
            }
            Support::Clamp => {}
        }
    }
    let f = f.clamp(0.0, last);
    if len == 1 {
        return Ok(Bracket::At { i0: 0, w: 0.0 });
    }
    // f is clamped to [0, len-1], so truncation is floor.
    let i0 = (f as usize).min(len - 2);
    Ok(Bracket::At { i0, w: f - i0 as f64 })
}

impl RegularAxis {
    #[inline(always)]
    pub(crate) fn bracket(&self, x: f64, policy: Support, axis: AxisName) -> Result<Bracket, SampleError> {
        bracket_fractional(
            self.fractional_index(x),
            self.len,
            policy,
            axis,
            x,
            self.start,
            self.end(),
        )
    }
}

impl PointsAxis {
    #[inline(always)]
    pub(crate) fn bracket(&self, x: f64, policy: Support, axis: AxisName) -> Result<Bracket, SampleError> {
        let v = &self.values;
        let (min, max) = (v[0], v[v.len() - 1]);
        if !x.is_finite() {
            return Err(SampleError::OutOfSupport {
                axis,
                value: x,
                min,
                max,
            });
        }
        if x < min || x > max {
            return match policy {
                Support::Zero => Ok(Bracket::Zero),
                Support::Error => Err(SampleError::OutOfSupport {
                    axis,
                    value: x,
                    min,
                    max,
                }),
                Support::Clamp => Ok(Bracket::At {
                    i0: if x < min { 0 } else { v.len().saturating_sub(2) },
                    w: if x < min || v.len() == 1 { 0.0 } else { 1.0 },
                }),
            };
        }
        if v.len() == 1 {
            return Ok(Bracket::At { i0: 0, w: 0.0 });
        }
        // Interpolation search: exact in one probe on evenly spaced axes (forcing times,
        // model levels often are), binary search otherwise.
        let last = v.len() - 1;
        let guess = ((x - min) * (last as f64 / (max - min))) as usize;
        let i0 = match guess.min(last - 1) {
            g if v[g] <= x && x <= v[g + 1] => g,
            _ => (v.partition_point(|&p| p <= x).clamp(1, last)) - 1,
        };
        Ok(Bracket::At {
            i0,
            w: (x - v[i0]) / (v[i0 + 1] - v[i0]),
        })
    }
}

/// Horizontal geometry of a regular geographic grid (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridGeometry {
    /// Longitude axis (degrees east), increasing.
    pub lon: RegularAxis,
    /// Latitude axis (degrees north), increasing.
    pub lat: RegularAxis,
}

impl GridGeometry {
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

/// Checks that a product of dimensions stays under [`MAX_GRID_CELLS`].
pub fn check_cells(name: &str, dims: &[usize]) -> Result<usize, GridError> {
    let cells: u128 = dims.iter().map(|&d| d as u128).product();
    if cells > MAX_GRID_CELLS as u128 {
        return Err(GridError::TooLarge {
            name: name.to_owned(),
            cells,
            limit: MAX_GRID_CELLS,
        });
    }
    Ok(cells as usize)
}

/// A scalar field on a regular lon/lat grid (row-major, longitude fastest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid2 {
    /// Horizontal geometry.
    pub geometry: GridGeometry,
    /// Values, `lat.len × lon.len`; NaN marks missing data.
    #[serde(with = "f32_values")]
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
    /// use glider_core::grid::{Grid2, GridGeometry, RegularAxis};
    /// use glider_core::geo::GeoPoint;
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
}

/// Axes of a 4D field: time (s since the mission epoch), depth (m, positive down),
/// and a regular lon/lat grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
pub struct SupportPolicy {
    /// Before the first or after the last time.
    pub time: Support,
    /// Above the first or below the last depth level.
    pub depth: Support,
    /// Outside the lon/lat grid.
    pub horizontal: Support,
}

impl Axes4 {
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

    /// The time and depth part of an interpolation: up to four (time, depth) levels with
    /// their weights, shared by every horizontal position sampled at that time and depth.
    /// `Ok(None)` where a [`Support::Zero`] axis is left.
    #[inline]
    pub(crate) fn slice(&self, depth_m: f64, t_s: f64, policy: SupportPolicy) -> Result<Option<Slice>, SampleError> {
        let bt = self.time_s.bracket(t_s, policy.time, AxisName::Time)?;
        let bz = self.depth_m.bracket(depth_m, policy.depth, AxisName::Depth)?;
        let (Some(t), Some(z)) = (bt.corners(), bz.corners()) else {
            return Ok(None);
        };
        let sz = self.geometry.cells();
        let st = sz * self.depth_m.len();
        let mut slice = Slice {
            n: 0,
            base: [0; 4],
            w: [0.0; 4],
        };
        for a in 0..t.n {
            for b in 0..z.n {
                slice.base[slice.n] = t.i[a] * st + z.i[b] * sz;
                slice.w[slice.n] = t.w[a] * z.w[b];
                slice.n += 1;
            }
        }
        Ok(Some(slice))
    }

    /// Bilinear interpolation within a [`Slice`] of `K` arrays sharing these axes;
    /// `Ok(None)` outside the grid under [`Support::Zero`].
    #[inline]
    pub(crate) fn interpolate_in<const K: usize>(
        &self,
        slice: &Slice,
        p: LonLat,
        policy: SupportPolicy,
        arrays: [&[f32]; K],
    ) -> Result<Option<[f64; K]>, SampleError> {
        let g = &self.geometry;
        let by = g
            .lat
            .bracket(deg_from_rad(p.lat_rad), policy.horizontal, AxisName::Lat)?;
        let bx = g
            .lon
            .bracket(deg_from_rad(p.lon_rad), policy.horizontal, AxisName::Lon)?;
        let (Some(y), Some(x)) = (by.corners(), bx.corners()) else {
            return Ok(None);
        };
        let sy = g.lon.len;
        let mut acc = [0.0; K];
        if y.n == 2 && x.n == 2 {
            // Interior points, the common case: four corners per level, unrolled.
            let (w00, w01) = (y.w[0] * x.w[0], y.w[0] * x.w[1]);
            let (w10, w11) = (y.w[1] * x.w[0], y.w[1] * x.w[1]);
            let (r0, r1) = (y.i[0] * sy + x.i[0], y.i[1] * sy + x.i[0]);
            for a in 0..slice.n {
                let (b0, b1) = (slice.base[a] + r0, slice.base[a] + r1);
                for (acc, v) in acc.iter_mut().zip(arrays) {
                    let level = w00 * f64::from(v[b0])
                        + w01 * f64::from(v[b0 + 1])
                        + w10 * f64::from(v[b1])
                        + w11 * f64::from(v[b1 + 1]);
                    *acc += slice.w[a] * level;
                }
            }
            return if acc.iter().all(|v| v.is_finite()) {
                Ok(Some(acc))
            } else {
                Err(SampleError::Missing)
            };
        }
        for a in 0..slice.n {
            for c in 0..y.n {
                let wy = slice.w[a] * y.w[c];
                let base = slice.base[a] + y.i[c] * sy;
                for d in 0..x.n {
                    let w = wy * x.w[d];
                    let idx = base + x.i[d];
                    for (acc, values) in acc.iter_mut().zip(arrays) {
                        *acc += w * f64::from(values[idx]);
                    }
                }
            }
        }
        if acc.iter().all(|v| v.is_finite()) {
            Ok(Some(acc))
        } else {
            Err(SampleError::Missing)
        }
    }

    /// Multilinear interpolation of `K` arrays sharing these axes at one point: the
    /// weights are formed once and applied to all arrays (u and v of a current).
    #[inline]
    pub(crate) fn interpolate<const K: usize>(
        &self,
        p: LonLat,
        depth_m: f64,
        t_s: f64,
        policy: SupportPolicy,
        arrays: [&[f32]; K],
    ) -> Result<Option<[f64; K]>, SampleError> {
        match self.slice(depth_m, t_s, policy)? {
            Some(slice) => self.interpolate_in(&slice, p, policy, arrays),
            None => Ok(None),
        }
    }
}

/// Time and depth levels and weights of an interpolation (at most 2 × 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice {
    n: usize,
    base: [usize; 4],
    w: [f64; 4],
}

/// The one or two nodes and weights an axis contributes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Corners {
    n: usize,
    i: [usize; 2],
    w: [f64; 2],
}

impl Bracket {
    /// Nodes with non-zero weight: one on a node (or a one-point axis), else two.
    #[inline(always)]
    fn corners(self) -> Option<Corners> {
        match self {
            Bracket::Zero => None,
            Bracket::At { i0, w: 0.0 } => Some(Corners {
                n: 1,
                i: [i0, i0],
                w: [1.0, 0.0],
            }),
            Bracket::At { i0, w: 1.0 } => Some(Corners {
                n: 1,
                i: [i0 + 1, i0],
                w: [1.0, 0.0],
            }),
            Bracket::At { i0, w } => Some(Corners {
                n: 2,
                i: [i0, i0 + 1],
                w: [1.0 - w, w],
            }),
        }
    }
}

/// A scalar field on 4D axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Field4 {
    /// Axes.
    pub axes: Axes4,
    /// Values in [`Axes4::index`] order; NaN marks missing data.
    #[serde(with = "f32_values")]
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
        for &t in &axes.time_s.values {
            for &z in &axes.depth_m.values {
                for j in 0..axes.geometry.lat.len {
                    for i in 0..axes.geometry.lon.len {
                        let p = axes
                            .geometry
                            .node(i, j)
                            .to_lonlat("grid node")
                            .map_err(|e| GridError::BadAxis {
                                axis: "lat",
                                reason: e.to_string(),
                            })?;
                        values.push(f(p, z, t) as f32);
                    }
                }
            }
        }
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
    use crate::geo::GeoPoint;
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
