//! Episode lookup for the CLI: built-in names resolve to the frozen packs compiled into
//! the binary; anything else is a pack directory or an `episode.json` path.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use glider_core::foundation::canonical::to_canonical_file;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::{Episode, EpisodePack};
use glider_core::pipeline::experiment::ExperimentSpec;
use glider_core::pipeline::frozen;

/// Frozen packs compiled in: (id, episode.json).
const BUILT_IN: [(&str, &str); 2] = [
    ("csf", include_str!("../../../episodes/csf/episode.json")),
    ("dse", include_str!("../../../episodes/dse/episode.json")),
];

/// The ETOPO5 Gulf grid the packs are built from (tests/data/PROVENANCE.md).
const GOM_ETOPO5: &[u8] = include_bytes!("../../../tests/data/gom_etopo5.nc");
const GOM_ETOPO5_NOTES: &str = "ETOPO5 5-arc-minute relief, Gulf of Mexico cut of Debian ferret-datasets 7.6.0-5 etopo5.cdf (NOAA/NGDC, public domain)";

/// The Gulf bathymetry, imported from the ETOPO5 relief (or another copy of it).
fn gom_bathymetry(name: &str, bytes: Vec<u8>) -> Result<glider_core::world::bathymetry::Bathymetry> {
    let imported = glider_formats::read_bathymetry(name, bytes, &Default::default(), GOM_ETOPO5_NOTES)?;
    Ok(imported.bathymetry)
}

/// Loads an episode by built-in name or path.
pub fn load(spec: &str) -> Result<Episode> {
    if let Some((_, text)) = BUILT_IN.iter().find(|(id, _)| *id == spec) {
        return Ok(Episode::from_json(text)?);
    }
    let path = Path::new(spec);
    let file = if path.is_dir() {
        path.join("episode.json")
    } else {
        path.to_path_buf()
    };
    let text = std::fs::read_to_string(&file).with_context(|| {
        format!(
            "`{spec}` is not a built-in episode ({}) and {} cannot be read",
            BUILT_IN.map(|(id, _)| id).join(", "),
            file.display()
        )
    })?;
    Episode::from_json(&text).with_context(|| format!("loading {}", file.display()))
}

/// Built-in episodes with their titles.
pub fn list() -> Result<Vec<(&'static str, String)>> {
    BUILT_IN
        .iter()
        .map(|(id, text)| Ok((*id, Episode::from_json(text)?.pack().title.clone())))
        .collect()
}

/// Rebuilds episode `id` into `out/episode.json`.
pub fn build(id: &str, out: &Path, source: Option<&Path>) -> Result<PathBuf> {
    let owned;
    let (name, bytes) = match source {
        Some(p) => {
            owned = std::fs::read(p).with_context(|| format!("reading {}", p.display()))?;
            (
                p.file_name().and_then(|n| n.to_str()).unwrap_or("source.nc"),
                owned.as_slice(),
            )
        }
        None => ("gom_etopo5.nc", GOM_ETOPO5),
    };
    let bathymetry = gom_bathymetry(name, bytes.to_vec())?;
    let pack = frozen::build(id, &bathymetry)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let path = out.join("episode.json");
    std::fs::write(&path, to_canonical_file(&pack)?).with_context(|| format!("writing {}", path.display()))?;
    Ok(path)
}

/// Builds an experiment spec on its built-in base (cutting a new window from the
/// embedded ETOPO5 relief when the spec asks for one) and flies it.
pub fn run_spec(spec: &ExperimentSpec) -> Result<(Episode, MissionResult)> {
    let (_, text) = BUILT_IN.iter().find(|(id, _)| *id == spec.base).with_context(|| {
        format!(
            "the spec's base `{}` is not a built-in episode ({})",
            spec.base,
            BUILT_IN.map(|(id, _)| id).join(", ")
        )
    })?;
    let base: EpisodePack = serde_json::from_str(text)?;
    let source = gom_bathymetry("gom_etopo5.nc", GOM_ETOPO5.to_vec())?;
    let episode = spec.episode(&base, &source)?;
    let result = spec.run(&episode)?;
    Ok((episode, result))
}
