// ssr/pyramid.wgsl: the min-depth pyramid (Hi-Z) of the scene depth, for any size
// (docs/method.md, "The depth pyramid").
//
// Level 0 is a copy of the depth target; each next level is half the size, rounded down.
// A texel of level k covers the UV rectangle [x, x + 1) / size_k, and the trace looks cells
// up by UV, so each texel takes the min over every texel of the level below whose rectangle
// overlaps its own: 2x2 for even sizes, up to 3x3 along odd edges, where the halved size no
// longer divides evenly. So a texel is never behind any depth under its rectangle, which is
// what lets the trace skip a whole cell that the ray is in front of. One dispatch a level
// (level 1 and the copy into level 0 in one, `copy_reduce`, where there is a level 1), then
// one workgroup finds the occupied bounds: the UV rectangle of the texels of level
// BOUNDS_LEVEL nearer than the far plane, so that Hi-Z can skip a ray whose screen path
// misses everything drawn. Needs ssr/pyramid_layout.wgsl.

@group(0) @binding(0) var depth_in: depth_texture;
@group(0) @binding(1) var<storage, read_write> pyramid: array<f32>;
@group(0) @binding(2) var<uniform> pyramid_layout: PyramidLayout;
// The level this dispatch writes.
@group(0) @binding(3) var<uniform> target_level: vec4<u32>;

fn texel_index(level: vec4<u32>, x: u32, y: u32) -> u32 {
    return level.x + y * level.y + x;
}

@compute @workgroup_size(8, 8)
fn copy_level0(@builtin(global_invocation_id) id: vec3<u32>) {
    let level = pyramid_layout.levels[0];
    if id.x >= level.y || id.y >= level.z {
        return;
    }
    pyramid[texel_index(level, id.x, id.y)] = load_depth(depth_in, vec2<i32>(id.xy));
}

// The texels [first, last] of a finer axis of `n` texels that overlap texel `x` of a
// coarser axis of `m` texels.
fn footprint(x: u32, n: u32, m: u32) -> vec2<u32> {
    let first = (x * n) / m;
    let last = ((x + 1u) * n + m - 1u) / m - 1u;
    return vec2<u32>(first, min(last, n - 1u));
}

// The end (exclusive) of the finer texels that coarser texel `x` owns: [first, end) over
// every x partitions the finer axis, where the footprints overlap along odd edges.
fn owned_end(x: u32, n: u32, m: u32) -> u32 {
    return ((x + 1u) * n) / m;
}

// Level 1 from the depth itself, writing level 0 on the way: each invocation copies the
// depth texels it owns and takes the min over its whole footprint. One pass over the depth
// instead of a copy and a reduction that reads the copy back (the copy alone was a dispatch
// of one invocation a pixel).
@compute @workgroup_size(8, 8)
fn copy_reduce(@builtin(global_invocation_id) id: vec3<u32>) {
    let coarser = pyramid_layout.levels[1];
    let finer = pyramid_layout.levels[0];
    if id.x >= coarser.y || id.y >= coarser.z {
        return;
    }
    let fx = footprint(id.x, finer.y, coarser.y);
    let fy = footprint(id.y, finer.z, coarser.z);
    let owned = vec2<u32>(owned_end(id.x, finer.y, coarser.y), owned_end(id.y, finer.z, coarser.z));
    var nearest = 1.0;
    for (var y = fy.x; y <= fy.y; y++) {
        for (var x = fx.x; x <= fx.y; x++) {
            let depth = load_depth(depth_in, vec2<i32>(vec2<u32>(x, y)));
            nearest = min(nearest, depth);
            if x < owned.x && y < owned.y {
                pyramid[texel_index(finer, x, y)] = depth;
            }
        }
    }
    pyramid[texel_index(coarser, id.x, id.y)] = nearest;
}

@compute @workgroup_size(8, 8)
fn reduce(@builtin(global_invocation_id) id: vec3<u32>) {
    let coarser = pyramid_layout.levels[target_level.x];
    let finer = pyramid_layout.levels[target_level.x - 1u];
    if id.x >= coarser.y || id.y >= coarser.z {
        return;
    }
    let fx = footprint(id.x, finer.y, coarser.y);
    let fy = footprint(id.y, finer.z, coarser.z);
    var nearest = 1.0;
    for (var y = fy.x; y <= fy.y; y++) {
        for (var x = fx.x; x <= fx.y; x++) {
            nearest = min(nearest, pyramid[texel_index(finer, x, y)]);
        }
    }
    pyramid[texel_index(coarser, id.x, id.y)] = nearest;
}

// Texels of the bounds level each invocation scans in turn.
const BOUNDS_THREADS: u32 = 256u;
const NONE: u32 = 0xffffffffu;

// Occupied texel coordinates: min x, min y, then max x, max y (as NONE - max, so that all
// four reduce by atomicMin).
var<workgroup> extent: array<atomic<u32>, 4>;

@compute @workgroup_size(256)
fn bounds(@builtin(local_invocation_index) i: u32) {
    if i < 4u {
        atomicStore(&extent[i], NONE);
    }
    workgroupBarrier();
    let level = pyramid_layout.levels[min(BOUNDS_LEVEL, pyramid_layout.count - 1u)];
    var lo = vec2<u32>(NONE);
    var hi = vec2<u32>(0u);
    var any_drawn = false;
    for (var k = i; k < level.y * level.z; k += BOUNDS_THREADS) {
        if pyramid[level.x + k] < 1.0 {
            let xy = vec2<u32>(k % level.y, k / level.y);
            lo = min(lo, xy);
            hi = max(hi, xy);
            any_drawn = true;
        }
    }
    if any_drawn {
        atomicMin(&extent[0], lo.x);
        atomicMin(&extent[1], lo.y);
        atomicMin(&extent[2], NONE - hi.x);
        atomicMin(&extent[3], NONE - hi.y);
    }
    workgroupBarrier();
    if i == 0u {
        let b = pyramid_layout.bounds;
        let first = vec2<u32>(atomicLoad(&extent[0]), atomicLoad(&extent[1]));
        if first.x == NONE {
            pyramid[b] = 1.0;
            pyramid[b + 1u] = 1.0;
            pyramid[b + 2u] = 0.0;
            pyramid[b + 3u] = 0.0;
            return;
        }
        let last = vec2<u32>(NONE - atomicLoad(&extent[2]), NONE - atomicLoad(&extent[3]));
        let size = vec2<f32>(f32(level.y), f32(level.z));
        let lo_uv = vec2<f32>(first) / size;
        let hi_uv = (vec2<f32>(last) + 1.0) / size;
        pyramid[b] = lo_uv.x;
        pyramid[b + 1u] = lo_uv.y;
        pyramid[b + 2u] = hi_uv.x;
        pyramid[b + 3u] = hi_uv.y;
    }
}
