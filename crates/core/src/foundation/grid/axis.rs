//! Grid axes: regular (lon/lat) and point-listed (depth levels, forcing times), and the
//! interpolation bracket each gives for a coordinate under a support policy.

use serde::{Deserialize, Serialize};

use super::{AxisName, GridError, SampleError, Support};

/// A regular axis: value(i) = start + i·step for i in 0..len.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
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
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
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
pub(super) fn bracket_fractional(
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

/// The one or two nodes and weights an axis contributes.
#[derive(Debug, Clone, Copy)]
pub(super) struct Corners {
    pub(super) n: usize,
    pub(super) i: [usize; 2],
    pub(super) w: [f64; 2],
}

impl Bracket {
    /// Nodes with non-zero weight: one on a node (or a one-point axis), else two.
    #[inline(always)]
    pub(super) fn corners(self) -> Option<Corners> {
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
