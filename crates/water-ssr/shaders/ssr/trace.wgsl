// ssr/trace.wgsl: the trace pass's entry points (docs/method.md, "Hit validation").
//
// One fragment per pixel of the full-resolution targets, or per texel of the half-resolution
// ones (2x2 pixels), where the block's first pixel of visible water is traced for all four. On visible water it builds the reflected ray from the water's
// stored position and normal, runs the method's `trace_ray`, and validates the hit: off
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
    if has_flag(SSR_REJECT_BACKGROUND) && textureLoad(scene_depth, texel, 0) >= 1.0 {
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
    return select(vec4<f32>(0.0), surface, clip.z / clip.w <= textureLoad(scene_depth, texel, 0));
}

// What the trace writes for one texel of its target.
struct Traced {
    // xy: hit UV; z: confidence (0 = miss); w: distance to the hit in metres.
    hit: vec4<f32>,
    // Depth (or pyramid) fetches made.
    fetches: f32,
    // The traced pixel's water normal (xyz) and view depth (w; 0 = none), which
    // ssr/upsample.wgsl compares each full-resolution pixel against.
    guide: vec4<f32>,
};

// Traces target texel `out_texel`: one pixel at `scale` 1, the first water pixel of its 2x2
// block at `scale` 2.
fn trace_texel(out_texel: vec2<i32>, scale: i32) -> Traced {
    let size = vec2<i32>(screen_size());
    var texel = out_texel * scale;
    var surface = vec4<f32>(0.0);
    for (var k = 0; k < scale * scale && surface.w < 0.5; k++) {
        let candidate = out_texel * scale + vec2<i32>(k % scale, k / scale);
        if all(candidate < size) {
            surface = visible_water(candidate);
            texel = candidate;
        }
    }
    var out = Traced(vec4<f32>(0.0), 0.0, vec4<f32>(0.0));
    if surface.w < 0.5 {
        return out;
    }
    let world = surface.xyz;
    let n = textureLoad(surface_normal, texel, 0).xyz;
    let origin = (camera.view * vec4<f32>(world, 1.0)).xyz;
    out.guide = vec4<f32>(n, -origin.z);
    if has_flag(SSR_ENABLED) {
        let r = reflect(normalize(world - camera.eye.xyz), n);
        let dir = normalize((camera.view * vec4<f32>(r, 0.0)).xyz);
        let hit = trace_ray(origin, dir, texel);
        out.fetches = f32(hit.fetches);
        if hit.found {
            let c = confidence(hit, dir, r);
            if c > 0.0 {
                out.hit = vec4<f32>(hit.uv, c, hit.distance);
            }
        }
    }
    return out;
}

// A full-screen fragment pass rather than a compute dispatch: the work per pixel is the same,
// and llvmpipe runs compute invocations at several times a fragment's fixed cost.
struct FullOutput {
    @location(0) hit: vec4<f32>,
    @location(1) fetches: vec4<f32>,
};

@fragment
fn fs_trace_full(@builtin(position) position: vec4<f32>) -> FullOutput {
    let traced = trace_texel(vec2<i32>(position.xy), 1);
    return FullOutput(traced.hit, vec4<f32>(traced.fetches, 0.0, 0.0, 0.0));
}

struct HalfOutput {
    @location(0) hit: vec4<f32>,
    @location(1) fetches: vec4<f32>,
    @location(2) guide: vec4<f32>,
};

@fragment
fn fs_trace_half(@builtin(position) position: vec4<f32>) -> HalfOutput {
    let traced = trace_texel(vec2<i32>(position.xy), 2);
    return HalfOutput(traced.hit, vec4<f32>(traced.fetches, 0.0, 0.0, 0.0), traced.guide);
}
