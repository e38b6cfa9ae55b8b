//! One picture per comparison: reference and GPU images, the reflection layer's FLIP error
//! and the hit classification, as a 2 x 2 panel.

use crate::metrics::{Comparison, HitClass};
use crate::trace::{HitVisibility, ReferenceImage};

/// Panel colours of the hit classes (sRGB), also used by the report's legend.
pub fn class_color(class: HitClass) -> [u8; 3] {
    match class {
        HitClass::Outside => [0, 0, 0],
        HitClass::BothSky => [24, 36, 72],
        HitClass::Hit => [40, 170, 70],
        HitClass::FalseHit => [230, 40, 40],
        HitClass::WrongDistance => [250, 160, 30],
        HitClass::Missed => [40, 200, 235],
    }
}

/// The panel as RGBA8, `2 * width` x `2 * height`: top left the reference, top right the GPU
/// frame (`gpu_rgba`, sRGB RGBA8), bottom left the reflection-layer FLIP error (magma, 0 to
/// 1), bottom right the hit classes ([`class_color`], at half brightness for the misses and
/// wrong distances that are unavoidable: their true hit point is not in the depth buffer).
/// Pixels outside the judged water are the reference image, darkened.
pub fn heat_map(reference: &ReferenceImage, gpu_rgba: &[u8], cmp: &Comparison) -> Vec<u8> {
    let (w, h) = (cmp.width as usize, cmp.height as usize);
    let ref_rgba = reference.srgb_rgba8();
    let lut = nv_flip::magma_lut().to_vec();
    let mut out = vec![0u8; 4 * 4 * w * h];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let src = |img: &[u8]| [img[4 * i], img[4 * i + 1], img[4 * i + 2]];
            let dim = src(&ref_rgba).map(|c| c / 4);
            let class = cmp.classes[i];
            let flip = if class == HitClass::Outside {
                dim
            } else {
                let k = 3 * ((cmp.flip_reflection[i].clamp(0.0, 1.0) * 255.0).round() as usize);
                [lut[k], lut[k + 1], lut[k + 2]]
            };
            let classes = match class {
                HitClass::Outside => dim,
                HitClass::Missed | HitClass::WrongDistance if unavoidable(reference, i) => class_color(class).map(|c| c / 2),
                _ => class_color(class),
            };
            for (qx, qy, rgb) in [(0, 0, src(&ref_rgba)), (1, 0, src(gpu_rgba)), (0, 1, flip), (1, 1, classes)] {
                let o = 4 * ((qy * h + y) * 2 * w + qx * w + x);
                out[o..o + 4].copy_from_slice(&[rgb[0], rgb[1], rgb[2], 255]);
            }
        }
    }
    out
}

/// Whether the true hit point of pixel `i` is one no screen-space tracer can find.
fn unavoidable(reference: &ReferenceImage, i: usize) -> bool {
    reference.pixels[i].hit_visibility.is_some_and(|v| v != HitVisibility::OnScreen)
}
