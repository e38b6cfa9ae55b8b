//! The min-depth pyramid built by the GPU for an odd size (317x179) against a CPU
//! min-reduction of the read-back scene depth, level by level; and the property the Hi-Z
//! trace relies on: no pyramid texel is behind any level-0 depth under its UV rectangle.

mod common;

use common::context;
use water_ssr::passes::ssr::pyramid::{level_count, level_size};
use water_ssr::readback::{read_r32f, ScalarImage};
use water_ssr::{Camera, FrameInput, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};

const SIZE: (u32, u32) = (317, 179);

/// The texels of a finer axis of `n` that overlap texel `x` of a coarser axis of `m`.
fn footprint(x: u32, n: u32, m: u32) -> std::ops::RangeInclusive<u32> {
    let first = (x * n) / m;
    let last = ((x + 1) * n).div_ceil(m) - 1;
    first..=last.min(n - 1)
}

fn reduce(finer: &ScalarImage, (w, h): (u32, u32)) -> ScalarImage {
    let mut data = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let mut nearest = 1.0f32;
            for fy in footprint(y, finer.height, h) {
                for fx in footprint(x, finer.width, w) {
                    nearest = nearest.min(finer.at(fx, fy));
                }
            }
            data.push(nearest);
        }
    }
    ScalarImage { width: w, height: h, data }
}

/// The nearest level-0 depth under the UV rectangle of texel (x, y) of a `size` level, read
/// straight from level 0 (not through the levels between).
fn nearest_under(depth: &ScalarImage, (w, h): (u32, u32), x: u32, y: u32) -> f32 {
    let mut nearest = 1.0f32;
    for fy in footprint(y, depth.height, h) {
        for fx in footprint(x, depth.width, w) {
            nearest = nearest.min(depth.at(fx, fy));
        }
    }
    nearest
}

#[test]
fn pyramid_matches_a_cpu_min_reduction_at_an_odd_size() {
    let ctx = context();
    let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).unwrap();
    let target = Offscreen::new(&ctx.device, SIZE).unwrap();
    target.render(&ctx, &mut renderer, &FrameInput { camera: Camera::default(), time: 0.0 }).unwrap();
    let depth = read_r32f(&ctx.device, &ctx.queue, &renderer.targets().scene_depth.texture, 0).unwrap();
    let boat = depth.data.iter().filter(|&&d| d < 1.0).count();
    assert!(boat > 500, "the boat must cover enough of the depth for a meaningful test: {boat} px");

    let pyramid = &renderer.water_targets().ssr.pyramid;
    assert_eq!(pyramid.levels(), level_count(SIZE));
    assert_eq!(pyramid.levels(), 9, "317x179 halves down to 1x1 in 9 levels");
    let mut expected = depth.clone();
    for level in 0..pyramid.levels() {
        let size = level_size(SIZE, level);
        if level > 0 {
            expected = reduce(&expected, size);
        }
        let got = pyramid.read_level(&ctx.device, &ctx.queue, level).unwrap();
        assert_eq!((got.width, got.height), size, "level {level} size");
        let wrong = got.data.iter().zip(&expected.data).filter(|(g, e)| g != e).count();
        assert_eq!(wrong, 0, "level {level} ({size:?}): {wrong} texels differ from the CPU min-reduction");
        for y in 0..size.1 {
            for x in 0..size.0 {
                let under = nearest_under(&depth, size, x, y);
                assert!(got.at(x, y) <= under, "level {level} texel ({x}, {y}) is {} but depth {under} lies under it", got.at(x, y));
            }
        }
    }
    assert!(expected.data[0] < 1.0, "the top level holds the boat's nearest depth");
    common::assert_clean(&ctx);
}
