// gerstner.wgsl: a sum of Gerstner waves (Tessendorf 2001; GPU Gems 1, ch. 1, eq. 9) and
// its exact normal, the cross product of the analytic partial derivatives. `waves.rs` is
// the same formula on the CPU; keep the two identical.
//
// The functions read the including module's `water` uniform directly. Passed by value, the
// 320-byte struct is copied into every invocation and its waves indexed from that private
// copy, which on llvmpipe made the per-pixel normal cost 5x the rest of the surface pass.
//
// They sum `WAVE_COUNT` waves, an override constant that the surface pass sets to the live
// count (one pipeline per count, `passes/water/surface.rs`): with a constant trip count the
// loops unroll and every wave is read at a constant index, which took the surface pass from
// 54-59 to 39-43 ms at 1280x720 on llvmpipe (the default four waves). The default, MAX_WAVES,
// serves the modules that share the struct without calling these functions; it would also be
// right for any count (the waves past the live ones are zero and add nothing), only slower.
override WAVE_COUNT: u32 = MAX_WAVES;

struct Wave {
    // x, y: unit direction in XZ; z: amplitude A; w: wave number k.
    dir_amp_k: vec4<f32>,
    // x: angular frequency; y: steepness factor Q.
    omega_q: vec4<f32>,
};

struct Water {
    waves: array<Wave, MAX_WAVES>,
    // The live count (the passes sum WAVE_COUNT waves).
    wave_count: u32,
    time: f32,
    reflectivity: f32,
    shininess: f32,
    // x: 1 for Schlick's Fresnel, else the constant reflectivity; y: F0.
    fresnel: vec4<f32>,
    // rgb: body colour; a: diffuse k_d.
    color_diffuse: vec4<f32>,
    // rgb: specular colour M_S; a: k_S.
    specular: vec4<f32>,
    // x, y: the scene's Blinn-Phong k_S and m; z: 1 to see hits from the water point; w: 1
    // when the trace runs.
    hits: vec4<f32>,
};

// The share of a wave of wave number k kept in the displacement of a mesh whose cells are
// `cell` metres wide: waves shorter than two cells fade out (waves.rs, `fade`).
fn wave_fade(k: f32, cell: f32) -> f32 {
    // The zero waves past the live ones (k = 0) fade to nothing rather than divide by zero.
    let wavelength = 6.2831855 / max(k, 1e-6);
    let x = clamp((wavelength - 2.0 * cell) / (2.0 * cell + 1e-6), 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
}

fn gerstner_position(xz: vec2<f32>, cell: f32) -> vec3<f32> {
    var p = vec3<f32>(xz.x, 0.0, xz.y);
    for (var i = 0u; i < WAVE_COUNT; i++) {
        let w = water.waves[i];
        let theta = w.dir_amp_k.w * dot(w.dir_amp_k.xy, xz) - w.omega_q.x * water.time;
        let c = cos(theta);
        let a = w.dir_amp_k.z * wave_fade(w.dir_amp_k.w, cell);
        p.x += w.omega_q.y * a * w.dir_amp_k.x * c;
        p.y += a * sin(theta);
        p.z += w.omega_q.y * a * w.dir_amp_k.y * c;
    }
    return p;
}

fn gerstner_normal(xz: vec2<f32>) -> vec3<f32> {
    var dx = vec3<f32>(1.0, 0.0, 0.0);
    var dz = vec3<f32>(0.0, 0.0, 1.0);
    for (var i = 0u; i < WAVE_COUNT; i++) {
        let w = water.waves[i];
        let d = w.dir_amp_k.xy;
        let theta = w.dir_amp_k.w * dot(d, xz) - w.omega_q.x * water.time;
        let s = sin(theta);
        let c = cos(theta);
        let wa = w.dir_amp_k.w * w.dir_amp_k.z;
        let qs = w.omega_q.y * wa * s;
        dx += vec3<f32>(-qs * d.x * d.x, wa * d.x * c, -qs * d.x * d.y);
        dz += vec3<f32>(-qs * d.x * d.y, wa * d.y * c, -qs * d.y * d.y);
    }
    return normalize(cross(dz, dx));
}
