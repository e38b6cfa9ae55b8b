// water_normal.wgsl: the water's per-pixel analytic normal, deferred from the surface pass's
// geometry (docs/method.md, "The water surface pass").
//
// The geometry writes each water pixel's undisplaced grid position; this full-screen pass,
// tested against the water's depth, evaluates there the exact normal of every wave
// (gerstner.wgsl), the same function of the same interpolated position as before. Deferred
// because llvmpipe shades a triangle over every 4x4 block it touches: the projected grid's
// triangles of about 18 pixels made each pixel's normal cost about four evaluations in the
// geometry's fragment shader, one here. Needs fullscreen.wgsl and gerstner.wgsl.

@group(0) @binding(0) var<uniform> water: Water;
// The undisplaced grid position (world x, z) of the water drawn at each pixel.
@group(0) @binding(1) var surface_rest: texture_2d<f32>;

@fragment
fn fs_normal(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let rest = textureLoad(surface_rest, vec2<i32>(position.xy), 0).xy;
    return vec4<f32>(gerstner_normal(rest), 0.0);
}
