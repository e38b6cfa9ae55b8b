//! Base-colour textures in the boat pass, at the edges of what a [`Mesh`] may hold: a white
//! texture changes no pixel (so untextured parts, drawn with the pass's 1 x 1 white texture,
//! look as they did before textures existed), and a texture wider than the device allows,
//! parts out of order and a missing texture index render without a validation error.
//! The textured models themselves are judged against the reference in
//! `water-ssr-assets/tests/gpu_models.rs`.

mod common;

use std::sync::Arc;

use common::{assert_clean, context, render, SIZE};
use water_ssr::{BoatTexture, Camera, MeshPart, Scene, SsrSettings, TextureImage, Wrap};

fn textured(scene: &Scene, image: TextureImage, wrap: [Wrap; 2], parts: Vec<MeshPart>) -> Scene {
    let mut scene = scene.clone();
    scene.boat.textures = vec![BoatTexture { image: Arc::new(image), wrap }];
    scene.boat.parts = parts;
    scene
}

#[test]
fn a_white_texture_changes_no_pixel() {
    let ctx = context();
    let scene = Scene::default();
    assert!(scene.boat.textures.is_empty() && scene.boat.parts.is_empty(), "the built-in boat is untextured");
    let white = TextureImage::new(4, 4, vec![[255; 4]; 16]).unwrap();
    let all = vec![MeshPart { first_index: 0, texture: Some(0) }];
    let ssr = SsrSettings::default();
    let plain = render(&ctx, &scene, &ssr, Camera::default(), SIZE);
    let white = render(&ctx, &textured(&scene, white, [Wrap::Repeat; 2], all), &ssr, Camera::default(), SIZE);
    assert!(plain.color.data == white.color.data, "final image");
    assert!(plain.reflection.data == white.reflection.data, "reflection layer");
    assert_clean(&ctx);
}

#[test]
fn oversized_textures_and_odd_parts_render_cleanly() {
    let ctx = context();
    let scene = Scene::default();
    // One texel wider than the device's largest 2D texture: its base level is dropped and the
    // next mip level drawn.
    let width = ctx.device.limits().max_texture_dimension_2d + 1;
    let wide = TextureImage::new(width, 2, vec![[200, 90, 40, 255]; 2 * width as usize]).unwrap();
    let half = (scene.boat.indices.len() / 2) as u32;
    // Unaligned (rounded down to a triangle), a texture index past the end (untextured) and
    // a part out of order (it starts where the previous one does): the first half of the
    // triangles (the starboard hull, facing the camera, among them) is textured.
    let parts = vec![
        MeshPart { first_index: 1, texture: Some(0) },
        MeshPart { first_index: half, texture: Some(3) },
        MeshPart { first_index: 4, texture: None },
    ];
    let ssr = SsrSettings::default();
    let plain = render(&ctx, &scene, &ssr, Camera::default(), SIZE);
    let frame = render(&ctx, &textured(&scene, wide, [Wrap::Mirror, Wrap::Clamp], parts), &ssr, Camera::default(), SIZE);
    assert!(frame.color.data != plain.color.data, "the texture shows on the parts that use it");
    assert_clean(&ctx);
}
