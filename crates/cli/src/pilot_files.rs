//! `glider-range pilot-files`: a plan as the files a glider pilot loads, per glider a
//! Slocum `goto_l10.ma` and a Seaglider `targets` file (`glider_formats::pilot`), with the
//! recovery point appended as the last waypoint when the plan does not end there, since the
//! range's glider homes to it after the plan. The plan must fly in the episode named (its
//! waypoints and straight legs in its open water); dwells, which neither file holds, are
//! listed for the pilot.

use crate::exit::outln;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use glider_core::foundation::geo::inverse;
use glider_core::vehicle::plan::Waypoint;
use glider_formats::pilot::{read_seaglider_targets, read_slocum_goto, write_seaglider_targets, write_slocum_goto};

use crate::episodes;

/// Arguments of `pilot-files`.
#[derive(Debug, Args)]
pub struct PilotArgs {
    /// The plan: plan.json from a run, a GeoJSON LineString or a CSV of waypoints.
    #[arg(long)]
    plan: PathBuf,
    /// The episode the plan was made for: its mission names each glider's recovery point.
    #[arg(long)]
    episode: String,
    /// Directory to write `<glider>_goto_l10.ma` and `<glider>_targets` into.
    #[arg(long)]
    out: PathBuf,
}

/// `glider-range pilot-files`.
pub fn pilot_files(args: &PilotArgs) -> Result<()> {
    let episode = episodes::load(&args.episode)?;
    let mission = episode.mission();
    let bytes = std::fs::read(&args.plan).with_context(|| format!("reading {}", args.plan.display()))?;
    let name = args.plan.file_name().and_then(|n| n.to_str()).unwrap_or("plan");
    let first = mission.fleet.first().map(|g| g.id.clone()).unwrap_or_default();
    let fleet = glider_formats::plan_import::read_plan(name, &bytes, &first, &mission.waypoints)?;
    // A plan made for another episode (its waypoints off this grid, or on its land) would
    // be written with this episode's recovery point after it: refused instead.
    fleet
        .validate(mission, episode.bathymetry(), episode.masks())
        .with_context(|| {
            format!(
                "{} is not a plan that can be flown in episode {}",
                args.plan.display(),
                episode.id()
            )
        })?;
    crate::exit::create_out_dir(&args.out)?;
    for plan in &fleet.plans {
        let mut plan = plan.clone();
        let glider = mission
            .fleet
            .iter()
            .find(|g| g.id == plan.glider_id)
            .with_context(|| format!("glider `{}` is not in episode {}'s fleet", plan.glider_id, episode.id()))?;
        let ends_there = plan.waypoints.last().is_some_and(|w| {
            match (w.point().to_lonlat("waypoint"), glider.recovery.to_lonlat("recovery")) {
                (Ok(a), Ok(b)) => inverse(a, b).is_ok_and(|g| g.distance_m <= w.acceptance_radius_m),
                _ => false,
            }
        });
        if !ends_there {
            plan.waypoints.push(Waypoint::at(glider.recovery, &mission.waypoints));
        }
        let goto = write_slocum_goto(&plan);
        let targets = write_seaglider_targets(&plan);
        // Read back what was written: a file a pilot cannot load is not written.
        let (a, b) = (read_slocum_goto(&goto)?, read_seaglider_targets(&targets)?);
        anyhow::ensure!(
            a.len() == plan.waypoints.len() && b.len() == plan.waypoints.len(),
            "the files do not read back"
        );
        for (file, text) in [
            (format!("{}_goto_l10.ma", plan.glider_id), goto),
            (format!("{}_targets", plan.glider_id), targets),
        ] {
            let path = args.out.join(file);
            std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
            outln!(
                "wrote {} ({} waypoints{})",
                path.display(),
                plan.waypoints.len(),
                if ends_there {
                    ""
                } else {
                    ", the last the recovery point"
                }
            );
        }
        // Neither format holds a dwell: say which waypoints had one, for the pilot to set.
        for (k, w) in plan.waypoints.iter().enumerate().filter(|(_, w)| w.dwell_s > 0.0) {
            outln!(
                "note: {} waypoint {} has a {} s dwell, which goto_l10.ma and targets cannot hold: set it in the glider's mission yourself",
                plan.glider_id,
                k + 1,
                w.dwell_s
            );
        }
    }
    Ok(())
}
