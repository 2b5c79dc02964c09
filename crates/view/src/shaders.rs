//! The WGSL sources, each with the shared uniform and helpers prepended. `tests/shaders.rs`
//! validates every one with naga in the normal test run.

/// Terrain tiles.
pub const TERRAIN: &str = concat!(
    include_str!("shaders/common.wgsl"),
    include_str!("shaders/terrain.wgsl")
);
/// Screen-space lines.
pub const LINES: &str = concat!(include_str!("shaders/common.wgsl"), include_str!("shaders/lines.wgsl"));
/// Point sprites.
pub const SPRITES: &str = concat!(
    include_str!("shaders/common.wgsl"),
    include_str!("shaders/sprites.wgsl")
);
/// Value meshes.
pub const MESH: &str = concat!(include_str!("shaders/common.wgsl"), include_str!("shaders/mesh.wgsl"));
/// Screen overlays.
pub const OVERLAY: &str = concat!(
    include_str!("shaders/common.wgsl"),
    include_str!("shaders/overlay.wgsl")
);

/// Every shader with its name and entry points (vertex, fragment).
pub const ALL: [(&str, &str, &str, &str); 5] = [
    ("terrain", TERRAIN, "vs_terrain", "fs_terrain"),
    ("lines", LINES, "vs_line", "fs_line"),
    ("sprites", SPRITES, "vs_sprite", "fs_sprite"),
    ("mesh", MESH, "vs_mesh", "fs_mesh"),
    ("overlay", OVERLAY, "vs_rect", "fs_rect"),
];
