//! The path without compute shaders or storage buffers (a browser's WebGL2), on the native
//! adapter: the device is asked for WebGL2's limits (`LimitsRequest::WebGl2`), so that wgpu
//! validates every pass against them (no storage buffer, no compute pipeline, WebGL2's
//! attachment and binding counts), and the passes build their WebGL2 variants (no pyramid, no
//! storage bindings, depth read as float). It must draw what the full path draws with the
//! same settings, refuse Hi-Z saying why, and raise no validation error (docs/web.md,
//! "WebGL2").

mod common;

use common::{assert_clean, context, render, Frame, SIZE};
use water_ssr::{Camera, Capabilities, Fallback, GpuContext, LimitsRequest, Renderer, RendererConfig, Scene, SsrSettings, TraceMethod};

fn webgl2_context() -> GpuContext {
    water_ssr_test_support::install_log_capture();
    GpuContext::new_headless_with(LimitsRequest::WebGl2).expect("a GPU adapter (lavapipe: mesa-vulkan-drivers)")
}

/// Channel values that differ between two RGBA8 images, and the largest difference.
fn differences(a: &Frame, b: &Frame) -> (usize, u8) {
    let pairs = a.color.data.iter().zip(&b.color.data);
    let differing = pairs.clone().filter(|(x, y)| x != y).count();
    (differing, pairs.map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0))
}

fn mean_flip(a: &Frame, b: &Frame) -> f64 {
    let rgb = |f: &Frame| f.color.data.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect::<Vec<u8>>();
    let (w, h) = SIZE;
    let map = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(a)),
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(b)),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let values = map.to_vec();
    values.iter().map(|&v| f64::from(v)).sum::<f64>() / values.len() as f64
}

#[test]
fn webgl2_limits_turn_compute_off_and_read_depth_as_float() {
    let ctx = webgl2_context();
    let caps = ctx.capabilities();
    assert!(!caps.compute && caps.float_depth, "{caps:?}");
    assert_eq!(ctx.device.limits().max_storage_buffers_per_shader_stage, 0);
    assert_eq!(caps.methods(), [TraceMethod::Linear, TraceMethod::Dda]);
    assert!(!caps.exact_hits(), "the exact test needs storage buffers, whatever the primitive index");
    let full = context().capabilities();
    assert!(full.compute && !full.float_depth, "lavapipe on Vulkan has everything: {full:?}");
    assert_eq!(full.methods(), TraceMethod::ALL);
}

#[test]
fn hiz_is_refused_saying_why_and_the_renderer_keeps_its_method() {
    let ctx = webgl2_context();
    let config = RendererConfig { size: SIZE, output_format: water_ssr::OFFSCREEN_FORMAT, debug_outputs: false };
    let hiz = SsrSettings { method: TraceMethod::HiZ, ..SsrSettings::default() };
    let e = Renderer::new(&ctx, config, Scene::default(), hiz.clone()).err().expect("Hi-Z must be refused without compute");
    let message = e.to_string();
    assert!(message.contains("ssr.method") && message.contains("hiz") && message.contains("no compute shaders"), "{message}");
    let dda = SsrSettings { method: TraceMethod::Dda, ..SsrSettings::default() };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), dda).expect("dda runs without compute");
    let e = renderer.set_ssr(hiz).expect_err("Hi-Z must be refused by set_ssr too");
    assert_eq!(e.field, "ssr.method");
    assert_eq!(renderer.ssr().method, TraceMethod::Dda);
    assert!(renderer.water_targets().ssr.pyramid.is_none(), "no pyramid is built without compute");
    assert_clean(&ctx);
}

/// Renders `ssr` at t = 0 from the default camera on both paths; returns the measured
/// differences (channels differing, largest difference, mean FLIP).
fn both_paths(full: &GpuContext, webgl2: &GpuContext, ssr: &SsrSettings) -> (usize, u8, f64) {
    let scene = Scene::default();
    let a = render(full, &scene, ssr, Camera::default(), SIZE);
    let b = render(webgl2, &scene, ssr, Camera::default(), SIZE);
    let (differing, largest) = differences(&a, &b);
    let flip = mean_flip(&a, &b);
    eprintln!(
        "{:?} {:?} {:?}: {differing} channels differ, by at most {largest}; mean FLIP {flip:.6}",
        ssr.method, ssr.resolution, ssr.fallback
    );
    let hits = |f: &Frame| f.reflection.data.chunks_exact(4).filter(|p| p[3] > 0.0).count();
    assert!(hits(&a) > 500, "the default view must reflect the boat for a meaningful comparison: {} px", hits(&a));
    (differing, largest, flip)
}

/// The methods that run without compute draw the same image there as on the full path with
/// the exact test off (which the WebGL2 path cannot run): measured on lavapipe, bit for bit
/// the same at full and half resolution and with the planar fallback.
#[test]
fn without_compute_linear_and_dda_draw_what_the_full_path_draws() {
    let (full, webgl2) = (context(), webgl2_context());
    for method in Capabilities::WEBGL2.methods() {
        let mut ssr = SsrSettings { method, ..SsrSettings::default() };
        ssr.validation.exact = false;
        let (differing, largest, flip) = both_paths(&full, &webgl2, &ssr);
        assert_eq!((differing, largest), (0, 0), "{method}: mean FLIP {flip}");
    }
    let mut ssr = SsrSettings { method: TraceMethod::Dda, resolution: water_ssr::TraceResolution::Half, ..SsrSettings::default() };
    ssr.validation.exact = false;
    assert_eq!(both_paths(&full, &webgl2, &ssr).0, 0, "half resolution");
    let ssr = SsrSettings { fallback: Fallback::Planar, ..ssr };
    assert_eq!(both_paths(&full, &webgl2, &ssr).0, 0, "half resolution with the planar fallback");
    assert_clean(&full);
    assert_clean(&webgl2);
}

/// Every debug view but the pyramid's (which has no pyramid to show there) of a dda frame,
/// drawn by the debug-view pass with WebGL2's limits (no storage binding, depth read as float).
fn debug_views(ctx: &GpuContext, ssr: &SsrSettings) -> Vec<Vec<u8>> {
    use water_ssr::passes::debug_view::{DebugView, DebugViewFrame, DebugViewPass};
    use water_ssr::targets::Target;
    let (camera, format) = (Camera::default(), water_ssr::OFFSCREEN_FORMAT);
    let config = RendererConfig { size: SIZE, output_format: format, debug_outputs: true };
    let mut renderer = Renderer::new(ctx, config, Scene::default(), ssr.clone()).unwrap();
    let output = Target::new(&ctx.device, "WebGl2Test::output", SIZE, format);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    renderer.render(&mut encoder, &output.view, &water_ssr::FrameInput { camera, time: 0.0 });
    ctx.queue.submit([encoder.finish()]);
    let pass = DebugViewPass::new(&ctx.device, format);
    let bindings = pass.bind(&ctx.device, &output.view, &renderer);
    let views = DebugView::ALL.into_iter().filter(|&v| v != DebugView::Pyramid);
    views
        .map(|view| {
            let target = Target::new(&ctx.device, "WebGl2Test::view", SIZE, format);
            pass.prepare(
                &ctx.queue,
                &bindings,
                &DebugViewFrame { view, camera: &camera, size: SIZE, ssr, pyramid_level: 0, probe_region: renderer.probe_region() },
            );
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            pass.record(&mut encoder, &bindings, &target.view);
            ctx.queue.submit([encoder.finish()]);
            water_ssr::readback::read_rgba8(&ctx.device, &ctx.queue, &target.texture).unwrap().data
        })
        .collect()
}

#[test]
fn without_compute_the_debug_views_show_what_the_full_path_shows() {
    let (full, webgl2) = (context(), webgl2_context());
    let mut ssr = SsrSettings { method: TraceMethod::Dda, ..SsrSettings::default() };
    ssr.validation.exact = false;
    let (a, b) = (debug_views(&full, &ssr), debug_views(&webgl2, &ssr));
    assert_eq!(a.len(), water_ssr::passes::debug_view::DebugView::ALL.len() - 1);
    for (i, (a, b)) in a.iter().zip(&b).enumerate() {
        assert!(a.iter().any(|&v| v != a[0]), "view {i} is blank: a meaningless comparison");
        assert!(a == b, "view {i} differs without compute");
    }
    assert_clean(&full);
    assert_clean(&webgl2);
}
