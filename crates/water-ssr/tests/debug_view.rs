//! The debug views: names, the uniform and its generated WGSL constants, and what each view
//! shows (the final image exactly; the others where they should differ; hit mask, coverage,
//! fetch heat, depth and normals decoded against the renderer's own data).

mod common;

use common::context;
use water_ssr::passes::debug_view::{DebugView, DebugViewFrame, DebugViewPass, DebugViewUniform};
use water_ssr::readback::{read_rgba8, Image};
use water_ssr::targets::Target;
use water_ssr::{Camera, FrameInput, GpuContext, Renderer, RendererConfig, Scene, SsrSettings, TraceMethod, OFFSCREEN_FORMAT};

const SIZE: (u32, u32) = (96, 64);

/// A frame with debug outputs, and every view of it: in sRGB (as a window shows it) and in
/// linear 8-bit (for decoding the values).
struct Views {
    color: Image<u8>,
    reflection: Image<f32>,
    aux: Image<f32>,
    srgb: Vec<Image<u8>>,
    linear: Vec<Image<u8>>,
}

fn render_views(ctx: &GpuContext, scene: Scene, ssr: SsrSettings) -> Views {
    let camera = Camera::default();
    let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(ctx, config, scene, ssr.clone()).unwrap();
    let output = Target::new(&ctx.device, "DebugViewTest::output", SIZE, OFFSCREEN_FORMAT);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    renderer.render(&mut encoder, &output.view, &FrameInput { camera, time: 0.0 });
    ctx.queue.submit([encoder.finish()]);
    let color = read_rgba8(&ctx.device, &ctx.queue, &output.texture).unwrap();
    let (reflection, aux) = water_ssr::offscreen::read_debug(ctx, &renderer).unwrap().unwrap();
    let draw_all = |format| {
        let pass = DebugViewPass::new(&ctx.device, format);
        let bindings = pass.bind(&ctx.device, &output.view, &renderer);
        DebugView::ALL
            .iter()
            .map(|&view| {
                let target = Target::new(&ctx.device, "DebugViewTest::view", SIZE, format);
                pass.prepare(
                    &ctx.queue,
                    &bindings,
                    &DebugViewFrame {
                        view,
                        camera: &camera,
                        size: SIZE,
                        ssr: &ssr,
                        pyramid_level: 2,
                        probe_region: renderer.probe_region(),
                    },
                );
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                pass.record(&mut encoder, &bindings, &target.view);
                ctx.queue.submit([encoder.finish()]);
                read_rgba8(&ctx.device, &ctx.queue, &target.texture).unwrap()
            })
            .collect::<Vec<_>>()
    };
    let srgb = draw_all(OFFSCREEN_FORMAT);
    let linear = draw_all(wgpu::TextureFormat::Rgba8Unorm);
    common::assert_clean(ctx);
    Views { color, reflection, aux, srgb, linear }
}

fn view_index(view: DebugView) -> usize {
    DebugView::ALL.iter().position(|v| *v == view).unwrap()
}

fn pixels(size: (u32, u32)) -> impl Iterator<Item = (u32, u32)> {
    (0..size.1).flat_map(move |y| (0..size.0).map(move |x| (x, y)))
}

fn near(a: [u8; 4], rgb: [f32; 3]) -> bool {
    (0..3).all(|i| (f32::from(a[i]) - rgb[i] * 255.0).abs() <= 1.5)
}

#[test]
fn names_round_trip_and_uniform_matches_wgsl() {
    for v in DebugView::ALL {
        assert_eq!(DebugView::from_name(v.name()), Some(v));
        assert!(!v.description().is_empty());
    }
    assert_eq!(DebugView::from_name("nope"), None);
    assert_eq!(std::mem::size_of::<DebugViewUniform>(), 64 + 48);
    let ssr = SsrSettings { max_steps: 50, step_size: 0.2, refine_steps: 6, ..Default::default() };
    let u = DebugViewUniform::new(&DebugViewFrame {
        view: DebugView::FetchHeat,
        camera: &Camera::default(),
        size: SIZE,
        ssr: &ssr,
        pyramid_level: 0,
        probe_region: [0.0, 0.0, 1.0, 1.0],
    });
    assert_eq!((u.mode, u.max_fetches, u.max_distance), (4, 56.0, 10.0));
    let no_refine = SsrSettings { refine: false, ..ssr };
    let u = DebugViewUniform::new(&DebugViewFrame {
        view: DebugView::Final,
        camera: &Camera::default(),
        size: SIZE,
        ssr: &no_refine,
        pyramid_level: 0,
        probe_region: [0.0, 0.0, 1.0, 1.0],
    });
    assert_eq!((u.mode as usize, u.max_fetches), (view_index(DebugView::Final), 50.0));
    let constants = DebugView::wgsl_constants();
    for (i, v) in DebugView::ALL.iter().enumerate() {
        let name = v.name().replace('-', "_").to_uppercase();
        assert!(constants.contains(&format!("const VIEW_{name}: u32 = {i}u;")), "{constants}");
    }
}

/// The share of the `region` pixels where `a` and `b` differ by more than 2 levels in a
/// channel.
fn differing_share(a: &Image<u8>, b: &Image<u8>, region: &[bool]) -> f64 {
    let differ = |i: usize| (0..3).any(|c| a.data[4 * i + c].abs_diff(b.data[4 * i + c]) > 2);
    let inside: Vec<usize> = (0..region.len()).filter(|&i| region[i]).collect();
    inside.iter().filter(|&&i| differ(i)).count() as f64 / inside.len().max(1) as f64
}

#[test]
fn final_view_is_the_renderer_output_and_the_others_differ_where_they_should() {
    let ctx = context();
    let v = render_views(&ctx, Scene::default(), SsrSettings::default());
    assert_eq!(v.srgb[0], v.color, "the final view must reproduce the image exactly");
    let n = (SIZE.0 * SIZE.1) as usize;
    let water: Vec<bool> = (0..n).map(|i| v.aux.data[4 * i] >= 0.5).collect();
    // Where something was drawn (not the sky): the top rows of the default view are sky.
    let drawn: Vec<bool> = (0..n).map(|i| water[i] || v.linear[view_index(DebugView::Depth)].data[4 * i] > 0).collect();
    assert!(water.iter().filter(|&&w| w).count() > n / 4, "the default view shows water");
    for (k, view) in DebugView::ALL.iter().enumerate().skip(1) {
        // Water-only quantities replace the water; the geometric views replace everything
        // drawn. Measured: every one of those pixels changes, in every view; 95% must, so
        // that a view showing the final image, or only tinting it, fails.
        let region = if view.needs_debug_outputs() { &water } else { &drawn };
        let share = differing_share(&v.srgb[k], &v.color, region);
        eprintln!("{view:?}: {:.0}% of its pixels differ from the final image", 100.0 * share);
        assert!(share >= 0.95, "{view:?} differs from the final image at only {:.0}% of the pixels it shows", 100.0 * share);
    }
}

#[test]
fn hit_mask_and_coverage_follow_the_trace_data() {
    let ctx = context();
    let v = render_views(&ctx, Scene::default(), SsrSettings::default());
    let (mask, coverage) = (&v.linear[view_index(DebugView::HitMask)], &v.linear[view_index(DebugView::Coverage)]);
    let (mut hits, mut misses) = (0, 0);
    for (x, y) in pixels(SIZE) {
        let (m, c) = (mask.pixel(x, y), coverage.pixel(x, y));
        if v.aux.pixel(x, y)[0] < 0.5 {
            assert!(m[0] == m[1] && m[1] == m[2], "non-water pixel ({x},{y}) must be grey context, got {m:?}");
            continue;
        }
        let a = v.reflection.pixel(x, y)[3];
        if a > 0.0 {
            hits += 1;
            assert!(near(m, [0.1, 0.8, 0.1]), "hit at ({x},{y}) must be green, got {m:?}");
        } else {
            misses += 1;
            assert!(near(m, [0.8, 0.08, 0.05]), "miss at ({x},{y}) must be red, got {m:?}");
        }
        assert!(near(c, [a; 3]), "coverage at ({x},{y}) must be {a}, got {c:?}");
    }
    assert!(hits > 20 && misses > 20, "the default view reflects the boat on some water: {hits} hits, {misses} misses");
}

#[test]
fn fetch_heat_is_the_bottom_of_the_scale_without_tracing() {
    let ctx = context();
    let off = render_views(&ctx, Scene::default(), SsrSettings { enabled: false, ..Default::default() });
    // The linear march reads depth on every water pixel (Hi-Z skips the rays whose path
    // misses the boat, most of them here).
    let on = render_views(&ctx, Scene::default(), SsrSettings { method: TraceMethod::Linear, ..Default::default() });
    let heat = view_index(DebugView::FetchHeat);
    let water: Vec<(u32, u32)> = pixels(SIZE).filter(|&(x, y)| off.aux.pixel(x, y)[0] >= 0.5).collect();
    assert!(!water.is_empty());
    for &(x, y) in &water {
        assert!(near(off.linear[heat].pixel(x, y), [0.02, 0.02, 0.25]), "({x},{y}) traced nothing");
    }
    let warm = water.iter().filter(|&&(x, y)| !near(on.linear[heat].pixel(x, y), [0.02, 0.02, 0.25])).count();
    assert!(warm * 2 > water.len(), "tracing must show fetches on most water: {warm} of {}", water.len());
}

#[test]
fn depth_view_is_black_for_the_sky_and_brighter_when_nearer() {
    let ctx = context();
    let v = render_views(&ctx, Scene::default(), SsrSettings::default());
    let depth = &v.linear[view_index(DebugView::Depth)];
    let (cx, w, h) = (SIZE.0 / 2, SIZE.0, SIZE.1);
    assert_eq!(depth.pixel(cx, 0)[..3], [0, 0, 0], "the top row is sky");
    // Columns at the image edges see open water from the bottom up to the horizon.
    for x in [2, w - 3] {
        let bottom = depth.pixel(x, h - 1)[0];
        let water_rows: Vec<u32> = (0..h).filter(|&y| v.aux.pixel(x, y)[0] >= 0.5).collect();
        let far = depth.pixel(x, *water_rows.first().unwrap())[0];
        assert!(bottom > far && far > 0, "column {x}: near water {bottom} must be brighter than far water {far}");
    }
}

#[test]
fn normals_of_flat_water_point_up() {
    let ctx = context();
    let mut scene = Scene::default();
    scene.water = scene.water.flat();
    let v = render_views(&ctx, scene, SsrSettings::default());
    let normals = &v.linear[view_index(DebugView::Normals)];
    let water = |x: u32, y: u32| v.aux.pixel(x, y)[0] >= 0.5;
    let decode = |p: [u8; 4]| glam::Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 127.5 - 1.0;
    let (mut inner, mut up) = (0, 0);
    for (x, y) in pixels(SIZE) {
        let interior = x > 0 && y > 0 && x + 1 < SIZE.0 && y + 1 < SIZE.1;
        if interior && water(x, y) && water(x - 1, y) && water(x + 1, y) && water(x, y - 1) && water(x, y + 1) {
            inner += 1;
            up += usize::from(decode(normals.pixel(x, y)).y > 0.97);
        }
    }
    assert!(inner > 500 && up * 100 >= inner * 99, "{up} of {inner} flat water pixels point up");
    // The hull's sides face sideways: the view is not "up" everywhere.
    let sideways = pixels(SIZE).filter(|&(x, y)| !water(x, y) && normals.pixel(x, y)[..3] != [0, 0, 0]);
    assert!(sideways.filter(|&(x, y)| decode(normals.pixel(x, y)).y.abs() < 0.5).count() > 10, "no sideways boat normals");
}

/// The probe view is the planar probe: with no margin, the exact mirror image of the boat
/// (`render_planar_mirror`, the same camera and size); black with the fallback off.
#[test]
fn the_probe_view_shows_the_mirrored_boat() {
    let ctx = context();
    let mut scene = Scene::default();
    scene.water = scene.water.flat();
    let planar = water_ssr::PlanarSettings { margin: 0.0, ..Default::default() };
    let on = SsrSettings { fallback: water_ssr::Fallback::Planar, planar, ..Default::default() };
    let v = render_views(&ctx, scene.clone(), on);
    let probe = &v.linear[view_index(DebugView::Probe)];
    let mirror = water_ssr::mirror::render_planar_mirror(&ctx, &scene, &Camera::default(), 0.0, 0.0, SIZE).unwrap();
    let (mut inter, mut union) = (0, 0);
    for (x, y) in pixels(SIZE) {
        let shown = probe.pixel(x, y)[..3].iter().any(|&c| c > 0);
        let mirrored = mirror.pixel(x, y)[3] > 0.5;
        inter += usize::from(shown && mirrored);
        union += usize::from(shown || mirrored);
    }
    eprintln!("probe view against the mirror: {inter} of {union} pixels");
    assert!(union > 200 && inter as f64 >= 0.97 * union as f64, "the probe view must be the mirror image: {inter} of {union}");
    let off = render_views(&ctx, scene, SsrSettings::default());
    let probe_off = &off.linear[view_index(DebugView::Probe)];
    assert!(pixels(SIZE).all(|(x, y)| probe_off.pixel(x, y)[..3] == [0, 0, 0]), "without the fallback the probe is empty");
}
