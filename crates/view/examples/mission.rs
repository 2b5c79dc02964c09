//! Renders the csf reference mission (direct planner, seed 1, fixed dives: the mission of
//! the core's golden fingerprint) as the page's 3D view shows it, to a PNG:
//! `cargo run -p glider_view --example mission -- <mission|top|oblique|side|along> OUT.png
//! [depth|time|run] [obs] [xN] [WIDTHxHEIGHT]` (track colour, observations shown, vertical
//! exaggeration N, frame size; the view's defaults otherwise). For looking at the defaults
//! on a real run.

use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners;
use glider_core::vehicle::mission::DivePreset;
use glider_view::{MissionView, Preset, TrackColour, ViewSettings, from_core};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(preset), Some(out)) = (args.get(1).and_then(|p| Preset::from_name(p)), args.get(2)) else {
        eprintln!("usage: mission <mission|top|oblique|side|along> OUT.png [depth|time|run] [obs] [xN] [WxH]");
        std::process::exit(2);
    };
    let mut settings = ViewSettings::default();
    let (mut w, mut h) = (560, 420);
    for arg in &args[3..] {
        match arg.as_str() {
            "depth" => settings.track_colour = TrackColour::Depth,
            "time" => settings.track_colour = TrackColour::Time,
            "run" => settings.track_colour = TrackColour::Run,
            "obs" => settings.show_observations = true,
            other => {
                if let Some(ex) = other.strip_prefix('x').and_then(|n| n.parse().ok()) {
                    settings.exaggeration = ex;
                } else if let Some((a, b)) = other
                    .split_once('x')
                    .and_then(|(a, b)| Some((a.parse().ok()?, b.parse().ok()?)))
                {
                    (w, h) = (a, b);
                } else {
                    eprintln!("unknown option {other:?}");
                    std::process::exit(2);
                }
            }
        }
    }
    let episode = Episode::from_json(include_str!("../../../episodes/csf/episode.json")).expect("csf pack");
    let planner = planners::by_id("direct").expect("direct planner");
    let options = RunOptions {
        dive: Some(DivePreset::Fixed),
        ..RunOptions::default()
    };
    let result = run_planner(&episode, planner.as_ref(), 1, options).expect("reference mission");
    let scene = from_core::scene(episode.bathymetry(), &result);
    let image = pollster::block_on(async {
        let mut view = MissionView::offscreen(w, h).await?;
        view.set_settings(settings);
        view.set_scene(scene)?;
        view.preset(preset);
        view.render_image()
    });
    match image.and_then(|i| i.to_png()) {
        Ok(png) => std::fs::write(out, png).unwrap_or_else(|e| {
            eprintln!("error: {out}: {e}");
            std::process::exit(1);
        }),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
