//! A case planned apart from its flight, so that a batch flies each distinct flight once.
//!
//! An open-loop run is a pure function of the episode, the mission as flown (options
//! applied), each glider's waypoints, and whether the plan is checked: the planner and
//! its seed only choose the waypoints, and the result names them (in
//! [`MissionResult::planner`] and the plan's provenance) with nothing else depending on
//! them. In the design paper's matrix a deterministic planner makes
//! the same plan at every seed, and two A* planners draw `direct`'s straight line
//! (`current-astar` on CSF, `bathy-astar` in DSE's deep water), so its 54 cases hold 20
//! distinct flights. [`Planned::key`] names a flight;
//! [`plan_group`] plans a planner whose plan ignores its seed once per view
//! ([`Planner::seeded`]), and [`Flights`] keeps the results flown and hands a case with
//! the same key its result:
//! the flown one with this case's planner and plan and its fingerprint recomputed, which is what
//! flying it again gives, bit for bit (tested against the golden fingerprints). A
//! closed-loop planner is asked at every surfacing with its seed, so its cases are never
//! shared ([`plan_open_loop`] gives `None`).
//!
//! ```
//! use glider_core::pipeline::episode::Episode;
//! use glider_core::pipeline::flights::{Flights, plan_open_loop};
//! use glider_core::pipeline::run::RunOptions;
//! use glider_core::planning::planners::Direct;
//!
//! # let episode = Episode::from_json(include_str!("../../../../episodes/csf/episode.json")).unwrap();
//! let options = RunOptions::default();
//! let one = plan_open_loop(&episode, &Direct, 1, options).unwrap().unwrap();
//! let two = plan_open_loop(&episode, &Direct, 2, options).unwrap().unwrap();
//! assert_eq!(one.key(), two.key()); // `direct` ignores its seed
//! let mut flights = Flights::default();
//! flights.insert(&one, one.fly(&episode).unwrap());
//! let shared = flights.result_for(&two).unwrap().unwrap();
//! assert_eq!(shared.planner.seed, 2);
//! assert_eq!(shared, two.fly(&episode).unwrap());
//! ```

use std::collections::BTreeMap;

use serde::Serialize;

use crate::foundation::canonical::digest;
use crate::pipeline::artifact::{ArtifactError, MissionResult};
use crate::pipeline::episode::Episode;
use crate::pipeline::run::{ExperimentError, RunOptions, mission_for, planner_ref, run_plan, run_planner};
use crate::planning::planners::{Planner, PlannerView, plan_fleet};
use crate::vehicle::mission::MissionSpec;
use crate::vehicle::plan::{FleetPlan, PlannerRef, Waypoint};

/// An open-loop case planned and not yet flown.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    mission: MissionSpec,
    plan: FleetPlan,
    planner: PlannerRef,
    options: RunOptions,
    key: String,
}

/// What a flight depends on, hashed into [`Planned::key`].
#[derive(Serialize)]
struct FlightKey<'a> {
    episode_digest: &'a str,
    mission: &'a MissionSpec,
    /// Each glider's id and waypoints: the plan less its provenance.
    waypoints: Vec<(&'a str, &'a [Waypoint])>,
    check_plan: bool,
}

/// Preflights the case and plans it as [`crate::pipeline::run::run_planner`] does; `None`
/// for a closed-loop planner, whose runs are not shared (fly it with `run_planner`).
pub fn plan_open_loop(
    episode: &Episode,
    planner: &dyn Planner,
    seed: u64,
    options: RunOptions,
) -> Result<Option<Planned>, ExperimentError> {
    // A group of one: its only answer (the vector always holds one).
    plan_group(episode, options, &[(planner, seed)])?
        .pop()
        .unwrap_or(Ok(None))
}

/// [`plan_open_loop`] for several planners and seeds on one episode and options: one
/// preflight and one view, and a planner that says its plan does not depend on the seed
/// ([`Planner::seeded`]) planned once, its other seeds' plans the same with their own
/// seed in the provenance. The outer error is the preflight's or the segmentation's;
/// then one answer per planner, in order.
#[allow(clippy::type_complexity)]
pub fn plan_group(
    episode: &Episode,
    options: RunOptions,
    planners: &[(&dyn Planner, u64)],
) -> Result<Vec<Result<Option<Planned>, ExperimentError>>, ExperimentError> {
    let mission = mission_for(episode, options);
    episode.preflight(&mission)?;
    let segments = episode.segmentation(&mission)?;
    let view = episode.planner_view(&mission, &segments);
    let mut unseeded: Vec<(&str, &str, Planned)> = Vec::new();
    Ok(planners
        .iter()
        .map(|&(planner, seed)| {
            let (id, version) = (planner.id(), planner.version());
            if !planner.seeded()
                && let Some((_, _, first)) = unseeded.iter().find(|(i, v, _)| *i == id && *v == version)
            {
                return Ok(Some(first.reseeded(planner, seed)));
            }
            let planned = plan_on(&view, episode, options, planner, seed)?;
            if !planner.seeded()
                && let Some(p) = &planned
            {
                unseeded.push((id, version, p.clone()));
            }
            Ok(planned)
        })
        .collect())
}

/// One open-loop case planned on `view` (the mission as flown, `options` applied).
fn plan_on(
    view: &PlannerView<'_>,
    episode: &Episode,
    options: RunOptions,
    planner: &dyn Planner,
    seed: u64,
) -> Result<Option<Planned>, ExperimentError> {
    // A closed-loop case is flown alone, which plans it again: do not plan it here.
    if planner.replanner(view, seed).is_some() {
        return Ok(None);
    }
    let plan = plan_fleet(planner, view, seed)?;
    let key = digest(&FlightKey {
        episode_digest: episode.digest(),
        mission: view.mission,
        waypoints: plan
            .plans
            .iter()
            .map(|p| (p.glider_id.as_str(), p.waypoints.as_slice()))
            .collect(),
        check_plan: options.check_plan,
    })
    .map_err(ArtifactError::from)?;
    Ok(Some(Planned {
        mission: view.mission.clone(),
        plan,
        planner: planner_ref(planner, seed),
        options,
        key,
    }))
}

impl Planned {
    /// `sha256:` of what the flight depends on: the episode's digest, the mission as
    /// flown, each glider's waypoints and the plan check. Equal keys, equal flights.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// The same plan made at `seed` by `planner`, which does not depend on its seed
    /// ([`Planner::seeded`]): every glider's plan provenance names `seed`.
    fn reseeded(&self, planner: &dyn Planner, seed: u64) -> Planned {
        let mut plan = self.plan.clone();
        for p in &mut plan.plans {
            p.provenance.seed = seed;
        }
        Planned {
            mission: self.mission.clone(),
            plan,
            planner: planner_ref(planner, seed),
            options: self.options,
            key: self.key.clone(),
        }
    }

    /// This case's result from `flown`, the result of a [`Planned`] with the same key:
    /// `flown` with this case's planner and plan (their provenance names the seed) and
    /// the fingerprint for them.
    pub fn credit(&self, flown: &MissionResult) -> Result<MissionResult, ExperimentError> {
        let mut result = flown.clone();
        result.planner = self.planner.clone();
        result.plan = self.plan.clone();
        result.fingerprint = result.compute_fingerprint().map_err(ArtifactError::from)?;
        Ok(result)
    }

    /// Flies the plan on `episode` (the one it was planned on): what `run_planner` gives.
    pub fn fly(&self, episode: &Episode) -> Result<MissionResult, ExperimentError> {
        run_plan(
            episode,
            self.mission.clone(),
            self.plan.clone(),
            self.planner.clone(),
            self.options,
        )
    }
}

/// Results flown so far in a batch, by [`Planned::key`].
#[derive(Debug, Default)]
pub struct Flights(BTreeMap<String, MissionResult>);

impl Flights {
    /// Keeps `result`, flown for `planned`.
    pub fn insert(&mut self, planned: &Planned, result: MissionResult) {
        self.0.insert(planned.key.clone(), result);
    }

    /// Number of distinct flights kept.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether none is kept.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Runs one case as [`run_planner`] does, flying it only when no kept flight has its
    /// key (and keeping the flight when it is new).
    pub fn run(
        &mut self,
        episode: &Episode,
        planner: &dyn Planner,
        seed: u64,
        options: RunOptions,
    ) -> Result<MissionResult, ExperimentError> {
        let planned = plan_open_loop(episode, planner, seed, options)?;
        self.fly_or_share(episode, planned, planner, seed, options)
    }

    /// [`Flights::run`] for several planners and seeds on one episode and options,
    /// planned on one view ([`plan_group`]); one result per planner, in order.
    #[allow(clippy::type_complexity)]
    pub fn run_group(
        &mut self,
        episode: &Episode,
        options: RunOptions,
        planners: &[(&dyn Planner, u64)],
    ) -> Result<Vec<Result<MissionResult, ExperimentError>>, ExperimentError> {
        let planned = plan_group(episode, options, planners)?;
        Ok(planned
            .into_iter()
            .zip(planners)
            .map(|(p, &(planner, seed))| self.fly_or_share(episode, p?, planner, seed, options))
            .collect())
    }

    /// A planned case's result: shared from a kept flight, or flown and kept; a
    /// closed-loop case (`None`) flown alone.
    fn fly_or_share(
        &mut self,
        episode: &Episode,
        planned: Option<Planned>,
        planner: &dyn Planner,
        seed: u64,
        options: RunOptions,
    ) -> Result<MissionResult, ExperimentError> {
        let Some(planned) = planned else {
            return run_planner(episode, planner, seed, options);
        };
        if let Some(shared) = self.result_for(&planned) {
            return shared;
        }
        let result = planned.fly(episode)?;
        self.insert(&planned, result.clone());
        Ok(result)
    }

    /// `planned`'s result from a kept flight with its key ([`Planned::credit`]); `None`
    /// when no flight with its key is kept.
    pub fn result_for(&self, planned: &Planned) -> Option<Result<MissionResult, ExperimentError>> {
        Some(planned.credit(self.0.get(&planned.key)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::planners::by_id;
    use crate::vehicle::mission::DivePreset;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn csf() -> Episode {
        Episode::from_json(include_str!("../../../../episodes/csf/episode.json")).unwrap()
    }

    /// Another seed of a seeded planner, another plan check or another dive is another
    /// flight; another seed of a planner that ignores it is not.
    #[test]
    fn keys_tell_flights_apart() {
        let episode = csf();
        let key = |id: &str, seed, options| {
            plan_open_loop(&episode, by_id(id).unwrap().as_ref(), seed, options)
                .unwrap()
                .unwrap()
                .key
        };
        let base = RunOptions::default();
        assert_eq!(key("direct", 1, base), key("direct", 9, base));
        assert_ne!(key("transect", 1, base), key("transect", 2, base));
        let unchecked = RunOptions {
            check_plan: false,
            ..base
        };
        assert_ne!(key("direct", 1, base), key("direct", 1, unchecked));
        let deep = RunOptions {
            dive: Some(DivePreset::Deep),
            ..base
        };
        assert_ne!(key("direct", 1, base), key("direct", 1, deep));
    }

    /// Every built-in planner that says its plan ignores the seed keeps that promise: on
    /// both frozen episodes at every dive policy, its plan at seed 7 is its plan at seed 1
    /// with 7 in the provenance, and a group plans it once.
    #[test]
    fn unseeded_planners_make_one_plan_for_every_seed() {
        let dse = Episode::from_json(include_str!("../../../../episodes/dse/episode.json")).unwrap();
        let mut checked = 0;
        for episode in [csf(), dse] {
            for dive in [DivePreset::Fixed, DivePreset::Shallow, DivePreset::Deep] {
                let options = RunOptions {
                    dive: Some(dive),
                    ..RunOptions::default()
                };
                for planner in crate::planning::planners::built_in() {
                    if planner.seeded() {
                        continue;
                    }
                    let p = planner.as_ref();
                    let one = plan_open_loop(&episode, p, 1, options).unwrap().unwrap();
                    let seven = plan_open_loop(&episode, p, 7, options).unwrap().unwrap();
                    assert_eq!(one.reseeded(p, 7), seven, "{} {}", planner.id(), dive.name());
                    let group = plan_group(&episode, options, &[(p, 1), (p, 7)]).unwrap();
                    assert_eq!(group[1].as_ref().unwrap().as_ref(), Some(&seven));
                    checked += 1;
                }
            }
        }
        // direct and the four A* planners, on two episodes at three dive policies.
        assert_eq!(checked, 30);
    }

    /// A closed-loop planner is flown every time, never shared.
    #[test]
    fn closed_loop_cases_are_not_planned_apart() {
        let episode = csf();
        let planner = by_id("adaptive-science").unwrap();
        assert!(
            plan_open_loop(&episode, planner.as_ref(), 1, RunOptions::default())
                .unwrap()
                .is_none()
        );
        let mut flights = Flights::default();
        let r = flights
            .run(&episode, planner.as_ref(), 1, RunOptions::default())
            .unwrap();
        assert!(flights.is_empty());
        assert_eq!(r.planner.id, "adaptive-science");
    }
}
