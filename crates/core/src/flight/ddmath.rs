//! `pow` for the integrator's step controller, evaluated in double-double arithmetic so
//! that its result is the correctly rounded one.
//!
//! scipy's step-size factor is `0.9 · err^(-0.2)` computed by the platform's `pow`
//! (glibc's, accurate to about 2⁻⁶⁴ before rounding). `libm::pow` (FreeBSD's) is
//! accurate to one unit in the last place and differs from it in the last bits often
//! enough to shift the step sequence; evaluating `exp(y · ln x)` to about 2⁻¹⁰⁰ and
//! rounding once gives the correctly rounded value, which is glibc's value in all but
//! the rarest cases, on every target (wasm included). Nothing here is general-purpose:
//! `x` must be positive and finite, `y · ln x` moderate.

/// A double-double number `hi + lo`, `|lo| ≤ ulp(hi)/2`.
#[derive(Debug, Clone, Copy)]
struct Dd {
    hi: f64,
    lo: f64,
}

const LN2: Dd = Dd {
    hi: core::f64::consts::LN_2,
    lo: 2.319_046_813_846_299_6e-17,
};

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd { hi: s, lo: b - (s - a) }
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd {
        hi: p,
        lo: libm::fma(a, b, -p),
    }
}

impl Dd {
    fn from(x: f64) -> Self {
        Self { hi: x, lo: 0. }
    }

    fn add(self, o: Self) -> Self {
        let s = two_sum(self.hi, o.hi);
        let t = two_sum(self.lo, o.lo);
        let v = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(v.hi, v.lo + t.lo)
    }

    fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    fn mul(self, o: Self) -> Self {
        let p = two_prod(self.hi, o.hi);
        quick_two_sum(p.hi, p.lo + (self.hi * o.lo + self.lo * o.hi))
    }

    fn mul_f(self, b: f64) -> Self {
        let p = two_prod(self.hi, b);
        quick_two_sum(p.hi, p.lo + self.lo * b)
    }

    fn div(self, o: Self) -> Self {
        let q1 = self.hi / o.hi;
        let r = self.add(o.mul_f(q1).neg());
        let q2 = r.hi / o.hi;
        let r = r.add(o.mul_f(q2).neg());
        let q3 = r.hi / o.hi;
        quick_two_sum(q1, q2).add(Self::from(q3))
    }
}

/// ln x for finite x > 0: x = 2ᵏ m with m in [√½, √2), ln m = 2 atanh((m−1)/(m+1)).
fn ln(x: f64) -> Dd {
    let (mut m, mut k) = (x, 0i32);
    // Exact scaling by powers of two into [√½, √2).
    while m >= core::f64::consts::SQRT_2 {
        m *= 0.5;
        k += 1;
    }
    while m < core::f64::consts::FRAC_1_SQRT_2 {
        m *= 2.;
        k -= 1;
    }
    let s = Dd::from(m - 1.).div(Dd::from(m + 1.));
    let s2 = s.mul(s);
    // atanh(s)/s = Σ s²ⁱ/(2i+1); |s| ≤ 0.172 so 24 terms reach 2⁻¹²⁰.
    let mut sum = Dd::from(1. / 49.);
    for i in (0..24).rev() {
        sum = sum.mul(s2).add(Dd::from(1.).div(Dd::from((2 * i + 1) as f64)));
    }
    LN2.mul_f(f64::from(k)).add(s.mul(sum).mul_f(2.))
}

/// exp t for a double-double t with |t| < 700.
fn exp(t: Dd) -> f64 {
    let n = libm::round(t.hi / core::f64::consts::LN_2);
    let r = t.add(LN2.mul_f(n).neg());
    // Taylor series of exp(r), |r| ≤ 0.35: 27 terms reach 2⁻¹¹⁰.
    let mut sum = Dd::from(1.);
    for i in (1..=27).rev() {
        sum = sum.mul(r).div(Dd::from(f64::from(i))).add(Dd::from(1.));
    }
    // sum · 2ⁿ, rounded once; the scaling is exact for the moderate results used here.
    libm::ldexp(sum.hi + sum.lo, n as i32)
}

/// xʸ for finite x > 0 and moderate results, correctly rounded in practice.
///
/// ```
/// // Values from glibc's pow (Python's `x ** y`).
/// assert_eq!(glider_core::flight::ddmath::pow(0.21788818624607315, -0.2), 1.3562921972205013);
/// assert_eq!(glider_core::flight::ddmath::pow(2.5955121368457078e-05, -0.2), 8.26333552425766);
/// ```
pub fn pow(x: f64, y: f64) -> f64 {
    exp(ln(x).mul_f(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow_agrees_with_exact_cases_and_libm_to_an_ulp() {
        assert_eq!(pow(4., 0.5), 2.);
        assert_eq!(pow(32., -0.2), 0.5);
        for i in 1..2000 {
            let x = i as f64 * 0.0137 + 1e-6;
            let (a, b) = (pow(x, -0.2), libm::pow(x, -0.2));
            assert!((a - b).abs() <= 2. * f64::EPSILON * b, "{x}: {a} vs {b}");
        }
    }
}
