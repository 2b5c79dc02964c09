//! Double-double helpers for the integrator's exact arithmetic: the step controller's
//! power `err^(-0.2)` correctly rounded, and an exactly rounded `fma` built from plain
//! additions and products.
//!
//! scipy's step-size factor is `0.9 · err^(-0.2)` computed by the platform's `pow`
//! (glibc 2.36's, which is correctly rounded on 99.9 % of random arguments, measured
//! against mpmath). `libm::pow` (FreeBSD's) is accurate to one unit in the last place and
//! differs from glibc on about 10 % of them, often enough to shift the step sequence;
//! the correctly rounded value matches glibc wherever glibc is right, on every target.

/// A double-double number `hi + lo`, `|lo| ≤ ulp(hi)/2`.
#[derive(Debug, Clone, Copy)]
struct Dd {
    hi: f64,
    lo: f64,
}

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

/// Veltkamp's split of a double into two 26-bit halves.
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729. * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

/// Dekker's exact product, without `fma` (which wasm has only in software).
fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    Dd {
        hi: p,
        lo: ((ah * bh - p) + ah * bl + al * bh) + al * bl,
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
}

/// `fma(a, b, c)` = a·b + c rounded once, emulated without a hardware or software FMA
/// (Boldo and Melquiond 2008, "Emulation of FMA and correctly rounded sums: proved
/// algorithms using rounding to odd", IEEE TC 57(4)): the exact product and sum as
/// double-doubles, their tails added with rounding to odd, then one rounding to nearest.
/// Valid without overflow or underflow, as for the integrator's sums; several times
/// faster than `libm::fma` in wasm.
pub fn fma(a: f64, b: f64, c: f64) -> f64 {
    let u = two_prod(a, b);
    let t = two_sum(c, u.hi);
    t.hi + add_round_to_odd(t.lo, u.lo)
}

/// x + y rounded to odd: the exact sum if representable, else whichever neighbour of it
/// has an odd last bit.
fn add_round_to_odd(x: f64, y: f64) -> f64 {
    let r = two_sum(x, y);
    let bits = r.hi.to_bits();
    if r.lo == 0. || bits & 1 == 1 {
        return r.hi;
    }
    // The exact sum lies between r.hi and its neighbour towards r.lo, which is odd.
    let away = (r.lo > 0.) == (r.hi > 0.);
    f64::from_bits(if away { bits + 1 } else { bits - 1 })
}

/// `x^(-0.2)` for finite x > 0, correctly rounded: the step-size factor's power.
///
/// `-0.2` as a double is `-1/5 + d` with `d = -1.1102230246251565e-17`, so
/// `x^(-0.2) = x^(-1/5) · (1 + d ln x)` to 2⁻¹⁰⁰. `x^(-1/5)` is one Newton step in
/// double-double from `libm::pow`'s answer (good to an ulp) on `r⁵ x = 1`, which doubles
/// its correct bits; `ln x` is needed only to double precision.
///
/// ```
/// // glibc's pow (Python's `x ** -0.2`) where it is correctly rounded:
/// assert_eq!(glider_core::vehicle::flight::ddmath::pow_neg_fifth(0.21788818624607315), 1.3562921972205013);
/// assert_eq!(glider_core::vehicle::flight::ddmath::pow_neg_fifth(2.5955121368457078e-05), 8.26333552425766);
/// ```
pub fn pow_neg_fifth(x: f64) -> f64 {
    const D: f64 = -1.110_223_024_625_156_5e-17;
    let r = Dd::from(libm::pow(x, -0.2));
    let r2 = r.mul(r);
    let r5x = r2.mul(r2).mul(r).mul_f(x);
    let residual = Dd::from(1.).add(r5x.neg());
    let root = r.add(r.mul(residual).mul_f(0.2));
    let correction = root.hi * (D * libm::log(x));
    root.hi + (root.lo + correction)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x^(-0.2)` correctly rounded, from mpmath at 300 bits; the first eight are
    /// arguments where glibc 2.36's `pow` rounds the other way (0.1 % of random ones).
    const CORRECTLY_ROUNDED: [(f64, f64); 16] = [
        (1.0881573444469457, 0.9832448049761002),
        (0.0029937479364021764, 3.1971053976958905),
        (0.00013257640127636077, 5.963575951770181),
        (6.06150385176361, 0.6974031793215313),
        (3.384037537904479e-08, 31.19700953241649),
        (13.205053007284755, 0.5968318210950506),
        (9.56465983982185, 0.636599208250833),
        (11.202113510934284, 0.616793809435637),
        (0.0056347972342421565, 2.8172432139075245),
        (1.7962507766526652, 0.8894603769657197),
        (0.13687002615784213, 1.488463981794952),
        (1.1800655930700146e-06, 15.332704662931127),
        (5.774705238350925e-06, 11.160766850192948),
        (1.0881573444469457, 0.9832448049761002),
        (1.1179974217301101e-08, 38.93245942013242),
        (0.35917115324067134, 1.2272688468631467),
    ];

    #[test]
    fn emulated_fma_equals_libm_fma() {
        use rand_core::{RngCore, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        for i in 0..200_000 {
            let scale = [1e-6, 1e-3, 1., 1e3][i % 4];
            let (a, b, c) = (unit() * scale, unit(), unit() * scale * 0.37);
            assert_eq!(
                fma(a, b, c).to_bits(),
                libm::fma(a, b, c).to_bits(),
                "fma({a:e}, {b:e}, {c:e})"
            );
        }
        // Exact cancellation and ties.
        assert_eq!(fma(0.1, 10., -1.), libm::fma(0.1, 10., -1.));
        assert_eq!(
            fma(1. + f64::EPSILON, 1. - f64::EPSILON, -1.),
            libm::fma(1. + f64::EPSILON, 1. - f64::EPSILON, -1.)
        );
    }

    #[test]
    fn pow_is_correctly_rounded_where_glibc_is_not() {
        for (x, want) in CORRECTLY_ROUNDED {
            assert_eq!(pow_neg_fifth(x), want, "x = {x:e}");
        }
    }

    #[test]
    fn pow_neg_fifth_agrees_with_libm_to_an_ulp() {
        assert_eq!(pow_neg_fifth(1.), 1.);
        for i in 1..2000 {
            let x = i as f64 * 0.0137 + 1e-6;
            let (a, b) = (pow_neg_fifth(x), libm::pow(x, -0.2));
            assert!((a - b).abs() <= 2. * f64::EPSILON * b, "{x}: {a} vs {b}");
        }
    }
}
