//! A gridded current u/v(t, z, lat, lon) with linear interpolation along each axis and
//! a declared policy outside its support (clamp, zero or error per axis group).

use serde::{Deserialize, Serialize};

use crate::geo::LonLat;
use crate::grid::{Axes4, GridError, SampleError, SupportPolicy};
use crate::provenance::Provenance;

/// Eastward and northward current on shared 4D axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GriddedCurrent {
    /// Axes shared by u and v.
    pub axes: Axes4,
    /// Eastward current (m/s) in [`Axes4::index`] order.
    #[serde(with = "crate::grid::f32_values")]
    pub u_mps: Vec<f32>,
    /// Northward current (m/s) in [`Axes4::index`] order.
    #[serde(with = "crate::grid::f32_values")]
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
    /// use glider_core::currents::{AnalyticCurrent, CurrentField};
    /// use glider_core::grid::{Axes4, GridGeometry, PointsAxis, RegularAxis, SupportPolicy};
    /// use glider_core::geo::GeoPoint;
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
        match self.axes.stencil(p, depth_m, t_s, self.policy)? {
            Some(s) => Ok([s.apply(&self.u_mps)?, s.apply(&self.v_mps)?]),
            None => Ok([0.0, 0.0]),
        }
    }
}
