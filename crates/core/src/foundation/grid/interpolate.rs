//! Multilinear interpolation on [`Axes4`]: the time and depth [`Slice`] of a sample, the
//! horizontal stencil at a position, and their product over one or several arrays (u and
//! v of a current, two scalar roles) at one point or at several depths and times of one
//! position ([`Axes4::interpolate_column`]).

use super::axis::Corners;
use super::{Axes4, AxisName, SampleError, SupportPolicy};
use crate::foundation::geo::{LonLat, deg_from_rad};

impl Axes4 {
    /// The time and depth part of an interpolation: up to four (time, depth) levels with
    /// their weights, shared by every horizontal position sampled at that time and depth.
    /// `Ok(None)` where a [`super::Support::Zero`] axis is left.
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
    /// `Ok(None)` outside the grid under [`super::Support::Zero`].
    #[inline]
    pub(crate) fn interpolate_in<const K: usize>(
        &self,
        slice: &Slice,
        p: LonLat,
        policy: SupportPolicy,
        arrays: [&[f32]; K],
    ) -> Result<Option<[f64; K]>, SampleError> {
        let stencil = self.stencil(p, policy)?;
        self.apply(slice, &stencil, arrays)
    }

    /// The horizontal part of an interpolation at `p`: its corners and weights, the same
    /// at every depth and time.
    #[inline]
    fn stencil(&self, p: LonLat, policy: SupportPolicy) -> Result<Stencil, SampleError> {
        let g = &self.geometry;
        let sy = g.lon.len;
        let fx = g.lon.fractional_index(deg_from_rad(p.lon_rad));
        let fy = g.lat.fractional_index(deg_from_rad(p.lat_rad));
        // Strictly inside a cell, the common case: no policy, clamping or edge corners
        // apply, so the four corners are taken directly. The weights and the sum are
        // formed exactly as the general path below forms them.
        if fx > 0.0 && fx < (g.lon.len - 1) as f64 && fy > 0.0 && fy < (g.lat.len - 1) as f64 {
            let (i, j) = (fx as usize, fy as usize);
            let (wx, wy) = (fx - i as f64, fy - j as f64);
            if wx > 0.0 && wy > 0.0 {
                let (w00, w01) = ((1.0 - wy) * (1.0 - wx), (1.0 - wy) * wx);
                let (w10, w11) = (wy * (1.0 - wx), wy * wx);
                return Ok(Stencil::Four {
                    r0: j * sy + i,
                    r1: (j + 1) * sy + i,
                    w: [w00, w01, w10, w11],
                });
            }
        }
        let by = g
            .lat
            .bracket(deg_from_rad(p.lat_rad), policy.horizontal, AxisName::Lat)?;
        let bx = g
            .lon
            .bracket(deg_from_rad(p.lon_rad), policy.horizontal, AxisName::Lon)?;
        let (Some(y), Some(x)) = (by.corners(), bx.corners()) else {
            return Ok(Stencil::Zero);
        };
        if y.n == 2 && x.n == 2 {
            let w = [y.w[0] * x.w[0], y.w[0] * x.w[1], y.w[1] * x.w[0], y.w[1] * x.w[1]];
            return Ok(Stencil::Four {
                r0: y.i[0] * sy + x.i[0],
                r1: y.i[1] * sy + x.i[0],
                w,
            });
        }
        Ok(Stencil::General { y, x })
    }

    /// A [`Stencil`] applied within a [`Slice`] to `K` arrays.
    #[inline]
    fn apply<const K: usize>(
        &self,
        slice: &Slice,
        stencil: &Stencil,
        arrays: [&[f32]; K],
    ) -> Result<Option<[f64; K]>, SampleError> {
        let (y, x) = match *stencil {
            Stencil::Zero => return Ok(None),
            Stencil::Four { r0, r1, w } => return Self::four_corners(slice, r0, r1, w, arrays).map(Some),
            Stencil::General { y, x } => (y, x),
        };
        let sy = self.geometry.lon.len;
        let mut acc = [0.0; K];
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

    /// [`Axes4::interpolate`] at one position and `N` (depth, time) pairs, the horizontal
    /// stencil formed once, when the first pair inside the time and depth support needs
    /// it: each answer is the one `interpolate` gives for its pair.
    #[inline]
    pub(crate) fn interpolate_column<const K: usize, const N: usize>(
        &self,
        p: LonLat,
        at: [(f64, f64); N],
        policy: SupportPolicy,
        arrays: [&[f32]; K],
    ) -> [Result<Option<[f64; K]>, SampleError>; N] {
        let mut stencil = None;
        at.map(|(depth_m, t_s)| {
            let Some(slice) = self.slice(depth_m, t_s, policy)? else {
                return Ok(None);
            };
            let stencil = stencil.get_or_insert_with(|| self.stencil(p, policy));
            self.apply(&slice, &(*stencil)?, arrays)
        })
    }

    /// Sum over the slice's levels of the four corners at flat offsets `r0`, `r0 + 1`,
    /// `r1`, `r1 + 1` within each level, with weights `w`.
    #[inline(always)]
    fn four_corners<const K: usize>(
        slice: &Slice,
        r0: usize,
        r1: usize,
        w: [f64; 4],
        arrays: [&[f32]; K],
    ) -> Result<[f64; K], SampleError> {
        let mut acc = [0.0; K];
        for a in 0..slice.n {
            let (b0, b1) = (slice.base[a] + r0, slice.base[a] + r1);
            for (acc, v) in acc.iter_mut().zip(arrays) {
                let level = w[0] * f64::from(v[b0])
                    + w[1] * f64::from(v[b0 + 1])
                    + w[2] * f64::from(v[b1])
                    + w[3] * f64::from(v[b1 + 1]);
                *acc += slice.w[a] * level;
            }
        }
        if acc.iter().all(|v| v.is_finite()) {
            Ok(acc)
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

/// The horizontal corners and weights of an interpolation at one position.
#[derive(Debug, Clone, Copy)]
enum Stencil {
    /// Four corners: offsets `r0`, `r0 + 1`, `r1`, `r1 + 1` within a level.
    Four { r0: usize, r1: usize, w: [f64; 4] },
    /// One or two nodes on each axis (on a node, at an edge, a one-point axis).
    General { y: Corners, x: Corners },
    /// Outside the grid under [`super::Support::Zero`].
    Zero,
}

/// Time and depth levels and weights of an interpolation (at most 2 × 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice {
    n: usize,
    base: [usize; 4],
    w: [f64; 4],
}
