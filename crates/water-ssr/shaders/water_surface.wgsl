// water_surface.wgsl: the water's geometry (docs/method.md, "The water surface pass").
//
// The mesh (water_mesh.wgsl, each vertex built from its index) is displaced by the Gerstner
// sum in the vertex shader, less the waves too short for the vertex's cell; the fragment
// shader writes the world position and the undisplaced position, from which water_normal.wgsl
// then evaluates the analytic normal of every wave per pixel (so short waves stay in the
// normal, Bruneton et al. 2010). Water behind the clip depth lies inside a hull and is not
// drawn. Needs common.wgsl, gerstner.wgsl and water_mesh.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> water: Water;
@group(0) @binding(2) var clip_depth: depth_texture;
@group(0) @binding(3) var<uniform> mesh: Mesh;

struct VertexOutput {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    // Undisplaced grid position: the normal is evaluated per pixel from it.
    @location(1) rest: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOutput {
    let vertex = mesh_vertex(mesh, index);
    let rest = vertex.rest;
    let world = gerstner_position(rest, vertex.cell);
    var out: VertexOutput;
    out.clip = camera.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.rest = rest;
    return out;
}

struct SurfaceOutput {
    // xyz: world position; w: 1 (water).
    @location(0) position: vec4<f32>,
    // xy: the undisplaced grid position (world x, z), water_normal.wgsl's input.
    @location(1) rest: vec2<f32>,
};

@fragment
fn fs_main(in: VertexOutput) -> SurfaceOutput {
    // Clamped so that a 1x1 far-depth texture means "no clipping".
    let last = vec2<i32>(textureDimensions(clip_depth)) - 1;
    if in.clip.z > load_depth(clip_depth, min(vec2<i32>(in.clip.xy), last)) {
        discard;
    }
    return SurfaceOutput(vec4<f32>(in.world, 1.0), in.rest);
}
