//! `glider-range inspect`: describes a NetCDF (classic, 64-bit offset, CDF-5, NetCDF-4),
//! GeoTIFF/COG or Slocum file, as text or JSON, the reader picked by the file's first
//! bytes (`glider_formats::sniff`).

use crate::exit::{out, outln};
use std::io::Read as _;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use glider_formats::sniff::{FileKind, HEAD_BYTES, sniff};

/// Arguments of `inspect`.
#[derive(Debug, Args)]
pub struct InspectArgs {
    /// The file.
    file: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Most values one read may produce (guards against headers that claim too much).
    #[arg(long, default_value_t = glider_formats::Limits::default().max_cells)]
    max_cells: u64,
    /// Folder of Slocum sensor-list caches (`<crc>.cac`) for .sbd/.tbd/.dbd/.ebd files
    /// whose list is factored out; default: a `cac` folder beside the file, else beside
    /// its folder (as `audit` looks).
    #[arg(long)]
    cache: Option<PathBuf>,
}

/// `glider-range inspect`.
pub fn inspect(args: &InspectArgs) -> Result<()> {
    let file = &args.file;
    // A device or a FIFO reports no length (it would read as empty) or never ends.
    let meta = std::fs::metadata(file).with_context(|| format!("reading {}", file.display()))?;
    if !meta.is_file() {
        anyhow::bail!(
            "{} is not a regular file (a directory, device or pipe): inspect reads files",
            file.display()
        );
    }
    let mut head = Vec::with_capacity(HEAD_BYTES);
    std::fs::File::open(file)
        .and_then(|f| f.take(HEAD_BYTES as u64).read_to_end(&mut head))
        .with_context(|| format!("reading {}", file.display()))?;
    let report = if sniff(&head) == FileKind::Slocum {
        let bytes = std::fs::read(file).with_context(|| format!("reading {}", file.display()))?;
        let dbd = glider_formats::slocum::read_dbd_path(file, args.cache.as_deref())?;
        glider_formats::slocum::report(&file.display().to_string(), &bytes, &dbd)
    } else {
        let limits = glider_formats::Limits {
            max_cells: args.max_cells,
        };
        glider_formats::inspect::inspect_path(file, limits)?
    };
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        out!("{}", report.to_text());
    }
    Ok(())
}
