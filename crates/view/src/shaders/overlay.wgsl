// Screen overlays in pixels: the legend's colour ramp, the scale bar, their frames.

struct RectIn {
    @location(0) rect: vec4<f32>,
    @location(1) colour: vec4<f32>,
    @location(2) params: vec4<f32>,
};

struct RectOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
    @location(1) ramp: vec2<f32>,
};

@vertex
fn vs_rect(@builtin(vertex_index) vi: u32, r: RectIn) -> RectOut {
    let c = quad_corner(vi);
    let px = mix(r.rect.xy, r.rect.zw, c);
    var out: RectOut;
    out.clip = vec4<f32>(px.x / frame.viewport.x * 2.0 - 1.0, 1.0 - px.y / frame.viewport.y * 2.0, 0.0, 1.0);
    out.colour = r.colour;
    out.ramp = vec2<f32>(c.x, r.params.x);
    return out;
}

@fragment
fn fs_rect(in: RectOut) -> @location(0) vec4<f32> {
    if (in.ramp.y >= 0.0) {
        return vec4<f32>(cmap(in.ramp.y, in.ramp.x), 1.0);
    }
    return in.colour;
}
