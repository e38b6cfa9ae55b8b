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
// or `stored_bounds()`), and it does not start beyond everything drawn going away from the
// eye (`beyond_the_scene`); the seed's march and the DDA always try.
fn may_hit(origin: vec3<f32>, dir: vec3<f32>, bounds: vec4<f32>) -> bool {
    if TRACE_METHOD != METHOD_HIZ {
        return true;
    }
    if beyond_the_scene(origin, dir) {
        return false;
    }
    let end = origin + dir * length_to_near_plane(origin, dir, 1.0e5);
    let span = occupied_span(project_uvz(origin).xy, project_uvz(end).xy, bounds);
    return span.x <= span.y;
}

// Whether the view-space ray starts farther than the scene's far bound (`ssr.scene_far`,
// everything drawn, hidden parts included; 0 = unknown) by more than the thickness and the
// depth slack, going away from the eye. Its depth then only grows: it is behind every stored
// surface by more than the thickness (no hit), in front of none (no near pass), and it meets
// no triangle (the exact test proves no candidate), so Hi-Z would find nothing: from the
// default camera, the water seen beyond the boat, whose rays climb the screen through it.
fn beyond_the_scene(origin: vec3<f32>, dir: vec3<f32>) -> bool {
    let far = ssr.scene_far;
    return far > 0.0 && dir.z <= 0.0 && -origin.z > far + ssr.thickness + depth_slack(far);
}
