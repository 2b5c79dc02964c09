//! Changing a scene: the same terrain keeps the camera (the pyramid is not rebuilt), a new
//! terrain reframes, and a refused scene leaves the previous one drawn.

use glider_view::scene::{FieldRole, FieldSlice};
use glider_view::{MissionView, ViewError, fixtures};

#[test]
fn same_terrain_keeps_the_camera_and_a_refused_scene_keeps_the_previous_one() {
    let mut view = pollster::block_on(MissionView::offscreen(160, 120)).expect("a Vulkan (lavapipe) or GL adapter");
    view.set_scene(fixtures::terrain_only()).expect("terrain");
    view.camera.orbit(0.7, 0.2);
    let moved = view.camera;
    view.set_scene(fixtures::terrain_and_track())
        .expect("terrain and track");
    assert_eq!(view.camera, moved, "new runs over the same terrain keep the camera");
    assert_eq!(view.scene().map(|s| s.runs.len()), Some(1));

    let mut bad = fixtures::terrain_and_track();
    let grid = bad.terrain.grid.clone();
    bad.field = Some(FieldSlice {
        role: FieldRole::Prior,
        label: "prior".into(),
        grid,
        depth_m: 0.0,
        t_s: 0.0,
        values: vec![1.0; 3],
    });
    assert!(matches!(
        view.set_scene(bad),
        Err(ViewError::Length { what: "field", .. })
    ));
    assert_eq!(
        view.scene().map(|s| (s.runs.len(), s.field.is_none())),
        Some((1, true)),
        "the previous scene stays"
    );
    view.render().expect("the previous scene still draws");
    let done = view.work_done_flag();
    view.finish().expect("wait for the GPU");
    assert!(
        done.load(std::sync::atomic::Ordering::Acquire),
        "the finished-work flag is set once the frame is done"
    );

    view.set_scene(fixtures::benchmark(129, 100)).expect("a new terrain");
    assert_ne!(view.camera, moved, "a new terrain is framed afresh");
}

#[test]
fn a_camera_at_a_preset_follows_the_scene_and_a_moved_one_stays() {
    use glider_view::Preset;
    let mut view = pollster::block_on(MissionView::offscreen(160, 120)).expect("a Vulkan (lavapipe) or GL adapter");
    view.set_scene(fixtures::terrain_only()).expect("terrain");
    assert_eq!(
        view.active_preset(),
        Some(Preset::Mission),
        "a new view starts at the mission view"
    );
    let whole = view.camera;
    view.set_scene(fixtures::terrain_and_track())
        .expect("terrain and track");
    assert_eq!(view.active_preset(), Some(Preset::Mission));
    assert_ne!(view.camera, whole, "the mission view frames the run once it arrives");
    assert!(
        (view.camera.heading_rad - whole.heading_rad).abs() > 0.1,
        "and looks across its track"
    );
    view.preset(Preset::Oblique);
    assert_eq!(view.active_preset(), Some(Preset::Oblique));
    view.camera.zoom(2.0);
    assert_eq!(view.active_preset(), None, "a moved camera is at no preset");
    let moved = view.camera;
    view.set_scene(fixtures::fields()).expect("same terrain, more layers");
    assert_eq!(view.camera, moved, "and stays where it was put");
}
