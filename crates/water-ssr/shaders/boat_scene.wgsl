// boat_scene.wgsl: the offscreen scene pass's entry point where the device has no
// `primitive_index`: no triangle ids, so the trace's exact hit test has nothing to test and
// keeps the thickness test (docs/method.md, "Exact hits").

@fragment
fn fs_scene(in: VertexOutput) -> SceneOutput {
    return scene_output(in, 0u);
}
