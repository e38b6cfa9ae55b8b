// common.wgsl: declarations shared by every pass.
// Camera and light blocks (mirrored by `uniforms.rs`) and the conversions between NDC,
// texture UV and view space that the seed's SSR needs (report, "Screen Space Reflections",
// steps 2a and 2b). WebGPU's NDC has y up and depth in [0, 1]; texture UV has v down.

struct Camera {
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
    view_proj: mat4x4<f32>,
    inv_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    // xyz: eye position; w: near plane distance.
    eye: vec4<f32>,
    // width, height, 1/width, 1/height in pixels.
    viewport: vec4<f32>,
};

struct Light {
    // xyz: unit vector toward the sun.
    sun_dir: vec4<f32>,
    // rgb: sun colour times intensity.
    sun_color: vec4<f32>,
    // rgb: ambient light.
    ambient: vec4<f32>,
};

fn uv_from_ndc(ndc: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
}

fn ndc_from_uv(uv: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
}

// View-space z of the surface stored with `depth` at `uv`: the inverse projection followed
// by the perspective division (seed, step 2b).
fn view_z_from_depth(inv_proj: mat4x4<f32>, uv: vec2<f32>, depth: f32) -> f32 {
    let p = inv_proj * vec4<f32>(ndc_from_uv(uv), depth, 1.0);
    return p.z / p.w;
}

// View distance (metres, minus view z) of the depth `depth` under the perspective projection
// `proj` (camera.rs): its depth is a + b / distance, so two of its entries invert it. Cheaper
// than `view_z_from_depth`'s matrix product, which llvmpipe pays for every pixel of a block at
// every step of a loop.
fn view_distance(proj: mat4x4<f32>, depth: f32) -> f32 {
    return proj[3].z / (depth + proj[2].z);
}

// How far a depth sample may lie from a surface point at view distance `depth` and still hold
// it (DEPTH_SLACK, generated from the Rust value, by which the reference also tells whether a
// hit point is on screen).
fn depth_slack(depth: f32) -> f32 {
    return DEPTH_SLACK.x + DEPTH_SLACK.y * depth;
}

fn inside_unit_square(uv: vec2<f32>) -> bool {
    return all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
}

// Blinn-Phong's specular term (report, "Background": I_S = k_S M_S I_L (n.h)^m) of a surface
// with unit normal `n` seen along unit `v` (toward the viewer), lit by a sun of colour `sun`
// in unit direction `l`: the boat's and the water's shading, and the water's view correction
// of the hits it reflects (docs/method.md, "Hits seen from the water").
fn blinn_phong_specular(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, sun: vec3<f32>, k_s: f32, shininess: f32) -> vec3<f32> {
    if dot(n, l) <= 0.0 {
        return vec3<f32>(0.0);
    }
    return sun * k_s * pow(max(dot(n, normalize(l + v)), 0.0), shininess);
}
