//! The experiment spec the page's tabs edit: a spec that changes nothing rebuilds its
//! base pack and flies to the golden fingerprint; each stage's change reaches the
//! episode it builds (window, grid, reconstruction, masks, currents, science, segments,
//! route); bad choices are refused with errors that name them.

use glider_core::foundation::geo::{BoundingBox, GeoPoint};
use glider_core::pipeline::episode::{Episode, EpisodePack};
use glider_core::pipeline::experiment::{
    CurrentsChoice, DesignError, ExperimentSpec, RouteChoice, ScienceChoice, current_preset, science_preset,
};
use glider_core::pipeline::run::ExperimentError;
use glider_core::vehicle::mission::DivePreset;
use glider_core::vehicle::plan::{FleetPlan, Plan, PlanError, PlanProvenance, Waypoint};
use glider_core::world::bathymetry::{Bathymetry, NoGoZone, Reconstruction};
use glider_core::world::currents::AnalyticCurrent;

const CSF: &str = include_str!("../../episodes/csf/episode.json");
const GOLDEN: &str = include_str!("../../crates/core/tests/golden/csf-direct-seed1-fixed.txt");

fn base() -> EpisodePack {
    serde_json::from_str(CSF).unwrap()
}

fn etopo5() -> Bathymetry {
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/data/gom_etopo5.nc")).unwrap();
    glider_formats::read_bathymetry("gom_etopo5.nc", bytes, &Default::default(), "ETOPO5")
        .unwrap()
        .bathymetry
}

fn fixed(base: &EpisodePack) -> ExperimentSpec {
    let mut spec = ExperimentSpec::from_pack(base);
    spec.mission = spec.mission.with_dive(DivePreset::Fixed);
    spec
}

fn fly(spec: &ExperimentSpec, base: &EpisodePack) -> glider_core::pipeline::artifact::MissionResult {
    let pack = spec.build(base, &etopo5()).unwrap();
    spec.run(&Episode::from_pack(pack).unwrap()).unwrap()
}

fn golden(key: &str) -> &'static str {
    GOLDEN.lines().find_map(|l| l.strip_prefix(key).map(str::trim)).unwrap()
}

#[test]
fn unchanged_spec_rebuilds_the_base_pack_and_the_golden_fingerprint() {
    let base = base();
    let spec = fixed(&base);
    let pack = spec.build(&base, &etopo5()).unwrap();
    assert_eq!(pack, base);
    let episode = Episode::from_pack(pack).unwrap();
    assert_eq!(episode.digest(), golden("episode"));
    assert_eq!(spec.run(&episode).unwrap().fingerprint, golden("fingerprint"));
    // The spec round-trips through JSON (the URL hash and IndexedDB carry it).
    let text = serde_json::to_string(&spec).unwrap();
    assert_eq!(ExperimentSpec::from_json(&text).unwrap(), spec);
}

#[test]
fn a_new_window_is_cut_from_the_source_relief_at_its_nodes() {
    let base = base();
    let source = etopo5();
    let mut spec = fixed(&base);
    spec.region.domain = BoundingBox::new(-88.2, 29.0, -87.0, 30.4).unwrap();
    spec.region.resolution_deg = 0.02;
    let pack = spec.build(&base, &source).unwrap();
    let g = pack.bathymetry.geometry();
    assert_eq!((g.lon.len, g.lat.len), (61, 71));
    for (i, j) in [(0, 0), (30, 35), (60, 70), (7, 52)] {
        let p = g.node(i, j);
        let want = source.depth_at(p.to_lonlat("node").unwrap()).unwrap();
        let got = f64::from(pack.bathymetry.depth_m.values[j * g.lon.len + i]);
        assert!((got - want).abs() < 1e-3, "node {i},{j}: {got} vs {want}");
    }
    let prov = serde_json::to_value(&pack.bathymetry.provenance).unwrap();
    assert!(prov.to_string().contains("bilinear resample"), "{prov}");
    assert!(prov.to_string().contains("-88.2"), "window recorded: {prov}");
    assert!(pack.title.contains("edited: mission grid"), "{}", pack.title);
    let r = spec.run(&Episode::from_pack(pack).unwrap()).unwrap();
    assert!(r.metrics.operational.recovered);
    assert_ne!(r.fingerprint, golden("fingerprint"));
}

#[test]
fn bicubic_interpolates_the_source_nodes_and_smooths_between_them() {
    let base = base();
    let source = etopo5();
    let sg = *source.geometry();
    // A window whose nodes are the source's own 5′ nodes: both methods return them.
    let (i0, j0) = (
        ((-88.0 - sg.lon.start) / sg.lon.step).ceil(),
        ((29.2 - sg.lat.start) / sg.lat.step).ceil(),
    );
    let west = sg.lon.start + i0 * sg.lon.step;
    let south = sg.lat.start + j0 * sg.lat.step;
    let mut spec = fixed(&base);
    spec.region.domain = BoundingBox::new(west, south, west + 10.0 * sg.lon.step, south + 10.0 * sg.lat.step).unwrap();
    spec.region.resolution_deg = sg.lon.step;
    let mut cubic = spec.clone();
    cubic.region.reconstruction = Reconstruction::Bicubic;
    let lin = spec.build(&base, &source).unwrap().bathymetry;
    let cub = cubic.build(&base, &source).unwrap().bathymetry;
    for (a, b) in lin.depth_m.values.iter().zip(&cub.depth_m.values) {
        assert!((a - b).abs() < 1e-2, "{a} vs {b}");
    }
    // Halfway between nodes the cubic differs and its provenance says which method ran.
    spec.region.resolution_deg = 0.5 * sg.lon.step;
    cubic.region.resolution_deg = 0.5 * sg.lon.step;
    let lin = spec.build(&base, &source).unwrap().bathymetry;
    let cub = cubic.build(&base, &source).unwrap().bathymetry;
    let differ = lin
        .depth_m
        .values
        .iter()
        .zip(&cub.depth_m.values)
        .filter(|(a, b)| (**a - **b).abs() > 0.5);
    assert!(differ.count() > 10);
    assert!(serde_json::to_string(&cub.provenance).unwrap().contains("bicubic"));
}

#[test]
fn currents_off_and_analytic_reach_every_executed_state() {
    let base = base();
    let mut spec = fixed(&base);
    spec.currents = CurrentsChoice::Off {};
    let still = fly(&spec, &base);
    let states = &still.runs[0].states;
    assert!(
        states
            .iter()
            .all(|s| s.current_u_mps == Some(0.0) && s.current_v_mps == Some(0.0))
    );
    spec.currents = CurrentsChoice::Analytic {
        field: current_preset("uniform", &spec.region.domain).unwrap(),
    };
    let drift = fly(&spec, &base);
    let AnalyticCurrent::Uniform { u_mps, v_mps } = current_preset("uniform", &spec.region.domain).unwrap() else {
        unreachable!()
    };
    assert!(
        drift.runs[0]
            .states
            .iter()
            .all(|s| s.current_u_mps == Some(u_mps) && s.current_v_mps == Some(v_mps))
    );
    assert_ne!(still.fingerprint, drift.fingerprint);
}

#[test]
fn science_off_leaves_skill_undefined_and_a_generated_field_scores() {
    let base = base();
    let mut spec = fixed(&base);
    spec.science = ScienceChoice::Off {};
    let off = fly(&spec, &base);
    assert_eq!(off.metrics.science.skill, None);
    assert_eq!(off.metrics.science.rmse_prior, 0.0);
    spec.science = ScienceChoice::Osse {
        spec: science_preset("eddy", &spec.region.domain, 5).unwrap(),
        roughness: None,
    };
    let eddy = fly(&spec, &base);
    let s = eddy.metrics.science.skill.unwrap();
    assert!(s.is_finite() && s != 0.0, "{s}");
    assert!(eddy.metrics.dive.accepted_observations > 100);
}

#[test]
fn a_manual_route_flies_with_its_provenance() {
    let base = base();
    let mut spec = fixed(&base);
    let g = &spec.mission.fleet[0];
    let wp = |lon, lat| Waypoint::at(GeoPoint::new(lon, lat), &spec.mission.waypoints);
    spec.route = RouteChoice::Plan {
        plan: FleetPlan {
            plans: vec![Plan {
                glider_id: g.id.clone(),
                waypoints: vec![
                    wp(-87.35, 29.75),
                    wp(-87.55, 29.55),
                    wp(g.recovery.lon_deg, g.recovery.lat_deg),
                ],
                provenance: PlanProvenance {
                    planner: "manual".to_owned(),
                    version: "page".to_owned(),
                    seed: 0,
                    params: serde_json::Value::Null,
                },
            }],
        },
        answers: Vec::new(),
    };
    let r = fly(&spec, &base);
    assert_eq!(r.planner.id, "manual");
    assert_eq!(r.plan.plans[0].waypoints.len(), 3);
    assert!(r.metrics.operational.recovered);
}

#[test]
fn a_spec_with_recorded_answers_flies_the_closed_loop_run_again() {
    let base = base();
    let mut spec = fixed(&base);
    spec.route = RouteChoice::Planner {
        planner: "adaptive-science".into(),
        seed: 2,
    };
    let closed = fly(&spec, &base);
    let answers = glider_core::pipeline::closed_loop::Replay::of(&closed.runs)
        .answers()
        .to_vec();
    assert!(answers.len() >= 3, "{} recorded answers", answers.len());
    // The page's form: the first plan and every answer, no planner needed.
    spec.route = RouteChoice::Plan {
        plan: closed.plan.clone(),
        answers,
    };
    let text = serde_json::to_string(&spec).unwrap();
    assert!(text.contains(r#""answer":"replace""#), "the answers are in the spec");
    let again = fly(&ExperimentSpec::from_json(&text).unwrap(), &base);
    assert_eq!(again.fingerprint, closed.fingerprint);
    // Without them it is the open-loop first plan: another run.
    spec.route = RouteChoice::Plan {
        plan: closed.plan.clone(),
        answers: Vec::new(),
    };
    assert_ne!(fly(&spec, &base).fingerprint, closed.fingerprint);
}

#[test]
fn a_no_go_zone_over_the_route_is_refused_by_name() {
    let base = base();
    let mut spec = fixed(&base);
    spec.region.no_go = vec![NoGoZone {
        name: "exercise area".to_owned(),
        polygon: vec![
            GeoPoint::new(-87.50, 29.55),
            GeoPoint::new(-87.38, 29.55),
            GeoPoint::new(-87.38, 29.70),
            GeoPoint::new(-87.50, 29.70),
        ],
    }];
    let pack = spec.build(&base, &etopo5()).unwrap();
    let err = spec.run(&Episode::from_pack(pack).unwrap()).unwrap_err();
    assert!(
        matches!(
            &err,
            DesignError::Experiment(ExperimentError::Plan(PlanError::LegBlocked { .. }))
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("exercise area"), "{err}");
    // A refusal the page answers with "choose a planner that goes around": by its kind.
    let DesignError::Experiment(ExperimentError::Plan(p)) = &err else {
        unreachable!()
    };
    assert!(p.is_crossing());
    let empty = PlanError::Empty {
        glider: "g1".to_owned(),
    };
    assert!(!empty.is_crossing() && !PlanError::FleetMismatch("2 plans for 1 glider".to_owned()).is_crossing());
}

#[test]
fn bad_choices_are_refused_with_what_is_wrong() {
    let base = base();
    let source = etopo5();
    let try_build = |edit: &dyn Fn(&mut ExperimentSpec)| {
        let mut spec = fixed(&base);
        edit(&mut spec);
        spec.build(&base, &source).unwrap_err()
    };
    let e = try_build(&|s| s.region.domain = BoundingBox::new(-88.0, 29.0, -87.9, 29.5).unwrap());
    assert!(matches!(e, DesignError::WindowTooSmall { .. }), "{e}");
    let e = try_build(&|s| s.region.resolution_deg = 0.0001);
    assert!(
        matches!(e, DesignError::Resolution(_)) && e.to_string().contains("0.0001"),
        "{e}"
    );
    let e = try_build(&|s| s.region.resolution_deg = f64::NAN);
    assert!(matches!(e, DesignError::Resolution(_)), "{e}");
    let e = try_build(&|s| {
        s.region.domain = BoundingBox::new(-97.0, 19.0, -82.0, 30.5).unwrap();
        s.region.resolution_deg = 0.005;
    });
    assert!(matches!(e, DesignError::TooManyCells { .. }), "{e}");
    let e = try_build(&|s| s.region.domain = BoundingBox::new(-70.0, 40.0, -69.0, 41.0).unwrap());
    assert!(matches!(e, DesignError::NotCovered { .. }), "{e}");
    let e = try_build(&|s| s.base = "dse".to_owned());
    assert!(matches!(e, DesignError::WrongBase { .. }), "{e}");
    let e = try_build(&|s| {
        s.currents = CurrentsChoice::Analytic {
            field: AnalyticCurrent::Uniform {
                u_mps: f64::NAN,
                v_mps: 0.0,
            },
        }
    });
    assert!(matches!(e, DesignError::Currents(_)), "{e}");
    assert!(matches!(
        ExperimentSpec::from_json(r#"{"format":"other/1"}"#),
        Err(DesignError::Parse(_))
    ));
    // A value of the wrong shape is named by where it sits in the spec, as a page or a
    // script shows it, not only by a line and column of text its user never saw (inside a
    // tagged choice such as `segments`, serde reports the choice's end: it is named).
    let mut text = serde_json::to_value(fixed(&base)).unwrap();
    text["segments"] = serde_json::json!({"mode": "sectors", "center": {"lon_deg": -87.5, "lat_deg": 29.8}, "count": -3, "assign": []});
    let e = ExperimentSpec::from_json(&text.to_string()).unwrap_err();
    assert!(
        e.to_string()
            .contains("`segments`: invalid value: integer `-3`, expected u32"),
        "{e}"
    );
    text["segments"] = serde_json::json!({"mode": "sectors"});
    let e = ExperimentSpec::from_json(&text.to_string()).unwrap_err();
    assert!(e.to_string().contains("`segments`: missing field `center`"), "{e}");
    let e = ExperimentSpec::from_json(&format!("{} x", serde_json::to_string(&fixed(&base)).unwrap())).unwrap_err();
    assert!(e.to_string().contains("trailing characters"), "{e}");
    text = serde_json::to_value(fixed(&base)).unwrap();
    text["mission"]["clock"]["horizon_s"] = "long".into();
    let e = ExperimentSpec::from_json(&text.to_string()).unwrap_err();
    assert!(
        e.to_string()
            .contains("`mission.clock.horizon_s`: invalid type: string \"long\""),
        "{e}"
    );
    // A misspelt name is refused by its path, not ignored (the run would fly without it):
    // in a struct, in a fleet member, at the top, and in a tagged choice's variant.
    let spelt = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = serde_json::to_value(fixed(&base)).unwrap();
        edit(&mut v);
        ExperimentSpec::from_json(&v.to_string()).unwrap_err().to_string()
    };
    let e = spelt(&|v| v["mission"]["fleet"][0]["vehicle"]["speeed_mps"] = 0.3.into());
    assert!(
        e.contains("`mission.fleet[0].vehicle.speeed_mps` is not a field of the spec (expected one of ")
            && e.contains("`speed_mps`"),
        "{e}"
    );
    let e = spelt(&|v| v["chek_plan"] = false.into());
    assert!(e.contains("`chek_plan` is not a field"), "{e}");
    let e = spelt(&|v| v["mission"]["observation"]["interval"] = 60.into());
    assert!(e.contains("`mission.observation.interval` is not a field"), "{e}");
    let e = spelt(&|v| v["route"]["sed"] = 3.into());
    assert!(
        e.contains("`route.sed` is not a field of the spec (expected `planner` or `seed`;"),
        "{e}"
    );
    let e = spelt(&|v| {
        v["segments"] = serde_json::json!({"mode": "corridor", "line": [], "half_width_m": 10.0, "half_width_km": 8.0})
    });
    assert!(e.contains("`segments.half_width_km` is not a field"), "{e}");
    // Inside a tagged choice's own members too, which `serde` buffers before it reads
    // them: a generator's parameter, and a choice with no members of its own.
    let e = spelt(&|v| {
        v["currents"] = serde_json::json!({"source": "analytic",
            "field": {"generator": "uniform", "u_mps": 0.2, "v_mps": 0.0, "w_mps": 1.0}})
    });
    assert!(e.contains("`currents.field.w_mps` is not a field"), "{e}");
    let e = spelt(&|v| v["currents"] = serde_json::json!({"source": "frozen", "field": {}}));
    assert!(
        e.contains("`currents.field` is not a field of the spec (there are no fields;"),
        "{e}"
    );
    let e = spelt(&|v| v["segments"] = serde_json::json!({"mode": "off", "count": 4}));
    assert!(e.contains("`segments.count` is not a field"), "{e}");
    let mut text = serde_json::to_value(fixed(&base)).unwrap();
    text["format"] = "glider-range-experiment/0".into();
    assert!(matches!(
        ExperimentSpec::from_json(&text.to_string()),
        Err(DesignError::Format(_))
    ));
    let mut spec = fixed(&base);
    spec.route = RouteChoice::Planner {
        planner: "teleport".to_owned(),
        seed: 1,
    };
    let episode = Episode::from_pack(base.clone()).unwrap();
    assert!(matches!(spec.run(&episode), Err(DesignError::Planner(_))));
    spec.route = RouteChoice::Planner {
        planner: "direct".to_owned(),
        seed: 1,
    };
    spec.mission.clock.horizon_s = 12.0 * 3600.0;
    let e = spec.run(&episode).unwrap_err();
    assert!(e.to_string().contains("lower bound"), "{e}");
}

#[test]
fn an_imported_reference_is_what_the_glider_observes_and_its_level_means_the_prior() {
    use glider_core::foundation::grid::{Axes4, Field4, PointsAxis, RegularAxis};
    use glider_core::foundation::provenance::Provenance;
    use glider_core::pipeline::experiment::ImportedField;
    let base = base();
    let mut spec = fixed(&base);
    let d = spec.region.domain;
    let axes = Axes4 {
        time_s: PointsAxis::new("time", vec![0.0, 216_000.0]).unwrap(),
        depth_m: PointsAxis::new("depth", vec![0.0, 50.0, 200.0]).unwrap(),
        geometry: glider_core::foundation::grid::GridGeometry {
            lon: RegularAxis::new("lon", d.west_deg, 0.05, 23).unwrap(),
            lat: RegularAxis::new("lat", d.south_deg, 0.05, 30).unwrap(),
        },
    };
    // Linear in lon and depth: multilinear interpolation reproduces it exactly.
    let truth = |lon: f64, z: f64| 26.0 + 2.0 * (lon - d.west_deg) - 0.02 * z;
    let field = Field4::from_fn("temperature", axes.clone(), |q, z, _| {
        truth(glider_core::foundation::geo::deg_from_rad(q.lon_rad), z)
    })
    .unwrap();
    spec.science = ScienceChoice::Imported {
        reference: Box::new(ImportedField {
            field,
            provenance: Provenance::generator("test_field", &serde_json::json!({ "truth": "26 + 2 Δlon − 0.02 z" })),
        }),
        prior: None,
        uncertainty: None,
        sampling_value: None,
    };
    let r = fly(&spec, &base);
    // Uncertainty and sampling value imported beside it replace the base's, and the planner
    // view holds them: the sampling value only in the east half, the uncertainty 0.3 flat.
    let mid = 0.5 * (d.west_deg + d.east_deg);
    let side = |name: &str, f: &dyn Fn(f64) -> f64| {
        Some(Box::new(ImportedField {
            field: Field4::from_fn(name, axes.clone(), |q, _, _| {
                f(glider_core::foundation::geo::deg_from_rad(q.lon_rad))
            })
            .unwrap(),
            provenance: Provenance::generator(name, &serde_json::json!({})),
        }))
    };
    let mut with_roles = spec.clone();
    if let ScienceChoice::Imported {
        uncertainty,
        sampling_value,
        ..
    } = &mut with_roles.science
    {
        *uncertainty = side("uncertainty", &|_| 0.3);
        *sampling_value = side("sampling_value", &|lon| if lon > mid { 1.0 } else { 0.0 });
    }
    let env = with_roles.build(&base, &etopo5()).unwrap().environment;
    let p = GeoPoint::new(mid + 0.2, 29.5).to_lonlat("p").unwrap();
    let w = GeoPoint::new(mid - 0.2, 29.5).to_lonlat("w").unwrap();
    assert_eq!(env.sampling_value.sample(p, 10.0, 0.0).unwrap(), 1.0);
    assert_eq!(env.sampling_value.sample(w, 10.0, 0.0).unwrap(), 0.0);
    assert!((env.uncertainty.sample(w, 10.0, 0.0).unwrap() - 0.3).abs() < 1e-6);
    assert!(
        serde_json::to_string(&env.provenance)
            .unwrap()
            .contains("sampling value imported")
    );
    let kept = spec.build(&base, &etopo5()).unwrap().environment;
    assert_eq!(
        kept.uncertainty, base.environment.uncertainty,
        "without them the base's stay"
    );
    let accepted: Vec<_> = r.observations.iter().filter(|o| o.value.is_some()).collect();
    assert!(accepted.len() > 100);
    for o in accepted {
        let want = truth(o.lon_deg, o.depth_m.min(200.0));
        assert!((o.value.unwrap() - want).abs() < 1e-3, "{} vs {want}", o.value.unwrap());
    }
    let s = r.metrics.science.skill.unwrap();
    assert!(s > 0.0, "observing a field the flat prior lacks helps: {s}");
}

/// The Science tab's knobs. With noiseless observations the posterior's error is the prior's
/// scaled by the same factor everywhere (innovations are −e·δ), so the prior error level
/// scales both RMSEs by `e` and leaves the skill where it was: a closed form the evaluator
/// must meet. The kernel is the evaluator's: a broader one scores differently, a negative
/// prior weight is refused by name.
#[test]
fn the_prior_error_level_scales_both_rmses_and_the_kernel_is_editable() {
    let base = base();
    assert_eq!(base.mission.observation.noise_std, 0.0);
    let mut spec = fixed(&base);
    let one = fly(&spec, &base).metrics.science;
    spec.prior_error = Some(2.0);
    let two = fly(&spec, &base).metrics.science;
    assert!(
        (two.rmse_prior / one.rmse_prior - 2.0).abs() < 1e-5,
        "{} {}",
        two.rmse_prior,
        one.rmse_prior
    );
    assert!((two.rmse_post / one.rmse_post - 2.0).abs() < 1e-5);
    assert!((two.skill.unwrap() - one.skill.unwrap()).abs() < 1e-5);
    spec.prior_error = Some(0.0);
    let perfect = fly(&spec, &base).metrics.science;
    assert!(perfect.rmse_prior < 1e-6 * one.rmse_prior, "a perfect prior");
    spec.prior_error = Some(f64::NAN);
    let e = spec.build(&base, &etopo5()).unwrap_err().to_string();
    assert!(e.contains("prior_error"), "{e}");

    let mut spec = fixed(&base);
    let mut kernel = base.environment.objective.kernel;
    kernel.horizontal_scale_m *= 4.0;
    spec.kernel = Some(kernel);
    let broad = fly(&spec, &base).metrics.science;
    assert_eq!(broad.rmse_prior, one.rmse_prior);
    assert_ne!(broad.skill, one.skill);
    kernel.prior_weight = -1.0;
    spec.kernel = Some(kernel);
    let e = spec.build(&base, &etopo5()).unwrap_err().to_string();
    assert!(e.contains("objective.kernel.prior_weight"), "{e}");
}

/// The Currents tab's forecast: the planner view holds it, the glider flies the truth, the
/// spec round-trips, and bad levels are refused.
#[test]
fn a_forecast_in_the_spec_is_what_planners_see() {
    use glider_core::pipeline::experiment::RouteChoice;
    use glider_core::world::currents::ForecastSpec;
    let base = base();
    let mut spec = fixed(&base);
    spec.route = RouteChoice::Planner {
        planner: "current-astar".into(),
        seed: 1,
    };
    let truth = fly(&spec, &base);
    spec.forecast = Some(ForecastSpec {
        error: 3.0,
        seed: 2,
        issue_interval_s: Some(86_400.0),
    });
    let pack = spec.build(&base, &etopo5()).unwrap();
    assert_eq!(pack.forecast, spec.forecast);
    assert!(pack.title.contains("forecast"), "{}", pack.title);
    let episode = Episode::from_pack(pack).unwrap();
    assert_ne!(episode.planner_currents(), episode.currents());
    let m = episode.mission().clone();
    let view = glider_core::pipeline::run::sealed_view(&episode, &m).unwrap();
    assert_eq!(
        view.currents,
        episode.forecasts()[0].currents.spec().for_planners(),
        "the view holds the forecast (its generators' parameters withheld)"
    );
    // Current A* keeps the straight line in the frozen CSF (its current is weak), so the
    // same plan flies the same track: the glider flies the truth.
    let seen = spec.run(&episode).unwrap();
    assert_eq!(seen.plan, truth.plan);
    assert_eq!(seen.runs[0].track, truth.runs[0].track);
    // Round trip through JSON, as the URL hash and the page carry the spec.
    let text = serde_json::to_string(&spec).unwrap();
    assert_eq!(ExperimentSpec::from_json(&text).unwrap(), spec);
    spec.forecast = Some(ForecastSpec {
        error: 7.0,
        seed: 2,
        issue_interval_s: None,
    });
    let e = spec
        .build(&base, &etopo5())
        .and_then(|p| Ok(Episode::from_pack(p)?))
        .unwrap_err();
    assert!(e.to_string().contains("forecast error level 7"), "{e}");
}
