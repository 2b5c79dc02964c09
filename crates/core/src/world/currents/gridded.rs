//! A gridded current u/v(t, z, lat, lon) with linear interpolation along each axis and
//! a declared policy outside its support (clamp, zero or error per axis group).

use serde::{Deserialize, Serialize};

use crate::foundation::geo::LonLat;
use crate::foundation::grid::{Axes4, GridError, SampleError, Slice, SupportPolicy};
use crate::foundation::provenance::Provenance;

/// Eastward and northward current on shared 4D axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct GriddedCurrent {
    /// Axes shared by u and v.
    pub axes: Axes4,
    /// Eastward current (m/s) in [`Axes4::index`] order.
    #[serde(with = "crate::foundation::grid::f32_values")]
    #[cfg_attr(feature = "schema", schemars(with = "Vec<Option<f64>>"))]
    pub u_mps: Vec<f32>,
    /// Northward current (m/s) in [`Axes4::index`] order.
    #[serde(with = "crate::foundation::grid::f32_values")]
    #[cfg_attr(feature = "schema", schemars(with = "Vec<Option<f64>>"))]
    pub v_mps: Vec<f32>,
    /// What sampling does outside the support.
    pub policy: SupportPolicy,
    /// Origin of the data.
    pub provenance: Provenance,
}

impl GriddedCurrent {
    /// Creates a validated gridded current.
    pub fn new(
        axes: Axes4,
        u_mps: Vec<f32>,
        v_mps: Vec<f32>,
        policy: SupportPolicy,
        provenance: Provenance,
    ) -> Result<Self, GridError> {
        let c = Self {
            axes,
            u_mps,
            v_mps,
            policy,
            provenance,
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks axes and that u and v each match them.
    pub fn validate(&self) -> Result<(), GridError> {
        let expected = self.axes.validate("current")?;
        for (name, values) in [("current u", &self.u_mps), ("current v", &self.v_mps)] {
            if values.len() != expected {
                return Err(GridError::ShapeMismatch {
                    name: name.to_owned(),
                    expected,
                    got: values.len(),
                });
            }
        }
        Ok(())
    }

    /// (u, v) at a point: one stencil, applied to both components.
    ///
    /// ```
    /// use glider_core::world::currents::{AnalyticCurrent, CurrentField};
    /// use glider_core::foundation::grid::{Axes4, GridGeometry, PointsAxis, RegularAxis, SupportPolicy};
    /// use glider_core::foundation::geo::GeoPoint;
    /// let axes = Axes4 {
    ///     time_s: PointsAxis::new("time", vec![0.0, 3600.0]).unwrap(),
    ///     depth_m: PointsAxis::single(0.0),
    ///     geometry: GridGeometry {
    ///         lon: RegularAxis::new("lon", -89.0, 0.5, 3).unwrap(),
    ///         lat: RegularAxis::new("lat", 29.0, 0.5, 3).unwrap(),
    ///     },
    /// };
    /// let c = AnalyticCurrent::Uniform { u_mps: 0.1, v_mps: -0.2 }
    ///     .materialize(axes, SupportPolicy::default())
    ///     .unwrap();
    /// let p = GeoPoint::new(-88.7, 29.3).to_lonlat("p").unwrap();
    /// let [u, v] = c.velocity(p, 10.0, 100.0).unwrap();
    /// assert!((u - 0.1).abs() < 1e-7 && (v + 0.2).abs() < 1e-7);
    /// ```
    #[inline]
    pub fn sample(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<[f64; 2], SampleError> {
        Ok(self
            .axes
            .interpolate(p, depth_m, t_s, self.policy, [&self.u_mps, &self.v_mps])?
            .unwrap_or([0.0, 0.0]))
    }

    /// (u, v) at one position and `N` (depth, time) pairs, the horizontal stencil formed
    /// once: each answer is what [`GriddedCurrent::sample`] gives for its pair.
    #[inline]
    pub fn sample_column<const N: usize>(&self, p: LonLat, at: [(f64, f64); N]) -> [Result<[f64; 2], SampleError>; N] {
        self.axes
            .interpolate_column(p, at, self.policy, [&self.u_mps, &self.v_mps])
            .map(|r| r.map(|v| v.unwrap_or([0.0, 0.0])))
    }

    /// The current frozen at one depth and time, for sampling many positions: the
    /// batch drifter loop prepares this once per RK stage instead of once per particle.
    /// Gives the same values as [`GriddedCurrent::sample`].
    pub fn at(&self, depth_m: f64, t_s: f64) -> Result<CurrentSlice<'_>, SampleError> {
        Ok(CurrentSlice {
            field: self,
            slice: self.axes.slice(depth_m, t_s, self.policy)?,
        })
    }
}

/// A [`GriddedCurrent`] at one depth and time.
#[derive(Debug, Clone, Copy)]
pub struct CurrentSlice<'a> {
    field: &'a GriddedCurrent,
    slice: Option<Slice>,
}

impl CurrentSlice<'_> {
    /// (u, v) at a position.
    #[inline]
    pub fn velocity(&self, p: LonLat) -> Result<[f64; 2], SampleError> {
        let Some(slice) = &self.slice else {
            return Ok([0.0, 0.0]);
        };
        let f = self.field;
        Ok(f.axes
            .interpolate_in(slice, p, f.policy, [&f.u_mps, &f.v_mps])?
            .unwrap_or([0.0, 0.0]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::geo::GeoPoint;
    use crate::foundation::grid::{GridGeometry, PointsAxis, RegularAxis, Support};
    use crate::foundation::provenance::Provenance;
    use crate::world::currents::{CurrentField, CurrentModel, CurrentSpec};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A column of (depth, time) pairs gives each pair's own sample, bit for bit, through
    /// the field and through the model that wraps it; an error where it errs.
    #[test]
    fn a_column_gives_each_pairs_own_sample() {
        let axes = Axes4 {
            time_s: PointsAxis::new("time", vec![0.0, 108_000.0, 216_000.0]).unwrap(),
            depth_m: PointsAxis::new("depth", vec![0.0, 50.0, 150.0]).unwrap(),
            geometry: GridGeometry {
                lon: RegularAxis::new("lon", -88.05, 0.05, 5).unwrap(),
                lat: RegularAxis::new("lat", 29.1, 0.05, 4).unwrap(),
            },
        };
        let n = axes.cells();
        let u = (0..n).map(|k| ((k * 29) % 31) as f32 * 0.01 - 0.15).collect();
        let mut v: Vec<f32> = (0..n).map(|k| ((k * 7) % 17) as f32 * 0.02 - 0.1).collect();
        v[axes.index(1, 1, 1, 1)] = f32::NAN;
        let policy = SupportPolicy {
            time: Support::Clamp,
            depth: Support::Clamp,
            horizontal: Support::Error,
        };
        let field = GriddedCurrent::new(axes, u, v, policy, Provenance::generator("test", &0)).unwrap();
        let model = CurrentModel::new(CurrentSpec::Gridded {
            field: Box::new(field.clone()),
        })
        .unwrap();
        let at = [(0.0, 0.0), (25.0, 54_000.0), (50.0, 108_000.0), (400.0, 300_000.0)];
        for (lon, lat) in [
            (-87.97, 29.17),
            (-88.0, 29.15),
            (-88.05, 29.1),
            (-87.85, 29.25),
            (-87.0, 29.2),
        ] {
            let p = GeoPoint::new(lon, lat).to_lonlat("p").unwrap();
            for column in [field.sample_column(p, at), model.velocity_column(p, at)] {
                for (got, &(z, t)) in column.iter().zip(&at) {
                    let want = field.sample(p, z, t);
                    let bits = |r: &Result<[f64; 2], SampleError>| r.map(|[a, b]| [a.to_bits(), b.to_bits()]);
                    assert_eq!(bits(got), bits(&want), "{lon} {lat} {z} {t}");
                    assert_eq!(bits(&want), bits(&model.velocity(p, z, t)));
                }
            }
        }
    }
}
