// ssr/dda.wgsl: perspective-correct screen-space DDA (McGuire & Mara, "Efficient GPU
// Screen-Space Ray Tracing", JCGT 2014; docs/method.md, "Screen-space DDA").
//
// The view-space ray is clipped to the near plane, projected, and its far end clipped to the
// screen. Along the projected segment the homogeneous point Q = p / w and k = 1 / w are
// affine in screen space, so they are interpolated linearly and divided per sample: every
// sample is exact, not a view-space step projected. The major axis advances `stride` pixels a
// step (from a per-pixel `jitter` offset). Each sample covers the ray's depth interval over
// its step and hits when that interval overlaps the stored surface's [d, d + thickness].
// With stride > 1 the hit is refined pixel by pixel over the last step.

// The ray in screen space, per pixel along the major axis.
struct DdaRay {
    // Start in pixels (permuted so that x is the major axis), and its step per pixel.
    p0: vec2<f32>,
    dp: vec2<f32>,
    // Homogeneous view point Q and k = 1 / w at the start, and their steps per pixel.
    q0: vec3<f32>,
    dq: vec3<f32>,
    k0: f32,
    dk: f32,
    permuted: bool,
    // The view-space ray, for the exact test.
    origin: vec3<f32>,
    dir: vec3<f32>,
};

fn dda_view_point(ray: DdaRay, t: f32) -> vec3<f32> {
    return (ray.q0 + ray.dq * t) / (ray.k0 + ray.dk * t);
}

fn dda_pixel(ray: DdaRay, t: f32) -> vec2<f32> {
    let p = ray.p0 + ray.dp * t;
    return select(p, p.yx, ray.permuted);
}

// What one sample found: the ray in front of the stored surface (or over the background), a
// candidate hit, or the ray behind the surface by more than the thickness.
const DDA_FRONT: u32 = 0u;
const DDA_HIT: u32 = 1u;
const DDA_BEHIND: u32 = 2u;

// Whether the ray over [t - half, t + half] meets the surface stored at the pixel at t; the
// gap is how far its nearest point lies behind that surface (0 when the interval spans it).
// Fills `hit` with the sample's UV whatever it finds.
fn dda_sample(ray: DdaRay, t: f32, half: f32, hit: ptr<function, Hit>) -> u32 {
    let pixel = dda_pixel(ray, t);
    let uv = pixel / screen_size();
    let a = -dda_view_point(ray, max(t - half, 0.0)).z;
    let b = -dda_view_point(ray, t + half).z;
    let ray_near = min(a, b);
    let ray_far = max(a, b);
    (*hit).fetches += 1u;
    (*hit).uv = uv;
    let d = load_depth(scene_depth, texel_at(uv));
    let surface = eye_depth(d);
    if ray_far < surface {
        return DDA_FRONT;
    }
    if ray_near > surface + ssr.thickness {
        return DDA_BEHIND;
    }
    (*hit).gap = max(ray_near - surface, 0.0);
    (*hit).distance = dda_crossing(ray, surface, max(t - half, 0.0), t + half);
    (*hit).found = true;
    return DDA_HIT;
}

// Where in [lo, hi] the ray's depth equals `surface` (eye depth): -Q.z / k is a ratio of
// affine functions of t, so the crossing solves a linear equation. Near the vanishing point
// one step spans metres of depth, and its middle would misplace the hit.
fn dda_crossing(ray: DdaRay, surface: f32, lo: f32, hi: f32) -> f32 {
    let den = ray.dq.z + surface * ray.dk;
    if abs(den) < 1e-12 {
        return 0.5 * (lo + hi);
    }
    return clamp(-(ray.q0.z + surface * ray.k0) / den, lo, hi);
}

// Refines the candidate `hit` of the stride ending at t to the first single pixel over the
// stride that passes the thickness test, if one does.
fn dda_refine(ray: DdaRay, t: f32, stride: f32, start: f32, hit: ptr<function, Hit>) {
    if stride <= 1.0 {
        return;
    }
    var fine = max(t - stride + 1.0, start);
    var refined: Hit;
    refined.fetches = (*hit).fetches;
    while fine < t {
        if dda_sample(ray, fine, 0.5, &refined) == DDA_HIT {
            *hit = refined;
            return;
        }
        fine += 1.0;
    }
    (*hit).fetches = refined.fetches;
}

fn dda_trace_ray(origin: vec3<f32>, dir: vec3<f32>, texel: vec2<i32>) -> Hit {
    var hit: Hit;
    let size = screen_size();
    let end = origin + dir * length_to_near_plane(origin, dir, 1.0e5);
    let h0 = camera.proj * vec4<f32>(origin, 1.0);
    let h1 = camera.proj * vec4<f32>(end, 1.0);
    var k1 = 1.0 / h1.w;
    var q1 = end * k1;
    let k0 = 1.0 / h0.w;
    let q0 = origin * k0;
    let uv0 = uv_from_ndc(h0.xy * k0);
    var uv1 = uv_from_ndc(h1.xy * k1);
    // Clip the far end to the screen: Q and k are affine in screen space, so they follow.
    let f = screen_exit_fraction(uv0, uv1);
    uv1 = mix(uv0, uv1, f);
    k1 = mix(k0, k1, f);
    q1 = mix(q0, q1, f);
    var p0 = uv0 * size;
    var p1 = uv1 * size;
    var delta = p1 - p0;
    if dot(delta, delta) < 1e-4 {
        return hit;
    }
    var ray: DdaRay;
    ray.permuted = abs(delta.x) < abs(delta.y);
    if ray.permuted {
        delta = delta.yx;
        p0 = p0.yx;
    }
    let step_dir = sign(delta.x);
    let inv_dx = step_dir / delta.x;
    ray.p0 = p0;
    ray.dp = vec2<f32>(step_dir, delta.y * inv_dx);
    ray.q0 = q0;
    ray.dq = (q1 - q0) * inv_dx;
    ray.k0 = k0;
    ray.dk = (k1 - k0) * inv_dx;
    ray.origin = origin;
    ray.dir = dir;
    let length_px = abs(delta.x);
    let stride = f32(ssr.stride);
    let start = 1.0 + pixel_noise(texel) * ssr.jitter * stride;

    var t = start;
    var iterations = 0u;
    // As in ssr/hiz.wgsl: the march stops at each candidate, which the exact test judges once,
    // out of the loop; a refused one resumes the march, up to MAX_REFUSALS times.
    var refusals = 0u;
    // Whether the last sample had the ray in front of the surface: a pass behind right after
    // it is a candidate too (`Hit::passed_behind`), for the exact test to prove. The origin
    // is visible water, in front of everything drawn there: a ray behind the surface at its
    // first sample met it within that first step (a contact hit at the hull's waterline).
    var was_front = true;
    loop {
        var candidate: Hit;
        var found = false;
        while t <= length_px && iterations < ssr.max_iterations {
            iterations += 1u;
            candidate = Hit();
            candidate.fetches = hit.fetches;
            let sample = dda_sample(ray, t, 0.5 * stride, &candidate);
            if sample == DDA_HIT || (sample == DDA_BEHIND && was_front && has_flag(SSR_EXACT)) {
                candidate.passed_behind = sample == DDA_BEHIND;
                candidate.found = true;
                found = true;
                break;
            }
            was_front = sample == DDA_FRONT;
            hit.fetches = candidate.fetches;
            t += stride;
        }
        if !found {
            break;
        }
        was_front = false;
        dda_refine(ray, t, stride, start, &candidate);
        let confirmed = confirm_hit(ray.origin, ray.dir, texel_at(candidate.uv), &candidate);
        hit.fetches = candidate.fetches;
        if confirmed {
            hit = candidate;
            break;
        }
        refusals += 1u;
        if refusals >= MAX_REFUSALS {
            break;
        }
        t += stride;
    }
    if !hit.found {
        return hit;
    }
    // `distance` holds the crossing's t until here.
    hit.distance = select(length(dda_view_point(ray, hit.distance) - origin), hit.exact_distance, hit.exact_distance > 0.0);
    return hit;
}
