//! Shared helpers of the GPU integration tests: render a frame with debug outputs and
//! measure its reflection layer against the planar-mirror ground truth.
#![allow(dead_code)]

use glam::Vec3;
use water_ssr::readback::Image;
use water_ssr::{Camera, FrameInput, GpuContext, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};

/// Test image size: small, because lavapipe runs on the CPU.
pub const SIZE: (u32, u32) = (320, 180);

/// The headless context and the cleanliness check are the workspace's shared ones
/// (`water-ssr-test-support`): `assert_clean` fails on any validation error and on any
/// warning or error that wgpu, wgpu-hal, naga or water-ssr logged.
pub use water_ssr_test_support::{assert_clean, context};

/// One rendered frame: final image and the water pass's debug outputs.
pub struct Frame {
    pub color: Image<u8>,
    pub reflection: Image<f32>,
    pub aux: Image<f32>,
}

pub fn render(ctx: &GpuContext, scene: &Scene, ssr: &SsrSettings, camera: Camera, size: (u32, u32)) -> Frame {
    let config = RendererConfig { size, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(ctx, config, scene.clone(), ssr.clone()).expect("renderer");
    let target = Offscreen::new(&ctx.device, size).expect("target");
    target.render(ctx, &mut renderer, &FrameInput { camera, time: 0.0 }).expect("render");
    let color = target.read(ctx).expect("read colour");
    let (reflection, aux) = water_ssr::offscreen::read_debug(ctx, &renderer).expect("read debug").expect("debug outputs");
    Frame { color, reflection, aux }
}

/// The cameras of the mirror tests: the default view, a low view from the bow quarter and a
/// high view from the stern quarter.
pub fn mirror_cameras() -> [Camera; 3] {
    let base = Camera::default();
    [
        base,
        Camera { eye: Vec3::new(8.0, 1.6, -6.5), target: Vec3::new(0.0, 0.8, 0.0), ..base },
        Camera { eye: Vec3::new(-9.0, 5.0, 6.0), target: Vec3::new(0.0, 0.3, 0.0), ..base },
    ]
}

/// SSR reflection layer against the mirror image, over visible water pixels.
#[derive(Clone)]
pub struct MirrorScore {
    /// Intersection over union of the reflection-hit masks.
    pub iou: f64,
    /// Mean FLIP over the pixels both show.
    pub flip: f64,
    /// Mean absolute sRGB difference (0..1) over the pixels both show.
    pub mean_abs: f64,
    /// Pixels both show.
    pub both: usize,
    /// FLIP error per pixel, zero outside the pixels both show.
    pub flip_map: Vec<f32>,
}

impl std::fmt::Debug for MirrorScore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "IoU {:.3}, FLIP {:.3}, mean |d| {:.4}, {} px", self.iou, self.flip, self.mean_abs, self.both)
    }
}

pub fn srgb8(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

fn unpremultiplied(img: &Image<f32>, i: usize) -> [u8; 3] {
    let a = img.data[4 * i + 3].max(1e-4);
    [0, 1, 2].map(|c| srgb8(img.data[4 * i + c] / a))
}

pub fn score(frame: &Frame, mirror: &Image<f32>) -> MirrorScore {
    let n = (frame.aux.width * frame.aux.height) as usize;
    let (mut inter, mut union) = (0usize, 0usize);
    let mut ssr_rgb = vec![0u8; 3 * n];
    let mut mirror_rgb = vec![0u8; 3 * n];
    let mut both = vec![false; n];
    for i in 0..n {
        if frame.aux.data[4 * i] < 0.5 {
            continue;
        }
        let s = frame.reflection.data[4 * i + 3] > 0.5;
        let m = mirror.data[4 * i + 3] > 0.5;
        inter += usize::from(s && m);
        union += usize::from(s || m);
        if s && m {
            both[i] = true;
            ssr_rgb[3 * i..3 * i + 3].copy_from_slice(&unpremultiplied(&frame.reflection, i));
            mirror_rgb[3 * i..3 * i + 3].copy_from_slice(&unpremultiplied(mirror, i));
        }
    }
    let (w, h) = (frame.aux.width, frame.aux.height);
    let mean_abs = (0..n)
        .filter(|&i| both[i])
        .map(|i| (0..3).map(|c| (ssr_rgb[3 * i + c] as f64 - mirror_rgb[3 * i + c] as f64).abs() / 255.0).sum::<f64>() / 3.0)
        .sum::<f64>();
    let flip_map = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &mirror_rgb),
        nv_flip::FlipImageRgb8::with_data(w, h, &ssr_rgb),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
    .to_vec();
    let count = both.iter().filter(|&&b| b).count();
    let flip_map: Vec<f32> = flip_map.iter().zip(&both).map(|(&f, &b)| if b { f } else { 0.0 }).collect();
    let flip = flip_map.iter().map(|&f| f as f64).sum::<f64>();
    let denom = count.max(1) as f64;
    MirrorScore {
        iou: if union == 0 { 0.0 } else { inter as f64 / union as f64 },
        flip: flip / denom,
        mean_abs: mean_abs / denom,
        both: count,
        flip_map,
    }
}

/// Writes the SSR layer, the mirror and their difference as PNGs under target/test-output.
pub fn save_failure(name: &str, frame: &Frame, mirror: &Image<f32>, score: &MirrorScore) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("test-output");
    let _ = std::fs::create_dir_all(&dir);
    let (w, h) = (frame.aux.width, frame.aux.height);
    let n = (w * h) as usize;
    let to_rgba = |img: &Image<f32>| -> Vec<u8> {
        (0..n)
            .flat_map(|i| {
                let [r, g, b] = unpremultiplied(img, i);
                [r, g, b, 255]
            })
            .collect()
    };
    let (a, b) = (to_rgba(&frame.reflection), to_rgba(mirror));
    let flip = nv_flip::FlipImageFloat::with_data(w, h, &score.flip_map).apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let diff: Vec<u8> = flip.chunks(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
    for (suffix, data) in [("ssr", &a), ("mirror", &b), ("flip", &diff)] {
        let path = dir.join(format!("{name}_{suffix}.png"));
        if image::save_buffer(&path, data, w, h, image::ExtendedColorType::Rgba8).is_ok() {
            eprintln!("wrote {}", path.display());
        }
    }
    let _ = image::save_buffer(dir.join(format!("{name}_final.png")), &frame.color.data, w, h, image::ExtendedColorType::Rgba8);
}
