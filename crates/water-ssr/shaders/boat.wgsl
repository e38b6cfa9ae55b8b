// boat.wgsl: the opaque boat, drawn into the offscreen scene target (with its normals), whose
// colour the overlay then copies over the water (overlay.wgsl; docs/method.md, "Passes").
// Blinn-Phong (report, "Background": I_S = k_S M_S I_L (n.h)^m) plus Lambert and ambient,
// two-sided because the open hull is seen from both sides. `vs_clip` draws the hull's
// opening into the water-clip depth so that no water is drawn inside the boat.
// Albedo is the vertex colour (glTF's base-colour factor x COLOR_0, baked at load) times the
// part's base-colour texture (group 1; a white texel for untextured parts).
// Needs common.wgsl.

struct Boat {
    model: mat4x4<f32>,
    normal_model: mat4x4<f32>,
    // Applied after `model`, before projection: identity, or a reflection about the water
    // plane for the planar-mirror ground truth. Lighting uses the unreflected point.
    mirror: mat4x4<f32>,
    lighting_eye: vec4<f32>,
    // x: k_S, y: shininess m, z: 1 when drawing a mirror image, w: the mirror plane height.
    material: vec4<f32>,
};

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> light: Light;
@group(0) @binding(2) var<uniform> boat: Boat;
// The part being drawn: sRGB texture with mips, sampled trilinearly with the part's wrap modes.
@group(1) @binding(0) var base_color_texture: texture_2d<f32>;
@group(1) @binding(1) var base_color_sampler: sampler;

struct VertexInput {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
};

struct VertexOutput {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
    // The draw's first triangle in the mesh's index buffer (its first instance, see
    // BoatPass): primitive_index counts from zero in each draw.
    @location(4) @interpolate(flat) first_triangle: u32,
};

@vertex
fn vs_main(in: VertexInput, @builtin(instance_index) first_triangle: u32) -> VertexOutput {
    let world = boat.model * vec4<f32>(in.position, 1.0);
    var out: VertexOutput;
    out.clip = camera.view_proj * (boat.mirror * world);
    out.world = world.xyz;
    out.normal = (boat.normal_model * vec4<f32>(in.normal, 0.0)).xyz;
    out.color = in.color;
    out.uv = in.uv;
    out.first_triangle = first_triangle;
    return out;
}

// The shading normal turned toward the eye: the open hull is seen from both sides.
fn facing_normal(in: VertexOutput) -> vec3<f32> {
    let v = normalize(boat.lighting_eye.xyz - in.world);
    let n = normalize(in.normal);
    return select(n, -n, dot(n, v) < 0.0);
}

fn lit(in: VertexOutput) -> vec4<f32> {
    // Sampled before the discard below: implicit-derivative sampling needs uniform control flow.
    let albedo = in.color * textureSample(base_color_texture, base_color_sampler, in.uv).rgb;
    // A mirror image shows only what lies above its cut (`material.w`: the mirror plane, or the
    // lowest the water reaches for the planar probe): what no water point can see has no
    // reflection.
    if boat.material.z > 0.5 && in.world.y < boat.material.w {
        discard;
    }
    let v = normalize(boat.lighting_eye.xyz - in.world);
    let n = facing_normal(in);
    let l = light.sun_dir.xyz;
    let diffuse = albedo * (light.ambient.rgb + light.sun_color.rgb * max(dot(n, l), 0.0));
    return vec4<f32>(diffuse + blinn_phong_specular(n, v, l, light.sun_color.rgb, boat.material.x, boat.material.y), 1.0);
}

struct SceneOutput {
    @location(0) color: vec4<f32>,
    // xyz: world-space normal facing the camera, for the trace's back-face test.
    @location(1) normal: vec4<f32>,
    // 1 + the mesh triangle drawn here, for the trace's exact hit test; 0 = unknown.
    @location(2) triangle: u32,
};

// The offscreen scene pass: colour, the normal the camera sees and the triangle
// (`fs_scene` is boat_scene.wgsl's or boat_scene_ids.wgsl's, by device feature).
fn scene_output(in: VertexOutput, triangle: u32) -> SceneOutput {
    return SceneOutput(lit(in), vec4<f32>(facing_normal(in), 1.0), triangle);
}

@vertex
fn vs_clip(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return camera.view_proj * (boat.model * vec4<f32>(position, 1.0));
}
