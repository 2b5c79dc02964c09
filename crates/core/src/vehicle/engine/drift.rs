//! Passive drifters in batch: many particles advected by a current with no through-water
//! velocity, in a flat metric plane (for analytic known answers and comparisons with
//! Parcels' `mesh="flat"`) or on the WGS84 ellipsoid.
//!
//! The batch is structure-of-arrays and advances time-major: at each RK stage the flow
//! is frozen once at the stage's depth and time ([`BatchFlow::at`]) and every particle
//! samples that frozen flow, so time and depth interpolation weights are computed once
//! per stage, not once per particle. Stage buffers are allocated once per call; nothing
//! is allocated per particle or per step. The arithmetic per particle is the same as a
//! particle-by-particle RK4.

use crate::foundation::geo::{LonLat, metres_per_rad};
use crate::world::currents::{CurrentField, CurrentSlice, GriddedCurrent};

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Forward Euler (first order).
    Euler,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
}

/// Maps a velocity in m/s to coordinate rates in a coordinate space.
pub trait Space {
    /// d(x, y)/dt at (x, y) for velocity (u east, v north).
    fn rates(&self, x: f64, y: f64, u: f64, v: f64) -> (f64, f64);
}

/// A flat plane in metres: x east, y north.
#[derive(Debug, Clone, Copy, Default)]
pub struct Planar;

impl Space for Planar {
    #[inline]
    fn rates(&self, _x: f64, _y: f64, u: f64, v: f64) -> (f64, f64) {
        (u, v)
    }
}

/// The WGS84 ellipsoid: x = longitude, y = latitude, both radians.
#[derive(Debug, Clone, Copy, Default)]
pub struct Geographic;

impl Space for Geographic {
    #[inline]
    fn rates(&self, _x: f64, y: f64, u: f64, v: f64) -> (f64, f64) {
        let (e, n) = metres_per_rad(y);
        (u / e, v / n)
    }
}

/// A flow frozen at one depth and time.
pub trait Sampler {
    /// (u, v) in m/s at (x, y), or `None` where the flow has no value.
    fn sample(&self, x: f64, y: f64) -> Option<[f64; 2]>;
}

/// A flow that can be frozen at a depth and time for a batch of particles.
pub trait BatchFlow {
    /// The frozen flow.
    type At<'a>: Sampler
    where
        Self: 'a;
    /// Freezes the flow at `depth_m` and `t_s`; `None` if it has no value at that time.
    fn at(&self, depth_m: f64, t_s: f64) -> Option<Self::At<'_>>;
}

/// Any `Fn(x, y, depth_m, t_s) -> Option<[u, v]>` as a batch flow (analytic fields).
#[derive(Debug, Clone, Copy)]
pub struct FnFlow<F>(pub F);

/// [`FnFlow`] at one depth and time.
#[derive(Debug, Clone, Copy)]
pub struct FnAt<'a, F> {
    f: &'a F,
    depth_m: f64,
    t_s: f64,
}

impl<F: Fn(f64, f64, f64, f64) -> Option<[f64; 2]>> Sampler for FnAt<'_, F> {
    #[inline]
    fn sample(&self, x: f64, y: f64) -> Option<[f64; 2]> {
        (self.f)(x, y, self.depth_m, self.t_s)
    }
}

impl<F: Fn(f64, f64, f64, f64) -> Option<[f64; 2]>> BatchFlow for FnFlow<F> {
    type At<'a>
        = FnAt<'a, F>
    where
        Self: 'a;
    #[inline]
    fn at(&self, depth_m: f64, t_s: f64) -> Option<Self::At<'_>> {
        Some(FnAt {
            f: &self.0,
            depth_m,
            t_s,
        })
    }
}

impl Sampler for CurrentSlice<'_> {
    #[inline]
    fn sample(&self, x: f64, y: f64) -> Option<[f64; 2]> {
        self.velocity(LonLat::new(x, y)).ok()
    }
}

/// A gridded current in the [`Geographic`] space (x, y = longitude, latitude radians).
impl BatchFlow for GriddedCurrent {
    type At<'a> = CurrentSlice<'a>;
    #[inline]
    fn at(&self, depth_m: f64, t_s: f64) -> Option<Self::At<'_>> {
        GriddedCurrent::at(self, depth_m, t_s).ok()
    }
}

/// Adapts any [`CurrentField`] to a [`FnFlow`] in the [`Geographic`] space.
pub fn geographic_velocity<C: CurrentField>(c: &C) -> FnFlow<impl Fn(f64, f64, f64, f64) -> Option<[f64; 2]> + '_> {
    FnFlow(move |x, y, z, t| c.velocity(LonLat::new(x, y), z, t).ok())
}

/// Status of one drifter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrifterStatus {
    /// Still being advected.
    Active,
    /// The field had no value at a sample point; the drifter stopped there.
    OutOfDomain,
}

/// A batch of drifters at one depth.
#[derive(Debug, Clone, PartialEq)]
pub struct Drifters {
    /// x coordinates (metres for [`Planar`], longitude radians for [`Geographic`]).
    pub x: Vec<f64>,
    /// y coordinates (metres or latitude radians).
    pub y: Vec<f64>,
    /// Status per drifter.
    pub status: Vec<DrifterStatus>,
    /// Depth of the batch (m).
    pub depth_m: f64,
}

impl Drifters {
    /// A batch at the given coordinates, all active.
    pub fn new(x: Vec<f64>, y: Vec<f64>, depth_m: f64) -> Self {
        let n = x.len().min(y.len());
        Self {
            x,
            y,
            status: vec![DrifterStatus::Active; n],
            depth_m,
        }
    }

    /// Number of drifters.
    pub fn len(&self) -> usize {
        self.status.len()
    }

    /// Whether the batch is empty.
    pub fn is_empty(&self) -> bool {
        self.status.is_empty()
    }
}

/// Evaluates rates for every active drifter at positions `x + h·k`, writing `out`;
/// drifters where the flow has no value stop.
fn stage<S: Space, A: Sampler>(
    space: &S,
    at: Option<A>,
    d: &mut Drifters,
    h: f64,
    k: (&[f64], &[f64]),
    out: (&mut [f64], &mut [f64]),
) {
    let Some(at) = at else {
        d.status.iter_mut().for_each(|s| *s = DrifterStatus::OutOfDomain);
        return;
    };
    for i in 0..d.status.len() {
        if d.status[i] != DrifterStatus::Active {
            continue;
        }
        let (x, y) = (d.x[i] + h * k.0[i], d.y[i] + h * k.1[i]);
        match at.sample(x, y) {
            Some([u, v]) => (out.0[i], out.1[i]) = space.rates(x, y, u, v),
            None => d.status[i] = DrifterStatus::OutOfDomain,
        }
    }
}

/// Advects every active drifter `steps` steps of `dt_s` from `t0_s` through `flow`.
///
/// ```
/// use glider_core::vehicle::engine::{advect, Drifters, FnFlow, Planar, Scheme};
/// let mut d = Drifters::new(vec![0.0], vec![0.0], 0.0);
/// advect(&Planar, &FnFlow(|_, _, _, _| Some([0.1, 0.05])), &mut d, 0.0, 60.0, 60, Scheme::Rk4);
/// assert!((d.x[0] - 360.0).abs() < 1e-9 && (d.y[0] - 180.0).abs() < 1e-9);
/// ```
pub fn advect<S: Space, F: BatchFlow>(
    space: &S,
    flow: &F,
    d: &mut Drifters,
    t0_s: f64,
    dt_s: f64,
    steps: usize,
    scheme: Scheme,
) {
    let n = d.len();
    let zero = vec![0.0; n];
    let (mut k1x, mut k1y) = (vec![0.0; n], vec![0.0; n]);
    let (mut k2x, mut k2y, mut k3x, mut k3y, mut k4x, mut k4y) = match scheme {
        Scheme::Euler => Default::default(),
        Scheme::Rk4 => (
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
        ),
    };
    let z = d.depth_m;
    let h = 0.5 * dt_s;
    for k in 0..steps {
        let t = t0_s + k as f64 * dt_s;
        stage(space, flow.at(z, t), d, 0.0, (&zero, &zero), (&mut k1x, &mut k1y));
        if scheme == Scheme::Rk4 {
            stage(space, flow.at(z, t + h), d, h, (&k1x, &k1y), (&mut k2x, &mut k2y));
            stage(space, flow.at(z, t + h), d, h, (&k2x, &k2y), (&mut k3x, &mut k3y));
            stage(space, flow.at(z, t + dt_s), d, dt_s, (&k3x, &k3y), (&mut k4x, &mut k4y));
        }
        for i in 0..n {
            if d.status[i] != DrifterStatus::Active {
                continue;
            }
            match scheme {
                Scheme::Euler => {
                    d.x[i] += dt_s * k1x[i];
                    d.y[i] += dt_s * k1y[i];
                }
                Scheme::Rk4 => {
                    d.x[i] += dt_s / 6.0 * (k1x[i] + 2.0 * k2x[i] + 2.0 * k3x[i] + k4x[i]);
                    d.y[i] += dt_s / 6.0 * (k1y[i] + 2.0 * k2y[i] + 2.0 * k3y[i] + k4y[i]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn solid_body_rotation_returns_home_after_one_period() {
        let omega = 2.0 * core::f64::consts::PI / 86_400.0;
        let mut d = Drifters::new(vec![10_000.0, 0.0], vec![0.0, 5_000.0], 0.0);
        advect(
            &Planar,
            &FnFlow(|x, y, _, _| Some([-omega * y, omega * x])),
            &mut d,
            0.0,
            300.0,
            288,
            Scheme::Rk4,
        );
        assert!(
            (d.x[0] - 10_000.0).abs() < 1e-3 && d.y[0].abs() < 1e-3,
            "{} {}",
            d.x[0],
            d.y[0]
        );
        assert!(d.x[1].abs() < 1e-3 && (d.y[1] - 5_000.0).abs() < 1e-3);
    }

    #[test]
    fn missing_field_stops_the_drifter_where_it_was() {
        let mut d = Drifters::new(vec![0.0, -1000.0], vec![0.0, 0.0], 0.0);
        advect(
            &Planar,
            &FnFlow(|x, _, _, _| (x < 100.0).then_some([1.0, 0.0])),
            &mut d,
            0.0,
            10.0,
            100,
            Scheme::Euler,
        );
        assert_eq!(d.status[0], DrifterStatus::OutOfDomain);
        assert!((d.x[0] - 100.0).abs() < 1e-9);
        // The other drifter keeps going until it too reaches the edge.
        assert_eq!(d.status[1], DrifterStatus::Active);
        assert!((d.x[1] - 0.0).abs() < 1e-9);
    }
}
