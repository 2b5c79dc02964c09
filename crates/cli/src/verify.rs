//! `glider-range verify`: re-reads a result directory or an artifact bundle, checks every
//! checksum in the manifest, the fingerprint and (for a bundle) the episode digest, and
//! that the artifacts re-export to the same bytes. `glider-range compare`: two verified
//! bundles and their difference table in one zip (`glider_formats::comparison`).

use crate::exit::{out, outln};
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

/// Arguments of `compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Bundle A (written by `run --bundle` or the page).
    a: PathBuf,
    /// Bundle B.
    b: PathBuf,
    /// The comparison zip to write.
    #[arg(long)]
    out: PathBuf,
}

/// `glider-range compare`: prints the difference table and writes the comparison zip.
pub fn compare(args: &CompareArgs) -> Result<()> {
    let read = |p: &Path| std::fs::read(p).with_context(|| format!("reading {}", p.display()));
    let name = |p: &Path| {
        p.file_name()
            .map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into_owned())
    };
    let (a, b) = (read(&args.a)?, read(&args.b)?);
    let zip = glider_formats::comparison::write_comparison(&name(&args.a), &a, &name(&args.b), &b)?;
    let (ra, rb) = (
        glider_formats::bundle::read_bundle(&name(&args.a), &a)?,
        glider_formats::bundle::read_bundle(&name(&args.b), &b)?,
    );
    out!(
        "{}",
        glider_formats::comparison::difference_table(&ra.result, &rb.result)
    );
    std::fs::write(&args.out, &zip).with_context(|| format!("writing {}", args.out.display()))?;
    outln!("wrote {} ({} bytes)", args.out.display(), zip.len());
    Ok(())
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
    outln!(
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
    outln!(
        "ok: {} files, checksums and fingerprint {} verified",
        files.len(),
        result.fingerprint
    );
    Ok(())
}
