// debug_view.wgsl: shows what the renderer computed instead of (or as) the final image.
//
// One full-viewport triangle. It reads the final colour and the water pass's debug targets
// (reflection layer, trace data) and the final depth, and maps the chosen quantity to a
// colour. Quantities that only exist on water are drawn over a dimmed grey copy of the final
// image, so the boat and the sky stay recognisable around them.
//
// The final colour is sampled with the viewport's UV (the output may be larger than the
// render, e.g. at a render scale below 1); per-pixel data is loaded from the texel under
// that UV, because interpolating hit masks or fetch counts would invent values.
// Needs common.wgsl.

struct DebugParams {
    // Clip to view, for depth linearisation and position reconstruction.
    inv_proj: mat4x4<f32>,
    // View to world, to show normals in world space (up = green).
    inv_view: mat4x4<f32>,
    // 0 final, 1 reflection, 2 hit mask, 3 coverage, 4 fetch heat, 5 hit distance, 6 depth, 7 normals.
    mode: u32,
    // Fetch count at the top of the heat scale (linear steps + refinement steps).
    max_fetches: f32,
    // Hit distance in metres at the top of its scale (the march's reach).
    max_distance: f32,
    // Camera near plane, metres.
    near: f32,
    // Camera far plane, metres.
    far: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
};

@group(0) @binding(0) var<uniform> params: DebugParams;
@group(0) @binding(1) var final_color: texture_2d<f32>;
@group(0) @binding(2) var reflection: texture_2d<f32>;
@group(0) @binding(3) var aux: texture_2d<f32>;
@group(0) @binding(4) var depth: texture_depth_2d;
@group(0) @binding(5) var color_sampler: sampler;

struct VertexOutput {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOutput {
    // A triangle covering the viewport: (-1,-1), (3,-1), (-1,3).
    let ndc = vec2<f32>(f32((index << 1u) & 2u) * 2.0 - 1.0, f32(index & 2u) * 2.0 - 1.0);
    var out: VertexOutput;
    out.clip = vec4<f32>(ndc, 0.0, 1.0);
    out.uv = uv_from_ndc(ndc);
    return out;
}

// A blue-green-yellow-red ramp for scalar data in [0, 1]; above 1 is white (off the scale).
fn heat(t: f32) -> vec3<f32> {
    if t > 1.0 {
        return vec3<f32>(1.0);
    }
    let stops = array<vec3<f32>, 5>(
        vec3<f32>(0.02, 0.02, 0.25),
        vec3<f32>(0.0, 0.35, 1.0),
        vec3<f32>(0.05, 0.85, 0.3),
        vec3<f32>(1.0, 0.85, 0.0),
        vec3<f32>(0.9, 0.08, 0.03),
    );
    let x = clamp(t, 0.0, 1.0) * 4.0;
    let i = min(u32(x), 3u);
    return mix(stops[i], stops[i + 1u], x - f32(i));
}

// The final image as dim grey: context around water-only quantities.
fn context(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(c, vec3<f32>(0.2126, 0.7152, 0.0722)) * 0.3);
}

fn texel_of(uv: vec2<f32>, size: vec2<u32>) -> vec2<i32> {
    return clamp(vec2<i32>(uv * vec2<f32>(size)), vec2<i32>(0), vec2<i32>(size) - 1);
}

// View-space position of the surface stored at `texel` of the depth target.
fn view_position(texel: vec2<i32>, size: vec2<u32>) -> vec3<f32> {
    let uv = (vec2<f32>(texel) + 0.5) / vec2<f32>(size);
    let d = textureLoad(depth, texel, 0);
    let p = params.inv_proj * vec4<f32>(ndc_from_uv(uv), d, 1.0);
    return p.xyz / p.w;
}

// Geometric normal from the depth target: one-sided differences on each axis, taking the
// side whose depth is closer so that silhouettes do not mix foreground and background.
fn depth_normal(texel: vec2<i32>, size: vec2<u32>) -> vec3<f32> {
    let last = vec2<i32>(size) - 1;
    let p = view_position(texel, size);
    let right = view_position(min(texel + vec2<i32>(1, 0), last), size);
    let left = view_position(max(texel - vec2<i32>(1, 0), vec2<i32>(0)), size);
    let down = view_position(min(texel + vec2<i32>(0, 1), last), size);
    let up = view_position(max(texel - vec2<i32>(0, 1), vec2<i32>(0)), size);
    let dx = select(p - left, right - p, abs(right.z - p.z) < abs(p.z - left.z));
    let dy = select(p - up, down - p, abs(down.z - p.z) < abs(p.z - up.z));
    // Texel y grows downward, so cross(dx, dy) points away from the eye: flip it.
    var n = -cross(dx, dy);
    if dot(n, n) < 1e-20 {
        return vec3<f32>(0.0);
    }
    n = normalize(n);
    return normalize((params.inv_view * vec4<f32>(n, 0.0)).xyz);
}

fn debug_color(uv: vec2<f32>) -> vec3<f32> {
    let color = textureSampleLevel(final_color, color_sampler, uv, 0.0).rgb;
    if params.mode == 0u {
        return color;
    }
    let size = textureDimensions(depth);
    let texel = texel_of(uv, size);
    if params.mode == 6u || params.mode == 7u {
        let d = textureLoad(depth, texel, 0);
        if d >= 1.0 {
            return vec3<f32>(0.0); // sky: nothing was drawn
        }
        if params.mode == 7u {
            return depth_normal(texel, size) * 0.5 + 0.5;
        }
        // Log scale from 1 m (white) to the far plane (black): a boat metres away and water
        // kilometres away both get a share of the grey levels.
        let distance = -view_position(texel, size).z;
        let t = log(max(distance, 1.0)) / log(max(params.far, 1.001));
        return vec3<f32>(1.0 - clamp(t, 0.0, 1.0));
    }
    let debug_texel = texel_of(uv, textureDimensions(aux));
    let a = textureLoad(aux, debug_texel, 0);
    if a.x < 0.5 {
        return context(color); // not visible water
    }
    let r = textureLoad(reflection, debug_texel, 0);
    let hit = r.a > 0.0;
    switch params.mode {
        case 1u: {
            return r.rgb;
        }
        case 2u: {
            return select(vec3<f32>(0.8, 0.08, 0.05), vec3<f32>(0.1, 0.8, 0.1), hit);
        }
        case 3u: {
            return vec3<f32>(r.a);
        }
        case 4u: {
            return heat(a.z / max(params.max_fetches, 1.0));
        }
        case 5u: {
            return select(vec3<f32>(0.0), heat(a.y / max(params.max_distance, 1e-6)), hit);
        }
        default: {
            return vec3<f32>(1.0, 0.0, 1.0);
        }
    }
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    return vec4<f32>(debug_color(in.uv), 1.0);
}
