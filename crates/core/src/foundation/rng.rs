//! Seeded random streams, one per purpose, so adding draws for one purpose never shifts
//! another. ChaCha12 from `rand_chacha`; Gaussian deviates by Box–Muller with `libm`, so
//! they are bit-identical natively and in wasm (distribution crates may call `std` math).

use rand_chacha::ChaCha12Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// What a random stream is for; each purpose is its own ChaCha stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Planner choices.
    Planner = 1,
    /// Observation noise.
    ObservationNoise = 2,
    /// Environment generators.
    Generator = 3,
    /// Bootstrap resampling of benchmark results.
    Bootstrap = 4,
    /// A forecast's errors against the truth.
    Forecast = 5,
}

/// The stream for `purpose` under `seed`.
pub fn stream(seed: u64, purpose: Purpose) -> ChaCha12Rng {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    rng.set_stream(purpose as u64);
    rng
}

/// The stream for `purpose` under `seed` that belongs to member `k` of a set (a fleet's
/// gliders), so each member's draws are independent of how many the others made. Member 0
/// draws the stream [`stream`] gives.
///
/// ```
/// use glider_core::foundation::rng::{stream, stream_for, Purpose};
/// use rand_chacha::rand_core::RngCore;
/// let first = stream(5, Purpose::ObservationNoise).next_u64();
/// assert_eq!(stream_for(5, Purpose::ObservationNoise, 0).next_u64(), first);
/// assert_ne!(stream_for(5, Purpose::ObservationNoise, 1).next_u64(), first);
/// ```
pub fn stream_for(seed: u64, purpose: Purpose, k: usize) -> ChaCha12Rng {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    rng.set_stream(purpose as u64 + ((k as u64) << 8));
    rng
}

/// A uniform deviate in [0, 1) with 53 random bits.
pub fn uniform(rng: &mut impl RngCore) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal deviate (Box–Muller, cosine branch).
///
/// ```
/// use glider_core::foundation::rng::{gaussian, stream, Purpose};
/// let mut a = stream(7, Purpose::ObservationNoise);
/// let mut b = stream(7, Purpose::ObservationNoise);
/// assert_eq!(gaussian(&mut a).to_bits(), gaussian(&mut b).to_bits());
/// ```
pub fn gaussian(rng: &mut impl RngCore) -> f64 {
    let u1 = 1.0 - uniform(rng); // (0, 1]: keeps ln finite
    let u2 = uniform(rng);
    (-2.0 * libm::log(u1)).sqrt() * libm::cos(2.0 * core::f64::consts::PI * u2)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn gaussian_has_unit_moments() {
        let mut rng = stream(42, Purpose::ObservationNoise);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = gaussian(&mut rng);
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        // Standard errors: 1/sqrt(n) ≈ 0.0022 for the mean, sqrt(2/n) ≈ 0.0032 for the variance.
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
    }

    #[test]
    fn purposes_are_independent_streams() {
        let a = stream(1, Purpose::Planner).next_u64();
        let b = stream(1, Purpose::ObservationNoise).next_u64();
        assert_ne!(a, b);
    }
}
