//! The OSSE generator extension point. A [`Generator`] is a named family of closed-form
//! truths: it owns a typed parameter struct (with a JSON Schema, which the page turns into
//! its parameter form), a preset placed in a mission window, and a constructor of the
//! [`Truth`]: the hidden reference, the planner's degraded prior and the prior's
//! uncertainty, each a function of position, depth and time.
//!
//! [`Generators`] is the registry that experiment specs and episode builds look names up
//! in: [`Generators::built_in`] holds the five of this crate, and
//! [`Generators::with`] adds one defined anywhere else, which is all a generator outside
//! `glider_core` needs (docs/extending.md has a worked example):
//!
//! ```
//! use glider_core::foundation::geo::{BoundingBox, LonLat};
//! use glider_core::science::environment::EnvironmentError;
//! use glider_core::science::environment::osse::{Generator, GeneratorContext, Generators, Truth};
//!
//! /// A field that warms by `rate` per hour everywhere; the prior does not know it.
//! struct Warming;
//! #[derive(serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
//! #[serde(deny_unknown_fields)]
//! struct WarmingParams { mean: f64, rate_per_h: f64 }
//! struct WarmingTruth(WarmingParams);
//! impl Truth for WarmingTruth {
//!     fn reference(&self, _q: LonLat, _z_m: f64, t_s: f64) -> f64 { self.0.mean + self.0.rate_per_h * t_s / 3600.0 }
//!     fn prior(&self, _q: LonLat, _z_m: f64, _t_s: f64) -> f64 { self.0.mean }
//!     fn sigma(&self, _q: LonLat, _z_m: f64, _t_s: f64) -> f64 { self.0.rate_per_h.abs() }
//! }
//! impl Generator for Warming {
//!     type Params = WarmingParams;
//!     const NAME: &'static str = "warming";
//!     const DESCRIPTION: &'static str = "Uniform warming the prior does not know.";
//!     fn preset(&self, _domain: &BoundingBox, _seed: u64) -> WarmingParams {
//!         WarmingParams { mean: 20.0, rate_per_h: 0.01 }
//!     }
//!     fn truth(&self, p: WarmingParams, _ctx: &GeneratorContext) -> Result<Box<dyn Truth>, EnvironmentError> {
//!         Ok(Box::new(WarmingTruth(p)))
//!     }
//! }
//! let generators = Generators::built_in().with(Warming);
//! assert!(generators.names().contains(&"warming"));
//! assert_eq!(generators.get("front").unwrap().name(), "front");
//! let unknown = generators.get("tsunami").err().unwrap().to_string();
//! assert!(unknown.starts_with("unknown OSSE generator `tsunami`; use front, eddy"));
//! ```
//!
//! The registry holds generators behind [`ErasedGenerator`], which every [`Generator`]
//! implements: parameters cross it as JSON objects, so that a spec names its generator
//! by a string and keeps its parameters beside the name (`{"generator": "front", ...}`),
//! exactly as files did when the generators were an enum. Parameters are parsed into the
//! typed struct (unknown fields refused) and written back from it before they enter the
//! provenance, so `8000` and `8000.0` give one episode digest.

use schemars::JsonSchema;
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

use crate::foundation::geo::{BoundingBox, LonLat};
use crate::foundation::names::UnknownName;
use crate::science::environment::EnvironmentError;
use crate::world::bathymetry::Bathymetry;

/// A closed-form truth and the planner's degraded view of it, at a position, a depth
/// (m, positive down) and a time (s since the mission start).
pub trait Truth {
    /// The hidden reference.
    fn reference(&self, q: LonLat, z_m: f64, t_s: f64) -> f64;
    /// The planner prior.
    fn prior(&self, q: LonLat, z_m: f64, t_s: f64) -> f64;
    /// The prior's uncertainty σ (variable units).
    fn sigma(&self, q: LonLat, z_m: f64, t_s: f64) -> f64;
}

/// What a generator may read while it builds its truth.
#[derive(Debug, Clone, Copy)]
pub struct GeneratorContext<'a> {
    /// The mission window.
    pub domain: BoundingBox,
    /// The episode's bathymetry (for fields that follow the isobaths).
    pub bathymetry: &'a Bathymetry,
}

/// A family of OSSE truths with typed parameters: implement this, then register it with
/// [`Generators::with`].
pub trait Generator: Send + Sync {
    /// The parameters; `deny_unknown_fields` is recommended, so a misspelt name is refused.
    type Params: Serialize + DeserializeOwned + JsonSchema;
    /// The name files and the page use (`"generator": NAME`).
    const NAME: &'static str;
    /// One sentence for lists and `--help`.
    const DESCRIPTION: &'static str;
    /// Parameters that put a feature the glider can reach inside `domain`.
    fn preset(&self, domain: &BoundingBox, seed: u64) -> Self::Params;
    /// The truth these parameters describe, or why the parameters are invalid.
    fn truth(&self, params: Self::Params, ctx: &GeneratorContext) -> Result<Box<dyn Truth>, EnvironmentError>;
}

/// What [`ErasedGenerator::build`] gives: the parameters as the typed struct writes them,
/// and the truth.
pub type Built = (Map<String, Value>, Box<dyn Truth>);

/// A generator with its parameters as JSON: what [`Generators`] holds. Implemented for
/// every [`Generator`]; implement [`Generator`] instead of this.
pub trait ErasedGenerator: Send + Sync {
    /// [`Generator::NAME`].
    fn name(&self) -> &'static str;
    /// [`Generator::DESCRIPTION`].
    fn description(&self) -> &'static str;
    /// The JSON Schema of the parameters (the page builds its form from it).
    fn params_schema(&self) -> Value;
    /// [`Generator::preset`] as a JSON object.
    fn preset_params(&self, domain: &BoundingBox, seed: u64) -> Map<String, Value>;
    /// Parses `params`, and returns them as the typed struct writes them, with the truth.
    fn build(&self, params: &Map<String, Value>, ctx: &GeneratorContext) -> Result<Built, EnvironmentError>;
}

fn object(name: &str, v: Result<Value, serde_json::Error>) -> Result<Map<String, Value>, EnvironmentError> {
    match v {
        Ok(Value::Object(m)) => Ok(m),
        Ok(_) => Err(EnvironmentError::Params {
            generator: name.to_owned(),
            message: "the parameters must be a JSON object".to_owned(),
        }),
        Err(e) => Err(EnvironmentError::Params {
            generator: name.to_owned(),
            message: e.to_string(),
        }),
    }
}

impl<G: Generator> ErasedGenerator for G {
    fn name(&self) -> &'static str {
        G::NAME
    }

    fn description(&self) -> &'static str {
        G::DESCRIPTION
    }

    fn params_schema(&self) -> Value {
        serde_json::to_value(schemars::schema_for!(G::Params)).unwrap_or(Value::Null)
    }

    fn preset_params(&self, domain: &BoundingBox, seed: u64) -> Map<String, Value> {
        object(G::NAME, serde_json::to_value(self.preset(domain, seed))).unwrap_or_default()
    }

    fn build(&self, params: &Map<String, Value>, ctx: &GeneratorContext) -> Result<Built, EnvironmentError> {
        let typed: G::Params =
            serde_json::from_value(Value::Object(params.clone())).map_err(|e| EnvironmentError::Params {
                generator: G::NAME.to_owned(),
                message: e.to_string(),
            })?;
        let normal = object(G::NAME, serde_json::to_value(&typed))?;
        Ok((normal, self.truth(typed, ctx)?))
    }
}

/// The generators a spec may name, in the order lists show them.
pub struct Generators(Vec<Box<dyn ErasedGenerator>>);

impl Generators {
    /// These generators, in this order (a name given twice keeps the last).
    pub fn new(list: Vec<Box<dyn ErasedGenerator>>) -> Self {
        let mut out = Self(Vec::with_capacity(list.len()));
        for g in list {
            out.0.retain(|h| h.name() != g.name());
            out.0.push(g);
        }
        out
    }

    /// These and `generator`, which replaces one of the same name.
    #[must_use]
    pub fn with<T: Generator + 'static>(mut self, generator: T) -> Self {
        self.0.retain(|g| g.name() != T::NAME);
        self.0.push(Box::new(generator));
        self
    }

    /// The generator called `name`.
    pub fn get(&self, name: &str) -> Result<&dyn ErasedGenerator, UnknownName> {
        self.0
            .iter()
            .find(|g| g.name() == name)
            .map(AsRef::as_ref)
            .ok_or_else(|| UnknownName::new("OSSE generator", name, self.names()))
    }

    /// Every name, in list order.
    pub fn names(&self) -> Vec<&'static str> {
        self.0.iter().map(|g| g.name()).collect()
    }

    /// Every generator, in list order.
    pub fn iter(&self) -> impl Iterator<Item = &dyn ErasedGenerator> {
        self.0.iter().map(AsRef::as_ref)
    }
}

impl Default for Generators {
    fn default() -> Self {
        Self::built_in()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A 1° square whose seabed deepens from 0 m in the west to 200 m in the east.
    fn sloping() -> Bathymetry {
        use crate::foundation::grid::{Grid2, GridGeometry, RegularAxis};
        use crate::foundation::provenance::Provenance;
        let geometry = GridGeometry {
            lon: RegularAxis::new("lon", -88.0, 1.0, 2).unwrap(),
            lat: RegularAxis::new("lat", 29.0, 1.0, 2).unwrap(),
        };
        let depth = Grid2::new("d", geometry, vec![0.0, 200.0, 0.0, 200.0]).unwrap();
        Bathymetry::new(depth, Provenance::generator("t", &())).unwrap()
    }

    #[test]
    fn every_built_in_generator_is_found_by_its_name_and_builds_its_preset() {
        let generators = Generators::built_in();
        let names = generators.names();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "{names:?}");
        let domain = BoundingBox::new(-88.0, 29.0, -87.0, 30.0).unwrap();
        let bathymetry = sloping();
        let ctx = GeneratorContext {
            domain,
            bathymetry: &bathymetry,
        };
        for name in names {
            let g = generators.get(name).unwrap();
            assert_eq!(g.name(), name);
            let preset = g.preset_params(&domain, 3);
            let (normal, truth) = g.build(&preset, &ctx).unwrap();
            assert_eq!(normal, preset, "{name}: a preset is already in its written form");
            let q = LonLat::new(-87.5f64.to_radians(), 29.5f64.to_radians());
            assert!(truth.reference(q, 10.0, 0.0).is_finite(), "{name}");
            let schema = g.params_schema();
            let props = schema["properties"].as_object().expect("an object schema");
            for key in preset.keys() {
                assert!(props.contains_key(key), "{name}: {key} is in the schema");
            }
        }
    }

    #[test]
    fn unknown_parameters_are_refused_by_name() {
        let generators = Generators::built_in();
        let domain = BoundingBox::new(-88.0, 29.0, -87.0, 30.0).unwrap();
        let bathymetry = sloping();
        let ctx = GeneratorContext {
            domain,
            bathymetry: &bathymetry,
        };
        let g = generators.get("eddy").unwrap();
        let mut p = g.preset_params(&domain, 1);
        p.insert("radius_km".into(), Value::from(25));
        let err = g.build(&p, &ctx).err().unwrap().to_string();
        assert!(err.contains("eddy") && err.contains("radius_km"), "{err}");
    }
}
