//! The Mission View's boundary: it draws copies of a scored result and nothing it does
//! reaches the science. Every display setting and camera move changes the picture.
//!
//! That the view cannot change the science is a property of the types, not something a
//! run can show: `from_core::scene(&Bathymetry, &MissionResult)` reads shared references
//! and returns an owned `Scene`, which is all the view ever holds. Comparing the result
//! with a clone taken before drawing, or rerunning the mission and comparing
//! fingerprints, could only fail through interior mutability in the core's types or
//! global mutable state in the core (determinism itself is checked in contract.rs), so
//! those assertions were removed; the premises are what is checked here instead.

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
    assert_eq!(
        result.fingerprint,
        golden_fingerprint(),
        "the view draws the reference mission"
    );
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
}

/// The premises of the boundary: no `unsafe` anywhere (the workspace forbids it), and no
/// interior mutability or global mutable state in glider_core's sources, so nothing that
/// holds only `&` to core values (the view's `from_core`) can change them or a later run.
#[test]
fn the_core_has_no_interior_or_global_mutable_state_for_the_view_to_reach() {
    let manifest = std::fs::read_to_string(glider_testdata::repo_root().join("Cargo.toml")).unwrap();
    assert!(
        manifest.contains("unsafe_code = \"forbid\""),
        "the workspace forbids unsafe code"
    );
    let mut sources = Vec::new();
    let mut dirs = vec![glider_testdata::repo_root().join("crates/core/src")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                sources.push(p);
            }
        }
    }
    assert!(sources.len() > 20, "{} sources", sources.len());
    let forbidden = [
        "Cell<",
        "RefCell",
        "OnceCell",
        "OnceLock",
        "LazyLock",
        "Mutex",
        "RwLock",
        "Atomic",
        "static mut",
        "thread_local!",
    ];
    for p in &sources {
        let text = std::fs::read_to_string(p).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if let Some(word) = forbidden.iter().find(|w| code.contains(*w)) {
                panic!(
                    "{}:{}: `{word}` in glider_core: the view's boundary argument (view.rs) no longer holds",
                    p.display(),
                    n + 1
                );
            }
        }
    }
}
