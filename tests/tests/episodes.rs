//! The committed episode packs equal a fresh build from the real ETOPO5 grid.
//! `GLIDER_BLESS=1 cargo test -p glider_tests --test episodes` rewrites them after an
//! intentional change to a builder (review the diff before committing).

use glider_core::foundation::canonical::to_canonical_file;
use glider_core::pipeline::frozen::{EPISODES, build};

#[test]
fn committed_packs_equal_a_fresh_build() {
    let bathymetry = glider_tests::gom_bathymetry();
    for id in EPISODES {
        let fresh = to_canonical_file(&build(id, &bathymetry).unwrap()).unwrap();
        // Also `glider-range episode build {id} --out episodes/{id}` rebuilds it.
        let path = glider_testdata::repo_root().join(format!("episodes/{id}/episode.json"));
        glider_testdata::golden::check_file(path, &fresh);
    }
}

/// A seeded family keeps its frozen episode's geometry and mission, draws a different ocean
/// for each seed (the same one for the same seed), and flies: its missions complete.
#[test]
fn a_seeded_family_draws_one_ocean_per_seed_on_the_frozen_geometry() {
    use glider_core::pipeline::episode::Episode;
    use glider_core::pipeline::families::{FAMILIES, build as family};
    use glider_core::pipeline::run::{RunOptions, run_planner};
    use glider_core::planning::planners;
    let bathymetry = glider_tests::gom_bathymetry();
    assert!(FAMILIES.contains(&"csf-seeded") && FAMILIES.contains(&"dse-seeded"));
    for (f, id) in [("csf-seeded", "csf"), ("dse-seeded", "dse")] {
        let frozen = build(id, &bathymetry).unwrap();
        let a = family(f, 1, 1.0, &bathymetry).unwrap();
        let again = family(f, 1, 1.0, &bathymetry).unwrap();
        let b = family(f, 2, 1.0, &bathymetry).unwrap();
        assert_eq!(
            to_canonical_file(&a).unwrap(),
            to_canonical_file(&again).unwrap(),
            "{f}: seeded, so repeatable"
        );
        assert_eq!(
            (a.id.as_str(), &a.bathymetry, &a.mission),
            (f, &frozen.bathymetry, &frozen.mission)
        );
        assert_ne!(a.environment, b.environment, "{f}: another seed, another ocean");
        assert_ne!(a.currents, b.currents, "{f}: and other currents");
        assert_ne!(a.environment, frozen.environment);
        let episode = Episode::from_pack(a).unwrap();
        let direct = planners::by_id("direct").unwrap();
        let r = run_planner(&episode, direct.as_ref(), 1, RunOptions::default()).unwrap();
        assert!(r.metrics.operational.completed, "{f}: the direct mission completes");
        assert!(r.metrics.science.skill.is_some_and(|s| s.is_finite()));
    }
    assert!(
        family("csf-frozen", 1, 1.0, &bathymetry)
            .unwrap_err()
            .to_string()
            .contains("unknown family `csf-frozen`")
    );
}

/// A forecast family is its seeded family's ocean with a forecast for the planners: the glider
/// flies the same truth, the planner view holds the forecast and nothing of the truth (swap
/// the truth and the view is byte-identical), and the forecast's skill says it is imperfect.
#[test]
fn a_forecast_family_shows_planners_the_forecast_and_flies_the_truth() {
    use glider_core::pipeline::episode::Episode;
    use glider_core::pipeline::families::{build as family, forecast_skill};
    use glider_core::pipeline::run::{RunOptions, run_planner, sealed_view};
    use glider_core::planning::planners;
    let bathymetry = glider_tests::gom_bathymetry();
    for geometry in ["csf", "dse"] {
        let truth = family(&format!("{geometry}-seeded"), 3, 1.0, &bathymetry).unwrap();
        let seen = family(&format!("{geometry}-forecast"), 3, 1.0, &bathymetry).unwrap();
        assert_eq!(
            (&seen.currents, &seen.environment),
            (&truth.currents, &truth.environment),
            "{geometry}: the same ocean"
        );
        let forecast = seen.forecast_currents.clone().expect("a forecast");
        let skill = forecast_skill(&seen.currents, &forecast).unwrap();
        assert!(
            skill.is_finite() && skill < 0.999,
            "{geometry}: an imperfect forecast, skill {skill}"
        );
        assert_eq!(forecast_skill(&seen.currents, &seen.currents), Some(1.0));
        // The error level scales the forecast's errors: none at 0, more at 2.
        let perfect = family(&format!("{geometry}-forecast"), 3, 0.0, &bathymetry).unwrap();
        assert_eq!(
            perfect.forecast_currents.as_ref(),
            Some(&perfect.currents),
            "{geometry}: level 0 is the truth"
        );
        let worse = family(&format!("{geometry}-forecast"), 3, 2.0, &bathymetry).unwrap();
        let worse_skill = forecast_skill(&worse.currents, worse.forecast_currents.as_ref().unwrap()).unwrap();
        assert!(
            worse_skill < skill,
            "{geometry}: level 2 ({worse_skill}) is worse than level 1 ({skill})"
        );
        // The view: the forecast, and nothing of the truth.
        let view = |pack| {
            let e = Episode::from_pack(pack).unwrap();
            let mission = e.mission().clone();
            to_canonical_file(&sealed_view(&e, &mission).unwrap()).unwrap()
        };
        let mut swapped = seen.clone();
        swapped.currents = family(&format!("{geometry}-seeded"), 4, 1.0, &bathymetry)
            .unwrap()
            .currents;
        assert_ne!(swapped.currents, seen.currents);
        assert_eq!(
            view(seen.clone()),
            view(swapped),
            "{geometry}: the truth currents do not reach the view"
        );
        assert_ne!(
            view(seen.clone()),
            view(truth.clone()),
            "{geometry}: the view holds the forecast, not the truth"
        );
        // The glider flies the truth: a plan that ignores currents flies the same track.
        let direct = planners::by_id("direct").unwrap();
        let fly = |pack| {
            run_planner(
                &Episode::from_pack(pack).unwrap(),
                direct.as_ref(),
                1,
                RunOptions::default(),
            )
            .unwrap()
        };
        assert_eq!(
            fly(seen).runs[0].track,
            fly(truth).runs[0].track,
            "{geometry}: the same truth under the glider"
        );
    }
}

/// A generator family keeps its geometry's seeded ocean (relief, currents, mission) and makes
/// the science with the generator, its parameters drawn around the preset by the seed
/// (repeatably), with a roughness realisation; a `-daily` family issues a forecast a day.
#[test]
fn generator_and_daily_families_draw_their_science_and_forecasts_from_the_seed() {
    use glider_core::pipeline::episode::Episode;
    use glider_core::pipeline::families::{all_families, build as family};
    let bathymetry = glider_tests::gom_bathymetry();
    let ids = all_families();
    for id in [
        "csf-plume",
        "dse-multiscale",
        "csf-bathymetry_linked",
        "csf-daily",
        "dse-daily",
    ] {
        assert!(ids.iter().any(|f| f == id), "{id} in {ids:?}");
    }
    let seeded = family("csf-seeded", 4, 1.0, &bathymetry).unwrap();
    let a = family("csf-plume", 4, 1.0, &bathymetry).unwrap();
    let again = family("csf-plume", 4, 1.0, &bathymetry).unwrap();
    let b = family("csf-plume", 5, 1.0, &bathymetry).unwrap();
    assert_eq!(to_canonical_file(&a).unwrap(), to_canonical_file(&again).unwrap());
    assert_eq!(
        (&a.currents, &a.bathymetry, &a.mission),
        (&seeded.currents, &seeded.bathymetry, &seeded.mission)
    );
    let generator =
        |p: &glider_core::pipeline::episode::EpisodePack| serde_json::to_value(&p.environment.provenance).unwrap();
    let (ga, gb) = (generator(&a).to_string(), generator(&b).to_string());
    assert!(ga.contains("plume") && ga.contains("roughness"), "{ga}");
    assert_ne!(ga, gb, "another seed draws other parameters and roughness");
    let daily = Episode::from_pack(family("dse-daily", 4, 1.0, &bathymetry).unwrap()).unwrap();
    assert_eq!(daily.forecasts().len(), 3, "issues at 0, 24 and 48 h");
    assert!(daily.forecast_skills().iter().all(|s| s.is_some_and(|s| s < 1.0)));
    let e = family("csf-tsunami", 1, 1.0, &bathymetry).unwrap_err().to_string();
    assert!(
        e.contains("csf-bathymetry_linked"),
        "the refusal lists the families: {e}"
    );
}
