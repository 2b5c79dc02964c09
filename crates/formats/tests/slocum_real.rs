//! The Slocum reader on real USF glider binaries (SECOORA/GUTILS test files in
//! ../shared/data/glider, embedded through build.rs), against numbers dbdreader 0.6.3
//! gives for the same files (the full per-sensor cross-check runs dbdreader itself:
//! tests/gliderflight/check_slocum.py). Reads from bytes, so it also runs in wasm.
//! Compiled out, with a build warning, when the shared folder is absent.
#![cfg(shared_data)]

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use glider_formats::slocum::{SlocumError, read_dbd};

/// `../shared/data/glider/<name>`, found by build.rs.
macro_rules! glider {
    ($name:literal) => {
        concat!(env!("GLIDER_SHARED_DATA_DIR"), "/glider/", $name)
    };
}

const SBD: &[u8] = include_bytes!(glider!("bass-20150407T1300/usf-bass-2014-048-1-0.sbd"));
const TBD: &[u8] = include_bytes!(glider!("bass-20150407T1300/usf-bass-2014-048-1-0.tbd"));
const FACTORED: &[u8] = include_bytes!(glider!("bass-20150407T1300/usf-bass-2014-048-1-2.sbd"));
const CAC_SBD: &str = include_str!(glider!("bass-20160909T1733/cac/0b7d8ab7.cac"));
const CAC_TBD: &str = include_str!(glider!("bass-20160909T1733/cac/a8855536.cac"));

fn cache(crc: &str) -> Option<String> {
    match crc {
        "0b7d8ab7" => Some(CAC_SBD.to_string()),
        "a8855536" => Some(CAC_TBD.to_string()),
        _ => None,
    }
}

#[test]
fn flight_file_matches_dbdreader() {
    let f = read_dbd("usf-bass-2014-048-1-0.sbd", SBD, &cache).unwrap();
    assert_eq!(f.sensors.len(), 24);
    let (t, v) = f.series("m_depth").unwrap();
    assert_eq!(t.len(), 180);
    assert_eq!(t[0], 1392726725.1989746);
    assert_eq!(*t.last().unwrap(), 1392732449.9320374);
    assert_eq!(v.iter().cloned().fold(f64::MIN, f64::max), 32.24706268310547);
    let (_, lat) = f.series("m_gps_lat").unwrap();
    assert_eq!(lat.len(), 2);
    assert!((lat[0] - 27.49470666666667).abs() < 1e-12);
}

#[test]
fn science_file_matches_dbdreader() {
    let f = read_dbd("usf-bass-2014-048-1-0.tbd", TBD, &cache).unwrap();
    let (t, p) = f.series("sci_water_pressure").unwrap();
    assert_eq!(t.len(), 187);
    assert_eq!(t[0], 1392726882.349945);
    assert_eq!(p.iter().cloned().fold(f64::MIN, f64::max), 3.24399995803833);
}

#[test]
fn factored_file_reads_with_its_cache_and_is_refused_without() {
    let e = read_dbd("usf-bass-2014-048-1-2.sbd", FACTORED, &|_| None).unwrap_err();
    assert!(matches!(&e, SlocumError::MissingCache { crc, .. } if crc == "0b7d8ab7"));
    let f = read_dbd("usf-bass-2014-048-1-2.sbd", FACTORED, &cache).unwrap();
    assert!(f.cycles > 0);
}

#[test]
fn truncated_real_file_is_an_error_naming_where() {
    let cut = &SBD[..SBD.len() - 100];
    let e = read_dbd("cut.sbd", cut, &cache).unwrap_err();
    assert!(matches!(e, SlocumError::Truncated { .. }), "{e}");
    assert!(e.to_string().contains("truncated at byte"));
}
