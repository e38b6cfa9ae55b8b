// ssr/linear.wgsl: the seed's view-space linear march (docs/method.md, "Linear march").
//
// r = reflect(v, n) in view space; `max_steps` steps of `step_size` along it; every sample
// is projected to UV, the stored surface's view z is rebuilt from the depth target with the
// inverse projection, and a sample hits when |z(x) - d(x_s)| < bias. After the first hit a
// binary search halves the step, moving forward while the ray is in front of the surface and
// back otherwise, until |z - d| < refine_bias or `refine_steps` run out. Reach is
// `max_steps * step_size` metres; a miss pays every step.
//
// Off-screen samples read nothing when SSR_REJECT_OFFSCREEN is set (the seed's black
// clamp-to-border, done in code because WebGPU has no border address mode); without it they
// read the nearest edge texel, as a clamp-to-edge sampler would.

// View z of the scene surface seen at `uv`; very far when there is none to read.
fn linear_scene_z(uv: vec2<f32>) -> f32 {
    if has_flag(SSR_REJECT_OFFSCREEN) && !inside_unit_square(uv) {
        return -3.4e38;
    }
    return view_z_from_depth(camera.inv_proj, uv, load_depth(scene_depth, texel_at(uv)));
}

fn linear_trace_ray(origin: vec3<f32>, dir: vec3<f32>, texel: vec2<i32>) -> Hit {
    var hit: Hit;
    var step = dir * ssr.step_size;
    var p = origin;
    let near = camera.eye.w;
    var gap = 0.0;
    for (var i = 0u; i < ssr.max_steps; i++) {
        p += step;
        if p.z > -near {
            return hit; // behind the eye: nothing on screen can be hit any more
        }
        let uv = project_uvz(p).xy;
        if has_flag(SSR_REJECT_OFFSCREEN) && !inside_unit_square(uv) {
            continue;
        }
        hit.fetches += 1u;
        gap = abs(p.z - linear_scene_z(uv));
        if gap < ssr.bias {
            hit.found = true;
            break;
        }
    }
    if !hit.found {
        return hit;
    }
    for (var j = 0u; j < ssr.refine_steps; j++) {
        let diff = p.z - linear_scene_z(project_uvz(p).xy);
        hit.fetches += 1u;
        gap = abs(diff);
        if gap < ssr.refine_bias {
            break;
        }
        step *= 0.5;
        // In front of the surface (nearer the eye): not there yet, go on; else step back.
        p += select(-step, step, diff > 0.0);
    }
    hit.uv = project_uvz(p).xy;
    hit.gap = gap;
    hit.distance = length(p - origin);
    return hit;
}
