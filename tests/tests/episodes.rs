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
