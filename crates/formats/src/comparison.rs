//! Two runs compared, as one file: a zip holding both artifact bundles as they were
//! (`a.zip`, `b.zip`, stored, not recompressed), `difference.csv` (every fleet metric of
//! A and B and B − A), and `comparison.json` (which runs, by name, episode and
//! fingerprint). Both bundles are verified before anything is written
//! ([`crate::bundle::read_bundle`]), so a comparison can only hold checked runs, and the
//! table is computed from the verified results, not from what a page displayed. Written
//! by `glider-range compare` and the page's "Export the comparison", the same bytes from
//! both (fixed order, the DOS epoch, fixed options, as the bundle).

use std::io::{Cursor, Write};

use glider_core::foundation::canonical::to_canonical_file;
use glider_core::pipeline::artifact::MissionResult;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::bundle::{BundleError, read_bundle};

/// Format tag of `comparison.json`.
pub const COMPARISON_FORMAT: &str = "glider-range-comparison/1";

/// Header of `difference.csv`.
pub const DIFFERENCE_HEADER: &str = "metric,a,b,b_minus_a";

fn cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => String::new(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `difference.csv` of two results: one row per fleet metric, sorted by name; the
/// difference is empty unless both values are numbers.
///
/// ```
/// # use glider_core::{pipeline::episode::Episode, pipeline::run::{RunOptions, run_planner}, planning::planners::Direct};
/// let episode = Episode::from_json(include_str!("../../../episodes/csf/episode.json")).unwrap();
/// let a = run_planner(&episode, &Direct, 1, RunOptions::default()).unwrap();
/// let table = glider_formats::comparison::difference_table(&a, &a);
/// assert!(table.starts_with("metric,a,b,b_minus_a\n"));
/// assert!(table.lines().any(|l| l.starts_with("skill,") && l.ends_with(",0")));
/// ```
pub fn difference_table(a: &MissionResult, b: &MissionResult) -> String {
    let map = |r: &MissionResult| match serde_json::to_value(&r.metrics) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    };
    let (ma, mb) = (map(a), map(b));
    let mut keys: Vec<&String> = ma.keys().chain(mb.keys()).collect();
    keys.sort();
    keys.dedup();
    let mut out = format!("{DIFFERENCE_HEADER}\n");
    for k in keys {
        let (x, y) = (ma.get(k.as_str()), mb.get(k.as_str()));
        let diff = match (x.and_then(|v| v.as_f64()), y.and_then(|v| v.as_f64())) {
            (Some(x), Some(y)) if !matches!(ma[k.as_str()], serde_json::Value::Bool(_)) => (y - x).to_string(),
            _ => String::new(),
        };
        let shown = |v: Option<&serde_json::Value>| v.map(cell).unwrap_or_default();
        out.push_str(&format!("{k},{},{},{diff}\n", shown(x), shown(y)));
    }
    out.push_str(&format!("fingerprint,{},{},\n", a.fingerprint, b.fingerprint));
    out
}

/// Writes the comparison of bundle `a` (named `a_name`) and bundle `b`, after verifying
/// both; an edited or foreign bundle is refused by name.
pub fn write_comparison(a_name: &str, a: &[u8], b_name: &str, b: &[u8]) -> Result<Vec<u8>, BundleError> {
    let ra = read_bundle(a_name, a)?;
    let rb = read_bundle(b_name, b)?;
    let err = |reason: String| BundleError::Zip {
        file: "comparison".into(),
        reason,
    };
    let side = |name: &str, r: &crate::bundle::Bundle| {
        serde_json::json!({
            "name": name,
            "episode": r.episode.id(),
            "episode_digest": r.episode.digest(),
            "planner": r.result.planner,
            "fingerprint": r.result.fingerprint,
        })
    };
    let head = serde_json::json!({
        "format": COMPARISON_FORMAT,
        "a": side(a_name, &ra),
        "b": side(b_name, &rb),
        "same_episode": ra.episode.digest() == rb.episode.digest(),
    });
    let head = to_canonical_file(&head).map_err(|e| err(e.to_string()))?;
    let table = difference_table(&ra.result, &rb.result);
    let base = SimpleFileOptions::default()
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let stored = base.compression_method(CompressionMethod::Stored);
    let deflated = base
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(6));
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let entries = [
        ("comparison.json", head.as_bytes(), deflated),
        ("difference.csv", table.as_bytes(), deflated),
        ("a.zip", a, stored),
        ("b.zip", b, stored),
    ];
    for (name, bytes, options) in entries {
        zip.start_file(name, options).map_err(|e| err(e.to_string()))?;
        zip.write_all(bytes).map_err(|e| err(e.to_string()))?;
    }
    Ok(zip.finish().map_err(|e| err(e.to_string()))?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glider_core::pipeline::episode::Episode;
    use glider_core::pipeline::run::{RunOptions, run_planner};
    use glider_core::planning::planners::{Direct, by_id};
    use std::io::Read;

    #[test]
    fn a_comparison_holds_both_bundles_and_their_difference() {
        let episode = Episode::from_json(include_str!("../../../episodes/csf/episode.json")).unwrap();
        let a = run_planner(&episode, &Direct, 1, RunOptions::default()).unwrap();
        let b = run_planner(&episode, &*by_id("transect").unwrap(), 1, RunOptions::default()).unwrap();
        let (za, zb) = (
            crate::bundle::write_bundle(&episode, &a).unwrap(),
            crate::bundle::write_bundle(&episode, &b).unwrap(),
        );
        let zip = write_comparison("direct.zip", &za, "transect.zip", &zb).unwrap();
        assert_eq!(zip, write_comparison("direct.zip", &za, "transect.zip", &zb).unwrap());
        let mut archive = zip::ZipArchive::new(Cursor::new(zip)).unwrap();
        let mut read = |name: &str| {
            let mut v = Vec::new();
            archive.by_name(name).unwrap().read_to_end(&mut v).unwrap();
            v
        };
        assert_eq!(read("a.zip"), za);
        assert_eq!(read("b.zip"), zb);
        let table = String::from_utf8(read("difference.csv")).unwrap();
        let row = |k: &str| {
            let line = table
                .lines()
                .find(|l| l.starts_with(&format!("{k},")))
                .unwrap()
                .to_owned();
            line.split(',').map(str::to_owned).collect::<Vec<_>>()
        };
        let d = row("executed_distance_km");
        let expected = b.metrics.operational.executed_distance_km - a.metrics.operational.executed_distance_km;
        assert_eq!(d[3].parse::<f64>().unwrap(), expected);
        assert_eq!(row("recovered")[3], "", "no difference of booleans");
        assert_eq!(row("fingerprint")[1], a.fingerprint);
        let head: serde_json::Value = serde_json::from_slice(&read("comparison.json")).unwrap();
        assert_eq!(head["same_episode"], true);
        assert_eq!(head["b"]["planner"]["id"], "transect");
    }

    #[test]
    fn an_edited_bundle_is_refused_by_name() {
        let episode = Episode::from_json(include_str!("../../../episodes/csf/episode.json")).unwrap();
        let a = run_planner(&episode, &Direct, 1, RunOptions::default()).unwrap();
        let za = crate::bundle::write_bundle(&episode, &a).unwrap();
        let mut bad = za.clone();
        let at = bad.len() / 2;
        bad[at] ^= 1;
        let e = write_comparison("a.zip", &za, "edited.zip", &bad).unwrap_err();
        assert!(e.to_string().contains("edited.zip"), "{e}");
    }
}
