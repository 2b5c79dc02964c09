//! `glider_range._glider_range`: the Python binding's native module, thin newtypes over the
//! same Rust core the CLI and the page run, so a run from Python has the CLI's fingerprint.
//! Episodes (built-in, from a file, or a seeded family's ocean), runs with a built-in
//! planner or an experiment spec (the GIL released while the core flies), results with their
//! metrics, fingerprint and artifact files. Core errors become one of four exception classes
//! here, once, carrying the core's message: `GliderRangeError` and its subclasses
//! `InputError` (a file, spec or id that cannot be used), `PlanError` (no feasible plan:
//! preflight, planner or plan refused) and `RunError` (the engine or the artifacts).
//! The Python package (`glider_range/__init__.py`) adds the idiomatic layer.

use glider_core::foundation::canonical::to_canonical_json;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::{Episode as CoreEpisode, EpisodePack};
use glider_core::pipeline::experiment::{DesignError, ExperimentSpec};
use glider_core::pipeline::families;
use glider_core::pipeline::run::{ExperimentError, RunOptions, mission_for, run_plan, run_planner, sealed_view};
use glider_core::planning::planners;
use glider_core::vehicle::mission::DivePreset;
use glider_formats::builtin;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

mod outside;
mod session;

use std::sync::Arc;

create_exception!(
    _glider_range,
    GliderRangeError,
    PyException,
    "Any error of glider-range; the message is the core's."
);
create_exception!(
    _glider_range,
    InputError,
    GliderRangeError,
    "A file, spec, id or value that cannot be used."
);
create_exception!(
    _glider_range,
    PlanError,
    GliderRangeError,
    "No feasible plan: preflight, the planner or the plan refused."
);
create_exception!(
    _glider_range,
    RunError,
    GliderRangeError,
    "The engine or the artifacts failed."
);

fn input(e: impl core::fmt::Display) -> PyErr {
    InputError::new_err(e.to_string())
}

pub(crate) fn experiment(e: ExperimentError) -> PyErr {
    let text = e.to_string();
    match e {
        ExperimentError::Preflight(_) | ExperimentError::Planner(_) | ExperimentError::Plan(_) => {
            PlanError::new_err(text)
        }
        ExperimentError::Segments(_) => InputError::new_err(text),
        _ => RunError::new_err(text),
    }
}

fn design(e: DesignError) -> PyErr {
    match e {
        DesignError::Experiment(e) => experiment(e),
        DesignError::Planner(e) => PlanError::new_err(e.to_string()),
        other => input(other),
    }
}

/// A seed argument: a whole number from 0 to 2^64 − 1, or an `InputError` naming it
/// (pyo3's own conversion said `OverflowError: can't convert negative int to unsigned`).
pub(crate) struct Seed(pub u64);

impl<'py> FromPyObject<'py> for Seed {
    fn extract_bound(ob: &Bound<'py, PyAny>) -> PyResult<Self> {
        ob.extract::<u64>().map(Seed).map_err(|_| {
            let shown = ob.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string());
            InputError::new_err(format!("seed {shown} must be a whole number from 0 to 2^64 - 1"))
        })
    }
}

pub(crate) fn dive(name: Option<&str>) -> PyResult<Option<DivePreset>> {
    name.map(|d| d.parse::<DivePreset>().map_err(input)).transpose()
}

/// A validated episode: the frozen inputs of an experiment.
#[pyclass(module = "glider_range._glider_range", frozen)]
pub(crate) struct Episode(Arc<CoreEpisode>);

#[pymethods]
impl Episode {
    /// A built-in episode by id (`csf`, `dse`).
    #[staticmethod]
    fn builtin(id: &str) -> PyResult<Self> {
        let text = builtin::episode_json(id).map_err(input)?;
        Ok(Self(Arc::new(CoreEpisode::from_json(text).map_err(input)?)))
    }

    /// An episode from its `episode.json` text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        Ok(Self(Arc::new(CoreEpisode::from_json(text).map_err(input)?)))
    }

    /// Ocean `seed` of a seeded family (`csf-seeded`, `dse-forecast`, …), as `glider-range
    /// bench` builds it.
    #[staticmethod]
    #[pyo3(signature = (family, seed, forecast_error = families::DEFAULT_FORECAST_ERROR))]
    fn family(py: Python<'_>, family: &str, seed: Seed, forecast_error: f64) -> PyResult<Self> {
        let seed = seed.0;
        let pack: EpisodePack = py
            .allow_threads(|| {
                let relief = builtin::source_relief().map_err(|e| e.to_string())?;
                families::build(family, seed, forecast_error, &relief).map_err(|e| e.to_string())
            })
            .map_err(InputError::new_err)?;
        Ok(Self(Arc::new(CoreEpisode::from_pack(pack).map_err(input)?)))
    }

    /// Episode id.
    #[getter]
    fn id(&self) -> String {
        self.0.id().to_owned()
    }

    /// SHA-256 of the canonical pack: the input fingerprint.
    #[getter]
    fn digest(&self) -> String {
        self.0.digest().to_owned()
    }

    /// The pack as JSON text (`episode.json`).
    fn to_json(&self) -> PyResult<String> {
        to_canonical_json(self.0.pack()).map_err(|e| RunError::new_err(e.to_string()))
    }

    /// Pickled as its pack's canonical JSON, so an episode crosses to a process pool's
    /// workers and comes back with the same digest.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((py.get_type::<Self>().getattr("from_json")?, (self.to_json()?,)))
    }

    /// The sealed planner view of the episode's mission (with a dive preset if given) as
    /// JSON text: exactly `planner-view.json`, what an outside planner is given.
    #[pyo3(signature = (dive = None))]
    fn planner_view(&self, dive: Option<&str>) -> PyResult<String> {
        let options = RunOptions {
            dive: self::dive(dive)?,
            ..RunOptions::default()
        };
        let mission = mission_for(&self.0, options);
        let view = sealed_view(&self.0, &mission).map_err(experiment)?;
        view.to_file().map_err(|e| RunError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!("Episode({:?}, digest={:?})", self.0.id(), self.0.digest())
    }
}

/// A scored mission: metrics, fingerprint and its artifact files.
#[pyclass(module = "glider_range._glider_range", frozen)]
pub(crate) struct RunResult(MissionResult);

#[pymethods]
impl RunResult {
    /// A result from its artifact files (as [`RunResult::files`] gives them), with the
    /// manifest's checksums and the fingerprint checked.
    #[staticmethod]
    fn from_files(files: &Bound<'_, PyDict>) -> PyResult<Self> {
        // Borrowed from the `bytes` objects (a `Vec<u8>` would be read a byte at a time).
        let mut owned = Vec::with_capacity(files.len());
        for (name, data) in files.iter() {
            owned.push((name.extract::<String>()?, data.downcast_into::<PyBytes>()?));
        }
        let borrowed: Vec<(&str, &[u8])> = owned.iter().map(|(n, b)| (n.as_str(), b.as_bytes())).collect();
        MissionResult::from_artifacts(&borrowed).map(Self).map_err(input)
    }

    /// Pickled as its artifact files, so a result comes back from a process pool's worker.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyDict>,))> {
        Ok((py.get_type::<Self>().getattr("from_files")?, (self.files(py)?,)))
    }

    /// SHA-256 over every input and result: equal runs have equal fingerprints.
    #[getter]
    fn fingerprint(&self) -> String {
        self.0.fingerprint.clone()
    }

    /// The metrics as JSON text (operational, dive and science).
    fn metrics_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.0.metrics).map_err(|e| RunError::new_err(e.to_string()))
    }

    /// Every artifact file (`result.json`, `track.csv`, `observations.csv`, …) by name.
    fn files<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for f in self.0.export().map_err(|e| RunError::new_err(e.to_string()))? {
            out.set_item(f.name, PyBytes::new(py, &f.bytes))?;
        }
        Ok(out)
    }

    /// The executed trajectory as CF-1.8 NetCDF (`trajectory.nc`, what `glider-range run
    /// --out` writes beside the artifacts; a copy of `track.csv`, outside the manifest).
    fn trajectory_netcdf<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = glider_formats::trajectory_netcdf::write_trajectory_netcdf(&self.0)
            .map_err(|e| RunError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// The run as a checksummed bundle (`bundle.zip`, what `glider-range run --bundle`
    /// and the page's "Download bundle" write) of `episode`, the episode it flew.
    fn bundle<'py>(&self, py: Python<'py>, episode: &Episode) -> PyResult<Bound<'py, PyBytes>> {
        let bytes =
            glider_formats::bundle::write_bundle(&episode.0, &self.0).map_err(|e| RunError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    fn __repr__(&self) -> String {
        format!("RunResult(fingerprint={:?})", self.0.fingerprint)
    }
}

/// Flies `episode` with built-in planner `planner` and `seed`, as `glider-range run
/// --episode … --planner … --seed …` does (a dive preset if given; plans across land refused
/// unless `check_plan` is false). The GIL is released while the core flies.
#[pyfunction]
#[pyo3(signature = (episode, planner = "direct", seed = Seed(1), dive = None, check_plan = true))]
fn run(
    py: Python<'_>,
    episode: &Episode,
    planner: &str,
    seed: Seed,
    dive: Option<&str>,
    check_plan: bool,
) -> PyResult<RunResult> {
    let options = RunOptions {
        dive: self::dive(dive)?,
        check_plan,
        flight: None,
    };
    let result = py.allow_threads(|| {
        let planner = planners::by_id(planner)?;
        run_planner(&episode.0, planner.as_ref(), seed.0, options)
    });
    Ok(RunResult(result.map_err(experiment)?))
}

/// Flies `episode` with a Python planner behind the package's adapter
/// (`glider_range/_planner.py`), as `glider-range run --planner-cmd` flies a planner
/// process: the same answers give the same fingerprint.
#[pyfunction]
#[pyo3(signature = (episode, adapter, seed = Seed(1), dive = None, check_plan = true))]
fn run_object(
    py: Python<'_>,
    episode: &Episode,
    adapter: &Bound<'_, PyAny>,
    seed: Seed,
    dive: Option<&str>,
    check_plan: bool,
) -> PyResult<RunResult> {
    let options = RunOptions {
        dive: self::dive(dive)?,
        check_plan,
        flight: None,
    };
    let mission = mission_for(&episode.0, options);
    outside::fly(py, &episode.0, mission, adapter, seed.0, options).map(RunResult)
}

/// Flies `episode` with a plan file's bytes (`plan.json`, GeoJSON or CSV; `name` tells
/// which, by its extension), as `glider-range run --plan FILE` does.
#[pyfunction]
#[pyo3(signature = (episode, name, bytes, dive = None, check_plan = true))]
fn run_plan_file(
    py: Python<'_>,
    episode: &Episode,
    name: &str,
    bytes: &[u8],
    dive: Option<&str>,
    check_plan: bool,
) -> PyResult<RunResult> {
    let options = RunOptions {
        dive: self::dive(dive)?,
        check_plan,
        flight: None,
    };
    let mission = mission_for(&episode.0, options);
    let first = mission.fleet.first().map(|g| g.id.clone()).unwrap_or_default();
    let fleet = glider_formats::plan_import::read_plan(name, bytes, &first, &mission.waypoints).map_err(input)?;
    if fleet.plans.is_empty() {
        return Err(InputError::new_err(format!("{name} has no plans")));
    }
    let planner = fleet.planner_ref();
    let result = py.allow_threads(|| run_plan(&episode.0, mission, fleet, planner, options));
    Ok(RunResult(result.map_err(experiment)?))
}

/// Builds and flies an experiment spec (JSON text), as `glider-range run --spec` does: its
/// episode and its result. With `adapter`, a Python planner plans the spec's mission
/// instead of the spec's route, as `run --spec SPEC --planner-cmd CMD` does.
#[pyfunction]
#[pyo3(signature = (spec, adapter = None, seed = Seed(1)))]
fn run_spec(
    py: Python<'_>,
    spec: &str,
    adapter: Option<&Bound<'_, PyAny>>,
    seed: Seed,
) -> PyResult<(Episode, RunResult)> {
    let spec = ExperimentSpec::from_json(spec).map_err(design)?;
    let episode = py
        .allow_threads(|| -> Result<CoreEpisode, DesignError> {
            let text = builtin::episode_json(&spec.base).map_err(|e| DesignError::Parse(e.to_string()))?;
            let base: EpisodePack = serde_json::from_str(text).map_err(|e| DesignError::Parse(e.to_string()))?;
            let relief = builtin::source_relief().map_err(|e| DesignError::Parse(e.to_string()))?;
            spec.episode(&base, &relief)
        })
        .map_err(design)?;
    let result = match adapter {
        None => py.allow_threads(|| spec.run(&episode)).map_err(design)?,
        Some(adapter) => {
            let options = RunOptions {
                check_plan: spec.check_plan,
                ..RunOptions::default()
            };
            outside::fly(py, &episode, spec.flown_mission(), adapter, seed.0, options)?
        }
    };
    Ok((Episode(Arc::new(episode)), RunResult(result)))
}

/// The built-in episodes' ids.
#[pyfunction]
fn episodes() -> Vec<&'static str> {
    builtin::ids()
}

/// The built-in planners' ids, in the registry's order.
#[pyfunction]
fn planner_ids() -> Vec<&'static str> {
    planners::built_in().iter().map(|p| p.id()).collect()
}

/// The planner seed `glider-range bench` gives the planners of a seeded family's ocean
/// `seed` (so that a planner cannot rebuild the truth from the family's formulas).
#[pyfunction]
fn planner_seed(seed: Seed) -> u64 {
    families::planner_seed(seed.0)
}

/// Every seeded family's id.
#[pyfunction]
fn family_ids() -> Vec<String> {
    families::all_families()
}

/// Refuses a forecast error level no family takes (`InputError`), as `Episode.family` would.
#[pyfunction]
fn check_forecast_error(e: f64) -> PyResult<()> {
    families::forecast_error_check(e).map_err(InputError::new_err)
}

/// Whether a family's episode depends on the forecast error level (its planners see a
/// forecast: `-forecast`, `-daily`).
#[pyfunction]
fn family_takes_forecast_error(family: &str) -> bool {
    families::takes_forecast_error(family)
}

/// The dive policy presets' names (`fixed`, `shallow`, `deep`).
#[pyfunction]
fn dive_ids() -> Vec<&'static str> {
    DivePreset::ALL.iter().map(|d| d.name()).collect()
}

#[pymodule]
fn _glider_range(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("GliderRangeError", py.get_type::<GliderRangeError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("PlanError", py.get_type::<PlanError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    m.add_class::<Episode>()?;
    m.add_class::<RunResult>()?;
    m.add_class::<session::Session>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_spec, m)?)?;
    m.add_function(wrap_pyfunction!(run_object, m)?)?;
    m.add_function(wrap_pyfunction!(run_plan_file, m)?)?;
    m.add_function(wrap_pyfunction!(episodes, m)?)?;
    m.add_function(wrap_pyfunction!(planner_ids, m)?)?;
    m.add_function(wrap_pyfunction!(family_ids, m)?)?;
    m.add_function(wrap_pyfunction!(family_takes_forecast_error, m)?)?;
    m.add_function(wrap_pyfunction!(check_forecast_error, m)?)?;
    m.add_function(wrap_pyfunction!(dive_ids, m)?)?;
    m.add_function(wrap_pyfunction!(planner_seed, m)?)?;
    Ok(())
}
