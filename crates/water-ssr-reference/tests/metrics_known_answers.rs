//! Known answers for the comparison metrics, on small hand-made images whose figures are
//! worked out by hand in the comments: PSNR, FLIP (from the FLIP paper's colour pipeline on
//! uniform images), IoU, false-hit and missed-hit rates on a hand-built mask, and the heat
//! map's class colours. Only the crate's public API is used; no GPU is needed.

use glam::Vec3;
use water_ssr::readback::Image;
use water_ssr_reference::color::srgb8;
use water_ssr_reference::heatmap::{class_color, heat_map};
use water_ssr_reference::metrics::PSNR_CAP_DB;
use water_ssr_reference::{compare, Comparison, GpuFrame, HitClass, HitVisibility, MetricsConfig, Pixel, PixelKind, ReferenceImage};

/// The linear value whose sRGB encoding is byte `s` (the inverse of the sRGB curve).
fn linear(s: u8) -> f32 {
    let c = f64::from(s) / 255.0;
    let l = if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) };
    let l = l as f32;
    assert_eq!(srgb8(l), s, "the test's linear value for sRGB {s} must encode back to it");
    l
}

/// A water pixel of the reference reflecting `reflected` (the sky there is black, so that a
/// GPU layer of coverage 1 is exactly its SSR colour).
fn water(reflected: f32, hit: Option<f32>) -> Pixel {
    let c = Vec3::splat(reflected);
    // A true hit point the camera sees: its misses count as avoidable.
    let hit_visibility = hit.map(|_| HitVisibility::OnScreen);
    Pixel { kind: PixelKind::Water, color: c, reflected: c, sky: Vec3::ZERO, hit_distance: hit, surface: None, hit_visibility }
}

/// The GPU side of a test case: per pixel, whether the GPU sees water, its SSR colour
/// (linear grey), coverage and hit distance.
#[derive(Clone, Copy)]
struct GpuPixel {
    water: bool,
    ssr: f32,
    coverage: f32,
    distance: f32,
}

const GPU_SKY: GpuPixel = GpuPixel { water: true, ssr: 0.0, coverage: 0.0, distance: 0.0 };

fn gpu_grey(ssr: f32) -> GpuPixel {
    GpuPixel { water: true, ssr, coverage: 1.0, distance: 0.0 }
}

fn gpu_hit(distance: f32) -> GpuPixel {
    GpuPixel { water: true, ssr: 0.5, coverage: 1.0, distance }
}

/// Runs `compare` on the hand-made pair; the GPU's final image is the reference's, unless
/// `color` is given.
fn judge(w: u32, h: u32, reference: Vec<Pixel>, gpu: &[GpuPixel], color: Option<Vec<u8>>) -> (ReferenceImage, Vec<u8>, Comparison) {
    assert_eq!(reference.len(), (w * h) as usize);
    assert_eq!(gpu.len(), reference.len());
    let reference = ReferenceImage { width: w, height: h, pixels: reference, water_triangles: 0 };
    let reflection = Image { width: w, height: h, data: gpu.iter().flat_map(|p| [p.ssr, p.ssr, p.ssr, p.coverage]).collect() };
    let aux = Image { width: w, height: h, data: gpu.iter().flat_map(|p| [f32::from(u8::from(p.water)), p.distance, 0.0, 1.0]).collect() };
    let color = Image { width: w, height: h, data: color.unwrap_or_else(|| reference.srgb_rgba8()) };
    let cmp = compare(&reference, &GpuFrame { color: &color, reflection: &reflection, aux: &aux }, &MetricsConfig::default()).unwrap();
    (reference, color.data, cmp)
}

fn close(got: f64, want: f64, tolerance: f64, what: &str) {
    assert!((got - want).abs() <= tolerance, "{what}: got {got}, the hand-computed value is {want} (± {tolerance})");
}

/// PSNR = 10 log10(1 / MSE), MSE over the judged pixels' three sRGB channels in [0, 1].
#[test]
fn psnr_of_hand_made_layers() {
    // 2 x 2, all water, the truth reflects white everywhere. The GPU shows black at one pixel:
    // squared error 1 in 3 of the 12 channel values, MSE 1/4, PSNR 10 log10 4 = 6.0206 dB.
    let white = linear(255);
    let truth = vec![water(white, None); 4];
    let gpu = [gpu_grey(0.0), gpu_grey(white), gpu_grey(white), gpu_grey(white)];
    let (_, _, cmp) = judge(2, 2, truth.clone(), &gpu, None);
    close(cmp.metrics.psnr, 10.0 * 4f64.log10(), 1e-9, "one black pixel of four");

    // sRGB 128 against 138 everywhere: error 10/255 in every channel, PSNR 20 log10 25.5 =
    // 28.1308 dB.
    let (a, b) = (linear(128), linear(138));
    let (_, _, cmp) = judge(2, 2, vec![water(a, None); 4], &[gpu_grey(b); 4], None);
    close(cmp.metrics.psnr, 20.0 * 25.5f64.log10(), 1e-9, "grey 128 against 138");

    // Only the judged water counts: pixels 2 and 3 are boat in the reference (their GPU
    // layer is black, but they are not judged). One wrong pixel of two: MSE 1/2, 3.0103 dB.
    let mut truth_half = truth;
    truth_half[2] = Pixel { kind: PixelKind::Boat, ..Pixel::default() };
    truth_half[3] = Pixel { kind: PixelKind::Boat, ..Pixel::default() };
    let (_, _, cmp) = judge(2, 2, truth_half, &[gpu_grey(0.0), gpu_grey(white), gpu_grey(0.0), gpu_grey(0.0)], None);
    assert_eq!(cmp.metrics.water_pixels, 2);
    close(cmp.metrics.psnr, 10.0 * 2f64.log10(), 1e-9, "one wrong pixel of two judged");

    // Identical layers: the documented cap, for the final image too.
    let (_, _, cmp) = judge(2, 2, vec![water(a, None); 4], &[gpu_grey(a); 4], None);
    assert_eq!((cmp.metrics.psnr, cmp.metrics.psnr_final), (PSNR_CAP_DB, PSNR_CAP_DB));
}

/// FLIP of two uniform images. The spatial (CSF) filters have unit sum and FLIP clamps at the
/// image edges, so a uniform image is unchanged by them, and the edge and point detectors
/// (zero-sum derivatives of a Gaussian) find no feature: the error is the colour term alone.
/// For greys the Hunt-adjusted a and b are 0, so HyAB is |ΔL*|, and the error is
/// e = |ΔL*|^0.7 remapped: e · 0.95 / (0.4 cmax) below 0.4 cmax, else
/// 0.95 + 0.05 (e - 0.4 cmax) / (0.6 cmax), where cmax = HyAB(green, blue)^0.7 of the
/// Hunt-adjusted CIELab primaries = 203.3017^0.7 = 41.27610 (the paper's q_c = 0.7,
/// p_c = 0.4, p_t = 0.95).
#[test]
fn flip_of_uniform_images_follows_the_papers_colour_pipeline() {
    let cmax = 203.301_65_f64.powf(0.7);
    let remap = |dl: f64| {
        let e = dl.powf(0.7);
        let pc = 0.4 * cmax;
        if e < pc {
            e * 0.95 / pc
        } else {
            0.95 + 0.05 * (e - pc) / (cmax - pc)
        }
    };
    // White against black: ΔL* = 100, e = 25.1189 (above 0.4 cmax = 16.5104): FLIP 0.96738.
    let (_, _, cmp) = judge(8, 8, vec![water(linear(255), None); 64], &[gpu_grey(0.0); 64], None);
    close(remap(100.0), 0.967_38, 1e-5, "the worked white-black value");
    close(cmp.metrics.flip_mean, remap(100.0), 2e-4, "white against black");
    // sRGB grey 128 (L* 53.5850) against 138 (L* 57.4778): ΔL* = 3.89274, e = 2.58928, below
    // 0.4 cmax: FLIP 0.148985.
    let (_, _, cmp) = judge(8, 8, vec![water(linear(128), None); 64], &[gpu_grey(linear(138)); 64], None);
    close(remap(57.477_756 - 53.585_013), 0.148_985, 1e-5, "the worked grey value");
    close(cmp.metrics.flip_mean, remap(57.477_756 - 53.585_013), 2e-4, "grey 128 against 138");
    // Every pixel carries the same error: the map is uniform.
    let first = cmp.flip_reflection[0];
    assert!(cmp.flip_reflection.iter().all(|&f| (f - first).abs() < 1e-5), "a uniform pair gives a uniform error map");
    // Identical images have no error.
    let (_, _, cmp) = judge(8, 8, vec![water(linear(128), None); 64], &[gpu_grey(linear(128)); 64], None);
    assert!(cmp.metrics.flip_mean.abs() < 1e-6, "identical layers: FLIP {}", cmp.metrics.flip_mean);
}

/// The hand-built mask, 8 x 4 (`.` sky reflection in both, `T` truth only, `G` GPU only,
/// `B` both at the right distance, `D` both but 1 m off, `#` reference boat, `o` GPU sees
/// no water):
///
/// ```text
/// . . . . . . . .
/// . T B B B G . .
/// . T B D B G . .
/// # # # # o o . .
/// ```
const MASK: [&str; 4] = ["........", ".TBBBG..", ".TBDBG..", "####oo.."];

fn mask_case() -> (ReferenceImage, Vec<u8>, Comparison) {
    let mut truth = Vec::new();
    let mut gpu = Vec::new();
    for row in MASK {
        for c in row.chars() {
            let (t, g) = match c {
                '.' => (water(0.2, None), GPU_SKY),
                'T' => (water(0.5, Some(4.0)), GPU_SKY),
                'B' => (water(0.5, Some(4.0)), gpu_hit(4.1)),
                // Tolerance at 4 m: 0.2 + 0.05 * 4 = 0.4 m; 1 m off is a wrong distance.
                'D' => (water(0.5, Some(4.0)), gpu_hit(5.0)),
                'G' => (water(0.2, None), gpu_hit(4.0)),
                // A GPU hit over the boat is outside the judged water and must not count.
                '#' => (Pixel { kind: PixelKind::Boat, color: Vec3::splat(0.3), ..Pixel::default() }, gpu_hit(4.0)),
                'o' => (water(0.5, Some(4.0)), GpuPixel { water: false, ..gpu_hit(4.0) }),
                _ => unreachable!(),
            };
            truth.push(t);
            gpu.push(g);
        }
    }
    judge(8, 4, truth, &gpu, None)
}

#[test]
fn iou_false_and_missed_rates_on_a_hand_built_mask() {
    let (_, _, cmp) = mask_case();
    let m = cmp.metrics;
    // Judged: 32 pixels less 4 boat and 2 not-water = 26.
    assert_eq!(m.water_pixels, 26);
    // Water masks: reference water 28 (all but the 4 boat), GPU water 30 (all but `o`),
    // intersection 26, union 32.
    close(m.water_iou, 26.0 / 32.0, 1e-12, "water IoU");
    // Truth hits: T B B B in row 1, T B D B in row 2 = 8 (the `o` pixels are not judged);
    // GPU hits: B B B G and B D B G = 8.
    assert_eq!((m.truth_hits, m.gpu_hits), (8, 8));
    // Both: the five B and the D = 6; union 8 + 8 - 6 = 10.
    close(m.iou, 6.0 / 10.0, 1e-12, "hit IoU");
    // Wrong GPU hits: G G (false) + D (wrong distance) = 3 of 8.
    close(m.false_hit_rate, 3.0 / 8.0, 1e-12, "false-hit rate");
    // Missed: T T = 2 of 8 true hits.
    close(m.missed_hit_rate, 2.0 / 8.0, 1e-12, "missed-hit rate");
    use HitClass::*;
    let want: Vec<HitClass> = MASK
        .iter()
        .flat_map(|row| {
            row.chars().map(|c| match c {
                '.' => BothSky,
                'T' => Missed,
                'B' => Hit,
                'D' => WrongDistance,
                'G' => FalseHit,
                _ => Outside,
            })
        })
        .collect();
    assert_eq!(cmp.classes, want);
}

#[test]
fn heat_map_draws_each_class_in_its_colour() {
    let (reference, gpu_rgba, cmp) = mask_case();
    let map = heat_map(&reference, &gpu_rgba, &cmp);
    let (w, h) = (8usize, 4usize);
    assert_eq!(map.len(), 4 * (2 * w) * (2 * h), "a 2 x 2 panel of the image size");
    let at = |x: usize, y: usize| -> [u8; 3] {
        let o = 4 * (y * 2 * w + x);
        assert_eq!(map[o + 3], 255, "opaque");
        [map[o], map[o + 1], map[o + 2]]
    };
    let ref_rgba = reference.srgb_rgba8();
    let mut seen: Vec<HitClass> = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let class = cmp.classes[i];
            let src = |img: &[u8]| [img[4 * i], img[4 * i + 1], img[4 * i + 2]];
            assert_eq!(at(x, y), src(&ref_rgba), "top left is the reference at ({x},{y})");
            assert_eq!(at(w + x, y), src(&gpu_rgba), "top right is the GPU frame at ({x},{y})");
            // Bottom right: the class colour on judged water; outside it, the reference at a
            // quarter of its brightness.
            let want = if class == HitClass::Outside { src(&ref_rgba).map(|c| c / 4) } else { class_color(class) };
            assert_eq!(at(w + x, h + y), want, "class panel at ({x},{y}), {class:?}");
            if !seen.contains(&class) {
                seen.push(class);
            }
        }
    }
    assert_eq!(seen.len(), 6, "the case shows every class");
    // The five judged classes are told apart by colour, and the two kinds of error are
    // drawn warm (red dominant), the correct hit green, the miss cyan-blue.
    let judged = [HitClass::BothSky, HitClass::Hit, HitClass::FalseHit, HitClass::WrongDistance, HitClass::Missed];
    let colours: std::collections::HashSet<[u8; 3]> = judged.iter().map(|&c| class_color(c)).collect();
    assert_eq!(colours.len(), judged.len(), "distinct class colours");
    let [r, g, b] = class_color(HitClass::FalseHit);
    assert!(r > g && r > b, "false hits are red: {:?}", [r, g, b]);
    let [r, g, b] = class_color(HitClass::WrongDistance);
    assert!(r > b && g > b, "wrong distances are orange: {:?}", [r, g, b]);
    let [r, g, b] = class_color(HitClass::Hit);
    assert!(g > r && g > b, "correct hits are green: {:?}", [r, g, b]);
    let [r, _, b] = class_color(HitClass::Missed);
    assert!(b > r, "misses are blue: {:?}", class_color(HitClass::Missed));
}
