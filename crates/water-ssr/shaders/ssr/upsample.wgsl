// ssr/upsample.wgsl: half-resolution reflections brought back to full resolution
// (docs/method.md, "Half-resolution tracing").
//
// A joint bilateral upsample (Kopf et al. 2007): each full-resolution water pixel blends the
// four half-resolution samples around it, each weighed by its bilinear weight, by how close
// the traced point lies to this pixel's tangent plane (so that water receding toward the
// horizon, whose depth changes fast from pixel to pixel, still counts as one surface) and by
// how well their water normals agree. Samples traced on something other than visible water
// carry no weight, so a reflection never crosses the hull's edge; where every weight vanishes
// (a depth edge), the valid sample most like this pixel is taken. Each sample's hit UV is
// first moved from the pixel it traced to this one along the hits' screen gradient, estimated
// from the four samples: a low camera's reflections move fast from pixel to pixel, and without
// the move they came out a pixel off. Hit UVs and distances are averaged weighed by
// confidence, so a miss lowers the confidence without pulling the UV. Needs common.wgsl and
// fullscreen.wgsl.

@group(0) @binding(0) var<uniform> camera: Camera;

@group(1) @binding(0) var surface_position: texture_2d<f32>;
@group(1) @binding(1) var surface_normal: texture_2d<f32>;
// Half resolution: hit UV, confidence, distance; fetches; traced normal (xyz) and view depth
// (w, 0 where no water was traced).
@group(1) @binding(2) var half_hit: texture_2d<f32>;
@group(1) @binding(3) var half_fetches: texture_2d<f32>;
@group(1) @binding(4) var half_guide: texture_2d<f32>;

// Distance from this pixel's tangent plane, as a fraction of its view depth, at which a
// sample's weight reaches zero; and the normal agreement exponent.
const PLANE_TOLERANCE: f32 = 0.03;
const NORMAL_POWER: f32 = 8.0;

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

// A sample's (or a sum of samples') weight, then its hit and fetches: confidence, UV,
// distance, fetches.
// A sum of weighted samples, or the best single sample: its weight, hit and fetches. In a
// sum, hit.xy and hit.w (UV and distance) are weighted by confidence as well.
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
};

// A full-screen fragment pass, as the trace is (ssr/trace.wgsl).
@fragment
fn fs_upsample(@builtin(position) position: vec4<f32>) -> UpsampleOutput {
    let texel = vec2<i32>(position.xy);
    let surface = textureLoad(surface_position, texel, 0);
    var result = vec4<f32>(0.0);
    var fetches = 0.0;
    if surface.w > 0.5 {
        let n = textureLoad(surface_normal, texel, 0).xyz;
        let point = (camera.view * vec4<f32>(surface.xyz, 1.0)).xyz;
        let n_view = (camera.view * vec4<f32>(n, 0.0)).xyz;
        let depth = -point.z;
        let half_size = vec2<i32>(textureDimensions(half_hit));
        // This pixel's centre in half-resolution texel coordinates.
        let p = (vec2<f32>(texel) + 0.5) * 0.5 - 0.5;
        let base = vec2<i32>(floor(p));
        let f = p - floor(p);
        // hit: x, y the UV and w the distance, each times confidence; z the confidence.
        var coords: array<vec2<i32>, 4>;
        var hits: array<vec4<f32>, 4>;
        for (var k = 0; k < 4; k++) {
            coords[k] = clamp(base + vec2<i32>(k & 1, k >> 1u), vec2<i32>(0), half_size - 1);
            hits[k] = textureLoad(half_hit, coords[k], 0);
        }
        let gradient = uv_gradient(hits);
        var sum = Blend(0.0, vec4<f32>(0.0), 0.0);
        var best = Blend(0.0, vec4<f32>(0.0), 0.0);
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
            let similar = max(0.0, 1.0 - off_plane) * pow(max(dot(n, guide.xyz), 0.0), NORMAL_POWER);
            var hit = hits[k];
            // Moved from the traced pixel to this one along the hits' screen gradient: a
            // reflection moves with the pixel that shows it.
            let moved = vec2<f32>(texel) + 0.5 - traced;
            hit = vec4<f32>(hit.xy + gradient[0] * moved.x + gradient[1] * moved.y, hit.zw);
            let sample_fetches = textureLoad(half_fetches, s, 0).x;
            let w = bilinear * similar;
            let weighted = vec4<f32>(hit.z * hit.xy, hit.z, hit.z * hit.w);
            sum = Blend(sum.weight + w, sum.hit + w * weighted, sum.fetches + w * sample_fetches);
            // Never zero for a valid sample, so that the fallback below always has one.
            let likeness = similar + 1e-3 / (1.0 + off_plane);
            if likeness > best.weight {
                best = Blend(likeness, hit, sample_fetches);
            }
        }
        if sum.weight > 1e-4 {
            let confidence = sum.hit.z;
            if confidence > 0.0 {
                result = vec4<f32>(sum.hit.xy / confidence, confidence / sum.weight, sum.hit.w / confidence);
            }
            fetches = sum.fetches / sum.weight;
        } else if best.weight > 0.0 {
            result = best.hit;
            fetches = best.fetches;
        }
    }
    // One ray serves the four pixels of its 2x2 block: a quarter of its fetches each.
    return UpsampleOutput(result, vec4<f32>(0.25 * fetches, 0.0, 0.0, 0.0));
}
