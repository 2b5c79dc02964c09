//! The artifact bundle: one zip holding a run's frozen inputs (`episode.json`), its
//! artifacts (`result.json`, `plan.json`, `trajectory.csv`, `track.csv`,
//! `observations.csv`, `plan_track.csv`, `report.md`) and `manifest.json` with their SHA-256, written the
//! same byte for byte by the CLI and by the page's wasm: entries in a fixed order,
//! deflate (miniz_oxide, pure Rust) at a fixed level, the DOS epoch as every timestamp,
//! no extra fields. Reading one back checks the manifest, the fingerprint and the
//! episode digest, so an edited bundle is refused by name.
//!
//! Written with the `zip` crate (2.4, pinned) rather than by hand; its writer is
//! deterministic once the timestamp and options are fixed.

use std::io::{Cursor, Read, Write};

use glider_core::foundation::canonical::to_canonical_file;
use glider_core::pipeline::artifact::{ArtifactError, MissionResult};
use glider_core::pipeline::episode::Episode;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipArchive, ZipWriter};

/// Largest entry a bundle may declare when read back (a zip bomb is refused unread).
pub const MAX_ENTRY_BYTES: u64 = 512 << 20;

/// Errors writing or reading a bundle.
#[derive(Debug, thiserror::Error)]
pub enum BundleError {
    /// The zip itself could not be written or read.
    #[error("{file}: not a readable artifact bundle: {reason}")]
    Zip {
        /// Bundle name.
        file: String,
        /// What the zip reader said.
        reason: String,
    },
    /// An entry is missing, too large, or not what the rest of the bundle says.
    #[error("{file}: {reason}")]
    Content {
        /// Bundle name.
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// The artifacts disagree with their manifest or fingerprint.
    #[error("{file}: {source}")]
    Artifacts {
        /// Bundle name.
        file: String,
        /// The artifact check that failed.
        source: ArtifactError,
    },
}

/// A bundle read back: the episode and the result, both checked.
pub struct Bundle {
    /// The frozen inputs.
    pub episode: Episode,
    /// The run, with its fingerprint verified.
    pub result: MissionResult,
}

fn options() -> SimpleFileOptions {
    SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(6))
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644)
}

/// Writes the bundle of `result`, run on `episode`.
///
/// ```
/// # use glider_core::{pipeline::episode::Episode, pipeline::run::{RunOptions, run_planner}, planning::planners::Direct};
/// let episode = Episode::from_json(include_str!("../../../episodes/csf/episode.json")).unwrap();
/// let result = run_planner(&episode, &Direct, 1, RunOptions::default()).unwrap();
/// let zip = glider_formats::bundle::write_bundle(&episode, &result).unwrap();
/// assert_eq!(zip, glider_formats::bundle::write_bundle(&episode, &result).unwrap());
/// let back = glider_formats::bundle::read_bundle("run.zip", &zip).unwrap();
/// assert_eq!(back.result.fingerprint, result.fingerprint);
/// ```
pub fn write_bundle(episode: &Episode, result: &MissionResult) -> Result<Vec<u8>, BundleError> {
    let err = |reason: String| BundleError::Zip {
        file: "bundle".into(),
        reason,
    };
    let pack = to_canonical_file(episode.pack()).map_err(|e| err(e.to_string()))?;
    let files = result.export().map_err(|source| BundleError::Artifacts {
        file: "bundle".into(),
        source,
    })?;
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let entries =
        std::iter::once(("episode.json", pack.as_bytes())).chain(files.iter().map(|f| (f.name, &f.bytes[..])));
    for (name, bytes) in entries {
        zip.start_file(name, options()).map_err(|e| err(e.to_string()))?;
        zip.write_all(bytes).map_err(|e| err(e.to_string()))?;
    }
    Ok(zip.finish().map_err(|e| err(e.to_string()))?.into_inner())
}

/// Reads a bundle and checks it: every artifact against the manifest and the
/// fingerprint, `episode.json` against the result's episode digest, `report.md` against
/// the report written again.
pub fn read_bundle(name: &str, bytes: &[u8]) -> Result<Bundle, BundleError> {
    let zip_err = |reason: String| BundleError::Zip {
        file: name.to_owned(),
        reason,
    };
    let content = |reason: String| BundleError::Content {
        file: name.to_owned(),
        reason,
    };
    let mut archive = ZipArchive::new(Cursor::new(bytes)).map_err(|e| zip_err(e.to_string()))?;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).map_err(|e| zip_err(e.to_string()))?;
        if entry.size() > MAX_ENTRY_BYTES {
            return Err(content(format!(
                "entry `{}` claims {} bytes, over the {MAX_ENTRY_BYTES}-byte limit",
                entry.name(),
                entry.size()
            )));
        }
        let mut data = Vec::new();
        (&mut entry)
            .take(MAX_ENTRY_BYTES + 1)
            .read_to_end(&mut data)
            .map_err(|e| zip_err(format!("entry `{}`: {e}", entry.name())))?;
        files.push((entry.name().to_owned(), data));
    }
    let get = |n: &str| {
        files
            .iter()
            .find(|(f, _)| f == n)
            .map(|(_, b)| b.as_slice())
            .ok_or_else(|| content(format!("has no `{n}`")))
    };
    let pack = core::str::from_utf8(get("episode.json")?).map_err(|_| content("`episode.json` is not UTF-8".into()))?;
    let episode = Episode::from_json(pack).map_err(|e| content(format!("`episode.json`: {e}")))?;
    let refs: Vec<(&str, &[u8])> = files.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let result = MissionResult::from_artifacts(&refs).map_err(|source| BundleError::Artifacts {
        file: name.to_owned(),
        source,
    })?;
    if result.episode.digest != episode.digest() {
        return Err(content(format!(
            "`episode.json` has digest {}, but the result was run on {}",
            episode.digest(),
            result.episode.digest
        )));
    }
    if get("report.md")? != result.report().as_bytes() {
        return Err(content("`report.md` does not match the result it reports".into()));
    }
    Ok(Bundle { episode, result })
}
