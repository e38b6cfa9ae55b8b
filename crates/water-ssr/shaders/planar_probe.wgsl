// planar_probe.wgsl: the planar reflection probe's pass (docs/method.md, "The planar
// fallback"). The boat is drawn by boat.wgsl's `vs_main` with its mirror matrix (the
// reflection about y = 0) and the probe's camera (the view's eye and axes, a frustum widened
// past the screen), and shaded by the boat's own `lit`: lit at the real point, the specular
// seen from the mirrored eye, the part under the water plane discarded (the clip at the
// plane). Its region is cleared to transparent black first (planar_probe_clear.wgsl), so
// alpha is coverage. Each face also writes its depth to the surface target; then the boat's
// edges are drawn as lines into the depth alone (`fs_probe_edges`). Needs common.wgsl and
// boat.wgsl.

struct ProbeOutput {
    @location(0) color: vec4<f32>,
    // The face's NDC depth, the depth attachment's value before the edges are drawn.
    @location(1) surface: f32,
};

@fragment
fn fs_probe(in: VertexOutput) -> ProbeOutput {
    return ProbeOutput(lit(in), in.clip.z);
}

// A face seen edge-on from the mirrored eye, thinner than a texel, covers no texel centre
// and so leaves no trace as a triangle: the ray lookup went through it to what lies behind
// (the hull's side in front of the cabin on `partly-off-screen`: the answer 0.7 m too far).
// As lines, the boat's sharp edges own every texel they cross, and the depth test keeps
// them where they lie in front of the face drawn there; the lookup then meets the edge,
// finds the face shown behind it, and answers nothing (planar.wgsl, `probe_edge_in_front`).
// The colour targets are left alone: the texel's colour is still the face's.
@fragment
fn fs_probe_edges(in: VertexOutput) -> ProbeOutput {
    // The same cut as `lit`'s.
    if boat.material.z > 0.5 && in.world.y < boat.material.w {
        discard;
    }
    return ProbeOutput(vec4<f32>(0.0), 0.0);
}
