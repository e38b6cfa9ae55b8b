// ssr/dispatch.wgsl: the trace pass's method (docs/method.md, "The trace pass"). Every trace
// module holds the three methods; `TRACE_METHOD`, a constant generated for each pipeline,
// picks one, and the others are compiled out.
//
// Hi-Z traces rays that leave the eye; rays coming toward it (view-space z rising) are traced
// by the screen-space DDA instead. A min-depth pyramid proves a cell empty only for a ray
// behind nothing in it; a ray toward the eye that passes in front of a near texel and then
// behind a farther one in the same coarse cell is skipped past it, which lost half the
// reflection of the hull seen from above (docs/method.md, "Hi-Z").

fn trace_ray(origin: vec3<f32>, dir: vec3<f32>, texel: vec2<i32>) -> Hit {
    switch TRACE_METHOD {
        case METHOD_LINEAR: {
            return linear_trace_ray(origin, dir, texel);
        }
        case METHOD_DDA: {
            return dda_trace_ray(origin, dir, texel);
        }
        default: {
            if dir.z > 0.0 {
                return dda_trace_ray(origin, dir, texel);
            }
            return hiz_trace_ray(origin, dir, texel);
        }
    }
}

// Whether the ray can hit anything at all: for Hi-Z, whether its screen path meets the
// pyramid's occupied bounds (a hit needs a drawn texel); the seed's march and the DDA always
// try. Rays toward the eye, which Hi-Z hands to the DDA, are tested the same way.
fn may_hit(origin: vec3<f32>, dir: vec3<f32>) -> bool {
    if TRACE_METHOD != METHOD_HIZ {
        return true;
    }
    let end = origin + dir * length_to_near_plane(origin, dir, 1.0e5);
    let span = occupied_span(project_uvz(origin).xy, project_uvz(end).xy);
    return span.x <= span.y;
}
