// overlay.wgsl: the scene over the water (docs/method.md, "Passes"). The seed draws the boat a
// third time, depth-tested against the water; its colour is already in the scene target, lit
// by the same shader from the same vertices, so this pass copies that colour wherever the
// scene's depth is nearer than the water's (both rasterised from the same transforms, so a
// pixel passes exactly where the boat's third draw passed its "less" test). The full-screen
// triangle of fullscreen.wgsl is scissored to the boat's box on screen (passes/overlay.rs).
// No depth attachment: on llvmpipe a shader's own depth output costs several times the test
// it feeds, and nothing after this pass reads the depth. Needs fullscreen.wgsl and the
// module's depth_reads (shaders.rs).

// The scene pass's colour (linear, alpha 1 where something was drawn) and depth.
@group(0) @binding(0) var scene_color: texture_2d<f32>;
@group(0) @binding(1) var scene_depth: depth_texture;
// The water's depth: the far plane where no water was drawn.
@group(0) @binding(2) var water_depth: depth_texture;

@fragment
fn fs_overlay(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(position.xy);
    if load_depth(scene_depth, texel) >= load_depth(water_depth, texel) {
        discard;
    }
    return textureLoad(scene_color, texel, 0);
}
