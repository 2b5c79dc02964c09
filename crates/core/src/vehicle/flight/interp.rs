//! The three numpy/scipy helpers the flight model's answers depend on, written out with
//! their exact arithmetic so that parity with gliderflight holds to round-off:
//! `numpy.gradient` (second-order centred, first-order at the ends), `numpy.interp`
//! (the steady model's angle-of-attack table) and `scipy.interpolate.interp1d(...,
//! fill_value="extrapolate")` (the dynamic model's forcing between samples), which picks
//! its interval with `searchsorted(side="left")` and so differs from `numpy.interp` in the
//! last bit at the nodes.

/// `numpy.gradient(f)` with unit spacing.
///
/// ```
/// let g = glider_core::vehicle::flight::interp::gradient(&[0., 1., 4., 9.]);
/// assert_eq!(g, vec![1., 2., 4., 5.]);
/// ```
pub fn gradient(f: &[f64]) -> Vec<f64> {
    let n = f.len();
    match n {
        0 => Vec::new(),
        1 => vec![0.],
        _ => {
            let mut out = vec![0.; n];
            out[0] = f[1] - f[0];
            out[n - 1] = f[n - 1] - f[n - 2];
            for i in 1..n - 1 {
                out[i] = (f[i + 1] - f[i - 1]) / 2.;
            }
            out
        }
    }
}

/// `numpy.interp(x, xp, fp)` for `x` inside `[xp[0], xp[last]]` (`xp` increasing).
///
/// ```
/// let y = glider_core::vehicle::flight::interp::np_interp(1.5, &[0., 1., 2.], &[0., 10., 30.]);
/// assert_eq!(y, 20.);
/// ```
pub fn np_interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    // Largest j with xp[j] <= x, by bisection.
    let guess = xp.partition_point(|&v| v <= x).saturating_sub(1);
    np_interp_from(x, xp, fp, guess)
}

/// [`np_interp`] with a guess of the interval (an index near the largest `j` with
/// `xp[j] <= x`), corrected by walking: the same answer, without the binary search.
pub fn np_interp_from(x: f64, xp: &[f64], fp: &[f64], guess: usize) -> f64 {
    let n = xp.len();
    if x >= xp[n - 1] {
        return fp[n - 1];
    }
    if x <= xp[0] {
        return fp[0];
    }
    let mut j = guess.min(n - 2);
    while xp[j] > x {
        j -= 1;
    }
    while xp[j + 1] <= x {
        j += 1;
    }
    if x == xp[j] {
        return fp[j];
    }
    let slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
    slope * (x - xp[j]) + fp[j]
}

/// Linear interpolation with extrapolation over a shared abscissa, as
/// `scipy.interpolate.interp1d(x, y, fill_value="extrapolate")`.
#[derive(Debug, Clone, Copy)]
pub struct Interval {
    lo: usize,
    /// `x - x[lo]`.
    dx: f64,
}

impl Interval {
    /// Locates `x` in `xs` as scipy does: `i = clip(searchsorted(xs, x, "left"), 1, n-1)`.
    pub fn locate(xs: &[f64], x: f64) -> Self {
        let n = xs.len();
        let i = xs.partition_point(|&v| v < x).clamp(1, n - 1);
        Self {
            lo: i - 1,
            dx: x - xs[i - 1],
        }
    }

    /// The interpolated value of column `ys` (same length as the abscissa `xs`).
    pub fn eval(&self, xs: &[f64], ys: &[f64]) -> f64 {
        let (lo, hi) = (self.lo, self.lo + 1);
        let slope = (ys[hi] - ys[lo]) / (xs[hi] - xs[lo]);
        slope * self.dx + ys[lo]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interp1d_extrapolates_linearly_beyond_both_ends() {
        let xs = [0., 2., 4.];
        let ys = [1., 5., 6.];
        assert_eq!(Interval::locate(&xs, -1.).eval(&xs, &ys), -1.);
        assert_eq!(Interval::locate(&xs, 5.).eval(&xs, &ys), 6.5);
        assert_eq!(Interval::locate(&xs, 2.).eval(&xs, &ys), 5.);
        assert_eq!(Interval::locate(&xs, 3.).eval(&xs, &ys), 5.5);
    }

    #[test]
    fn np_interp_clamps_and_hits_nodes_exactly() {
        let xp = [0.1, 0.2, 0.7];
        let fp = [3., 1., 2.];
        assert_eq!(np_interp(0.2, &xp, &fp), 1.);
        assert_eq!(np_interp(0.7, &xp, &fp), 2.);
        assert_eq!(np_interp(0.0, &xp, &fp), 3.);
        assert!((np_interp(0.45, &xp, &fp) - 1.5).abs() < 1e-15);
    }

    #[test]
    fn np_interp_from_any_guess_equals_np_interp() {
        let xp: Vec<f64> = (0..10).map(|i| 0.1 * i as f64 + 0.01 * (i * i) as f64).collect();
        let fp: Vec<f64> = xp.iter().map(|x| libm::sin(*x)).collect();
        for k in 0..200 {
            let x = -0.1 + k as f64 * 0.011;
            for guess in [0, 3, 8, 20] {
                assert_eq!(
                    np_interp_from(x, &xp, &fp, guess).to_bits(),
                    np_interp(x, &xp, &fp).to_bits(),
                    "{x} {guess}"
                );
            }
        }
    }

    #[test]
    fn gradient_of_a_line_is_its_slope() {
        let t: Vec<f64> = (0..6).map(|i| 4. * i as f64).collect();
        assert!(gradient(&t).iter().all(|&g| g == 4.));
    }
}
