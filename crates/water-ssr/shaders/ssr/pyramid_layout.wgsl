// ssr/pyramid_layout.wgsl: where each level of the depth pyramid lies in its buffer
// (mirrored by `PyramidLayoutUniform` in passes/ssr/pyramid.rs).
//
// The pyramid is a storage buffer rather than a mipmapped texture: every level is a plain
// row-major array of NDC depths, read with exact integer addressing on any backend.

struct PyramidLayout {
    // Number of levels.
    count: u32,
    // Offset of the occupied bounds after the levels: the UV rectangle (min x, min y, max x,
    // max y) of every texel nearer than the far plane; min > max when there is none.
    bounds: u32,
    _pad1: u32,
    _pad2: u32,
    // The occupied bounds, copied here after each build: a uniform read where the storage
    // buffer's would be one per pixel.
    occupied: vec4<f32>,
    // Per level: x = offset of its first texel, y = width, z = height, w unused.
    levels: array<vec4<u32>, MAX_PYRAMID_LEVELS>,
};
