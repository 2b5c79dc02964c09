//! The guided page's science surface: [`WebStudio`] holds the frozen bases and the
//! source relief, turns an experiment spec (JSON, see `glider_core::pipeline::experiment`) into a
//! [`WebExperiment`] episode, and answers what each tab shows — the depth grid and masks,
//! current vectors at a time/depth slice, the planner-visible science roles, segments,
//! the plan and preflight — before running it. Files the user drops are imported in
//! `crate::imports`.

use glider_core::foundation::canonical::{digest, to_canonical_json};
use glider_core::pipeline::episode::{Episode, EpisodePack};
use glider_core::pipeline::experiment::{DesignError, ExperimentSpec, current_preset, science_preset};
use glider_core::pipeline::frozen;
use glider_core::pipeline::run::ExperimentError;
use glider_core::world::bathymetry::Bathymetry;
use glider_core::world::currents::CurrentField;

use glider_core::foundation::geo::GeoPoint;
use glider_formats::builtin;
use serde_json::{Value, json};
use wasm_bindgen::prelude::*;

use crate::summary::{BuildSummary, PackParts};
use crate::{WebResult, coded, js};

/// Most samples per side of a slice the page asks for.
const MAX_SLICE: usize = 256;

pub(crate) fn parse_spec(text: &str) -> Result<ExperimentSpec, JsError> {
    ExperimentSpec::from_json(text).map_err(js)
}

/// Cell centres of an `n × n` lattice over `d`, row by row from the south-west.
fn slice_points(d: &glider_core::foundation::geo::BoundingBox, n: usize) -> Vec<GeoPoint> {
    (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            GeoPoint::new(
                d.west_deg + (d.east_deg - d.west_deg) * (i as f64 + 0.5) / n as f64,
                d.south_deg + (d.north_deg - d.south_deg) * (j as f64 + 0.5) / n as f64,
            )
        })
        .collect()
}

/// The bases (built on first use from the source relief, as `glider-range episode build`
/// builds them: the same packs, digests included, without carrying 2.2 MB of their JSON in
/// the wasm) and the source relief.
#[wasm_bindgen]
pub struct WebStudio {
    bases: Vec<(&'static str, std::cell::OnceCell<EpisodePack>)>,
    source: Bathymetry,
}

#[wasm_bindgen]
impl WebStudio {
    /// Decodes the embedded ETOPO5 relief; the bases are built when first asked for.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<WebStudio, JsError> {
        let bases = frozen::EPISODES
            .iter()
            .map(|id| (*id, std::cell::OnceCell::new()))
            .collect();
        let source = builtin::source_relief().map_err(js)?;
        Ok(Self { bases, source })
    }

    /// The embedded source relief the seeded families are cut from.
    pub(crate) fn source(&self) -> &Bathymetry {
        &self.source
    }

    pub(crate) fn base(&self, id: &str) -> Result<&EpisodePack, JsError> {
        let Some((_, cell)) = self.bases.iter().find(|(b, _)| *b == id) else {
            return Err(js(format!(
                "`{id}` is not a built-in episode ({})",
                frozen::EPISODES.join(", ")
            )));
        };
        if let Some(pack) = cell.get() {
            return Ok(pack);
        }
        let pack = frozen::build(id, &self.source).map_err(js)?;
        Ok(cell.get_or_init(|| pack))
    }

    /// The spec that changes nothing of base `id`, with a dive preset if given.
    pub fn default_spec(&self, id: &str, dive: Option<String>) -> Result<String, JsError> {
        let mut spec = ExperimentSpec::from_pack(self.base(id)?);
        if let Some(d) = crate::options(dive)?.dive {
            spec.mission = spec.mission.with_dive(d);
        }
        to_canonical_json(&spec).map_err(js)
    }

    /// What the files worker needs of experiment `spec` to import a dropped file for it:
    /// `{grid, units}` as JSON, the mission grid's geometry (currents are cut to it) and
    /// the base environment's science units (fields are converted to them).
    pub fn import_context(&self, spec: &str) -> Result<String, JsError> {
        let spec = parse_spec(spec)?;
        let base = self.base(&spec.base)?;
        let episode = spec.episode(base, self.source()).map_err(js)?;
        Ok(json!({
            "grid": episode.bathymetry().geometry(),
            "units": base.environment.units,
        })
        .to_string())
    }

    /// The reference Slocum flight vehicle (`FlightVehicle::slocum`, steady-flight tier) as
    /// JSON: what the Mission tab writes when a flight tier is chosen.
    pub fn slocum_vehicle(&self) -> Result<String, JsError> {
        use glider_core::vehicle::flight::vehicle::{FlightTier, FlightVehicle};
        to_canonical_json(&FlightVehicle::slocum(FlightTier::SteadyFlight)).map_err(js)
    }

    /// The evaluator kernel of the reference paper's saturated regime
    /// (`pipeline::saturated::SATURATED_KERNEL`) as JSON: what the Science tab's
    /// "paper's saturated regime" button writes.
    pub fn saturated_kernel(&self) -> Result<String, JsError> {
        to_canonical_json(&glider_core::pipeline::saturated::SATURATED_KERNEL).map_err(js)
    }

    /// The dive presets' policies (`fixed`, `shallow`, `deep`) as JSON, so the page's
    /// forms write exactly what `DivePolicy::preset` writes.
    pub fn dive_presets(&self) -> Result<String, JsError> {
        use glider_core::vehicle::mission::{DivePolicy, DivePreset};
        let map: serde_json::Map<String, Value> = [DivePreset::Fixed, DivePreset::Shallow, DivePreset::Deep]
            .into_iter()
            .map(|p| {
                Ok((
                    p.name().to_owned(),
                    serde_json::to_value(DivePolicy::preset(p)).map_err(js)?,
                ))
            })
            .collect::<Result<_, JsError>>()?;
        Ok(Value::Object(map).to_string())
    }

    /// The source relief's geometry (JSON) for the regional map.
    pub fn relief_geometry(&self) -> String {
        json!(self.source.geometry()).to_string()
    }

    /// The source relief's depths (m, positive down, NaN where missing), row-major.
    pub fn relief_depths(&self) -> Vec<f32> {
        self.source.depth_m.values.clone()
    }

    /// Parameters of a science generator placed in the spec's window.
    pub fn science_preset(&self, kind: &str, spec: &str, seed: u32) -> Result<String, JsError> {
        let spec = parse_spec(spec)?;
        let s = science_preset(kind, &spec.region.domain, u64::from(seed)).map_err(js)?;
        to_canonical_json(&s).map_err(js)
    }

    /// Parameters of a current generator placed in the spec's window.
    pub fn current_preset(&self, kind: &str, spec: &str) -> Result<String, JsError> {
        let spec = parse_spec(spec)?;
        to_canonical_json(&current_preset(kind, &spec.region.domain).map_err(js)?).map_err(js)
    }

    /// Builds the spec's episode.
    pub fn build(&self, spec: &str) -> Result<WebExperiment, JsError> {
        let spec = parse_spec(spec)?;
        let pack = spec.build(self.base(&spec.base)?, &self.source).map_err(js)?;
        let (episode, text) = Episode::from_pack_with_text(pack).map_err(js)?;
        Ok(WebExperiment {
            mission: spec.flown_mission(),
            parts: PackParts::of(&text).map_err(js)?,
            spec,
            episode,
            planned: std::cell::OnceCell::new(),
            classes: std::cell::OnceCell::new(),
        })
    }

    /// Checks the answer of an outside planner that ran in the page's sandbox as the
    /// protocol's `plan` answer for the spec's mission (glider-range-planner/1: fleet order,
    /// finite coordinates, waypoint limits, quantized to 1e-7°), with `name` and `version`
    /// as its `hello`, and records the SHA-256 of its `code` as the CLI does for a planner
    /// file: the `FleetPlan` as JSON, or the call and field at fault.
    pub fn outside_plan(
        &self,
        name: &str,
        version: &str,
        plans: &str,
        code: &str,
        spec: &str,
        seed: u64,
    ) -> Result<String, JsError> {
        use glider_core::planning::protocol::{parse_hello, parse_plan};
        let spec = parse_spec(spec)?;
        let hello =
            parse_hello(&json!({ "type": "hello", "name": name, "version": version }).to_string()).map_err(js)?;
        let mut plan = parse_plan(
            &format!(r#"{{"type":"plan","plans":{plans}}}"#),
            &spec.flown_mission(),
            &hello,
            seed,
        )
        .map_err(js)?;
        let code_sha = glider_core::foundation::canonical::sha256_hex(code.as_bytes());
        for p in &mut plan.plans {
            p.provenance.params["code"] = json!([code_sha]);
        }
        to_canonical_json(&plan).map_err(js)
    }
}

/// A built episode and the spec it came from.
#[wasm_bindgen]
pub struct WebExperiment {
    spec: ExperimentSpec,
    /// The spec's mission as flown (`ExperimentSpec::flown_mission`): what planners, the
    /// preflight and the engine see.
    mission: glider_core::vehicle::mission::MissionSpec,
    episode: Episode,
    /// The digests of the pack's parts, for the card.
    parts: PackParts,
    /// The route stage's plan, made once and shared by the Routes tab and the run.
    planned: std::cell::OnceCell<(
        glider_core::vehicle::plan::FleetPlan,
        glider_core::vehicle::plan::PlannerRef,
    )>,
    /// Point class per mission-grid node, made once for the masks layer and the counts.
    classes: std::cell::OnceCell<Vec<u8>>,
}

#[wasm_bindgen]
impl WebExperiment {
    /// The pack digest.
    pub fn digest(&self) -> String {
        self.episode.digest().to_owned()
    }

    /// What each stage persisted: its object, provenance and checksum, plus the sizes
    /// the tabs show (JSON).
    pub fn summary(&self) -> Result<String, JsError> {
        let summary = BuildSummary::of(&self.spec, &self.episode, &self.parts, self.classes()).map_err(js)?;
        serde_json::to_string(&summary).map_err(js)
    }

    fn classes(&self) -> &[u8] {
        self.classes.get_or_init(|| self.classify())
    }

    fn classify(&self) -> Vec<u8> {
        glider_core::planning::sealed::cell_classes(self.episode.bathymetry(), self.episode.masks())
    }

    /// Mission grid geometry (JSON).
    pub fn grid_geometry(&self) -> String {
        json!(self.episode.bathymetry().geometry()).to_string()
    }

    /// Mission grid depths (m, positive down), row-major.
    pub fn depths(&self) -> Vec<f32> {
        self.episode.bathymetry().depth_m.values.clone()
    }

    /// Per mission-grid node: 0 ocean, 1 shallow, 2 land, 3 no-go, 4 no data.
    pub fn mask_classes(&self) -> Vec<u8> {
        self.classes().to_vec()
    }

    /// Current vectors on an `n × n` lattice over the window at time `t_s` and depth
    /// `depth_m`: `{lon, lat, u, v}` as JSON (m/s; null where unsupported).
    pub fn current_slice(&self, t_s: f64, depth_m: f64, n: usize, forecast: bool) -> Result<String, JsError> {
        let points = slice_points(&self.episode.pack().domain, n.clamp(2, MAX_SLICE));
        let (mut u, mut v) = (Vec::with_capacity(points.len()), Vec::with_capacity(points.len()));
        // The forecast in use at `t_s`: the latest issued by then.
        let issues = self.episode.forecasts();
        let field = match issues.partition_point(|f| f.issued_s <= t_s) {
            k if forecast && k > 0 => &issues[k - 1].currents,
            _ => self.episode.currents(),
        };
        for p in &points {
            let c = field.velocity(p.to_lonlat("slice").map_err(js)?, depth_m, t_s).ok();
            u.push(c.map(|c| c[0]));
            v.push(c.map(|c| c[1]));
        }
        let lon: Vec<f64> = points.iter().map(|p| p.lon_deg).collect();
        let lat: Vec<f64> = points.iter().map(|p| p.lat_deg).collect();
        Ok(json!({ "lon": lon, "lat": lat, "u": u, "v": v }).to_string())
    }

    /// The planner-visible field of `role`; the reference is not one.
    fn visible_role(&self, role: &str) -> Result<&glider_core::science::environment::ScalarField, JsError> {
        let env = self.episode.environment();
        match role {
            "prior" => Ok(&env.prior),
            "uncertainty" => Ok(&env.uncertainty),
            "sampling_value" => Ok(&env.sampling_value),
            other => Err(js(format!(
                "`{other}` is not a planner-visible role (prior, uncertainty, sampling_value)"
            ))),
        }
    }

    /// A planner-visible role (`prior`, `uncertainty`, `sampling_value`) on an `n × n`
    /// lattice at `t_s`, `depth_m`: `{lon, lat, values}` as JSON. The reference is not a
    /// role this can show.
    pub fn science_slice(&self, role: &str, t_s: f64, depth_m: f64, n: usize) -> Result<String, JsError> {
        let field = self.visible_role(role)?;
        let n = n.clamp(2, MAX_SLICE);
        let d = self.episode.pack().domain;
        let values = slice_points(&d, n)
            .iter()
            .map(|p| Ok(field.sample(p.to_lonlat("slice").map_err(js)?, depth_m, t_s).ok()))
            .collect::<Result<Vec<_>, JsError>>()?;
        Ok(json!({ "n": n, "domain": d, "values": values }).to_string())
    }

    /// A planner-visible role along a path against depth (the Mission View's curtain):
    /// `path` is JSON `[[t_s, lon_deg, lat_deg], …]`; returns `{values}` with one column of
    /// `depths_m.len()` values per path point, null where the field has no value.
    pub fn science_curtain(&self, role: &str, path: &str, depths_m: Vec<f64>) -> Result<String, JsError> {
        let field = self.visible_role(role)?;
        let path: Vec<[f64; 3]> = serde_json::from_str(path).map_err(|e| js(format!("curtain path: {e}")))?;
        if path.len() * depths_m.len() > MAX_SLICE * MAX_SLICE {
            return Err(js(format!(
                "a curtain of {} × {} values is too large (at most {})",
                path.len(),
                depths_m.len(),
                MAX_SLICE * MAX_SLICE
            )));
        }
        let mut values = Vec::with_capacity(path.len() * depths_m.len());
        for [t_s, lon_deg, lat_deg] in path {
            let at = GeoPoint::new(lon_deg, lat_deg).to_lonlat("curtain").map_err(js)?;
            values.extend(depths_m.iter().map(|d| field.sample(at, *d, t_s).ok()));
        }
        Ok(json!({ "values": values }).to_string())
    }

    /// The hidden reference on an `n × n` lattice, only for a result scored on this
    /// episode: `{n, domain, values}` as JSON, for the page to show labelled
    /// evaluator-only after scoring.
    pub fn reference_slice(&self, scored: &WebResult, t_s: f64, depth_m: f64, n: usize) -> Result<String, JsError> {
        let n = n.clamp(2, MAX_SLICE);
        let d = self.episode.pack().domain;
        let points = slice_points(&d, n);
        let values = glider_core::science::evaluate::revealed_reference(
            self.episode.environment(),
            self.episode.digest(),
            &scored.0,
            &points,
            depth_m,
            t_s,
        )
        .ok_or_else(|| js("that result was scored on another episode"))?;
        Ok(json!({ "n": n, "domain": d, "values": values }).to_string())
    }

    /// The segmentation on the mission grid: `{names, cell, targets}` as JSON, `cell`
    /// the index of the first segment holding each node (−1 for none).
    pub fn segments(&self) -> Result<String, JsError> {
        let s = self.episode.segmentation(&self.mission).map_err(js)?;
        let cells = s.geometry.cells();
        let cell: Vec<i32> = (0..cells)
            .map(|k| {
                s.segments
                    .iter()
                    .position(|seg| seg.mask.get(k).copied().unwrap_or(false))
                    .map_or(-1, |p| p as i32)
            })
            .collect();
        let names: Vec<&str> = s.segments.iter().map(|g| g.name.as_str()).collect();
        let targets: Vec<Value> = s.targets.iter().map(|(n, p)| json!({ "name": n, "at": p })).collect();
        Ok(json!({ "geometry": s.geometry, "names": names, "cell": cell, "targets": targets }).to_string())
    }

    /// Preflight per glider (JSON), or why the mission is infeasible.
    pub fn preflight(&self) -> Result<String, JsError> {
        let r = self.episode.preflight(&self.mission).map_err(js)?;
        to_canonical_json(&r).map_err(js)
    }

    /// The route stage's plan, without running it: `{plan, planner, sha256, budget,
    /// crossing}` as JSON, `budget` the route's own preflight per glider (`RouteBudget`),
    /// `crossing` where the plan meets land or a no-go zone (`PlanError`; only with the
    /// spec's plan check off, which would otherwise have refused it), else null.
    ///
    /// A plan refused for crossing land or a no-go zone throws an `Error` whose `code` is
    /// `plan-crossing` (`PlanError::is_crossing`), so the page can say what mends it.
    pub fn plan(&self) -> Result<String, JsValue> {
        let (plan, planner) = self.planned().map_err(|e| match &e {
            DesignError::Experiment(ExperimentError::Plan(p)) if p.is_crossing() => coded(&e, "plan-crossing"),
            _ => js(&e).into(),
        })?;
        let mission = &self.mission;
        let budget = plan
            .plans
            .iter()
            .zip(&mission.fleet)
            .map(|(p, g)| p.budget(g.deployment, g.recovery, g.vehicle.speed_mps, mission.clock.horizon_s))
            .collect::<Result<Vec<_>, _>>()
            .map_err(js)?;
        // With the plan check off a crossing is flown, not refused: the Routes tab says so.
        // With it on, `ExperimentSpec::plan` has already refused any crossing.
        let crossing = if self.spec.check_plan {
            None
        } else {
            plan.validate(mission, self.episode.bathymetry(), self.episode.masks())
                .err()
                .map(|e| e.to_string())
        };
        Ok(json!({
            "sha256": digest(plan).map_err(js)?, "plan": plan, "planner": planner, "budget": budget, "crossing": crossing,
        })
        .to_string())
    }

    fn planned(
        &self,
    ) -> Result<
        &(
            glider_core::vehicle::plan::FleetPlan,
            glider_core::vehicle::plan::PlannerRef,
        ),
        DesignError,
    > {
        if let Some(p) = self.planned.get() {
            return Ok(p);
        }
        let p = self.spec.plan(&self.episode)?;
        Ok(self.planned.get_or_init(|| p))
    }

    /// The sealed planner view of the spec's mission (`planner-view.json`, the bytes
    /// `glider-range planner-view --spec` writes): what an outside planner may see.
    pub fn sealed_view(&self) -> Result<String, JsError> {
        let view = glider_core::pipeline::run::sealed_view(&self.episode, &self.mission).map_err(js)?;
        view.to_file().map_err(js)
    }

    /// Flies the spec's plan with a closed-loop planner answering at surfacings, for a
    /// planner that answers asynchronously (the page's sandbox): `answers` is a JSON array of
    /// the answers so far, each `{"line": "<the planner's answer>"}` or `{"failed": "why",
    /// "timed_out": true}` (then it is asked no more). Returns `{"waiting": <surfacing
    /// request>}` for the next question, or `{"answers": [...]}` (the spec's recorded
    /// answers) once the mission is flown. Each call flies the mission again from the start.
    pub fn closed_loop(&self, answers: &str) -> Result<String, JsError> {
        use glider_core::pipeline::closed_loop::{ClosedLoop, Replay};
        use glider_core::planning::protocol::{parse_surfacing, surfacing_request};
        use glider_core::planning::replan::{Replanner, Reply, Surfacing};
        #[derive(serde::Deserialize)]
        struct Given {
            line: Option<String>,
            failed: Option<String>,
            #[serde(default)]
            timed_out: bool,
        }
        struct Lines<'a> {
            given: Vec<Given>,
            next: usize,
            mission: &'a glider_core::vehicle::mission::MissionSpec,
        }
        impl Replanner for Lines<'_> {
            fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
                let g = self.given.get(self.next)?;
                self.next += 1;
                let at = s.call();
                Some(match (&g.line, &g.failed) {
                    (Some(line), _) => parse_surfacing(line, self.mission).unwrap_or_else(|e| Reply::Failed {
                        reason: format!("{at}: {e}"),
                        timed_out: false,
                        retry: true,
                    }),
                    (None, why) => Reply::Failed {
                        reason: format!("{at}: {}", why.as_deref().unwrap_or("no answer")),
                        timed_out: g.timed_out,
                        retry: false,
                    },
                })
            }
        }
        let given: Vec<Given> = serde_json::from_str(answers).map_err(js)?;
        let (plan, planner) = self.planned().map_err(js)?.clone();
        let options = glider_core::pipeline::run::RunOptions {
            check_plan: self.spec.check_plan,
            ..Default::default()
        };
        let mut lines = Lines {
            given,
            next: 0,
            mission: &self.mission,
        };
        let out = glider_core::pipeline::run::run_closed_loop(
            &self.episode,
            self.mission.clone(),
            plan,
            planner,
            options,
            &mut lines,
        )
        .map_err(js)?;
        Ok(match out {
            ClosedLoop::Waiting(s) => {
                let request: Value = serde_json::from_str(&surfacing_request(&s)).map_err(js)?;
                json!({ "waiting": request }).to_string()
            }
            ClosedLoop::Done(r) => json!({ "answers": Replay::of(&r.runs).answers() }).to_string(),
        })
    }

    /// Plans (or takes the given plan), flies, observes and scores the mission.
    pub fn run(&self) -> Result<WebResult, JsError> {
        let (plan, planner) = self.planned().map_err(js)?.clone();
        self.spec.fly(&self.episode, plan, planner).map(WebResult).map_err(js)
    }

    /// The artifact bundle of `result`: the bytes `glider-range run --spec` writes.
    pub fn bundle(&self, result: &WebResult) -> Result<Vec<u8>, JsError> {
        glider_formats::bundle::write_bundle(&self.episode, &result.0).map_err(js)
    }
}
