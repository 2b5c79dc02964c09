//! The experiment a user builds tab by tab: an [`ExperimentSpec`] names a frozen base
//! episode and says, stage by stage, what to keep and what to change — the mission
//! window and its grid (Bathymetry), the currents, the science field, the segments, the
//! mission, and the route. [`ExperimentSpec::build`] turns it into an [`EpisodePack`]
//! (the frozen inputs, with a digest), and [`ExperimentSpec::run`] flies it through the
//! common engine, sensor and evaluator.
//!
//! The page, the URL hash and `glider-range run --spec` all carry this one document, so
//! the same spec gives the same pack digest and the same fingerprint everywhere. A spec
//! that changes nothing ([`ExperimentSpec::from_pack`]) rebuilds its base pack exactly.
//!
//! ```
//! use glider_core::pipeline::{experiment::ExperimentSpec, episode::{Episode, EpisodePack}};
//! # let json = include_str!("../../../../../episodes/csf/episode.json");
//! let base: EpisodePack = serde_json::from_str(json).unwrap();
//! let spec = ExperimentSpec::from_pack(&base);
//! // Unchanged stages reuse the base's frozen objects, so no source relief is needed.
//! let pack = spec.build(&base, &base.bathymetry).unwrap();
//! assert_eq!(pack, base);
//! ```

use serde::{Deserialize, Serialize};

use crate::foundation::geo::{BoundingBox, GeoError};
use crate::foundation::grid::GridError;
use crate::pipeline::artifact::MissionResult;
use crate::pipeline::closed_loop::{ClosedLoop, RecordedAnswer, Replay};
use crate::pipeline::episode::{EPISODE_FORMAT, Episode, EpisodeError, EpisodePack};
use crate::pipeline::run::{ExperimentError, RunOptions, plan_mission, run_closed_loop, run_plan};
use crate::planning::planners::{self, PlannerError};
use crate::planning::segments::SegmentSpec;
use crate::science::environment::osse::{Generators, OsseSpec, Roughness};
use crate::science::environment::{EnvironmentError, Kernel};
use crate::vehicle::mission::MissionSpec;
use crate::vehicle::plan::{FleetPlan, PlannerRef};
use crate::world::bathymetry::{Bathymetry, BathymetryError, MaskSpec, NoGoZone, Reconstruction};
use crate::world::currents::{AnalyticCurrent, CurrentError, CurrentModel, CurrentSpec, ForecastSpec, GriddedCurrent};

mod presets;
mod region;
mod science;
pub use presets::{CURRENT_PRESETS, current_preset, science_preset};
pub use science::{ImportedField, level_means};

/// Format tag of an experiment spec.
pub const EXPERIMENT_FORMAT: &str = "glider-range-experiment/1";

/// Most nodes a mission depth grid may have (a 4° box at 0.002°).
pub const MAX_REGION_CELLS: usize = 4_000_000;

/// Finest and coarsest mission grid steps (degrees).
pub const RESOLUTION_RANGE_DEG: (f64, f64) = (0.002, 0.25);

/// Narrowest mission window side (degrees): the evaluation lattice is inset 0.05°.
pub const MIN_WINDOW_DEG: f64 = 0.2;

/// Everything a user chose, stage by stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ExperimentSpec {
    /// Must equal [`EXPERIMENT_FORMAT`].
    pub format: String,
    /// The frozen episode this experiment starts from (`csf`, `dse`).
    pub base: String,
    /// Bathymetry tab: mission window, grid and masks.
    pub region: RegionSpec,
    /// Currents tab.
    pub currents: CurrentsChoice,
    /// Currents tab: planners see a forecast made from the currents by the documented
    /// error model, not the currents themselves; none, they see the currents (or the base's
    /// own forecast, with its frozen currents).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forecast: Option<ForecastSpec>,
    /// Science tab.
    pub science: ScienceChoice,
    /// Science tab: the evaluator's reconstruction kernel; none, the science stage's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kernel: Option<Kernel>,
    /// Science tab: the prior's error level `e` against the reference: the prior becomes
    /// reference + e·(prior − reference) and its uncertainty e·σ (1, or none: as the science
    /// stage gives it; 0: a perfect prior).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior_error: Option<f64>,
    /// Science tab: keep only the mean of the prior's error, so the prior is the reference
    /// plus one constant bias (applied before `prior_error`; see
    /// [`crate::science::prior_error`]).
    #[serde(default, skip_serializing_if = "core::ops::Not::not")]
    pub prior_bias_only: bool,
    /// Segments tab.
    #[serde(default)]
    pub segments: SegmentSpec,
    /// Mission tab: clock, fleet, vehicle, dive policy, sensor schedule.
    pub mission: MissionSpec,
    /// Routes tab.
    pub route: RouteChoice,
    /// Refuse plans that cross land or no-go zones (on by default); off, the engine
    /// flies them and reports the violation.
    #[serde(default = "default_true")]
    pub check_plan: bool,
}

fn default_true() -> bool {
    true
}

/// The mission window and how its depth grid and masks are made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// Mission window (degrees).
    pub domain: BoundingBox,
    /// Grid step of the mission depth grid (degrees).
    pub resolution_deg: f64,
    /// How the grid is resampled from the source relief.
    #[serde(default)]
    pub reconstruction: Reconstruction,
    /// Water shallower than this is off limits (m).
    pub shallow_threshold_m: f64,
    /// Named polygons the vehicle must not enter.
    #[serde(default)]
    pub no_go: Vec<NoGoZone>,
    /// A relief imported from the user's file (NetCDF or GeoTIFF, with its provenance)
    /// to cut the window from, instead of the base's source relief.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relief: Option<Box<Bathymetry>>,
}

/// Where the currents come from.
///
/// (A variant with no members is `{}`, so that it refuses members beside its tag:
/// see [`crate::foundation::json_path::from_str_strict`].)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "source", rename_all = "snake_case", deny_unknown_fields)]
pub enum CurrentsChoice {
    /// The base episode's frozen current pack, unchanged (its own grid, times, depths
    /// and support policy).
    Frozen {},
    /// Still water.
    Off {},
    /// A closed-form generator, evaluated exactly where the glider is.
    Analytic {
        /// The generator and its parameters.
        field: AnalyticCurrent,
    },
    /// A gridded field imported from a file (NetCDF/HDF5), with its provenance.
    Imported {
        /// The grid.
        field: Box<GriddedCurrent>,
    },
}

/// Where the science field comes from.
///
/// (A variant with no members is `{}`, so that it refuses members beside its tag:
/// see [`crate::foundation::json_path::from_str_strict`].)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "source", rename_all = "snake_case", deny_unknown_fields)]
pub enum ScienceChoice {
    /// The base episode's environment, unchanged.
    Frozen {},
    /// No science objective: a flat field, so only operational and dive metrics mean
    /// anything (skill is undefined, reported as none).
    Off {},
    /// A field imported from a file (NetCDF/HDF5) as the hidden reference, with the
    /// prior imported too or, by default, the reference's horizontal mean per depth and
    /// time (its profile without its horizontal structure). Uncertainty and sampling value
    /// are imported too or, by default, stay the base's.
    Imported {
        /// The reference, with its provenance.
        reference: Box<ImportedField>,
        /// The prior; `None` for the reference's level means.
        #[serde(default)]
        prior: Option<Box<ImportedField>>,
        /// The prior's uncertainty (a standard deviation, the environment's units); `None`
        /// keeps the base's.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        uncertainty: Option<Box<ImportedField>>,
        /// The sampling value (0–1); `None` keeps the base's.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        sampling_value: Option<Box<ImportedField>>,
    },
    /// A controlled OSSE generated on the mission window.
    Osse {
        /// Generator and parameters.
        #[cfg_attr(feature = "schema", schemars(with = "serde_json::Value"))]
        spec: OsseSpec,
        /// Structure in the reference the prior lacks.
        #[serde(default)]
        #[cfg_attr(feature = "schema", schemars(with = "Option<serde_json::Value>"))]
        roughness: Option<Roughness>,
    },
}

/// Where the route comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "source", rename_all = "snake_case", deny_unknown_fields)]
pub enum RouteChoice {
    /// A built-in planner.
    Planner {
        /// Planner id (`direct`, `science-astar`, ...).
        planner: String,
        /// Seed.
        seed: u64,
    },
    /// A given plan: drawn by hand or imported from an external planner; its
    /// provenance says which.
    Plan {
        /// One plan per glider.
        plan: FleetPlan,
        /// What a closed-loop planner answered at surfacings (the page's sandboxed
        /// planners), replayed when the spec is flown; none for an open-loop plan.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        answers: Vec<RecordedAnswer>,
    },
}

/// Why a spec cannot be built or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// Not JSON, or JSON of the wrong shape.
    #[error("experiment spec is not valid: {0}")]
    Parse(String),
    /// A member the spec does not have, at its path: a misspelt name would otherwise be
    /// ignored and the run flown without the change it meant.
    #[error(
        "experiment spec is not valid: `{path}` is not a field of the spec ({expected}; `glider-range spec` prints a whole one)"
    )]
    UnknownField {
        /// Where it is (`mission.fleet[0].vehicle.speeed_mps`).
        path: String,
        /// What would be taken there, as `serde` lists it.
        expected: String,
    },
    /// Wrong format tag.
    #[error("experiment format `{0}` is not supported (expected `{EXPERIMENT_FORMAT}`)")]
    Format(String),
    /// The spec names a different base than the pack it is built on.
    #[error("the spec starts from episode `{spec}`, not `{pack}`")]
    WrongBase {
        /// Base named in the spec.
        spec: String,
        /// Pack given.
        pack: String,
    },
    /// The window is invalid.
    #[error("mission window: {0}")]
    Window(#[from] GeoError),
    /// The window is too narrow for the evaluation lattice.
    #[error("mission window is {width_deg:.3}° × {height_deg:.3}°; each side must be at least {MIN_WINDOW_DEG}°")]
    WindowTooSmall {
        /// East–west extent.
        width_deg: f64,
        /// North–south extent.
        height_deg: f64,
    },
    /// The source relief does not cover the window.
    #[error("the relief ({source_box}) does not cover the mission window ({window})")]
    NotCovered {
        /// Source extent.
        source_box: String,
        /// Requested window.
        window: String,
    },
    /// Grid step out of range.
    #[error("grid resolution {0}° is outside {min}°..{max}°", min = RESOLUTION_RANGE_DEG.0, max = RESOLUTION_RANGE_DEG.1)]
    Resolution(f64),
    /// The grid would be too large.
    #[error(
        "the mission grid would have {cells} nodes (limit {MAX_REGION_CELLS}); choose a coarser resolution or a smaller window"
    )]
    TooManyCells {
        /// Nodes asked for.
        cells: usize,
    },
    /// Unknown preset name.
    #[error("unknown {kind} preset `{name}`; available: {available}")]
    UnknownPreset {
        /// `science` or `currents`.
        kind: &'static str,
        /// Name given.
        name: String,
        /// Names known.
        available: String,
    },
    /// A grid could not be built.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// Bathymetry or masks could not be built.
    #[error(transparent)]
    Bathymetry(#[from] BathymetryError),
    /// The currents are invalid.
    #[error("currents: {0}")]
    Currents(#[from] CurrentError),
    /// The science field could not be built.
    #[error(transparent)]
    Environment(#[from] EnvironmentError),
    /// The assembled pack is invalid.
    #[error(transparent)]
    Episode(#[from] EpisodeError),
    /// Unknown planner.
    #[error(transparent)]
    Planner(#[from] PlannerError),
    /// Preflight, planning, the plan or the run failed.
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
}

impl ExperimentSpec {
    /// The spec that changes nothing: every stage as the base pack has it, the
    /// direct planner with seed 1.
    pub fn from_pack(base: &EpisodePack) -> Self {
        let g = base.bathymetry.geometry();
        Self {
            format: EXPERIMENT_FORMAT.to_owned(),
            base: base.id.clone(),
            region: RegionSpec {
                domain: base.domain,
                resolution_deg: g.lon.step,
                reconstruction: Reconstruction::Bilinear,
                shallow_threshold_m: base.masks.shallow_threshold_m,
                no_go: base.masks.no_go.clone(),
                relief: None,
            },
            currents: CurrentsChoice::Frozen {},
            forecast: base.forecast,
            science: ScienceChoice::Frozen {},
            kernel: None,
            prior_error: None,
            prior_bias_only: false,
            segments: base.segments.clone(),
            mission: base.mission.clone(),
            route: RouteChoice::Planner {
                planner: "direct".to_owned(),
                seed: 1,
            },
            check_plan: true,
        }
    }

    /// Parses a spec and checks its format tag. A value of the wrong shape is named by its
    /// path in the spec (`segments.count`), which a page's or script's user can find, and
    /// the line and column only locate it in a file; so is a member the spec does not have
    /// (`mission.fleet[0].vehicle.speeed_mps`), which is refused, not ignored.
    pub fn from_json(text: &str) -> Result<Self, DesignError> {
        use crate::foundation::json_path::{StrictError, from_str_strict};
        let spec: Self = from_str_strict(text).map_err(|e| match e {
            StrictError::Parse(message) => DesignError::Parse(message),
            StrictError::UnknownField { path, expected } => DesignError::UnknownField { path, expected },
        })?;
        if spec.format != EXPERIMENT_FORMAT {
            return Err(DesignError::Format(spec.format));
        }
        Ok(spec)
    }

    /// Whether the mission grid is the base pack's own (same window, step and method).
    pub fn keeps_base_grid(&self, base: &EpisodePack) -> bool {
        self.region.relief.is_none()
            && self.region.domain == base.domain
            && self.region.resolution_deg == base.bathymetry.geometry().lon.step
            && self.region.reconstruction == Reconstruction::Bilinear
    }

    /// Builds the frozen inputs (unvalidated; [`ExperimentSpec::episode`] validates and
    /// compiles them). `source` is the relief the window is cut from (the
    /// Gulf ETOPO5 grid for the built-in bases) unless the spec carries its own; it is
    /// read only when the grid changes.
    pub fn build(&self, base: &EpisodePack, source: &Bathymetry) -> Result<EpisodePack, DesignError> {
        self.build_with(base, source, &Generators::built_in())
    }

    /// [`ExperimentSpec::build`] with the OSSE generators looked up in `generators`
    /// (the built-in ones and any added with [`Generators::with`]).
    pub fn build_with(
        &self,
        base: &EpisodePack,
        source: &Bathymetry,
        generators: &Generators,
    ) -> Result<EpisodePack, DesignError> {
        if self.format != EXPERIMENT_FORMAT {
            return Err(DesignError::Format(self.format.clone()));
        }
        if self.base != base.id {
            return Err(DesignError::WrongBase {
                spec: self.base.clone(),
                pack: base.id.clone(),
            });
        }
        let bathymetry = region::bathymetry(self, base, source)?;
        let currents = match &self.currents {
            CurrentsChoice::Frozen {} => base.currents.clone(),
            CurrentsChoice::Off {} => CurrentSpec::Off {},
            CurrentsChoice::Analytic { field } => CurrentSpec::Analytic { field: field.clone() },
            CurrentsChoice::Imported { field } => CurrentSpec::Gridded { field: field.clone() },
        };
        CurrentModel::new(currents.clone())?;
        let environment = science::environment(self, base, &bathymetry, generators)?;
        let mut edits = Vec::new();
        if !self.keeps_base_grid(base) {
            edits.push("mission grid");
        }
        if self.region.shallow_threshold_m != base.masks.shallow_threshold_m || self.region.no_go != base.masks.no_go {
            edits.push("masks");
        }
        if self.currents != (CurrentsChoice::Frozen {}) {
            edits.push("currents");
        }
        if self.forecast != base.forecast {
            edits.push("forecast");
        }
        if self.science != (ScienceChoice::Frozen {})
            || self.kernel.is_some()
            || self.prior_error.is_some()
            || self.prior_bias_only
        {
            edits.push("science");
        }
        if self.segments != base.segments {
            edits.push("segments");
        }
        let (title, description) = if edits.is_empty() {
            (base.title.clone(), base.description.clone())
        } else {
            (
                format!("{} — edited: {}", base.title, edits.join(", ")),
                format!("{} Edited in an experiment: {}.", base.description, edits.join(", ")),
            )
        };
        let pack = EpisodePack {
            format: EPISODE_FORMAT.to_owned(),
            id: base.id.clone(),
            title,
            description,
            domain: self.region.domain,
            bathymetry,
            masks: MaskSpec {
                shallow_threshold_m: self.region.shallow_threshold_m,
                no_go: self.region.no_go.clone(),
            },
            // A base's forecast belongs to its currents: kept with them, dropped with them,
            // replaced by the spec's forecast.
            forecast_currents: match (&self.currents, &self.forecast) {
                (CurrentsChoice::Frozen {}, None) => base.forecast_currents.clone(),
                _ => None,
            },
            forecast: self.forecast,
            currents,
            environment,
            mission: base.mission.clone(),
            segments: self.segments.clone(),
        };
        Ok(pack)
    }

    /// [`ExperimentSpec::build`], then validated and compiled into an [`Episode`] ready to
    /// plan and run.
    pub fn episode(&self, base: &EpisodePack, source: &Bathymetry) -> Result<Episode, DesignError> {
        Ok(Episode::from_pack(self.build(base, source)?)?)
    }

    /// [`ExperimentSpec::episode`] with the OSSE generators of `generators`.
    pub fn episode_with(
        &self,
        base: &EpisodePack,
        source: &Bathymetry,
        generators: &Generators,
    ) -> Result<Episode, DesignError> {
        Ok(Episode::from_pack(self.build_with(base, source, generators)?)?)
    }

    /// The plan the route stage gives for `episode` (built from this spec), without
    /// running it, and who made it. The plan is preflighted and checked against land and
    /// no-go zones (unless `check_plan` is off), so a waypoint on land or a direct leg
    /// through a new no-go zone is refused here, before anything flies.
    pub fn plan(&self, episode: &Episode) -> Result<(FleetPlan, PlannerRef), DesignError> {
        let mission = self.flown_mission();
        let (plan, planner) = match &self.route {
            RouteChoice::Planner { planner, seed } => {
                let p = planners::by_id(planner)?;
                plan_mission(episode, &mission, p.as_ref(), *seed)?
            }
            RouteChoice::Plan { plan, .. } => {
                episode.preflight(&mission).map_err(ExperimentError::from)?;
                (plan.clone(), plan.planner_ref())
            }
        };
        if self.check_plan {
            plan.validate(&mission, episode.bathymetry(), episode.masks())
                .map_err(ExperimentError::from)?;
        } else {
            plan.check_values().map_err(ExperimentError::from)?;
        }
        Ok((plan, planner))
    }

    /// The spec's mission as it is flown: a flight-model glider's `speed_mps` is its
    /// trim's yo-mean speed ([`MissionSpec::with_flown_speeds`]), which planners and
    /// preflight then use.
    pub fn flown_mission(&self) -> MissionSpec {
        self.mission.clone().with_flown_speeds()
    }

    /// Plans (or takes the given plan) and flies the mission on `episode`, which must
    /// be [`ExperimentSpec::build`]'s output.
    pub fn run(&self, episode: &Episode) -> Result<MissionResult, DesignError> {
        let (plan, planner) = self.plan(episode)?;
        self.fly(episode, plan, planner)
    }

    /// Flies a plan that [`ExperimentSpec::plan`] already made for `episode`, so a
    /// caller that showed the plan first does not plan twice.
    pub fn fly(&self, episode: &Episode, plan: FleetPlan, planner: PlannerRef) -> Result<MissionResult, DesignError> {
        let mission = self.flown_mission();
        // The spec's mission already carries each vehicle's flight tier.
        let options = RunOptions {
            dive: None,
            check_plan: self.check_plan,
            flight: None,
        };
        if let RouteChoice::Plan { answers, .. } = &self.route
            && !answers.is_empty()
        {
            let mut replay = Replay::of_answers(answers);
            return match run_closed_loop(episode, mission, plan, planner, options, &mut replay)? {
                ClosedLoop::Done(r) => Ok(*r),
                ClosedLoop::Waiting(s) => Err(ExperimentError::from(PlannerError::NoRoute {
                    planner: "recorded answers".into(),
                    glider: s.fix.glider_id,
                    reason: format!("no answer at the surfacing at t = {} s", s.fix.t_s),
                })
                .into()),
            };
        }
        // A closed-loop built-in is asked again at every surfacing.
        if let RouteChoice::Planner { planner: id, seed } = &self.route {
            let p = planners::by_id(id)?;
            let segments = episode.segmentation(&mission).map_err(ExperimentError::from)?;
            let view = episode.planner_view(&mission, &segments);
            if let Some(mut replanner) = p.replanner(&view, *seed) {
                return match run_closed_loop(episode, mission.clone(), plan, planner, options, replanner.as_mut())? {
                    ClosedLoop::Done(r) => Ok(*r),
                    ClosedLoop::Waiting(s) => Err(ExperimentError::from(PlannerError::NoRoute {
                        planner: id.clone(),
                        glider: s.fix.glider_id,
                        reason: format!("gave no answer at the surfacing at t = {} s", s.fix.t_s),
                    })
                    .into()),
                };
            }
        }
        Ok(run_plan(episode, mission, plan, planner, options)?)
    }
}
