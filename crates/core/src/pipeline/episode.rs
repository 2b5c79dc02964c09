//! Episodes: the frozen inputs of an experiment (domain, bathymetry, masks, currents,
//! environment, mission), the JSON pack they are stored as, the preflight check, and
//! construction of the [`PlannerView`] — where the information boundary is drawn.

use serde::{Deserialize, Serialize};

use crate::foundation::canonical::{CanonicalError, CanonicalText};
use crate::foundation::geo::{BoundingBox, GeoError, inverse};
use crate::foundation::grid::{GridGeometry, Support};
use crate::foundation::provenance::{InputSource, Provenance};
use crate::planning::planners::PlannerView;
use crate::planning::segments::{SegmentError, SegmentSpec, Segmentation};
use crate::science::environment::{Environment, EnvironmentError};
use crate::vehicle::mission::{GliderPreflight, MissionError, MissionSpec};
use crate::world::bathymetry::{Bathymetry, BathymetryError, MaskSpec, OperationalMasks, PointClass};
use crate::world::currents::{CurrentError, CurrentModel, CurrentSpec, ForecastError, ForecastIssue, ForecastSpec};

/// Grid step (degrees) of the forecast of an analytic truth.
const FORECAST_STEP_DEG: f64 = 0.05;

/// Pack format tag written into every episode.
pub const EPISODE_FORMAT: &str = "glider-range-episode/1";

/// An episode as stored on disk (`episode.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct EpisodePack {
    /// Must equal [`EPISODE_FORMAT`].
    pub format: String,
    /// Short id (`csf`).
    pub id: String,
    /// Human title.
    pub title: String,
    /// What the episode is for.
    pub description: String,
    /// Analysis domain.
    pub domain: BoundingBox,
    /// Mission depth grid.
    pub bathymetry: Bathymetry,
    /// Operational masks.
    pub masks: MaskSpec,
    /// Currents: the truth the glider flies through.
    pub currents: CurrentSpec,
    /// The currents planners see when they are a forecast that differs from the truth
    /// (`pipeline::families` makes them); absent, planners see `currents`. The truth is then
    /// hidden from planners like the reference.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forecast_currents: Option<CurrentSpec>,
    /// Forecasts made from `currents` by the documented error model
    /// ([`crate::world::currents::ForecastSpec`]), issued at the start and, when it says
    /// so, again during the mission; planners then see the latest issue. A pack has this
    /// or `forecast_currents`, not both.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forecast: Option<ForecastSpec>,
    /// Environment (reference sealed).
    pub environment: Environment,
    /// The mission.
    pub mission: MissionSpec,
    /// Task decomposition (default: off).
    #[serde(default)]
    pub segments: SegmentSpec,
}

/// Errors loading or checking an episode.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EpisodeError {
    /// Not JSON, or JSON of the wrong shape.
    #[error("episode is not a valid pack: {0}")]
    Parse(String),
    /// A member the pack does not have, at its path (a misspelt name would otherwise be
    /// dropped and the episode flown without it).
    #[error("episode is not a valid pack: `{path}` is not a field of an episode pack ({expected})")]
    UnknownField {
        /// Where it is (`mission.observation.noise_sd`).
        path: String,
        /// What would be taken there, as `serde` lists it.
        expected: String,
    },
    /// Wrong format tag.
    #[error("episode format `{0}` is not supported (expected `{EPISODE_FORMAT}`)")]
    Format(String),
    /// Bad domain box.
    #[error("episode domain: {0}")]
    Domain(#[from] GeoError),
    /// Bad bathymetry or masks.
    #[error(transparent)]
    Bathymetry(#[from] BathymetryError),
    /// Bad currents.
    #[error(transparent)]
    Currents(#[from] CurrentError),
    /// Bad environment.
    #[error(transparent)]
    Environment(#[from] EnvironmentError),
    /// Bad mission.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// Canonical encoding failed.
    #[error(transparent)]
    Canonical(#[from] CanonicalError),
    /// Bad segmentation.
    #[error(transparent)]
    Segments(#[from] SegmentError),
    /// The forecast cannot be made.
    #[error(transparent)]
    Forecast(#[from] ForecastError),
    /// The pack gives both forecast currents and a forecast model.
    #[error("the episode gives both `forecast_currents` and `forecast`: planners can see only one")]
    TwoForecasts,
}

/// Why a mission cannot be flown in an episode, found before the engine starts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PreflightError {
    /// The mission spec is invalid.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// Deployment or recovery is not in open water.
    #[error("glider `{glider}`: {which} point ({lon_deg:.5}, {lat_deg:.5}) is {class}")]
    PointNotInWater {
        /// Glider id.
        glider: String,
        /// `deployment` or `recovery`.
        which: &'static str,
        /// Longitude (degrees).
        lon_deg: f64,
        /// Latitude (degrees).
        lat_deg: f64,
        /// `on land`, `in a no-go zone`, or `outside the bathymetry grid`.
        class: &'static str,
    },
    /// Even flying straight at full speed without current cannot reach recovery in time.
    #[error(
        "glider `{glider}`: horizon {horizon_h:.3} h is shorter than the no-current lower bound {lower_bound_h:.3} h ({separation_km:.3} km at {speed_mps:.4} m/s)"
    )]
    HorizonTooShort {
        /// Glider id.
        glider: String,
        /// Mission horizon (h).
        horizon_h: f64,
        /// Separation / speed (h).
        lower_bound_h: f64,
        /// Deployment-to-recovery geodesic (km).
        separation_km: f64,
        /// Through-water speed (m/s).
        speed_mps: f64,
    },
    /// The sensor variable is not the environment's.
    #[error(
        "mission field `observation.variable` = `{asked}` is not in this episode; its environment provides `{available}`"
    )]
    UnknownVariable {
        /// Variable the mission asks for.
        asked: String,
        /// Variable the environment has.
        available: String,
    },
    /// The current field ends before the horizon and its time policy is `error`.
    #[error("currents end at {end_s} s but the horizon is {horizon_s} s and the time policy is `error`")]
    CurrentsTooShort {
        /// Last forcing time (s).
        end_s: f64,
        /// Mission horizon (s).
        horizon_s: f64,
    },
}

/// A loaded, validated episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pack: EpisodePack,
    masks: OperationalMasks,
    currents: CurrentModel,
    /// What planners see, in issue order; empty when they see the truth.
    forecasts: Vec<ForecastIssue>,
    digest: String,
}

impl Episode {
    /// Parses and validates an `episode.json`. A value of the wrong shape is named by its
    /// path, and a member the pack does not have (`mission.observation.noise_sd`) is
    /// refused, not dropped.
    pub fn from_json(text: &str) -> Result<Self, EpisodeError> {
        use crate::foundation::json_path::{StrictError, from_str_strict};
        let pack: EpisodePack = from_str_strict(text).map_err(|e| match e {
            StrictError::Parse(message) => EpisodeError::Parse(message),
            StrictError::UnknownField { path, expected } => EpisodeError::UnknownField { path, expected },
        })?;
        Self::from_pack(pack)
    }

    /// Validates a pack.
    pub fn from_pack(pack: EpisodePack) -> Result<Self, EpisodeError> {
        Self::from_pack_with_text(pack).map(|(episode, _)| episode)
    }

    /// [`Episode::from_pack`], also giving the pack's canonical text that its digest is
    /// over, with where the pack's members lie, for digests of its parts without
    /// serialising them again.
    pub fn from_pack_with_text(pack: EpisodePack) -> Result<(Self, CanonicalText), EpisodeError> {
        if pack.format != EPISODE_FORMAT {
            return Err(EpisodeError::Format(pack.format));
        }
        pack.domain.validate()?;
        pack.bathymetry
            .depth_m
            .validate("bathymetry")
            .map_err(BathymetryError::from)?;
        let masks = OperationalMasks::new(pack.masks.clone())?;
        let currents = CurrentModel::new(pack.currents.clone())?;
        pack.environment.validate()?;
        pack.mission.validate()?;
        let forecasts = match (&pack.forecast_currents, &pack.forecast) {
            (Some(_), Some(_)) => return Err(EpisodeError::TwoForecasts),
            (Some(f), None) => vec![ForecastIssue {
                issued_s: 0.0,
                currents: CurrentModel::new(f.clone())?,
            }],
            (None, Some(spec)) => {
                let window = GridGeometry::covering(&pack.domain, FORECAST_STEP_DEG).map_err(ForecastError::from)?;
                spec.issues(&currents, &window, pack.mission.clock.horizon_s)?
            }
            (None, None) => Vec::new(),
        };
        Segmentation::new(
            &pack.segments,
            &pack.bathymetry,
            &masks,
            forecasts.first().map_or(&currents, |f| &f.currents),
            &pack.mission,
        )?;
        let text = CanonicalText::of(&pack)?;
        let digest = text.digest();
        Ok((
            Self {
                pack,
                masks,
                currents,
                forecasts,
                digest,
            },
            text,
        ))
    }

    /// The stored pack.
    pub fn pack(&self) -> &EpisodePack {
        &self.pack
    }

    /// Provenance of the pack's inputs (bathymetry, currents unless off, environment), as
    /// every result of this episode reports them.
    pub fn sources(&self) -> Vec<InputSource> {
        use crate::world::currents::CurrentSpec;
        let source = |role: &str, provenance: Provenance| InputSource {
            role: role.to_owned(),
            provenance,
        };
        let mut out = vec![source("bathymetry", self.pack.bathymetry.provenance.clone())];
        for (role, spec) in core::iter::once(("currents", &self.pack.currents))
            .chain(self.pack.forecast_currents.as_ref().map(|f| ("forecast currents", f)))
        {
            match spec {
                CurrentSpec::Off {} => {}
                CurrentSpec::Analytic { field } => out.push(source(role, Provenance::generator("analytic", field))),
                CurrentSpec::Gridded { field } => out.push(source(role, field.provenance.clone())),
            }
        }
        out.push(source("environment", self.pack.environment.provenance.clone()));
        out
    }

    /// Episode id.
    pub fn id(&self) -> &str {
        &self.pack.id
    }

    /// SHA-256 of the canonical pack: the input fingerprint.
    pub fn digest(&self) -> &str {
        &self.digest
    }

    /// Bathymetry.
    pub fn bathymetry(&self) -> &Bathymetry {
        &self.pack.bathymetry
    }

    /// Masks.
    pub fn masks(&self) -> &OperationalMasks {
        &self.masks
    }

    /// The currents the glider flies through (the engine's; the truth).
    pub fn currents(&self) -> &CurrentModel {
        &self.currents
    }

    /// The currents planners see when they plan: the first forecast when the pack has
    /// one, else the truth.
    pub fn planner_currents(&self) -> &CurrentModel {
        self.forecasts.first().map_or(&self.currents, |f| &f.currents)
    }

    /// Every forecast planners are given, in issue order (empty: they see the truth).
    /// Closed-loop planners receive each later issue at their first surfacing after it.
    pub fn forecasts(&self) -> &[ForecastIssue] {
        &self.forecasts
    }

    /// Each forecast's skill against the truth while planners use it, from its issue to the
    /// next (the last to the episode's horizon): see [`ForecastIssue::skill_against`].
    pub fn forecast_skills(&self) -> Vec<Option<f64>> {
        let horizon_s = self.pack.mission.clock.horizon_s;
        (0..self.forecasts.len())
            .map(|k| {
                let until = self.forecasts.get(k + 1).map_or(horizon_s, |f| f.issued_s);
                self.forecasts[k].skill_against(&self.currents, self.forecasts[k].issued_s, until)
            })
            .collect()
    }

    /// Environment (the evaluator side reads the reference through [`crate::science`]).
    pub fn environment(&self) -> &Environment {
        &self.pack.environment
    }

    /// The episode's mission.
    pub fn mission(&self) -> &MissionSpec {
        &self.pack.mission
    }

    /// The same episode with a different environment (a new reference, say).
    pub fn with_environment(&self, environment: Environment) -> Result<Self, EpisodeError> {
        let mut pack = self.pack.clone();
        pack.environment = environment;
        Self::from_pack(pack)
    }

    /// What a planner may see for `mission`. The view borrows the permitted roles only.
    /// Compiles the episode's segmentation for a mission (the fleet decides partitions,
    /// the dive policy and horizon the reachable region).
    pub fn segmentation(&self, mission: &MissionSpec) -> Result<Segmentation, SegmentError> {
        Segmentation::new(
            &self.pack.segments,
            &self.pack.bathymetry,
            &self.masks,
            self.planner_currents(),
            mission,
        )
    }

    /// What a planner may see for `mission` under `segments`. The view borrows the
    /// permitted roles only.
    pub fn planner_view<'a>(&'a self, mission: &'a MissionSpec, segments: &'a Segmentation) -> PlannerView<'a> {
        let env = &self.pack.environment;
        PlannerView {
            domain: &self.pack.domain,
            bathymetry: &self.pack.bathymetry,
            masks: &self.masks,
            currents: self.planner_currents(),
            variable: &env.variable,
            units: &env.units,
            qc: &env.qc,
            prior: &env.prior,
            uncertainty: &env.uncertainty,
            sampling_value: &env.sampling_value,
            objective: &env.objective,
            mission,
            segments,
        }
    }

    /// Checks a mission against this episode and reports separations and lower bounds.
    ///
    /// The lower bound is the deployment-to-recovery geodesic at full through-water speed
    /// with no current; a horizon shorter than that is infeasible for any plan.
    pub fn preflight(&self, mission: &MissionSpec) -> Result<Vec<GliderPreflight>, PreflightError> {
        mission.validate()?;
        let env = &self.pack.environment;
        if mission.observation.variable != env.variable {
            return Err(PreflightError::UnknownVariable {
                asked: mission.observation.variable.clone(),
                available: env.variable.clone(),
            });
        }
        if let (Some((_, end)), CurrentSpec::Gridded { field }) = (self.currents.time_support_s(), &self.pack.currents)
            && field.policy.time == Support::Error
            && end < mission.clock.horizon_s
        {
            return Err(PreflightError::CurrentsTooShort {
                end_s: end,
                horizon_s: mission.clock.horizon_s,
            });
        }
        let mut out = Vec::with_capacity(mission.fleet.len());
        for g in &mission.fleet {
            let w = g.working().map_err(|source| MissionError::BadPoint {
                field: format!("glider {}", g.id),
                source,
            })?;
            for (which, p, geo) in [
                ("deployment", w.deployment, g.deployment),
                ("recovery", w.recovery, g.recovery),
            ] {
                let class = match self.masks.classify(&self.pack.bathymetry, p) {
                    PointClass::Land => Some("on land"),
                    PointClass::NoGo(_) => Some("in a no-go zone"),
                    PointClass::OutOfDomain => Some("outside the bathymetry grid"),
                    PointClass::Ocean | PointClass::Shallow => None,
                };
                if let Some(class) = class {
                    return Err(PreflightError::PointNotInWater {
                        glider: g.id.clone(),
                        which,
                        lon_deg: geo.lon_deg,
                        lat_deg: geo.lat_deg,
                        class,
                    });
                }
            }
            let separation_m = inverse(w.deployment, w.recovery)
                .map_err(|source| MissionError::BadPoint {
                    field: format!("glider {}", g.id),
                    source,
                })?
                .distance_m;
            let lower_bound_s = separation_m / g.vehicle.speed_mps;
            if mission.clock.horizon_s < lower_bound_s {
                return Err(PreflightError::HorizonTooShort {
                    glider: g.id.clone(),
                    horizon_h: mission.clock.horizon_s / 3600.0,
                    lower_bound_h: lower_bound_s / 3600.0,
                    separation_km: separation_m / 1000.0,
                    speed_mps: g.vehicle.speed_mps,
                });
            }
            out.push(GliderPreflight {
                glider_id: g.id.clone(),
                separation_km: separation_m / 1000.0,
                lower_bound_h: lower_bound_s / 3600.0,
                slack_h: (mission.clock.horizon_s - lower_bound_s) / 3600.0,
            });
        }
        Ok(out)
    }
}
