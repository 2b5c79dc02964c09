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
    for (f, id) in FAMILIES.iter().zip(EPISODES) {
        let frozen = build(id, &bathymetry).unwrap();
        let a = family(f, 1, &bathymetry).unwrap();
        let again = family(f, 1, &bathymetry).unwrap();
        let b = family(f, 2, &bathymetry).unwrap();
        assert_eq!(
            to_canonical_file(&a).unwrap(),
            to_canonical_file(&again).unwrap(),
            "{f}: seeded, so repeatable"
        );
        assert_eq!(
            (a.id.as_str(), &a.bathymetry, &a.mission),
            (*f, &frozen.bathymetry, &frozen.mission)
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
        family("csf-frozen", 1, &bathymetry)
            .unwrap_err()
            .to_string()
            .contains("unknown family `csf-frozen`")
    );
}
