//! `Camera::first_row_below`, the row above which the water's passes are scissored away,
//! checked against the ray-traced water: no water pixel lies above it, and where the horizon
//! is in the picture the first water row is no more than a couple of rows below it.

use glam::Vec3;
use water_ssr::{Camera, Scene, Wave};
use water_ssr_reference::{render, PixelKind, Suite};

const SIZE: (u32, u32) = (160, 90);

/// The topmost row holding a water pixel, if any.
fn first_water_row(scene: &Scene, camera: &Camera, time: f32) -> Option<u32> {
    let image = render(scene, camera, time, SIZE).expect("the reference renders");
    (0..SIZE.1).find(|&y| (0..SIZE.0).any(|x| image.pixel(x, y).kind == PixelKind::Water))
}

fn check(name: &str, scene: &Scene, camera: &Camera, time: f32) {
    let bound = camera.first_row_below(scene.water.highest_level(), SIZE);
    let first = first_water_row(scene, camera, time);
    eprintln!("{name}: bound {bound}, first water row {first:?}");
    if let Some(first) = first {
        assert!(first >= bound, "{name}: water at row {first}, above the bound {bound}");
        if bound > 0 {
            assert!(first <= bound + 2, "{name}: the bound {bound} lies {} rows above the first water", first - bound);
        }
    }
}

#[test]
fn no_water_shows_above_the_first_row_below_the_horizon() {
    let suite = Suite::builtin();
    for case in suite.select("all").expect("the built-in suite") {
        let scene = case.scene(&Scene::default()).expect("a valid case");
        check(&case.name, &scene, &case.camera(), case.time);
    }
    // The default scene's camera sees the horizon a third of the way down.
    let scene = Scene::default();
    let camera = Camera::default();
    assert!(camera.first_row_below(scene.water.highest_level(), SIZE) > SIZE.1 / 5, "the default view has sky above the water");
}

#[test]
fn low_eyes_and_steep_cameras_are_bounded_or_unbounded_as_they_must() {
    let mut scene = Scene::default();
    // A camera looking up: the horizon sits low, most of the picture is sky.
    check("looking up", &scene, &Camera { eye: Vec3::new(8.0, 1.0, 6.0), target: Vec3::new(0.0, 4.0, 0.0), ..Camera::default() }, 0.0);
    // Straight down: no horizon in view, every row may hold water.
    let down = Camera { eye: Vec3::new(0.5, 20.0, 0.5), target: Vec3::new(0.5, 0.0, 0.5), ..Camera::default() };
    assert_eq!(down.first_row_below(scene.water.highest_level(), SIZE), 0);
    // An eye below the highest crest: crests may rise above the horizon, so no bound.
    scene.water.waves = vec![Wave::deep_water(0.6, 12.0, 30.0, 0.5)];
    let low = Camera { eye: Vec3::new(9.0, 0.4, 7.0), target: Vec3::new(0.0, 0.6, 0.0), ..Camera::default() };
    assert_eq!(low.first_row_below(scene.water.highest_level(), SIZE), 0);
    check("eye under the crests", &scene, &low, 1.0);
    // Just above the crests the bound holds.
    let above = Camera { eye: Vec3::new(9.0, 0.7, 7.0), ..low };
    check("eye just above the crests", &scene, &above, 1.0);
}
