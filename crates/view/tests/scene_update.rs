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
