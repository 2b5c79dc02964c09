//! The 54-mission controlled benchmark gives the same fingerprint for every mission
//! natively and in wasm, and every mission completes and is recovered without a hard
//! violation. The list is checked in; after an intentional change to the science,
//! regenerate it natively with `GLIDER_BLESS=1 cargo test -p glider_core --test benchmark`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glider_core::benchmark::{matrix, run_case};
use glider_core::episode::Episode;

const CSF: &str = include_str!("../../../episodes/csf/episode.json");
const DSE: &str = include_str!("../../../episodes/dse/episode.json");
const GOLDEN: &str = include_str!("golden/benchmark-54.txt");

#[test]
fn all_54_missions_match_their_golden_fingerprints() {
    let episodes = [
        ("csf", Episode::from_json(CSF).unwrap()),
        ("dse", Episode::from_json(DSE).unwrap()),
    ];
    let cases = matrix(&["csf", "dse"], &[1, 2, 3]);
    assert_eq!(cases.len(), 54);
    let mut lines = String::new();
    for case in &cases {
        let episode = &episodes.iter().find(|(id, _)| *id == case.episode).unwrap().1;
        let r = run_case(episode, case).unwrap();
        let o = &r.metrics.operational;
        assert!(o.completed && o.recovered && o.hard_violations == 0, "{case:?}");
        assert!(o.duration_h <= 60.0);
        lines.push_str(&format!(
            "{} {} {} {} {}\n",
            case.episode,
            case.planner,
            case.seed,
            case.dive.name(),
            r.fingerprint
        ));
    }
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("GLIDER_BLESS").is_some() {
        std::fs::write(
            concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/benchmark-54.txt"),
            &lines,
        )
        .unwrap();
        return;
    }
    assert_eq!(lines, GOLDEN);
}
