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
// Needs common.wgsl, ssr/pyramid_layout.wgsl and the generated VIEW_* constants.

struct DebugParams {
    // Clip to view, for depth linearisation and position reconstruction.
    inv_proj: mat4x4<f32>,
    // One of the generated VIEW_* constants.
    mode: u32,
    // Fetch count at the top of the heat scale (linear steps + refinement steps).
    max_fetches: f32,
    // Hit distance in metres at the top of its scale (the march's reach).
    max_distance: f32,
    // Camera near plane, metres.
    near: f32,
    // Camera far plane, metres.
    far: f32,
    // Pyramid level shown by the pyramid view.
    pyramid_level: u32,
    _pad0: f32,
    _pad1: f32,
    // The probe's UV rectangle that holds this frame's image (min xy, max xy).
    probe_region: vec4<f32>,
};

@group(0) @binding(0) var<uniform> params: DebugParams;
@group(0) @binding(1) var final_color: texture_2d<f32>;
@group(0) @binding(2) var reflection: texture_2d<f32>;
@group(0) @binding(3) var aux: texture_2d<f32>;
@group(0) @binding(4) var depth: depth_texture;
@group(0) @binding(5) var color_sampler: sampler;
@group(0) @binding(6) var scene_depth: depth_texture;
// The scene's camera-facing world normals.
@group(0) @binding(7) var scene_normal: texture_2d<f32>;
// The water's world position (w = 1 on water) and analytic normal.
@group(0) @binding(8) var surface_position: texture_2d<f32>;
@group(0) @binding(9) var surface_normal: texture_2d<f32>;
// The min-depth pyramid (`pyramid: array<f32>`, declared by the module builder: shaders.rs,
// read_only_arrays) and where its levels lie.
@group(0) @binding(11) var<uniform> pyramid_layout: PyramidLayout;
// The planar probe's colour (premultiplied, alpha = coverage).
@group(0) @binding(12) var probe_color: texture_2d<f32>;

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

// The world normal of what the final image shows at `texel`: the scene where it lies in
// front of the water (or where there is no water), else the water.
fn shown_normal(texel: vec2<i32>) -> vec3<f32> {
    let scene = load_depth(scene_depth, texel);
    let water = textureLoad(surface_position, texel, 0).w > 0.5;
    if scene < 1.0 && (!water || scene <= load_depth(depth, texel)) {
        return textureLoad(scene_normal, texel, 0).xyz;
    }
    if water {
        return textureLoad(surface_normal, texel, 0).xyz;
    }
    return vec3<f32>(0.0);
}

// Brightness of NDC depth `d` seen at `uv`: log scale from 1 m (white) to the far plane
// (black), so that a boat metres away and water kilometres away both get grey levels.
fn depth_grey(uv: vec2<f32>, d: f32) -> vec3<f32> {
    if d >= 1.0 {
        return vec3<f32>(0.0); // sky: nothing was drawn
    }
    let p = params.inv_proj * vec4<f32>(ndc_from_uv(uv), d, 1.0);
    let distance = -p.z / p.w;
    let t = log(max(distance, 1.0)) / log(max(params.far, 1.001));
    return vec3<f32>(1.0 - clamp(t, 0.0, 1.0));
}

// The pyramid level's min depth over the cell under `uv`.
fn pyramid_grey(uv: vec2<f32>) -> vec3<f32> {
    let level = pyramid_layout.levels[min(params.pyramid_level, pyramid_layout.count - 1u)];
    let cells = vec2<f32>(level.yz);
    let cell = vec2<u32>(clamp(floor(uv * cells), vec2<f32>(0.0), cells - 1.0));
    return depth_grey(uv, pyramid[level.x + cell.y * level.y + cell.x]);
}

fn debug_color(uv: vec2<f32>) -> vec3<f32> {
    let color = textureSampleLevel(final_color, color_sampler, uv, 0.0).rgb;
    if params.mode == VIEW_FINAL {
        return color;
    }
    let size = textureDimensions(depth);
    let texel = texel_of(uv, size);
    if params.mode == VIEW_DEPTH {
        return depth_grey((vec2<f32>(texel) + 0.5) / vec2<f32>(size), load_depth(depth, texel));
    }
    if params.mode == VIEW_NORMALS {
        let n = shown_normal(texel);
        return select(n * 0.5 + 0.5, vec3<f32>(0.0), all(n == vec3<f32>(0.0)));
    }
    if params.mode == VIEW_PYRAMID {
        return pyramid_grey(uv);
    }
    if params.mode == VIEW_PROBE {
        // Outside its region the probe holds older frames.
        let fresh = all(uv >= params.probe_region.xy) && all(uv <= params.probe_region.zw);
        return select(vec3<f32>(0.0), textureSampleLevel(probe_color, color_sampler, uv, 0.0).rgb, fresh);
    }
    let debug_texel = texel_of(uv, textureDimensions(aux));
    let a = textureLoad(aux, debug_texel, 0);
    if a.x < 0.5 {
        return context(color); // not visible water
    }
    let r = textureLoad(reflection, debug_texel, 0);
    let hit = r.a > 0.0;
    switch params.mode {
        case VIEW_REFLECTION: {
            return r.rgb;
        }
        case VIEW_HIT_MASK: {
            return select(vec3<f32>(0.8, 0.08, 0.05), vec3<f32>(0.1, 0.8, 0.1), hit);
        }
        case VIEW_COVERAGE: {
            return vec3<f32>(r.a);
        }
        case VIEW_FETCH_HEAT: {
            return heat(a.z / max(params.max_fetches, 1.0));
        }
        case VIEW_HIT_DISTANCE: {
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
