//! The field audit in the page: dropped Slocum flight files (with their `.cac` caches),
//! IOOS DAC profile files and surfacing-fix CSVs, audited in open water exactly as `glider-range audit` does
//! (`glider_formats::deployment::audit_deployments`, `field_audit::report`), so the
//! page's numbers are the CLI's. The page has no current-file or relief hypothesis yet.

use glider_core::pipeline::field_audit::report::{OPEN_WATER, assemble, csv, fix_track};
use glider_core::pipeline::field_audit::{Forcing, Segment};
use glider_core::pipeline::stats::Bootstrap;
use glider_formats::deployment::{
    DacFile, audit_deployments, read_dac_deployments, read_fix_csv, read_slocum_deployments, rules, without_repeats,
};
use wasm_bindgen::prelude::*;

use crate::js;

/// The audit of `files` (`names[i]` names `files[i]`, a `Uint8Array`; `.cac` files are the
/// caches, `.csv` files fix tracks, `.nc` files DAC profiles, the rest Slocum binaries) with `resamples` bootstrap
/// resamples: `{"report": audit.json, "csv": audit.csv}` as JSON.
#[wasm_bindgen(js_name = fieldAudit)]
pub fn field_audit(names: Vec<String>, files: js_sys::Array, resamples: u32) -> Result<String, JsError> {
    if names.len() != files.length() as usize {
        return Err(js(format!("{} names for {} files", names.len(), files.length())));
    }
    let bytes: Vec<Vec<u8>> = files.iter().map(|f| js_sys::Uint8Array::new(&f).to_vec()).collect();
    let is = |n: &str, ext: &str| n.to_ascii_lowercase().ends_with(ext);
    let caches: Vec<(String, String)> = names
        .iter()
        .zip(&bytes)
        .filter(|(n, _)| is(n, ".cac"))
        .map(|(n, b)| (n.clone(), String::from_utf8_lossy(b).into_owned()))
        .collect();
    let cache = |crc: &str| crate::find_cache(caches.iter().map(|(n, t)| (n.as_str(), t.as_str())), crc);
    let slocum: Vec<(String, Vec<u8>)> = names
        .iter()
        .zip(&bytes)
        .filter(|(n, _)| !is(n, ".cac") && !is(n, ".csv") && !is(n, ".nc"))
        .map(|(n, b)| (n.clone(), b.clone()))
        .collect();
    let dac: Vec<DacFile> = names
        .iter()
        .zip(&bytes)
        .filter(|(n, _)| is(n, ".nc"))
        .map(|(n, b)| DacFile {
            name: n.clone(),
            bytes: b.clone(),
            required: true,
        })
        .collect();
    let boot = Bootstrap {
        resamples: resamples.max(1) as usize,
        ..Bootstrap::default()
    };
    let mut deployments = if slocum.is_empty() {
        Vec::new()
    } else {
        read_slocum_deployments(&slocum, &cache).map_err(js)?
    };
    let mut notes = Vec::new();
    if !dac.is_empty() {
        let (kept, repeats) = without_repeats(&deployments, read_dac_deployments(dac).map_err(js)?.deployments);
        notes = repeats;
        deployments.extend(kept);
    }
    let grounds = deployments
        .iter()
        .map(glider_formats::deployment::Deployment::open_water)
        .collect::<Result<Vec<_>, _>>()
        .map_err(js)?;
    let no_file = |_: &Segment| -> Option<Forcing<'_>> { None };
    let audited = audit_deployments(&deployments, &grounds, &no_file, &mut |_, _| {}).map_err(js)?;
    let tracks = names
        .iter()
        .zip(&bytes)
        .filter(|(n, _)| is(n, ".csv"))
        .map(|(n, b)| {
            Ok(fix_track(
                n,
                &read_fix_csv(n, &String::from_utf8_lossy(b)).map_err(js)?,
                &boot,
            ))
        })
        .collect::<Result<Vec<_>, JsError>>()?;
    if audited.is_empty() && tracks.is_empty() {
        return Err(js(
            "no Slocum flight file (.sbd, .dbd), DAC profile file (.nc) or fix CSV among the files",
        ));
    }
    let mut report = assemble(&audited, &tracks, OPEN_WATER, None, rules(&boot), &boot);
    report["notes"] = serde_json::json!(notes);
    let all: Vec<_> = audited.into_iter().flat_map(|d| d.segments).collect();
    serde_json::to_string(&serde_json::json!({"report": report, "csv": csv(&all)})).map_err(js)
}
