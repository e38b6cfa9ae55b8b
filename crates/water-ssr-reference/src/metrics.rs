//! Error of a GPU frame against the reference, over the water pixels.
//!
//! The comparison domain is the pixels that both renderers show as visible water (the
//! reference's water mask and the GPU's `aux.r`); how well those masks agree is reported
//! separately as `water_iou`, so that SSR errors are not mixed with rasterisation edges.
//!
//! - **Hit masks.** The reference hits where the reflected ray reaches the boat; the GPU
//!   where the reflection coverage `reflection.a > 0.5`.
//! - **IoU** of the two hit masks (1 when neither has a hit).
//! - **False-hit rate**: the fraction of the GPU's hits that are wrong: the truth sees the
//!   sky there, or the GPU's hit distance differs from the true one by more than
//!   `distance_tolerance + distance_tolerance_rel * true distance`.
//! - **Missed-hit rate**: the fraction of the true hits the GPU shows as sky.
//! - **Misses explained**: every true hit the GPU shows as sky or at the wrong distance is
//!   *unavoidable* when the true hit point is off screen, hidden behind nearer geometry, or
//!   between the pixel centres of a silhouette (the depth buffer holds no sample of it: no
//!   screen-space tracer can find it), else *avoidable*; both as fractions of the true hits,
//!   with the silhouette share also given alone (`unsampled_miss_rate`).
//! - **Reflection layer**: the reflected colour the water adds before `reflectivity`:
//!   reference = boat colour on a hit, else sky along the reflected ray; GPU =
//!   `ssr.rgb + (1 - ssr.a) * sky`, with the same sky (the reference's), so that the layer's
//!   error is the SSR's alone. Clamped, sRGB-encoded, then mean FLIP (nv-flip, default
//!   pixels per degree) and PSNR over the domain; `flip_hits` is the mean FLIP over the
//!   pixels where either image shows a hit.
//! - **Final image**: mean FLIP and PSNR of the sRGB outputs over the same domain.
//!
//! PSNR is on sRGB values in [0, 1] over the three channels and capped at 100 dB (identical).

use serde::Serialize;
use water_ssr::readback::Image;

use crate::color::srgb8;
use crate::trace::{HitVisibility, ReferenceImage};

/// Highest PSNR reported, for identical images.
pub const PSNR_CAP_DB: f64 = 100.0;

/// A comparison could not be made.
#[derive(Debug, thiserror::Error)]
pub enum MetricsError {
    /// A GPU image does not have the reference's size.
    #[error("GPU {what} is {got:?} pixels but the reference is {expected:?}")]
    SizeMismatch {
        /// Which GPU image.
        what: &'static str,
        /// Reference size.
        expected: (u32, u32),
        /// The image's size.
        got: (u32, u32),
    },
}

/// The GPU frame to judge: final sRGB image and the water pass's debug outputs.
#[derive(Debug, Clone, Copy)]
pub struct GpuFrame<'a> {
    /// Final image, sRGB RGBA8.
    pub color: &'a Image<u8>,
    /// Reflection layer: rgb premultiplied SSR colour (linear), a coverage.
    pub reflection: &'a Image<f32>,
    /// r: visible water; g: hit distance (m).
    pub aux: &'a Image<f32>,
}

/// Tolerances of the comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsConfig {
    /// Absolute part of the hit-distance tolerance, metres.
    pub distance_tolerance: f32,
    /// Relative part of the hit-distance tolerance, a fraction of the true distance.
    pub distance_tolerance_rel: f32,
    /// FLIP's observer setting.
    pub pixels_per_degree: f32,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        Self { distance_tolerance: 0.2, distance_tolerance_rel: 0.05, pixels_per_degree: nv_flip::DEFAULT_PIXELS_PER_DEGREE }
    }
}

/// How one pixel's GPU reflection compares with the truth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HitClass {
    /// Not water in both images: not judged.
    Outside,
    /// Both reflect the sky.
    BothSky,
    /// Both reflect the boat, at distances within the tolerance.
    Hit,
    /// The GPU reflects the boat where the truth reflects the sky.
    FalseHit,
    /// Both reflect the boat, but the GPU's hit is farther than the tolerance from the truth's.
    WrongDistance,
    /// The GPU reflects the sky where the truth reflects the boat.
    Missed,
}

/// The summary figures of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// Pixels judged (water in both images).
    pub water_pixels: usize,
    /// IoU of the two water masks (agreement of the surfaces, not an SSR figure).
    pub water_iou: f64,
    /// Judged pixels whose true reflection is the boat.
    pub truth_hits: usize,
    /// Judged pixels where the GPU shows the boat.
    pub gpu_hits: usize,
    /// IoU of the hit masks.
    pub iou: f64,
    /// Wrong GPU hits (false or at the wrong distance) / GPU hits.
    pub false_hit_rate: f64,
    /// True hits the GPU misses / true hits.
    pub missed_hit_rate: f64,
    /// True hits the GPU misses or places wrongly although the camera sees the hit point /
    /// true hits: the tracer's own failures.
    pub avoidable_miss_rate: f64,
    /// True hits the GPU misses or places wrongly whose hit point is off screen, hidden or
    /// unsampled / true hits: beyond any screen-space method.
    pub unavoidable_miss_rate: f64,
    /// The part of `unavoidable_miss_rate` whose hit point faces the camera on screen but lies
    /// between pixel centres at a silhouette, so the depth buffer holds no sample of it.
    pub unsampled_miss_rate: f64,
    /// Mean FLIP of the reflection layer.
    pub flip_mean: f64,
    /// Mean FLIP of the reflection layer over the pixels where either image shows a hit (the
    /// boat's reflection and what SSR wrongly adds), unlike `flip_mean` not diluted by the
    /// sky-only water.
    pub flip_hits: f64,
    /// PSNR of the reflection layer, dB.
    pub psnr: f64,
    /// Mean FLIP of the final image over the judged pixels.
    pub flip_final: f64,
    /// PSNR of the final image over the judged pixels, dB.
    pub psnr_final: f64,
}

/// The figures with the per-pixel maps they come from.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Summary.
    pub metrics: Metrics,
    /// Per-pixel hit classification.
    pub classes: Vec<HitClass>,
    /// FLIP error of the reflection layer per pixel (0 outside the domain).
    pub flip_reflection: Vec<f32>,
    /// FLIP error of the final image per pixel (0 outside the domain).
    pub flip_final: Vec<f32>,
}

/// Compares `gpu` with `reference`.
pub fn compare(reference: &ReferenceImage, gpu: &GpuFrame<'_>, config: &MetricsConfig) -> Result<Comparison, MetricsError> {
    let expected = (reference.width, reference.height);
    for (what, got) in [
        ("colour image", (gpu.color.width, gpu.color.height)),
        ("reflection layer", (gpu.reflection.width, gpu.reflection.height)),
        ("aux buffer", (gpu.aux.width, gpu.aux.height)),
    ] {
        if got != expected {
            return Err(MetricsError::SizeMismatch { what, expected, got });
        }
    }
    let n = reference.pixels.len();
    let gpu_water: Vec<bool> = (0..n).map(|i| gpu.aux.data[4 * i] > 0.5).collect();
    let domain: Vec<bool> = (0..n).map(|i| gpu_water[i] && reference.pixels[i].is_water()).collect();
    let classes: Vec<HitClass> = (0..n).map(|i| classify(reference, gpu, config, &domain, i)).collect();
    let count = |f: &dyn Fn(HitClass) -> bool| classes.iter().filter(|&&c| f(c)).count();
    let truth_hits = count(&|c| matches!(c, HitClass::Hit | HitClass::WrongDistance | HitClass::Missed));
    let gpu_hits = count(&|c| matches!(c, HitClass::Hit | HitClass::WrongDistance | HitClass::FalseHit));
    let both = count(&|c| matches!(c, HitClass::Hit | HitClass::WrongDistance));
    let wrong = count(&|c| matches!(c, HitClass::FalseHit | HitClass::WrongDistance));
    let missed = count(&|c| c == HitClass::Missed);
    let misses = explain_misses(reference, &classes);

    let (ref_layer, gpu_layer) = reflection_layers(reference, gpu, &domain);
    let ref_final = masked_rgb(&reference.srgb_rgba8(), &domain);
    let gpu_final = masked_rgb(&gpu.color.data, &domain);
    let (w, h) = expected;
    let flip_reflection = flip_map(w, h, &ref_layer, &gpu_layer, &domain, config.pixels_per_degree);
    let flip_final = flip_map(w, h, &ref_final, &gpu_final, &domain, config.pixels_per_degree);
    let judged = domain.iter().filter(|&&d| d).count();
    let water_union = (0..n).filter(|&i| gpu_water[i] || reference.pixels[i].is_water()).count();
    let metrics = Metrics {
        water_pixels: judged,
        water_iou: ratio(judged, water_union, 1.0),
        truth_hits,
        gpu_hits,
        iou: ratio(both, truth_hits + gpu_hits - both, 1.0),
        false_hit_rate: ratio(wrong, gpu_hits, 0.0),
        missed_hit_rate: ratio(missed, truth_hits, 0.0),
        avoidable_miss_rate: ratio(misses.avoidable, truth_hits, 0.0),
        unavoidable_miss_rate: ratio(misses.unavoidable, truth_hits, 0.0),
        unsampled_miss_rate: ratio(misses.unsampled, truth_hits, 0.0),
        flip_mean: mean(&flip_reflection, judged),
        flip_hits: mean(&hit_values(&flip_reflection, &classes), truth_hits + gpu_hits - both),
        psnr: psnr(&ref_layer, &gpu_layer, judged),
        flip_final: mean(&flip_final, judged),
        psnr_final: psnr(&ref_final, &gpu_final, judged),
    };
    Ok(Comparison { width: w, height: h, metrics, classes, flip_reflection, flip_final })
}

/// Missed and wrong-distance pixels by whether the depth buffer holds their true hit point.
#[derive(Debug, Default)]
struct MissCounts {
    /// The depth buffer holds the hit point: the tracer's failure.
    avoidable: usize,
    /// Off screen, hidden or unsampled.
    unavoidable: usize,
    /// The unsampled part of `unavoidable`.
    unsampled: usize,
}

/// What a fallback changed, from the same frame judged without it and with it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct FallbackEffect {
    /// True hits that the frame without the fallback missed or placed wrongly and whose hit
    /// point no screen-space tracer can find (off screen, hidden, unsampled).
    pub unavoidable_misses: usize,
    /// Those of them that the fallback made right hits.
    pub filled: usize,
    /// Pixels right without the fallback (a right hit or both sky) that it made wrong (a
    /// false hit, a wrong distance or a miss).
    pub made_wrong: usize,
}

/// Compares `without` and `with`, the same frame judged against `reference` without and with
/// a fallback, pixel by pixel.
pub fn fallback_effect(reference: &ReferenceImage, without: &Comparison, with: &Comparison) -> FallbackEffect {
    let mut effect = FallbackEffect::default();
    for ((px, &before), &after) in reference.pixels.iter().zip(&without.classes).zip(&with.classes) {
        let unavoidable = px.hit_visibility.is_some_and(|v| v != HitVisibility::OnScreen);
        if unavoidable && matches!(before, HitClass::Missed | HitClass::WrongDistance) {
            effect.unavoidable_misses += 1;
            effect.filled += usize::from(after == HitClass::Hit);
        }
        let right = |c: HitClass| matches!(c, HitClass::Hit | HitClass::BothSky);
        effect.made_wrong += usize::from(right(before) && !right(after) && after != HitClass::Outside);
    }
    effect
}

fn explain_misses(reference: &ReferenceImage, classes: &[HitClass]) -> MissCounts {
    let mut counts = MissCounts::default();
    for (px, class) in reference.pixels.iter().zip(classes) {
        if matches!(class, HitClass::Missed | HitClass::WrongDistance) {
            match px.hit_visibility {
                Some(HitVisibility::OnScreen) | None => counts.avoidable += 1,
                Some(v) => {
                    counts.unavoidable += 1;
                    counts.unsampled += usize::from(v == HitVisibility::Unsampled);
                }
            }
        }
    }
    counts
}

fn classify(reference: &ReferenceImage, gpu: &GpuFrame<'_>, config: &MetricsConfig, domain: &[bool], i: usize) -> HitClass {
    if !domain[i] {
        return HitClass::Outside;
    }
    let gpu_hit = gpu.reflection.data[4 * i + 3] > 0.5;
    match (reference.pixels[i].hit_distance, gpu_hit) {
        (None, false) => HitClass::BothSky,
        (None, true) => HitClass::FalseHit,
        (Some(_), false) => HitClass::Missed,
        (Some(truth), true) => {
            let tolerance = config.distance_tolerance + config.distance_tolerance_rel * truth;
            if (gpu.aux.data[4 * i + 1] - truth).abs() > tolerance {
                HitClass::WrongDistance
            } else {
                HitClass::Hit
            }
        }
    }
}

/// Both reflection layers as sRGB RGB8, black outside the domain.
fn reflection_layers(reference: &ReferenceImage, gpu: &GpuFrame<'_>, domain: &[bool]) -> (Vec<u8>, Vec<u8>) {
    let n = domain.len();
    let (mut r, mut g) = (vec![0u8; 3 * n], vec![0u8; 3 * n]);
    for i in (0..n).filter(|&i| domain[i]) {
        let px = &reference.pixels[i];
        let ssr = &gpu.reflection.data[4 * i..4 * i + 4];
        let coverage = ssr[3].clamp(0.0, 1.0);
        for c in 0..3 {
            r[3 * i + c] = srgb8(px.reflected[c]);
            g[3 * i + c] = srgb8(ssr[c] + (1.0 - coverage) * px.sky[c]);
        }
    }
    (r, g)
}

fn masked_rgb(rgba: &[u8], domain: &[bool]) -> Vec<u8> {
    rgba.chunks_exact(4).zip(domain).flat_map(|(p, &d)| if d { [p[0], p[1], p[2]] } else { [0; 3] }).collect()
}

/// Mean FLIP of two sRGB RGBA8 images of one size over every pixel (alpha ignored), with
/// FLIP's default observer: [`Comparison`]'s final-image FLIP without the water domain, for
/// images of the same view from two renderers (the web test: the browser against `render`).
pub fn mean_flip_rgba8(reference: &Image<u8>, test: &Image<u8>) -> Result<f64, MetricsError> {
    let (w, h) = (reference.width, reference.height);
    if (test.width, test.height) != (w, h) {
        return Err(MetricsError::SizeMismatch { what: "image", expected: (w, h), got: (test.width, test.height) });
    }
    let everywhere = vec![true; (w * h) as usize];
    let (r, t) = (masked_rgb(&reference.data, &everywhere), masked_rgb(&test.data, &everywhere));
    Ok(mean(&flip_map(w, h, &r, &t, &everywhere, nv_flip::DEFAULT_PIXELS_PER_DEGREE), everywhere.len()))
}

fn flip_map(w: u32, h: u32, reference: &[u8], test: &[u8], domain: &[bool], ppd: f32) -> Vec<f32> {
    let map = nv_flip::flip(nv_flip::FlipImageRgb8::with_data(w, h, reference), nv_flip::FlipImageRgb8::with_data(w, h, test), ppd);
    map.to_vec().into_iter().zip(domain).map(|(e, &d)| if d { e } else { 0.0 }).collect()
}

/// The values at pixels where either image shows a hit, zero elsewhere.
fn hit_values(values: &[f32], classes: &[HitClass]) -> Vec<f32> {
    let hit = |c: &HitClass| matches!(c, HitClass::Hit | HitClass::WrongDistance | HitClass::FalseHit | HitClass::Missed);
    values.iter().zip(classes).map(|(&v, c)| if hit(c) { v } else { 0.0 }).collect()
}

fn ratio(num: usize, den: usize, empty: f64) -> f64 {
    if den == 0 {
        empty
    } else {
        num as f64 / den as f64
    }
}

fn mean(values: &[f32], count: usize) -> f64 {
    values.iter().map(|&v| f64::from(v)).sum::<f64>() / count.max(1) as f64
}

/// PSNR over the `count` domain pixels (outside them both images are black).
fn psnr(a: &[u8], b: &[u8], count: usize) -> f64 {
    let se: f64 = a.iter().zip(b).map(|(&x, &y)| ((f64::from(x) - f64::from(y)) / 255.0).powi(2)).sum();
    let mse = se / (3 * count.max(1)) as f64;
    if mse <= 0.0 {
        PSNR_CAP_DB
    } else {
        (10.0 * (1.0 / mse).log10()).min(PSNR_CAP_DB)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::{Pixel, PixelKind};
    use glam::Vec3;

    fn water(hit: Option<f32>, reflected: Vec3) -> Pixel {
        Pixel {
            kind: PixelKind::Water,
            color: reflected,
            reflected,
            sky: Vec3::splat(0.5),
            hit_distance: hit,
            surface: None,
            hit_visibility: hit.map(|_| HitVisibility::OnScreen),
        }
    }

    fn image<T: Copy>(w: u32, h: u32, px: &[[T; 4]]) -> Image<T> {
        Image { width: w, height: h, data: px.iter().flatten().copied().collect() }
    }

    #[test]
    fn mean_flip_of_whole_images_is_zero_for_equal_ones_and_grows_with_the_difference() {
        let grey = image(8, 8, &[[128u8, 128, 128, 255]; 64]);
        let mut one_white = grey.clone();
        one_white.data[..4].copy_from_slice(&[255, 255, 255, 255]);
        let white = image(8, 8, &[[255u8, 255, 255, 255]; 64]);
        assert_eq!(mean_flip_rgba8(&grey, &grey).unwrap(), 0.0);
        let (small, large) = (mean_flip_rgba8(&grey, &one_white).unwrap(), mean_flip_rgba8(&grey, &white).unwrap());
        assert!(0.0 < small && small < large, "{small} {large}");
        assert!(mean_flip_rgba8(&grey, &image(4, 4, &[[0u8; 4]; 16])).is_err(), "sizes differ");
    }

    #[test]
    fn classes_and_rates_follow_the_definitions() {
        let boat = Vec3::new(0.8, 0.1, 0.1);
        let reference = ReferenceImage {
            width: 6,
            height: 1,
            pixels: vec![
                water(Some(2.0), boat),
                water(Some(2.0), boat),
                water(None, Vec3::splat(0.5)),
                water(Some(3.0), boat),
                Pixel { kind: PixelKind::Boat, color: boat, ..Pixel::default() },
                water(None, Vec3::splat(0.5)),
            ],
            water_triangles: 0,
        };
        // Hit at the right distance, hit 1 m off (tolerance 0.3 m), false hit, missed, a boat
        // pixel that the GPU calls water (outside the domain), both reflecting the sky.
        let ssr = [0.8, 0.1, 0.1, 1.0];
        let reflection = image(6, 1, &[ssr, ssr, ssr, [0.0; 4], [0.0; 4], [0.0; 4]]);
        let water_at = |d: f32| [1.0, d, 0.0, 1.0];
        let aux = image(6, 1, &[water_at(2.05), water_at(3.0), water_at(4.0), water_at(0.0), water_at(0.0), water_at(0.0)]);
        let color = Image { width: 6, height: 1, data: reference.srgb_rgba8() };
        let cmp = compare(&reference, &GpuFrame { color: &color, reflection: &reflection, aux: &aux }, &MetricsConfig::default()).unwrap();
        use HitClass::*;
        assert_eq!(cmp.classes, vec![Hit, WrongDistance, FalseHit, Missed, Outside, BothSky]);
        let m = cmp.metrics;
        assert_eq!((m.water_pixels, m.truth_hits, m.gpu_hits), (5, 3, 3));
        assert!((m.water_iou - 5.0 / 6.0).abs() < 1e-12);
        assert!((m.iou - 0.5).abs() < 1e-12, "2 both / 4 union");
        assert!((m.false_hit_rate - 2.0 / 3.0).abs() < 1e-12);
        assert!((m.missed_hit_rate - 1.0 / 3.0).abs() < 1e-12);
        // The wrong-distance and the missed pixel, both with their hit point on screen.
        assert!((m.avoidable_miss_rate - 2.0 / 3.0).abs() < 1e-12 && m.unavoidable_miss_rate == 0.0);
        assert!(m.flip_mean > 0.0 && m.psnr < PSNR_CAP_DB);
        assert!(m.flip_hits > m.flip_mean, "the error is in the hit pixels");
        assert_eq!(m.psnr_final, PSNR_CAP_DB, "identical final images");
    }

    #[test]
    fn misses_of_unseen_hit_points_are_unavoidable() {
        let boat = Vec3::new(0.8, 0.1, 0.1);
        let with = |v| Pixel { hit_visibility: Some(v), ..water(Some(2.0), boat) };
        let reference = ReferenceImage {
            width: 5,
            height: 1,
            pixels: vec![
                with(HitVisibility::OnScreen),
                with(HitVisibility::OffScreen),
                with(HitVisibility::Hidden),
                with(HitVisibility::Unsampled),
                with(HitVisibility::Hidden),
            ],
            water_triangles: 0,
        };
        // The GPU misses the first four and finds the last.
        let missed = [1.0, 0.0, 0.0, 1.0];
        let reflection = image(5, 1, &[[0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4], [0.8, 0.1, 0.1, 1.0]]);
        let aux = image(5, 1, &[missed, missed, missed, missed, [1.0, 2.0, 0.0, 1.0]]);
        let color = Image { width: 5, height: 1, data: reference.srgb_rgba8() };
        let m = compare(&reference, &GpuFrame { color: &color, reflection: &reflection, aux: &aux }, &MetricsConfig::default())
            .unwrap()
            .metrics;
        assert_eq!(m.truth_hits, 5);
        assert!((m.avoidable_miss_rate - 0.2).abs() < 1e-12, "{m:?}");
        assert!((m.unavoidable_miss_rate - 0.6).abs() < 1e-12, "{m:?}");
        assert!((m.unsampled_miss_rate - 0.2).abs() < 1e-12, "{m:?}");
        assert!((m.missed_hit_rate - (m.avoidable_miss_rate + m.unavoidable_miss_rate)).abs() < 1e-12);
    }

    #[test]
    fn sizes_must_match() {
        let reference = ReferenceImage { width: 2, height: 1, pixels: vec![Pixel::default(); 2], water_triangles: 0 };
        let small = image(1, 1, &[[0.0f32; 4]]);
        let color = image(2, 1, &[[0u8; 4], [0u8; 4]]);
        let r = compare(&reference, &GpuFrame { color: &color, reflection: &small, aux: &small }, &MetricsConfig::default());
        assert!(matches!(r, Err(MetricsError::SizeMismatch { what: "reflection layer", .. })));
    }
}
