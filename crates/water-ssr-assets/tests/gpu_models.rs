//! The same loaded model in the GPU renderer and in the CPU reference tracer: a glTF and an
//! OBJ boat (tests/data/models), on flat water and on the built-in waves, rendered with SSR
//! and judged against the reference's reflection hits.
//!
//! Bounds: reflection-hit IoU (GPU SSR coverage > 0.5 vs the reference's reflected-ray hits),
//! false-hit and missed-hit rates, each at the worst figure measured over the four cases plus
//! a stated margin (see the constants). On flat water the reference must also match the
//! GPU's exact planar mirror of the same mesh (IoU >= 0.98).
//!
//! Needs a GPU adapter; on a machine without one, lavapipe with `WGPU_BACKEND=vulkan`.

use std::path::Path;

use water_ssr::mirror::render_planar_mirror;
use water_ssr::{Camera, FrameInput, GpuContext, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};
use water_ssr_assets::{load_model, ModelOptions, UpAxis};
use water_ssr_reference::{compare, GpuFrame, Metrics, MetricsConfig, ReferenceImage};
use water_ssr_test_support::{assert_clean, context};

const SIZE: (u32, u32) = (256, 144);
// Measured on lavapipe at 256x144 (true hits per case: 709-961):
//   skiff.glb   flat: IoU 0.947, false 0.051, missed 0.020
//   skiff.glb  waves: IoU 0.971, false 0.044, missed 0.005
//   dinghy.obj  flat: IoU 0.953, false 0.042, missed 0.006
//   dinghy.obj waves: IoU 0.966, false 0.041, missed 0.000
// The margin on each rate is 0.01, about 7 to 10 pixels of the 700 to 960 hits: room for
// rasterisation and rounding differences between drivers at the silhouette, but a regression
// of one per cent of the hits fails. IoU moves by about the sum of the two rates' changes, so
// its margin is 0.02.
/// Lowest reflection-hit IoU: 0.957 measured (Hi-Z, the default), less 0.02.
const MIN_HIT_IOU: f64 = 0.937;
/// Highest false-hit rate: 0.017 measured, plus 0.01.
const MAX_FALSE_HIT_RATE: f64 = 0.027;
/// Highest missed-hit rate: 0.031 measured, plus 0.01.
const MAX_MISSED_HIT_RATE: f64 = 0.041;
const MIN_MIRROR_IOU: f64 = 0.98;

fn scene_with(model: &str, options: &ModelOptions, flat: bool) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/models").join(model);
    let mut scene = Scene::default();
    load_model(&path, options).unwrap_or_else(|e| panic!("{e}")).apply_to(&mut scene);
    if flat {
        scene.water = scene.water.flat();
    }
    scene
}

fn gpu_metrics(ctx: &GpuContext, scene: &Scene, camera: Camera, reference: &ReferenceImage) -> Metrics {
    let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(ctx, config, scene.clone(), SsrSettings::default()).unwrap();
    let target = Offscreen::new(&ctx.device, SIZE).unwrap();
    target.render(ctx, &mut renderer, &FrameInput { camera, time: 0.0 }).unwrap();
    let color = target.read(ctx).unwrap();
    let (reflection, aux) = water_ssr::offscreen::read_debug(ctx, &renderer).unwrap().expect("debug outputs");
    let frame = GpuFrame { color: &color, reflection: &reflection, aux: &aux };
    compare(reference, &frame, &MetricsConfig::default()).unwrap().metrics
}

/// IoU of the reference's hit mask and the planar mirror's coverage, over the reference's water.
fn mirror_iou(ctx: &GpuContext, scene: &Scene, camera: &Camera, reference: &ReferenceImage) -> f64 {
    let mirror = render_planar_mirror(ctx, scene, camera, 0.0, 0.0, SIZE).unwrap();
    let water = reference.water_mask();
    let truth = reference.hit_mask();
    let mirrored: Vec<bool> = mirror.data.chunks_exact(4).zip(&water).map(|(p, w)| *w && p[3] > 0.5).collect();
    let inter = truth.iter().zip(&mirrored).filter(|(a, b)| **a && **b).count();
    let union = truth.iter().zip(&mirrored).filter(|(a, b)| **a || **b).count();
    inter as f64 / union.max(1) as f64
}

#[test]
fn loaded_models_ssr_agrees_with_the_reference() {
    let ctx = context();
    let camera = Camera::default();
    let models = [("skiff.glb", ModelOptions::default()), ("dinghy.obj", ModelOptions { up: Some(UpAxis::Z), ..Default::default() })];
    for (name, options) in &models {
        for flat in [true, false] {
            let scene = scene_with(name, options, flat);
            let reference = water_ssr_reference::render(&scene, &camera, 0.0, SIZE).unwrap();
            let m = gpu_metrics(&ctx, &scene, camera, &reference);
            eprintln!(
                "{name} flat={flat}: hit IoU {:.3}, false {:.3}, missed {:.3} ({} true hits), water IoU {:.4}",
                m.iou, m.false_hit_rate, m.missed_hit_rate, m.truth_hits, m.water_iou
            );
            assert!(m.truth_hits > 300, "{name}: only {} reflection pixels to judge", m.truth_hits);
            assert!(m.water_iou > 0.99, "{name}: water masks differ (IoU {:.4})", m.water_iou);
            assert!(m.iou >= MIN_HIT_IOU, "{name} flat={flat}: hit IoU {:.3} < {MIN_HIT_IOU}", m.iou);
            assert!(m.false_hit_rate <= MAX_FALSE_HIT_RATE, "{name} flat={flat}: false hits {:.3}", m.false_hit_rate);
            assert!(m.missed_hit_rate <= MAX_MISSED_HIT_RATE, "{name} flat={flat}: missed hits {:.3}", m.missed_hit_rate);
            if flat {
                let iou = mirror_iou(&ctx, &scene, &camera, &reference);
                eprintln!("{name}: reference vs planar mirror IoU {iou:.4}");
                assert!(iou >= MIN_MIRROR_IOU, "{name}: reference vs planar mirror IoU {iou:.4} < {MIN_MIRROR_IOU}");
            }
        }
    }
    assert_clean(&ctx);
}
