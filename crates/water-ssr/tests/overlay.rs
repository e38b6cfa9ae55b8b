//! The overlay copies the scene's colour over the water wherever the scene is nearer than the
//! water, and only within the boat's box on screen: at poses where the boat fills the view,
//! leaves it at an edge, has a box corner behind the eye or lies behind the camera, every
//! pixel whose scene depth is nearer than the water's shows the scene pass's colour.

mod common;

use common::{assert_clean, context, srgb8, SIZE};
use glam::Vec3;
use water_ssr::readback::{read_r32f, read_rgba16f};
use water_ssr::{Camera, FrameInput, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};

/// Each pose and the fewest pixels of boat in front of the water it must show.
fn poses() -> [(&'static str, Camera, usize); 5] {
    let base = Camera::default();
    [
        ("default", base, 1000),
        // Close to the hull, looking along it: the box reaches past the screen's edges.
        ("close-up", Camera { eye: Vec3::new(2.5, 1.4, 2.0), target: Vec3::new(-1.0, 0.6, 0.0), ..base }, 5000),
        // The boat at the left edge, partly off screen.
        ("at the edge", Camera { eye: Vec3::new(0.0, 2.5, 14.0), target: Vec3::new(5.5, 0.5, 0.0), ..base }, 100),
        // The eye inside the boat's box, above the deck: corners behind the eye.
        ("inside the box", Camera { eye: Vec3::new(0.5, 1.2, 0.0), target: Vec3::new(-3.0, 0.2, 0.4), ..base }, 1000),
        // Looking away: nothing of the boat on screen, so nothing to compare; the pose checks
        // that the pass records cleanly with no rectangle (`assert_clean`).
        ("behind", Camera { eye: Vec3::new(0.0, 2.5, 10.0), target: Vec3::new(0.0, 1.0, 30.0), ..base }, 0),
    ]
}

#[test]
fn the_scene_is_copied_wherever_it_is_nearer_than_the_water() {
    let ctx = context();
    let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let mut renderer = Renderer::new(&ctx, config, Scene::default(), SsrSettings::default()).expect("renderer");
    let target = Offscreen::new(&ctx.device, SIZE).expect("target");
    for (name, camera, fewest) in poses() {
        target.render(&ctx, &mut renderer, &FrameInput { camera, time: 0.0 }).expect("render");
        let out = target.read(&ctx).expect("read the output");
        let t = renderer.targets();
        let scene = read_rgba16f(&ctx.device, &ctx.queue, &t.scene_color.texture).expect("scene colour");
        let scene_depth = read_r32f(&ctx.device, &ctx.queue, &t.scene_depth.texture, 0).expect("scene depth");
        let water_depth = read_r32f(&ctx.device, &ctx.queue, &t.output_depth.texture, 0).expect("water depth");
        let (mut in_front, mut wrong) = (0, Vec::new());
        for (i, (s, w)) in scene_depth.data.iter().zip(&water_depth.data).enumerate() {
            if s >= w {
                continue;
            }
            in_front += 1;
            let want = [0, 1, 2].map(|c| srgb8(scene.data[4 * i + c]));
            let got = &out.data[4 * i..4 * i + 3];
            // The output's sRGB encoding of the same linear value, rounded by the GPU.
            if want.iter().zip(got).any(|(a, b)| a.abs_diff(*b) > 1) {
                wrong.push((i as u32 % SIZE.0, i as u32 / SIZE.0, want, [got[0], got[1], got[2]]));
            }
        }
        eprintln!("{name}: {in_front} pixels of the scene in front of the water, {} not showing it", wrong.len());
        assert!(in_front >= fewest, "{name}: only {in_front} pixels of the boat in front of the water");
        assert!(
            wrong.is_empty(),
            "{name}: {} pixels (x, y, scene, output) do not show the scene: {:?}",
            wrong.len(),
            &wrong[..wrong.len().min(8)]
        );
    }
    assert_clean(&ctx);
}
