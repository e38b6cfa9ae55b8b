// boat_scene_ids.wgsl: the offscreen scene pass's entry point with the triangle id of each
// fragment (docs/method.md, "Exact hits"). Its module starts with `enable primitive_index;`.

@fragment
fn fs_scene(in: VertexOutput, @builtin(primitive_index) primitive: u32) -> SceneOutput {
    return scene_output(in, in.first_triangle + primitive + 1u);
}
