//! `water-ssr render` end to end: real PNG output, refusal to overwrite, clear exit-2
//! errors for bad input, exit code 1 for a failure at run time, and every scene, camera and
//! SSR flag changing the image where it should. Every run's stderr is scanned for warnings
//! and errors of wgpu, naga and water-ssr (`RUST_LOG=warn` set on the child).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use water_ssr_test_support::child::{assert_no_gpu_complaints, logged};

fn bin() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_water-ssr"));
    logged(&mut cmd);
    cmd
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Image size of the tests: small, because lavapipe renders on the CPU.
const W: u32 = 160;
const H: u32 = 96;

fn render(out: &Path, extra: &[&str]) -> Output {
    render_at(out, (W, H), extra)
}

fn render_at(out: &Path, (w, h): (u32, u32), extra: &[&str]) -> Output {
    let mut cmd = bin();
    cmd.args(["render", "--width", &w.to_string(), "--height", &h.to_string(), "--out"]).arg(out).args(extra);
    let output = cmd.output().unwrap();
    assert_no_gpu_complaints(&format!("render {extra:?}"), &output);
    output
}

/// Renders into `dir` at the tests' size and reads the image back; the render must succeed.
fn image_of(dir: &Path, name: &str, extra: &[&str]) -> image::RgbaImage {
    image_at(dir, name, (W, H), extra)
}

fn image_at(dir: &Path, name: &str, size: (u32, u32), extra: &[&str]) -> image::RgbaImage {
    let path = dir.join(format!("{name}.png"));
    let out = render_at(&path, size, &[&["--force"][..], extra].concat());
    assert!(out.status.success(), "render {extra:?} failed ({}): {}", out.status, String::from_utf8_lossy(&out.stderr));
    let img = image::open(&path).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), size, "{name}");
    img
}

fn assert_usage_error(output: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "exit code, stderr: {stderr}");
    assert!(stderr.contains(needle), "stderr should mention `{needle}`: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn writes_a_png_of_the_requested_size_whose_water_differs_without_ssr() {
    let dir = temp_dir("cli_render");
    let (with, without) = (dir.join("ssr.png"), dir.join("no-ssr.png"));
    let out = render(&with, &["--frames", "2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("frame    2/2") && stdout.contains("mean over 2 frame(s)"), "per-frame GPU times: {stdout}");
    assert!(render(&without, &["--frames", "2", "--no-ssr"]).status.success());
    let a = image::open(&with).unwrap().to_rgba8();
    let b = image::open(&without).unwrap().to_rgba8();
    assert_eq!(a.dimensions(), (160, 96));
    // The boat's reflection lies in the water below the boat: rows under the image centre.
    let differing = (48..96).flat_map(|y| (0..160).map(move |x| (x, y))).filter(|&(x, y)| {
        let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
        (0..3).any(|c| p[c].abs_diff(q[c]) > 8)
    });
    assert!(differing.count() > 150, "the SSR reflection must change the water");
}

#[test]
fn never_overwrites_without_force() {
    let dir = temp_dir("cli_overwrite");
    let out = dir.join("mine.png");
    std::fs::write(&out, b"user data").unwrap();
    assert_usage_error(&render(&out, &[]), "already exists");
    assert_eq!(std::fs::read(&out).unwrap(), b"user data");
    let forced = render(&out, &["--force", "--no-ssr"]);
    assert!(forced.status.success(), "{}", String::from_utf8_lossy(&forced.stderr));
    assert_eq!(image::open(&out).unwrap().width(), 160);
}

#[test]
fn bad_input_gives_one_clear_error_and_exit_code_2() {
    let dir = temp_dir("cli_bad");
    let out = dir.join("x.png");
    let zero = bin().args(["render", "--width", "0", "--height", "96", "--out"]).arg(&out).output().unwrap();
    assert_no_gpu_complaints("zero width", &zero);
    assert_usage_error(&zero, "0x96");
    let cases: [(&[&str], &str); 9] = [
        (&["--bogus"], "--bogus"),
        (&["--edge-fade", "0.7"], "ssr.validation.edge_fade"),
        (&["--edge-fade", "0.1", "--no-validation"], "--no-validation"),
        (&["--step-size", "-1"], "ssr.step_size"),
        (&["--step-size", "abc"], "abc"),
        (&["--max-steps", "0"], "ssr.max_steps"),
        (&["--eye", "1,2"], "three comma-separated numbers"),
        (&["--eye", "0,0.6,0"], "camera.target"),
        (&["--frames", "0"], "--frames"),
    ];
    for (args, needle) in cases {
        assert_usage_error(&render(&out, args), needle);
        assert!(!out.exists(), "nothing is written on bad input {args:?}");
    }
}

/// A failure at run time (here: the output folder does not exist, found only when the PNG is
/// written, after rendering) is exit code 1, not the usage errors' 2, with one `error:` line
/// in the project's words naming the file.
#[test]
fn a_runtime_failure_is_exit_code_1() {
    let dir = temp_dir("cli_runtime_failure");
    let out = dir.join("no-such-folder").join("x.png");
    let result = render(&out, &["--no-ssr"]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "a runtime failure, not a usage error: {stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "one error line: {stderr}");
    assert!(errors[0].starts_with(&format!("error: cannot create {}", out.display())), "{stderr}");
    assert!(!out.exists());
}

/// Pixels (x, y) where `keep` holds and some channel of `a` and `b` differs by more than
/// `threshold`.
fn differing(a: &image::RgbaImage, b: &image::RgbaImage, threshold: u8, keep: impl Fn(u32, u32) -> bool) -> Vec<(u32, u32)> {
    (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .filter(|&(x, y)| keep(x, y) && (0..3).any(|c| a.get_pixel(x, y)[c].abs_diff(b.get_pixel(x, y)[c]) > threshold))
        .collect()
}

/// The top-left corner, sky at the default camera in every render here (the horizon is near
/// row 27 and the boat in the middle columns).
fn sky_corner(x: u32, y: u32) -> bool {
    x < 24 && y < 8
}

/// The bottom quarter, water in every render here.
fn water_rows(_: u32, y: u32) -> bool {
    y >= H * 3 / 4
}

const WATER_PIXELS: usize = (W * H / 4) as usize;

#[test]
fn flat_time_and_no_refine_change_the_water_where_they_should() {
    let dir = temp_dir("cli_render_flags");
    let base = image_of(&dir, "base", &[]);
    let sky_base = base.get_pixel(4, 4).0;
    assert!(sky_base[2] > sky_base[0], "the corner is sky (blue): {sky_base:?}");

    // --flat: the waves are gone, so the water looks different, the sky does not; and
    // nothing moves any more: the same image at another time. Near water seen from above
    // reflects little (Schlick's Fresnel, F0 = 0.02), so its change is a few levels: more
    // than 2 counts.
    let flat = image_of(&dir, "flat", &["--flat"]);
    let changed = differing(&base, &flat, 2, water_rows).len();
    assert!(changed * 2 > WATER_PIXELS, "--flat changes most water pixels: {changed} of {WATER_PIXELS}");
    assert!(differing(&base, &flat, 0, sky_corner).is_empty(), "--flat leaves the sky alone");
    let flat_later = image_of(&dir, "flat_later", &["--flat", "--time", "2.5"]);
    assert_eq!(flat_later, flat, "flat water is still: the time changes nothing");

    // --time: the waves move; the sky does not.
    let later = image_of(&dir, "later", &["--time", "2.5"]);
    let changed = differing(&base, &later, 2, water_rows).len();
    assert!(changed * 2 > WATER_PIXELS, "--time 2.5 moves the waves: {changed} of {WATER_PIXELS} water pixels change");
    assert!(differing(&base, &later, 0, sky_corner).is_empty(), "--time leaves the sky alone");

    // --no-refine changes the linear march's reflection of the boat, and only it: every
    // pixel it changes is one where SSR (refined or not) changes the image at all, against
    // --no-ssr.
    let linear = image_of(&dir, "linear", &["--method", "linear"]);
    let no_refine = image_of(&dir, "no_refine", &["--method", "linear", "--no-refine"]);
    let no_ssr = image_of(&dir, "no_ssr", &["--no-ssr"]);
    let refined = differing(&linear, &no_refine, 2, |_, _| true);
    let mut reflected = differing(&linear, &no_ssr, 0, |_, _| true);
    reflected.extend(differing(&no_refine, &no_ssr, 0, |_, _| true));
    reflected.sort_unstable();
    reflected.dedup();
    eprintln!("--no-refine changes {} pixels; SSR changes {}", refined.len(), reflected.len());
    assert!(refined.len() >= 20, "--no-refine changes the reflection: {} pixels", refined.len());
    let outside: Vec<_> = refined.iter().filter(|p| !reflected.contains(p)).collect();
    assert!(outside.is_empty(), "--no-refine changed pixels that SSR does not touch: {outside:?}");
}

/// The boat's pixels: those not blue-tinted (red >= blue), which water and sky always are
/// (sky blue, water reflecting it), and the hull, deck, mast and sail are not. Renders are
/// made with --no-ssr so that the boat's reflection does not count. Returns the count and
/// the mean column.
fn boat(img: &image::RgbaImage) -> (usize, f64) {
    let columns: Vec<u32> = img.enumerate_pixels().filter(|(_, _, p)| p[0] >= p[2]).map(|(x, _, _)| x).collect();
    let mean_x = columns.iter().map(|&x| f64::from(x)).sum::<f64>() / columns.len().max(1) as f64;
    (columns.len(), mean_x)
}

/// The camera test's image: larger than the others, so that the boat covers enough pixels
/// when the eye is twice as far away.
const CAMERA_SIZE: (u32, u32) = (320, 180);

fn vec3_arg(v: glam::Vec3) -> String {
    format!("{},{},{}", v.x, v.y, v.z)
}

#[test]
fn eye_target_and_fov_move_the_boat_as_the_camera_predicts() {
    let dir = temp_dir("cli_render_camera");
    let camera = water_ssr::Camera::default();
    // On flat water: the sun's glint is not spread over the waves (its white would count as
    // boat), and the boat does not float, so it sits where the projection puts it.
    let (n0, x0) = boat(&image_at(&dir, "base", CAMERA_SIZE, &["--no-ssr", "--flat"]));
    assert!(n0 > 500, "the boat is visible: {n0} pixels");

    // Narrower field of view: everything is magnified by tan(25°) / tan(17.5°) = 1.479, the
    // boat's area by 2.19.
    let (n, _) = boat(&image_at(&dir, "fov", CAMERA_SIZE, &["--no-ssr", "--flat", "--fov", "35"]));
    let ratio = n as f64 / n0 as f64;
    eprintln!("boat: {n0} pixels at column {x0:.1}; --fov 35: {n} pixels ({ratio:.2}x)");
    assert!((1.8..2.6).contains(&ratio), "--fov 35 magnifies the boat's area by {ratio:.2}, expected about 2.19");

    // The eye twice as far from the target along the same line: the boat is about half as
    // wide and high, a quarter of the area.
    let far = camera.target + 2.0 * (camera.eye - camera.target);
    let (n, x) = boat(&image_at(&dir, "far", CAMERA_SIZE, &["--no-ssr", "--flat", "--eye", &vec3_arg(far)]));
    let ratio = n as f64 / n0 as f64;
    eprintln!("--eye twice as far: {n} pixels ({ratio:.2}x) at column {x:.1}");
    assert!((0.17..0.36).contains(&ratio), "--eye twice as far shrinks the boat's area by {ratio:.2}, expected about 0.25");
    assert!((x - x0).abs() < 6.0, "the boat stays in the middle: x {x0:.1} -> {x:.1}");

    // The target moved 2.5 m along the camera's left: the boat moves right in the image by as
    // much as the camera's projection of the boat's centre predicts.
    let forward = (camera.target - camera.eye).normalize();
    let left = glam::Vec3::Y.cross(forward).normalize();
    let target = camera.target + 2.5 * left;
    let column = |c: &water_ssr::Camera| {
        let clip = c.projection(CAMERA_SIZE.0 as f32 / CAMERA_SIZE.1 as f32) * c.view() * glam::Vec4::new(0.0, 0.3, 0.0, 1.0);
        f64::from((clip.x / clip.w + 1.0) * 0.5 * CAMERA_SIZE.0 as f32)
    };
    let predicted = column(&water_ssr::Camera { target, ..camera }) - column(&camera);
    let (n, x) = boat(&image_at(&dir, "target", CAMERA_SIZE, &["--no-ssr", "--flat", "--target", &vec3_arg(target)]));
    eprintln!("--target: {n} pixels at column {x:.1}, moved {:.1} px, predicted {predicted:.1}", x - x0);
    assert!(predicted > 20.0, "the case moves the boat visibly: {predicted:.1} px");
    assert!(n * 2 > n0, "the boat stays in view: {n} pixels");
    assert!(((x - x0) - predicted).abs() < 6.0, "--target moved the boat by {:.1} px, the projection predicts {predicted:.1}", x - x0);
}

#[test]
fn model_and_scene_files_change_the_image() {
    let dir = temp_dir("cli_render_files");
    let base = image_of(&dir, "base", &["--no-ssr"]);

    // Another boat: the middle of the image changes, the sky corner does not.
    let model = root().join("tests/data/models/skiff.glb");
    let out = render(&dir.join("skiff.png"), &["--no-ssr", "--model", model.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("skiff.glb: 840 triangles") && stderr.contains("placement:"),
        "the model and its placement are reported: {stderr}"
    );
    let skiff = image::open(dir.join("skiff.png")).unwrap().to_rgba8();
    let middle = |x: u32, y: u32| (W / 4..W * 3 / 4).contains(&x) && (H / 4..H * 3 / 4).contains(&y);
    let changed = differing(&base, &skiff, 8, middle).len();
    assert!(changed > 300, "--model replaces the boat: {changed} pixels change in the middle");
    assert!(differing(&base, &skiff, 0, sky_corner).is_empty(), "--model leaves the sky alone");

    // A scene file with a red zenith: the sky turns red, and the water, which reflects it,
    // changes too.
    let scene = dir.join("red-sky.toml");
    std::fs::write(&scene, "[sky]\nzenith = [0.8, 0.1, 0.05]\n").unwrap();
    let red = image_of(&dir, "red", &["--no-ssr", "--scene", scene.to_str().unwrap()]);
    let corner = red.get_pixel(4, 4).0;
    assert!(corner[0] > corner[2], "--scene's zenith colour reaches the sky: {corner:?}");
    let changed = differing(&base, &red, 8, water_rows).len();
    assert!(changed * 2 > WATER_PIXELS, "the water reflects the new sky: {changed} of {WATER_PIXELS}");
}

/// Issue "a quiet, honest command line": a headless render on a machine without a desktop
/// session (no XDG_RUNTIME_DIR) prints no error line when nothing failed. Mesa's device-select
/// layer used to print two `error: XDG_RUNTIME_DIR is invalid` lines while listing GPUs.
#[test]
fn a_headless_render_without_a_desktop_session_prints_no_error() {
    let dir = temp_dir("render_quiet");
    let out = dir.join("quiet.png");
    let mut cmd = bin();
    cmd.env_remove("XDG_RUNTIME_DIR").env_remove("NODEVICE_SELECT").env_remove("WAYLAND_DISPLAY");
    let output = cmd.args(["render", "--width", "32", "--height", "18", "--out"]).arg(&out).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.to_lowercase().contains("error")).collect();
    assert!(errors.is_empty(), "no error lines when nothing failed: {errors:?}");
    assert!(out.exists());
}
