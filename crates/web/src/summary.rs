//! What the page shows of a built experiment, as types: [`BuildSummary`] is the answer of
//! `WebExperiment::summary`, serialised once here and described field by field in
//! `web/app/types.js` (`BuildSummary`), so the page reads named fields of a known shape
//! instead of keys of ad-hoc JSON. The object card's parts carry each persisted object's
//! digest and provenance; the hidden reference is not among them (the Science part holds
//! the planner-visible roles only).

use glider_core::foundation::canonical::{CanonicalError, CanonicalText, digest};
use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::{GridGeometry, SupportPolicy};
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::experiment::ExperimentSpec;
use glider_core::science::environment::{Kernel, QcSpec};
use glider_core::world::currents::{AnalyticCurrent, CurrentSpec};
use serde::Serialize;
use serde_json::{Value, json};

/// Mission-grid nodes per point class.
#[derive(Debug, Serialize)]
pub struct CellCounts {
    /// Water deeper than the shallow threshold.
    pub ocean: usize,
    /// Water shallower than the threshold.
    pub shallow: usize,
    /// Land.
    pub land: usize,
    /// Inside a no-go zone.
    pub no_go: usize,
    /// No relief value.
    pub no_data: usize,
}

impl CellCounts {
    /// Counts of the classes the masks layer uses (0 ocean … 4 no data).
    pub fn of(classes: &[u8]) -> Self {
        let mut n = [0usize; 5];
        for &c in classes {
            n[usize::from(c).min(4)] += 1;
        }
        Self {
            ocean: n[0],
            shallow: n[1],
            land: n[2],
            no_go: n[3],
            no_data: n[4],
        }
    }
}

/// The current field the episode holds, as the Currents tab describes it.
#[derive(Debug, Serialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum CurrentsSummary<'a> {
    /// Still water.
    Off,
    /// A closed-form generator, evaluated wherever the glider is.
    Analytic {
        /// The generator and its parameters.
        field: &'a AnalyticCurrent,
    },
    /// A gridded field with its support.
    Gridded {
        /// Times (s since the mission start).
        times_s: &'a [f64],
        /// Depths (m).
        depths_m: &'a [f64],
        /// Horizontal grid.
        geometry: &'a GridGeometry,
        /// What happens outside the support.
        policy: SupportPolicy,
    },
}

/// The planner-visible science field and the evaluator's declared objective.
#[derive(Debug, Serialize)]
pub struct ScienceSummary<'a> {
    /// Variable name.
    pub variable: &'a str,
    /// Its units.
    pub units: &'a str,
    /// Times of the roles (s).
    pub times_s: &'a [f64],
    /// Depths of the roles (m).
    pub depths_m: &'a [f64],
    /// Horizontal grid of the roles.
    pub geometry: &'a GridGeometry,
    /// Points of the evaluation lattice.
    pub lattice_points: usize,
    /// The reconstruction kernel.
    pub kernel: &'a Kernel,
    /// The QC bounds.
    pub qc: &'a QcSpec,
}

/// One persisted object of the experiment: its stage, digest and provenance.
#[derive(Debug, Serialize)]
pub struct SummaryPart {
    /// Tab it belongs to.
    pub stage: &'static str,
    /// What it is.
    pub object: &'static str,
    /// Canonical-JSON SHA-256 of the object.
    pub sha256: String,
    /// Where it came from (`"user-defined"` for edits made in the page).
    pub provenance: Value,
}

/// One forecast planners see.
#[derive(Debug, Serialize)]
pub struct ForecastSummary {
    /// Issue time (s since the mission epoch).
    pub issued_s: f64,
    /// Skill against the truth from its issue to the next (1 − RMS vector error / RMS speed).
    pub skill: Option<f64>,
}

/// Everything the page's object card and tab notes show of a built experiment.
#[derive(Debug, Serialize)]
pub struct BuildSummary<'a> {
    /// The episode's title.
    pub title: &'a str,
    /// The episode digest.
    pub digest: String,
    /// The mission window.
    pub domain: BoundingBox,
    /// The mission grid.
    pub grid: &'a GridGeometry,
    /// Nodes per point class.
    pub cells: CellCounts,
    /// The current field.
    pub currents: CurrentsSummary<'a>,
    /// The forecasts planners see, in issue order, with each one's skill against the truth
    /// while in use; empty when they see the truth.
    pub forecasts: Vec<ForecastSummary>,
    /// The science field.
    pub science: ScienceSummary<'a>,
    /// One per persisted object, in stage order.
    pub parts: Vec<SummaryPart>,
}

/// The digests of the pack's parts the card shows, taken from the pack's canonical text as
/// the episode is built (`Episode::from_pack_with_text`): the card's parts were a second
/// serialisation of nearly the whole pack, the larger part of the page's first build.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PackParts {
    bathymetry: String,
    masks: String,
    currents: String,
    forecast: Option<String>,
    /// The environment's entries planners see ([`PackParts::PUBLIC_ROLES`]: not the sealed
    /// `reference`, nor the `provenance`, shown beside the digest): the science's part.
    public_roles: String,
    segments: String,
}

impl PackParts {
    /// The environment's entries planners see: its science roles, objective and QC, named
    /// so that an entry added to the environment later (sealed or not) never enters this
    /// digest unseen; the `reference` and the `provenance` are not among them.
    const PUBLIC_ROLES: [&str; 7] = [
        "objective",
        "prior",
        "qc",
        "sampling_value",
        "uncertainty",
        "units",
        "variable",
    ];

    /// The parts' digests from `text`, the canonical text of the episode's pack.
    pub fn of(text: &CanonicalText) -> Result<Self, CanonicalError> {
        let member = |key: &str| {
            text.member_digest(key)
                .ok_or_else(|| CanonicalError(format!("the pack's text has no `{key}`")))
        };
        Ok(Self {
            bathymetry: member("bathymetry")?,
            masks: member("masks")?,
            currents: member("currents")?,
            // Written only when the pack has one.
            forecast: text.member_digest("forecast"),
            public_roles: text
                .digest_only("environment", &Self::PUBLIC_ROLES)
                .ok_or_else(|| CanonicalError("the pack's environment lacks one of the roles planners see".into()))?,
            segments: member("segments")?,
        })
    }
}

fn part(stage: &'static str, object: &'static str, sha256: &str, provenance: Option<&Provenance>) -> SummaryPart {
    SummaryPart {
        stage,
        object,
        sha256: sha256.to_owned(),
        provenance: provenance.map_or_else(|| json!("user-defined"), |p| json!(p)),
    }
}

impl<'a> BuildSummary<'a> {
    /// The summary of `episode`, built from `spec`, with its parts' digests and its grid's
    /// point `classes`.
    pub fn of(
        spec: &'a ExperimentSpec,
        episode: &'a Episode,
        digests: &PackParts,
        classes: &[u8],
    ) -> Result<Self, CanonicalError> {
        let p = episode.pack();
        let env = &p.environment;
        let currents = match &p.currents {
            CurrentSpec::Off {} => CurrentsSummary::Off,
            CurrentSpec::Analytic { field } => CurrentsSummary::Analytic { field },
            CurrentSpec::Gridded { field } => CurrentsSummary::Gridded {
                times_s: &field.axes.time_s.values,
                depths_m: &field.axes.depth_m.values,
                geometry: &field.axes.geometry,
                policy: field.policy,
            },
        };
        let axes = &env.prior.field.axes;
        let lattice = &env.objective.lattice;
        let mut parts = vec![
            part(
                "Bathymetry",
                "mission depth grid",
                &digests.bathymetry,
                Some(&p.bathymetry.provenance),
            ),
            part("Bathymetry", "operational masks", &digests.masks, None),
            part(
                "Currents",
                "current field",
                &digests.currents,
                Some(&episode.currents().provenance()),
            ),
        ];
        if let Some(model) = &digests.forecast {
            parts.push(part("Currents", "forecast model planners see", model, None));
        }
        parts.extend([
            part(
                "Science",
                "planner-visible roles (reference sealed)",
                &digests.public_roles,
                Some(&env.provenance),
            ),
            part("Segments", "task contract", &digests.segments, None),
            part("Mission", "mission specification", &digest(&spec.mission)?, None),
        ]);
        Ok(Self {
            title: &p.title,
            digest: episode.digest().to_owned(),
            domain: p.domain,
            grid: p.bathymetry.geometry(),
            cells: CellCounts::of(classes),
            currents,
            forecasts: episode
                .forecasts()
                .iter()
                .zip(episode.forecast_skills())
                .map(|(f, skill)| ForecastSummary {
                    issued_s: f.issued_s,
                    skill,
                })
                .collect(),
            science: ScienceSummary {
                variable: &env.variable,
                units: &env.units,
                times_s: &axes.time_s.values,
                depths_m: &axes.depth_m.values,
                geometry: &axes.geometry,
                lattice_points: lattice.lon.len * lattice.lat.len * lattice.depths_m.len(),
                kernel: &env.objective.kernel,
                qc: &env.qc,
            },
            parts,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glider_core::pipeline::episode::EpisodePack;
    use glider_core::world::currents::ForecastSpec;

    /// The summary of `pack` built as the page builds it, with each part's digest checked
    /// against a digest of that part serialised on its own.
    fn checked(pack: EpisodePack) -> (Episode, usize) {
        let (episode, text) = Episode::from_pack_with_text(pack).unwrap();
        let spec = ExperimentSpec::from_pack(episode.pack());
        let cells = episode.bathymetry().geometry().cells();
        let classes: Vec<u8> = (0..cells).map(|k| (k % 5) as u8).collect();
        let parts = PackParts::of(&text).unwrap();
        let s = BuildSummary::of(&spec, &episode, &parts, &classes).unwrap();
        let c = &s.cells;
        assert_eq!(c.ocean + c.shallow + c.land + c.no_go + c.no_data, cells);
        assert_eq!(s.digest, episode.digest());
        let p = episode.pack();
        let by_object = |object: &str| &s.parts.iter().find(|x| x.object == object).unwrap().sha256;
        assert_eq!(*by_object("mission depth grid"), digest(&p.bathymetry).unwrap());
        assert_eq!(*by_object("operational masks"), digest(&p.masks).unwrap());
        assert_eq!(*by_object("current field"), digest(&p.currents).unwrap());
        assert_eq!(*by_object("task contract"), digest(&p.segments).unwrap());
        assert_eq!(*by_object("mission specification"), digest(&spec.mission).unwrap());
        if let Some(model) = &p.forecast {
            assert_eq!(*by_object("forecast model planners see"), digest(model).unwrap());
        }
        // The Science part is the environment as the pack stores it, less the sealed
        // reference and the provenance (shown beside it, not hashed into it).
        let mut roles = serde_json::to_value(&p.environment).unwrap();
        let roles_map = roles.as_object_mut().unwrap();
        assert!(roles_map.remove("reference").is_some() && roles_map.remove("provenance").is_some());
        assert_eq!(
            *by_object("planner-visible roles (reference sealed)"),
            digest(&roles).unwrap()
        );
        let json = serde_json::to_value(&s).unwrap();
        assert_eq!(json["grid"]["lon"]["len"], episode.bathymetry().geometry().lon.len);
        // The reference's values would appear under a `reference` key; none is there.
        assert!(!serde_json::to_string(&s).unwrap().contains("\"reference\""));
        assert_eq!(json["currents"]["mode"], "gridded");
        let n = s.parts.len();
        (episode, n)
    }

    #[test]
    fn the_summary_of_csf_names_its_parts_and_holds_no_reference() {
        let text = glider_formats::builtin::episode_json("csf").unwrap();
        let (episode, parts) = checked(Episode::from_json(text).unwrap().pack().clone());
        assert_eq!(parts, 6);
        let mut pack = episode.pack().clone();
        pack.forecast = Some(ForecastSpec {
            error: 1.0,
            seed: 3,
            issue_interval_s: None,
        });
        assert_eq!(checked(pack).1, 7);
        let dse = glider_formats::builtin::episode_json("dse").unwrap();
        assert_eq!(checked(Episode::from_json(dse).unwrap().pack().clone()).1, 6);
    }
}
