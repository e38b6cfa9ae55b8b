//! The same loaded model in the GPU renderer and in the CPU reference tracer: a glTF and an
//! OBJ boat (tests/data/models), on flat water and on the built-in waves, rendered with SSR
//! and judged against the reference's reflection hits.
//!
//! Bounds: reflection-hit IoU (GPU SSR coverage > 0.5 vs the reference's reflected-ray hits),
//! false-hit and missed-hit rates, each at the worst figure measured over the four cases plus
//! a stated margin (see the constants). On flat water the reference must also match the
//! GPU's exact planar mirror of the same mesh (IoU >= 0.98).
//!
//! The textured checker boat (tests/checker) is held to the same comparison, with its texture
//! judged too: FLIP over the hit pixels within what the same boat gets untextured, both
//! checker colours where the reference reflects them, and its primary-view pixels as the
//! reference colours them.
//!
//! Needs a GPU adapter; on a machine without one, lavapipe with `WGPU_BACKEND=vulkan`.

mod checker;

use std::path::Path;

use water_ssr::mirror::render_planar_mirror;
use water_ssr::readback::Image;
use water_ssr::{Camera, FrameInput, GpuContext, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};
use water_ssr_assets::{load_model, ModelOptions, UpAxis};
use water_ssr_reference::color::srgb8;
use water_ssr_reference::{compare, GpuFrame, Metrics, MetricsConfig, PixelKind, ReferenceImage};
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

/// A GPU frame at time 0: the final image and the water pass's debug outputs.
struct Frame {
    color: Image<u8>,
    reflection: Image<f32>,
    aux: Image<f32>,
}

fn gpu_frame(ctx: &GpuContext, scene: &Scene, camera: Camera, ssr: SsrSettings) -> Frame {
    let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(ctx, config, scene.clone(), ssr).unwrap();
    let target = Offscreen::new(&ctx.device, SIZE).unwrap();
    target.render(ctx, &mut renderer, &FrameInput { camera, time: 0.0 }).unwrap();
    let color = target.read(ctx).unwrap();
    let (reflection, aux) = water_ssr::offscreen::read_debug(ctx, &renderer).unwrap().expect("debug outputs");
    Frame { color, reflection, aux }
}

fn gpu_metrics(ctx: &GpuContext, scene: &Scene, camera: Camera, reference: &ReferenceImage) -> Metrics {
    let f = gpu_frame(ctx, scene, camera, SsrSettings::default());
    let frame = GpuFrame { color: &f.color, reflection: &f.reflection, aux: &f.aux };
    compare(reference, &frame, &MetricsConfig::default()).unwrap().metrics
}

/// IoU of the reference's hit mask and the planar mirror's coverage, over the reference's
/// water, and the mean |sRGB difference| of the reflected colour where both reflect the boat.
fn mirror_agreement(ctx: &GpuContext, scene: &Scene, camera: &Camera, reference: &ReferenceImage) -> (f64, f64) {
    let mirror = render_planar_mirror(ctx, scene, camera, 0.0, 0.0, SIZE).unwrap();
    let water = reference.water_mask();
    let truth = reference.hit_mask();
    let mirrored: Vec<bool> = mirror.data.chunks_exact(4).zip(&water).map(|(p, w)| *w && p[3] > 0.5).collect();
    let both: Vec<usize> = (0..truth.len()).filter(|&i| truth[i] && mirrored[i]).collect();
    let union = truth.iter().zip(&mirrored).filter(|(a, b)| **a || **b).count();
    let diff: f64 = both
        .iter()
        .map(|&i| {
            let r = reference.pixels[i].reflected;
            (0..3).map(|c| (f64::from(srgb8(r[c])) - f64::from(srgb8(mirror.data[4 * i + c]))).abs()).sum::<f64>() / 765.0
        })
        .sum();
    (both.len() as f64 / union.max(1) as f64, diff / both.len().max(1) as f64)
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
                let (iou, _) = mirror_agreement(&ctx, &scene, &camera, &reference);
                eprintln!("{name}: reference vs planar mirror IoU {iou:.4}");
                assert!(iou >= MIN_MIRROR_IOU, "{name}: reference vs planar mirror IoU {iou:.4} < {MIN_MIRROR_IOU}");
            }
        }
    }
    assert_clean(&ctx);
}

/// The checker boat, written into a folder of its own for each test (tests run in parallel),
/// textured or with its texture taken away (the same boat, drawn with its factors alone).
fn checker_scene(test: &str, flat: bool, textured: bool) -> Scene {
    let path = checker::write_checker_boat(&Path::new(env!("CARGO_TARGET_TMPDIR")).join("gpu_models").join(test), true);
    let mut model = load_model(&path, &ModelOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    if !textured {
        model.mesh.textures.clear();
        model.mesh.parts.clear();
    }
    let mut scene = Scene::default();
    model.apply_to(&mut scene);
    if flat {
        scene.water = scene.water.flat();
    }
    scene
}

/// The bound for the textured boat's reflection-hit IoU.
const MIN_TEXTURED_HIT_IOU: f64 = 0.95;
/// FLIP over hit pixels of the textured diffuse boat (`specular` 0, so that SSR's
/// view-independent colour is the exact answer), flat water then waves: measured 0.029 and
/// 0.015, plus the margin that the `compare` tests allow on every figure. Until the exact hit
/// test these were bounded as the same boat untextured plus that margin, then 0.043 + 0.02 and
/// 0.037 + 0.02; the untextured boat now reaches 0.009 and 0.001, which leaves the texture's
/// own resampling (the reflection reads the rendered image, filtered between its pixels, where
/// the reference samples the texture at the exact point) as most of what remains.
const MAX_DIFFUSE_TEXTURED_FLIP_HITS: [f64; 2] = [0.029 + 0.02, 0.015 + 0.02];
/// FLIP over hit pixels of the textured boat with the default material, flat water then
/// waves, as measured (the same boat untextured: 0.205 and 0.116), plus that margin. Higher
/// than untextured, and than the built-in boat's 0.132 on the `calm` case, because SSR
/// shows the boat as the camera sees it: the Blinn-Phong highlight that the water point sees
/// on the box's flat side (and the reference draws, like the planar mirror) is missing, and
/// on saturated orange and teal that costs more FLIP than on grey. The diffuse bound above
/// is the one that judges the texture.
const MAX_TEXTURED_FLIP_HITS: [f64; 2] = [0.288 + 0.02, 0.170 + 0.02];

/// The checker boat against the reference on flat water and on waves, with the default
/// material and with a diffuse one (no highlight, so that SSR's view-independent colour is
/// the exact answer): hit IoU and rates as the loaded models get, FLIP over hit pixels within
/// the untextured boat's (diffuse) or the measured figure (default), and on flat water the
/// reference's reflected texture against the planar mirror's (the GPU's exact answer).
#[test]
fn the_textured_boat_agrees_with_the_reference() {
    let ctx = context();
    let camera = Camera::default();
    for (water, flat) in [(0, true), (1, false)] {
        for diffuse in [false, true] {
            let mut flips = Vec::new();
            for textured in [false, true] {
                let mut scene = checker_scene("agreement", flat, textured);
                if diffuse {
                    scene.material.specular = 0.0;
                }
                let reference = water_ssr_reference::render(&scene, &camera, 0.0, SIZE).unwrap();
                let m = gpu_metrics(&ctx, &scene, camera, &reference);
                let case = format!("checker flat={flat} diffuse={diffuse} textured={textured}");
                eprintln!(
                    "{case}: hit IoU {:.3}, false {:.3}, missed {:.3} ({} true hits), FLIP hits {:.3}, water IoU {:.4}",
                    m.iou, m.false_hit_rate, m.missed_hit_rate, m.truth_hits, m.flip_hits, m.water_iou
                );
                assert!(m.truth_hits > 300, "{case}: only {} reflection pixels to judge", m.truth_hits);
                assert!(m.water_iou > 0.99, "{case}: water masks differ (IoU {:.4})", m.water_iou);
                assert!(m.iou >= MIN_TEXTURED_HIT_IOU, "{case}: hit IoU {:.3} < {MIN_TEXTURED_HIT_IOU}", m.iou);
                assert!(m.false_hit_rate <= MAX_FALSE_HIT_RATE, "{case}: false hits {:.3}", m.false_hit_rate);
                assert!(m.missed_hit_rate <= MAX_MISSED_HIT_RATE, "{case}: missed hits {:.3}", m.missed_hit_rate);
                flips.push(m.flip_hits);
                if flat && textured {
                    let (iou, diff) = mirror_agreement(&ctx, &scene, &camera, &reference);
                    eprintln!("{case}: reference vs planar mirror IoU {iou:.4}, mean |sRGB diff| of the reflected colour {diff:.4}");
                    assert!(iou >= MIN_MIRROR_IOU, "{case}: reference vs planar mirror IoU {iou:.4} < {MIN_MIRROR_IOU}");
                    assert!(diff <= 0.003, "{case}: the reference's reflected texture differs from the mirror's by {diff:.4}");
                }
            }
            let [untextured, textured] = [flips[0], flips[1]];
            if diffuse {
                let bound = MAX_DIFFUSE_TEXTURED_FLIP_HITS[water];
                assert!(textured <= bound, "flat={flat}, diffuse: FLIP over hits {textured:.3} > {bound:.3} (untextured {untextured:.3})");
            } else {
                let bound = MAX_TEXTURED_FLIP_HITS[water];
                assert!(textured <= bound, "flat={flat}: FLIP over hits {textured:.3} > {bound:.3}");
            }
        }
    }
    assert_clean(&ctx);
}

/// Counts of pixels by checker square, reference first then GPU: `[reference][gpu]`, index 0
/// orange, 1 teal, 2 neither.
type SquareCounts = [[usize; 3]; 3];

fn square_index(linear: [f32; 3]) -> usize {
    match checker::square(linear) {
        Some(checker::Square::Orange) => 0,
        Some(checker::Square::Teal) => 1,
        None => 2,
    }
}

/// `counts`' pixels of each square in the reference and in the GPU image, and the share of
/// the reference's square pixels that the GPU shows as the same square.
fn square_summary(counts: &SquareCounts) -> ([usize; 2], [usize; 2], f64) {
    let reference = [0, 1].map(|s| counts[s].iter().sum::<usize>());
    let gpu = [0, 1].map(|s| counts.iter().map(|row| row[s]).sum::<usize>());
    let agree = (counts[0][0] + counts[1][1]) as f64 / (reference[0] + reference[1]).max(1) as f64;
    (reference, gpu, agree)
}

/// Fewest pixels of each checker square the textured views must show, in the reflection and
/// in the primary view (measured: see the tests' output), so that each square is judged.
const MIN_SQUARE_PIXELS: usize = 100;
/// Lowest share of the reference's square pixels that the GPU shows as the same square.
const MIN_SQUARE_AGREEMENT: f64 = 0.9;

/// The texture appears in the water's reflection layer where the reference says it should:
/// where both reflect the boat, each pixel's reflected colour (GPU: the SSR colour over its
/// coverage) is classed as orange, teal or neither, and the classes must agree. Without its
/// texture the same boat reflects no square at all.
#[test]
fn both_checker_squares_appear_in_the_reflection_where_the_reference_puts_them() {
    let ctx = context();
    let camera = Camera::default();
    for flat in [true, false] {
        for textured in [true, false] {
            let scene = checker_scene("reflection", flat, textured);
            let reference = water_ssr_reference::render(&scene, &camera, 0.0, SIZE).unwrap();
            let gpu = gpu_frame(&ctx, &scene, camera, SsrSettings::default());
            let mut counts: SquareCounts = [[0; 3]; 3];
            for (i, px) in reference.pixels.iter().enumerate() {
                let ssr = &gpu.reflection.data[4 * i..4 * i + 4];
                if px.reflection_hit() && gpu.aux.data[4 * i] > 0.5 && ssr[3] > 0.5 {
                    let seen = [ssr[0] / ssr[3], ssr[1] / ssr[3], ssr[2] / ssr[3]];
                    counts[square_index(px.reflected.to_array())][square_index(seen)] += 1;
                }
            }
            let (in_reference, in_gpu, agree) = square_summary(&counts);
            eprintln!(
                "checker reflection flat={flat} textured={textured}: orange/teal pixels reference {in_reference:?}, GPU {in_gpu:?}, agreement {agree:.3} ({counts:?})"
            );
            if textured {
                assert!(in_reference.iter().chain(&in_gpu).all(|&n| n >= MIN_SQUARE_PIXELS), "flat={flat}: both squares must be reflected");
                assert!(agree >= MIN_SQUARE_AGREEMENT, "flat={flat}: the GPU reflects the reference's square at {agree:.3} of its pixels");
            } else {
                assert_eq!(in_reference, [0, 0], "flat={flat}: untextured, the reference reflects no square");
                assert_eq!(in_gpu, [0, 0], "flat={flat}: untextured, the GPU reflects no square");
            }
        }
    }
    assert_clean(&ctx);
}

/// Highest mean |sRGB difference| of the textured boat's primary-view pixels, GPU against
/// reference, with SSR off (measured: see the output); `gpu_agreement` holds the built-in
/// boat to 0.003.
const MAX_BOAT_PIXEL_DIFF: f64 = 0.003;

/// The primary view shows the texture as the reference does: the boat's own pixels (SSR off,
/// so nothing else differs) agree in colour, and both squares are seen.
#[test]
fn the_primary_view_shows_the_texture_as_the_reference_does() {
    let ctx = context();
    let camera = Camera::default();
    let scene = checker_scene("primary", true, true);
    let reference = water_ssr_reference::render(&scene, &camera, 0.0, SIZE).unwrap();
    let gpu = gpu_frame(&ctx, &scene, camera, SsrSettings { enabled: false, ..SsrSettings::default() });
    let rgba = reference.srgb_rgba8();
    let mut counts: SquareCounts = [[0; 3]; 3];
    let mut diff = 0.0;
    let boat: Vec<usize> =
        (0..reference.pixels.len()).filter(|&i| reference.pixels[i].kind == PixelKind::Boat && gpu.aux.data[4 * i] < 0.5).collect();
    for &i in &boat {
        let linear = |c: &[u8]| [0, 1, 2].map(|k| water_ssr::scene::texture::srgb_to_linear(c[k]));
        counts[square_index(linear(&rgba[4 * i..]))][square_index(linear(&gpu.color.data[4 * i..]))] += 1;
        diff += (0..3).map(|c| (f64::from(rgba[4 * i + c]) - f64::from(gpu.color.data[4 * i + c])).abs()).sum::<f64>() / 765.0;
    }
    let diff = diff / boat.len().max(1) as f64;
    let (in_reference, in_gpu, agree) = square_summary(&counts);
    eprintln!("checker primary view: {} boat pixels, mean |sRGB diff| {diff:.4}; orange/teal reference {in_reference:?}, GPU {in_gpu:?}, agreement {agree:.3}", boat.len());
    assert!(in_reference.iter().chain(&in_gpu).all(|&n| n >= MIN_SQUARE_PIXELS), "both squares must be seen");
    assert!(agree >= MIN_SQUARE_AGREEMENT, "the GPU shows the reference's square at {agree:.3} of its pixels");
    assert!(diff <= MAX_BOAT_PIXEL_DIFF, "boat colour differs by {diff:.4} on average");
    assert_clean(&ctx);
}
