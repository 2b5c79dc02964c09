// Shared by every Mission View shader: the per-frame uniform and the colour-map lookup.
// World frame: x east, y north, z up in metres; shaders multiply z by the exaggeration.

struct Frame {
    view_proj: mat4x4<f32>,
    // xyz: eye (exaggerated world); w: vertical exaggeration.
    eye: vec4<f32>,
    // width px, height px, playback time s (tracks drawn up to it), unused.
    viewport: vec4<f32>,
    // world x, y of terrain node (0, 0); node spacing dx, dy in metres.
    terrain: vec4<f32>,
    // terrain nodes nx, ny; skirt drop in metres; unused.
    terrain_n: vec4<f32>,
    // colour range of seabed depth lo, hi (m); isobath interval (0 = off); hillshade on.
    shade: vec4<f32>,
    // terrain colour-map row; field colour-map row; drape on; terrain map spans land (topo).
    style: vec4<f32>,
    // world x, y of field node (0, 0); field spacing dx, dy in metres.
    field: vec4<f32>,
    // field nodes nx, ny; field range lo, hi.
    field_n: vec4<f32>,
    // unit vector toward the sun; ambient light.
    sun: vec4<f32>,
    // The side view's section cut: seabed where x·nx + y·ny + d > 0 (between the eye and
    // the track) is not drawn; w = 1 when on.
    cut: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var heights: texture_2d<f32>;
@group(0) @binding(2) var cmaps: texture_2d<f32>;
@group(0) @binding(3) var field_tex: texture_2d<f32>;

fn cmap(row: f32, s: f32) -> vec3<f32> {
    let i = i32(round(clamp(s, 0.0, 1.0) * 255.0));
    return textureLoad(cmaps, vec2<i32>(i, i32(row)), 0).rgb;
}

fn exaggerated(p: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(p.xy, p.z * frame.eye.w, 1.0);
}

// Corner `i` (0..6) of a unit quad as two triangles, (0, 0) to (1, 1): lines, sprites and
// overlays each stretch it to their own shape.
fn quad_corner(i: u32) -> vec2<f32> {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    return corners[i % 6u];
}
