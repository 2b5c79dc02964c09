// Terrain: one instanced draw of same-shaped tiles; heights come from the tile's level of
// the height pyramid (R32Float mips, read with textureLoad: WebGL2 cannot filter R32Float).

struct TerrainIn {
    // tile-local vertex column, row; 1 on the skirt.
    @location(0) grid: vec3<f32>,
    // first texel column, row at the tile's level; node step 2^level; level.
    @location(1) tile: vec4<f32>,
};

struct TerrainOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) depth_m: f32,
    @location(2) normal: vec3<f32>,
};

fn texel(k: vec2<i32>, level: i32) -> f32 {
    let dims = vec2<i32>(textureDimensions(heights, level));
    return textureLoad(heights, clamp(k, vec2<i32>(0), dims - vec2<i32>(1)), level).r;
}

@vertex
fn vs_terrain(v: TerrainIn) -> TerrainOut {
    let level = i32(v.tile.w);
    let step = v.tile.z;
    let k = vec2<i32>(v.tile.xy + v.grid.xy);
    let node = min(vec2<f32>(k) * step, frame.terrain_n.xy - vec2<f32>(1.0));
    let h = texel(k, level);
    let ex = frame.eye.w;
    let gx = (texel(k + vec2<i32>(1, 0), level) - texel(k - vec2<i32>(1, 0), level)) / (2.0 * step * frame.terrain.z);
    let gy = (texel(k + vec2<i32>(0, 1), level) - texel(k - vec2<i32>(0, 1), level)) / (2.0 * step * frame.terrain.w);
    var z = h * ex;
    if (v.grid.z > 0.5) {
        z = z - frame.terrain_n.z * step;
    }
    let world = vec3<f32>(frame.terrain.xy + node * frame.terrain.zw, z);
    var out: TerrainOut;
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.depth_m = -h;
    out.normal = vec3<f32>(-gx * ex, -gy * ex, 1.0);
    return out;
}

fn field_at(xy: vec2<f32>) -> vec2<f32> {
    // Bilinear in the field grid; returns (value, 1) inside and (0, 0) outside or missing.
    let g = (xy - frame.field.xy) / frame.field.zw;
    let n = frame.field_n.xy;
    if (g.x < 0.0 || g.y < 0.0 || g.x > n.x - 1.0 || g.y > n.y - 1.0) {
        return vec2<f32>(0.0);
    }
    let i = min(vec2<i32>(floor(g)), vec2<i32>(n) - vec2<i32>(2));
    let f = g - vec2<f32>(i);
    let a = textureLoad(field_tex, i, 0).r;
    let b = textureLoad(field_tex, i + vec2<i32>(1, 0), 0).r;
    let c = textureLoad(field_tex, i + vec2<i32>(0, 1), 0).r;
    let d = textureLoad(field_tex, i + vec2<i32>(1, 1), 0).r;
    // Missing values are stored as -1e30.
    if (min(min(a, b), min(c, d)) < -1e29) {
        return vec2<f32>(0.0);
    }
    return vec2<f32>(mix(mix(a, b, f.x), mix(c, d, f.x), f.y), 1.0);
}

@fragment
fn fs_terrain(in: TerrainOut) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let interval = max(frame.shade.z, 1e-3);
    let f = in.depth_m / interval;
    let fw = max(fwidth(f), 1e-6);
    if (frame.cut.w > 0.5 && dot(in.world.xy, frame.cut.xy) + frame.cut.z > 0.0) {
        discard;
    }
    let d = in.depth_m;
    var colour: vec3<f32>;
    if (frame.style.w > 0.5) {
        // topo: sea in the lower half of the table, land in the upper, 0 m in the middle.
        let span = max(frame.shade.y, 1.0);
        colour = cmap(frame.style.x, 0.5 - 0.5 * clamp(d / span, -1.0, 1.0));
    } else if (d < 0.0) {
        colour = vec3<f32>(0.80, 0.76, 0.66);
    } else {
        colour = cmap(frame.style.x, (d - frame.shade.x) / max(frame.shade.y - frame.shade.x, 1.0));
    }
    if (frame.style.z > 0.5) {
        let v = field_at(in.world.xy);
        if (v.y > 0.5) {
            colour = cmap(frame.style.y, (v.x - frame.field_n.z) / max(frame.field_n.w - frame.field_n.z, 1e-12));
        }
    }
    if (frame.shade.w > 0.5) {
        let lambert = max(dot(normalize(in.normal), frame.sun.xyz), 0.0);
        colour = colour * (frame.sun.w + (1.0 - frame.sun.w) * lambert);
    }
    if (frame.shade.z > 0.0) {
        let line = 1.0 - smoothstep(0.5, 1.5, abs(fract(f + 0.5) - 0.5) / fw);
        colour = mix(colour, colour * 0.55, line * 0.7);
    }
    return vec4<f32>(colour, 1.0);
}
