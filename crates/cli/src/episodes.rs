//! Episode lookup for every command and `episode build`/`episode list`: built-in names resolve to the frozen packs compiled into the binary; anything else is
//! a pack directory or an `episode.json` path.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use glider_core::foundation::canonical::to_canonical_file;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::{Episode, EpisodePack};
use glider_core::pipeline::experiment::ExperimentSpec;
use glider_core::pipeline::frozen;
use glider_formats::builtin;

/// Loads an episode by built-in name or path.
pub fn load(spec: &str) -> Result<Episode> {
    if let Ok(text) = builtin::episode_json(spec) {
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
            builtin::ids().join(", "),
            file.display()
        )
    })?;
    Episode::from_json(&text).with_context(|| format!("loading {}", file.display()))
}

/// Built-in episodes with their titles.
pub fn list() -> Result<Vec<(&'static str, String)>> {
    builtin::EPISODES
        .iter()
        .map(|(id, text)| Ok((*id, Episode::from_json(text)?.pack().title.clone())))
        .collect()
}

/// Rebuilds episode `id` into `out/episode.json`.
pub fn build(id: &str, out: &Path, source: Option<&Path>) -> Result<PathBuf> {
    let bathymetry = match source {
        Some(p) => {
            let bytes = std::fs::read(p).with_context(|| format!("reading {}", p.display()))?;
            builtin::relief_from(p.file_name().and_then(|n| n.to_str()).unwrap_or("source.nc"), bytes)?
        }
        None => builtin::source_relief()?,
    };
    let pack = frozen::build(id, &bathymetry)?;
    crate::exit::create_out_dir(out)?;
    let path = out.join("episode.json");
    std::fs::write(&path, to_canonical_file(&pack)?).with_context(|| format!("writing {}", path.display()))?;
    Ok(path)
}

/// Builds an experiment spec on its built-in base (cutting a new window from the
/// embedded ETOPO5 relief when the spec asks for one) and flies it.
pub fn run_spec(spec: &ExperimentSpec) -> Result<(Episode, MissionResult)> {
    let episode = spec_episode(spec)?;
    let result = spec.run(&episode)?;
    Ok((episode, result))
}

/// Builds the episode of an experiment spec (its mission is the spec's).
pub fn spec_episode(spec: &ExperimentSpec) -> Result<Episode> {
    let text = builtin::episode_json(&spec.base).context("the spec's base")?;
    let base: EpisodePack = serde_json::from_str(text)?;
    let source = builtin::source_relief()?;
    Ok(spec.episode(&base, &source)?)
}
