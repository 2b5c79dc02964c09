//! Field generators: a multiscale sum of seeded modes, and a front that follows the
//! isobaths. [`Modes`] also supplies the roughness option.
//!
//! **Modes**: Σₘ aₘ cos(kₘ·(x − d·t) + φₘ) over M plane waves with wavelengths
//! log-uniform in [λ_min, λ_max], directions and phases uniform, all seeded; amplitudes
//! ∝ (λₘ/λ_max)^β scaled so the field's standard deviation is the requested one
//! (Σ aₘ²/2 = std²); d is a drift velocity (m/s).
//!
//! **Multiscale** (`multiscale`): T = mean + γ·z + Modes·exp(−z/H). The prior keeps the
//! modes with λ ≥ λ_cut (the planner knows the large scales); σ is the standard deviation
//! of the modes it lacks, √(Σ_{λ<λ_cut} aₘ²/2)·exp(−z/H), over a floor σ₀.
//!
//! **Bathymetry-linked** (`bathymetry_linked`), D the seabed depth under the point:
//! T = mean + γ·z + (Δ/2)·tanh((D − D_f)/W_D)·exp(−z/H) — a front along the D_f isobath.
//! The prior puts it on D_f + b (b seeded, ±0.5–1 W_D);
//! σ = σ₀ + (|Δ|/2)·exp(−((D − D_f − b)/(W_D + |b|))²)·exp(−z/H).

use serde::{Deserialize, Serialize};

use super::generator::{Generator, GeneratorContext, Truth};
use crate::foundation::geo::{BoundingBox, GeoPoint, LocalFrame, LonLat};
use crate::foundation::rng::{Purpose, stream, uniform};
use crate::science::environment::EnvironmentError;
use crate::world::bathymetry::Bathymetry;

fn bad(field: &'static str, value: f64) -> EnvironmentError {
    EnvironmentError::BadValue {
        field,
        value,
        reason: "must be positive and finite (and ordered)",
    }
}

/// A seeded set of plane-wave modes.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    frame: Option<LocalFrame>,
    k: Vec<(f64, f64)>,
    amplitude: Vec<f64>,
    wavelength_m: Vec<f64>,
    phase: Vec<f64>,
    drift: (f64, f64),
}

impl Modes {
    /// `n` modes of total standard deviation `std` between the wavelengths, amplitude
    /// slope `beta`, from `seed`; [`Modes::centred`] sets the origin positions are
    /// measured from (without one every position is the origin).
    pub fn new(
        std: f64,
        min_wavelength_m: f64,
        max_wavelength_m: f64,
        n: u32,
        beta: f64,
        seed: u64,
    ) -> Result<Self, EnvironmentError> {
        if !(std.is_finite() && std >= 0.0) {
            return Err(bad("modes.std", std));
        }
        if !(min_wavelength_m > 0.0 && max_wavelength_m >= min_wavelength_m && max_wavelength_m.is_finite()) {
            return Err(bad("modes.min_wavelength_m", min_wavelength_m));
        }
        let mut rng = stream(seed, Purpose::Generator);
        let (mut k, mut w, mut lambda, mut phase) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let ratio = libm::log(max_wavelength_m / min_wavelength_m);
        for _ in 0..n {
            let l = min_wavelength_m * libm::exp(ratio * uniform(&mut rng));
            let dir = 2.0 * core::f64::consts::PI * uniform(&mut rng);
            let kk = 2.0 * core::f64::consts::PI / l;
            k.push((kk * libm::sin(dir), kk * libm::cos(dir)));
            phase.push(2.0 * core::f64::consts::PI * uniform(&mut rng));
            w.push(libm::pow(l / max_wavelength_m, beta));
            lambda.push(l);
        }
        let norm = (w.iter().map(|a| a * a).sum::<f64>() / 2.0).sqrt();
        let amplitude = w
            .iter()
            .map(|a| if norm > 0.0 { std * a / norm } else { 0.0 })
            .collect();
        Ok(Self {
            frame: None,
            k,
            amplitude,
            wavelength_m: lambda,
            phase,
            drift: (0.0, 0.0),
        })
    }

    /// Measures positions from `origin` and advects the pattern with `drift` (m/s).
    pub fn centred(mut self, origin: LonLat, drift: (f64, f64)) -> Self {
        self.frame = Some(LocalFrame::new(origin));
        self.drift = drift;
        self
    }

    fn sum(&self, q: LonLat, t: f64, keep: impl Fn(f64) -> bool) -> f64 {
        let (x, y) = self.frame.map_or((0.0, 0.0), |f| f.to_local(q));
        let (x, y) = (x - self.drift.0 * t, y - self.drift.1 * t);
        (0..self.k.len())
            .filter(|&m| keep(self.wavelength_m[m]))
            .map(|m| self.amplitude[m] * libm::cos(self.k[m].0 * x + self.k[m].1 * y + self.phase[m]))
            .sum()
    }

    /// The field at a position and time.
    pub fn value(&self, q: LonLat, t: f64) -> f64 {
        self.sum(q, t, |_| true)
    }

    /// Standard deviation of the modes shorter than `cut_m`.
    pub fn std_below(&self, cut_m: f64) -> f64 {
        let v: f64 = (0..self.k.len())
            .filter(|&m| self.wavelength_m[m] < cut_m)
            .map(|m| self.amplitude[m] * self.amplitude[m] / 2.0)
            .sum();
        v.sqrt()
    }
}

/// Parameters of the multiscale generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MultiscaleParams {
    /// Origin of the mode phases.
    pub center: GeoPoint,
    /// Background at the surface.
    pub mean: f64,
    /// Vertical gradient γ (units per metre).
    pub vertical_gradient_per_m: f64,
    /// e-folding depth H of the modes (m).
    pub efold_depth_m: f64,
    /// Standard deviation of the modes at the surface.
    pub std: f64,
    /// Shortest wavelength (m).
    pub min_wavelength_m: f64,
    /// Longest wavelength (m).
    pub max_wavelength_m: f64,
    /// Number of modes.
    pub modes: u32,
    /// Amplitude slope β (1: larger scales stronger).
    pub spectral_slope: f64,
    /// The prior knows the modes at least this long (m).
    pub prior_cut_m: f64,
    /// Drift of the pattern east, north (m/s).
    pub drift_u_mps: f64,
    /// Northward drift (m/s).
    pub drift_v_mps: f64,
    /// Floor σ₀ of the prior uncertainty.
    pub sigma_floor: f64,
    /// Seed of the modes.
    pub seed: u64,
}

/// The `multiscale` generator: a sum of seeded drifting modes; the prior keeps only the long ones.
pub struct MultiscaleGenerator;

impl Generator for MultiscaleGenerator {
    type Params = MultiscaleParams;
    const NAME: &'static str = "multiscale";
    const DESCRIPTION: &'static str = "A sum of seeded drifting modes; the prior keeps only the long ones.";

    fn preset(&self, domain: &BoundingBox, seed: u64) -> MultiscaleParams {
        MultiscaleParams {
            center: domain.center(),
            mean: 27.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 80.0,
            std: 0.5,
            min_wavelength_m: 5000.0,
            max_wavelength_m: 80_000.0,
            modes: 24,
            spectral_slope: 1.0,
            prior_cut_m: 30_000.0,
            drift_u_mps: 0.02,
            drift_v_mps: 0.0,
            sigma_floor: 0.05,
            seed,
        }
    }

    fn truth(&self, p: MultiscaleParams, _ctx: &GeneratorContext) -> Result<Box<dyn Truth>, EnvironmentError> {
        Ok(Box::new(Multiscale::new(&p)?))
    }
}

pub(super) struct Multiscale {
    p: MultiscaleParams,
    modes: Modes,
    unresolved: f64,
}

impl Multiscale {
    pub(super) fn new(p: &MultiscaleParams) -> Result<Self, EnvironmentError> {
        if !(p.efold_depth_m.is_finite() && p.efold_depth_m > 0.0) {
            return Err(bad("multiscale.efold_depth_m", p.efold_depth_m));
        }
        let origin = p
            .center
            .to_lonlat("multiscale.center")
            .map_err(|_| bad("multiscale.center", p.center.lat_deg))?;
        let modes = Modes::new(
            p.std,
            p.min_wavelength_m,
            p.max_wavelength_m,
            p.modes,
            p.spectral_slope,
            p.seed,
        )?
        .centred(origin, (p.drift_u_mps, p.drift_v_mps));
        let unresolved = modes.std_below(p.prior_cut_m);
        Ok(Self {
            p: p.clone(),
            modes,
            unresolved,
        })
    }

    fn background(&self, z: f64) -> f64 {
        self.p.mean + self.p.vertical_gradient_per_m * z
    }
}

impl Truth for Multiscale {
    fn reference(&self, q: LonLat, z: f64, t: f64) -> f64 {
        self.background(z) + self.modes.value(q, t) * libm::exp(-z / self.p.efold_depth_m)
    }

    fn prior(&self, q: LonLat, z: f64, t: f64) -> f64 {
        let cut = self.p.prior_cut_m;
        self.background(z) + self.modes.sum(q, t, |l| l >= cut) * libm::exp(-z / self.p.efold_depth_m)
    }

    fn sigma(&self, _q: LonLat, z: f64, _t: f64) -> f64 {
        let s = self.unresolved * libm::exp(-z / self.p.efold_depth_m);
        (self.p.sigma_floor * self.p.sigma_floor + s * s).sqrt()
    }
}

/// Parameters of the bathymetry-linked generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BathyLinkedParams {
    /// The isobath the front follows (m).
    pub isobath_m: f64,
    /// Front width in seabed depth W_D (m of depth).
    pub width_depth_m: f64,
    /// Deep-minus-shallow contrast Δ.
    pub delta: f64,
    /// Background at the surface.
    pub mean: f64,
    /// Vertical gradient γ (units per metre).
    pub vertical_gradient_per_m: f64,
    /// e-folding depth H of the contrast (m).
    pub efold_depth_m: f64,
    /// Floor σ₀ of the prior uncertainty.
    pub sigma_floor: f64,
    /// Seed of the prior's isobath error.
    pub seed: u64,
}

/// The `bathymetry_linked` generator: a front that follows an isobath; the prior puts it on a seeded wrong one.
pub struct BathyLinkedGenerator;

impl Generator for BathyLinkedGenerator {
    type Params = BathyLinkedParams;
    const NAME: &'static str = "bathymetry_linked";
    const DESCRIPTION: &'static str = "A front that follows an isobath; the prior puts it on a seeded wrong one.";

    fn preset(&self, _domain: &BoundingBox, seed: u64) -> BathyLinkedParams {
        BathyLinkedParams {
            isobath_m: 60.0,
            width_depth_m: 15.0,
            delta: 2.0,
            mean: 27.0,
            vertical_gradient_per_m: -0.04,
            efold_depth_m: 60.0,
            sigma_floor: 0.1,
            seed,
        }
    }

    fn truth(&self, p: BathyLinkedParams, ctx: &GeneratorContext) -> Result<Box<dyn Truth>, EnvironmentError> {
        Ok(Box::new(BathyLinked::new(&p, ctx.bathymetry.clone())?))
    }
}

pub(super) struct BathyLinked {
    p: BathyLinkedParams,
    bathy: Bathymetry,
    bias_m: f64,
}

impl BathyLinked {
    pub(super) fn new(p: &BathyLinkedParams, bathy: Bathymetry) -> Result<Self, EnvironmentError> {
        if !(p.width_depth_m.is_finite() && p.width_depth_m > 0.0) {
            return Err(bad("bathymetry_linked.width_depth_m", p.width_depth_m));
        }
        if !(p.efold_depth_m.is_finite() && p.efold_depth_m > 0.0) {
            return Err(bad("bathymetry_linked.efold_depth_m", p.efold_depth_m));
        }
        let mut rng = stream(p.seed, Purpose::Generator);
        let magnitude = 0.5 + 0.5 * uniform(&mut rng);
        let sign = if uniform(&mut rng) < 0.5 { -1.0 } else { 1.0 };
        Ok(Self {
            bias_m: sign * magnitude * p.width_depth_m,
            p: p.clone(),
            bathy,
        })
    }

    fn front(&self, q: LonLat, z: f64, isobath: f64) -> f64 {
        let d = self.bathy.depth_at(q).unwrap_or(isobath).max(0.0);
        self.p.mean
            + self.p.vertical_gradient_per_m * z
            + 0.5
                * self.p.delta
                * libm::tanh((d - isobath) / self.p.width_depth_m)
                * libm::exp(-z / self.p.efold_depth_m)
    }
}

impl Truth for BathyLinked {
    fn reference(&self, q: LonLat, z: f64, _t: f64) -> f64 {
        self.front(q, z, self.p.isobath_m)
    }

    fn prior(&self, q: LonLat, z: f64, _t: f64) -> f64 {
        self.front(q, z, self.p.isobath_m + self.bias_m)
    }

    fn sigma(&self, q: LonLat, z: f64, _t: f64) -> f64 {
        let d = self.bathy.depth_at(q).unwrap_or(self.p.isobath_m).max(0.0);
        let u = (d - self.p.isobath_m - self.bias_m) / (self.p.width_depth_m + self.bias_m.abs());
        self.p.sigma_floor + 0.5 * self.p.delta.abs() * libm::exp(-u * u) * libm::exp(-z / self.p.efold_depth_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::grid::{Grid2, GridGeometry, RegularAxis};
    use crate::foundation::provenance::Provenance;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn modes_have_the_requested_standard_deviation() {
        let origin = GeoPoint::new(-88.0, 28.5).to_lonlat("o").unwrap();
        let m = Modes::new(0.5, 5_000.0, 50_000.0, 24, 1.0, 9)
            .unwrap()
            .centred(origin, (0.0, 0.0));
        let frame = LocalFrame::new(origin);
        let (mut s1, mut s2, n) = (0.0, 0.0, 200 * 200);
        for i in 0..200 {
            for j in 0..200 {
                let v = m.value(frame.from_local(i as f64 * 1500.0, j as f64 * 1500.0), 0.0);
                s1 += v;
                s2 += v * v;
            }
        }
        let mean = s1 / n as f64;
        let std = (s2 / n as f64 - mean * mean).sqrt();
        // A 300 km square samples many wavelengths: within 15 % of the nominal 0.5.
        assert!((std - 0.5).abs() < 0.075, "{std}");
        assert!(m.std_below(5_000.0) == 0.0 && (m.std_below(1e9) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn bathymetry_linked_front_sits_on_its_isobath() {
        let geometry = GridGeometry {
            lon: RegularAxis::new("lon", 0.0, 1.0, 2).unwrap(),
            lat: RegularAxis::new("lat", 0.0, 1.0, 2).unwrap(),
        };
        let depth = Grid2::new("d", geometry, vec![0.0, 200.0, 0.0, 200.0]).unwrap();
        let bathy = Bathymetry::new(depth, Provenance::generator("t", &())).unwrap();
        let p = BathyLinkedParams {
            isobath_m: 100.0,
            width_depth_m: 20.0,
            delta: 2.0,
            mean: 25.0,
            vertical_gradient_per_m: 0.0,
            efold_depth_m: 50.0,
            sigma_floor: 0.1,
            seed: 4,
        };
        let g = BathyLinked::new(&p, bathy).unwrap();
        let on = GeoPoint::new(0.5, 0.5).to_lonlat("p").unwrap();
        assert!((g.reference(on, 0.0, 0.0) - 25.0).abs() < 1e-9);
        let deep = GeoPoint::new(0.9, 0.5).to_lonlat("p").unwrap();
        assert!(g.reference(deep, 0.0, 0.0) > 25.9);
        assert!(g.prior(on, 0.0, 0.0) != g.reference(on, 0.0, 0.0));
    }
}
