//! Golden determinism digests of imports from bytes: the ETOPO5 grid as classic NetCDF
//! and as NetCDF-4 (deflate, shuffle, chunks), the COG at full resolution and from an
//! overview, and the RTOFS current must give bit-identical fields natively and in wasm
//! (`scripts/test.sh` runs this file under wasm-bindgen-test-runner). After an intentional
//! change, regenerate natively with `GLIDER_BLESS=1 cargo test -p glider_formats --test
//! import_golden` and say why in the commit.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use std::sync::Arc;

use glider_core::foundation::canonical::{sha256_hex, to_canonical_json};
use glider_formats::Limits;
use glider_formats::geotiff::GeoTiff;
use glider_formats::import::Overrides;
use glider_formats::import::bathymetry::import_bathymetry;
use glider_formats::import::currents::import_currents;
use glider_formats::import::raster::{Target, import_geotiff_bathymetry};
use glider_formats::import::request::ImportRequest;
use glider_formats::netcdf::NetCdf;
use glider_formats::source::BytesSource;

const CLASSIC: &[u8] = include_bytes!("../../../tests/data/formats/conformance/gom_etopo5_classic.nc");
const NC4: &[u8] = include_bytes!("../../../tests/data/formats/conformance/gom_etopo5_nc4.nc");
const COG: &[u8] = include_bytes!("../../../tests/data/formats/geotiff-derived/gom_cog.tif");
const RTOFS: &[u8] = include_bytes!("../../../tests/data/formats/currents/wa_RTOFS_global.nc");
const GOLDEN: &str = include_str!("golden/imports.txt");

fn digest(value: &impl serde::Serialize) -> String {
    sha256_hex(to_canonical_json(value).unwrap().as_bytes())
}

#[test]
fn imports_from_bytes_are_golden() {
    let ov = Overrides::default();
    let nc = |name: &str, bytes: &[u8]| NetCdf::from_bytes(name, bytes.to_vec(), Limits::default()).unwrap();
    let mut lines = Vec::new();
    for (name, bytes) in [("classic", CLASSIC), ("nc4", NC4)] {
        let b = import_bathymetry(&nc(name, bytes), None, &ov, "").unwrap().bathymetry;
        lines.push(format!("bathymetry {name} {}", digest(&b.depth_m)));
    }
    let cog = GeoTiff::open("gom_cog.tif", Arc::new(BytesSource::new(COG)), Limits::default()).unwrap();
    for (label, resolution_deg) in [("cog-full", None), ("cog-overview", Some(0.3))] {
        let target = Target::Native {
            bbox: None,
            resolution_deg,
        };
        let b = import_geotiff_bathymetry(&cog, target, &ov, "").unwrap().bathymetry;
        lines.push(format!("bathymetry {label} {}", digest(&b.depth_m)));
    }
    let c = import_currents(&nc("rtofs", RTOFS), &ImportRequest::whole(0), &ov)
        .unwrap()
        .current;
    lines.push(format!("currents rtofs {}", digest(&c)));
    let text = lines.join("\n") + "\n";
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("GLIDER_BLESS").is_some() {
        std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/imports.txt"), &text).unwrap();
        return;
    }
    assert_eq!(text, GOLDEN);
}
