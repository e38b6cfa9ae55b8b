// ssr/upsample.wgsl: half-resolution reflections brought back to full resolution
// (docs/method.md, "Half-resolution tracing").
//
// A joint bilateral upsample (Kopf et al. 2007): each full-resolution water pixel blends the
// four half-resolution samples around it, each weighed by its bilinear weight, by how close
// the traced point lies to this pixel's tangent plane (so that water receding toward the
// horizon, whose depth changes fast from pixel to pixel, still counts as one surface) and by
// how well their water normals agree. Samples traced on something other than visible water
// carry no weight, so a reflection never crosses the hull's edge. Each sample's hit UV is
// first moved from the pixel it traced to this one along the hits' screen gradient, estimated
// from the four samples: a low camera's reflections move fast from pixel to pixel, and without
// the move they came out a pixel off. Hit UVs and distances are averaged weighed by
// confidence.
//
// Each blended hit is then checked with the pixel's own reflected ray against the triangles
// around it (ssr/exact.wgsl), which places it exactly or sends the pixel to the retrace.
//
// Where the samples that count do not agree (some hit and some miss, at the reflection's
// outline; or they hit different surfaces, where the hit distance jumps), or where none counts
// (a depth edge), no blend of them is right: the pixel is marked in the "retrace wanted"
// target, and the retrace pass narrows the upsample's mask to them from that one texel and
// traces just those pixels again at full resolution with the trace pass's own code. They are
// a few percent of the pixels. A separate, depth-tested pass rather than a branch: llvmpipe runs a branch's
// code for every pixel of a block, and rejects a block by depth before shading it.
//
// The upsample itself runs only where the trace's classification (fs_classify, drawn first in
// its pass) finds a ray that may hit: elsewhere the full-resolution trace would find nothing
// either, and the targets keep their cleared miss. Needs ssr/trace.wgsl and all it needs.

// Half resolution: hit UV, confidence, distance; fetches; traced normal (xyz) and view depth
// (w, 0 where no water was traced).
@group(2) @binding(0) var half_hit: texture_2d<f32>;
@group(2) @binding(1) var half_fetches: texture_2d<f32>;
@group(2) @binding(2) var half_guide: texture_2d<f32>;
// The upsample's "retrace wanted" output, read by the retrace pass's classification.
@group(3) @binding(0) var retrace_wanted: texture_2d<f32>;

// Distance from this pixel's tangent plane, as a fraction of its view depth, at which a
// sample's weight reaches zero.
const PLANE_TOLERANCE: f32 = 0.03;

// How well a sample's water normal agrees with this pixel's: the cosine to the 8th power,
// as three squarings (pow is exp and log on llvmpipe).
fn normal_agreement(n: vec3<f32>, sample_n: vec3<f32>) -> f32 {
    let c = max(dot(n, sample_n), 0.0);
    let c2 = c * c;
    let c4 = c2 * c2;
    return c4 * c4;
}

// View depth at which the eye ray through `pixel` (full-resolution pixel coordinates) meets
// the plane through view-space `point` with view-space normal `n`; `fallback` when the ray
// runs along the plane or meets it behind the eye.
fn plane_depth(pixel: vec2<f32>, point: vec3<f32>, n: vec3<f32>, fallback: f32) -> f32 {
    let ndc = ndc_from_uv(pixel * camera.viewport.zw);
    let far = camera.inv_proj * vec4<f32>(ndc, 1.0, 1.0);
    let dir = far.xyz / far.w;
    let along = dot(dir, n);
    if abs(along) < 1e-6 {
        return fallback;
    }
    let t = dot(point, n) / along;
    return select(fallback, -(dir * t).z, t > 0.0);
}

// A sum of weighted samples: weight, hit (x, y the UV and w the distance, each times
// confidence; z the confidence) and fetches.
struct Blend {
    weight: f32,
    hit: vec4<f32>,
    fetches: f32,
};

// Whether two half-resolution hits lie on one reflected surface: both hit, at distances
// within a fifth of each other.
fn same_surface(a: vec4<f32>, b: vec4<f32>) -> bool {
    return a.z > 0.0 && b.z > 0.0 && abs(a.w - b.w) < 0.2 * max(a.w, b.w);
}

// Hit UV per full-resolution pixel along x ([0]) and y ([1]), from the 2x2 samples laid out
// (0, 0), (1, 0), (0, 1), (1, 1), each two pixels apart; zero where no pair agrees.
fn uv_gradient(h: array<vec4<f32>, 4>) -> array<vec2<f32>, 2> {
    var dx = vec3<f32>(0.0);
    var dy = vec3<f32>(0.0);
    if same_surface(h[0], h[1]) {
        dx += vec3<f32>(h[1].xy - h[0].xy, 1.0);
    }
    if same_surface(h[2], h[3]) {
        dx += vec3<f32>(h[3].xy - h[2].xy, 1.0);
    }
    if same_surface(h[0], h[2]) {
        dy += vec3<f32>(h[2].xy - h[0].xy, 1.0);
    }
    if same_surface(h[1], h[3]) {
        dy += vec3<f32>(h[3].xy - h[1].xy, 1.0);
    }
    return array<vec2<f32>, 2>(dx.xy / max(2.0 * dx.z, 1.0), dy.xy / max(2.0 * dy.z, 1.0));
}

struct UpsampleOutput {
    @location(0) hit: vec4<f32>,
    @location(1) fetches: vec4<f32>,
    // 1: trace this pixel again; 0: blended.
    @location(2) retrace: vec4<f32>,
};

// What the upsample writes where no blend is right: a miss, the shared fetches, a retrace.
fn retrace_wanted_output(fetches: f32) -> UpsampleOutput {
    return UpsampleOutput(vec4<f32>(0.0), vec4<f32>(fetches, 0.0, 0.0, 0.0), vec4<f32>(1.0));
}

@fragment
fn fs_upsample(@builtin(position) position: vec4<f32>) -> UpsampleOutput {
    let texel = vec2<i32>(position.xy);
    let surface = textureLoad(surface_position, texel, 0);
    if surface.w < 0.5 {
        discard;
    }
    let n = textureLoad(surface_normal, texel, 0).xyz;
    let point = (camera.view * vec4<f32>(surface.xyz, 1.0)).xyz;
    let n_view = (camera.view * vec4<f32>(n, 0.0)).xyz;
    let depth = -point.z;
    let half_size = vec2<i32>(textureDimensions(half_hit));
    // This pixel's centre in half-resolution texel coordinates.
    let p = (vec2<f32>(texel) + 0.5) * 0.5 - 0.5;
    let base = vec2<i32>(floor(p));
    let f = p - floor(p);
    var coords: array<vec2<i32>, 4>;
    var hits: array<vec4<f32>, 4>;
    for (var k = 0; k < 4; k++) {
        coords[k] = clamp(base + vec2<i32>(k & 1, k >> 1u), vec2<i32>(0), half_size - 1);
        hits[k] = textureLoad(half_hit, coords[k], 0);
    }
    let gradient = uv_gradient(hits);
    var sum = Blend(0.0, vec4<f32>(0.0), 0.0);
    // The first sample that counts, and whether every other one agrees with it.
    var first = vec4<f32>(-1.0);
    var agree = true;
    for (var k = 0; k < 4; k++) {
        let offset = vec2<i32>(k & 1, k >> 1u);
        let s = coords[k];
        let guide = textureLoad(half_guide, s, 0);
        if guide.w <= 0.0 {
            continue;
        }
        let bilinear = mix(1.0 - f.x, f.x, f32(offset.x)) * mix(1.0 - f.y, f.y, f32(offset.y));
        // The sample traced its block's first water pixel, most often the top-left one.
        let traced = vec2<f32>(s * 2) + 0.5;
        let expected = plane_depth(traced, point, n_view, depth);
        let off_plane = abs(guide.w - expected) / (PLANE_TOLERANCE * depth);
        let w = bilinear * max(0.0, 1.0 - off_plane) * normal_agreement(n, guide.xyz);
        if w <= 0.0 {
            continue;
        }
        // Moved from the traced pixel to this one along the hits' screen gradient: a
        // reflection moves with the pixel that shows it.
        let moved = vec2<f32>(texel) + 0.5 - traced;
        let hit = vec4<f32>(hits[k].xy + gradient[0] * moved.x + gradient[1] * moved.y, hits[k].zw);
        if first.x < -0.5 {
            first = hit;
        } else if (hit.z > 0.0) != (first.z > 0.0) || (hit.z > 0.0 && !same_surface(hit, first)) {
            agree = false;
        }
        let weighted = vec4<f32>(hit.z * hit.xy, hit.z, hit.z * hit.w);
        sum = Blend(sum.weight + w, sum.hit + w * weighted, sum.fetches + w * textureLoad(half_fetches, s, 0).x);
    }
    // One ray serves the four pixels of its 2x2 block: a quarter of its fetches each.
    let shared_fetches = 0.25 * sum.fetches / max(sum.weight, 1e-6);
    if !agree || sum.weight <= 1e-4 {
        return retrace_wanted_output(shared_fetches);
    }
    var result = vec4<f32>(0.0);
    let confidence = sum.hit.z;
    if confidence > 0.0 {
        result = vec4<f32>(sum.hit.xy / confidence, confidence / sum.weight, sum.hit.w / confidence);
        let checked = exact_upsampled(texel, surface.xyz, result);
        if checked.hit.z < 0.0 {
            return retrace_wanted_output(shared_fetches);
        }
        return UpsampleOutput(checked.hit, vec4<f32>(shared_fetches + checked.fetches, 0.0, 0.0, 0.0), vec4<f32>(0.0));
    }
    return UpsampleOutput(result, vec4<f32>(shared_fetches, 0.0, 0.0, 0.0), vec4<f32>(0.0));
}

// The blended hit `blend` checked with this pixel's own reflected ray against the triangles
// around it (ssr/exact.wgsl): the neighbours' hits only predict where this pixel's ray lands.
// Returns the hit moved to the triangle met, at its exact UV and distance; z < 0 when the ray
// meets none of them there (retrace the pixel); `blend` when nothing is proven or the method
// has no exact test; with the ids read as fetches.
fn exact_upsampled(texel: vec2<i32>, world: vec3<f32>, blend: vec4<f32>) -> Traced {
    if TRACE_METHOD == METHOD_LINEAR || !has_flag(SSR_EXACT) {
        return Traced(blend, 0.0);
    }
    let start = ray_start(texel, world);
    let ray = exact_ray(start.origin, start.dir);
    let e = exact_hit(ray, texel_at(blend.xy), true);
    if !e.known {
        return Traced(blend, f32(e.fetches));
    }
    if !e.found {
        return Traced(vec4<f32>(0.0, 0.0, -1.0, 0.0), f32(e.fetches));
    }
    return Traced(vec4<f32>(exact_hit_uv(ray, e), blend.z, e.distance), f32(e.fetches));
}

// The retrace pass's classification, over the mask the upsample ran on: it unmarks (its
// pipeline writes the far plane where it does not discard) the pixels the upsample blended,
// so the retrace runs on the rest, and only the upsample's pixels pay for the test.
@fragment
fn fs_retrace_classify(@builtin(position) position: vec4<f32>) {
    if textureLoad(retrace_wanted, vec2<i32>(position.xy), 0).x >= 0.5 {
        discard;
    }
}

// The marked pixels, traced at full resolution. Their fetches are the retrace's alone: the
// quarter share of the half-resolution ray they also had is dropped with the upsample's value.
@fragment
fn fs_retrace(@builtin(position) position: vec4<f32>) -> FullOutput {
    let traced = trace_pixel(vec2<i32>(position.xy));
    return FullOutput(traced.hit, vec4<f32>(traced.fetches, 0.0, 0.0, 0.0));
}
