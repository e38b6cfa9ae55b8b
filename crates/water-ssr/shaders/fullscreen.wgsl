// fullscreen.wgsl: the vertex stage of every full-screen pass: one triangle covering the
// screen, (-1,-1), (3,-1), (-1,3), drawn from the vertex index with no vertex buffer. It lies
// on the far plane, so that a pass tested against the water's depth ("greater") shades only
// the pixels where water was drawn; passes without a depth attachment shade them all.
// Pipelines that mark a mask for such a pass put it on the near plane instead (passes/mod.rs,
// `Coverage::Marks`).

override FULLSCREEN_DEPTH: f32 = 1.0;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let ndc = vec2<f32>(f32((index << 1u) & 2u) * 2.0 - 1.0, f32(index & 2u) * 2.0 - 1.0);
    return vec4<f32>(ndc, FULLSCREEN_DEPTH, 1.0);
}
