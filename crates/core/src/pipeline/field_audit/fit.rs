//! Fitting the kinematic glider's through-water speed to a deployment, on its earlier half
//! only, so that the later half scores a vehicle it never saw: the audit's held-out rule.
//!
//! The fit minimises the mean endpoint error of the fit segments under one hypothesis by
//! golden-section search on [`SPEED_RANGE_MPS`] (the error is close to unimodal in speed:
//! too slow and too fast both miss along track).

use super::{AuditError, Forcing, Ground, Segment, Vehicle, replay};
use crate::vehicle::engine::VehicleStatus;
use crate::vehicle::flight::vehicle::FlightTier;

/// Fewest fit segments a speed is fitted on; with fewer, the hypothesis has no fitted variant.
pub const MIN_FIT_SEGMENTS: usize = 3;
/// Speeds searched (m/s).
pub const SPEED_RANGE_MPS: (f64, f64) = (0.05, 1.0);
/// Golden-section iterations (the bracket shrinks to about 1e-5 m/s).
const ITERATIONS: usize = 24;

/// Which segments fit and which score: the earlier `n / 2` (by time) fit, the rest score.
///
/// ```
/// use glider_core::pipeline::field_audit::fit::fit_count;
/// assert_eq!((fit_count(1), fit_count(6), fit_count(7)), (0, 3, 3));
/// ```
pub fn fit_count(segments: usize) -> usize {
    segments / 2
}

/// The kinematic speed that minimises the mean error over `fit` (each with the forcing
/// the hypothesis gives it; segments it gives none are left out, and so is a replay that
/// leaves a file's support). `None` with fewer than [`MIN_FIT_SEGMENTS`] left.
pub fn fit_speed<'a>(
    fit: &[&Segment],
    ground: &Ground,
    forcing: impl Fn(&Segment) -> Option<Forcing<'a>>,
) -> Result<Option<f64>, AuditError> {
    let used: Vec<(&Segment, Forcing<'a>)> = fit.iter().filter_map(|s| Some((*s, forcing(s)?))).collect();
    if used.len() < MIN_FIT_SEGMENTS {
        return Ok(None);
    }
    let cost = |u: f64| -> Result<f64, AuditError> {
        let v = Vehicle {
            tier: FlightTier::Kinematic,
            speed_mps: Some(u),
        };
        let (mut total, mut n) = (0.0, 0usize);
        for (s, f) in &used {
            let r = replay(s, ground, *f, v)?;
            if r.status != VehicleStatus::OutOfDomain {
                total += r.error_m;
                n += 1;
            }
        }
        Ok(if n == 0 { f64::INFINITY } else { total / n as f64 })
    };
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = SPEED_RANGE_MPS;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (cost(c)?, cost(d)?);
    for _ in 0..ITERATIONS {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = cost(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = cost(d)?;
        }
    }
    Ok(Some(if fc <= fd { c } else { d }))
}
