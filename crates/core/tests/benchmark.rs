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
