//! `glider-range planner-view`: writes the sealed planner view of an episode's or a spec's
//! mission (`glider_core::planning::sealed`), exactly what an outside planner may see and
//! nothing from which the hidden reference can be read or regenerated.

use crate::exit::outln;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use glider_core::pipeline::experiment::ExperimentSpec;
use glider_core::pipeline::run::{RunOptions, mission_for, sealed_view};
use glider_core::vehicle::mission::DivePreset;

use crate::{choices, episodes};

/// File name of the view in `--out`.
pub const VIEW_FILE: &str = "planner-view.json";

/// Arguments of `planner-view`.
#[derive(Debug, Args)]
pub struct PlannerViewArgs {
    /// Episode: a built-in name, a pack directory, or an episode.json file.
    #[arg(long, default_value = "csf", conflicts_with = "spec")]
    episode: String,
    /// An experiment spec (the page's spec.json) instead of an episode.
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Dive policy preset (with `--episode`).
    #[arg(long, value_parser = choices::dive())]
    dive: Option<DivePreset>,
    /// The view of one glider of the fleet (its mission, preflight and segment only).
    #[arg(long)]
    glider: Option<String>,
    /// Directory to write planner-view.json (and planner-view.nc, its gridded fields) into.
    #[arg(long)]
    out: PathBuf,
}

/// `glider-range planner-view`.
pub fn planner_view(args: &PlannerViewArgs) -> Result<()> {
    let (episode, mission) = match &args.spec {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
            let spec = ExperimentSpec::from_json(&text).with_context(|| format!("loading {}", path.display()))?;
            let episode = episodes::spec_episode(&spec)?;
            let mission = episode.mission().clone();
            (episode, mission)
        }
        None => {
            let episode = episodes::load(&args.episode)?;
            let options = RunOptions {
                dive: args.dive,
                ..RunOptions::default()
            };
            let mission = mission_for(&episode, options);
            (episode, mission)
        }
    };
    let view = sealed_view(&episode, &mission)?;
    let view = match &args.glider {
        None => view,
        Some(id) => view.for_glider(id).ok_or_else(|| {
            let ids: Vec<&str> = mission.fleet.iter().map(|g| g.id.as_str()).collect();
            anyhow::anyhow!("--glider `{id}`: the fleet has {}", ids.join(", "))
        })?,
    };
    let text = view.to_file()?;
    crate::exit::create_out_dir(&args.out)?;
    let path = args.out.join(VIEW_FILE);
    std::fs::write(&path, &text).with_context(|| format!("writing {}", path.display()))?;
    outln!(
        "planner view of episode {} ({} gliders), digest {}",
        episode.id(),
        view.mission.fleet.len(),
        view.digest
    );
    outln!("wrote {} ({} bytes)", path.display(), text.len());
    let nc = crate::view_netcdf::write_view_netcdf(&view)?;
    let nc_path = args.out.join(crate::view_netcdf::VIEW_NETCDF_FILE);
    std::fs::write(&nc_path, &nc).with_context(|| format!("writing {}", nc_path.display()))?;
    outln!(
        "wrote {} ({} bytes, its gridded fields as CF NetCDF classic)",
        nc_path.display(),
        nc.len()
    );
    Ok(())
}
