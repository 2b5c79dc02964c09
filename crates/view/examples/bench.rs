//! Mission View benchmark (BENCHMARKS.md): for a 1024² and a 4096² fixture terrain with a
//! 10,000-state trajectory, the CPU time to build the LOD pyramid and tile bounds, the
//! frame time (render + wait for the GPU, 960 × 640, orbiting so tile selection reruns)
//! and draw calls, and the most triangles drawn over a zoom sweep from the whole grid to
//! 50 m above the seabed. `cargo run --release -p glider_view --example bench [frames]`.

use std::time::Instant;

use glider_view::{MissionView, fixtures, lod::Pyramid};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), glider_view::ViewError> {
    let frames: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(30);
    pollster::block_on(async {
        let mut view = MissionView::offscreen(960, 640).await?;
        println!("adapter: {}", view.adapter());
        for cells in [1024usize, 4096] {
            let scene = fixtures::benchmark(cells + 1, 10_000);
            let z: Vec<f32> = scene.terrain.depth_m.iter().map(|d| -d).collect();
            let build: Vec<f64> = (0..5)
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(Pyramid::build(cells + 1, cells + 1, &z));
                    t.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            let t = Instant::now();
            view.set_scene(scene)?;
            view.finish()?;
            let upload_ms = t.elapsed().as_secs_f64() * 1e3;
            let mut times = Vec::new();
            let mut stats = view.last_frame();
            for _ in 0..frames {
                view.camera.orbit(0.02, 0.0);
                let t = Instant::now();
                stats = view.render()?;
                view.finish()?;
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
            let (mut most, mut most_tiles) = (0u64, 0u32);
            let framing = view.camera;
            for k in 0..40 {
                view.camera = framing;
                view.camera.zoom(1.25f32.powi(k));
                let s = view.render()?;
                if s.triangles > most {
                    (most, most_tiles) = (s.triangles, s.tiles);
                }
            }
            view.finish()?;
            view.camera = framing;
            println!(
                "{cells}²: LOD build {:.1} ms (median of 5), scene upload {upload_ms:.0} ms, frame {:.1} ms median of {frames} \
                 ({} draw calls, {} tiles, {} triangles); most triangles over a 40-step zoom sweep: {most} ({most_tiles} tiles)",
                median(build),
                median(times),
                stats.draw_calls,
                stats.tiles,
                stats.triangles
            );
        }
        Ok(())
    })
}
