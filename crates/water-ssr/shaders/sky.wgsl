// sky.wgsl: the skybox behind everything, a full-screen triangle sampling the baked cube
// map along each pixel's view ray (the seed's environment map). It lies on the far plane and
// is drawn after the water, depth-tested against the water's depth, so that it shades only
// the pixels without water (docs/method.md, "Passes"). Needs common.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var sky_cube: texture_cube<f32>;
@group(0) @binding(2) var sky_sampler: sampler;

struct VertexOutput {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOutput {
    let ndc = vec2<f32>(f32((index << 1u) & 2u) * 2.0 - 1.0, f32(index & 2u) * 2.0 - 1.0);
    var out: VertexOutput;
    out.clip = vec4<f32>(ndc, 1.0, 1.0);
    out.ndc = ndc;
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    let near = camera.inv_view_proj * vec4<f32>(in.ndc, 0.0, 1.0);
    let dir = normalize(near.xyz / near.w - camera.eye.xyz);
    return vec4<f32>(textureSampleLevel(sky_cube, sky_sampler, dir, 0.0).rgb, 1.0);
}
