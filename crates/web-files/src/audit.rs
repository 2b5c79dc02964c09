//! The field audit in the page: dropped Slocum flight files (with their `.cac` caches),
//! IOOS DAC profile files and surfacing-fix CSVs, audited in open water exactly as `glider-range audit` does
//! (`glider_formats::deployment::audit_deployments`, `field_audit::report`), so the
//! page's numbers are the CLI's. The page has no current-file or relief hypothesis yet.

use glider_core::pipeline::field_audit::report::{OPEN_WATER, assemble, csv, fix_track};
use glider_core::pipeline::field_audit::{Forcing, Segment};
use glider_core::pipeline::stats::Bootstrap;
use glider_formats::deployment::{
    DacFile, audit_deployments, read_dac_deployments, read_fix_csv, read_slocum_deployments, rules, with_dac,
};
use wasm_bindgen::prelude::*;

use crate::js;

/// The audit of `files` (`names[i]` names `files[i]`, a `Uint8Array`; `.cac` files are the
/// caches, `.csv` files fix tracks, `.nc` files DAC profiles, the rest Slocum binaries)
/// with `resamples` bootstrap resamples: `{"report": audit.json, "csv": audit.csv}` as JSON.
#[wasm_bindgen(js_name = fieldAudit)]
pub fn field_audit(names: Vec<String>, files: js_sys::Array, resamples: u32) -> Result<String, JsError> {
    if names.len() != files.length() as usize {
        return Err(js(format!("{} names for {} files", names.len(), files.length())));
    }
    // Each dropped file goes to its reader once, moved, not copied.
    let (mut caches, mut csvs, mut dac, mut slocum) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (name, f) in names.into_iter().zip(files.iter()) {
        let bytes = js_sys::Uint8Array::new(&f).to_vec();
        let lower = name.to_ascii_lowercase();
        if lower.ends_with(".cac") {
            caches.push((name, String::from_utf8_lossy(&bytes).into_owned()));
        } else if lower.ends_with(".csv") {
            csvs.push((name, bytes));
        } else if lower.ends_with(".nc") {
            dac.push(DacFile {
                name,
                bytes,
                required: true,
            });
        } else {
            slocum.push((name, bytes));
        }
    }
    let cache = |crc: &str| crate::find_cache(caches.iter().map(|(n, t)| (n.as_str(), t.as_str())), crc);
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
        (deployments, notes) = with_dac(deployments, read_dac_deployments(dac).map_err(js)?);
    }
    let grounds = deployments
        .iter()
        .map(glider_formats::deployment::Deployment::open_water)
        .collect::<Result<Vec<_>, _>>()
        .map_err(js)?;
    let no_file = |_: &Segment| -> Option<Forcing<'_>> { None };
    let audited = audit_deployments(&deployments, &grounds, &no_file, &mut |_, _| {}).map_err(js)?;
    let tracks = csvs
        .iter()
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
