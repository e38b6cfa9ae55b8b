// water_shade.wgsl: the water's colour (docs/method.md, "Shading").
//
// A full-screen pass over the pixels the surface pass covered. Blinn-Phong from the sun
// (I_S = k_S M_S I_L (n.h)^m) plus Lambert and ambient, and the reflection: the scene colour
// at the trace's hit UV weighted by its confidence, the sky cube along the reflected ray for
// the rest: confidence x SSR + (1 - confidence) x sky. The reflection is weighted by Schlick's
// Fresnel term or by the constant reflectivity. With the planar fallback on, what the trace
// leaves uncovered (1 - its weight) shows the planar probe along the reflected ray, and the
// sky only what both leave (docs/method.md, "The planar fallback"). Needs common.wgsl,
// fullscreen.wgsl, gerstner.wgsl and planar.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> light: Light;
@group(0) @binding(2) var<uniform> water: Water;
@group(0) @binding(3) var<uniform> probe: Probe;

@group(1) @binding(0) var surface_position: texture_2d<f32>;
@group(1) @binding(1) var surface_normal: texture_2d<f32>;
@group(1) @binding(2) var ssr_hit: texture_2d<f32>;
@group(1) @binding(3) var ssr_fetches: texture_2d<f32>;
@group(1) @binding(4) var scene_color: texture_2d<f32>;
@group(1) @binding(5) var scene_depth: texture_depth_2d;
@group(1) @binding(6) var sky_cube: texture_cube<f32>;
@group(1) @binding(7) var linear_sampler: sampler;
// The planar probe: premultiplied colour (a: coverage) and depth; 1x1 stand-ins when off.
@group(1) @binding(8) var probe_color: texture_2d<f32>;
@group(1) @binding(9) var probe_depth: texture_depth_2d;

// The trace's hit and the probe's are the same point when their distances along the ray
// differ by less than x metres plus y times the distance.
const PROBE_SAME_POINT: vec2<f32> = vec2<f32>(0.1, 0.05);

struct Shaded {
    color: vec3<f32>,
    // rgb: the reflected colour (SSR, then the probe under what SSR leaves) premultiplied by
    // its weight; a: the weight (0 where neither found anything).
    reflection: vec4<f32>,
    // x: visible water (not covered by the scene); y: hit distance; z: depth fetches; w: 1.
    aux: vec4<f32>,
};

fn schlick(f0: f32, cos_theta: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0);
}

fn shade(texel: vec2<i32>, world: vec3<f32>) -> Shaded {
    let n = textureLoad(surface_normal, texel, 0).xyz;
    let v = normalize(camera.eye.xyz - world);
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
    let hit = textureLoad(ssr_hit, texel, 0);
    if hit.z > 0.0 {
        // The scene colour is cleared to transparent black, so its alpha is the scene's
        // coverage at the (linearly filtered) hit: composite it over the sky.
        out.reflection = textureSampleLevel(scene_color, linear_sampler, hit.xy, 0.0) * hit.z;
        out.aux.y = hit.w;
    }
    // The probe fills what the trace leaves: a miss, a doubtful hit, a hit's partial coverage
    // (nothing where the trace's weight is 1). The test is on the uniform alone: with a
    // per-pixel condition around the lookup's loop, llvmpipe (LLVM 15) crashed compiling or
    // running the shader. PROBE_COMPILED (generated, one pipeline each way) compiles the
    // lookup out when the fallback is off: under the uniform test alone it still doubled the
    // pass on llvmpipe.
    if PROBE_COMPILED && probe_on() {
        let p = probe_reflection(world, n, r, camera.eye.xyz);
        // Where both find the same point, the probe's colour is the right one: it was shaded
        // seen from the mirrored eye, where the reflected rays come from, while the scene
        // colour the trace reads was shaded for the camera (the specular differs).
        if out.reflection.a > 0.0 && p.color.a > 0.0 && abs(p.distance - hit.w) < PROBE_SAME_POINT.x + PROBE_SAME_POINT.y * hit.w {
            out.reflection = p.color * hit.z;
        }
        let share = (1.0 - out.reflection.a) * p.color.a;
        if share > out.reflection.a {
            out.aux.y = p.distance;
        }
        out.reflection += (1.0 - out.reflection.a) * p.color;
    }
    out.aux.z = textureLoad(ssr_fetches, texel, 0).x;
    let reflected = out.reflection.rgb + (1.0 - out.reflection.a) * sky;
    let weight = select(water.reflectivity, schlick(water.fresnel.y, dot(n, v)), water.fresnel.x > 0.5);
    out.color = diffuse + specular + weight * reflected;
    let clip = camera.view_proj * vec4<f32>(world, 1.0);
    out.aux.x = select(0.0, 1.0, textureLoad(scene_depth, texel, 0) >= clip.z / clip.w);
    out.aux.w = 1.0;
    return out;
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
