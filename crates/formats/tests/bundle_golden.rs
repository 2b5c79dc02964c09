//! The artifact bundle of the reference mission (CSF, direct, seed 1, fixed dive) is the
//! same zip, byte for byte, natively, in wasm (`scripts/test.sh` runs this file under
//! wasm-bindgen-test-runner) and from the page (tests/browser/smoke.mjs reads the same
//! golden). Regenerate natively with `GLIDER_BLESS=1 cargo test -p glider_formats --test
//! bundle_golden` after an intentional change, and say why in the commit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glider_core::foundation::canonical::sha256_hex;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::vehicle::mission::DivePreset;
use glider_formats::bundle::{read_bundle, write_bundle};

const PACK: &str = include_str!("../../../episodes/csf/episode.json");
const GOLDEN: &str = include_str!("golden/bundle-csf-direct-seed1-fixed.txt");

#[test]
fn the_reference_bundle_is_golden_and_reads_back() {
    let episode = Episode::from_json(PACK).unwrap();
    let options = RunOptions {
        dive: Some(DivePreset::Fixed),
        ..RunOptions::default()
    };
    let result = run_planner(&episode, &Direct, 1, options).unwrap();
    let zip = write_bundle(&episode, &result).unwrap();
    let text = format!("bundle {} bytes {}\n", sha256_hex(&zip), zip.len());
    glider_testdata::golden::check(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/golden/bundle-csf-direct-seed1-fixed.txt"
        ),
        GOLDEN,
        &text,
    );
    let back = read_bundle("csf.zip", &zip).unwrap();
    assert_eq!(back.result.fingerprint, result.fingerprint);
    assert_eq!(back.episode.digest(), episode.digest());
}

#[test]
fn an_edited_bundle_is_refused_by_name() {
    let episode = Episode::from_json(PACK).unwrap();
    let result = run_planner(&episode, &Direct, 1, RunOptions::default()).unwrap();
    let mut zip = write_bundle(&episode, &result).unwrap();
    let at = zip.len() / 2;
    zip[at] ^= 0x40;
    let err = read_bundle("edited.zip", &zip)
        .err()
        .expect("an edited bundle is refused")
        .to_string();
    assert!(err.starts_with("edited.zip"), "{err}");
    let err = read_bundle("short.zip", &zip[..100])
        .err()
        .expect("a cut bundle is refused")
        .to_string();
    assert!(
        err.contains("short.zip") && err.contains("not a readable artifact bundle"),
        "{err}"
    );
}
