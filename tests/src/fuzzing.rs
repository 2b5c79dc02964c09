//! What the parsers are fuzzed with, called by the `cargo fuzz` targets in `fuzz/` and by
//! the stable mutation smoke test (`tests/tests/fuzz_smoke.rs`), so the nightly fuzzer and
//! the ordinary test run exercise exactly the same code. Two kinds of body: one per parser,
//! which runs only that parser and so runs fast ([`netcdf_classic`], [`netcdf4`],
//! [`geotiff_read`], [`slocum`], [`plan`], [`bundle`], [`spec`]); and the page's whole path
//! for a dropped file ([`netcdf`], [`geotiff`]: every importer too, slower).
//!
//! A body passes when it returns: every result, `Ok` or `Err`, is fine; a panic, an abort
//! on allocation or a hang is the bug. The bodies drive the whole path a dropped file takes
//! in the page: open, `inspect` (every variable streamed through CF decoding), and each
//! importer that could apply (bathymetry, currents, ROMS, NEMO, glider DAC, scalar fields). The cell limit is small so a fuzzed header cannot make a
//! legitimate-looking read that is merely slow.

use glider_core::vehicle::mission::WaypointDefaults;
use glider_formats::Limits;
use glider_formats::geotiff::GeoTiff;
use glider_formats::import::Overrides;
use glider_formats::import::currents::import_currents;
use glider_formats::import::raster::{Target, import_geotiff_bathymetry};
use glider_formats::import::request::ImportRequest;
use glider_formats::netcdf::{Decode, NetCdf};
use glider_formats::source::BytesSource;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use std::sync::Arc;

/// Limits used under fuzzing: 1 Mi values (8 MiB as f64) per read.
pub const FUZZ_LIMITS: Limits = Limits { max_cells: 1 << 20 };

/// A NetCDF file of any kind: open, inspect, then every importer.
pub fn netcdf(data: &[u8]) {
    let _ = glider_formats::inspect::inspect_bytes("fuzz.nc", data.to_vec(), FUZZ_LIMITS);
    let Ok(nc) = NetCdf::from_bytes("fuzz.nc", data.to_vec(), FUZZ_LIMITS) else {
        return;
    };
    let ov = Overrides::default();
    let _ = glider_formats::import::bathymetry::import_bathymetry(&nc, None, &ov, "fuzz");
    let req = ImportRequest::whole(0);
    let _ = import_currents(&nc, &req, &ov);
    let _ = glider_formats::import::roms::import_roms(&nc, &req, &ov);
    let _ = glider_formats::import::nemo::import_nemo(&nc, &nc, &req, &ov);
    let _ = glider_formats::import::glider_dac::import_glider_dac(&nc);
    let _ = glider_formats::import::scalar::import_scalar(&nc, &req, &ov, Some("degC"));
}

/// A GeoTIFF or COG: open, inspect, import its relief at full and overview resolution.
pub fn geotiff(data: &[u8]) {
    let _ = glider_formats::inspect::inspect_bytes("fuzz.tif", data.to_vec(), FUZZ_LIMITS);
    let source = Arc::new(BytesSource::new(data.to_vec()));
    let Ok(gt) = GeoTiff::open("fuzz.tif", source, FUZZ_LIMITS) else {
        return;
    };
    let ov = Overrides::default();
    for resolution_deg in [None, Some(1.0)] {
        let target = Target::Native {
            bbox: None,
            resolution_deg,
        };
        let _ = import_geotiff_bathymetry(&gt, target, &ov, "fuzz");
    }
}

/// A plan file read as each of the three plan formats.
pub fn plan(data: &[u8]) {
    let defaults = WaypointDefaults {
        acceptance_radius_m: 500.0,
        dwell_s: 0.0,
    };
    for name in ["fuzz.json", "fuzz.geojson", "fuzz.csv"] {
        let _ = glider_formats::plan_import::read_plan(name, data, "g1", &defaults);
    }
}

/// An artifact bundle (zip), as the page's "Check a bundle" and `verify` read one.
pub fn bundle(data: &[u8]) {
    let _ = glider_formats::bundle::read_bundle("fuzz.zip", data);
}

/// Every variable of an opened NetCDF read raw (no CF decoding): the parser alone.
fn read_every_variable(data: &[u8]) {
    let Ok(nc) = NetCdf::from_bytes("fuzz.nc", data.to_vec(), FUZZ_LIMITS) else {
        return;
    };
    let _ = nc.dimensions();
    for v in nc.variables().unwrap_or_default() {
        let _ = nc.read(&v.path, None, Decode::Raw);
    }
}

/// NetCDF classic, 64-bit offset and CDF-5 only (`CDF` magic): header and raw reads.
pub fn netcdf_classic(data: &[u8]) {
    if data.starts_with(b"CDF") {
        read_every_variable(data);
    }
}

/// NetCDF-4 / HDF5 only (the HDF5 signature at 0): superblock, object headers, B-trees,
/// filters (deflate, shuffle) and raw reads.
pub fn netcdf4(data: &[u8]) {
    if data.starts_with(b"\x89HDF\r\n\x1a\n") {
        read_every_variable(data);
    }
}

/// GeoTIFF only: IFDs, tags, GeoKeys, and a window of at most 64 × 64 pixels of every
/// level's first band (strips or tiles, any compression).
pub fn geotiff_read(data: &[u8]) {
    let source = Arc::new(BytesSource::new(data.to_vec()));
    let Ok(gt) = GeoTiff::open("fuzz.tif", source, FUZZ_LIMITS) else {
        return;
    };
    for (k, level) in gt.levels().to_vec().iter().enumerate() {
        let _ = gt.read_window(k, 0, 0..level.height.min(64), 0..level.width.min(64), false);
    }
}

/// A Slocum binary as the field audit reads it: the DBD decoder (header, sensor list,
/// known bytes, cycles) and the deployment rules (fixes, segments, steering) on its series.
pub fn slocum(data: &[u8]) {
    let files = [("fuzz.sbd".to_string(), data.to_vec())];
    let _ = glider_formats::deployment::read_slocum_deployments(&files, &|_| None);
}

/// An IOOS DAC profile file as the field audit reads it: the NetCDF reader, the DAC
/// importer and the dive, persistence and steering rules on its samples.
pub fn dac(data: &[u8]) {
    let file = glider_formats::deployment::DacFile {
        name: "fuzz.nc".into(),
        bytes: data.to_vec(),
        required: true,
    };
    let _ = glider_formats::deployment::read_dac_deployments(vec![file]);
}

/// An experiment spec (the page's `spec.json`): parsed, and if it parses, written back
/// canonically and parsed again to the same spec (a spec survives its own round trip).
pub fn spec(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(spec) = glider_core::pipeline::experiment::ExperimentSpec::from_json(text) else {
        return;
    };
    let again = glider_core::foundation::canonical::to_canonical_json(&spec).expect("a parsed spec serialises");
    let back = glider_core::pipeline::experiment::ExperimentSpec::from_json(&again).expect("a written spec parses");
    assert_eq!(
        glider_core::foundation::canonical::to_canonical_json(&back).ok(),
        Some(again),
        "a spec's canonical form is stable"
    );
}

/// Values that make headers lie: zero, all ones, sign bits, and sizes near 2^31, 2^32, 2^40.
const INTERESTING: [u64; 10] = [
    0,
    1,
    0xff,
    0x7f,
    0x8000_0000,
    0xffff_ffff,
    0x4000_0000,
    0x100_0000_0000,
    0x7fff_ffff_ffff_ffff,
    u64::MAX,
];

/// `count` deterministic mutants of `seed` (bit flips, interesting integers written over
/// 1, 2, 4 or 8 bytes in either byte order, truncations, deleted and duplicated spans),
/// from a ChaCha stream keyed by `key`. Mutations cluster near the start, where headers
/// live, so most mutants get past the magic number and into the interesting code.
pub fn mutants(seed: &[u8], count: usize, key: u64) -> Vec<Vec<u8>> {
    let mut rng = ChaCha8Rng::seed_from_u64(key);
    let mut below = |n: usize| -> usize { (rng.next_u64() % n.max(1) as u64) as usize };
    (0..count)
        .map(|_| {
            let mut m = seed.to_vec();
            let edits = 1 + below(4);
            for _ in 0..edits {
                if m.is_empty() {
                    break;
                }
                // Three in four edits land in the first 4 KiB.
                let span = if below(4) == 0 { m.len() } else { m.len().min(4096) };
                let at = below(span);
                match below(5) {
                    0 => m[at] ^= 1 << below(8),
                    1 => {
                        let width = [1, 2, 4, 8][below(4)];
                        let value = INTERESTING[below(INTERESTING.len())];
                        let bytes = if below(2) == 0 {
                            value.to_be_bytes()
                        } else {
                            value.to_le_bytes()
                        };
                        let src = if below(2) == 0 {
                            &bytes[8 - width..]
                        } else {
                            &bytes[..width]
                        };
                        for (k, b) in src.iter().enumerate() {
                            if let Some(slot) = m.get_mut(at + k) {
                                *slot = *b;
                            }
                        }
                    }
                    2 => m.truncate(at),
                    3 => {
                        let end = (at + 1 + below(64)).min(m.len());
                        m.drain(at..end);
                    }
                    _ => {
                        let end = (at + 1 + below(64)).min(m.len());
                        let copy = m[at..end].to_vec();
                        m.splice(at..at, copy);
                    }
                }
            }
            m
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutants_are_deterministic_and_differ_from_the_seed() {
        let seed: Vec<u8> = (0..=255).collect();
        let a = mutants(&seed, 50, 7);
        assert_eq!(a, mutants(&seed, 50, 7));
        assert_ne!(a, mutants(&seed, 50, 8));
        assert!(a.iter().all(|m| m != &seed), "every mutant changes something");
    }
}
