// Point sprites (observations, waypoints, markers, the glider now): a quad of constant
// pixel size around each centre, shaped in the fragment shader, drawn just in front of the
// lines they mark.

struct SpriteIn {
    @location(0) centre: vec4<f32>,
    @location(1) colour: vec4<f32>,
    @location(2) params: vec4<f32>,
};

struct SpriteOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) shape_t: vec2<f32>,
};

@vertex
fn vs_sprite(@builtin(vertex_index) vi: u32, s: SpriteIn) -> SpriteOut {
    let c = quad_corner(vi) * 2.0 - vec2<f32>(1.0);
    // Moved a little toward the eye along its own line of sight (so it stays on the same
    // pixel): an observation or a marker sits on the track or plan it belongs to, and would
    // otherwise lose the depth test to that line's own ribbon.
    let at = exaggerated(s.centre.xyz);
    let p = frame.view_proj * vec4<f32>(mix(at.xyz, frame.eye.xyz, 0.003), 1.0);
    var out: SpriteOut;
    out.clip = vec4<f32>(p.xy + c * s.params.x * 0.5 / (frame.viewport.xy * 0.5) * p.w, p.zw);
    if (p.w <= 0.0) {
        out.clip = vec4<f32>(0.0, 0.0, -2.0, 1.0);
    }
    out.colour = s.colour;
    out.uv = c;
    out.shape_t = vec2<f32>(s.params.y, s.centre.w);
    return out;
}

@fragment
fn fs_sprite(in: SpriteOut) -> @location(0) vec4<f32> {
    if (in.shape_t.y > frame.viewport.z) {
        discard;
    }
    let r = length(in.uv);
    let edge = max(abs(in.uv.x), abs(in.uv.y));
    if (in.shape_t.x < 0.5) {
        if (r > 1.0) {
            discard;
        }
        // A dark rim so light dots stay visible on light seabed.
        return select(in.colour, vec4<f32>(0.05, 0.05, 0.08, 1.0), r > 0.72);
    }
    if (in.shape_t.x < 1.5) {
        if (r > 1.0 || r < 0.55) {
            discard;
        }
        return in.colour;
    }
    return select(in.colour, vec4<f32>(0.05, 0.05, 0.08, 1.0), edge > 0.7);
}
