//! Native offscreen renders of the fixed scenes compared with committed golden PNGs.
//!
//! Tolerance: a pixel matches when every channel is within 24 of the golden's; at least
//! 99% of pixels must match and the mean absolute channel difference must stay under 1.5.
//! Rasterisers (lavapipe, llvmpipe GL, SwiftShader) differ on edge pixels, not on areas.
//! `GLIDER_VIEW_BLESS=1 cargo test -p glider_view --test golden` rewrites the goldens
//! (and says so); look at them before committing. scripts/test.sh unsets the variable and
//! fails if a golden changed.

use glider_view::{FieldMode, MissionView, TrackColour, ViewSettings, fixtures};

const W: u32 = 480;
const H: u32 = 320;

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("golden PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("golden PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgba);
    (info.width, info.height, buf[..info.buffer_size()].to_vec())
}

/// (fraction of matching pixels, mean absolute channel difference).
fn compare(a: &[u8], b: &[u8]) -> (f64, f64) {
    let mut matching = 0usize;
    let mut total = 0u64;
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let d = (0..3)
            .map(|k| (pa[k] as i32 - pb[k] as i32).unsigned_abs())
            .max()
            .unwrap_or(0);
        matching += (d <= 24) as usize;
        total += (0..3)
            .map(|k| (pa[k] as i32 - pb[k] as i32).unsigned_abs() as u64)
            .sum::<u64>();
    }
    let n = a.len() / 4;
    (matching as f64 / n as f64, total as f64 / (3 * n) as f64)
}

fn check(name: &str, scene: glider_view::Scene, settings: ViewSettings) {
    let mut view = pollster::block_on(MissionView::offscreen(W, H))
        .expect("a Vulkan (lavapipe) or GL adapter: run scripts/setup.sh");
    view.set_settings(settings);
    // The camera where a new view starts (the mission preset): what a student first sees.
    view.set_scene(scene).expect("fixture scene");
    let image = view.render_image().expect("render");
    assert_eq!(image.rgba.len(), (W * H * 4) as usize);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/view");
    std::fs::create_dir_all(&out).expect("target/view");
    let png = image.to_png().expect("encode PNG");
    std::fs::write(out.join(format!("{name}.png")), &png).expect("write target/view PNG");
    let golden = dir.join(format!("{name}.png"));
    // Images compare with a tolerance (below); only the blessing is shared.
    if glider_testdata::golden::bless(glider_testdata::golden::VIEW_BLESS_VAR, &golden.to_string_lossy(), &png) {
        return;
    }
    let (gw, gh, expected) = decode(&std::fs::read(&golden).expect("golden PNG: bless it first"));
    assert_eq!((gw, gh), (W, H));
    let (matching, mean) = compare(&image.rgba, &expected);
    eprintln!(
        "{name} on {}: {:.4} of pixels match, mean difference {mean:.3}",
        view.adapter(),
        matching
    );
    assert!(
        matching >= 0.99 && mean < 1.5,
        "{name}: {matching:.4} of pixels match (≥ 0.99), mean difference {mean:.3} (< 1.5); see target/view/{name}.png"
    );
}

#[test]
fn golden_terrain_only() {
    check("terrain", fixtures::terrain_only(), ViewSettings::default());
}

#[test]
fn golden_terrain_and_trajectory() {
    check("trajectory", fixtures::terrain_and_track(), ViewSettings::default());
}

#[test]
fn golden_fields() {
    // Everything off by default shows here: the track by time, the observations' dots.
    let settings = ViewSettings {
        field_mode: FieldMode::Drape,
        track_colour: TrackColour::Time,
        show_observations: true,
        ..ViewSettings::default()
    };
    check("fields", fixtures::fields(), settings);
}

#[test]
fn golden_comparison_tolerates_edge_noise_but_not_a_change() {
    // The comparison itself: a few changed pixels pass, a changed colour map does not.
    let base: Vec<u8> = (0..W * H * 4).map(|k| (k % 251) as u8).collect();
    let mut noisy = base.clone();
    for px in noisy.chunks_exact_mut(4).step_by(500) {
        px[0] = px[0].wrapping_add(100);
    }
    assert!(compare(&base, &noisy).0 >= 0.99);
    let shifted: Vec<u8> = base.iter().map(|v| v.wrapping_add(40)).collect();
    assert!(compare(&base, &shifted).0 < 0.5);
}
