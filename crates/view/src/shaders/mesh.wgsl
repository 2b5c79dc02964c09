// Value meshes (a field slice at depth, a curtain along the track): each vertex carries
// its value and colour range; translucent, drawn after the opaque layers.

struct MeshIn {
    @location(0) pos: vec4<f32>,
    @location(1) style: vec4<f32>,
};

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) value: f32,
    @location(1) style: vec4<f32>,
};

@vertex
fn vs_mesh(v: MeshIn) -> MeshOut {
    var out: MeshOut;
    out.clip = frame.view_proj * exaggerated(v.pos.xyz);
    out.value = v.pos.w;
    out.style = v.style;
    return out;
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4<f32> {
    let s = (in.value - in.style.x) / max(in.style.y - in.style.x, 1e-12);
    return vec4<f32>(cmap(in.style.z, s), in.style.w);
}
