// water_mesh.wgsl: the water mesh's vertices built from the vertex index (docs/method.md,
// "The water mesh"): the projected grid (Johanson 2004) or the fixed grid. The same formulas,
// in the same order, as scene/water_mesh.rs and scene/water_grid.rs, which build the mesh on
// the CPU for the reference; keep them identical.

struct Mesh {
    eye: vec4<f32>,
    forward: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    // x, y: tan of half the fields of view; z: reach in metres.
    tan_reach: vec4<f32>,
    // NDC x of the first and last columns, NDC y of the first and last rows.
    range: vec4<f32>,
    // Fixed grid: the spacing constants k and w.
    spread: vec4<f32>,
    columns: u32,
    rows: u32,
    kind: u32,
    _pad: u32,
};

struct MeshVertex {
    // Undisplaced position on the plane y = 0 (world x, z).
    rest: vec2<f32>,
    // World size of the vertex's cell; 0 = no fading.
    cell: f32,
};

// The eye ray through `ndc`, scaled to unit view depth.
fn mesh_ray(mesh: Mesh, ndc: vec2<f32>) -> vec3<f32> {
    return mesh.forward.xyz + mesh.right.xyz * (ndc.x * mesh.tan_reach.x) + mesh.up.xyz * (ndc.y * mesh.tan_reach.y);
}

// Where the ray through `ndc` meets y = 0, or the point below the ray at the reach.
fn mesh_rest(mesh: Mesh, ndc: vec2<f32>) -> vec2<f32> {
    let dir = mesh_ray(mesh, ndc);
    var depth = mesh.tan_reach.z;
    if dir.y < 0.0 {
        depth = min(mesh.eye.y / -dir.y, mesh.tan_reach.z);
    }
    return vec2<f32>(mesh.eye.x + dir.x * depth, mesh.eye.z + dir.z * depth);
}

fn projected_vertex(mesh: Mesh, i: u32, j: u32) -> MeshVertex {
    let step = vec2<f32>((mesh.range.y - mesh.range.x) / f32(mesh.columns), (mesh.range.w - mesh.range.z) / f32(max(mesh.rows, 1u)));
    let ndc = vec2<f32>(mesh.range.x + f32(i) * step.x, mesh.range.z + f32(j) * step.y);
    let here = mesh_rest(mesh, ndc);
    let across = distance(mesh_rest(mesh, ndc + vec2<f32>(step.x, 0.0)), here);
    let down = distance(mesh_rest(mesh, ndc + vec2<f32>(0.0, step.y)), here);
    return MeshVertex(here, max(across, down));
}

// The fixed grid's coordinate of line `i` of `n`: linear near the centre, exponential out.
fn fixed_coordinate(mesh: Mesh, i: u32, n: u32) -> f32 {
    let s = 2.0 * f32(i) / f32(n) - 1.0;
    return sign(s) * mesh.spread.y * (exp(mesh.spread.x * abs(s)) - 1.0);
}

fn mesh_vertex(mesh: Mesh, index: u32) -> MeshVertex {
    let i = index % (mesh.columns + 1u);
    let j = index / (mesh.columns + 1u);
    if mesh.kind == MESH_FIXED {
        return MeshVertex(vec2<f32>(fixed_coordinate(mesh, i, mesh.columns), fixed_coordinate(mesh, j, mesh.rows)), 0.0);
    }
    return projected_vertex(mesh, i, j);
}
