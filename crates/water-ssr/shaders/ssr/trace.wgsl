// ssr/trace.wgsl: the trace pass's entry points (docs/method.md, "Hit validation").
//
// One fragment per pixel of the full-resolution targets, or per texel of the half-resolution
// ones (2x2 pixels), where the block's first pixel of visible water is traced for all four.
// On visible water it builds the reflected ray from the water's stored position and normal,
// runs the method's `trace_ray`, and validates the hit: off
// screen, background and back-face hits are refused; the rest are weighed by the thickness
// confidence `(1 - smoothstep(0, thickness, gap))^2` and by the screen-edge, distance and
// toward-camera fades. Each test follows its flag, so the seed's behaviour is one setting
// away. Needs common.wgsl, fullscreen.wgsl, ssr/common.wgsl and the method files.

// BACKFACE_TOLERANCE (generated from the Rust value): the cosine past grazing at which a
// surface counts as seen from behind.

fn confidence(hit: Hit, dir_view: vec3<f32>, ray_world: vec3<f32>) -> f32 {
    let uv = hit.uv;
    if has_flag(SSR_REJECT_OFFSCREEN) && !inside_unit_square(uv) {
        return 0.0;
    }
    let texel = texel_at(uv);
    if has_flag(SSR_REJECT_BACKGROUND) && load_depth(scene_depth, texel) >= 1.0 {
        return 0.0;
    }
    if has_flag(SSR_REJECT_BACKFACES) && dot(textureLoad(scene_normal, texel, 0).xyz, ray_world) > BACKFACE_TOLERANCE {
        return 0.0;
    }
    var c = 1.0;
    if has_flag(SSR_CONFIDENCE) {
        let g = 1.0 - smoothstep(0.0, ssr.thickness, hit.gap);
        c *= g * g;
    }
    if ssr.edge_fade > 0.0 {
        let edge = min(min(uv.x, 1.0 - uv.x), min(uv.y, 1.0 - uv.y));
        c *= smoothstep(0.0, ssr.edge_fade, edge);
    }
    if ssr.distance_fade > 0.0 {
        c *= 1.0 - smoothstep(0.8 * ssr.distance_fade, ssr.distance_fade, hit.distance);
    }
    if ssr.camera_fade < 1.0 {
        c *= 1.0 - smoothstep(ssr.camera_fade, 1.0, dir_view.z);
    }
    return c;
}

// The water's world position at `texel` (w = 1) where the scene does not cover it, else
// zero (hidden water is covered later: nothing to trace there).
fn visible_water(texel: vec2<i32>) -> vec4<f32> {
    let surface = textureLoad(surface_position, texel, 0);
    if surface.w < 0.5 {
        return vec4<f32>(0.0);
    }
    let clip = camera.view_proj * vec4<f32>(surface.xyz, 1.0);
    return select(vec4<f32>(0.0), surface, clip.z / clip.w <= load_depth(scene_depth, texel));
}

// What the trace writes for one texel of its target.
struct Traced {
    // xy: hit UV; z: confidence (0 = miss); w: distance to the hit in metres.
    hit: vec4<f32>,
    // Depth (or pyramid) fetches made.
    fetches: f32,
};

// A water pixel and its reflected ray, before any tracing.
struct RayStart {
    texel: vec2<i32>,
    // World-space water normal.
    n: vec3<f32>,
    // Reflected ray: view-space origin and unit direction, and the world direction.
    origin: vec3<f32>,
    dir: vec3<f32>,
    r: vec3<f32>,
};

fn ray_start(texel: vec2<i32>, world: vec3<f32>) -> RayStart {
    let n = textureLoad(surface_normal, texel, 0).xyz;
    let r = reflect(normalize(world - camera.eye.xyz), n);
    let origin = (camera.view * vec4<f32>(world, 1.0)).xyz;
    return RayStart(texel, n, origin, normalize((camera.view * vec4<f32>(r, 0.0)).xyz), r);
}

// Traces and validates `start`'s ray.
fn trace_start(start: RayStart) -> Traced {
    var out = Traced(vec4<f32>(0.0), 0.0);
    let hit = trace_ray(start.origin, start.dir, start.texel);
    out.fetches = f32(hit.fetches);
    if hit.found {
        let c = confidence(hit, start.dir, start.r);
        if c > 0.0 {
            out.hit = vec4<f32>(hit.uv, c, hit.distance);
        }
    }
    return out;
}

// Visible water at `texel` whose reflected ray may meet something drawn (within `bounds`, as
// `may_hit` reads them): the pixels the full-resolution trace runs on. Its start is written
// to `start` when it is.
fn wants_trace(texel: vec2<i32>, bounds: vec4<f32>, start: ptr<function, RayStart>) -> bool {
    let surface = visible_water(texel);
    if surface.w < 0.5 || !has_flag(SSR_ENABLED) {
        return false;
    }
    *start = ray_start(texel, surface.xyz);
    return may_hit((*start).origin, (*start).dir, bounds);
}

// The whole trace of one full-resolution pixel (the upsample's retrace).
fn trace_pixel(texel: vec2<i32>) -> Traced {
    var start: RayStart;
    if !wants_trace(texel, stored_bounds(), &start) {
        return Traced(vec4<f32>(0.0), 0.0);
    }
    return trace_start(start);
}

// Full-screen fragment passes rather than compute dispatches: no storage textures, which
// WebGL2 lacks. Pixels with nothing to trace keep the targets' cleared zeros (a miss, no
// fetches).
struct FullOutput {
    @location(0) hit: vec4<f32>,
    @location(1) fetches: vec4<f32>,
};

// The classification, drawn first in the trace's pass: it marks the trace mask (its pipeline
// writes the near plane where it does not discard) where the pixel wants a trace, and the
// trace, depth-tested against the mask, runs only there. On llvmpipe a block pays for all
// the code of a shader whichever way its branches go (docs/method.md, "The trace pass"): it
// is this cheap test, not the trace's early exits, that keeps the trace off the pixels that
// cannot hit (about four water pixels in five at the default view).
@fragment
fn fs_classify(@builtin(position) position: vec4<f32>) {
    var start: RayStart;
    if !wants_trace(vec2<i32>(position.xy), pyramid_layout.occupied, &start) {
        discard;
    }
}

// Runs where fs_classify marked the mask, so every fragment has a ray to follow.
@fragment
fn fs_trace_full(@builtin(position) position: vec4<f32>) -> FullOutput {
    let texel = vec2<i32>(position.xy);
    let start = ray_start(texel, textureLoad(surface_position, texel, 0).xyz);
    let traced = trace_start(start);
    return FullOutput(traced.hit, vec4<f32>(traced.fetches, 0.0, 0.0, 0.0));
}

struct HalfOutput {
    @location(0) hit: vec4<f32>,
    @location(1) fetches: vec4<f32>,
    // The traced pixel's water normal (xyz) and view depth (w; 0 = none), which
    // ssr/upsample.wgsl compares each full-resolution pixel against.
    @location(2) guide: vec4<f32>,
};

// The ray of the 2x2 block at half-resolution texel `position`: from its first pixel of
// visible water; discarded where the block has none.
fn half_block_start(position: vec4<f32>) -> RayStart {
    let size = vec2<i32>(screen_size());
    let block = vec2<i32>(position.xy) * 2;
    var texel = block;
    var surface = vec4<f32>(0.0);
    for (var k = 0; k < 4 && surface.w < 0.5; k++) {
        let candidate = block + vec2<i32>(k & 1, k >> 1u);
        if all(candidate < size) {
            surface = visible_water(candidate);
            texel = candidate;
        }
    }
    if surface.w < 0.5 {
        discard;
    }
    return ray_start(texel, surface.xyz);
}

fn guide_of(start: RayStart) -> vec4<f32> {
    return vec4<f32>(start.n, -start.origin.z);
}

// The half-resolution trace's pass draws three times: this classification marks its mask
// where the block's ray may hit (as fs_classify does at full resolution), fs_guide_half
// writes the guide of the other water blocks, and fs_trace_half traces the marked ones. The
// upsample weighs every water block's sample by its guide, traced or not.
@fragment
fn fs_classify_half(@builtin(position) position: vec4<f32>) {
    let start = half_block_start(position);
    if !has_flag(SSR_ENABLED) || !may_hit(start.origin, start.dir, pyramid_layout.occupied) {
        discard;
    }
}

// The blocks fs_classify_half left unmarked: a miss, no fetches, and the guide.
@fragment
fn fs_guide_half(@builtin(position) position: vec4<f32>) -> HalfOutput {
    return HalfOutput(vec4<f32>(0.0), vec4<f32>(0.0), guide_of(half_block_start(position)));
}

// One ray per marked 2x2 block.
@fragment
fn fs_trace_half(@builtin(position) position: vec4<f32>) -> HalfOutput {
    let start = half_block_start(position);
    let traced = trace_start(start);
    return HalfOutput(traced.hit, vec4<f32>(traced.fetches, 0.0, 0.0, 0.0), guide_of(start));
}
