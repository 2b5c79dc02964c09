//! Cross-shelf front (`front`), in the local frame at `center` with s the distance
//! along `offshore_direction_deg` and a the along-front distance:
//!
//! T(s, a, z, t) = mean + γ·z + (Δ/2)·tanh((s − s_f(a, t)) / W)·exp(−z / H),
//! s_f(a, t) = offset + A·sin(2π(a − c·t)/λ + φ), φ ~ U(0, 2π) from the seed.
//!
//! The prior has the same form with no meander (A = 0), the front displaced by a seeded
//! bias b ∈ ±[0.5, 1]·W and widened to 1.5 W. The uncertainty is
//! σ = σ₀ + (|Δ|/2)·exp(−((s − offset − b)/(W + A + |b|))²)·exp(−z/H).

use serde::{Deserialize, Serialize};

use super::generator::{Generator, GeneratorContext, Truth};
use crate::foundation::geo::{BoundingBox, GeoPoint, LocalFrame, LonLat, rad_from_deg};
use crate::foundation::rng::{Purpose, stream, uniform};
use crate::science::environment::EnvironmentError;

/// Parameters of the cross-shelf front generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FrontParams {
    /// Origin of the front's frame.
    pub center: GeoPoint,
    /// Direction in which s increases (degrees clockwise from north).
    pub offshore_direction_deg: f64,
    /// Mean front position on the s axis (m).
    pub offset_m: f64,
    /// Front half-width W (m).
    pub width_m: f64,
    /// Surface value at the front.
    pub mean: f64,
    /// Offshore-minus-onshore contrast Δ.
    pub delta: f64,
    /// Vertical gradient γ (units per metre; negative where values fall with depth).
    pub vertical_gradient_per_m: f64,
    /// e-folding depth H of the front contrast (m).
    pub efold_depth_m: f64,
    /// Meander amplitude A (m).
    pub meander_amplitude_m: f64,
    /// Meander wavelength λ (m).
    pub meander_wavelength_m: f64,
    /// Along-front phase speed c (m/s).
    pub meander_speed_mps: f64,
    /// Floor σ₀ of the prior uncertainty.
    pub sigma_floor: f64,
    /// Seed of the unknown parts.
    pub seed: u64,
}

/// The `front` generator: a meandering cross-shelf front; the prior misplaces and widens it and has no meander.
pub struct FrontGenerator;

impl Generator for FrontGenerator {
    type Params = FrontParams;
    const NAME: &'static str = "front";
    const DESCRIPTION: &'static str =
        "A meandering cross-shelf front; the prior misplaces and widens it and has no meander.";

    fn preset(&self, domain: &BoundingBox, seed: u64) -> FrontParams {
        FrontParams {
            center: domain.center(),
            offshore_direction_deg: 160.0,
            offset_m: 0.0,
            width_m: 8000.0,
            mean: 27.0,
            delta: 2.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 60.0,
            meander_amplitude_m: 5000.0,
            meander_wavelength_m: 50_000.0,
            meander_speed_mps: 0.05,
            sigma_floor: 0.1,
            seed,
        }
    }

    fn truth(&self, p: FrontParams, _ctx: &GeneratorContext) -> Result<Box<dyn Truth>, EnvironmentError> {
        Ok(Box::new(Front::new(&p)?))
    }
}

pub(super) struct Front {
    frame: LocalFrame,
    dir_e: f64,
    dir_n: f64,
    p: FrontParams,
    phase: f64,
    bias_m: f64,
}

impl Front {
    pub(super) fn new(p: &FrontParams) -> Result<Self, EnvironmentError> {
        let bad = |field, value| EnvironmentError::BadValue {
            field,
            value,
            reason: "must be positive and finite",
        };
        for (field, v) in [
            ("front.width_m", p.width_m),
            ("front.efold_depth_m", p.efold_depth_m),
            ("front.meander_wavelength_m", p.meander_wavelength_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field, v));
            }
        }
        let centre = p
            .center
            .to_lonlat("front centre")
            .map_err(|_| bad("front.center", p.center.lat_deg))?;
        let mut rng = stream(p.seed, Purpose::Generator);
        let phase = 2.0 * core::f64::consts::PI * uniform(&mut rng);
        let magnitude = 0.5 + 0.5 * uniform(&mut rng);
        let sign = if uniform(&mut rng) < 0.5 { -1.0 } else { 1.0 };
        let dir = rad_from_deg(p.offshore_direction_deg);
        Ok(Self {
            frame: LocalFrame::new(centre),
            dir_e: libm::sin(dir),
            dir_n: libm::cos(dir),
            p: p.clone(),
            phase,
            bias_m: sign * magnitude * p.width_m,
        })
    }

    /// (s, a): offshore and along-front coordinates (m).
    fn coords(&self, q: LonLat) -> (f64, f64) {
        let (x, y) = self.frame.to_local(q);
        (x * self.dir_e + y * self.dir_n, x * self.dir_n - y * self.dir_e)
    }

    fn reference_at(&self, q: LonLat, z: f64, t: f64) -> f64 {
        let p = &self.p;
        let (s, a) = self.coords(q);
        let k = 2.0 * core::f64::consts::PI / p.meander_wavelength_m;
        let s_f = p.offset_m + p.meander_amplitude_m * libm::sin(k * (a - p.meander_speed_mps * t) + self.phase);
        p.mean
            + p.vertical_gradient_per_m * z
            + 0.5 * p.delta * libm::tanh((s - s_f) / p.width_m) * libm::exp(-z / p.efold_depth_m)
    }

    fn prior_at(&self, q: LonLat, z: f64) -> f64 {
        let p = &self.p;
        let (s, _) = self.coords(q);
        let s_f = p.offset_m + self.bias_m;
        p.mean
            + p.vertical_gradient_per_m * z
            + 0.5 * p.delta * libm::tanh((s - s_f) / (1.5 * p.width_m)) * libm::exp(-z / p.efold_depth_m)
    }

    fn sigma_at(&self, q: LonLat, z: f64) -> f64 {
        let p = &self.p;
        let (s, _) = self.coords(q);
        let spread = p.width_m + p.meander_amplitude_m + self.bias_m.abs();
        let d = (s - p.offset_m - self.bias_m) / spread;
        p.sigma_floor + 0.5 * p.delta.abs() * libm::exp(-d * d) * libm::exp(-z / p.efold_depth_m)
    }
}

impl Truth for Front {
    fn reference(&self, q: LonLat, z: f64, t: f64) -> f64 {
        self.reference_at(q, z, t)
    }

    fn prior(&self, q: LonLat, z: f64, _t: f64) -> f64 {
        self.prior_at(q, z)
    }

    fn sigma(&self, q: LonLat, z: f64, _t: f64) -> f64 {
        self.sigma_at(q, z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn params(seed: u64) -> FrontParams {
        FrontParams {
            center: GeoPoint::new(-88.0, 29.6),
            offshore_direction_deg: 150.0,
            offset_m: 0.0,
            width_m: 8000.0,
            mean: 26.0,
            delta: -4.0,
            vertical_gradient_per_m: -0.02,
            efold_depth_m: 80.0,
            meander_amplitude_m: 6000.0,
            meander_wavelength_m: 60_000.0,
            meander_speed_mps: 0.05,
            sigma_floor: 0.1,
            seed,
        }
    }

    #[test]
    fn front_contrast_has_the_declared_sign_and_size() {
        let f = Front::new(&params(1)).unwrap();
        let on = f.frame.from_local(-50_000.0 * f.dir_e, -50_000.0 * f.dir_n);
        let off = f.frame.from_local(50_000.0 * f.dir_e, 50_000.0 * f.dir_n);
        let contrast = f.reference(off, 0.0, 0.0) - f.reference(on, 0.0, 0.0);
        assert!((contrast - (-4.0)).abs() < 0.01, "{contrast}");
        // With depth the contrast decays as exp(-z/H) and the mean follows γ.
        let deep = f.reference(off, 80.0, 0.0) - f.reference(on, 80.0, 0.0);
        assert!((deep - (-4.0 * libm::exp(-1.0))).abs() < 0.01);
    }

    #[test]
    fn seed_moves_the_unknowns_not_the_formula() {
        let (a, b) = (Front::new(&params(1)).unwrap(), Front::new(&params(2)).unwrap());
        assert_ne!(a.phase, b.phase);
        let w = params(1).width_m;
        for f in [&a, &b] {
            assert!(f.bias_m.abs() >= 0.5 * w && f.bias_m.abs() <= w);
        }
        let again = Front::new(&params(1)).unwrap();
        assert_eq!(a.phase.to_bits(), again.phase.to_bits());
    }
}
