// ssr/dispatch.wgsl: the trace pass's method (docs/method.md, "The trace pass"). Every trace
// module holds the three methods; `TRACE_METHOD`, a constant generated for each pipeline,
// picks one, and the others are compiled out.
//
// Hi-Z traces every ray; those coming toward the eye (view-space z rising) it walks at the
// finest level only (ssr/hiz.wgsl), where the DDA traced them before: on llvmpipe a branch to
// the DDA cost every block its code, whichever way its rays went (docs/method.md, "Hi-Z").

fn trace_ray(origin: vec3<f32>, dir: vec3<f32>, texel: vec2<i32>) -> Hit {
    switch TRACE_METHOD {
        case METHOD_LINEAR: {
            return linear_trace_ray(origin, dir, texel);
        }
        case METHOD_DDA: {
            return dda_trace_ray(origin, dir, texel);
        }
        default: {
            return hiz_trace_ray(origin, dir, texel);
        }
    }
}

// Whether the ray can hit anything at all: for Hi-Z, whether its screen path meets the
// pyramid's occupied bounds (a hit needs a drawn texel; `bounds`, `pyramid_layout.occupied`
// or `stored_bounds()`); the seed's march and the DDA always try.
fn may_hit(origin: vec3<f32>, dir: vec3<f32>, bounds: vec4<f32>) -> bool {
    if TRACE_METHOD != METHOD_HIZ {
        return true;
    }
    let end = origin + dir * length_to_near_plane(origin, dir, 1.0e5);
    let span = occupied_span(project_uvz(origin).xy, project_uvz(end).xy, bounds);
    return span.x <= span.y;
}
