//! The reference checked against the GPU where the GPU is exact: the planar-mirror image on
//! flat water (reflection mask and colour), and everything but the SSR on waves (which
//! pixels are water, and the water, boat and sky colours with SSR turned off).
//!
//! Needs a GPU adapter; on a machine without one, lavapipe with `WGPU_BACKEND=vulkan`.

use glam::Vec3;
use water_ssr::mirror::render_planar_mirror;
use water_ssr::readback::Image;
use water_ssr::{Camera, FrameInput, GpuContext, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};
use water_ssr_reference::color::srgb8;
use water_ssr_reference::{render, PixelKind, ReferenceImage};
use water_ssr_test_support::{assert_clean, context};

const SIZE: (u32, u32) = (256, 144);
/// Sky pixels the default camera must judge before its sky colour counts: its horizon runs
/// across the middle of the frame (measured on lavapipe at 256x144: 10699 of 36864 pixels), so
/// fewer than 5000 means the sky comparison lost most of its pixels (a changed mask or
/// camera) and an agreeing colour would prove little.
const MIN_SKY_PIXELS: usize = 5000;

struct Frame {
    color: Image<u8>,
    aux: Image<f32>,
}

fn gpu_frame(ctx: &GpuContext, scene: &Scene, ssr: SsrSettings, camera: Camera, time: f32) -> Frame {
    let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(ctx, config, scene.clone(), ssr).unwrap();
    let target = Offscreen::new(&ctx.device, SIZE).unwrap();
    target.render(ctx, &mut renderer, &FrameInput { camera, time }).unwrap();
    let color = target.read(ctx).unwrap();
    let (_, aux) = water_ssr::offscreen::read_debug(ctx, &renderer).unwrap().expect("debug outputs");
    Frame { color, aux }
}

fn save_on_failure(name: &str, reference: &ReferenceImage, gpu: &[u8]) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("reference-test-output");
    let _ = std::fs::create_dir_all(&dir);
    let (w, h) = (reference.width, reference.height);
    for (suffix, data) in [("reference", reference.srgb_rgba8()), ("gpu", gpu.to_vec())] {
        let path = dir.join(format!("{name}_{suffix}.png"));
        if image::save_buffer(&path, &data, w, h, image::ExtendedColorType::Rgba8).is_ok() {
            eprintln!("wrote {}", path.display());
        }
    }
}

fn iou(a: &[bool], b: &[bool]) -> (f64, usize) {
    let inter = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    let union = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    (inter as f64 / union.max(1) as f64, inter)
}

fn flat_scene() -> Scene {
    let mut scene = Scene::default();
    scene.water = scene.water.flat();
    scene
}

fn cameras() -> [Camera; 3] {
    let base = Camera::default();
    [
        base,
        Camera { eye: Vec3::new(8.0, 1.6, -6.5), target: Vec3::new(0.0, 0.8, 0.0), ..base },
        Camera { eye: Vec3::new(-9.0, 5.0, 6.0), target: Vec3::new(0.0, 0.3, 0.0), ..base },
    ]
}

/// Issue 3: "on flat water it agrees with the GPU planar-mirror ground truth (reflection mask
/// IoU >= 0.98 at the same camera)", on the reference's water pixels; the reflected colour
/// (same shading, seen from the mirrored eye) must agree too.
#[test]
fn reflection_mask_matches_the_planar_mirror_on_flat_water() {
    let ctx = context();
    let scene = flat_scene();
    for (k, camera) in cameras().into_iter().enumerate() {
        let reference = render(&scene, &camera, 0.0, SIZE).unwrap();
        let mirror = render_planar_mirror(&ctx, &scene, &camera, 0.0, 0.0, SIZE).unwrap();
        let water = reference.water_mask();
        let truth: Vec<bool> = reference.hit_mask();
        let mirrored: Vec<bool> = (0..water.len()).map(|i| water[i] && mirror.data[4 * i + 3] > 0.5).collect();
        let (score, both) = iou(&truth, &mirrored);
        let mut diff = 0.0;
        for i in (0..water.len()).filter(|&i| truth[i] && mirrored[i]) {
            let r = reference.pixels[i].reflected;
            diff += (0..3).map(|c| (f64::from(srgb8(r[c])) - f64::from(srgb8(mirror.data[4 * i + c]))).abs() / 255.0).sum::<f64>() / 3.0;
        }
        let mean_diff = diff / both.max(1) as f64;
        eprintln!("camera {k}: mirror IoU {score:.4} over {both} px, mean |sRGB diff| {mean_diff:.4}");
        assert!(both > 500, "camera {k}: only {both} reflection pixels");
        assert!(score >= 0.98, "camera {k}: reference vs planar mirror IoU {score:.4} < 0.98");
        assert!(mean_diff <= 0.003, "camera {k}: reflected colour differs by {mean_diff:.4} on average");
    }
    assert_clean(&ctx);
}

/// The reference's water is the GPU's: same water pixels (including the hull clip seen from
/// above) and, with SSR off, the same colours wherever the truth reflects the sky.
#[test]
fn water_mask_and_shading_match_the_gpu_on_waves() {
    let ctx = context();
    let scene = Scene::default();
    let off = SsrSettings { enabled: false, ..SsrSettings::default() };
    let top = Camera { eye: Vec3::new(4.5, 11.0, 3.5), target: Vec3::ZERO, ..Camera::default() };
    // The top view looks down from 11 m and sees no sky at all (0 pixels measured): its sky
    // colour is not judged; the default view's must be, over at least MIN_SKY_PIXELS.
    for (k, (camera, time, judge_sky)) in [(Camera::default(), 1.3, true), (top, 0.6, false)].into_iter().enumerate() {
        let reference = render(&scene, &camera, time, SIZE).unwrap();
        let gpu = gpu_frame(&ctx, &scene, off.clone(), camera, time);
        let gpu_water: Vec<bool> = gpu.aux.data.chunks_exact(4).map(|p| p[0] > 0.5).collect();
        let (water_iou, _) = iou(&reference.water_mask(), &gpu_water);
        let ref_rgba = reference.srgb_rgba8();
        let mean_diff = |keep: &dyn Fn(usize) -> bool| {
            let picked: Vec<usize> = (0..gpu_water.len()).filter(|&i| keep(i)).collect();
            let sum: f64 = picked
                .iter()
                .map(|&i| {
                    (0..3).map(|c| (f64::from(ref_rgba[4 * i + c]) - f64::from(gpu.color.data[4 * i + c])).abs()).sum::<f64>() / 765.0
                })
                .sum();
            (sum / picked.len().max(1) as f64, picked.len())
        };
        let px = |i: usize| reference.pixels[i];
        let (water_diff, water_n) = mean_diff(&|i| gpu_water[i] && px(i).is_water() && !px(i).reflection_hit());
        let (boat_diff, boat_n) = mean_diff(&|i| px(i).kind == PixelKind::Boat && gpu.aux.data[4 * i] < 0.5);
        let (sky_diff, sky_n) = mean_diff(&|i| px(i).kind == PixelKind::Sky && gpu.aux.data[4 * i + 3] < 0.5);
        eprintln!(
            "camera {k}: water IoU {water_iou:.4}; mean |sRGB diff| water {water_diff:.4} ({water_n} px), boat {boat_diff:.4} ({boat_n} px), sky {sky_diff:.4} ({sky_n} px)"
        );
        if water_iou < 0.999 || water_diff > 0.003 || boat_diff > 0.003 || sky_diff > 0.003 {
            save_on_failure(&format!("waves_camera{k}"), &reference, &gpu.color.data);
        }
        assert!(water_n > 5000 && boat_n > 500, "camera {k}: too few pixels to judge");
        // The bound for the view-dependent mesh: the same triangles on both sides
        // (measured 1.0000 at both cameras).
        assert!(water_iou >= 0.999, "camera {k}: water masks IoU {water_iou:.4} < 0.999");
        assert!(water_diff <= 0.003, "camera {k}: water colour differs by {water_diff:.4}");
        assert!(boat_diff <= 0.003, "camera {k}: boat colour differs by {boat_diff:.4}");
        if judge_sky {
            assert!(sky_n >= MIN_SKY_PIXELS, "camera {k}: only {sky_n} sky pixels to judge the sky colour on (at least {MIN_SKY_PIXELS})");
            assert!(sky_diff <= 0.003, "camera {k}: sky colour differs by {sky_diff:.4}");
        }
    }
    assert_clean(&ctx);
}
