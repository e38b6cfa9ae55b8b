//! The min-depth pyramid built by the GPU for an odd size (317x179) against a CPU
//! min-reduction of the read-back scene depth, level by level; and the property the Hi-Z
//! trace relies on: no pyramid texel is behind any level-0 depth under its UV rectangle; the
//! occupied bounds (the UV rectangle of everything drawn) against the same reduction; and a
//! view with nothing drawn, where Hi-Z skips every ray.

mod common;

use common::context;
use water_ssr::passes::ssr::pyramid::{level_count, level_size, BOUNDS_LEVEL};
use water_ssr::readback::{read_r32f, ScalarImage};
use water_ssr::{Camera, FrameInput, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, TraceMethod, OFFSCREEN_FORMAT};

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

    let pyramid = renderer.water_targets().ssr.pyramid.as_ref().expect("Vulkan has compute: the pyramid is built");
    assert_eq!(pyramid.levels(), level_count(SIZE));
    assert_eq!(pyramid.levels(), 9, "317x179 halves down to 1x1 in 9 levels");
    let mut expected = depth.clone();
    let bounds_level = BOUNDS_LEVEL.min(pyramid.levels() - 1);
    let mut bounds_expected = None;
    for level in 0..pyramid.levels() {
        let size = level_size(SIZE, level);
        if level > 0 {
            expected = reduce(&expected, size);
        }
        if level == bounds_level {
            bounds_expected = Some(occupied_bounds(&expected));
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
    let bounds = pyramid.read_bounds(&ctx.device, &ctx.queue).unwrap();
    let want = bounds_expected.expect("the bounds level exists").expect("the boat is drawn");
    assert!(bounds.iter().zip(&want).all(|(g, w)| (g - w).abs() < 1e-6), "occupied bounds {bounds:?}, CPU {want:?}");
    assert!(bounds[2] - bounds[0] < 0.9 && bounds[3] - bounds[1] < 0.9, "the boat does not fill the screen: {bounds:?}");
    common::assert_clean(&ctx);
}

/// A 1x1 target has a pyramid of one level, which no level-1 dispatch writes: the copy alone
/// must fill it (the buffer starts zeroed, a depth no render leaves).
#[test]
fn a_one_pixel_pyramid_is_its_depth() {
    let ctx = context();
    let size = (1, 1);
    let config = RendererConfig { size, output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).unwrap();
    let target = Offscreen::new(&ctx.device, size).unwrap();
    target.render(&ctx, &mut renderer, &FrameInput { camera: Camera::default(), time: 0.0 }).unwrap();
    let depth = read_r32f(&ctx.device, &ctx.queue, &renderer.targets().scene_depth.texture, 0).unwrap();
    assert!(depth.data[0] > 0.0, "a rendered depth is never the zeroed buffer's 0: {}", depth.data[0]);
    let pyramid = renderer.water_targets().ssr.pyramid.as_ref().expect("Vulkan has compute: the pyramid is built");
    assert_eq!(pyramid.levels(), 1);
    let got = pyramid.read_level(&ctx.device, &ctx.queue, 0).unwrap();
    assert_eq!(got.data, depth.data, "level 0 of a 1x1 pyramid");
    common::assert_clean(&ctx);
}

/// The UV rectangle `[min x, min y, max x, max y]` of the texels of `level` nearer than the
/// far plane; `None` when there are none.
fn occupied_bounds(level: &ScalarImage) -> Option<[f32; 4]> {
    let drawn: Vec<(u32, u32)> =
        (0..level.height).flat_map(|y| (0..level.width).map(move |x| (x, y))).filter(|&(x, y)| level.at(x, y) < 1.0).collect();
    let (x0, x1) = (drawn.iter().map(|p| p.0).min()?, drawn.iter().map(|p| p.0).max()?);
    let (y0, y1) = (drawn.iter().map(|p| p.1).min()?, drawn.iter().map(|p| p.1).max()?);
    let (w, h) = (level.width as f32, level.height as f32);
    Some([x0 as f32 / w, y0 as f32 / h, (x1 + 1) as f32 / w, (y1 + 1) as f32 / h])
}

/// Looking away from the boat nothing is drawn: the bounds are empty, and Hi-Z reads no depth
/// for any water pixel, where the linear march still walks its steps.
#[test]
fn hiz_skips_every_ray_when_nothing_is_drawn() {
    let ctx = context();
    let d = Camera::default();
    let camera = Camera { target: d.eye + (d.eye - d.target), ..d };
    let size = (160, 90);
    let fetches = |method| {
        let frame = common::render(&ctx, &Scene::default(), &SsrSettings { method, ..SsrSettings::default() }, camera, size);
        let water: Vec<usize> = (0..frame.aux.data.len() / 4).filter(|&i| frame.aux.data[4 * i] > 0.5).collect();
        assert!(water.len() > 2000, "the view must show water: {} px", water.len());
        water.iter().map(|&i| frame.aux.data[4 * i + 2]).sum::<f32>()
    };
    assert_eq!(fetches(TraceMethod::HiZ), 0.0, "Hi-Z reads nothing where nothing is drawn");
    assert!(fetches(TraceMethod::Linear) > 0.0, "the linear march does not use the bounds");

    let config = RendererConfig { size, output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).unwrap();
    let target = Offscreen::new(&ctx.device, size).unwrap();
    target.render(&ctx, &mut renderer, &FrameInput { camera, time: 0.0 }).unwrap();
    let bounds = renderer.water_targets().ssr.pyramid.as_ref().expect("Vulkan has compute").read_bounds(&ctx.device, &ctx.queue).unwrap();
    assert!(bounds[0] > bounds[2] && bounds[1] > bounds[3], "empty bounds: {bounds:?}");
    common::assert_clean(&ctx);
}
