// planar_probe.wgsl: the planar reflection probe's pass (docs/method.md, "The planar
// fallback"). The boat is drawn by boat.wgsl's `vs_main` with its mirror matrix (the
// reflection about y = 0) and the probe's camera (the view's eye and axes, a frustum widened
// past the screen), and shaded by the boat's own `lit`: lit at the real point, the specular
// seen from the mirrored eye, the part under the water plane discarded (the clip at the
// plane). Its region is cleared to transparent black first (planar_probe_clear.wgsl), so
// alpha is coverage. Needs common.wgsl and boat.wgsl.

@fragment
fn fs_probe(in: VertexOutput) -> @location(0) vec4<f32> {
    return lit(in);
}
