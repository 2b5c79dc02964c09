//! Controlled OSSE generators: closed-form reference fields with a degraded planner prior,
//! an uncertainty, and a sampling value derived from the uncertainty. Each is seeded; the
//! seed fixes the unknown parts of the truth (meander phase, feature offsets, mode phases),
//! never the formula, and every formula is in its module's documentation:
//!
//! * [`front`]: a meandering cross-shelf front;
//! * [`features`]: a drifting warm-core eddy, and a river plume;
//! * [`fields`]: a multiscale field (a sum of seeded modes), and a bathymetry-linked field
//!   that follows the isobaths.
//!
//! Evaluator difficulty is a choice ([`OsseOptions`]): `roughness` adds seeded small-scale
//! modes to the reference only (the planner knows their variance, which enters σ, but not
//! their phases), and observation noise is set on the mission's sensor. With neither, the
//! fields are smooth and a good prior leaves little to reconstruct, as in the design
//! paper's saturated evaluator.
//!
//! The sampling value V is σ scaled to [0, 1] over the grid, so the planner-visible value
//! is where the planner's own uncertainty is largest.
//!
//! Generators are looked up by name in a [`Generators`] registry ([`generator`]), which a
//! generator defined outside this crate joins with [`Generators::with`].

pub mod features;
pub mod fields;
pub mod front;
pub mod generator;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

pub use features::{EddyGenerator, EddyParams, PlumeGenerator, PlumeParams};
pub use fields::{BathyLinkedGenerator, BathyLinkedParams, Modes, MultiscaleGenerator, MultiscaleParams};
pub use front::{FrontGenerator, FrontParams};
pub use generator::{ErasedGenerator, Generator, GeneratorContext, Generators, Truth};

use super::{Environment, EnvironmentError, Objective, QcSpec, ScalarField};
use crate::foundation::geo::{LocalMetric, LonLat};
use crate::foundation::grid::{Axes4, Field4, SupportPolicy};
use crate::foundation::provenance::Provenance;
use crate::science::reference::ReferenceField;
use crate::world::bathymetry::Bathymetry;

impl Generators {
    /// The five generators of this crate, in the order the page lists them: front,
    /// eddy, plume, multiscale and bathymetry-linked.
    pub fn built_in() -> Self {
        Self::new(vec![
            Box::new(FrontGenerator),
            Box::new(EddyGenerator),
            Box::new(PlumeGenerator),
            Box::new(MultiscaleGenerator),
            Box::new(BathyLinkedGenerator),
        ])
    }
}

/// Which generator, with its parameters beside its name (`{"generator": "front",
/// "width_m": 8000.0, ...}` in files); the generator parses and checks them when it builds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OsseSpec {
    /// A name in the [`Generators`] registry.
    pub generator: String,
    /// The generator's parameters.
    #[serde(flatten)]
    pub params: Map<String, Value>,
}

impl OsseSpec {
    /// The spec of generator `G` with typed parameters.
    ///
    /// ```
    /// use glider_core::foundation::geo::BoundingBox;
    /// use glider_core::science::environment::osse::{EddyGenerator, Generator, OsseSpec};
    /// let d = BoundingBox::new(-88.0, 29.0, -87.0, 30.0).unwrap();
    /// let spec = OsseSpec::of::<EddyGenerator>(&EddyGenerator.preset(&d, 7));
    /// assert_eq!(spec.generator, "eddy");
    /// assert_eq!(spec.params["seed"], 7);
    /// ```
    pub fn of<G: Generator>(params: &G::Params) -> Self {
        let params = match serde_json::to_value(params) {
            Ok(Value::Object(m)) => m,
            _ => Map::new(),
        };
        Self {
            generator: G::NAME.to_owned(),
            params,
        }
    }
}

/// Unresolved small-scale structure added to the reference only.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Roughness {
    /// Standard deviation of the added field (variable units).
    pub std: f64,
    /// Shortest wavelength (m).
    pub min_wavelength_m: f64,
    /// Longest wavelength (m).
    pub max_wavelength_m: f64,
    /// Number of modes.
    pub modes: u32,
    /// Seed of the mode directions and phases.
    pub seed: u64,
}

/// Options that make the evaluation harder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct OsseOptions {
    /// Small-scale structure in the reference the prior does not have.
    pub roughness: Option<Roughness>,
}

/// Uncertainty from feature-position uncertainty: σ = √(σ₀² + (L·|∇prior|)²), the
/// horizontal gradient taken by central differences 200 m apart.
pub(crate) fn gradient_sigma(prior: impl Fn(LonLat) -> f64, q: LonLat, position_uncertainty_m: f64, floor: f64) -> f64 {
    let (e, n) = LocalMetric::new(q.lat_rad).at(q.lat_rad);
    let h = 100.0;
    let (dl, dp) = (h / e, h / n);
    let gx =
        (prior(LonLat::new(q.lon_rad + dl, q.lat_rad)) - prior(LonLat::new(q.lon_rad - dl, q.lat_rad))) / (2.0 * h);
    let gy =
        (prior(LonLat::new(q.lon_rad, q.lat_rad + dp)) - prior(LonLat::new(q.lon_rad, q.lat_rad - dp))) / (2.0 * h);
    let spread = position_uncertainty_m * (gx * gx + gy * gy).sqrt();
    (floor * floor + spread * spread).sqrt()
}

/// Builds a complete environment on `axes` from the generator `spec` names in
/// `generators`. `bathy` is what the generator may read of the seabed.
#[allow(clippy::too_many_arguments)]
pub fn environment(
    generators: &Generators,
    spec: &OsseSpec,
    options: &OsseOptions,
    bathy: &Bathymetry,
    axes: Axes4,
    objective: Objective,
    qc: QcSpec,
    variable: &str,
    units: &str,
) -> Result<Environment, EnvironmentError> {
    let g = &axes.geometry;
    let domain = crate::foundation::geo::BoundingBox {
        west_deg: g.lon.start,
        south_deg: g.lat.start,
        east_deg: g.lon.end(),
        north_deg: g.lat.end(),
    };
    let ctx = GeneratorContext {
        domain,
        bathymetry: bathy,
    };
    let (params, generator) = generators.get(&spec.generator)?.build(&spec.params, &ctx)?;
    // The provenance records the parameters as the generator writes them.
    let spec = &OsseSpec {
        generator: spec.generator.clone(),
        params,
    };
    let centre =
        crate::foundation::geo::GeoPoint::new(0.5 * (g.lon.start + g.lon.end()), 0.5 * (g.lat.start + g.lat.end()));
    let origin = centre
        .to_lonlat("grid centre")
        .map_err(|_| EnvironmentError::BadValue {
            field: "axes",
            value: centre.lat_deg,
            reason: "centre is not a valid position",
        })?;
    let rough = match &options.roughness {
        Some(r) => Some(
            Modes::new(r.std, r.min_wavelength_m, r.max_wavelength_m, r.modes, 1.0, r.seed)?
                .centred(origin, (0.0, 0.0)),
        ),
        None => None,
    };
    let rough_var = options.roughness.as_ref().map_or(0.0, |r| r.std * r.std);
    let grid_err = |role| move |source| EnvironmentError::Grid { role, source };
    let policy = SupportPolicy::default();
    let reference = Field4::from_fn("reference", axes.clone(), |q, z, t| {
        generator.reference(q, z, t) + rough.as_ref().map_or(0.0, |m| m.value(q, t))
    })
    .map_err(grid_err("reference"))?;
    let prior =
        Field4::from_fn("prior", axes.clone(), |q, z, t| generator.prior(q, z, t)).map_err(grid_err("prior"))?;
    let sigma = Field4::from_fn("uncertainty", axes.clone(), |q, z, t| {
        let s = generator.sigma(q, z, t);
        (s * s + rough_var).sqrt()
    })
    .map_err(grid_err("uncertainty"))?;
    let max_sigma = sigma.values.iter().copied().fold(0.0f32, f32::max);
    let value = Field4 {
        axes,
        values: sigma
            .values
            .iter()
            .map(|s| if max_sigma > 0.0 { s / max_sigma } else { 0.0 })
            .collect(),
    };
    let provenance = Provenance::generator("osse", &serde_json::json!({ "spec": spec, "options": options }));
    Environment::new(
        variable.to_owned(),
        units.to_owned(),
        ReferenceField::new(reference, policy, provenance.clone()).map_err(grid_err("reference"))?,
        ScalarField { field: prior, policy },
        ScalarField { field: sigma, policy },
        ScalarField { field: value, policy },
        objective,
        qc,
        provenance,
    )
}
