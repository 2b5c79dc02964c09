//! Coherent-feature generators: a drifting warm-core eddy and a river plume.
//!
//! **Eddy** (`eddy`), r the distance (m) from the centre c(t) = c₀ + (u_d, v_d)·t:
//! T = mean + γ·z + A·exp(−r²/(2R²))·exp(−z/H).
//! The prior's eddy sits a seeded 0.3–0.6 R away (seeded direction), with 0.7–0.9 of the
//! amplitude and 1.2 R radius; σ = √(σ₀² + (0.5 R·|∇prior|)²).
//!
//! **Plume** (`plume`), in the frame at the source with x along the spreading direction
//! α(t) = α₀ + ω·t and y across it:
//! T = mean + γ·z + A·g(x)·exp(−(y/W(x))²)·exp(−z/H), g(x) = exp(−x/L) for x ≥ 0 and
//! exp(20x/L) behind the source, W(x) = W₀ + s·max(x, 0).
//! The prior spreads along α + b (b seeded, ±5–15°) and reaches 0.8 L;
//! σ = √(σ₀² + (W₀·|∇prior|)²).

use serde::{Deserialize, Serialize};

use super::generator::{Generator, GeneratorContext, Truth};
use super::gradient_sigma;
use crate::foundation::geo::{BoundingBox, GeoPoint, LocalFrame, LonLat, rad_from_deg};
use crate::foundation::rng::{Purpose, stream, uniform};
use crate::science::environment::EnvironmentError;

fn positive(field: &'static str, v: f64) -> Result<(), EnvironmentError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(EnvironmentError::BadValue {
            field,
            value: v,
            reason: "must be positive and finite",
        })
    }
}

fn frame(field: &'static str, p: GeoPoint) -> Result<LocalFrame, EnvironmentError> {
    p.to_lonlat(field)
        .map(LocalFrame::new)
        .map_err(|_| EnvironmentError::BadValue {
            field,
            value: p.lat_deg,
            reason: "is not a valid position",
        })
}

/// Parameters of the eddy generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EddyParams {
    /// Centre at t = 0.
    pub center: GeoPoint,
    /// e-folding radius R (m).
    pub radius_m: f64,
    /// Anomaly A at the centre and surface.
    pub amplitude: f64,
    /// Background at the surface.
    pub mean: f64,
    /// Vertical gradient γ (units per metre).
    pub vertical_gradient_per_m: f64,
    /// e-folding depth H of the anomaly (m).
    pub efold_depth_m: f64,
    /// Eastward drift of the centre (m/s).
    pub drift_u_mps: f64,
    /// Northward drift of the centre (m/s).
    pub drift_v_mps: f64,
    /// Floor σ₀ of the prior uncertainty.
    pub sigma_floor: f64,
    /// Seed of the prior's errors.
    pub seed: u64,
}

/// The `eddy` generator: a drifting warm-core eddy; the prior has it at a seeded wrong position.
pub struct EddyGenerator;

impl Generator for EddyGenerator {
    type Params = EddyParams;
    const NAME: &'static str = "eddy";
    const DESCRIPTION: &'static str = "A drifting warm-core eddy; the prior has it at a seeded wrong position.";

    fn preset(&self, domain: &BoundingBox, seed: u64) -> EddyParams {
        EddyParams {
            center: domain.center(),
            radius_m: 25_000.0,
            amplitude: 2.5,
            mean: 28.5,
            vertical_gradient_per_m: -0.035,
            efold_depth_m: 150.0,
            drift_u_mps: -0.035,
            drift_v_mps: 0.0,
            sigma_floor: 0.1,
            seed,
        }
    }

    fn truth(&self, p: EddyParams, _ctx: &GeneratorContext) -> Result<Box<dyn Truth>, EnvironmentError> {
        Ok(Box::new(Eddy::new(&p)?))
    }
}

pub(super) struct Eddy {
    frame: LocalFrame,
    p: EddyParams,
    prior_offset: (f64, f64),
    prior_amplitude: f64,
}

impl Eddy {
    pub(super) fn new(p: &EddyParams) -> Result<Self, EnvironmentError> {
        positive("eddy.radius_m", p.radius_m)?;
        positive("eddy.efold_depth_m", p.efold_depth_m)?;
        let mut rng = stream(p.seed, Purpose::Generator);
        let angle = 2.0 * core::f64::consts::PI * uniform(&mut rng);
        let distance = p.radius_m * (0.3 + 0.3 * uniform(&mut rng));
        let prior_amplitude = p.amplitude * (0.7 + 0.2 * uniform(&mut rng));
        Ok(Self {
            frame: frame("eddy.center", p.center)?,
            prior_offset: (distance * libm::sin(angle), distance * libm::cos(angle)),
            prior_amplitude,
            p: p.clone(),
        })
    }

    fn blob(&self, q: LonLat, z: f64, t: f64, offset: (f64, f64), amplitude: f64, radius: f64) -> f64 {
        let (x, y) = self.frame.to_local(q);
        let (cx, cy) = (self.p.drift_u_mps * t + offset.0, self.p.drift_v_mps * t + offset.1);
        let r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        self.p.mean
            + self.p.vertical_gradient_per_m * z
            + amplitude * libm::exp(-0.5 * r2 / (radius * radius)) * libm::exp(-z / self.p.efold_depth_m)
    }
}

impl Truth for Eddy {
    fn reference(&self, q: LonLat, z: f64, t: f64) -> f64 {
        self.blob(q, z, t, (0.0, 0.0), self.p.amplitude, self.p.radius_m)
    }

    fn prior(&self, q: LonLat, z: f64, t: f64) -> f64 {
        self.blob(q, z, t, self.prior_offset, self.prior_amplitude, 1.2 * self.p.radius_m)
    }

    fn sigma(&self, q: LonLat, z: f64, t: f64) -> f64 {
        gradient_sigma(|p| self.prior(p, z, t), q, 0.5 * self.p.radius_m, self.p.sigma_floor)
    }
}

/// Parameters of the plume generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlumeParams {
    /// River mouth.
    pub source: GeoPoint,
    /// Spreading direction at t = 0 (degrees clockwise from north).
    pub direction_deg: f64,
    /// Turning rate of the spreading direction (degrees per hour).
    pub turn_deg_per_h: f64,
    /// Along-plume decay length L (m).
    pub length_m: f64,
    /// Half-width at the source W₀ (m).
    pub width_m: f64,
    /// Widening s (m of half-width per m downstream).
    pub spread: f64,
    /// Anomaly A at the source and surface (negative for fresh, cool water).
    pub amplitude: f64,
    /// Background at the surface.
    pub mean: f64,
    /// Vertical gradient γ (units per metre).
    pub vertical_gradient_per_m: f64,
    /// e-folding thickness H of the plume (m).
    pub thickness_m: f64,
    /// Floor σ₀ of the prior uncertainty.
    pub sigma_floor: f64,
    /// Seed of the prior's errors.
    pub seed: u64,
}

/// The `plume` generator: a turning river plume in a thin surface layer; the prior points it the wrong way.
pub struct PlumeGenerator;

impl Generator for PlumeGenerator {
    type Params = PlumeParams;
    const NAME: &'static str = "plume";
    const DESCRIPTION: &'static str =
        "A turning river plume in a thin surface layer; the prior points it the wrong way.";

    fn preset(&self, domain: &BoundingBox, seed: u64) -> PlumeParams {
        let c = domain.center();
        PlumeParams {
            source: GeoPoint::new(c.lon_deg, 0.25 * domain.south_deg + 0.75 * domain.north_deg),
            direction_deg: 200.0,
            turn_deg_per_h: 0.2,
            length_m: 40_000.0,
            width_m: 6000.0,
            spread: 0.2,
            amplitude: -2.5,
            mean: 28.0,
            vertical_gradient_per_m: -0.03,
            thickness_m: 8.0,
            sigma_floor: 0.1,
            seed,
        }
    }

    fn truth(&self, p: PlumeParams, _ctx: &GeneratorContext) -> Result<Box<dyn Truth>, EnvironmentError> {
        Ok(Box::new(Plume::new(&p)?))
    }
}

pub(super) struct Plume {
    frame: LocalFrame,
    p: PlumeParams,
    prior_bias_rad: f64,
}

impl Plume {
    pub(super) fn new(p: &PlumeParams) -> Result<Self, EnvironmentError> {
        positive("plume.length_m", p.length_m)?;
        positive("plume.width_m", p.width_m)?;
        positive("plume.thickness_m", p.thickness_m)?;
        let mut rng = stream(p.seed, Purpose::Generator);
        let magnitude = 5.0 + 10.0 * uniform(&mut rng);
        let sign = if uniform(&mut rng) < 0.5 { -1.0 } else { 1.0 };
        Ok(Self {
            frame: frame("plume.source", p.source)?,
            prior_bias_rad: rad_from_deg(sign * magnitude),
            p: p.clone(),
        })
    }

    fn field(&self, q: LonLat, z: f64, t: f64, bias_rad: f64, length: f64) -> f64 {
        let p = &self.p;
        let alpha = rad_from_deg(p.direction_deg + p.turn_deg_per_h * t / 3600.0) + bias_rad;
        let (e, n) = self.frame.to_local(q);
        let (x, y) = (
            e * libm::sin(alpha) + n * libm::cos(alpha),
            e * libm::cos(alpha) - n * libm::sin(alpha),
        );
        let along = if x >= 0.0 {
            libm::exp(-x / length)
        } else {
            libm::exp(20.0 * x / length)
        };
        let w = p.width_m + p.spread * x.max(0.0);
        p.mean
            + p.vertical_gradient_per_m * z
            + p.amplitude * along * libm::exp(-(y / w) * (y / w)) * libm::exp(-z / p.thickness_m)
    }
}

impl Truth for Plume {
    fn reference(&self, q: LonLat, z: f64, t: f64) -> f64 {
        self.field(q, z, t, 0.0, self.p.length_m)
    }

    fn prior(&self, q: LonLat, z: f64, t: f64) -> f64 {
        self.field(q, z, t, self.prior_bias_rad, 0.8 * self.p.length_m)
    }

    fn sigma(&self, q: LonLat, z: f64, t: f64) -> f64 {
        gradient_sigma(|p| self.prior(p, z, t), q, self.p.width_m, self.p.sigma_floor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn eddy() -> EddyParams {
        EddyParams {
            center: GeoPoint::new(-88.0, 28.5),
            radius_m: 20_000.0,
            amplitude: 2.0,
            mean: 28.0,
            vertical_gradient_per_m: -0.03,
            efold_depth_m: 150.0,
            drift_u_mps: -0.05,
            drift_v_mps: 0.0,
            sigma_floor: 0.05,
            seed: 3,
        }
    }

    #[test]
    fn eddy_peaks_at_its_drifting_centre() {
        let e = Eddy::new(&eddy()).unwrap();
        let day = 86_400.0;
        let centre = e.frame.from_local(-0.05 * day, 0.0);
        let at_centre = e.reference(centre, 0.0, day);
        assert!((at_centre - 30.0).abs() < 1e-9, "{at_centre}");
        let one_radius = e.frame.from_local(-0.05 * day + 20_000.0, 0.0);
        assert!((e.reference(one_radius, 0.0, day) - (28.0 + 2.0 * libm::exp(-0.5))).abs() < 1e-9);
        // At depth H the anomaly is 1/e of the surface's, on the γ background.
        assert!((e.reference(centre, 150.0, day) - (28.0 - 4.5 + 2.0 * libm::exp(-1.0))).abs() < 1e-9);
        // The prior is displaced, so it errs most where the truth has structure.
        assert!((e.prior(centre, 0.0, day) - at_centre).abs() > 0.05);
    }

    #[test]
    fn plume_spreads_downstream_and_is_thin() {
        let p = PlumeParams {
            source: GeoPoint::new(-88.0, 30.0),
            direction_deg: 180.0,
            turn_deg_per_h: 0.0,
            length_m: 30_000.0,
            width_m: 5_000.0,
            spread: 0.2,
            amplitude: -3.0,
            mean: 29.0,
            vertical_gradient_per_m: 0.0,
            thickness_m: 5.0,
            sigma_floor: 0.05,
            seed: 1,
        };
        let g = Plume::new(&p).unwrap();
        let south = |m: f64| g.frame.from_local(0.0, -m);
        assert!((g.reference(south(0.0), 0.0, 0.0) - 26.0).abs() < 1e-9);
        assert!((g.reference(south(30_000.0), 0.0, 0.0) - (29.0 - 3.0 * libm::exp(-1.0))).abs() < 1e-9);
        assert!((g.reference(south(0.0), 5.0, 0.0) - (29.0 - 3.0 * libm::exp(-1.0))).abs() < 1e-9);
        // Upstream (north of the mouth) the anomaly decays twenty times faster.
        let upstream = g.reference(g.frame.from_local(0.0, 10_000.0), 0.0, 0.0);
        assert!((upstream - (29.0 - 3.0 * libm::exp(-20.0 / 3.0))).abs() < 1e-9);
    }
}
