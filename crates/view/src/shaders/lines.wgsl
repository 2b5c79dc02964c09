// Lines as screen-space quads, one instance per segment, six vertices each: constant
// width in pixels at any zoom, which 1-pixel line primitives cannot give. A segment with
// round ends is a capsule (the quad reaches half a width past each end and the fragment
// shader cuts the corners), so the segments of a polyline join without notches; a dashed
// one drops every other dash length along it.

struct SegmentIn {
    @location(0) a: vec4<f32>,
    @location(1) b: vec4<f32>,
    @location(2) colour_a: vec4<f32>,
    @location(3) colour_b: vec4<f32>,
    // width px, dash px (0 solid), round ends (1) or square (0), unused.
    @location(4) params: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
    @location(1) t_s: f32,
    // Pixels along the segment from its start and across it from its centre line, and
    // the clip w: both are divided by the interpolated w in the fragment shader, which
    // undoes the perspective-correct interpolation (WebGL2 has no `noperspective`).
    @location(2) local_w: vec3<f32>,
    // length px, half width px, dash px, round ends.
    @location(3) shape: vec4<f32>,
};

@vertex
fn vs_line(@builtin(vertex_index) vi: u32, s: SegmentIn) -> LineOut {
    let unit = quad_corner(vi);
    let pa = frame.view_proj * exaggerated(s.a.xyz);
    let pb = frame.view_proj * exaggerated(s.b.xyz);
    let half_vp = frame.viewport.xy * 0.5;
    let sa = pa.xy / max(pa.w, 1e-6) * half_vp;
    let sb = pb.xy / max(pb.w, 1e-6) * half_vp;
    var dir = sb - sa;
    let len = length(dir);
    if (len < 1e-6) {
        dir = vec2<f32>(1.0, 0.0);
    }
    dir = normalize(dir);
    let normal = vec2<f32>(-dir.y, dir.x);
    let half = s.params.x * 0.5;
    let caps = s.params.z > 0.5;
    let at_b = unit.x > 0.5;
    let p = select(pa, pb, at_b);
    // Along: from half a width before the start to half a width past the end (round ends).
    let reach = select(0.0, half, caps);
    let along = select(-reach, len + reach, at_b);
    let side = (unit.y * 2.0 - 1.0) * half;
    let end_px = select(0.0, len, at_b);
    let offset_px = dir * (along - end_px) + normal * side;
    var out: LineOut;
    out.clip = vec4<f32>(p.xy + offset_px / half_vp * p.w, p.zw);
    if (pa.w <= 0.0 || pb.w <= 0.0) {
        // Behind the eye: outside the clip volume, so nothing is drawn.
        out.clip = vec4<f32>(0.0, 0.0, -2.0, 1.0);
    }
    out.colour = select(s.colour_a, s.colour_b, at_b);
    out.t_s = select(s.a.w, s.b.w, at_b);
    let w = max(out.clip.w, 1e-6);
    out.local_w = vec3<f32>(along * w, side * w, w);
    out.shape = vec4<f32>(len, half, s.params.y, s.params.z);
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    if (in.t_s > frame.viewport.z) {
        discard;
    }
    let local = in.local_w.xy / in.local_w.z;
    let len = in.shape.x;
    let half = in.shape.y;
    if (in.shape.w > 0.5) {
        // A capsule: past either end, keep what lies within half a width of that end.
        let past = select(select(0.0, local.x - len, local.x > len), local.x, local.x < 0.0);
        if (length(vec2<f32>(past, local.y)) > half) {
            discard;
        }
    }
    let dash = in.shape.z;
    if (dash > 0.0 && fract(max(local.x, 0.0) / (2.0 * dash)) > 0.5) {
        discard;
    }
    return in.colour;
}
