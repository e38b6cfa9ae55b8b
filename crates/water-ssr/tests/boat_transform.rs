//! `Scene::boat_transform` against values worked out by hand: heave is the mean wave height
//! under the float points, pitch (about +Z) and roll (about +X) are the slopes of the
//! least-squares plane through the heights there.
//!
//! Every case uses waves of wavelength 8 m (k = 2π/8 = π/4 per metre) and speed 2 m/s
//! (ω = k c = π/2 per second), so a wave along +X has height A sin(π x / 4 - π t / 2), and
//! float points 2 m from the centre sit a quarter wavelength (a phase of π/2) from it. No GPU.

use std::f32::consts::FRAC_1_SQRT_2;

use glam::{Mat4, Vec3, Vec4};
use water_ssr::{Scene, Wave};

/// A wave of the cases, travelling `direction_deg` (0 = +X, -90 = +Z), sinusoidal.
fn wave(amplitude: f32, direction_deg: f32) -> Wave {
    Wave { amplitude, wavelength: 8.0, direction_deg, steepness: 0.0, speed: 2.0 }
}

fn scene(waves: Vec<Wave>, float_points: &[[f32; 3]]) -> Scene {
    let mut scene = Scene::default();
    scene.water.waves = waves;
    scene.float_points = float_points.iter().map(|&p| Vec3::from(p)).collect();
    scene
}

fn assert_mat(got: Mat4, want: Mat4, what: &str) {
    let (g, w) = (got.to_cols_array(), want.to_cols_array());
    let worst = g.iter().zip(&w).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
    assert!(worst < 1e-5, "{what}: got {got}, the hand-computed matrix is {want} (largest difference {worst})");
}

fn translation(m: Mat4) -> Vec3 {
    m.w_axis.truncate()
}

#[test]
fn heave_is_the_mean_height_under_the_float_points() {
    // One wave along +X and two points on the line x = 0: both at height A sin(-π t / 2).
    // t = 3 s: sin(-3π/2) = +1, a crest: the boat rises by A = 0.4 m. t = 1 s: a trough,
    // -0.4 m. Both points have the same height, so the fitted plane is level: no rotation.
    let s = scene(vec![wave(0.4, 0.0)], &[[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]]);
    assert_mat(s.boat_transform(3.0), Mat4::from_translation(Vec3::new(0.0, 0.4, 0.0)), "crest at t = 3 s");
    assert_mat(s.boat_transform(1.0), Mat4::from_translation(Vec3::new(0.0, -0.4, 0.0)), "trough at t = 1 s");
}

#[test]
fn pitch_follows_the_bow_stern_height_difference() {
    // Wave along +X, A = 0.3 m, points at x = ±2 (a phase of ±π/2), t = 0: heights +0.3 at
    // the bow (+X) and -0.3 at the stern. Mean 0: no heave. Least-squares slope
    // Σ x y / Σ x² = (2 · 0.3 + 2 · 0.3) / 8 = 0.15: the boat turns about +Z by
    // θ = atan 0.15, bow up.
    let s = scene(vec![wave(0.3, 0.0)], &[[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0]]);
    let m = s.boat_transform(0.0);
    let theta = 0.15f32.atan();
    assert_mat(m, Mat4::from_rotation_z(theta), "pitch");
    // The bow point rises by 2 sin θ = 0.2967 m, close to the 0.3 m crest under it; the
    // stern sinks as much.
    let bow = m * Vec4::new(2.0, 0.0, 0.0, 1.0);
    assert!((bow.y - 2.0 * theta.sin()).abs() < 1e-6 && (bow.y - 0.296_69).abs() < 1e-4, "bow height {}", bow.y);
    assert!(((m * Vec4::new(-2.0, 0.0, 0.0, 1.0)).y + bow.y).abs() < 1e-6, "the stern sinks as the bow rises");
    assert!(translation(m).length() < 1e-6, "no heave: {}", translation(m));
}

#[test]
fn roll_follows_the_port_starboard_height_difference() {
    // Wave along +Z (direction -90°: (cos, -sin) = (0, 1)), A = 0.3 m, points at z = ±2,
    // t = 0: +0.3 at z = +2, -0.3 at z = -2. Slope along Z: 0.15, so the +Z side must rise:
    // a turn about +X by -φ, φ = atan 0.15, maps +Z to (0, sin φ, cos φ).
    let s = scene(vec![wave(0.3, -90.0)], &[[0.0, 0.0, 2.0], [0.0, 0.0, -2.0]]);
    let m = s.boat_transform(0.0);
    let phi = 0.15f32.atan();
    assert_mat(m, Mat4::from_rotation_x(-phi), "roll");
    let side = m * Vec4::new(0.0, 0.0, 2.0, 1.0);
    assert!((side.y - 2.0 * phi.sin()).abs() < 1e-5 && side.y > 0.29, "the +Z side rises: {}", side.y);
}

#[test]
fn heave_pitch_and_roll_together() {
    // A1 = 0.3 m along +X and A2 = 0.2 m along +Z, points at (±2, 0, 0) and (0, 0, ±2),
    // t = 0.5 s (phase -π/4). With s = sin(π/4) = √2/2 the heights are
    //   (+2, 0, 0):  A1 s - A2 s      (0, 0, +2): -A1 s + A2 s
    //   (-2, 0, 0): -A1 s - A2 s      (0, 0, -2): -A1 s - A2 s
    // Heave: their mean, -(A1 + A2) s / 2 = -0.176777 m.
    // Slope along X: Σ x (y - heave) / Σ x² = 4 A1 s / 8 = A1 s / 2 = 0.106066 (θ).
    // Slope along Z: 4 A2 s / 8 = A2 s / 2 = 0.070711 (φ).
    let s = scene(vec![wave(0.3, 0.0), wave(0.2, -90.0)], &[[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0], [0.0, 0.0, 2.0], [0.0, 0.0, -2.0]]);
    let m = s.boat_transform(0.5);
    let sq = FRAC_1_SQRT_2;
    let heave = -(0.3 + 0.2) * sq / 2.0;
    let (theta, phi) = ((0.3 * sq / 2.0).atan(), (0.2 * sq / 2.0).atan());
    assert!((heave + 0.176_777).abs() < 1e-5 && (theta.tan() - 0.106_066).abs() < 1e-5 && (phi.tan() - 0.070_711).abs() < 1e-5);
    // Roll about X by -φ, then pitch about Z by θ: the columns worked out by hand.
    let (st, ct, sp, cp) = (theta.sin(), theta.cos(), phi.sin(), phi.cos());
    let want = Mat4::from_cols(
        Vec4::new(ct, st, 0.0, 0.0),
        Vec4::new(-st * cp, ct * cp, -sp, 0.0),
        Vec4::new(-st * sp, ct * sp, cp, 0.0),
        Vec4::new(0.0, heave, 0.0, 1.0),
    );
    assert_mat(m, want, "heave, pitch and roll");
    // The bow's direction keeps the fitted slope along X exactly.
    let bow = m.x_axis;
    assert!((bow.y / bow.x - 0.3 * sq / 2.0).abs() < 1e-5, "bow slope {}", bow.y / bow.x);
}

#[test]
fn flat_water_or_no_float_points_keep_the_boat_still() {
    let flat = scene(vec![wave(0.0, 0.0)], &[[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0]]);
    assert_eq!(flat.boat_transform(0.7), Mat4::IDENTITY, "flat water");
    let fixed = scene(vec![wave(0.3, 0.0)], &[]);
    assert_eq!(fixed.boat_transform(0.7), Mat4::IDENTITY, "no float points: a fixed object");
    // The same waves with float points do move it, so the two cases above are not vacuous.
    let floating = scene(vec![wave(0.3, 0.0)], &[[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0]]);
    assert_ne!(floating.boat_transform(0.7), Mat4::IDENTITY);
}
