//! Stable smoke run of the fuzz bodies (`glider_tests::fuzzing`): every real file of the
//! format corpus (committed under `tests/data/formats` or read from `../shared/data`,
//! glider_testdata; missing ones are skipped with a message) and the plan fixtures, plus
//! deterministic mutants of each, go through the parser that owns it. Guards against panics on malformed input and against
//! unbounded allocation: an instrumented allocator records the peak bytes live while each
//! case runs, and no case may go past [`PEAK_BOUND`]. Longer coverage-guided runs are
//! `cargo fuzz` (fuzz/README.md); this is what every test run does without nightly.

use glider_tests::fuzzing;
use peakmem_alloc::{INSTRUMENTED_SYSTEM, PeakMemAlloc, PeakMemAllocTrait};
use std::alloc::System;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

#[global_allocator]
static GLOBAL: &PeakMemAlloc<System> = &INSTRUMENTED_SYSTEM;

/// The allocator's peak is process-wide, so cases run one at a time.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Most bytes one case may add to what was live before it: the fuzz cell limit is 1 Mi
/// values, so reads stay near 8 MiB each, and inputs are at most 4 MiB (copied a few times).
const PEAK_BOUND: usize = 128 << 20;

/// Runs `body` on `input` and returns the peak bytes it added.
fn peak_of(body: fn(&[u8]), input: &[u8]) -> usize {
    GLOBAL.reset_peak_memory();
    body(input);
    GLOBAL.get_peak_memory()
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn data(rel: &str) -> PathBuf {
    glider_testdata::committed(rel)
}

/// Mutants per seed: fewer for big files, which take longest to inspect.
fn mutant_count(len: usize) -> usize {
    if len > 1 << 20 { 4 } else { 24 }
}

fn run_corpus(body: fn(&[u8]), seeds: &[(String, Vec<u8>)]) -> (usize, usize) {
    let _serial = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let mut cases = 0;
    let mut worst = 0;
    for (k, (name, seed)) in seeds.iter().enumerate() {
        let inputs = std::iter::once(seed.clone()).chain(fuzzing::mutants(seed, mutant_count(seed.len()), k as u64));
        for (m, input) in inputs.enumerate() {
            let peak = peak_of(body, &input);
            assert!(
                peak <= PEAK_BOUND,
                "{name} mutant {m}: peak allocation {peak} bytes exceeds {PEAK_BOUND}"
            );
            worst = worst.max(peak);
            cases += 1;
        }
    }
    (cases, worst)
}

/// The corpus files with extension `ext` that are here, and how many the corpus names.
fn seeds_with(ext: &str) -> (Vec<(String, Vec<u8>)>, usize) {
    let names: Vec<String> = glider_testdata::corpus_names()
        .into_iter()
        .filter(|n| n.ends_with(&format!(".{ext}")))
        .collect();
    let seeds = glider_testdata::corpus_each(&names)
        .into_iter()
        .map(|(_, p)| (p.display().to_string(), std::fs::read(&p).unwrap()))
        .collect();
    (seeds, names.len())
}

#[test]
fn netcdf_parsers_survive_real_files_and_their_mutants_within_the_allocation_bound() {
    let (seeds, corpus) = seeds_with("nc");
    assert!(corpus >= 25, "the NetCDF corpus is all named ({corpus})");
    assert!(
        seeds.len() >= 6,
        "the committed NetCDF files are there ({})",
        seeds.len()
    );
    let (cases, worst) = run_corpus(fuzzing::netcdf, &seeds);
    eprintln!("netcdf: {cases} cases, worst peak {worst} bytes");
}

#[test]
fn geotiff_parser_survives_real_files_and_their_mutants_within_the_allocation_bound() {
    let (seeds, corpus) = seeds_with("tif");
    assert!(corpus >= 10, "the GeoTIFF corpus is all named ({corpus})");
    assert!(seeds.len() >= 8, "the committed GeoTIFFs are there ({})", seeds.len());
    let (cases, worst) = run_corpus(fuzzing::geotiff, &seeds);
    eprintln!("geotiff: {cases} cases, worst peak {worst} bytes");
}

#[test]
fn the_single_parser_bodies_survive_the_corpus_and_its_mutants() {
    let (nc, _) = seeds_with("nc");
    let classic: Vec<_> = nc.iter().filter(|(_, b)| b.starts_with(b"CDF")).cloned().collect();
    let hdf5: Vec<_> = nc.iter().filter(|(_, b)| b.starts_with(b"\x89HDF")).cloned().collect();
    assert!(
        !classic.is_empty() && !hdf5.is_empty(),
        "both NetCDF families have seeds"
    );
    let (tif, _) = seeds_with("tif");
    for (name, body, seeds) in [
        ("netcdf-classic", fuzzing::netcdf_classic as fn(&[u8]), &classic),
        ("netcdf4", fuzzing::netcdf4, &hdf5),
        ("geotiff-read", fuzzing::geotiff_read, &tif),
    ] {
        let (cases, worst) = run_corpus(body, seeds);
        eprintln!("{name}: {cases} cases, worst peak {worst} bytes");
    }
}

#[test]
fn the_slocum_reader_survives_real_binaries_and_their_mutants() {
    let Some(dir) = glider_testdata::shared("glider/bass-20150407T1300") else {
        return;
    };
    // Files whose sensor list is inline, so mutants reach the data cycles without a cache.
    let seeds: Vec<(String, Vec<u8>)> = ["usf-bass-2014-048-1-0.sbd", "usf-bass-2014-048-1-0.tbd"]
        .iter()
        .map(|n| (n.to_string(), std::fs::read(dir.join(n)).unwrap()))
        .collect();
    let (cases, worst) = run_corpus(fuzzing::slocum, &seeds);
    eprintln!("slocum: {cases} cases, worst peak {worst} bytes");
}

#[test]
fn the_dac_reader_survives_real_profiles_and_their_mutants() {
    let Some(dir) = glider_testdata::shared("glider") else {
        return;
    };
    let seeds: Vec<(String, Vec<u8>)> = [
        "Murphy-20150809T135508Z_rt.nc",
        "rosie713/L0-profiles/dfo-rosie713-20190620T0636.nc",
    ]
    .iter()
    .map(|n| (n.to_string(), std::fs::read(dir.join(n)).unwrap()))
    .collect();
    let (cases, worst) = run_corpus(fuzzing::dac, &seeds);
    eprintln!("dac: {cases} cases, worst peak {worst} bytes");
}

#[test]
fn the_spec_reader_survives_a_real_spec_and_its_mutants() {
    let spec = glider_core::pipeline::experiment::ExperimentSpec::from_pack(glider_tests::csf().pack());
    let text = glider_core::foundation::canonical::to_canonical_json(&spec).unwrap();
    fuzzing::spec(text.as_bytes());
    let (cases, _) = run_corpus(fuzzing::spec, &[("spec.json".into(), text.into_bytes())]);
    assert_eq!(cases, 25);
}

#[test]
fn plan_readers_survive_plan_files_and_their_mutants() {
    let mut seeds: Vec<(String, Vec<u8>)> = ["two_gliders.geojson", "two_gliders.csv"]
        .iter()
        .map(|n| (n.to_string(), std::fs::read(data("plans").join(n)).unwrap()))
        .collect();
    let geojson = &seeds[0].1;
    let defaults = glider_core::vehicle::mission::WaypointDefaults {
        acceptance_radius_m: 500.0,
        dwell_s: 0.0,
    };
    let plan = glider_formats::plan_import::read_plan("two_gliders.geojson", geojson, "g1", &defaults).unwrap();
    assert_eq!(plan.plans.len(), 2, "the seed plan is a real two-glider plan");
    seeds.push(("plan.json".into(), serde_json::to_vec(&plan).unwrap()));
    let (cases, _) = run_corpus(fuzzing::plan, &seeds);
    assert_eq!(cases, 3 * 25);
}

#[test]
fn the_bundle_reader_survives_a_real_bundle_and_its_mutants() {
    let episode = glider_tests::csf();
    let result = glider_core::pipeline::run::run_planner(
        &episode,
        &glider_core::planning::planners::Direct,
        1,
        glider_core::pipeline::run::RunOptions::default(),
    )
    .unwrap();
    let zip = glider_formats::bundle::write_bundle(&episode, &result).unwrap();
    assert!(
        glider_formats::bundle::read_bundle("seed.zip", &zip).is_ok(),
        "the seed bundle reads"
    );
    let (cases, worst) = run_corpus(fuzzing::bundle, &[("csf.zip".into(), zip)]);
    eprintln!("bundle: {cases} cases, worst peak {worst} bytes");
}

#[test]
fn committed_fuzz_findings_stay_fixed() {
    let mut found = Vec::new();
    files(&data("fuzz"), &mut found);
    let mut replayed = 0;
    for p in found.iter().filter(|p| p.extension().is_some_and(|e| e != "md")) {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let body: fn(&[u8]) = match name.split('-').next() {
            Some("netcdf") => fuzzing::netcdf,
            Some("netcdf4") => fuzzing::netcdf4,
            Some("classic") => fuzzing::netcdf_classic,
            Some("geotiff") => fuzzing::geotiff,
            Some("slocum") => fuzzing::slocum,
            Some("spec") => fuzzing::spec,
            Some("plan") => fuzzing::plan,
            Some("bundle") => fuzzing::bundle,
            _ => panic!("{name}: name it after its fuzz target"),
        };
        let _serial = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let peak = peak_of(body, &std::fs::read(p).unwrap());
        assert!(peak <= PEAK_BOUND, "{name}: peak {peak}");
        replayed += 1;
    }
    assert!(replayed >= 1, "the committed findings are there");
}
