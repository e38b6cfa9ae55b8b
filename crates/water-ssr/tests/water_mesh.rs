//! The projected water mesh leaves no visible water uncovered: at the default, grazing and
//! top-down poses, every pixel whose eye ray must meet the waves (it reaches the lowest
//! possible trough within the water's reach) is drawn as water, and no pixel looking above
//! the horizon is.

mod common;

use common::{assert_clean, context, render, SIZE};
use glam::{Vec2, Vec3, Vec4Swizzles};
use water_ssr::scene::Mesh;
use water_ssr::{Camera, Scene, SsrSettings, WaterMeshKind};

/// The poses of the issue: the default view, a grazing one 0.6 m above the water, top-down.
fn poses() -> [(&'static str, Camera); 3] {
    let base = Camera::default();
    [
        ("default", base),
        ("grazing", Camera { eye: Vec3::new(13.0, 0.6, 7.0), target: Vec3::new(0.0, 0.9, 0.0), ..base }),
        ("top-down", Camera { eye: Vec3::new(4.5, 11.0, 3.5), target: Vec3::ZERO, ..base }),
    ]
}

/// Water alone: the boat and its clip cap are one small triangle 100 m under the water,
/// where they hide none of it (the renderer needs a mesh).
fn open_water() -> Scene {
    let mut sunk = Mesh::default();
    sunk.triangle(Vec3::new(0.0, -100.0, 0.0), Vec3::new(0.1, -100.0, 0.0), Vec3::new(0.0, -100.0, 0.1), [1.0; 3]);
    Scene { boat: sunk.clone(), water_clip: sunk, float_points: Vec::new(), ..Scene::default() }
}

/// For each pixel: `Some(true)` when its eye ray must meet the water (it reaches the lowest
/// trough `-depth` within `reach` metres of view depth), `Some(false)` when it looks above
/// the horizon, `None` in between.
fn expected(camera: &Camera, depth: f32, reach: f32) -> Vec<Option<bool>> {
    let (w, h) = SIZE;
    let inv = (camera.projection(w as f32 / h as f32) * camera.view()).inverse();
    let forward = (camera.target - camera.eye).normalize();
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let ndc = Vec2::new((x as f32 + 0.5) / w as f32 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / h as f32 * 2.0);
            let p = inv * ndc.extend(1.0).extend(1.0);
            let dir = (p.xyz() / p.w - camera.eye).normalize();
            let t = (camera.eye.y + depth) / -dir.y;
            out.push(if dir.y >= 0.0 {
                Some(false)
            } else if t * dir.dot(forward) < reach {
                Some(true)
            } else {
                None
            });
        }
    }
    out
}

#[test]
fn projected_mesh_covers_all_visible_water_and_nothing_above_the_horizon() {
    let ctx = context();
    let scene = open_water();
    assert_eq!(scene.water.mesh, WaterMeshKind::Projected, "the default mesh is the projected grid");
    let lowest: f32 = scene.water.waves.iter().map(|w| w.amplitude).sum();
    let off = SsrSettings { enabled: false, ..SsrSettings::default() };
    for (name, camera) in poses() {
        let frame = render(&ctx, &scene, &off, camera, SIZE);
        let water: Vec<bool> = frame.aux.data.chunks_exact(4).map(|p| p[3] > 0.5).collect();
        let want = expected(&camera, lowest, 0.5 * scene.water.extent);
        let must = want.iter().filter(|w| **w == Some(true)).count();
        let holes = want.iter().zip(&water).filter(|(w, got)| **w == Some(true) && !**got).count();
        let above = want.iter().zip(&water).filter(|(w, got)| **w == Some(false) && **got).count();
        eprintln!("{name}: {must} pixels must be water; {holes} are not; {above} water pixels above the horizon");
        assert!(must > 10_000, "{name}: only {must} pixels to judge");
        assert_eq!(holes, 0, "{name}: {holes} visible water pixels left uncovered by the mesh");
        assert_eq!(above, 0, "{name}: {above} water pixels above the horizon");
    }
    assert_clean(&ctx);
}
