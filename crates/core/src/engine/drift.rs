//! Passive drifters in batch: many particles advected by a current with no through-water
//! velocity, in a flat metric plane (for analytic known answers and comparisons with
//! Parcels' `mesh="flat"`) or on the WGS84 ellipsoid.
//!
//! The batch is structure-of-arrays and the loop allocates nothing per particle or step.
//! Each particle is advanced through all steps before the next (the same arithmetic as
//! time-major order, with better locality).

use crate::currents::CurrentField;
use crate::geo::{LonLat, metres_per_rad};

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

/// Advects every active drifter `steps` steps of `dt_s` from `t0_s`, sampling
/// `velocity(x, y, depth, t)`, which returns `None` where the field has no value.
///
/// ```
/// use glider_core::engine::{advect, Drifters, Planar, Scheme};
/// let mut d = Drifters::new(vec![0.0], vec![0.0], 0.0);
/// advect(&Planar, |_, _, _, _| Some([0.1, 0.05]), &mut d, 0.0, 60.0, 60, Scheme::Rk4);
/// assert!((d.x[0] - 360.0).abs() < 1e-9 && (d.y[0] - 180.0).abs() < 1e-9);
/// ```
pub fn advect<S, F>(space: &S, velocity: F, d: &mut Drifters, t0_s: f64, dt_s: f64, steps: usize, scheme: Scheme)
where
    S: Space,
    F: Fn(f64, f64, f64, f64) -> Option<[f64; 2]>,
{
    let z = d.depth_m;
    let rate = |x: f64, y: f64, t: f64| velocity(x, y, z, t).map(|[u, v]| space.rates(x, y, u, v));
    for i in 0..d.len() {
        if d.status[i] != DrifterStatus::Active {
            continue;
        }
        let (mut x, mut y) = (d.x[i], d.y[i]);
        for k in 0..steps {
            let t = t0_s + k as f64 * dt_s;
            let next = match scheme {
                Scheme::Euler => rate(x, y, t).map(|(a, b)| (x + dt_s * a, y + dt_s * b)),
                Scheme::Rk4 => (|| {
                    let h = 0.5 * dt_s;
                    let k1 = rate(x, y, t)?;
                    let k2 = rate(x + h * k1.0, y + h * k1.1, t + h)?;
                    let k3 = rate(x + h * k2.0, y + h * k2.1, t + h)?;
                    let k4 = rate(x + dt_s * k3.0, y + dt_s * k3.1, t + dt_s)?;
                    Some((
                        x + dt_s / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                        y + dt_s / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
                    ))
                })(),
            };
            match next {
                Some((nx, ny)) => (x, y) = (nx, ny),
                None => {
                    d.status[i] = DrifterStatus::OutOfDomain;
                    break;
                }
            }
        }
        d.x[i] = x;
        d.y[i] = y;
    }
}

/// Adapts a [`CurrentField`] to [`advect`] in the [`Geographic`] space.
pub fn geographic_velocity<C: CurrentField>(c: &C) -> impl Fn(f64, f64, f64, f64) -> Option<[f64; 2]> + '_ {
    move |x, y, z, t| c.velocity(LonLat::new(x, y), z, t).ok()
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
            |x, y, _, _| Some([-omega * y, omega * x]),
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
    fn missing_field_stops_the_drifter() {
        let mut d = Drifters::new(vec![0.0], vec![0.0], 0.0);
        advect(
            &Planar,
            |x, _, _, _| (x < 100.0).then_some([1.0, 0.0]),
            &mut d,
            0.0,
            10.0,
            100,
            Scheme::Euler,
        );
        assert_eq!(d.status[0], DrifterStatus::OutOfDomain);
        assert!((d.x[0] - 100.0).abs() < 1e-9);
    }
}
