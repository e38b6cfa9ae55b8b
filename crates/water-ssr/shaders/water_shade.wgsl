// water_shade.wgsl: the water's colour (docs/method.md, "Shading").
//
// A full-screen pass over the pixels the surface pass covered. Blinn-Phong from the sun
// (I_S = k_S M_S I_L (n.h)^m) plus Lambert and ambient, and the reflection: the scene colour
// at the trace's hit UV weighted by its confidence, the sky cube along the reflected ray for
// the rest: confidence x SSR + (1 - confidence) x sky. The reflection is weighted by Schlick's
// Fresnel term or by the constant reflectivity. The scene colour was lit for the camera; with
// `water.hits.z` on, each hit's specular is swapped for the same term seen from the water
// point, where the reflected ray comes from (docs/method.md, "Hits seen from the water").
// With the planar fallback on, what the trace leaves uncovered (1 - its weight) shows the
// planar probe along the reflected ray where the screen cannot answer (the probe's point is
// off screen or hidden from the camera), and the sky only what both leave (docs/method.md,
// "The planar fallback"). Needs common.wgsl, fullscreen.wgsl, gerstner.wgsl and planar.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> light: Light;
@group(0) @binding(2) var<uniform> water: Water;
@group(0) @binding(3) var<uniform> probe: Probe;

@group(1) @binding(0) var surface_position: texture_2d<f32>;
@group(1) @binding(1) var surface_normal: texture_2d<f32>;
@group(1) @binding(2) var ssr_hit: texture_2d<f32>;
@group(1) @binding(3) var ssr_fetches: texture_2d<f32>;
@group(1) @binding(4) var scene_color: texture_2d<f32>;
@group(1) @binding(5) var scene_depth: depth_texture;
@group(1) @binding(6) var sky_cube: texture_cube<f32>;
@group(1) @binding(7) var linear_sampler: sampler;
// The planar probe: premultiplied colour (a: coverage) and depth; 1x1 stand-ins when off.
@group(1) @binding(8) var probe_color: texture_2d<f32>;
@group(1) @binding(9) var probe_depth: depth_texture;
// The scene's normals turned toward the camera; a 1x1 zero stand-in without them.
@group(1) @binding(10) var scene_normal: texture_2d<f32>;
// The probe's faces' NDC depth (r; 1 = none), without its edges; a 1x1 stand-in when off.
@group(1) @binding(12) var probe_surface: texture_2d<f32>;

// False in the shading of the pixels that the trace's mask leaves unmarked (no hit can have
// been written there): the hit and all it needs are then never read (passes/water/shade.rs,
// `SplitPipelines`).
override SHADE_HITS: bool = true;

// Water this close to the probe's plane (y = 0, planar.wgsl's mirror), in metres, with a
// normal this close to straight up, is flat: the planar probe is its exact mirror image.
const FLAT_WATER: f32 = 1e-4;

// Off flat water and beside the trace, the probe answers only where its filtered coverage
// is at least this, its texels covered all round the lookup: its outline is quantised to its
// texels as the mirrored eye sees it, and where it was partly covered its
// answer was wrong more often than right (measured over `compare --suite all`: 22 false hits
// against 14 right fills; docs/method.md, "The planar fallback").
const PROBE_FULL_COVERAGE: f32 = 0.999;

struct Shaded {
    color: vec3<f32>,
    // rgb: the reflected colour (SSR, then the probe under what SSR leaves) premultiplied by
    // its weight; a: the weight (0 where neither found anything).
    reflection: vec4<f32>,
    // x: visible water (not covered by the scene); y: hit distance; z: depth fetches; w: 1.
    aux: vec4<f32>,
    // Whether the probe lookup can change this colour (`probe_needed`, from the trace's
    // weight): the pixels the fallback's pass shades again with it.
    probe_wanted: bool,
};

fn schlick(f0: f32, cos_theta: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0);
}

// The scene texel under `uv` (clamped into the scene).
fn scene_texel(uv: vec2<f32>) -> vec2<i32> {
    let size = vec2<f32>(textureDimensions(scene_depth));
    return vec2<i32>(clamp(uv * size, vec2<f32>(0.0), size - 1.0));
}

// The premultiplied scene colour `color` found at `uv` by the reflected ray `r`, seen from
// the water point: the camera's specular swapped for the same term seen back along `r`
// (docs/method.md, "Hits seen from the water"). The normal is the texel's: within one
// triangle it varies slowly, and hits next to silhouettes are snapped to texel centres.
fn seen_from_water(color: vec4<f32>, uv: vec2<f32>, r: vec3<f32>) -> vec4<f32> {
    if water.hits.z < 0.5 {
        return color;
    }
    let texel = scene_texel(uv);
    let size = vec2<f32>(textureDimensions(scene_depth));
    let centre = ndc_from_uv((vec2<f32>(texel) + 0.5) / size);
    let world = camera.inv_view_proj * vec4<f32>(centre, load_depth(scene_depth, texel), 1.0);
    let to_camera = normalize(camera.eye.xyz - world.xyz / world.w);
    // Turned toward the camera; the water point sees the same side unless the back-face test
    // is off.
    let n = textureLoad(scene_normal, texel, 0).xyz;
    let toward_water = select(n, -n, dot(n, -r) < 0.0);
    let l = light.sun_dir.xyz;
    let sun = light.sun_color.rgb;
    let from_water = blinn_phong_specular(toward_water, -r, l, sun, water.hits.x, water.hits.y);
    let swap = from_water - blinn_phong_specular(n, to_camera, l, sun, water.hits.x, water.hits.y);
    return vec4<f32>(max(color.rgb + color.a * swap, vec3<f32>(0.0)), color.a);
}

// Linear view distance of the scene's surface at `texel` (the far plane where it is empty).
fn scene_distance(texel: vec2<i32>) -> f32 {
    return view_distance(camera.proj, load_depth(scene_depth, texel));
}

// Whether the camera sees the point `x` that the reflected ray `r` meets: then the trace had
// it on screen, and the probe, a single depth layer seen from elsewhere, has nothing to add
// there. Off screen, hidden behind nearer geometry, or just past an edge the camera sees from
// the side the ray does not meet, the point is the probe's to answer.
fn trace_could_see(x: vec3<f32>, r: vec3<f32>) -> bool {
    let clip = camera.view_proj * vec4<f32>(x, 1.0);
    let uv = uv_from_ndc(clip.xy / clip.w);
    if clip.w <= camera.eye.w || !inside_unit_square(uv) {
        return false;
    }
    let texel = scene_texel(uv);
    let seen = scene_distance(texel);
    // The reference's classification of misses uses the same slack.
    let tolerance = depth_slack(clip.w);
    if seen < clip.w - tolerance {
        return false;
    }
    // Where the camera sees the point itself, the trace could see it. Which side it sees is
    // left alone: the normal target's interpolated normals lean at silhouettes, and there
    // the probe's outline, a texel off, added false hits (measured, `compare --suite all`:
    // 21 of the 24 pixels the probe answered so on `top-down` wrong, all 11 on `gentle`;
    // docs/method.md, "The planar fallback").
    //
    // Where the camera sees past the point: next to an edge that the camera sees from the
    // side the ray does not (the rim of the hull's sheet, from above), the point can lie on a
    // face beyond it too steep to own a pixel: the probe's. Next to a silhouette seen from
    // the ray's side, or nothing, the trace had what there is and found the ray passing it.
    // The neighbours are searched only there, and the count is not a constant: a loop of a
    // known count is unrolled, and llvmpipe runs every pixel through unrolled code, masked.
    let searched = select(0, 9, seen > clip.w + tolerance);
    let last = vec2<i32>(textureDimensions(scene_depth)) - 1;
    for (var k = 0; k < searched; k++) {
        let at = clamp(texel + vec2<i32>(k % 3 - 1, k / 3 - 1), vec2<i32>(0), last);
        if scene_distance(at) <= clip.w + tolerance && dot(textureLoad(scene_normal, at, 0).xyz, r) >= 0.0 {
            return false;
        }
    }
    return true;
}

fn shade(texel: vec2<i32>, world: vec3<f32>) -> Shaded {
    let n = textureLoad(surface_normal, texel, 0).xyz;
    let v = normalize(camera.eye.xyz - world);
    let l = light.sun_dir.xyz;
    let body = water.color_diffuse.rgb;
    let diffuse = body * (light.ambient.rgb + light.sun_color.rgb * water.color_diffuse.a * max(dot(n, l), 0.0));
    let specular = water.specular.rgb * blinn_phong_specular(n, v, l, light.sun_color.rgb, water.specular.a, water.shininess);
    let r = reflect(-v, n);
    let sky = textureSampleLevel(sky_cube, linear_sampler, r, 0.0).rgb;

    var out: Shaded;
    var hit = vec4<f32>(0.0);
    if SHADE_HITS {
        hit = textureLoad(ssr_hit, texel, 0);
    }
    // The scene colour's alpha at the hit is part of the trace's weight, which decides
    // whether the probe lookup is wanted (`probe_needed`).
    if hit.z > 0.0 {
        // The scene colour is cleared to transparent black, so its alpha is the scene's
        // coverage at the (linearly filtered) hit: composite it over the sky.
        out.reflection = seen_from_water(textureSampleLevel(scene_color, linear_sampler, hit.xy, 0.0), hit.xy, r) * hit.z;
        out.aux.y = hit.w;
    }
    out.probe_wanted = probe_needed(world, n, r, out.reflection.a);
    // The probe fills what the trace leaves: a miss, a doubtful hit, a hit's partial coverage
    // (nothing where the trace's weight is 1, and the ray lookup does no work there).
    // PROBE_COMPILED (generated, one pipeline each way) compiles the lookup out when the
    // fallback is off: under the uniform test alone it still doubled the pass on llvmpipe.
    if PROBE_COMPILED && probe_on() {
        // On flat water the probe is the exact mirror image, each pixel's reflected ray
        // sampled where it meets the boat and shaded as seen along it; the trace only
        // resamples the screen. Elsewhere the probe is a single depth layer seen from the
        // mirrored eye, and answers only what the screen cannot.
        let flat = is_flat(world, n);
        if flat {
            out.reflection = vec4<f32>(0.0);
        }
        var p = probe_reflection(world, n, r, camera.eye.xyz, out.reflection.a < 1.0, flat);
        // With the trace on (`water.hits.w`), what it could see is its own to answer, unless
        // the probe's face is one the camera sees from behind. That test is a loop run once
        // or not at all, not an `if`: llvmpipe runs an `if`'s code for every pixel of a
        // block, and few pixels reach it (a probe answer wholly covered on a point the camera
        // sees).
        let found = world + r * p.distance;
        var doubtful = p.color.a < PROBE_FULL_COVERAGE;
        let screens = select(0, 1, !doubtful && trace_could_see(found, r));
        for (var k = 0; k < screens; k++) {
            doubtful = !probe_face_seen_from_behind(p.uv, found, r, camera.eye.xyz);
        }
        if !flat && water.hits.w > 0.5 && doubtful {
            p.color = vec4<f32>(0.0);
        }
        let share = (1.0 - out.reflection.a) * p.color.a;
        if share > out.reflection.a {
            out.aux.y = p.distance;
        }
        out.reflection += (1.0 - out.reflection.a) * p.color;
    }
    if SHADE_HITS {
        out.aux.z = textureLoad(ssr_fetches, texel, 0).x;
    }
    let reflected = out.reflection.rgb + (1.0 - out.reflection.a) * sky;
    let weight = select(water.reflectivity, schlick(water.fresnel.y, dot(n, v)), water.fresnel.x > 0.5);
    out.color = diffuse + specular + weight * reflected;
    let clip = camera.view_proj * vec4<f32>(world, 1.0);
    out.aux.x = select(0.0, 1.0, load_depth(scene_depth, texel) >= clip.z / clip.w);
    out.aux.w = 1.0;
    return out;
}

// Whether the water at `world` with normal `n` is flat: the probe is its exact mirror image.
fn is_flat(world: vec3<f32>, n: vec3<f32>) -> bool {
    return abs(world.y) < FLAT_WATER && n.y > 1.0 - FLAT_WATER;
}

// Whether the probe lookup can change the shading of the water at `world` (normal `n`,
// reflected ray `r`) whose trace left reflection weight `traced`: on flat water, where the
// probe replaces the trace, always; elsewhere where the trace leaves something to fill and
// the lookup can find something there. Everywhere else `shade` gives the same colour with
// the lookup as without it.
fn probe_needed(world: vec3<f32>, n: vec3<f32>, r: vec3<f32>, traced: f32) -> bool {
    return is_flat(world, n) || (traced < 1.0 && probe_can_answer(world, r));
}

// The water at this pixel, or nothing (discarded) where the surface pass drew none.
fn water_at(position: vec4<f32>) -> vec4<f32> {
    let surface = textureLoad(surface_position, vec2<i32>(position.xy), 0);
    if surface.w < 0.5 {
        discard;
    }
    return surface;
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let surface = water_at(position);
    return vec4<f32>(shade(vec2<i32>(position.xy), surface.xyz).color, 1.0);
}

// With the fallback on, the first shading pass also writes whether the lookup is wanted
// (r = 1) into an `R8Unorm` target; the second pass marks its mask from it (fs_mark_wanted)
// and shades the marked pixels again with the lookup (fs_main with PROBE_COMPILED). On
// llvmpipe every pixel pays for all the code of a shader, taken or not: the lookup on every
// water pixel doubled the pass. A target rather than the shader's own depth output: that
// cost a little less (docs/performance.md), but a pass writing depth from its shader cannot
// reject pixels before shading them, and the first pass is split by the trace's mask
// (passes/water/shade.rs), which needs that.
@group(2) @binding(0) var shade_wanted: texture_2d<f32>;

fn wanted_of(s: Shaded) -> vec4<f32> {
    return vec4<f32>(select(0.0, 1.0, s.probe_wanted), 0.0, 0.0, 0.0);
}

struct WantingOutput {
    @location(0) color: vec4<f32>,
    @location(1) wanted: vec4<f32>,
};

// The first pass with the fallback on: the shading without the lookup, and where it is wanted.
@fragment
fn fs_main_wanting(@builtin(position) position: vec4<f32>) -> WantingOutput {
    let surface = water_at(position);
    let s = shade(vec2<i32>(position.xy), surface.xyz);
    return WantingOutput(vec4<f32>(s.color, 1.0), wanted_of(s));
}

// Marks the second pass's mask (its pipeline writes the near plane where this does not
// discard) where the first pass wanted the lookup.
@fragment
fn fs_mark_wanted(@builtin(position) position: vec4<f32>) {
    if textureLoad(shade_wanted, vec2<i32>(position.xy), 0).r < 0.5 {
        discard;
    }
}

struct DebugOutput {
    @location(0) color: vec4<f32>,
    @location(1) reflection: vec4<f32>,
    @location(2) aux: vec4<f32>,
};

// The same shading, also writing the reflection layer and per-pixel trace data that the
// comparison with the ray-traced reference reads.
@fragment
fn fs_debug(@builtin(position) position: vec4<f32>) -> DebugOutput {
    let surface = water_at(position);
    let s = shade(vec2<i32>(position.xy), surface.xyz);
    return DebugOutput(vec4<f32>(s.color, 1.0), s.reflection, s.aux);
}

struct DebugWantingOutput {
    @location(0) color: vec4<f32>,
    @location(1) reflection: vec4<f32>,
    @location(2) aux: vec4<f32>,
    @location(3) wanted: vec4<f32>,
};

// fs_debug with the fallback on: also writes where the lookup is wanted.
@fragment
fn fs_debug_wanting(@builtin(position) position: vec4<f32>) -> DebugWantingOutput {
    let surface = water_at(position);
    let s = shade(vec2<i32>(position.xy), surface.xyz);
    return DebugWantingOutput(vec4<f32>(s.color, 1.0), s.reflection, s.aux, wanted_of(s));
}
