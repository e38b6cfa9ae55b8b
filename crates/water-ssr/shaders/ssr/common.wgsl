// ssr/common.wgsl: what every tracing method shares (docs/method.md, "The trace pass").
//
// The trace pass reads the water's surface (world position and analytic normal, written by
// the water surface pass), the scene's depth and camera-facing normals, and the scene depth's
// min pyramid, and writes one reflection texel per pixel (its render targets): hit UV,
// confidence and hit distance, plus the number of depth fetches made. Each method file defines
// `<method>_trace_ray(origin, dir, texel) -> Hit`; `ssr/dispatch.wgsl` picks one as
// `trace_ray`, and `ssr/trace.wgsl` validates the hit and stores it.
// Needs common.wgsl, ssr/pyramid_layout.wgsl and the generated constants (`SSR_*`).

struct Ssr {
    max_steps: u32,
    refine_steps: u32,
    flags: u32,
    stride: u32,
    step_size: f32,
    bias: f32,
    refine_bias: f32,
    thickness: f32,
    max_iterations: u32,
    hiz_start_steps: u32,
    pyramid_levels: u32,
    jitter: f32,
    edge_fade: f32,
    distance_fade: f32,
    camera_fade: f32,
    // The farthest view depth of anything drawn, hidden parts included; 0 = unknown.
    scene_far: f32,
};

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> ssr: Ssr;
@group(0) @binding(2) var<uniform> pyramid_layout: PyramidLayout;

@group(1) @binding(0) var scene_depth: depth_texture;
// World-space normal facing the camera (xyz), 0 where nothing was drawn.
@group(1) @binding(1) var scene_normal: texture_2d<f32>;
// `pyramid: array<f32>` (group 1): min-depth pyramid of `scene_depth`, level 0 at full size
// (see pyramid_layout.wgsl); declared by the module builder (shaders.rs, read_only_arrays).
// World position of the water (xyz), w = 1 where water was drawn.
@group(1) @binding(3) var surface_position: texture_2d<f32>;
// World-space analytic normal of the water.
@group(1) @binding(4) var surface_normal: texture_2d<f32>;

// What a method found along one ray.
struct Hit {
    found: bool,
    // Screen UV of the hit.
    uv: vec2<f32>,
    // How far the ray passed behind the stored surface at the hit, metres (>= 0).
    gap: f32,
    // View-space distance from the ray origin to the hit, metres.
    distance: f32,
    // The exact test's distance to the triangle met (ssr/exact.wgsl); 0 when it did not run.
    exact_distance: f32,
    // The candidate is a pass behind a surface thicker than `thickness`, just after the ray
    // was in front of the surface before it: it may have crossed one too steep to own a
    // pixel there (a hull's side seen from above), which only the exact test can prove.
    passed_behind: bool,
    // The candidate is a pass in front of the finest stored surface, within the depth slack of
    // it (Hi-Z only): where one pixel spans more depth than the sample's precision, the
    // surface it stands for may reach the ray inside the pixel, which only the exact test
    // can prove (it is marked `passed_behind` too: it stands only where the test proves it).
    near_front: bool,
    // Depth or pyramid texels read.
    fetches: u32,
};

// NDC depth of pyramid texel `coord` of `level`.
fn pyramid_depth(coord: vec2<u32>, level: u32) -> f32 {
    let l = pyramid_layout.levels[level];
    return pyramid[l.x + coord.y * l.y + coord.x];
}

fn has_flag(bit: u32) -> bool {
    return (ssr.flags & bit) != 0u;
}

fn screen_size() -> vec2<f32> {
    return camera.viewport.xy;
}

// Screen UV (xy) and NDC depth (z) of a view-space point in front of the eye.
fn project_uvz(p: vec3<f32>) -> vec3<f32> {
    let clip = camera.proj * vec4<f32>(p, 1.0);
    return vec3<f32>(uv_from_ndc(clip.xy / clip.w), clip.z / clip.w);
}

// View-space position of the point at screen `uv` and NDC depth `z`.
fn unproject(uv: vec2<f32>, z: f32) -> vec3<f32> {
    let p = camera.inv_proj * vec4<f32>(ndc_from_uv(uv), z, 1.0);
    return p.xyz / p.w;
}

// Distance in front of the eye (-view z) of NDC depth `z`.
fn eye_depth(z: f32) -> f32 {
    return view_distance(camera.proj, z);
}

fn texel_at(uv: vec2<f32>) -> vec2<i32> {
    let size = vec2<i32>(screen_size());
    return clamp(vec2<i32>(floor(uv * screen_size())), vec2<i32>(0), size - 1);
}

// The ray's length before it reaches the near plane (rays toward the eye end there), or
// `far` when it never does.
fn length_to_near_plane(origin: vec3<f32>, dir: vec3<f32>, far: f32) -> f32 {
    let near = camera.eye.w * 1.01;
    if dir.z > 1e-6 {
        return min(far, (-near - origin.z) / dir.z);
    }
    return far;
}

// Fraction of the segment a -> b (screen UV) inside the screen, from a (inside) on.
fn screen_exit_fraction(a: vec2<f32>, b: vec2<f32>) -> f32 {
    let d = b - a;
    var t = 1.0;
    if d.x > 0.0 { t = min(t, (1.0 - a.x) / d.x); }
    if d.x < 0.0 { t = min(t, -a.x / d.x); }
    if d.y > 0.0 { t = min(t, (1.0 - a.y) / d.y); }
    if d.y < 0.0 { t = min(t, -a.y / d.y); }
    return max(t, 0.0);
}

// A per-pixel value in [0, 1) (interleaved gradient noise, Jimenez 2014).
fn pixel_noise(texel: vec2<i32>) -> f32 {
    let p = vec2<f32>(texel);
    return fract(52.9829189 * fract(dot(p, vec2<f32>(0.06711056, 0.00583715))));
}

// The occupied bounds of the pyramid as its buffer holds them (see `occupied_span`).
fn stored_bounds() -> vec4<f32> {
    let o = pyramid_layout.bounds;
    return vec4<f32>(pyramid[o], pyramid[o + 1u], pyramid[o + 2u], pyramid[o + 3u]);
}

// The part [t0, t1] of the screen segment from `a` to `b` (UV, t in [0, 1]) that lies inside
// the occupied `bounds` of the pyramid (everything drawn: min x, min y, max x, max y), grown
// by a pixel against rounding; t0 > t1 when the segment misses them, and then no hit is
// possible. Only Hi-Z reads the bounds, which the pyramid pass writes into its buffer and then
// copies into its layout uniform (`pyramid_layout.occupied`). The full-resolution trace's
// classification, run on every pixel, reads the uniform (four storage reads a pixel cost it
// about 10 ms at 1280x720 on llvmpipe); the traces read the buffer: measured, with the uniform
// there the half-resolution trace took 195 ms instead of 44 and its retrace 62 instead of 24
// on llvmpipe, at the same fetch counts (the cause lies in llvmpipe's code generation; not
// found).
fn occupied_span(a: vec2<f32>, b: vec2<f32>, bounds: vec4<f32>) -> vec2<f32> {
    let margin = 1.0 / screen_size();
    let lo = bounds.xy - margin;
    let hi = bounds.zw + margin;
    let none = vec2<f32>(1.0, 0.0);
    if any(lo > hi) {
        return none;
    }
    let d = b - a;
    var span = vec2<f32>(0.0, 1.0);
    for (var axis = 0; axis < 2; axis++) {
        if abs(d[axis]) < 1e-12 {
            if a[axis] < lo[axis] || a[axis] > hi[axis] {
                return none;
            }
        } else {
            let t_lo = (lo[axis] - a[axis]) / d[axis];
            let t_hi = (hi[axis] - a[axis]) / d[axis];
            span = vec2<f32>(max(span.x, min(t_lo, t_hi)), min(span.y, max(t_lo, t_hi)));
        }
    }
    return span;
}
