// ssr/trace.wgsl: the trace pass's entry point (docs/method.md, "Hit validation").
//
// One invocation per pixel, or per 2x2 pixels at half resolution, where the block's first
// pixel of visible water is traced for all four. On visible water it builds the reflected ray from the water's
// stored position and normal, runs the method's `trace_ray`, and validates the hit: off
// screen, background and back-face hits are refused; the rest are weighed by the thickness
// confidence `(1 - smoothstep(0, thickness, gap))^2` and by the screen-edge, distance and
// toward-camera fades. Each test follows its flag, so the seed's behaviour is one setting
// away. Needs common.wgsl, ssr/common.wgsl and one method file.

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

@compute @workgroup_size(8, 8)
fn trace_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(screen_size());
    let scale = ssr.trace_scale;
    if any(id.xy * scale >= size) {
        return;
    }
    let out_texel = vec2<i32>(id.xy);
    // The pixel this invocation traces: at half resolution, the block's first water pixel.
    var texel = out_texel * i32(scale);
    var surface = vec4<f32>(0.0);
    for (var k = 0u; k < scale * scale && surface.w < 0.5; k++) {
        let candidate = out_texel * i32(scale) + vec2<i32>(i32(k % scale), i32(k / scale));
        if all(vec2<u32>(candidate) < size) {
            surface = visible_water(candidate);
            texel = candidate;
        }
    }
    let water = surface.w > 0.5;
    var result = vec4<f32>(0.0);
    var fetches = 0u;
    var guide = vec4<f32>(0.0);
    if water {
        let world = surface.xyz;
        let n = textureLoad(surface_normal, texel, 0).xyz;
        let origin = (camera.view * vec4<f32>(world, 1.0)).xyz;
        guide = vec4<f32>(n, -origin.z);
        if has_flag(SSR_ENABLED) {
            let r = reflect(normalize(world - camera.eye.xyz), n);
            let dir = normalize((camera.view * vec4<f32>(r, 0.0)).xyz);
            let hit = trace_ray(origin, dir, texel);
            fetches = hit.fetches;
            if hit.found {
                let c = confidence(hit, dir, r);
                if c > 0.0 {
                    result = vec4<f32>(hit.uv, c, hit.distance);
                }
            }
        }
    }
    textureStore(hit_out, out_texel, result);
    textureStore(fetch_out, out_texel, vec4<f32>(f32(fetches), 0.0, 0.0, 0.0));
    if scale > 1u {
        textureStore(guide_out, out_texel, guide);
    }
}
