//! The Science stage of an experiment spec: the environment a [`ScienceChoice`] gives on
//! the mission window — the base's frozen one, a flat field (science off), a generated
//! OSSE, or a field imported from a file as the hidden reference with its level means as
//! the prior.

use serde::{Deserialize, Serialize};

use super::{DesignError, ExperimentSpec, ScienceChoice};
use crate::foundation::grid::{Axes4, Field4, GridError, GridGeometry};
use crate::foundation::provenance::Provenance;
use crate::pipeline::episode::EpisodePack;
use crate::pipeline::frozen::lattice_for;
use crate::science::environment::osse::{Generators, OsseOptions, environment as osse_environment};
use crate::science::environment::{Environment, EnvironmentError, Objective, ScalarField};
use crate::science::reference::ReferenceField;
use crate::world::bathymetry::Bathymetry;

/// Step of the science grid generated for a window (degrees), as the frozen episodes use.
const SCIENCE_STEP_DEG: f64 = 0.04;

/// A scalar field read from a file, with where it came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ImportedField {
    /// Values on (time, depth, lat, lon), in the environment's units.
    pub field: Field4,
    /// File, SHA-256, variable, window and conversions.
    pub provenance: Provenance,
}

/// The horizontal mean of each (time, depth) level spread over the level: a climatological
/// prior with the field's profile and none of its horizontal structure.
///
/// ```
/// use glider_core::pipeline::experiment::level_means;
/// use glider_core::foundation::grid::{Axes4, Field4, GridGeometry, PointsAxis, RegularAxis};
/// let geometry = GridGeometry { lon: RegularAxis::new("lon", 0.0, 1.0, 2).unwrap(), lat: RegularAxis::new("lat", 0.0, 1.0, 1).unwrap() };
/// let axes = Axes4 { time_s: PointsAxis::single(0.0), depth_m: PointsAxis::new("depth", vec![0.0, 10.0]).unwrap(), geometry };
/// let f = Field4::new("t", axes, vec![1.0, 3.0, 10.0, f32::NAN]).unwrap();
/// assert_eq!(level_means(&f).unwrap().values, vec![2.0, 2.0, 10.0, 10.0]);
/// ```
pub fn level_means(f: &Field4) -> Result<Field4, GridError> {
    let plane = f.axes.geometry.cells().max(1);
    let mut values = f.values.clone();
    for level in values.chunks_mut(plane) {
        let finite: Vec<f64> = level.iter().filter(|v| v.is_finite()).map(|&v| f64::from(v)).collect();
        #[allow(clippy::cast_possible_truncation)]
        let mean = if finite.is_empty() {
            f32::NAN
        } else {
            (finite.iter().sum::<f64>() / finite.len() as f64) as f32
        };
        level.iter_mut().for_each(|v| *v = mean);
    }
    Field4::new("prior", f.axes.clone(), values)
}

/// The environment of `spec`'s Science stage on its window, with the spec's evaluator
/// kernel and prior error level when it gives them.
pub(super) fn environment(
    spec: &ExperimentSpec,
    base: &EpisodePack,
    bathymetry: &Bathymetry,
    generators: &Generators,
) -> Result<Environment, DesignError> {
    let mut env = stage_environment(spec, base, bathymetry, generators)?;
    if spec.prior_bias_only {
        env = env.with_bias_only_prior()?;
    }
    if let Some(level) = spec.prior_error {
        env = env.with_prior_error(level)?;
    }
    if let Some(kernel) = spec.kernel {
        env.objective.kernel = kernel;
        env.validate()?;
    }
    Ok(env)
}

fn stage_environment(
    spec: &ExperimentSpec,
    base: &EpisodePack,
    bathymetry: &Bathymetry,
    generators: &Generators,
) -> Result<Environment, DesignError> {
    let env = &base.environment;
    let axes = |g: GridGeometry| Axes4 {
        time_s: env.prior.field.axes.time_s.clone(),
        depth_m: env.prior.field.axes.depth_m.clone(),
        geometry: g,
    };
    let objective = Objective {
        lattice: lattice_for(
            &spec.region.domain,
            env.objective.lattice.depths_m.clone(),
            env.objective.lattice.time_s,
        )?,
        ..env.objective.clone()
    };
    Ok(match &spec.science {
        ScienceChoice::Frozen {} => env.clone(),
        ScienceChoice::Imported {
            reference,
            prior,
            uncertainty,
            sampling_value,
        } => {
            let grid = |role| move |source| EnvironmentError::Grid { role, source };
            let policy = env.prior.policy;
            let (prior_field, prior_from) = match prior {
                Some(p) => (p.field.clone(), p.provenance.clone()),
                None => (
                    level_means(&reference.field).map_err(grid("prior"))?,
                    Provenance::derived("horizontal mean per depth and time", vec![reference.provenance.clone()]),
                ),
            };
            let sealed = ReferenceField::new(reference.field.clone(), policy, reference.provenance.clone())
                .map_err(grid("reference"))?;
            let mut e = env.clone().with_reference(sealed)?;
            e.prior = ScalarField {
                field: prior_field,
                policy,
            };
            e.objective = objective;
            let mut from = vec![env.provenance.clone(), reference.provenance.clone(), prior_from];
            let mut what = String::from("reference imported; prior imported or its level means");
            for (name, side, role) in [
                ("uncertainty", uncertainty, &mut e.uncertainty),
                ("sampling value", sampling_value, &mut e.sampling_value),
            ] {
                if let Some(f) = side {
                    *role = ScalarField {
                        field: f.field.clone(),
                        policy,
                    };
                    from.push(f.provenance.clone());
                    what.push_str(&format!("; {name} imported"));
                }
            }
            e.provenance = Provenance::derived(&what, from);
            e.validate()?;
            e
        }
        ScienceChoice::Osse { spec: osse, roughness } => osse_environment(
            generators,
            osse,
            &OsseOptions {
                roughness: roughness.clone(),
            },
            bathymetry,
            axes(GridGeometry::covering(&spec.region.domain, SCIENCE_STEP_DEG)?),
            objective,
            env.qc,
            &env.variable,
            &env.units,
        )?,
        ScienceChoice::Off {} => {
            let a = axes(GridGeometry::covering(&spec.region.domain, 4.0 * SCIENCE_STEP_DEG)?);
            let flat = |name: &str, v: f64| Field4::from_fn(name, a.clone(), |_, _, _| v);
            let grid = |role| move |source| EnvironmentError::Grid { role, source };
            let provenance = Provenance::generator("science_off", &serde_json::json!({ "value": 0.0 }));
            let policy = env.prior.policy;
            Environment::new(
                env.variable.clone(),
                env.units.clone(),
                ReferenceField::new(flat("reference", 0.0)?, policy, provenance.clone()).map_err(grid("reference"))?,
                ScalarField {
                    field: flat("prior", 0.0)?,
                    policy,
                },
                ScalarField {
                    field: flat("uncertainty", 0.0)?,
                    policy,
                },
                ScalarField {
                    field: flat("sampling_value", 0.0)?,
                    policy,
                },
                objective,
                crate::science::environment::QcSpec {
                    valid_min: -1.0,
                    valid_max: 1.0,
                },
                provenance,
            )?
        }
    })
}
