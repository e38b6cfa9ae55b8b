// water.wgsl: the seed's pass 2, the water surface lit with Blinn-Phong and reflecting
// the scene with screen-space reflections.
//
// Algorithm (report, "Screen Space Reflections" and "Binary Search Refinement"; tracing as
// in RoundedGlint585/ScreenSpaceReflection): r = reflect(v, n) in world space, moved with
// the fragment position into view space; march `max_steps` of `step_size` along r; project
// every sample to UV, rebuild the stored surface's view z from the depth target with the
// inverse projection, and call it a hit when |z(x) - d(x_s)| < bias. After the first hit a
// binary search halves the step, moving forward while the ray is in front of the surface
// and back otherwise, until |z - d| < refine_bias or `refine_steps` run out. The colour
// target is read at the hit; a miss (or SSR off) shows the sky cube map along r.
//
// Samples outside the screen read nothing (the seed's black clamp-to-border), done in code
// because WebGPU has no border address mode. Depth is read with textureLoad (nearest):
// Depth32Float is not filterable, and filtered depth would invent surfaces at silhouettes.
// Needs common.wgsl and gerstner.wgsl.

struct Ssr {
    max_steps: u32,
    refine_steps: u32,
    // bit 0: enabled; bit 1: refine.
    flags: u32,
    _pad0: u32,
    step_size: f32,
    bias: f32,
    refine_bias: f32,
    _pad1: f32,
};

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> light: Light;
@group(0) @binding(2) var<uniform> water: Water;
@group(0) @binding(3) var<uniform> ssr: Ssr;

@group(1) @binding(0) var scene_color: texture_2d<f32>;
@group(1) @binding(1) var scene_depth: texture_depth_2d;
@group(1) @binding(2) var clip_depth: texture_depth_2d;
@group(1) @binding(3) var sky_cube: texture_cube<f32>;
@group(1) @binding(4) var linear_sampler: sampler;

struct VertexOutput {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    // Undisplaced grid position: the normal is evaluated per pixel from it.
    @location(1) rest: vec2<f32>,
};

@vertex
fn vs_main(@location(0) rest: vec2<f32>) -> VertexOutput {
    let world = gerstner_position(water, rest);
    var out: VertexOutput;
    out.clip = camera.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.rest = rest;
    return out;
}

struct Trace {
    hit: bool,
    uv: vec2<f32>,
    // View-space distance from the ray origin to the hit.
    distance: f32,
    // Depth-target reads made.
    fetches: u32,
};

// Screen UV of a view-space point; w < 0 means behind the eye.
fn project(p: vec3<f32>) -> vec3<f32> {
    let clip = camera.proj * vec4<f32>(p, 1.0);
    return vec3<f32>(uv_from_ndc(clip.xy / clip.w), clip.w);
}

// View z of the scene surface seen at `uv`; far away off screen (the black border).
fn scene_z(uv: vec2<f32>) -> f32 {
    if !inside_unit_square(uv) {
        return -3.4e38;
    }
    let size = vec2<i32>(camera.viewport.xy);
    let texel = clamp(vec2<i32>(uv * camera.viewport.xy), vec2<i32>(0), size - 1);
    return view_z_from_depth(camera.inv_proj, uv, textureLoad(scene_depth, texel, 0));
}

fn trace_linear(origin: vec3<f32>, dir: vec3<f32>) -> Trace {
    var t: Trace;
    var step = dir * ssr.step_size;
    var p = origin;
    let near = camera.eye.w;
    for (var i = 0u; i < ssr.max_steps; i++) {
        p += step;
        if p.z > -near {
            return t; // behind the eye: nothing on screen can be hit any more
        }
        let uv = project(p).xy;
        if !inside_unit_square(uv) {
            continue;
        }
        t.fetches += 1u;
        if abs(p.z - scene_z(uv)) < ssr.bias {
            t.hit = true;
            break;
        }
    }
    if !t.hit {
        return t;
    }
    for (var j = 0u; j < ssr.refine_steps; j++) {
        let d = scene_z(project(p).xy);
        t.fetches += 1u;
        let diff = p.z - d;
        if abs(diff) < ssr.refine_bias {
            break;
        }
        step *= 0.5;
        // In front of the surface (nearer the eye): not there yet, go on; else step back.
        p += select(-step, step, diff > 0.0);
    }
    t.uv = project(p).xy;
    t.distance = length(p - origin);
    return t;
}

struct Shaded {
    color: vec3<f32>,
    // rgb: SSR colour premultiplied by its coverage; a: coverage (0 on a miss).
    reflection: vec4<f32>,
    // x: visible water (not covered by the boat); y: hit distance; z: depth fetches.
    aux: vec4<f32>,
};

fn shade(in: VertexOutput) -> Shaded {
    let n = gerstner_normal(water, in.rest);
    let v = normalize(camera.eye.xyz - in.world);
    let l = light.sun_dir.xyz;
    let h = normalize(l + v);
    let n_dot_l = dot(n, l);
    let body = water.color_diffuse.rgb;
    let diffuse = body * (light.ambient.rgb + light.sun_color.rgb * water.color_diffuse.a * max(n_dot_l, 0.0));
    var specular = vec3<f32>(0.0);
    if n_dot_l > 0.0 {
        specular = water.specular.a * water.specular.rgb * light.sun_color.rgb * pow(max(dot(n, h), 0.0), water.shininess);
    }

    let r = reflect(-v, n);
    let sky = textureSampleLevel(sky_cube, linear_sampler, r, 0.0).rgb;
    var out: Shaded;
    if (ssr.flags & 1u) != 0u {
        let origin = (camera.view * vec4<f32>(in.world, 1.0)).xyz;
        let dir = normalize((camera.view * vec4<f32>(r, 0.0)).xyz);
        let t = trace_linear(origin, dir);
        if t.hit {
            // The colour target is cleared to transparent black, so its alpha is the boat's
            // coverage at the (linearly filtered) hit: composite it over the sky.
            out.reflection = textureSampleLevel(scene_color, linear_sampler, t.uv, 0.0);
            out.aux.y = t.distance;
        }
        out.aux.z = f32(t.fetches);
    }
    let reflected = out.reflection.rgb + (1.0 - out.reflection.a) * sky;
    out.color = diffuse + specular + water.reflectivity * reflected;
    let own = textureLoad(scene_depth, vec2<i32>(in.clip.xy), 0);
    out.aux.x = select(0.0, 1.0, own >= in.clip.z);
    out.aux.w = 1.0;
    return out;
}

// Water behind the clip depth lies inside a hull: not drawn.
fn clipped(in: VertexOutput) -> bool {
    // Clamped so that a 1x1 far-depth texture means "no clipping".
    let last = vec2<i32>(textureDimensions(clip_depth)) - 1;
    return in.clip.z > textureLoad(clip_depth, min(vec2<i32>(in.clip.xy), last), 0);
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    if clipped(in) {
        discard;
    }
    return vec4<f32>(shade(in).color, 1.0);
}

struct DebugOutput {
    @location(0) color: vec4<f32>,
    @location(1) reflection: vec4<f32>,
    @location(2) aux: vec4<f32>,
};

// The same shading, also writing the reflection layer and per-pixel trace data that the
// comparison with the ray-traced reference reads.
@fragment
fn fs_debug(in: VertexOutput) -> DebugOutput {
    if clipped(in) {
        discard;
    }
    let s = shade(in);
    return DebugOutput(vec4<f32>(s.color, 1.0), s.reflection, s.aux);
}
