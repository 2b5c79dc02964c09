//! The 54-mission controlled benchmark gives the same fingerprint for every mission
//! natively and in wasm, and every mission completes and is recovered without a hard
//! violation. The list is checked in; after an intentional change to the science,
//! regenerate it natively with `GLIDER_BLESS=1 cargo test -p glider_core --test benchmark`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glider_core::pipeline::benchmark::{fingerprint_lines, run_matrix};
use glider_core::pipeline::episode::Episode;

const CSF: &str = include_str!("../../../episodes/csf/episode.json");
const DSE: &str = include_str!("../../../episodes/dse/episode.json");
const GOLDEN: &str = include_str!("golden/benchmark-54.txt");

#[test]
fn all_54_missions_match_their_golden_fingerprints() {
    let (csf, dse) = (Episode::from_json(CSF).unwrap(), Episode::from_json(DSE).unwrap());
    let results = run_matrix(&[("csf", &csf), ("dse", &dse)], &[1, 2, 3]).unwrap();
    assert_eq!(results.len(), 54);
    for (case, r) in &results {
        let o = &r.metrics.operational;
        assert!(
            o.completed && o.recovered && o.hard_violations == 0 && o.duration_h <= 60.0,
            "{case:?}"
        );
    }
    let lines = fingerprint_lines(&results);
    glider_testdata::golden::check(
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/benchmark-54.txt"),
        GOLDEN,
        &lines,
    );
}

/// The same 54 missions with each distinct open-loop flight flown once and each
/// episode and dive policy planned on one view (`glider_core::pipeline::flights`, as
/// `glider-range bench` runs them): every case still gets the golden fingerprint of
/// flying it on its own, from fewer flights than cases.
#[test]
fn the_54_missions_with_shared_flights_match_the_goldens() {
    use glider_core::pipeline::benchmark::{Case, matrix};
    use glider_core::pipeline::flights::Flights;
    use glider_core::pipeline::run::RunOptions;
    use glider_core::planning::planners::{Planner, by_id};
    use glider_core::vehicle::flight::vehicle::FlightTier;
    let (csf, dse) = (Episode::from_json(CSF).unwrap(), Episode::from_json(DSE).unwrap());
    let cases = matrix(&["csf", "dse"], &[1, 2, 3]);
    let mut flights = Flights::default();
    let mut results = Vec::new();
    // The matrix is grouped by episode, then dive policy.
    for group in cases.chunk_by(|a: &Case<'_>, b: &Case<'_>| (a.episode, a.dive) == (b.episode, b.dive)) {
        let episode = if group[0].episode == "csf" { &csf } else { &dse };
        let options = RunOptions {
            dive: Some(group[0].dive),
            flight: Some(FlightTier::Kinematic),
            ..RunOptions::default()
        };
        let planners: Vec<Box<dyn Planner>> = group.iter().map(|c| by_id(c.planner).unwrap()).collect();
        let asked: Vec<(&dyn Planner, u64)> = planners.iter().zip(group).map(|(p, c)| (p.as_ref(), c.seed)).collect();
        for (case, r) in group.iter().zip(flights.run_group(episode, options, &asked).unwrap()) {
            results.push((*case, r.unwrap()));
        }
    }
    assert_eq!(results.len(), 54);
    assert_eq!(fingerprint_lines(&results), GOLDEN);
    // The deterministic planners' seeds share a flight, and `direct`'s line is drawn by
    // current A* on CSF and bathymetry A* in DSE's deep water (docs/benchmark.md).
    assert_eq!(flights.len(), 20);
}
