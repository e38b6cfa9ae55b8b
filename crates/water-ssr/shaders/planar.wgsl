// planar.wgsl: reading the planar reflection probe along a reflected ray (docs/method.md,
// "The planar fallback").
//
// The probe holds the boat mirrored about y = 0 as the camera sees it, through a frustum
// widened past the screen (planar_probe.wgsl draws it). For flat water the reflection of a
// pixel is the probe at that pixel. For waves, the reflected ray r from the water point p,
// mirrored (p' = M p, r' = M r, M the reflection y -> -y), meets the mirrored boat where the
// real ray meets the boat, and that point lies in the probe wherever the mirrored eye sees
// it: the lookup marches p' + t r' inside the mirrored boat's bounding box against the
// probe's depth, then bisects the crossing. `PROBE_LOOKUP_OFFSET` reads the probe as the
// peers do instead (wgpu's `water` example, three.js `Water`): this pixel shifted by the
// wave normal, right only for flat water.
//
// The probe's depth holds the boat's edges as well as its faces (planar_probe.wgsl): a face
// seen edge-on owns no texel, its edges do. The lookup marches against that depth, and a
// crossing found on an edge in front of the face shown there answers nothing: the texel's
// colour is the face's, not the edge's (`probe_edge_in_front`).
//
// The including module declares `probe` (uniform), `probe_color` (filterable),
// `probe_depth` (depth), `probe_surface` (the faces' depth alone, unfilterable float) and a
// filtering `linear_sampler`. Needs common.wgsl.

struct Probe {
    // World to the probe's clip space (the camera's view, the widened projection).
    view_proj: mat4x4<f32>,
    // Probe clip space to world.
    inv_view_proj: mat4x4<f32>,
    // The mirrored boat's world bounding box; box_min.w: 1 when the probe is on.
    box_min: vec4<f32>,
    // box_max.w: march steps.
    box_max: vec4<f32>,
    // x: PROBE_LOOKUP_*; y: thickness in metres; z, w: a, b of the projection, so that the
    // view distance of an NDC depth is b / (depth + a).
    params: vec4<f32>,
    // The UV rectangle that holds this frame's image (min xy, max xy); outside it the probe
    // holds older frames (planar_probe_clear.wgsl).
    region: vec4<f32>,
};

// Bisection steps after the march: the crossing is then known to 1/64 of a step, a centimetre
// or so on the boats drawn here, well inside PROBE_CROSSING_GAP.
const PROBE_BISECTIONS: u32 = 6u;

// Metres a bisected crossing may stay behind the probe's surface: the bisection ends within a
// few millimetres of a real crossing on the meshes drawn here.
const PROBE_CROSSING_GAP: f32 = 0.1;

// What the probe shows along a ray: premultiplied colour (a: coverage, 0 = nothing) and
// the distance along the ray, metres.
struct ProbeHit {
    color: vec4<f32>,
    distance: f32,
    // Where in the probe it was found.
    uv: vec2<f32>,
};

fn probe_on() -> bool {
    return probe.box_min.w > 0.5;
}

// Probe UV and linear view depth of world point `x`.
fn probe_project(x: vec3<f32>) -> vec3<f32> {
    let clip = probe.view_proj * vec4<f32>(x, 1.0);
    return vec3<f32>(uv_from_ndc(clip.xy / clip.w), clip.w);
}

// `uv` clamped into the probe, and NaN (from a degenerate projection) replaced: llvmpipe runs
// the texture reads of masked-off lanes too, and crashes on NaN or huge coordinates, so
// every coordinate given to the probe's textures goes through this. The test is on the bits,
// which no fast-math folding can assume away.
fn probe_safe_uv(uv: vec2<f32>) -> vec2<f32> {
    let finite = (bitcast<vec2<u32>>(uv) & vec2<u32>(0x7fffffffu)) < vec2<u32>(0x7f800000u);
    return select(vec2<f32>(0.0), clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0)), finite);
}

fn probe_texel(uv: vec2<f32>) -> vec2<i32> {
    let size = vec2<f32>(textureDimensions(probe_depth));
    return vec2<i32>(min(probe_safe_uv(uv) * size, size - 1.0));
}

// Linear view depth of the probe's NDC depth `d`; far beyond anything for the clear (1).
fn probe_view_depth(d: f32) -> f32 {
    return select(probe.params.w / (d + probe.params.z), 1e30, d >= 1.0);
}

// Linear view depth stored in the probe at `uv`; far beyond anything where nothing was drawn.
fn probe_stored_depth(uv: vec2<f32>) -> f32 {
    return probe_view_depth(load_depth(probe_depth, probe_texel(uv)));
}

// The NDC depth of the face drawn at `uv` (1 where none is).
fn probe_face_depth(uv: vec2<f32>) -> f32 {
    return textureLoad(probe_surface, probe_texel(uv), 0).x;
}

// Whether the probe's depth at `uv` is an edge in front of the face shown there (or of
// nothing) by more than PROBE_CROSSING_GAP: a crossing there is one of a surface the probe's
// colour does not hold.
fn probe_edge_in_front(uv: vec2<f32>) -> bool {
    return probe_view_depth(probe_face_depth(uv)) - probe_stored_depth(uv) > PROBE_CROSSING_GAP;
}

// The world point (unmirrored) of the face drawn at probe texel `t`; w = 0 where none is.
fn probe_face_point(t: vec2<i32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(probe_surface));
    let at = clamp(t, vec2<i32>(0), size - 1);
    let d = textureLoad(probe_surface, at, 0).x;
    let uv = (vec2<f32>(at) + 0.5) / vec2<f32>(size);
    let w = probe.inv_view_proj * vec4<f32>(ndc_from_uv(uv), min(d, 1.0), 1.0);
    return vec4<f32>(w.xyz / w.w * vec3<f32>(1.0, -1.0, 1.0), select(1.0, 0.0, d >= 1.0));
}

// The step from `c` to whichever of its neighbours `before` and `after` (on one axis, w = 0
// where none) lies nearer it: across a depth step the nearer one is on the same surface.
fn probe_face_step(c: vec4<f32>, before: vec4<f32>, after: vec4<f32>) -> vec3<f32> {
    let d_before = select(1e30, distance(before.xyz, c.xyz), before.w > 0.5);
    let d_after = select(1e30, distance(after.xyz, c.xyz), after.w > 0.5);
    return select(c.xyz - before.xyz, after.xyz - c.xyz, d_after < d_before);
}

// The normal (either way round, not normalised) of the surface the probe shows at `uv`, from
// the faces drawn in the neighbouring texels. Measured against the triangle's own normal
// stored by the probe pass: that one added a false hit on `choppy`, where the texel's
// triangle is not the one the ray meets; the surface across the neighbours is.
fn probe_face_normal(uv: vec2<f32>) -> vec3<f32> {
    let t = probe_texel(uv);
    let c = probe_face_point(t);
    let dx = probe_face_step(c, probe_face_point(t - vec2<i32>(1, 0)), probe_face_point(t + vec2<i32>(1, 0)));
    let dy = probe_face_step(c, probe_face_point(t - vec2<i32>(0, 1)), probe_face_point(t + vec2<i32>(0, 1)));
    return cross(dx, dy);
}

// Whether the face the probe found at `uv`, at world point `x` on the reflected ray `r`, is
// seen by the camera at `eye` from its other side than the ray's: then the camera cannot see
// that face at `x`, whatever it shows within a depth buffer's precision of it (from above,
// the hull's outer side just under the gunwale, behind the wall's 8 cm: on `top-down` the
// probe had been refused at 40 such pixels, its distance within 4 cm of the true hit's at 38
// and within 11 cm at all). The reference classifies a hit seen from behind as hidden by the
// same test.
fn probe_face_seen_from_behind(uv: vec2<f32>, x: vec3<f32>, r: vec3<f32>, eye: vec3<f32>) -> bool {
    let n = probe_face_normal(uv);
    return dot(n, eye - x) * dot(n, -r) < 0.0;
}

// Whether `uv` lies in the probe's region, the only texels this frame drew.
fn probe_in_region(uv: vec2<f32>) -> bool {
    return all(uv >= probe.region.xy) && all(uv <= probe.region.zw);
}

// How far a ray's sample, `s` = probe_project(its point), lies behind the probe's surface
// there (negative: in front); a huge negative number off the probe's region.
fn probe_gap(s: vec3<f32>) -> f32 {
    if !probe_in_region(s.xy) || s.z <= 0.0 {
        return -1e30;
    }
    return s.z - probe_stored_depth(s.xy);
}

// Entry and exit distances of the ray `o + t d` through the mirrored boat's box (t >= 0);
// entry > exit when it misses.
fn probe_box_span(o: vec3<f32>, d: vec3<f32>) -> vec2<f32> {
    let inv = 1.0 / select(d, vec3<f32>(1e-8), abs(d) < vec3<f32>(1e-8));
    let a = (probe.box_min.xyz - o) * inv;
    let b = (probe.box_max.xyz - o) * inv;
    let lo = min(a, b);
    let hi = max(a, b);
    return vec2<f32>(max(max(lo.x, lo.y), max(lo.z, 0.0)), min(min(hi.x, hi.y), hi.z));
}

// Whether the lookup can find anything along the reflected ray `r` from `p`: the offset
// lookup always samples; the ray lookup only where the ray meets the mirrored boat's box.
fn probe_can_answer(p: vec3<f32>, r: vec3<f32>) -> bool {
    if u32(probe.params.x) == PROBE_LOOKUP_OFFSET {
        return true;
    }
    let m = vec3<f32>(1.0, -1.0, 1.0);
    let span = probe_box_span(p * m, r * m);
    return span.x < span.y;
}

fn probe_sample(uv: vec2<f32>) -> vec4<f32> {
    return textureSampleLevel(probe_color, linear_sampler, probe_safe_uv(uv), 0.0);
}

// Where one ray stands in `probe_along_ray`'s loop.
const PROBE_DONE: u32 = 0u;
const PROBE_MARCHING: u32 = 1u;
const PROBE_BISECTING: u32 = 2u;

// The probe along the reflected ray from water point `p` in unit direction `r`.
//
// The march and the bisection share one loop, one probe-depth fetch an iteration. Rays that
// miss the box, or that a full reflection from the trace leaves nothing to fill (`wanted`
// false), end before the first fetch. On llvmpipe only a loop skips lanes that are done: the
// code of an `if` runs for every pixel, masked, so a bisection after the march cost every
// water pixel its fetches, wanted or not (measured at 1280x720: the water shading pass with
// the fallback 92 ms before, 68-75 ms after, 28-31 ms without the fallback).
fn probe_along_ray(p: vec3<f32>, r: vec3<f32>, wanted: bool) -> ProbeHit {
    var out = ProbeHit(vec4<f32>(0.0), 0.0, vec2<f32>(0.0));
    let m = vec3<f32>(1.0, -1.0, 1.0);
    let o = p * m;
    let d = r * m;
    let span = probe_box_span(o, d);
    let steps = max(u32(probe.box_max.w), 1u);
    let dt = (span.y - span.x) / f32(steps);
    // A ray counts as meeting the surface when it is behind it by at most the thickness or
    // the step's own length, whichever is larger.
    let thickness = max(probe.params.y, dt);
    // The last sample in front of the surface and the first behind it, and how far behind.
    var before = span.x;
    var behind = span.x;
    var behind_gap = 0.0;
    var behind_uv = vec2<f32>(0.0);
    // Where the march met the surface, before the bisection.
    var met_uv = vec2<f32>(0.0);
    var state = select(PROBE_DONE, PROBE_MARCHING, wanted && span.x < span.y);
    var step = 0u;
    var halvings = 0u;
    var crossed = false;
    loop {
        if state == PROBE_DONE {
            break;
        }
        let marching = state == PROBE_MARCHING;
        let t = select(0.5 * (before + behind), span.x + f32(step) * dt, marching);
        let s = probe_project(o + t * d);
        let gap = probe_gap(s);
        if marching {
            if gap >= 0.0 && gap <= thickness {
                crossed = true;
                behind = t;
                behind_gap = gap;
                behind_uv = s.xy;
                met_uv = s.xy;
                state = select(PROBE_DONE, PROBE_BISECTING, PROBE_BISECTIONS > 0u);
            } else {
                before = t;
                step += 1u;
                state = select(PROBE_DONE, PROBE_MARCHING, step <= steps);
            }
        } else {
            if gap >= 0.0 {
                behind = t;
                behind_gap = gap;
                behind_uv = s.xy;
            } else {
                before = t;
            }
            halvings += 1u;
            state = select(PROBE_DONE, PROBE_BISECTING, halvings < PROBE_BISECTIONS);
        }
    }
    // A true crossing converges onto the surface; a ray that passed behind an edge converges
    // onto the depth step there and stays far behind it.
    // Where the march met an edge, or the bisection ended on one, the ray met an outline
    // whose face the probe does not hold.
    if !crossed || behind_gap > PROBE_CROSSING_GAP || probe_edge_in_front(met_uv) || probe_edge_in_front(behind_uv) {
        return out;
    }
    out.color = probe_sample(behind_uv);
    out.distance = behind;
    out.uv = behind_uv;
    return out;
}

// The peers' lookup: the probe at the water point's own projection, shifted by the wave
// normal (three.js `Water`'s distortion with its example's scale, 3.7); the distance is to
// the probe surface found there.
fn probe_offset(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>) -> ProbeHit {
    var out = ProbeHit(vec4<f32>(0.0), 0.0, vec2<f32>(0.0));
    let s = probe_project(p);
    let uv = s.xy + n.xz * (0.001 + 1.0 / distance(p, eye)) * 3.7;
    if !probe_in_region(uv) {
        return out;
    }
    // The faces' depth: the edges' lie on the outline, where the colour has no coverage.
    let depth = probe_face_depth(uv);
    if depth >= 1.0 {
        return out;
    }
    let w = probe.inv_view_proj * vec4<f32>(ndc_from_uv(uv), depth, 1.0);
    out.color = probe_sample(uv);
    out.distance = distance(w.xyz / w.w, p * vec3<f32>(1.0, -1.0, 1.0));
    return out;
}

// The probe's answer for the water at `p` (normal `n`, reflected ray `r`, seen from `eye`);
// nothing where it is not `wanted` (the ray lookup skips its work there). On `flat` water the
// mirrored ray is the eye ray, so the probe texel under the pixel is the answer: both lookups
// read it there (the offset lookup with a normal straight up, whose shift is zero), and the
// march, which could only land near it, is skipped.
fn probe_reflection(p: vec3<f32>, n: vec3<f32>, r: vec3<f32>, eye: vec3<f32>, wanted: bool, flat: bool) -> ProbeHit {
    if flat {
        return probe_offset(p, vec3<f32>(0.0, 1.0, 0.0), eye);
    }
    if u32(probe.params.x) == PROBE_LOOKUP_OFFSET {
        return probe_offset(p, n, eye);
    }
    return probe_along_ray(p, r, wanted);
}

