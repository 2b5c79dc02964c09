//! The Mission View's boundary: it draws copies of a scored result and nothing it does
//! reaches the science. Every display setting and camera move changes the picture and
//! leaves the result, and the rerun's fingerprint, exactly as they were.

use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners;
use glider_core::vehicle::mission::DivePreset;
use glider_view::{Colormap, FieldMode, MissionView, Preset, TrackColour, ViewSettings, from_core};

fn golden_fingerprint() -> &'static str {
    let golden = include_str!("../../crates/core/tests/golden/csf-direct-seed1-fixed.txt");
    golden
        .lines()
        .find_map(|l| l.strip_prefix("fingerprint "))
        .expect("golden fingerprint line")
}

fn fly(episode: &Episode) -> glider_core::pipeline::artifact::MissionResult {
    let planner = planners::by_id("direct").expect("direct planner");
    let options = RunOptions {
        dive: Some(DivePreset::Fixed),
        ..RunOptions::default()
    };
    run_planner(episode, planner.as_ref(), 1, options).expect("reference mission")
}

#[test]
fn display_settings_never_change_a_fingerprint() {
    let episode = Episode::from_json(include_str!("../../episodes/csf/episode.json")).expect("csf pack");
    let result = fly(&episode);
    let before = result.clone();
    let scene = from_core::scene(episode.bathymetry(), &result);
    assert_eq!(scene.runs.len(), result.runs.len());
    assert_eq!(scene.runs[0].track.len(), result.runs[0].track.len());
    assert_eq!(scene.runs[0].waypoints.len(), result.plan.plans[0].waypoints.len());
    assert!(!scene.runs[0].observations.is_empty());

    let mut view = pollster::block_on(MissionView::offscreen(320, 240)).expect("a Vulkan (lavapipe) or GL adapter");
    view.set_scene(scene).expect("the csf scene");
    let mut pictures = vec![view.render_image().expect("frame").rgba];
    let variants = [
        ViewSettings {
            exaggeration: 1.0,
            ..ViewSettings::default()
        },
        ViewSettings {
            exaggeration: 300.0,
            terrain_colormap: Colormap::Topo,
            ..ViewSettings::default()
        },
        ViewSettings {
            contour_interval_m: 0.0,
            hillshade: false,
            ..ViewSettings::default()
        },
        ViewSettings {
            track_colour: TrackColour::Time,
            line_width_px: 8.0,
            time_s: Some(20_000.0),
            ..ViewSettings::default()
        },
        ViewSettings {
            field_mode: FieldMode::Slice,
            show_plan: false,
            show_observations: false,
            ..ViewSettings::default()
        },
    ];
    for settings in variants {
        view.set_settings(settings);
        pictures.push(view.render_image().expect("frame").rgba);
    }
    view.camera.orbit(1.0, 0.3);
    view.camera.zoom(3.0);
    view.camera.pan(0.1, -0.2);
    pictures.push(view.render_image().expect("frame").rgba);
    for preset in [Preset::Top, Preset::AlongTrack] {
        view.preset(preset);
        pictures.push(view.render_image().expect("frame").rgba);
    }
    // Each change shows: no two pictures are the same.
    for (i, a) in pictures.iter().enumerate() {
        for b in &pictures[i + 1..] {
            assert_ne!(a, b, "picture {i} repeats");
        }
    }
    // …and none reached the science.
    assert_eq!(result, before, "the result the view drew is unchanged");
    let again = fly(&episode);
    assert_eq!(again.fingerprint, result.fingerprint);
    assert_eq!(result.fingerprint, golden_fingerprint());
}
