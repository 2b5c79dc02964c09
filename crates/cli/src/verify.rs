//! `glider-range verify`: re-reads a result directory or an artifact bundle, checks every
//! checksum in the manifest, the fingerprint and (for a bundle) the episode digest, and
//! that the artifacts re-export to the same bytes.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use glider_core::pipeline::artifact::{ARTIFACT_NAMES, MissionResult};

/// Arguments of `verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Directory written by `run`, or a bundle written by `run --bundle` or the page.
    dir: PathBuf,
}

/// `glider-range verify`.
pub fn verify(args: &VerifyArgs) -> Result<()> {
    if args.dir.is_file() {
        bundle(&args.dir)
    } else {
        directory(&args.dir)
    }
}

fn bundle(path: &Path) -> Result<()> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let name = path.display().to_string();
    let back = glider_formats::bundle::read_bundle(&name, &bytes)?;
    let again = glider_formats::bundle::write_bundle(&back.episode, &back.result)?;
    if again != bytes {
        bail!("{name} does not re-export to the same bytes");
    }
    println!(
        "ok: bundle of episode {} verified: checksums, episode digest {} and fingerprint {}",
        back.episode.id(),
        back.episode.digest(),
        back.result.fingerprint
    );
    Ok(())
}

fn directory(dir: &Path) -> Result<()> {
    let mut files = Vec::new();
    for n in ARTIFACT_NAMES {
        let path = dir.join(n);
        files.push((
            n,
            std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?,
        ));
    }
    let refs: Vec<(&str, &[u8])> = files.iter().map(|(n, b)| (*n, b.as_slice())).collect();
    let result = MissionResult::from_artifacts(&refs)?;
    for f in &result.export()? {
        if let Some((_, original)) = files.iter().find(|(n, _)| *n == f.name)
            && *original != f.bytes
        {
            bail!("{} does not re-export to the same bytes", f.name);
        }
    }
    println!(
        "ok: {} files, checksums and fingerprint {} verified",
        files.len(),
        result.fingerprint
    );
    Ok(())
}
