//! Renders a fixture scene to a PNG: `cargo run -p glider_view --example snapshot --
//! <terrain|trajectory|fields|bench-N> <mission|top|oblique|side|along> OUT.png [exaggeration]`.

use glider_view::{FieldMode, MissionView, Preset, ViewSettings, fixtures};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(name), Some(preset), Some(out)) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!(
            "usage: snapshot <terrain|trajectory|fields|bench-N> <mission|top|oblique|side|along> OUT.png [exaggeration]"
        );
        std::process::exit(2);
    };
    let Some(scene) = fixtures::by_name(name) else {
        eprintln!("unknown fixture {name:?}");
        std::process::exit(2);
    };
    let Some(preset) = Preset::from_name(preset) else {
        eprintln!("unknown view {preset:?}");
        std::process::exit(2);
    };
    let exaggeration = args
        .get(4)
        .and_then(|s| s.parse().ok())
        .unwrap_or(ViewSettings::default().exaggeration);
    let result = pollster::block_on(async {
        let mut view = MissionView::offscreen(960, 640).await?;
        view.set_settings(ViewSettings {
            exaggeration,
            field_mode: FieldMode::Drape,
            ..ViewSettings::default()
        });
        view.set_scene(scene)?;
        view.preset(preset);
        let image = view.render_image()?;
        Ok::<_, glider_view::ViewError>((image, view.last_frame()))
    });
    match result {
        Ok((image, stats)) => {
            if let Err(e) = image
                .to_png()
                .map_err(|e| e.to_string())
                .and_then(|png| std::fs::write(out, png).map_err(|e| e.to_string()))
            {
                eprintln!("error: {out}: {e}");
                std::process::exit(1);
            }
            println!(
                "{out}: {} tiles, {} triangles, {} draw calls",
                stats.tiles, stats.triangles, stats.draw_calls
            );
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
