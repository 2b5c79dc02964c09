//! The built-in data: the compact relief is the NetCDF import of the ETOPO5 Gulf grid, bit
//! for bit, and the frozen packs rebuilt from it equal the committed `episode.json` files,
//! natively and in wasm (`scripts/test.sh` runs this file under `wasm-pack test --node`):
//! the page's science worker builds its packs this way instead of carrying them.
//! `GLIDER_BLESS=1 cargo test -p glider_formats --test builtin` rewrites the compact relief
//! from `tests/data/gom_etopo5.nc` (natively); say why in the commit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glider_core::foundation::canonical::to_canonical_file;
use glider_core::pipeline::frozen;
use glider_formats::builtin;

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_compact_relief_is_the_netcdf_import_bit_for_bit() {
    let nc = std::fs::read(glider_testdata::repo_root().join("tests/data/gom_etopo5.nc")).unwrap();
    let imported = builtin::relief_from(builtin::RELIEF_NAME, nc).unwrap();
    let bytes = glider_formats::compact::encode(&imported).unwrap();
    let path = glider_testdata::repo_root().join("episodes/relief/gom_etopo5.glrelief");
    if glider_testdata::golden::bless("GLIDER_BLESS", &path.to_string_lossy(), &bytes) {
        return;
    }
    assert!(
        bytes == builtin::RELIEF_COMPACT,
        "episodes/relief/gom_etopo5.glrelief is not the import of tests/data/gom_etopo5.nc; \
         rerun with GLIDER_BLESS=1 after an intentional change"
    );
    let decoded = builtin::source_relief().unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&decoded.depth_m.values), bits(&imported.depth_m.values));
    assert_eq!(decoded.depth_m.geometry, imported.depth_m.geometry);
    assert_eq!(decoded.provenance, imported.provenance);
    assert!(
        bytes.len() < imported.depth_m.values.len() * 2 + 2048,
        "two bytes a cell"
    );
}

#[test]
fn packs_rebuilt_from_the_compact_relief_equal_the_committed_packs() {
    let relief = builtin::source_relief().unwrap();
    for (id, committed) in builtin::EPISODES {
        let rebuilt = to_canonical_file(&frozen::build(id, &relief).unwrap()).unwrap();
        assert!(
            rebuilt == committed,
            "{id}: the pack rebuilt from the relief differs from episodes/{id}/episode.json"
        );
    }
}
