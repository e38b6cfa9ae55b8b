// planar_probe_clear.wgsl: clears the planar probe's region (docs/method.md, "The planar
// fallback"): the full-screen triangle of fullscreen.wgsl, scissored to the texels that the
// mirrored boat's box covers, writes transparent black, the far surface depth (1) and the far
// plane there. Clearing the whole probe cost more than drawing the boat into it (7 of 9.5 ms
// at 1280x720 on llvmpipe), and the lookup reads nothing outside the region (planar.wgsl,
// `probe_in_region`).

struct Cleared {
    @location(0) color: vec4<f32>,
    @location(1) surface: f32,
};

@fragment
fn fs_clear() -> Cleared {
    return Cleared(vec4<f32>(0.0), 1.0);
}
