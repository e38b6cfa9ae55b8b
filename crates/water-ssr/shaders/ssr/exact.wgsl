// ssr/exact.wgsl: the exact hit test (docs/method.md, "Exact hits").
//
// The depth buffer holds one sample per pixel. Where a ray passes within a pixel of an edge
// (a thin mast, a flag seen edge-on, the rim of the hull) it lies behind that sample, and the
// thickness test cannot tell whether it passed behind the surface or beside it. The scene pass
// writes which triangle each pixel shows (1 + its index, 0 = unknown); at a candidate hit the
// ray is intersected with the triangles shown in the 3x3 pixels around it, and the nearest
// one it meets is the hit. When it meets none of them, a short walk over the mesh
// from the one seen (across the edge toward where the ray crosses its plane) finds the
// triangle the ray meets, or shows that it passes beside the surface: past an open edge, or
// outside a convex one.
// On llvmpipe the code of an `if` runs for every pixel of a block, masked, and a loop of a
// known count is unrolled into such code; a loop whose count is data ends once none of its
// pixels is still in it. So every loop here counts 0 where its pixel has nothing to test, each
// triangle shown around a candidate is tested once (inside a triangle the nine pixels show
// the same one), and the triangles are tested in object space (one transform a ray, not two
// matrix products a vertex). Measured together at 1280x720, default view, alternating with the
// binary before: the Hi-Z trace 244 and 224 ms before, 214 and 210 ms after; the results are
// the same to the pixel (`compare --suite all`).
// Needs ssr/common.wgsl and the generated VERTEX_FLOATS.

// The mesh's placement: object to world, and its inverse transpose (the boat uniform's first
// 128 bytes).
struct Placement {
    model: mat4x4<f32>,
    normal_model: mat4x4<f32>,
};
@group(0) @binding(3) var<uniform> triangles_placement: Placement;
@group(1) @binding(5) var scene_triangle: texture_2d<u32>;
// Declared by the module builder (shaders.rs, read_only_arrays), in group 1:
// `triangle_vertices: array<f32>`: vertices in `Vertex` layout (position first), object space;
// `triangle_indices: array<u32>`: three indices a triangle;
// `triangle_neighbours: array<u32>`: per triangle, the triangle across each edge (opposite
// each vertex): Mesh::triangle_neighbours.

// Candidates the exact test may refuse along one ray before the trace gives up on it.
const MAX_REFUSALS: u32 = 4u;

// What the exact test found around one candidate.
struct ExactHit {
    // The answer below is proven: the ray meets a triangle, or passes beside the surface.
    known: bool,
    found: bool,
    // The pixel whose triangle the ray meets (its colour is that triangle's), and how far
    // along the ray, view-space metres.
    texel: vec2<i32>,
    distance: f32,
    // The met triangle's plane normal, object space, not unit.
    normal: vec3<f32>,
    // The walk found it (the triangle met is not shown around the candidate).
    walked: bool,
    // Triangle ids read.
    fetches: u32,
};

// A view-space ray and the same ray in the mesh's object space, where its triangles are
// tested. The map is affine, so a distance t along the object-space ray, whose direction is
// not unit, is the same t along the view-space one.
struct ExactRay {
    // View space, unit direction.
    view_origin: vec3<f32>,
    view_dir: vec3<f32>,
    // Object space.
    origin: vec3<f32>,
    dir: vec3<f32>,
    eye: vec3<f32>,
};

// The view-space ray `origin + t dir` with its object-space twin. The view is rigid (its
// inverse rotation is its transpose); the model's inverse is the transpose of its inverse
// transpose, with the translation undone.
fn exact_ray(origin: vec3<f32>, dir: vec3<f32>) -> ExactRay {
    let view_rotation = mat3x3<f32>(camera.view[0].xyz, camera.view[1].xyz, camera.view[2].xyz);
    let to_world = transpose(view_rotation);
    let n = triangles_placement.normal_model;
    let to_object = transpose(mat3x3<f32>(n[0].xyz, n[1].xyz, n[2].xyz));
    let model_origin = triangles_placement.model[3].xyz;
    let view_origin = camera.view[3].xyz;
    var out: ExactRay;
    out.view_origin = origin;
    out.view_dir = dir;
    out.origin = to_object * (to_world * (origin - view_origin) - model_origin);
    out.dir = to_object * (to_world * dir);
    out.eye = to_object * (to_world * (-view_origin) - model_origin);
    return out;
}

// Vertex `index` of the index buffer, in object space.
fn triangle_vertex(index: u32) -> vec3<f32> {
    let i = triangle_indices[index] * VERTEX_FLOATS;
    return vec3<f32>(triangle_vertices[i], triangle_vertices[i + 1u], triangle_vertices[i + 2u]);
}

// Where the ray meets the plane of triangle `id - 1` (object space; `t` as along the view ray).
struct TriangleTest {
    // The plane is crossed ahead of the origin at a finite distance.
    crosses: bool,
    // ... inside the triangle, at distance t.
    inside: bool,
    t: f32,
    // The plane's normal, object space, not unit.
    normal: vec3<f32>,
    // Outside it, the edge to cross toward the crossing point: the one opposite the vertex
    // whose barycentric coordinate is most negative (0, 1, 2).
    exit: u32,
};

// Moller & Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection", 1997. The barycentric
// bounds are widened by a millionth so that a ray through a shared edge meets one of its two
// triangles.
fn ray_triangle(ray: ExactRay, id: u32) -> TriangleTest {
    let origin = ray.origin;
    let dir = ray.dir;
    var out: TriangleTest;
    let first = 3u * (id - 1u);
    let a = triangle_vertex(first);
    let e1 = triangle_vertex(first + 1u) - a;
    let e2 = triangle_vertex(first + 2u) - a;
    let p = cross(dir, e2);
    let det = dot(e1, p);
    if abs(det) < 1e-14 {
        return out;
    }
    let inv = 1.0 / det;
    let s = origin - a;
    let q = cross(s, e1);
    let u = dot(s, p) * inv;
    let v = dot(dir, q) * inv;
    let w = vec3<f32>(1.0 - u - v, u, v);
    out.t = dot(e2, q) * inv;
    out.normal = cross(e1, e2);
    out.crosses = out.t > 0.0;
    out.inside = out.crosses && all(w >= vec3<f32>(-1e-6));
    out.exit = select(select(2u, 1u, w.y <= w.z), 0u, w.x <= min(w.y, w.z));
    return out;
}

// Most triangles the walk crosses from the one seen toward the one the ray meets.
const MAX_WALK: u32 = 8u;

// The outcome of a walk over the surface.
const WALK_UNKNOWN: u32 = 0u;
const WALK_HIT: u32 = 1u;
const WALK_MISS: u32 = 2u;

// Walks the surface from triangle `id - 1` toward the ray: from each triangle whose plane the
// ray crosses outside it, across the edge toward the crossing. The ray meets the surface where
// the walk finds a triangle it crosses inside (WALK_HIT, `t` in `*distance`); it passes beside
// it where the walk reaches an open edge or turns straight back over the edge it came across,
// which the ray passes outside of (WALK_MISS); otherwise nothing is proven.
fn walk_surface(ray: ExactRay, start: u32, distance: ptr<function, f32>) -> u32 {
    var id = start;
    var previous = 0u;
    let steps = select(0u, MAX_WALK, start != 0u);
    for (var step = 0u; step < steps; step++) {
        let test = ray_triangle(ray, id);
        if test.inside {
            *distance = test.t;
            return WALK_HIT;
        }
        if !test.crosses {
            return WALK_UNKNOWN;
        }
        let next = triangle_neighbours[3u * (id - 1u) + test.exit];
        if next == NO_NEIGHBOUR || next + 1u == previous {
            return WALK_MISS;
        }
        if next == MANY_NEIGHBOURS {
            return WALK_UNKNOWN;
        }
        previous = id;
        id = next + 1u;
    }
    return WALK_UNKNOWN;
}

// The exact test of `ray` around `texel`: the triangles shown in
// the 3x3 pixels there (the crossing may lie in the pixel before the one where the ray was
// found behind the surface, diagonally too), then a walk from the one shown at `texel`.
// Nothing is tested where `candidate` is false.
fn exact_hit(ray: ExactRay, texel: vec2<i32>, candidate: bool) -> ExactHit {
    var out: ExactHit;
    out.distance = 3.4e38;
    let size = vec2<i32>(screen_size());
    var ids: array<u32, 9>;
    // Each triangle shown is tested once: inside a triangle the nine pixels show the same one.
    var distinct: array<u32, 9>;
    var count = 0;
    let shown = select(0, 9, candidate);
    for (var k = 0; k < shown; k++) {
        let at = texel + vec2<i32>(k % 3 - 1, k / 3 - 1);
        ids[k] = 0u;
        if any(at < vec2<i32>(0)) || any(at >= size) {
            continue;
        }
        let id = textureLoad(scene_triangle, at, 0).r;
        ids[k] = id;
        out.fetches += 1u;
        var known = id == 0u;
        for (var j = 0; j < count; j++) {
            known = known || distinct[j] == id;
        }
        if !known {
            distinct[count] = id;
            count += 1;
        }
    }
    var best = 0u;
    for (var j = 0; j < count; j++) {
        let id = distinct[j];
        let test = ray_triangle(ray, id);
        if test.inside && test.t < out.distance {
            out.found = true;
            out.distance = test.t;
            out.normal = test.normal;
            best = id;
        }
    }
    if out.found {
        // Of the pixels showing the triangle met, the one nearest where the hit projects.
        let q = project_uvz(ray.view_origin + ray.view_dir * out.distance).xy * screen_size();
        var nearest = 3.4e38;
        for (var k = 0; k < shown; k++) {
            let at = texel + vec2<i32>(k % 3 - 1, k / 3 - 1);
            let d = distance(vec2<f32>(at) + 0.5, q);
            if ids[k] == best && d < nearest {
                nearest = d;
                out.texel = at;
            }
        }
        out.known = true;
        return out;
    }
    let start = select(0u, textureLoad(scene_triangle, texel, 0).r, candidate);
    if start == 0u {
        return out;
    }
    // A local, not `&out.distance`: naga 30's SPIR-V writer fails on pointers to members.
    var distance = 0.0;
    let walk = walk_surface(ray, start, &distance);
    out.distance = distance;
    out.known = walk != WALK_UNKNOWN;
    out.found = walk == WALK_HIT;
    out.walked = true;
    out.texel = texel;
    return out;
}

// The UV that shading reads for the exact hit `e`: where the hit point projects, inside the
// pixel that shows the triangle met (for a walk's hidden triangle, the candidate's), and moved
// to that pixel's centre where the scene colour's bilinear footprint takes in another triangle:
// shading would blend in its colour, or the background's transparent black at an outline.
// Inside one triangle the point keeps its own UV, so that the filtered colour follows a
// texture between pixel centres. Measured (mirror FLIP at its three cameras; the textured
// diffuse boat's FLIP over hits): the point's own UV everywhere 0.157 / 0.062 / 0.154; the
// pixel centre everywhere 0.141 / 0.014 / 0.101, textured 0.043; this 0.142 / 0.015 / 0.100,
// textured 0.029.
fn exact_hit_uv(ray: ExactRay, e: ExactHit) -> vec2<f32> {
    let size = screen_size();
    let lo = vec2<f32>(e.texel) + 0.01;
    let projected = clamp(project_uvz(ray.view_origin + ray.view_dir * e.distance).xy * size, lo, lo + 0.98);
    let own = textureLoad(scene_triangle, e.texel, 0).r;
    let corner = vec2<i32>(floor(projected - 0.5));
    var mixed = false;
    let corners = select(0, 4, e.found);
    for (var k = 0; k < corners; k++) {
        let at = clamp(corner + vec2<i32>(k & 1, k >> 1u), vec2<i32>(0), vec2<i32>(size) - 1);
        mixed = mixed || textureLoad(scene_triangle, at, 0).r != own;
    }
    return select(projected, vec2<f32>(e.texel) + 0.5, mixed) / size;
}

// Whether the ray meets the plane of `normal` (object space) at distance `t` on the face the
// camera sees: the eye and the ray's origin lie on the same side of it.
fn meets_front(ray: ExactRay, normal: vec3<f32>, t: f32) -> bool {
    return dot(normal, ray.eye - (ray.origin + ray.dir * t)) * dot(normal, -ray.dir) > 0.0;
}

// Pixels searched each way around a candidate by `nearer_front_hit`.
const FRONT_SEARCH_RADIUS: i32 = 4;

// `e` met its triangle from behind (the camera sees the other face, which the back-face test
// refuses). Returns the nearer triangle met on the face the camera sees, of those shown within
// FRONT_SEARCH_RADIUS pixels of `texel`, if any, else `e`. From above, the hull's side just
// under its rim is steep: the triangles the ray meets there own pixels rows away from where it
// passes them, while the rim's top, met from below a little farther on, owns the candidate's.
// Measured at 640x360, top-down's Hi-Z avoidable misses: 1.3% without the search, 1.1% with
// a radius of 2, 1.0% with 3, 0.9% with 4. Searches nothing where `wanted` is false.
fn nearer_front_hit(ray: ExactRay, texel: vec2<i32>, e: ExactHit, wanted: bool) -> ExactHit {
    var out = e;
    let size = vec2<i32>(screen_size());
    let side = 2 * FRONT_SEARCH_RADIUS + 1;
    let searched = select(0, side * side, wanted);
    for (var k = 0; k < searched; k++) {
        let at = texel + vec2<i32>(k % side, k / side) - FRONT_SEARCH_RADIUS;
        if any(at < vec2<i32>(0)) || any(at >= size) {
            continue;
        }
        let id = textureLoad(scene_triangle, at, 0).r;
        out.fetches += 1u;
        if id == 0u {
            continue;
        }
        let test = ray_triangle(ray, id);
        if test.inside && test.t < out.distance && meets_front(ray, test.normal, test.t) {
            out.distance = test.t;
            out.normal = test.normal;
            out.texel = at;
        }
    }
    return out;
}

// Applies the exact test to a candidate at `texel`: returns false when it proves the ray
// passes beside the surface there; otherwise true, with `hit` moved to the triangle met.
// Without triangle ids there, or with the test off, a candidate the thickness test accepted
// stands; one that passed behind (`Hit::passed_behind`) stands only where the test proves it.
fn confirm_hit(origin: vec3<f32>, dir: vec3<f32>, texel: vec2<i32>, hit: ptr<function, Hit>) -> bool {
    if !has_flag(SSR_EXACT) {
        return !(*hit).passed_behind;
    }
    let ray = exact_ray(origin, dir);
    var e = exact_hit(ray, texel, (*hit).found);
    let from_behind = e.found && !e.walked && !meets_front(ray, e.normal, e.distance);
    e = nearer_front_hit(ray, texel, e, from_behind);
    (*hit).fetches += e.fetches;
    if !e.known {
        return !(*hit).passed_behind;
    }
    if (*hit).near_front && e.walked && e.found {
        // A near pass the walk proves meets a triangle that owns no pixel around it. It
        // stands where the depth buffer holds the same surface where the point projects (the
        // reference's test of a hit point on screen), and takes that pixel's colour.
        let q = project_uvz(origin + dir * e.distance);
        let at = texel_at(q.xy);
        let depth = eye_depth(q.z);
        if abs(eye_depth(load_depth(scene_depth, at)) - depth) >= depth_slack(depth) {
            return false;
        }
        e.texel = at;
    }
    if !e.found {
        return false;
    }
    (*hit).uv = exact_hit_uv(ray, e);
    (*hit).gap = 0.0;
    (*hit).exact_distance = e.distance;
    return true;
}
