//! Hand-built scenes whose answer follows from geometry alone, traced independently here with
//! plane intersections (no BVH, rays from the inverse view-projection matrix).

use glam::{Vec3, Vec4};
use water_ssr::scene::shade_boat;
use water_ssr::{sky, Camera, Mesh, Scene};
use water_ssr_reference::{render, PixelKind};

const SIZE: (u32, u32) = (160, 120);
const ALBEDO: [f32; 3] = [0.8, 0.3, 0.1];

/// Flat water, nothing floating: only `boat` and `cap`.
fn scene_with(boat: Mesh, cap: Mesh) -> Scene {
    let mut scene = Scene { boat, water_clip: cap, float_points: Vec::new(), ..Scene::default() };
    scene.water = scene.water.flat();
    scene
}

/// The unit ray through the centre of pixel (`x`, `y`), from the inverse view-projection.
fn pixel_ray(camera: &Camera, x: u32, y: u32) -> Vec3 {
    let inv = (camera.projection(SIZE.0 as f32 / SIZE.1 as f32) * camera.view()).inverse();
    let ndc = |px: u32, n: u32| 2.0 * (px as f32 + 0.5) / n as f32 - 1.0;
    let (nx, ny) = (ndc(x, SIZE.0), -ndc(y, SIZE.1));
    let unproject = |z: f32| {
        let p = inv * Vec4::new(nx, ny, z, 1.0);
        p.truncate() / p.w
    };
    (unproject(0.5) - unproject(0.0)).normalize()
}

/// Where the ray `o + t d` meets the plane `axis = value`, if ahead.
fn plane_hit(o: Vec3, d: Vec3, axis: usize, value: f32) -> Option<(f32, Vec3)> {
    let t = (value - o[axis]) / d[axis];
    (t.is_finite() && t > 0.0).then(|| (t, o + d * t))
}

/// A vertical quad 2 m wide and 1 m tall at z = 0, from y = 0.5 to 1.5, over a flat mirror,
/// seen from 8 m away: every pixel's kind, colour, reflection hit, reflected colour and hit
/// distance must follow from two plane intersections.
#[test]
fn a_quad_over_a_mirror_appears_and_reflects_where_geometry_says() {
    let mut quad = Mesh::default();
    quad.quad(Vec3::new(-1.0, 0.5, 0.0), Vec3::new(1.0, 0.5, 0.0), Vec3::new(1.0, 1.5, 0.0), Vec3::new(-1.0, 1.5, 0.0), ALBEDO);
    let scene = scene_with(quad, Mesh::default());
    let camera = Camera { eye: Vec3::new(0.4, 1.0, 8.0), target: Vec3::new(0.0, 0.2, 0.0), ..Camera::default() };
    let image = render(&scene, &camera, 0.0, SIZE).unwrap();
    // Signed distance inside the quad; pixels within 1 cm of its edge are not judged.
    let margin = |p: Vec3| (p.x + 1.0).min(1.0 - p.x).min(p.y - 0.5).min(1.5 - p.y);
    let (mut direct, mut reflected, mut judged) = (0, 0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let px = image.pixel(x, y);
            let d = pixel_ray(&camera, x, y);
            let eye = camera.eye;
            if let Some((_, p)) = plane_hit(eye, d, 2, 0.0).filter(|(_, p)| margin(*p) > 0.01) {
                assert_eq!(px.kind, PixelKind::Boat, "pixel ({x}, {y}) looks at the quad");
                let want = shade_boat(ALBEDO.into(), Vec3::Z, p, eye, &scene);
                assert!(px.color.distance(want) < 1e-3, "pixel ({x}, {y}): colour {} != {want}", px.color);
                direct += 1;
                continue;
            }
            let Some((_, w)) = plane_hit(eye, d, 1, 0.0) else {
                if plane_hit(eye, d, 2, 0.0).is_none_or(|(_, p)| margin(p) < -0.01) {
                    assert_eq!(px.kind, PixelKind::Sky, "pixel ({x}, {y}) looks at the sky");
                }
                continue;
            };
            if plane_hit(eye, d, 2, 0.0).is_some_and(|(t, p)| margin(p).abs() <= 0.01 && t < (w - eye).length()) {
                continue; // grazes the quad's edge on its way to the water
            }
            if (w - eye).length() > 1000.0 {
                continue; // near the horizon, where the grid's extent and the far plane end the water
            }
            assert_eq!(px.kind, PixelKind::Water, "pixel ({x}, {y}) looks at the water");
            let r = Vec3::new(d.x, -d.y, d.z);
            match plane_hit(w, r, 2, 0.0) {
                Some((t, q)) if margin(q) > 0.01 => {
                    let hit = px.hit_distance.unwrap_or_else(|| panic!("pixel ({x}, {y}) must reflect the quad"));
                    assert!((hit - t).abs() < 2e-3, "pixel ({x}, {y}): hit distance {hit} != {t}");
                    let want = shade_boat(ALBEDO.into(), Vec3::Z, q, w, &scene);
                    assert!(px.reflected.distance(want) < 1e-3, "pixel ({x}, {y}): reflected {} != {want}", px.reflected);
                    reflected += 1;
                }
                Some((_, q)) if margin(q) >= -0.01 => continue,
                _ => {
                    assert_eq!(px.hit_distance, None, "pixel ({x}, {y}) must reflect the sky");
                    let want = sky::radiance(r, &scene.sky, &scene.sun);
                    assert!(px.reflected.distance(want) < 1e-3 * want.length().max(1.0), "pixel ({x}, {y}): sky {want}");
                }
            }
            judged += 1;
        }
    }
    eprintln!("{direct} quad pixels, {reflected} reflection pixels, {judged} water pixels judged");
    assert!(direct > 400 && reflected > 400 && judged > 4000, "the quad and its reflection must be well inside the frame");
}

/// An open box floating with its floor below the waterline, its top closed by a water-clip
/// cap: seen from above, the water inside the box is not drawn, the floor shows; without the
/// cap the water (in front of the floor) shows.
#[test]
fn water_behind_the_clip_cap_is_not_water() {
    let mut open_box = Mesh::default();
    open_box.cuboid(Vec3::new(-1.0, -0.5, -1.0), Vec3::new(1.0, 0.5, 1.0), ALBEDO);
    // `cuboid` appends +Z, -Z, +X, -X, +Y, -Y faces of two triangles (6 indices) each: drop the top.
    open_box.indices.drain(24..30);
    let mut cap = Mesh::default();
    cap.quad(Vec3::new(-1.0, 0.5, -1.0), Vec3::new(1.0, 0.5, -1.0), Vec3::new(1.0, 0.5, 1.0), Vec3::new(-1.0, 0.5, 1.0), ALBEDO);
    let camera = Camera { eye: Vec3::new(0.8, 6.0, 1.5), target: Vec3::ZERO, ..Camera::default() };
    let clipped = render(&scene_with(open_box.clone(), cap), &camera, 0.0, SIZE).unwrap();
    let open = render(&scene_with(open_box, Mesh::default()), &camera, 0.0, SIZE).unwrap();
    let (mut inside, mut outside) = (0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let d = pixel_ray(&camera, x, y);
            let (Some((_, top)), Some((_, water))) = (plane_hit(camera.eye, d, 1, 0.5), plane_hit(camera.eye, d, 1, 0.0)) else {
                continue;
            };
            let within = |p: Vec3, m: f32| p.x.abs() < m && p.z.abs() < m;
            if within(top, 0.95) && within(water, 0.95) {
                assert_eq!(clipped.pixel(x, y).kind, PixelKind::Boat, "pixel ({x}, {y}): inside the hull, behind the cap");
                assert_eq!(open.pixel(x, y).kind, PixelKind::Water, "pixel ({x}, {y}): without a cap the water shows");
                inside += 1;
            } else if !within(top, 1.05) && !within(water, 1.05) {
                assert_eq!(clipped.pixel(x, y).kind, PixelKind::Water, "pixel ({x}, {y}): open water");
                outside += 1;
            }
        }
    }
    assert!(inside > 300 && outside > 3000, "{inside} inside, {outside} outside");
}
