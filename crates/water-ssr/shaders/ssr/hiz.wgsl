// ssr/hiz.wgsl: hierarchical tracing over a min-depth pyramid (docs/method.md, "Hi-Z").
//
// After Uludag, "Hi-Z Screen-Space Cone-Traced Reflections" (GPU Pro 5, 2014) and the
// traversal of AMD FidelityFX SSSR. The ray is a segment in (screen UV, NDC depth), which is
// a straight line because projection maps lines to lines; it runs from the pixel centre to
// the screen edge (or the near plane). Each pyramid texel holds the nearest depth of its
// footprint, so a ray in front of it crosses the whole cell without touching anything:
// - in front of the cell's min depth, it advances to the cell's boundary (or, for a ray
//   going away from the eye, to the depth plane if that comes first) and climbs a level
//   when it crossed the cell;
// - behind it, it descends a level;
// - behind the stored depth at the finest level it has hit, if by at most `thickness`;
//   a ray that passed behind a thicker surface steps on beside it at the finest level,
//   unless it was in front of everything just before: then it may have crossed a surface
//   too steep or thin to own that texel, and the exact test judges it (`Hit::passed_behind`);
// - in front of the finest stored surface across a texel, but leaving it within the depth
//   slack of that surface, it is a near pass, which the exact test judges (`Hit::near_front`).
// The walk covers only the part of the segment inside the pyramid's occupied bounds (the
// screen rectangle of everything drawn); the first `hiz_start_steps` cells are walked at the
// finest level, for contact hits next to the origin; `max_iterations` caps the loop. Rays
// toward the eye walk the finest level only: a min pyramid proves a cell empty only for a ray
// behind nothing in it, and a ray toward the eye that passes in front of a near texel and then
// behind a farther one in the same coarse cell would be skipped past it (from above, half the
// hull's reflection).

// The ray: start (uv, z) and its change over the whole segment t in [0, 1].
struct HizRay {
    a: vec3<f32>,
    d: vec3<f32>,
};

fn hiz_at(ray: HizRay, t: f32) -> vec3<f32> {
    return ray.a + ray.d * t;
}

fn hiz_level_size(level: u32) -> vec2<f32> {
    return vec2<f32>(pyramid_layout.levels[level].yz);
}

// Whether the ray at `p` lies behind `surface_z`, the finest stored surface of its texel;
// fills `hit` (a candidate for the exact test) when it does and the gap is within the
// thickness. `exit_z` is the ray's depth where it leaves the texel: the gap is measured from
// the ray's nearest depth over the texel, so that a ray toward the eye, which crosses the
// surface inside the texel, has none. The depth is the one the walk fetched for the cell:
// at the finest level the cell is the texel, and fetching it again cost every step of every
// ray twice over on llvmpipe, which runs a branch's code for a whole block of pixels.
fn hiz_finest_test(p: vec3<f32>, exit_z: f32, surface_z: f32, hit: ptr<function, Hit>) -> bool {
    if p.z < surface_z {
        return false;
    }
    let gap = eye_depth(min(p.z, exit_z)) - eye_depth(surface_z);
    if gap <= ssr.thickness && surface_z < 1.0 {
        (*hit).uv = p.xy;
        (*hit).gap = max(gap, 0.0);
        (*hit).found = true;
    }
    return true;
}

// Whether the ray, in front of the finest stored surface across its texel, leaves the texel
// (at `exit`) within the depth slack of that surface: a near pass (`Hit::near_front`), which
// the exact test judges. Far away one pixel spans more depth than that, and the surface a
// sample stands for can reach a ray that passes in front of the sample itself; measured at
// 640x360, far-away's Hi-Z avoidable misses 1.4% -> 0.8%.
fn hiz_near_pass(exit: vec3<f32>, surface_z: f32) -> bool {
    if !has_flag(SSR_EXACT) || surface_z >= 1.0 {
        return false;
    }
    let surface = eye_depth(surface_z);
    return surface - eye_depth(exit.z) < depth_slack(surface);
}

fn hiz_trace_ray(origin: vec3<f32>, dir: vec3<f32>, texel: vec2<i32>) -> Hit {
    var hit: Hit;
    let size = screen_size();
    let end = origin + dir * length_to_near_plane(origin, dir, 1.0e5);
    var a = project_uvz(origin);
    // Start at the pixel centre, where the trace's data was rasterised.
    a = vec3<f32>((vec2<f32>(texel) + 0.5) / size, a.z);
    // Not clamped: depth past the far plane keeps the segment straight.
    let b = project_uvz(end);
    let f = screen_exit_fraction(a.xy, b.xy);
    var ray: HizRay;
    ray.a = a;
    ray.d = (b - a) * f;
    let extent_px = abs(ray.d.xy) * size;
    let major = max(extent_px.x, extent_px.y);
    if major < 0.5 {
        return hit;
    }
    // One finest texel along the major axis, in t.
    let texel_t = 1.0 / major;
    let inv_d = vec2<f32>(
        select(1.0 / ray.d.x, 3.4e38, abs(ray.d.x) < 1e-12),
        select(1.0 / ray.d.y, 3.4e38, abs(ray.d.y) < 1e-12),
    );
    let step_sign = select(vec2<f32>(0.0), vec2<f32>(1.0), ray.d.xy > vec2<f32>(0.0));
    // Only the part of the path over something drawn can hit: most rays over open water
    // never cross it and cost nothing more.
    let span = occupied_span(ray.a.xy, ray.a.xy + ray.d.xy, stored_bounds());
    if span.x > span.y {
        return hit;
    }

    var t = span.x;
    // Rays toward the eye never climb (see the header).
    let top = select(i32(ssr.pyramid_levels) - 1, 0, dir.z > 0.0);
    var level = 0;
    var iterations = 0u;
    // The march stops at each candidate, which the exact test then judges once, out of the
    // loop: llvmpipe runs a branch for every pixel of a block when any of them takes it, and
    // inside the loop that was every step (the trace cost 4.6x). A refused candidate resumes
    // the march past its texel, up to MAX_REFUSALS times.
    var refusals = 0u;
    var resume = 0.0;
    // As in ssr/dda.wgsl: a pass behind a thick surface right after the ray was in front of
    // everything is a candidate too, for the exact test to prove (`Hit::passed_behind`); the
    // origin is visible water, in front of everything drawn there.
    var was_front = true;
    loop {
    while iterations < ssr.max_iterations && t <= span.y {
        iterations += 1u;
        let p = hiz_at(ray, t);
        let cells = hiz_level_size(u32(level));
        let cell = floor(p.xy * cells);
        let surface_z = pyramid_depth(vec2<u32>(clamp(cell, vec2<f32>(0.0), cells - 1.0)), u32(level));
        hit.fetches += 1u;
        // The cell's far boundaries along the ray, nudged a hundredth of a texel past them.
        let boundary = (cell + step_sign) / cells;
        let t_xy = (boundary - ray.a.xy) * inv_d;
        let t_cell = min(t_xy.x, t_xy.y) + 0.01 * texel_t;
        if p.z < surface_z {
            var t_plane = 3.4e38;
            if ray.d.z > 0.0 {
                t_plane = (surface_z - ray.a.z) / ray.d.z;
            }
            if t_plane < t_cell {
                // The ray reaches the nearest surface of this cell inside it.
                t = max(t, t_plane);
                if level == 0 {
                    let q = hiz_at(ray, t);
                    if hiz_finest_test(q, q.z, surface_z, &hit) && hit.found {
                        resume = t_cell;
                        break;
                    }
                    t = t_cell;
                } else {
                    level -= 1;
                }
            } else {
                if level == 0 && hiz_near_pass(hiz_at(ray, t_cell), surface_z) {
                    hit.uv = p.xy;
                    hit.passed_behind = true;
                    hit.near_front = true;
                    hit.found = true;
                    resume = t_cell;
                    break;
                }
                t = t_cell;
                was_front = true;
                // The first cells are walked at the finest level: contact hits next to the
                // origin, where climbing would overshoot them.
                if iterations > ssr.hiz_start_steps {
                    level = min(level + 1, top);
                }
            }
        } else if level == 0 {
            // Behind the finest stored surface: a hit, or a pass behind a thick one.
            if hiz_finest_test(p, hiz_at(ray, t_cell).z, surface_z, &hit) {
                if !hit.found && was_front && has_flag(SSR_EXACT) {
                    hit.uv = p.xy;
                    hit.passed_behind = true;
                    hit.found = true;
                }
                if hit.found {
                    resume = t_cell;
                    break;
                }
            }
            was_front = false;
            t = t_cell;
        } else {
            level -= 1;
        }
    }
    if !hit.found || confirm_hit(origin, dir, texel_at(hit.uv), &hit) {
        break;
    }
    hit.found = false;
    hit.passed_behind = false;
    hit.near_front = false;
    was_front = false;
    refusals += 1u;
    if refusals >= MAX_REFUSALS {
        break;
    }
    t = resume;
    level = 0;
    }
    if hit.found {
        hit.distance = select(length(unproject(hit.uv, hiz_at(ray, t).z) - origin), hit.exact_distance, hit.exact_distance > 0.0);
    }
    return hit;
}
