//! The renderer's life cycle: several sizes in turn, refusal of a zero size, settings
//! changes, validation cleanliness.

mod common;

use common::context;
use water_ssr::{Camera, FrameInput, Offscreen, Renderer, RendererConfig, Scene, SizeError, SsrSettings, OFFSCREEN_FORMAT};

fn frame() -> FrameInput {
    FrameInput { camera: Camera::default(), time: 1.5 }
}

#[test]
fn one_renderer_renders_at_three_sizes_in_turn() {
    let ctx = context();
    let config = RendererConfig { size: (96, 64), output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).unwrap();
    // Textures alive in wgpu itself (not the renderer's own bookkeeping), after each size.
    let live_textures = || ctx.instance.generate_report().map(|r| r.hub.textures.num_kept_from_user);
    let mut after_first = None;
    for size in [(96, 64), (200, 120), (64, 160)] {
        let target = Offscreen::new(&ctx.device, size).unwrap();
        target.render(&ctx, &mut renderer, &frame()).unwrap();
        assert_eq!(renderer.size(), size);
        let image = target.read(&ctx).unwrap();
        assert_eq!((image.width, image.height), size);
        let (reflection, _) = water_ssr::offscreen::read_debug(&ctx, &renderer).unwrap().unwrap();
        assert_eq!((reflection.width, reflection.height), size, "debug targets follow the size");
        // The sky fills the top row and the water the bottom row at the default camera.
        let (top, bottom) = (image.pixel(size.0 / 2, 0), image.pixel(size.0 / 2, size.1 - 1));
        assert!(top[2] > top[0] && bottom[2] > bottom[0], "sky and water are blue: {top:?} {bottom:?}");
        drop(target);
        let live = live_textures();
        assert!(live.is_some(), "wgpu reports live resources on this backend");
        assert_eq!(*after_first.get_or_insert(live), live, "old targets are dropped on resize");
    }
    common::assert_clean(&ctx);
}

#[test]
fn a_zero_size_is_refused_with_a_typed_error() {
    let ctx = context();
    let config = RendererConfig { size: (64, 48), output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).unwrap();
    for size in [(0, 48), (64, 0), (0, 0)] {
        assert_eq!(renderer.resize(size), Err(SizeError::Zero { width: size.0, height: size.1 }));
        assert_eq!(renderer.size(), (64, 48), "a refused resize leaves the renderer as it was");
        assert!(matches!(Offscreen::new(&ctx.device, size), Err(SizeError::Zero { .. })));
    }
    let too_big = ctx.device.limits().max_texture_dimension_2d + 1;
    assert!(matches!(renderer.resize((too_big, 4)), Err(SizeError::TooLarge { .. })));
    let config = RendererConfig { size: (0, 10), ..config };
    let err = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).err().expect("zero size refused");
    assert!(err.to_string().contains("0x10"), "{err}");
    // Still renders after the refusals.
    let target = Offscreen::new(&ctx.device, (64, 48)).unwrap();
    target.render(&ctx, &mut renderer, &frame()).unwrap();
    common::assert_clean(&ctx);
}

#[test]
fn invalid_settings_are_refused_by_the_renderer() {
    let ctx = context();
    let config = RendererConfig { size: (32, 32), output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let bad = SsrSettings { step_size: f32::NAN, ..SsrSettings::default() };
    let err = Renderer::new(&ctx, config, Scene::default(), bad.clone()).err().expect("refused");
    assert!(err.to_string().contains("ssr.step_size"), "{err}");
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).unwrap();
    assert_eq!(renderer.set_ssr(bad).unwrap_err().field, "ssr.step_size");
    let mut water = Scene::default().water;
    water.waves[1].wavelength = 0.0;
    assert_eq!(renderer.set_water(water).unwrap_err().field, "water.waves[1].wavelength");
    let scene = Scene { boat: water_ssr::Mesh::default(), ..Scene::default() };
    assert!(matches!(Renderer::new(&ctx, config, scene, SsrSettings::default()), Err(water_ssr::RendererError::EmptyMesh)));
    common::assert_clean(&ctx);
}

/// The render loop's timings (wgpu-profiler): frames are ended without waiting, several stay
/// in flight, and the newest finished one is read back late; every pass is named in
/// recording order, and they fit in the frame's span.
#[test]
fn pass_timings_are_read_back_without_waiting_and_in_order() {
    let ctx = context();
    let config = RendererConfig { size: (96, 64), output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).unwrap();
    let target = Offscreen::new(&ctx.device, (96, 64)).unwrap();
    let submit = |renderer: &mut Renderer| {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(&mut encoder, target.view(), &frame());
        ctx.queue.submit([encoder.finish()]);
        renderer.end_frame();
    };
    // Three frames in flight, none read: nothing blocks and nothing is lost.
    for _ in 0..3 {
        submit(&mut renderer);
        let _ = renderer.poll_timings();
    }
    if !renderer.has_timestamps() {
        assert!(renderer.read_timings().is_none(), "no timings without timestamp queries");
        return;
    }
    let t = renderer.read_timings().expect("the last frame's timings once the GPU is done");
    let names: Vec<&str> = t.passes.iter().map(|p| p.0).collect();
    assert_eq!(names, water_ssr::PASS_NAMES, "every pass, in recording order");
    assert_eq!(t.starts_ms.len(), t.passes.len());
    assert!(t.starts_ms.windows(2).all(|w| w[0] <= w[1]), "passes start in recording order: {:?}", t.starts_ms);
    for ((name, ms), start) in t.passes.iter().zip(&t.starts_ms) {
        assert!(*ms >= 0.0 && start + ms <= t.span_ms + 1e-6, "{name}: {start} + {ms} ms within the span {}", t.span_ms);
    }
    assert!(renderer.poll_timings().is_none(), "every ended frame was read: nothing newer");
    common::assert_clean(&ctx);
}
