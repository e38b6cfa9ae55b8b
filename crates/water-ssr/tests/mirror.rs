//! Flat water against the exact planar mirror. Each tracing method's reflection layer must
//! cover the mirror image (hit-mask IoU) and match its colours (FLIP) at three cameras; with
//! SSR off the same check must fail; the linear march's binary refinement must lower the
//! error over the same pixels; a boat 40 m away seen from 0.5 m above the water must reflect
//! with Hi-Z, and not with the linear march at its defaults (its reach is 12.8 m); tracing at
//! half resolution costs little against full; the planar fallback reflects a boat mostly off
//! screen, which Hi-Z alone cannot.

mod common;

use common::{context, mirror_cameras, render, save_failure, score, Frame, MirrorScore, SIZE};
use glam::Vec3;
use water_ssr::mirror::render_planar_mirror;
use water_ssr::{Camera, Fallback, HitValidation, Scene, SsrSettings, TraceMethod, TraceResolution};

/// Hit-mask IoU every method must reach at every test camera.
const MIN_IOU: f64 = 0.85;
/// The FLIP target, which Dda and Hi-Z reach at all three cameras since the exact
/// hit test (docs/method.md, "Exact hits"); the seed's march does not (0.172 / 0.075 / 0.246:
/// SSR reuses what the camera sees, so surfaces hidden from it and the view-dependent highlight
/// differ from the mirror, and the march's hits are a step long). Each method is also held to
/// the FLIP it reaches below; seeing the hits from the water point (docs/method.md, "Hits seen
/// from the water") took camera 0 from 0.142 to 0.056 with Hi-Z.
const TARGET_FLIP: f64 = 0.15;
/// Margin over the measured FLIP, the same for every camera and method: lavapipe's
/// rasterisation of the 320x180 test images moves a few silhouette pixels between LLVM
/// versions, which moves the mean FLIP by up to about 0.005.
const FLIP_MARGIN: f64 = 0.01;
/// Margin under the measured IoU, for the same reason.
const IOU_MARGIN: f64 = 0.01;

/// Each method as it is judged: the linear march exactly as the seed has it (no hit
/// validation), the others at their defaults with hit validation.
fn settings(method: TraceMethod) -> SsrSettings {
    match method {
        TraceMethod::Linear => SsrSettings::seed(),
        _ => SsrSettings { method, ..SsrSettings::default() },
    }
}

/// Measured at 320x180 on lavapipe (llvmpipe, LLVM 15): (IoU, FLIP) at cameras 0, 1, 2,
/// with [`settings`].
fn measured(method: TraceMethod) -> [(f64, f64); 3] {
    match method {
        TraceMethod::Linear => [(0.931, 0.172), (0.943, 0.075), (0.891, 0.246)],
        TraceMethod::Dda => [(0.969, 0.058), (0.982, 0.014), (0.947, 0.099)],
        TraceMethod::HiZ => [(0.973, 0.060), (0.994, 0.012), (0.954, 0.089)],
    }
}

fn flat_scene() -> Scene {
    let mut scene = Scene::default();
    scene.water = scene.water.flat();
    scene
}

fn check(name: &str, frame: &Frame, mirror: &water_ssr::readback::Image<f32>, min_iou: f64, max_flip: f64) -> MirrorScore {
    let s = score(frame, mirror);
    eprintln!("{name}: {s:?}");
    if s.iou < min_iou || s.flip > max_flip {
        save_failure(name, frame, mirror, &s);
    }
    assert!(s.both > 500, "{name}: too few reflection pixels ({}) for a meaningful test", s.both);
    assert!(s.iou >= min_iou, "{name}: hit-mask IoU {:.3} < {min_iou:.3}", s.iou);
    assert!(s.flip <= max_flip, "{name}: mean FLIP {:.3} > {max_flip:.3}", s.flip);
    s
}

#[test]
fn every_method_matches_the_planar_mirror_on_flat_water() {
    let ctx = context();
    let scene = flat_scene();
    for (k, camera) in mirror_cameras().into_iter().enumerate() {
        let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
        for method in TraceMethod::ALL {
            let (iou, flip) = measured(method)[k];
            let frame = render(&ctx, &scene, &settings(method), camera, SIZE);
            let min_iou = (iou - IOU_MARGIN).max(MIN_IOU);
            let s = check(&format!("mirror_{method}_camera{k}"), &frame, &mirror, min_iou, flip + FLIP_MARGIN);
            if method != TraceMethod::Linear {
                assert!(s.flip <= TARGET_FLIP, "mirror_{method}_camera{k}: FLIP {:.3} over the target {TARGET_FLIP}", s.flip);
            }
        }
    }
    common::assert_clean(&ctx);
}

/// Half-resolution tracing (one ray per 2x2 pixels, upsampled) against full resolution, on
/// the same mirror. The hit mask may change only along its own outline (within two pixels of
/// a pixel where full resolution decides the other way: one ray per 2x2 block cannot place an
/// edge more finely; measured 0, 0 and 1 pixels elsewhere, at most 5 allowed). Near the hull's
/// outline (water pixels with something other than water within two pixels), where a careless
/// upsample would pull a hit or a miss across the edge, the half-resolution hits may not fall
/// behind full resolution's against the mirror by more than [`IOU_MARGIN`] (measured: equal or
/// better at all three cameras). Mean FLIP does not rise at all (measured -0.003, 0.000 and
/// 0.000 at these 320x180 images, whose mast and rails are one or two pixels wide), because
/// the pixels where the half-resolution samples disagree are traced again at full resolution;
/// before that retrace it rose by 0.030, 0.029 and 0.060. Each camera is held to full
/// resolution's FLIP plus [`FLIP_MARGIN`]. The bound (+0.02 at 640x360 on the calm,
/// gentle and close-up cases) is `compare`'s to judge (`docs/quality.md`).
#[test]
fn half_resolution_costs_little_against_the_mirror() {
    let ctx = context();
    let scene = flat_scene();
    let half = SsrSettings { resolution: TraceResolution::Half, ..SsrSettings::default() };
    // Every camera is measured and printed before any is judged.
    let mut results = Vec::new();
    for (k, camera) in mirror_cameras().into_iter().enumerate() {
        let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
        let full_frame = render(&ctx, &scene, &SsrSettings::default(), camera, SIZE);
        let half_frame = render(&ctx, &scene, &half, camera, SIZE);
        let (full, halved) = (score(&full_frame, &mirror), score(&half_frame, &mirror));
        let edge = near_outline(&full_frame);
        let (edge_full, edge_half) = (edge_iou(&full_frame, &mirror, &edge), edge_iou(&half_frame, &mirror, &edge));
        let stray = changed_off_the_outline(&full_frame, &half_frame);
        eprintln!(
            "camera {k}: full {full:?}; half {halved:?}; {stray} changed off the outline; near the outline ({} px) IoU {edge_full:.3} full, {edge_half:.3} half",
            edge.len()
        );
        if halved.flip > full.flip + FLIP_MARGIN {
            save_failure(&format!("mirror_half_camera{k}"), &half_frame, &mirror, &halved);
        }
        results.push((k, full.flip, halved.flip, stray, edge.len(), edge_full, edge_half));
    }
    for (k, full, half, stray, edge, edge_full, edge_half) in results {
        let bound = full + FLIP_MARGIN;
        assert!(half <= bound, "camera {k}: half-resolution FLIP {half:.3} vs {full:.3} at full (at most {bound:.3})");
        assert!(stray <= 5, "camera {k}: {stray} pixels change hit or miss at half resolution away from the mask's outline");
        assert!(edge > 100, "camera {k}: only {edge} pixels near the outline");
        assert!(edge_half >= edge_full - IOU_MARGIN, "camera {k}: near the outline IoU {edge_half:.3} at half vs {edge_full:.3} at full");
    }
    common::assert_clean(&ctx);
}

/// Visible water pixels where `half` decides hit or miss differently from `full`, with no
/// pixel within two pixels where `full` decides the other way.
fn changed_off_the_outline(full: &Frame, half: &Frame) -> usize {
    let (w, h) = (SIZE.0 as i32, SIZE.1 as i32);
    let hit = |f: &Frame, x: i32, y: i32| f.reflection.data[4 * (y * w + x) as usize + 3] > 0.5;
    let water = |x: i32, y: i32| full.aux.data[4 * (y * w + x) as usize] > 0.5;
    let mut stray = 0;
    for y in 0..h {
        for x in 0..w {
            if !water(x, y) || hit(full, x, y) == hit(half, x, y) {
                continue;
            }
            let here = hit(full, x, y);
            let near_edge = (-2..=2).any(|dy: i32| {
                (-2..=2).any(|dx: i32| {
                    let (u, v) = (x + dx, y + dy);
                    u >= 0 && v >= 0 && u < w && v < h && hit(full, u, v) != here
                })
            });
            stray += usize::from(!near_edge);
        }
    }
    stray
}

/// Visible water pixels with a pixel that is not visible water within two pixels.
fn near_outline(frame: &Frame) -> Vec<usize> {
    let (w, h) = (SIZE.0 as i32, SIZE.1 as i32);
    let water = |x: i32, y: i32| x < 0 || y < 0 || x >= w || y >= h || frame.aux.data[4 * (y * w + x) as usize] > 0.5;
    (0..w * h)
        .filter(|&i| {
            let (x, y) = (i % w, i / w);
            water(x, y) && (-2..=2).any(|dy| (-2..=2).any(|dx| !water(x + dx, y + dy)))
        })
        .map(|i| i as usize)
        .collect()
}

/// Hit-mask IoU against the mirror over `pixels` only.
fn edge_iou(frame: &Frame, mirror: &water_ssr::readback::Image<f32>, pixels: &[usize]) -> f64 {
    let (mut inter, mut union) = (0, 0);
    for &i in pixels {
        let (s, m) = (frame.reflection.data[4 * i + 3] > 0.5, mirror.data[4 * i + 3] > 0.5);
        inter += usize::from(s && m);
        union += usize::from(s || m);
    }
    inter as f64 / union.max(1) as f64
}

#[test]
fn the_mirror_check_fails_without_ssr() {
    let ctx = context();
    let scene = flat_scene();
    let camera = mirror_cameras()[0];
    let ssr = SsrSettings { enabled: false, ..SsrSettings::default() };
    let frame = render(&ctx, &scene, &ssr, camera, SIZE);
    let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
    let s = score(&frame, &mirror);
    eprintln!("SSR off: {s:?}");
    assert!(s.iou < MIN_IOU, "with SSR off the mirror test must fail, IoU {:.3}", s.iou);
    common::assert_clean(&ctx);
}

/// Mean absolute error of `frame` against the mirror over `pixels` only.
fn error_over(frame: &Frame, mirror: &water_ssr::readback::Image<f32>, pixels: &[usize]) -> f64 {
    let srgb = |v: f32| common::srgb8(v) as f64 / 255.0;
    let mut sum = 0.0;
    for &i in pixels {
        let (a, m) = (frame.reflection.data[4 * i + 3].max(1e-4), mirror.data[4 * i + 3].max(1e-4));
        sum += (0..3).map(|c| (srgb(frame.reflection.data[4 * i + c] / a) - srgb(mirror.data[4 * i + c] / m)).abs()).sum::<f64>() / 3.0;
    }
    sum / pixels.len().max(1) as f64
}

#[test]
fn binary_refinement_lowers_the_linear_march_error_over_the_same_pixels() {
    let ctx = context();
    let scene = flat_scene();
    let (mut sum, mut count) = ([0.0; 2], 0);
    for (k, camera) in mirror_cameras().into_iter().enumerate() {
        let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
        let [off, on] = [false, true].map(|refine| render(&ctx, &scene, &SsrSettings { refine, ..SsrSettings::seed() }, camera, SIZE));
        // The pixels where both runs and the mirror show a hit.
        let n = (SIZE.0 * SIZE.1) as usize;
        let hit = |f: &Frame, i: usize| f.aux.data[4 * i] > 0.5 && f.reflection.data[4 * i + 3] > 0.5;
        let pixels: Vec<usize> = (0..n).filter(|&i| hit(&off, i) && hit(&on, i) && mirror.data[4 * i + 3] > 0.5).collect();
        assert!(pixels.len() > 500, "camera {k}: {} shared hit pixels", pixels.len());
        let (e_off, e_on) = (error_over(&off, &mirror, &pixels), error_over(&on, &mirror, &pixels));
        eprintln!("camera {k}: mean |error| over {} pixels: {e_off:.4} without refinement, {e_on:.4} with", pixels.len());
        sum[0] += e_off * pixels.len() as f64;
        sum[1] += e_on * pixels.len() as f64;
        count += pixels.len();
    }
    let (e_off, e_on) = (sum[0] / count as f64, sum[1] / count as f64);
    eprintln!("all cameras, {count} pixels: {e_off:.4} without refinement, {e_on:.4} with");
    // Measured 0.0507 -> 0.0490 (-3.4%). Refinement moves each hit onto the surface, but at the
    // high camera 2 it also lands more hits on hidden-surface errors, so it is judged over all
    // three cameras' pixels; a 2% drop is above the noise of a fixed render.
    assert!(e_on < 0.98 * e_off, "refinement must lower the error: {e_on:.4} (on) vs {e_off:.4} (off)");
    common::assert_clean(&ctx);
}

#[test]
fn a_boat_40_m_away_reflects_with_hiz_and_not_with_the_linear_march() {
    let ctx = context();
    let scene = flat_scene();
    let camera = Camera { eye: Vec3::new(0.0, 0.5, 40.0), target: Vec3::new(0.0, 1.0, 0.0), fov_y_deg: 25.0, ..Camera::default() };
    let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
    let hiz = score(&render(&ctx, &scene, &SsrSettings::default(), camera, SIZE), &mirror);
    let linear = score(&render(&ctx, &scene, &SsrSettings::seed(), camera, SIZE), &mirror);
    eprintln!("40 m: hiz {hiz:?}; linear {linear:?}");
    let mirror_hits = mirror.data.chunks_exact(4).filter(|p| p[3] > 0.5).count();
    assert!(mirror_hits > 300, "the mirror image must be large enough to judge: {mirror_hits} px");
    assert!(hiz.iou >= 0.9, "Hi-Z must reflect the far boat: IoU {:.3}", hiz.iou);
    // The linear march reaches 12.8 m along the ray: only the hull's waterline, reflected by
    // water right beside it, shows (measured IoU 0.27; 0.08 above it is still far from a
    // reflection).
    assert!(linear.iou < 0.35, "the linear march must not reach the far boat: IoU {:.3}", linear.iou);
    common::assert_clean(&ctx);
}

/// Water pixels whose GPU hit differs between two frames.
fn hits_differing(a: &Frame, b: &Frame) -> usize {
    let n = a.aux.data.len() / 4;
    (0..n).filter(|&i| a.aux.data[4 * i] > 0.5 && (a.reflection.data[4 * i + 3] > 0.5) != (b.reflection.data[4 * i + 3] > 0.5)).count()
}

#[test]
fn the_back_face_test_removes_the_hull_inside_seen_from_above() {
    let ctx = context();
    let scene = flat_scene();
    // Straight down over the stern quarter: the water beside the hull "reflects" the deck and
    // the inside of the hull (the seed's Fig. 7), surfaces whose camera-facing normal points
    // along the reflected ray.
    // The compare suite's top-down camera. Only this test is switched, so that the fades
    // (which also weaken such rays) do not hide what it does.
    let camera = Camera { eye: Vec3::new(4.5, 11.0, 3.5), target: Vec3::ZERO, ..Camera::default() };
    let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
    // The linear march, which shows Fig. 7 in full; Hi-Z's pyramid finds few of these.
    let off = SsrSettings::seed();
    let on = SsrSettings { validation: HitValidation { backfaces: true, ..HitValidation::off() }, ..off.clone() };
    let (with, without) = (render(&ctx, &scene, &on, camera, SIZE), render(&ctx, &scene, &off, camera, SIZE));
    let false_hits = |f: &Frame| {
        let n = f.aux.data.len() / 4;
        (0..n).filter(|&i| f.aux.data[4 * i] > 0.5 && f.reflection.data[4 * i + 3] > 0.5 && mirror.data[4 * i + 3] < 0.5).count()
    };
    let (fw, fo) = (false_hits(&with), false_hits(&without));
    eprintln!("top-down false hits: {fo} without the back-face test, {fw} with; {} pixels differ", hits_differing(&with, &without));
    assert!(hits_differing(&with, &without) >= fo - fw, "the removed false hits are among the pixels that changed");
    // Measured on flat water: 63 false hits without the test, 17 with (the rest are rim
    // texels whose camera-facing normal is horizontal).
    assert!(fo >= 50, "without the back-face test the hull's inside must show: {fo} false hits");
    assert!(fw * 3 <= fo, "the back-face test must remove at least two-thirds of them: {fw} of {fo} left");
    common::assert_clean(&ctx);
}

#[test]
fn the_off_screen_test_stops_the_edge_smear() {
    let ctx = context();
    let scene = flat_scene();
    // The compare suite's partly-off-screen camera, the stern cut by the left edge: rays
    // leaving the screen read the edge column again and again when off-screen samples are
    // clamped instead of refused. Only this test is switched.
    let camera = Camera { eye: Vec3::new(9.0, 2.6, 9.0), target: Vec3::new(6.5, 0.6, -6.5), ..Camera::default() };
    let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
    let off = SsrSettings::seed();
    let on = SsrSettings { validation: HitValidation { offscreen: true, ..HitValidation::off() }, ..off.clone() };
    let (with, without) = (render(&ctx, &scene, &on, camera, SIZE), render(&ctx, &scene, &off, camera, SIZE));
    let (sw, so) = (score(&with, &mirror), score(&without, &mirror));
    eprintln!("off-screen test on: {sw:?}; off: {so:?}");
    let n = (SIZE.0 * SIZE.1) as usize;
    let hit = |f: &Frame, i: usize| f.aux.data[4 * i] > 0.5 && f.reflection.data[4 * i + 3] > 0.5;
    let refused: Vec<usize> = (0..n).filter(|&i| hit(&without, i) && !hit(&with, i)).collect();
    let added = (0..n).filter(|&i| hit(&with, i) && !hit(&without, i)).count();
    let left = refused.iter().filter(|&&i| (i as u32 % SIZE.0) < SIZE.0 / 3).count();
    eprintln!("{} hits refused ({left} in the left third), {added} added", refused.len());
    assert!(refused.len() >= 50, "refusing off-screen samples must remove the clamped edge hits: {} px", refused.len());
    assert_eq!(added, 0, "the test only refuses samples, it can add no hit");
    // The stern leaves the screen on the left: the refused hits are where rays exit there.
    assert!(left * 10 >= refused.len() * 9, "{left} of {} refused hits lie in the left third", refused.len());
    common::assert_clean(&ctx);
}

/// Share of the boat's pixels that `camera` leaves off screen: the boat drawn (scene colour
/// coverage) through a frustum three times as wide, counted inside and outside the middle
/// third, which is `camera`'s own view.
fn off_screen_share(ctx: &water_ssr::GpuContext, scene: &Scene, camera: Camera) -> f64 {
    let size = (3 * SIZE.0, 3 * SIZE.1);
    let half = (camera.fov_y_deg.to_radians() / 2.0).tan();
    let wide = Camera { fov_y_deg: 2.0 * (3.0 * half).atan().to_degrees(), ..camera };
    let config = water_ssr::RendererConfig { size, output_format: water_ssr::OFFSCREEN_FORMAT, debug_outputs: false };
    let mut renderer = water_ssr::Renderer::new(ctx, config, scene.clone(), SsrSettings::default()).unwrap();
    let target = water_ssr::Offscreen::new(&ctx.device, size).unwrap();
    target.render(ctx, &mut renderer, &water_ssr::FrameInput { camera: wide, time: 0.0 }).unwrap();
    let coverage = water_ssr::readback::read_rgba16f(&ctx.device, &ctx.queue, &renderer.targets().scene_color.texture).unwrap();
    let (mut inside, mut all) = (0usize, 0usize);
    for y in 0..size.1 {
        for x in 0..size.0 {
            if coverage.pixel(x, y)[3] > 0.5 {
                assert!(x > 0 && y > 0 && x + 1 < size.0 && y + 1 < size.1, "the boat must fit the wide view");
                all += 1;
                inside += usize::from((SIZE.0..2 * SIZE.0).contains(&x) && (SIZE.1..2 * SIZE.1).contains(&y));
            }
        }
    }
    1.0 - inside as f64 / all.max(1) as f64
}

/// The boat above the top edge of the frame, at least 80% of it off screen, its reflection on
/// screen: the trace cannot reach what is not on screen, the planar fallback can
/// (`docs/method.md`, "The planar fallback"). Measured: 87% off screen, Hi-Z alone IoU 0.092,
/// with the fallback 1.000 (FLIP 0.003).
#[test]
fn the_planar_fallback_reflects_a_boat_mostly_off_screen() {
    let ctx = context();
    let scene = flat_scene();
    // The default eye looking down at the water in front of the boat.
    let camera = Camera { target: Vec3::new(0.0, -8.0, 0.0), ..Camera::default() };
    let off = off_screen_share(&ctx, &scene, camera);
    let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
    let hiz = render(&ctx, &scene, &SsrSettings::default(), camera, SIZE);
    let planar = SsrSettings { fallback: Fallback::Planar, ..SsrSettings::default() };
    let with = render(&ctx, &scene, &planar, camera, SIZE);
    let (hiz_score, with_score) = (score(&hiz, &mirror), score(&with, &mirror));
    eprintln!("{:.0}% of the boat off screen; hiz {hiz_score:?}; hiz+planar {with_score:?}", 100.0 * off);
    if with_score.iou < 0.9 {
        save_failure("mirror_off_screen_planar", &with, &mirror, &with_score);
    }
    let mirror_hits = mirror.data.chunks_exact(4).filter(|p| p[3] > 0.5).count();
    assert!(mirror_hits > 300, "the mirror image must be large enough to judge: {mirror_hits} px");
    assert!(off >= 0.8, "the boat must be at least 80% off screen: {:.0}%", 100.0 * off);
    assert!(hiz_score.iou < 0.6, "Hi-Z alone must not reach the off-screen boat: IoU {:.3}", hiz_score.iou);
    assert!(with_score.iou >= 0.9, "the planar fallback must: IoU {:.3}", with_score.iou);
    common::assert_clean(&ctx);
}
