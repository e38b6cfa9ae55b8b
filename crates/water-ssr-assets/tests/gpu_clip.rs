//! The automatic water clip of an open hull (tests/data/models/open-hull.glb: a hull with a
//! transom and no deck), on the GPU and in the reference, seen from above and astern so that
//! the camera looks into the hull: the GPU's water mask (SSR off, so only the water and the
//! clip decide it) agrees with the reference's, which applies the same cap; where the
//! reference has the cap in front of the water (water without the clip, none with it), the
//! GPU draws no water either. The control: with `clip = none` both draw water there.
//!
//! Needs a GPU adapter; on a machine without one, lavapipe with `WGPU_BACKEND=vulkan`.

use std::path::Path;

use glam::Vec3;
use water_ssr::{Camera, FrameInput, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};
use water_ssr_assets::{load_model, ClipOption, ModelOptions};
use water_ssr_reference::ReferenceImage;
use water_ssr_test_support::{assert_clean, context};

const SIZE: (u32, u32) = (256, 144);

/// Lowest IoU of the GPU's and the reference's water masks: `gpu_models` holds loaded models
/// to the same 0.99.
const MIN_WATER_IOU: f64 = 0.99;
/// Fewest pixels where the cap hides water in the reference, so that the view judges it.
const MIN_CAPPED_PIXELS: usize = 1000;

fn scene(clip: ClipOption, flat: bool) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/models/open-hull.glb");
    let mut scene = Scene::default();
    load_model(&path, &ModelOptions { clip, ..Default::default() }).unwrap_or_else(|e| panic!("{e}")).apply_to(&mut scene);
    if flat {
        scene.water = scene.water.flat();
    }
    scene
}

/// Into the hull from above its quarter.
fn camera() -> Camera {
    Camera { eye: Vec3::new(-4.0, 4.0, 4.0), target: Vec3::new(0.0, 0.3, 0.0), ..Camera::default() }
}

/// The GPU's water mask (the water pass's `aux.r`) with SSR off.
fn gpu_water(scene: &Scene) -> Vec<bool> {
    let ctx = context();
    let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(&ctx, config, scene.clone(), SsrSettings { enabled: false, ..SsrSettings::default() }).unwrap();
    let target = Offscreen::new(&ctx.device, SIZE).unwrap();
    target.render(&ctx, &mut renderer, &FrameInput { camera: camera(), time: 0.0 }).unwrap();
    let (_, aux) = water_ssr::offscreen::read_debug(&ctx, &renderer).unwrap().expect("debug outputs");
    assert_clean(&ctx);
    aux.data.chunks_exact(4).map(|p| p[0] > 0.5).collect()
}

fn reference(scene: &Scene) -> ReferenceImage {
    water_ssr_reference::render(scene, &camera(), 0.0, SIZE).unwrap()
}

fn iou(a: &[bool], b: &[bool]) -> f64 {
    let both = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    let either = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    both as f64 / either.max(1) as f64
}

fn count(mask: &[bool], region: &[bool]) -> usize {
    mask.iter().zip(region).filter(|(m, r)| **m && **r).count()
}

#[test]
fn no_water_shows_inside_the_open_hull() {
    for flat in [true, false] {
        let (capped, open) = (scene(ClipOption::Auto, flat), scene(ClipOption::None, flat));
        assert!(!capped.water_clip.indices.is_empty(), "the open hull gets a cap");
        let (ref_capped, ref_open) = (reference(&capped).water_mask(), reference(&open).water_mask());
        // Where the reference's cap is in front of the water: inside the hull.
        let under_cap: Vec<bool> = ref_open.iter().zip(&ref_capped).map(|(o, c)| *o && !*c).collect();
        let n = under_cap.iter().filter(|u| **u).count();
        assert!(ref_capped.iter().zip(&ref_open).all(|(c, o)| !*c || *o), "flat={flat}: the cap adds no water");
        let (gpu_capped, gpu_open) = (gpu_water(&capped), gpu_water(&open));
        let (iou_capped, iou_open) = (iou(&gpu_capped, &ref_capped), iou(&gpu_open, &ref_open));
        let (wet_capped, wet_open) = (count(&gpu_capped, &under_cap), count(&gpu_open, &under_cap));
        eprintln!(
            "open hull flat={flat}: {n} pixels under the reference's cap; GPU water there: {wet_capped} with the cap, {wet_open} without; water IoU {iou_capped:.4} with, {iou_open:.4} without"
        );
        assert!(n >= MIN_CAPPED_PIXELS, "flat={flat}: the view sees into the hull at only {n} pixels");
        assert!(iou_capped >= MIN_WATER_IOU, "flat={flat}: water masks differ with the cap (IoU {iou_capped:.4})");
        // None at all (measured on lavapipe: 0 of 1819 flat, 0 of 2312 on waves): the cap's
        // edge lies on the hull's wall, whose own pixels are boat, so rasterisation at that
        // edge does not let water through.
        assert_eq!(wet_capped, 0, "flat={flat}: the GPU draws water at {wet_capped} pixels under the cap");
        // The control: without the clip the GPU draws that water, as the reference does.
        assert!(iou_open >= MIN_WATER_IOU, "flat={flat}: water masks differ without the cap (IoU {iou_open:.4})");
        assert!(
            wet_open * 100 >= 99 * n,
            "flat={flat}: without a clip the GPU draws water at only {wet_open} of {n} pixels inside the hull"
        );
    }
}

/// The built-in boat keeps its hand-made cap: a loaded model's clip does not touch it.
#[test]
fn the_built_in_boat_keeps_its_own_cap() {
    let built_in = Scene::default();
    let (boat, cap) = water_ssr::scene::boat::default_boat();
    assert_eq!((built_in.boat, built_in.water_clip), (boat, cap));
}
