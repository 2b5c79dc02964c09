//! Dormand–Prince 5(4) with scipy's step control and dense output, step for step as
//! `scipy.integrate.solve_ivp(method="RK45", t_eval=…, first_step=…)` (scipy 1.17):
//! the same tableau, the RMS error norm of `err / (atol + max(|y|, |y_new|) rtol)`, the
//! controller (safety 0.9, factors in [0.2, 10], no growth right after a rejection),
//! steps clipped at the end of the span, and the quartic dense output evaluated at every
//! requested time passed by an accepted step.
//!
//! Written here rather than taken from an ODE crate because gliderflight's default
//! answers are only about 1 % accurate (rtol 1e-3) and matching them needs scipy's exact
//! step sequence, not just a good integrator. With tight tolerances it is simply an
//! accurate integrator.
//!
//! scipy forms its stage sums, error estimate and dense output with `numpy.dot`, which
//! calls OpenBLAS; a last-bit difference there changes the step-size factor, and over a
//! thousand steps one accept/reject decision flips and the answers part by 1e-4. So the
//! sums below reproduce the summation order and fused multiply-adds of the OpenBLAS
//! 0.3.31 Haswell kernels numpy wheels ship for these shapes (found by matching numpy on
//! random inputs: `dgemv_n` with 3 rows, `dgemm` 3×7·7×4, `dgemv_t` 4×3, `ddot` of 3),
//! with an exactly rounded `fma` ([`ddmath::fma`](super::ddmath::fma)) so that wasm gives the
//! same bits.

use super::FlightError;

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.;
const STAGES: usize = 6;

const C: [f64; STAGES] = [0., 1. / 5., 3. / 10., 4. / 5., 8. / 9., 1.];
const A: [[f64; 5]; STAGES] = [
    [0., 0., 0., 0., 0.],
    [1. / 5., 0., 0., 0., 0.],
    [3. / 40., 9. / 40., 0., 0., 0.],
    [44. / 45., -56. / 15., 32. / 9., 0., 0.],
    [19372. / 6561., -25360. / 2187., 64448. / 6561., -212. / 729., 0.],
    [9017. / 3168., -355. / 33., 46732. / 5247., 49. / 176., -5103. / 18656.],
];
const B: [f64; STAGES] = [35. / 384., 0., 500. / 1113., 125. / 192., -2187. / 6784., 11. / 84.];
const E: [f64; STAGES + 1] = [
    -71. / 57600.,
    0.,
    71. / 16695.,
    -71. / 1920.,
    17253. / 339200.,
    -22. / 525.,
    1. / 40.,
];
const P: [[f64; 4]; STAGES + 1] = [
    [
        1.,
        -8048581381. / 2820520608.,
        8663915743. / 2820520608.,
        -12715105075. / 11282082432.,
    ],
    [0., 0., 0., 0.],
    [
        0.,
        131558114200. / 32700410799.,
        -68118460800. / 10900136933.,
        87487479700. / 32700410799.,
    ],
    [
        0.,
        -1754552775. / 470086768.,
        14199869525. / 1410260304.,
        -10690763975. / 1880347072.,
    ],
    [
        0.,
        127303824393. / 49829197408.,
        -318862633887. / 49829197408.,
        701980252875. / 199316789632.,
    ],
    [
        0.,
        -282668133. / 205662961.,
        2019193451. / 616988883.,
        -1453857185. / 822651844.,
    ],
    [
        0.,
        40617522. / 29380423.,
        -110615467. / 29380423.,
        69997945. / 29380423.,
    ],
];

/// Tolerances and first step of an integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// First step (s).
    pub first_step: f64,
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Integrates `dy/dt = f(t, y)` from `y0` at `t_eval[0]` to `t_eval[last]` and returns
/// `y` at every time in `t_eval` (strictly increasing).
///
/// ```
/// use glider_core::vehicle::flight::rk45::{integrate, Tolerances};
/// // dy/dt = -y: y(t) = exp(-t).
/// let t: Vec<f64> = (0..=10).map(|i| i as f64 * 0.5).collect();
/// let tol = Tolerances { rtol: 1e-10, atol: 1e-12, first_step: 0.01 };
/// let (ys, _) = integrate(|_, y: &[f64; 1]| [-y[0]], [1.0], &t, tol).unwrap();
/// assert!((ys[10][0] - (-5f64).exp()).abs() < 1e-10);
/// ```
pub fn integrate<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
    y0: [f64; N],
    t_eval: &[f64],
    tol: Tolerances,
) -> Result<(Vec<[f64; N]>, Stats), FlightError> {
    let mut stats = Stats::default();
    let Some((&t0, &t_bound)) = t_eval.first().zip(t_eval.last()) else {
        return Ok((Vec::new(), stats));
    };
    let mut out = Vec::with_capacity(t_eval.len());
    let mut t = t0;
    let mut y = y0;
    let mut fy = f(t, &y);
    stats.evaluations += 1;
    let mut h_abs = tol.first_step.min(t_bound - t0);
    let mut next_eval = 0;
    let mut k = [[0.; N]; STAGES + 1];
    if t == t_bound {
        out.resize(t_eval.len(), y);
        return Ok((out, stats));
    }
    let sqrt_n = libm::sqrt(N as f64);
    while t < t_bound {
        let min_step = 10. * (next_up(t) - t).abs();
        if h_abs < min_step {
            h_abs = min_step;
        }
        let mut rejected = false;
        let (t_new, y_new, f_new, h) = loop {
            if h_abs < min_step {
                return Err(FlightError::StepTooSmall { t_s: t });
            }
            let mut t_new = t + h_abs;
            if t_new - t_bound > 0. {
                t_new = t_bound;
            }
            let h = t_new - t;
            h_abs = h.abs();
            k[0] = fy;
            for s in 1..STAGES {
                let mut ys = y;
                for (i, yi) in ys.iter_mut().enumerate() {
                    *yi += gemv_n_row(&k[..s], i, &A[s][..s]) * h;
                }
                k[s] = f(t + C[s] * h, &ys);
            }
            let mut y_new = y;
            for (i, yi) in y_new.iter_mut().enumerate() {
                *yi += h * gemv_n_row(&k[..STAGES], i, &B);
            }
            let f_new = f(t + h, &y_new);
            k[STAGES] = f_new;
            stats.evaluations += STAGES;
            let mut sum_sq = 0.;
            for i in 0..N {
                let scale = tol.atol + y[i].abs().max(y_new[i].abs()) * tol.rtol;
                let e = gemv_n_row(&k, i, &E) * h / scale;
                sum_sq = super::ddmath::fma(e, e, sum_sq);
            }
            let error_norm = libm::sqrt(sum_sq) / sqrt_n;
            if error_norm < 1. {
                let mut factor = if error_norm == 0. {
                    MAX_FACTOR
                } else {
                    MAX_FACTOR.min(SAFETY * super::ddmath::pow_neg_fifth(error_norm))
                };
                if rejected {
                    factor = factor.min(1.);
                }
                h_abs *= factor;
                stats.accepted += 1;
                break (t_new, y_new, f_new, h);
            }
            h_abs *= MIN_FACTOR.max(SAFETY * super::ddmath::pow_neg_fifth(error_norm));
            rejected = true;
            stats.rejected += 1;
        };
        // Dense output on [t, t_new]: y_old + h Q p(x), Q = Kᵀ P, p = (x, x², x³, x⁴).
        let end = next_eval + t_eval[next_eval..].partition_point(|&te| te <= t_new);
        if end > next_eval {
            let mut q = [[0.; 4]; N];
            for (i, qi) in q.iter_mut().enumerate() {
                for (c, qic) in qi.iter_mut().enumerate() {
                    let mut dot = 0.;
                    for j in 0..=STAGES {
                        dot = super::ddmath::fma(k[j][i], P[j][c], dot);
                    }
                    *qic = dot;
                }
            }
            for &te in &t_eval[next_eval..end] {
                let x = (te - t) / h;
                let p = [x, x * x, x * x * x, x * x * x * x];
                let mut ye = [0.; N];
                for i in 0..N {
                    let dot = (q[i][0] * p[0] + q[i][2] * p[2]) + (q[i][1] * p[1] + q[i][3] * p[3]);
                    ye[i] = h * dot + y[i];
                }
                out.push(ye);
            }
            next_eval = end;
        }
        t = t_new;
        y = y_new;
        fy = f_new;
    }
    Ok((out, stats))
}

/// Row `i` of `Kᵀ a` as OpenBLAS's `dgemv_n` forms it for a 3-row column-major matrix:
/// pairs of columns fused (`fma(k_j, a_j, k_{j+1} a_{j+1})`) in blocks of four, then the
/// remaining columns one fused step each.
fn gemv_n_row<const N: usize>(k: &[[f64; N]], i: usize, a: &[f64]) -> f64 {
    let n = a.len().min(k.len());
    let mut t = 0.;
    let mut j = 0;
    while j + 4 <= n {
        t += super::ddmath::fma(k[j][i], a[j], k[j + 1][i] * a[j + 1]);
        t += super::ddmath::fma(k[j + 2][i], a[j + 2], k[j + 3][i] * a[j + 3]);
        j += 4;
    }
    while j < n {
        t = super::ddmath::fma(k[j][i], a[j], t);
        j += 1;
    }
    t
}

/// The next representable f64 above `x` (`numpy.nextafter(x, inf)`).
fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0. {
        return f64::from_bits(1);
    }
    let bits = x.to_bits();
    f64::from_bits(if x > 0. { bits + 1 } else { bits - 1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_matches_the_closed_form() {
        let t: Vec<f64> = (0..=40).map(|i| i as f64 * 0.25).collect();
        let tol = Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
            first_step: 0.01,
        };
        let (ys, stats) = integrate(|_, y: &[f64; 2]| [y[1], -y[0]], [0., 1.], &t, tol).unwrap();
        for (ti, yi) in t.iter().zip(&ys) {
            assert!(
                (yi[0] - libm::sin(*ti)).abs() < 1e-9,
                "t {ti}: {} vs {}",
                yi[0],
                libm::sin(*ti)
            );
        }
        assert!(stats.accepted > 10);
    }

    #[test]
    fn loose_tolerance_rejects_then_recovers() {
        // A sharp exponential forces rejections at scipy's default tolerances.
        let t = [0., 1., 2.];
        let tol = Tolerances {
            rtol: 1e-3,
            atol: 1e-6,
            first_step: 1.0,
        };
        let (ys, stats) = integrate(|_, y: &[f64; 1]| [-50. * (y[0] - 1.)], [0.], &t, tol).unwrap();
        assert!(stats.rejected > 0);
        assert!((ys[2][0] - 1.).abs() < 1e-3);
    }

    #[test]
    fn next_up_is_one_ulp() {
        assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
        assert!(next_up(-1.0) > -1.0);
    }
}
