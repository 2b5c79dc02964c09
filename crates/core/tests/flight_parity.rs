//! Parity of the flight models with gliderflight 1.2.1 on the real Slocum case in
//! `../shared/reference/gliderflight/bass_2014` (see its README for the two quirks),
//! natively and in wasm, plus a golden digest of our outputs so both targets give the same
//! bits. The case is derived from SECOORA/GUTILS binaries, so it is not committed: build.rs
//! finds the shared reference folder, and this file is compiled out, with a build warning,
//! when it is absent. After an intentional change, regenerate the digest natively with
//! `GLIDER_BLESS=1 cargo test -p glider_core --test flight_parity`.
#![cfg(shared_reference)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glider_core::vehicle::flight::{DynamicSettings, FlightParams, FlightRecord, FlightResult, dynamic, steady};

macro_rules! reference {
    ($name:literal) => {
        include_str!(concat!(env!("GLIDER_SHARED_REFERENCE_DIR"), "/gliderflight/", $name))
    };
}

const PARAMS: &str = reference!("params.json");
const INPUT: &str = reference!("bass_2014/input.csv");
const STEADY: &str = reference!("bass_2014/expected_steady.csv");
const DYNAMIC: &str = reference!("bass_2014/expected_dynamic.csv");
const TIGHT: &str = reference!("bass_2014/expected_dynamic_tight.csv");
const TABLE: &str = reference!("bass_2014/expected_steady_aoa_table.csv");
const FLAGS: &str = reference!("bass_2014/expected_steady_rowflags.csv");
const GOLDEN: &str = include_str!("golden/flight-bass_2014.txt");

/// Columns of a numeric CSV by header name.
fn columns(text: &str) -> Vec<(String, Vec<f64>)> {
    let mut lines = text.lines();
    let mut cols: Vec<(String, Vec<f64>)> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|n| (n.to_string(), Vec::new()))
        .collect();
    for line in lines.filter(|l| !l.is_empty()) {
        for (col, v) in cols.iter_mut().zip(line.split(',')) {
            col.1.push(v.parse().unwrap());
        }
    }
    cols
}

fn column(cols: &[(String, Vec<f64>)], name: &str) -> Vec<f64> {
    cols.iter().find(|(n, _)| n == name).unwrap().1.clone()
}

fn record() -> FlightRecord {
    let c = columns(INPUT);
    FlightRecord {
        time_s: column(&c, "time_s"),
        pressure_bar: column(&c, "pressure_bar"),
        pitch_rad: column(&c, "pitch_rad"),
        buoyancy_change_cc: column(&c, "buoyancy_change_cc"),
        density_kgm3: column(&c, "density_kgm3"),
    }
}

/// Per field: the largest |ours − theirs| and the largest excess over `atol + rtol |theirs|`
/// on the rows `keep` allows.
fn compare(
    ours: &FlightResult,
    theirs: &str,
    atol: f64,
    rtol: f64,
    keep: &dyn Fn(usize) -> bool,
) -> Vec<(String, f64, f64)> {
    let cols = columns(theirs);
    FlightResult::COLUMNS
        .iter()
        .zip(ours.columns())
        .map(|(name, mine)| {
            let want = column(&cols, name);
            assert_eq!(want.len(), mine.len());
            let (mut max_abs, mut max_excess) = (0f64, f64::NEG_INFINITY);
            for i in (0..mine.len()).filter(|&i| keep(i)) {
                let d = (mine[i] - want[i]).abs();
                max_abs = max_abs.max(d);
                max_excess = max_excess.max(d - (atol + rtol * want[i].abs()));
            }
            (name.to_string(), max_abs, max_excess)
        })
        .collect()
}

fn assert_within(report: &[(String, f64, f64)], what: &str) {
    for (name, max_abs, excess) in report {
        assert!(
            *excess <= 0.,
            "{what}: field {name} differs by up to {max_abs:e}, beyond the tolerance"
        );
    }
}

#[test]
fn steady_model_matches_gliderflight_on_every_row_from_converged_nodes() {
    let p = FlightParams::from_json(PARAMS).unwrap();
    let c = p.coefficients().unwrap();
    let flags = columns(FLAGS);
    let converged = column(&flags, "alpha_from_converged_nodes");
    let ours = steady::solve(&record(), &c, p.steady_state.rho0).unwrap();
    let kept = converged.iter().filter(|f| **f == 1.).count();
    assert_eq!(kept, 1241 - 64, "the README flags 64 rows");
    let report = compare(&ours, STEADY, 1e-8, 1e-7, &|i| converged[i] == 1.);
    assert_within(&report, "steady");
}

#[test]
fn steady_table_holds_the_true_root_at_every_node() {
    let p = FlightParams::from_json(PARAMS).unwrap();
    let table = steady::AoaTable::new(&p.coefficients().unwrap());
    let reference = columns(TABLE);
    let (nodes, roots, ier) = (
        column(&reference, "pitch_rad"),
        column(&reference, "root_rad"),
        column(&reference, "fsolve_ier"),
    );
    let gliderflight = column(&reference, "aoa_rad");
    assert_eq!(table.pitch_rad, nodes, "the nodes are numpy's linspace, bit for bit");
    for i in 0..nodes.len() {
        assert!(
            (table.alpha_rad[i] - roots[i]).abs() < 1e-12,
            "node {i}: {} vs root {}",
            table.alpha_rad[i],
            roots[i]
        );
        if ier[i] == 1. {
            assert!(
                (table.alpha_rad[i] - gliderflight[i]).abs() < 1e-12,
                "converged node {i}"
            );
        }
    }
    // The non-converged nodes are where gliderflight's table is an artefact.
    assert_eq!(ier.iter().filter(|v| **v != 1.).count(), 8);
}

fn settings(p: &FlightParams) -> DynamicSettings {
    p.dynamic_settings().unwrap()
}

#[test]
fn dynamic_model_matches_the_tight_reference_within_1e_6() {
    let p = FlightParams::from_json(PARAMS).unwrap();
    let s = DynamicSettings {
        rtol: 1e-9,
        atol: 1e-12,
        ..settings(&p)
    };
    let (ours, _) = dynamic::solve(&record(), &p.coefficients().unwrap(), &s).unwrap();
    assert_within(&compare(&ours, TIGHT, 1e-6, 1e-6, &|_| true), "dynamic (tight)");
}

/// At scipy's default tolerances our step sequence equals scipy's for the first steps
/// (same tableau, controller, OpenBLAS summation order and correctly rounded `pow`), then
/// drifts apart because glibc's `atan2` and `sin`/`cos` differ from `libm`'s in the last
/// bit (glibc's atan2 is not correctly rounded on about 4 % of these arguments). Measured
/// on this case: |ours − gliderflight default| ≤ 1.9e-4 m/s (u), 4.5e-4 m/s (w, ww),
/// 6.7e-5 m/s (U), 2.0e-3 rad (α), 1.8e-3 m (depth); gliderflight's own default output is
/// 4.0e-4 m/s and 4.2e-3 m from the tight solution, so both are equally good answers.
#[test]
fn dynamic_model_at_scipy_default_tolerances_is_as_close_to_gliderflight_as_its_own_error() {
    let p = FlightParams::from_json(PARAMS).unwrap();
    let (ours, stats) = dynamic::solve(&record(), &p.coefficients().unwrap(), &settings(&p)).unwrap();
    let report = compare(&ours, DYNAMIC, 0., 0., &|_| true);
    let bound = |name: &str| match name {
        "t" | "pitch" => 0.,
        "u" | "U" => 3e-4,
        "w" | "ww" => 6e-4,
        "alpha" => 3e-3,
        _ => 3e-3,
    };
    for (name, max_abs, _) in &report {
        assert!(
            *max_abs <= bound(name),
            "field {name}: {max_abs:e} from gliderflight's default output"
        );
    }
    // Coarse: the 1241 samples take about as many accepted steps as scipy's 1239.
    assert!((1200..1300).contains(&stats.accepted), "{stats:?}");
}

/// Every output bit of both models, so native and wasm agree exactly.
fn digest() -> String {
    let p = FlightParams::from_json(PARAMS).unwrap();
    let c = p.coefficients().unwrap();
    let rec = record();
    let st = steady::solve(&rec, &c, p.steady_state.rho0).unwrap();
    let (dy, stats) = dynamic::solve(&rec, &c, &settings(&p)).unwrap();
    let bytes = |r: &FlightResult| -> Vec<u8> {
        r.columns()
            .iter()
            .flat_map(|col| col.iter().flat_map(|v| v.to_bits().to_le_bytes()))
            .collect()
    };
    format!(
        "steady {}\ndynamic {}\ndynamic steps accepted {} rejected {} evaluations {}\n",
        glider_core::foundation::canonical::sha256_hex(&bytes(&st)),
        glider_core::foundation::canonical::sha256_hex(&bytes(&dy)),
        stats.accepted,
        stats.rejected,
        stats.evaluations
    )
}

#[test]
fn flight_outputs_are_bit_identical_to_the_golden_digest() {
    glider_testdata::golden::check(
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/flight-bass_2014.txt"),
        GOLDEN,
        &digest(),
    );
}

/// DynamicCalibrate's job on a known answer: a record whose pressure is the dynamic model's
/// own trajectory with mg = 60 kg; started at 61.5 kg, the fit of mg comes back to 60.
#[test]
fn dynamic_calibration_recovers_the_mass_that_made_the_record() {
    use glider_core::vehicle::flight::calibrate::{Model, Parameter, calibrate};
    let p = FlightParams::from_json(PARAMS).unwrap();
    let truth = p.coefficients().unwrap();
    let s = settings(&p);
    let mut rec = record();
    let (flown, _) = dynamic::solve(&rec, &truth, &s).unwrap();
    let p0 = rec.pressure_bar[0];
    for (p, h) in rec.pressure_bar.iter_mut().zip(&flown.height_m) {
        *p = (p0 - h * s.rho0_kgm3 * glider_core::vehicle::flight::G_MPS2 / 1e5).max(0.06);
    }
    // Keep the samples away from the surface and the inflections, as a pilot would mask.
    let exclude: Vec<bool> = (0..rec.len())
        .map(|i| rec.pressure_bar[i] < 0.2 || rec.pitch_rad[i].abs() < 0.17)
        .collect();
    let start = truth.with(61.5, truth.vg_m3, truth.cd0);
    let fit = calibrate(&rec, &start, &[Parameter::Mg], Model::Dynamic(s), &exclude, 1e-3).unwrap();
    let mg = fit.fitted[0].1;
    assert!((mg - 60.).abs() < 0.05, "fitted mg {mg}");
    assert!(fit.rms_after_mps < fit.rms_before_mps, "{fit:?}");
}
