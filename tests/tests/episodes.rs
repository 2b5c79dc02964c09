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
        let path = format!("{}/../episodes/{id}/episode.json", env!("CARGO_MANIFEST_DIR"));
        if std::env::var_os("GLIDER_BLESS").is_some() {
            std::fs::write(&path, &fresh).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap();
        assert!(
            committed == fresh,
            "episodes/{id}/episode.json differs from a fresh build; rebuild with `glider-range episode build {id} --out episodes/{id}`"
        );
    }
}
