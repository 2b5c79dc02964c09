// Lines as screen-space quads, one instance per segment, six vertices each: constant
// width in pixels at any zoom, which 1-pixel line primitives cannot give.

struct SegmentIn {
    @location(0) a: vec4<f32>,
    @location(1) b: vec4<f32>,
    @location(2) colour_a: vec4<f32>,
    @location(3) colour_b: vec4<f32>,
    @location(4) params: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
    @location(1) t_s: f32,
};

@vertex
fn vs_line(@builtin(vertex_index) vi: u32, s: SegmentIn) -> LineOut {
    let unit = quad_corner(vi);
    // x picks the end, y the side of the line.
    let c = vec2<f32>(unit.x, unit.y * 2.0 - 1.0);
    let pa = frame.view_proj * exaggerated(s.a.xyz);
    let pb = frame.view_proj * exaggerated(s.b.xyz);
    let half_vp = frame.viewport.xy * 0.5;
    let sa = pa.xy / max(pa.w, 1e-6) * half_vp;
    let sb = pb.xy / max(pb.w, 1e-6) * half_vp;
    var dir = sb - sa;
    if (length(dir) < 1e-6) {
        dir = vec2<f32>(1.0, 0.0);
    }
    dir = normalize(dir);
    let normal = vec2<f32>(-dir.y, dir.x);
    let at_b = c.x > 0.5;
    let p = select(pa, pb, at_b);
    let offset = normal * c.y * s.params.x * 0.5 / half_vp * p.w;
    var out: LineOut;
    out.clip = vec4<f32>(p.xy + offset, p.zw);
    if (pa.w <= 0.0 || pb.w <= 0.0) {
        // Behind the eye: outside the clip volume, so nothing is drawn.
        out.clip = vec4<f32>(0.0, 0.0, -2.0, 1.0);
    }
    out.colour = select(s.colour_a, s.colour_b, at_b);
    out.t_s = select(s.a.w, s.b.w, at_b);
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    if (in.t_s > frame.viewport.z) {
        discard;
    }
    return in.colour;
}
