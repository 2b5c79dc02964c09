//! [`MissionResult`] and its artifacts: `result.json`, `plan.json`, `trajectory.csv`,
//! `track.csv`, `observations.csv`, `plan_track.csv` (the track measured against the plan,
//! derived), `report.md` and `manifest.json` (SHA-256 of every file), plus the scientific
//! fingerprint over inputs, plan and outputs.
//!
//! The fingerprint ([`fingerprint`]) covers the episode digest, the mission, the planner
//! identity, the plan, every state, event and observation, and the metrics. Display settings (camera,
//! colours, vertical exaggeration) are not part of a result and cannot enter it.
//! Reading the artifacts back with [`MissionResult::from_artifacts`] and exporting again
//! gives the same bytes.

pub mod csv;
pub mod fingerprint;
pub mod metrics;
mod report;

use serde::{Deserialize, Serialize};

pub use metrics::{DiveMetrics, GliderMetrics, Metrics, OperationalMetrics, PlanTrackMetrics, SegmentMetrics};

use crate::foundation::canonical::{CanonicalError, sha256_hex, to_canonical_file};
use crate::foundation::provenance::InputSource;
use crate::science::observe::Observation;
use crate::vehicle::deviation::{PlanTrackSample, plan_track};
use crate::vehicle::engine::{Event, GliderRun, RunSummary, flown_plan};
use crate::vehicle::mission::{GliderPreflight, MissionSpec, parse_utc};
use crate::vehicle::plan::{FleetPlan, PlannerRef};

/// Result format tag.
pub const RESULT_FORMAT: &str = "glider-range-result/1";

/// Errors writing or reading artifacts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ArtifactError {
    /// Canonical encoding failed.
    #[error(transparent)]
    Canonical(#[from] CanonicalError),
    /// A JSON artifact does not parse.
    #[error("{file}: {reason}")]
    Json {
        /// File name.
        file: &'static str,
        /// Parser message.
        reason: String,
    },
    /// A CSV artifact has a bad field.
    #[error("CSV line {line}, column `{column}`: cannot read `{value}`")]
    Csv {
        /// 1-based line.
        line: usize,
        /// Column name.
        column: &'static str,
        /// Offending text.
        value: String,
    },
    /// The artifacts disagree with each other or with their fingerprint.
    #[error("artifacts are inconsistent: {0}")]
    Inconsistent(String),
}

/// The result file (`result.json`): metrics, mission, planner, provenance.
pub const RESULT: &str = "result.json";

/// The executed track measured against the plan (`plan_track.csv`), every track state.
pub const PLAN_TRACK: &str = "plan_track.csv";

/// The manifest (`manifest.json`): every other artifact's size and SHA-256.
pub const MANIFEST: &str = "manifest.json";

/// The artifacts of a result, in the order [`MissionResult::export`] writes them and
/// `glider-range verify` reads them: the result, the plan, the 30 s trajectory, the
/// output-step track, the observations, the track against the plan, the report, and the
/// manifest last.
pub const ARTIFACT_NAMES: [&str; 8] = [
    RESULT,
    "plan.json",
    "trajectory.csv",
    "track.csv",
    "observations.csv",
    PLAN_TRACK,
    "report.md",
    MANIFEST,
];

/// Which episode a result came from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct EpisodeRef {
    /// Episode id.
    pub id: String,
    /// SHA-256 of the canonical episode pack.
    pub digest: String,
}

/// Everything one mission produced.
#[derive(Clone, PartialEq)]
pub struct MissionResult {
    /// Episode.
    pub episode: EpisodeRef,
    /// Provenance of the episode's inputs (files with their SHA-256, windows and
    /// conversions, or generators). Not part of the fingerprint: the episode digest
    /// already covers the pack they are read from.
    pub sources: Vec<InputSource>,
    /// Mission as flown (after overrides such as the dive preset).
    pub mission: MissionSpec,
    /// Planner.
    pub planner: PlannerRef,
    /// Preflight numbers.
    pub preflight: Vec<GliderPreflight>,
    /// Plans.
    pub plan: FleetPlan,
    /// Executed runs.
    pub runs: Vec<GliderRun>,
    /// Observation records.
    pub observations: Vec<Observation>,
    /// Fleet metrics.
    pub metrics: Metrics,
    /// Per-glider metrics.
    pub per_glider: Vec<GliderMetrics>,
    /// Scores per segment of the segmentation (one, the whole grid, when it is off).
    pub segments: Vec<SegmentMetrics>,
    /// `sha256:` of the scientific content.
    pub fingerprint: String,
}

impl crate::science::evaluate::Scored for MissionResult {
    fn scored_episode_digest(&self) -> &str {
        &self.episode.digest
    }
}

impl core::fmt::Debug for MissionResult {
    // Trajectories run to thousands of states; show what identifies and scores a run.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("MissionResult")
            .field("episode", &self.episode.id)
            .field("planner", &self.planner)
            .field("fingerprint", &self.fingerprint)
            .field("metrics", &self.metrics)
            .finish_non_exhaustive()
    }
}

#[derive(Serialize)]
struct FingerprintHead<'a> {
    episode: &'a EpisodeRef,
    mission: &'a MissionSpec,
    planner: &'a PlannerRef,
    plan: &'a FleetPlan,
    metrics: &'a Metrics,
    segments: &'a [SegmentMetrics],
    runs: Vec<RunRef<'a>>,
}

#[derive(Serialize)]
struct RunRef<'a> {
    glider_id: &'a str,
    summary: &'a RunSummary,
}

#[derive(Serialize, Deserialize)]
struct RunRecord {
    glider_id: String,
    summary: RunSummary,
    events: Vec<Event>,
}

#[derive(Serialize, Deserialize)]
struct ResultFile {
    format: String,
    fingerprint: String,
    episode: EpisodeRef,
    #[serde(default)]
    sources: Vec<InputSource>,
    mission: MissionSpec,
    planner: PlannerRef,
    preflight: Vec<GliderPreflight>,
    metrics: Metrics,
    per_glider: Vec<GliderMetrics>,
    segments: Vec<SegmentMetrics>,
    runs: Vec<RunRecord>,
}

/// One artifact file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArtifactFile {
    /// File name.
    pub name: &'static str,
    /// Contents.
    pub bytes: Vec<u8>,
}

#[derive(Serialize, Deserialize)]
struct ManifestEntry {
    name: String,
    bytes: usize,
    sha256: String,
}

#[derive(Serialize, Deserialize)]
struct Manifest {
    format: String,
    fingerprint: String,
    files: Vec<ManifestEntry>,
}

impl MissionResult {
    /// Computes the scientific fingerprint of the content ([`fingerprint`] documents
    /// the stream).
    pub fn compute_fingerprint(&self) -> Result<String, CanonicalError> {
        let head = FingerprintHead {
            episode: &self.episode,
            mission: &self.mission,
            planner: &self.planner,
            plan: &self.plan,
            metrics: &self.metrics,
            segments: &self.segments,
            runs: self
                .runs
                .iter()
                .map(|r| RunRef {
                    glider_id: &r.glider_id,
                    summary: &r.summary,
                })
                .collect(),
        };
        let mut f = fingerprint::Fingerprint::new(&head)?;
        for r in &self.runs {
            f.section("states");
            f.states(&r.states);
            f.section("track");
            f.track(&r.track);
            f.section("events");
            f.events(&r.events);
        }
        f.section("observations");
        let index = |id: &str| {
            self.runs
                .iter()
                .position(|r| r.glider_id == id)
                .map_or(u32::MAX, |k| k as u32)
        };
        f.observations(&self.observations, index);
        Ok(f.finish())
    }

    /// Every glider's track measured against the plan it flew ([`crate::vehicle::deviation`];
    /// with a closed-loop planner's replacements applied), fleet order.
    pub fn plan_track(&self) -> Result<Vec<(&str, Vec<PlanTrackSample>)>, ArtifactError> {
        self.runs
            .iter()
            .map(|r| {
                let glider = self.mission.fleet.iter().find(|g| g.id == r.glider_id);
                let plan = self.plan.plans.iter().find(|p| p.glider_id == r.glider_id);
                let (Some(g), Some(p)) = (glider, plan) else {
                    return Err(ArtifactError::Inconsistent(format!(
                        "no plan or glider for run {}",
                        r.glider_id
                    )));
                };
                plan_track(g.deployment, g.recovery, &flown_plan(p, &r.events), &r.track)
                    .map(|s| (r.glider_id.as_str(), s))
                    .map_err(|e| ArtifactError::Inconsistent(e.to_string()))
            })
            .collect()
    }

    fn plan_track_csv(&self) -> Result<String, ArtifactError> {
        let series = self.plan_track()?;
        let rows = series.iter().flat_map(|(id, s)| s.iter().map(move |x| (*id, x)));
        Ok(csv::write_plan_track(self.epoch(), rows))
    }

    fn epoch(&self) -> i64 {
        parse_utc(&self.mission.clock.start_utc).unwrap_or(0)
    }

    /// The artifact files, in [`ARTIFACT_NAMES`] order (`manifest.json` last).
    pub fn export(&self) -> Result<Vec<ArtifactFile>, ArtifactError> {
        let epoch = self.epoch();
        let result = ResultFile {
            format: RESULT_FORMAT.to_owned(),
            fingerprint: self.fingerprint.clone(),
            episode: self.episode.clone(),
            sources: self.sources.clone(),
            mission: self.mission.clone(),
            planner: self.planner.clone(),
            preflight: self.preflight.clone(),
            metrics: self.metrics.clone(),
            per_glider: self.per_glider.clone(),
            segments: self.segments.clone(),
            runs: self
                .runs
                .iter()
                .map(|r| RunRecord {
                    glider_id: r.glider_id.clone(),
                    summary: r.summary.clone(),
                    events: r.events.clone(),
                })
                .collect(),
        };
        let states = self
            .runs
            .iter()
            .flat_map(|r| r.states.iter().map(move |s| (r.glider_id.as_str(), s)));
        let track = self
            .runs
            .iter()
            .flat_map(|r| r.track.iter().map(move |s| (r.glider_id.as_str(), s)));
        let contents = [
            to_canonical_file(&result)?.into_bytes(),
            to_canonical_file(&self.plan)?.into_bytes(),
            csv::write_states(epoch, states).into_bytes(),
            csv::write_states(epoch, track).into_bytes(),
            csv::write_observations(epoch, &self.observations).into_bytes(),
            self.plan_track_csv()?.into_bytes(),
            self.report().into_bytes(),
        ];
        let mut files: Vec<ArtifactFile> = ARTIFACT_NAMES
            .into_iter()
            .zip(contents)
            .map(|(name, bytes)| ArtifactFile { name, bytes })
            .collect();
        let manifest = Manifest {
            format: RESULT_FORMAT.to_owned(),
            fingerprint: self.fingerprint.clone(),
            files: files
                .iter()
                .map(|f| ManifestEntry {
                    name: f.name.to_owned(),
                    bytes: f.bytes.len(),
                    sha256: sha256_hex(&f.bytes),
                })
                .collect(),
        };
        files.push(ArtifactFile {
            name: MANIFEST,
            bytes: to_canonical_file(&manifest)?.into_bytes(),
        });
        Ok(files)
    }

    /// Reads artifacts written by [`MissionResult::export`] and checks that the manifest
    /// checksums and the fingerprint still hold. `files` maps names to contents.
    pub fn from_artifacts(files: &[(&str, &[u8])]) -> Result<Self, ArtifactError> {
        let get = |name: &'static str| {
            files
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, b)| *b)
                .ok_or_else(|| ArtifactError::Inconsistent(format!("missing {name}")))
        };
        let text = |name: &'static str| -> Result<&str, ArtifactError> {
            core::str::from_utf8(get(name)?).map_err(|e| ArtifactError::Json {
                file: name,
                reason: e.to_string(),
            })
        };
        let manifest: Manifest = serde_json::from_str(text(MANIFEST)?).map_err(|e| ArtifactError::Json {
            file: MANIFEST,
            reason: e.to_string(),
        })?;
        for entry in &manifest.files {
            let bytes = files
                .iter()
                .find(|(n, _)| *n == entry.name)
                .map(|(_, b)| *b)
                .ok_or_else(|| ArtifactError::Inconsistent(format!("missing {}", entry.name)))?;
            if sha256_hex(bytes) != entry.sha256 {
                return Err(ArtifactError::Inconsistent(format!(
                    "{} does not match its manifest checksum",
                    entry.name
                )));
            }
        }
        let result: ResultFile = serde_json::from_str(text(RESULT)?).map_err(|e| ArtifactError::Json {
            file: RESULT,
            reason: e.to_string(),
        })?;
        let plan: FleetPlan = serde_json::from_str(text("plan.json")?).map_err(|e| ArtifactError::Json {
            file: "plan.json",
            reason: e.to_string(),
        })?;
        let states = csv::read_states(text("trajectory.csv")?)?;
        let track = csv::read_states(text("track.csv")?)?;
        let observations = csv::read_observations(text("observations.csv")?)?;
        let runs = result
            .runs
            .into_iter()
            .map(|r| GliderRun {
                states: states
                    .iter()
                    .filter(|(id, _)| *id == r.glider_id)
                    .map(|(_, s)| *s)
                    .collect(),
                track: track
                    .iter()
                    .filter(|(id, _)| *id == r.glider_id)
                    .map(|(_, s)| *s)
                    .collect(),
                glider_id: r.glider_id,
                events: r.events,
                summary: r.summary,
            })
            .collect();
        let out = Self {
            episode: result.episode,
            sources: result.sources,
            mission: result.mission,
            planner: result.planner,
            preflight: result.preflight,
            plan,
            runs,
            observations,
            metrics: result.metrics,
            per_glider: result.per_glider,
            segments: result.segments,
            fingerprint: result.fingerprint,
        };
        if out.compute_fingerprint()? != out.fingerprint || manifest.fingerprint != out.fingerprint {
            return Err(ArtifactError::Inconsistent(
                "the content does not match its fingerprint".into(),
            ));
        }
        // Derived from the track and the plan: it must say what they say.
        if get(PLAN_TRACK)? != out.plan_track_csv()?.as_bytes() {
            return Err(ArtifactError::Inconsistent(format!(
                "{PLAN_TRACK} does not match the track and the plan"
            )));
        }
        Ok(out)
    }
}
