//! Golden determinism digest: the reference CSF mission (direct planner, seed 1, fixed
//! dive) must give the same fingerprint natively and in wasm. The digest is checked in;
//! after an intentional change to the science, regenerate it natively with
//! `GLIDER_BLESS=1 cargo test -p glider_core --test golden` and say why in the commit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::vehicle::mission::DivePreset;

const PACK: &str = include_str!("../../../episodes/csf/episode.json");
const GOLDEN: &str = include_str!("golden/csf-direct-seed1-fixed.txt");

#[test]
fn csf_reference_mission_fingerprint_is_golden() {
    let episode = Episode::from_json(PACK).unwrap();
    let options = RunOptions {
        dive: Some(DivePreset::Fixed),
        ..RunOptions::default()
    };
    let result = run_planner(&episode, &Direct, 1, options).unwrap();
    let manifest = result.export().unwrap().pop().unwrap();
    let digest = format!(
        "fingerprint {}\nmanifest {}\nepisode {}\n",
        result.fingerprint,
        glider_core::foundation::canonical::sha256_hex(&manifest.bytes),
        episode.digest()
    );
    glider_testdata::golden::check(
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/csf-direct-seed1-fixed.txt"),
        GOLDEN,
        &digest,
    );
}

const FLIGHT_GOLDEN: &str = include_str!("golden/csf-direct-seed1-fixed-flight-tiers.txt");

/// The same mission at the steady- and dynamic-flight tiers: the flight model inside the
/// engine gives the same bits natively and in wasm.
#[test]
fn csf_reference_mission_at_the_flight_tiers_is_golden() {
    use glider_core::vehicle::flight::vehicle::FlightTier;
    let episode = Episode::from_json(PACK).unwrap();
    let mut digest = String::new();
    for tier in [FlightTier::SteadyFlight, FlightTier::DynamicFlight] {
        let options = RunOptions {
            dive: Some(DivePreset::Fixed),
            flight: Some(tier),
            ..RunOptions::default()
        };
        let result = run_planner(&episode, &Direct, 1, options).unwrap();
        digest.push_str(&format!("{} {}\n", tier.name(), result.fingerprint));
    }
    glider_testdata::golden::check(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/golden/csf-direct-seed1-fixed-flight-tiers.txt"
        ),
        FLIGHT_GOLDEN,
        &digest,
    );
}
