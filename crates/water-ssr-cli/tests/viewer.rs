//! The interactive viewer in a real window: screenshots, the panel, SSR, the split screen,
//! HiDPI, a resize storm, a lost device, and running without a display.
//!
//! The window tests need an X display: `DISPLAY`, or `xvfb-run` (Debian: `apt-get install
//! xvfb`) to start a virtual one per launch. They fail with that advice when neither exists.
//! Launches run one at a time (lavapipe uses every core, and `xvfb-run -a` can race), and
//! screenshots shared by several tests are taken once.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

use water_ssr_test_support::child::{assert_no_gpu_complaints, logged};

/// Window size of the screenshot tests, in logical pixels: a 320x240 scene beside the panel.
const WIDTH: u32 = 610;
const HEIGHT: u32 = 240;
/// A launch taking longer than this is stuck.
const TIMEOUT: Duration = Duration::from_secs(240);

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_water-ssr")
}

fn scratch() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        // Cargo's scratch folder for integration tests: inspected after a failure, reused
        // (with --force) by the next run.
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer");
        std::fs::create_dir_all(&dir).unwrap();
        dir
    })
}

fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty())
}

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(program).is_file()))
}

/// `water-ssr view <args>` in a window: on `DISPLAY`, or in a fresh Xvfb.
fn launch(args: &[&str], env: &[(&str, &str)]) -> Output {
    static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let mut cmd = if has_display() {
        Command::new(bin())
    } else if on_path("xvfb-run") {
        let mut c = Command::new("xvfb-run");
        c.args(["-a", "-s", "-screen 0 1600x1200x24", bin()]);
        c
    } else {
        panic!("the viewer tests need a display: set DISPLAY, or install xvfb-run (Debian: apt-get install xvfb)");
    };
    cmd.arg("view").args(args);
    if std::env::var_os("WGPU_BACKEND").is_none() {
        cmd.env("WGPU_BACKEND", "vulkan");
    }
    // As in .ci/run: Debian's validation layers predate the SPIR-V source language of naga's
    // debug info and reject every shader for it; validation itself stays on.
    if std::env::var_os("WGPU_DEBUG").is_none() {
        cmd.env("WGPU_DEBUG", "0");
    }
    cmd.envs(env.iter().copied());
    // Every warning and error is logged, whatever the developer's shell sets.
    logged(&mut cmd);
    run_with_timeout(cmd)
}

fn run_with_timeout(mut cmd: Command) -> Output {
    let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("cannot start the viewer");
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            panic!("the viewer did not finish within {TIMEOUT:?}: {cmd:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Warnings and errors of wgpu, naga or the viewer in the child's stderr (the shared scan of
/// `water-ssr-test-support`, which `launch` prepares by setting `RUST_LOG` on the child).
fn assert_clean(what: &str, o: &Output) {
    assert_no_gpu_complaints(what, o);
}

/// A screenshot with the viewer's statistics.
struct Shot {
    width: u32,
    height: u32,
    rgba: Vec<u8>,
    stats: serde_json::Value,
}

impl Shot {
    fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y * self.width + x) as usize;
        self.rgba[i..i + 4].try_into().unwrap()
    }

    /// The 3D viewport: x, y, width, height in pixels.
    fn viewport(&self) -> [u32; 4] {
        let v: Vec<u32> = self.stats["viewport"].as_array().unwrap().iter().map(|n| n.as_u64().unwrap() as u32).collect();
        v.try_into().unwrap()
    }
}

/// Runs the viewer with `args` plus `--frames`, `--screenshot` and `--stats`, once per `name`.
fn shot(name: &str, frames: u32, args: &[&str], env: &[(&str, &str)]) -> &'static Shot {
    static SHOTS: Mutex<Option<HashMap<String, &'static Shot>>> = Mutex::new(None);
    // Held for the whole launch, so tests sharing a screenshot wait for it instead of
    // taking it again.
    let mut shots = SHOTS.lock().unwrap_or_else(|e| e.into_inner());
    let shots = shots.get_or_insert_with(HashMap::new);
    if let Some(s) = shots.get(name) {
        return s;
    }
    let png = scratch().join(format!("{name}.png"));
    let stats = scratch().join(format!("{name}.json"));
    let frames = frames.to_string();
    let mut all: Vec<&str> =
        vec!["--frames", &frames, "--screenshot", png.to_str().unwrap(), "--stats", stats.to_str().unwrap(), "--force"];
    all.extend_from_slice(args);
    let out = launch(&all, env);
    assert!(out.status.success(), "viewer {all:?} failed ({}):\n{}", out.status, stderr(&out));
    assert_clean(name, &out);
    let image = image::open(&png).unwrap().to_rgba8();
    let stats: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    assert_eq!(stats["validation_errors"], 0, "{name}: wgpu validation errors");
    let shot: &'static Shot = Box::leak(Box::new(Shot { width: image.width(), height: image.height(), rgba: image.into_raw(), stats }));
    shots.insert(name.to_owned(), shot);
    shot
}

fn size_args() -> [String; 4] {
    ["--width".into(), WIDTH.to_string(), "--height".into(), HEIGHT.to_string()]
}

fn with_size<'a>(extra: &[&'a str], size: &'a [String; 4]) -> Vec<&'a str> {
    size.iter().map(String::as_str).chain(extra.iter().copied()).collect()
}

fn default_shot() -> &'static Shot {
    let size = size_args();
    shot("ssr", 5, &with_size(&[], &size), &[])
}

fn no_ssr_shot() -> &'static Shot {
    let size = size_args();
    shot("no_ssr", 5, &with_size(&["--no-ssr"], &size), &[])
}

fn max_diff(a: [u8; 4], b: [u8; 4]) -> u8 {
    (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap()
}

#[test]
fn screenshot_has_the_window_size_and_shows_the_panel() {
    let a = default_shot();
    assert_eq!((a.width, a.height), (WIDTH, HEIGHT), "the screenshot is the whole window");
    assert_eq!(a.stats["window"], serde_json::json!([WIDTH, HEIGHT]));
    assert_eq!(a.stats["frames"], 5);
    let format = a.stats["scene_format"].as_str().unwrap();
    assert!(format.ends_with("Srgb"), "the scene is drawn through an sRGB view, as by `render`: {format}");
    let [vx, vy, vw, vh] = a.viewport();
    assert!(vx == 0 && vy == 0 && vh == HEIGHT && vw > 100 && vw < WIDTH - 150, "scene left, panel right: viewport {:?}", a.viewport());

    let size = size_args();
    let hidden = shot("no_panel", 5, &with_size(&["--hide-panel", "--no-ssr", "--render-scale", "0.5"], &size), &[]);
    assert_eq!(hidden.viewport(), [0, 0, WIDTH, HEIGHT], "without the panel the scene fills the window");
    assert_eq!(hidden.stats["render_size"], serde_json::json!([WIDTH / 2, HEIGHT / 2]), "--render-scale 0.5");
    // The panel's background is its most common colour; the scene does not have it there.
    let mut counts: HashMap<[u8; 4], usize> = HashMap::new();
    let panel: Vec<(u32, u32)> = (0..HEIGHT).flat_map(|y| (vw..WIDTH).map(move |x| (x, y))).collect();
    for &(x, y) in &panel {
        *counts.entry(a.pixel(x, y)).or_default() += 1;
    }
    let (fill, n) = counts.into_iter().max_by_key(|c| c.1).unwrap();
    assert!(fill[0] == fill[1] && fill[1] == fill[2], "egui's panel fill is grey, got {fill:?}");
    assert!(n * 10 > panel.len() * 4, "the panel fill covers {n} of {} pixels", panel.len());
    let in_scene = panel.iter().filter(|&&(x, y)| hidden.pixel(x, y) == fill).count();
    assert!(in_scene * 100 < panel.len() * 2, "the scene has the panel's colour at {in_scene} pixels");
    // Text and widgets: many colours besides the fill.
    let distinct: std::collections::HashSet<[u8; 4]> = panel.iter().map(|&(x, y)| a.pixel(x, y)).collect();
    assert!(distinct.len() > 20, "the panel shows widgets and text ({} colours)", distinct.len());
}

#[test]
fn ssr_changes_exactly_the_water_pixels_whose_rays_hit() {
    let (a, sky_only) = (default_shot(), no_ssr_shot());
    let size = size_args();
    let mask = shot("hit_mask", 5, &with_size(&["--debug-view", "hit-mask"], &size), &[]);
    assert_eq!(a.viewport(), mask.viewport());
    let [_, _, vw, vh] = a.viewport();
    // Green and red as the mask draws them; everything else there is grey.
    let hit = |x, y| {
        let [r, g, b, _] = mask.pixel(x, y);
        g > 200 && r < 120 && b < 120
    };
    let missed = |x, y| {
        let [r, g, b, _] = mask.pixel(x, y);
        r > 200 && g < 120 && b < 120
    };
    let (mut changed, mut hits, mut misses) = (0, 0, 0);
    // The legend of the debug view covers the bottom rows of the mask: leave them out.
    for y in 0..vh - 50 {
        for x in 0..vw {
            hits += usize::from(hit(x, y));
            misses += usize::from(missed(x, y));
            if max_diff(a.pixel(x, y), sky_only.pixel(x, y)) > 2 {
                changed += 1;
                assert!(hit(x, y), "({x},{y}) changed with SSR but is not water whose ray hit: mask {:?}", mask.pixel(x, y));
            }
        }
    }
    assert!(hits > 200 && misses > 200, "the mask shows water hits ({hits}) and misses ({misses})");
    assert!(changed * 4 > hits, "SSR visibly changes most hit pixels: {changed} of {hits}");
}

#[test]
fn split_screen_shows_a_left_and_b_right() {
    let (a, b) = (default_shot(), no_ssr_shot());
    let size = size_args();
    let split = shot("split", 5, &with_size(&["--split", "no-ssr"], &size), &[]);
    let [x0, _, vw, vh] = split.viewport();
    let divider = x0 + vw / 2;
    let (mut left, mut right) = (0, 0);
    // Leave out the side labels at the top and the divider line.
    for y in 90..vh {
        for x in x0..x0 + vw {
            if x.abs_diff(divider) <= 8 {
                continue;
            }
            let (want, side) = if x < divider { (a.pixel(x, y), &mut left) } else { (b.pixel(x, y), &mut right) };
            assert_eq!(split.pixel(x, y), want, "({x},{y}) differs from its side's single image");
            *side += 1;
        }
    }
    assert!(left > 1000 && right > 1000);
    let differs = (90..vh).any(|y| (divider + 10..x0 + vw).any(|x| a.pixel(x, y) != split.pixel(x, y)));
    assert!(differs, "B (no SSR) must differ from A somewhere on the right");
}

#[test]
fn hidpi_scale_factor_renders_at_physical_size_and_vsync_can_be_off() {
    let shot = shot("hidpi", 2, &["--width", "400", "--height", "120", "--no-ssr", "--no-vsync"], &[("WINIT_X11_SCALE_FACTOR", "2")]);
    assert_eq!(shot.stats["present_mode"], "AutoNoVsync", "--no-vsync reaches the surface");
    assert_eq!((shot.width, shot.height), (800, 240), "logical 400x120 at scale 2");
    assert_eq!(shot.stats["pixels_per_point"], 2.0);
    let [_, _, vw, vh] = shot.viewport();
    assert_eq!(vh, 240);
    assert!(vw > 0 && vw < 800 - 2 * 200, "the panel is scaled too: viewport width {vw}");
    assert_eq!(shot.stats["render_size"], serde_json::json!([vw, vh]), "the scene renders at full physical resolution");
}

/// The storm's window: the scene alone (no panel, full render scale), so that the 3D
/// target's size is the window's; paused, so that frames drawn at different moments show the
/// same instant of the animation.
const STORM_ARGS: [&str; 9] = ["--width", "320", "--height", "240", "--max-steps", "16", "--hide-panel", "--paused", "--force"];

/// Runs the viewer with [`STORM_ARGS`], `--frames frames`, a screenshot of the last frame
/// and the statistics, plus `extra`.
fn storm_run(name: &str, frames: u32, extra: &[&str]) -> (serde_json::Value, image::RgbaImage) {
    let png = scratch().join(format!("{name}.png"));
    let stats = scratch().join(format!("{name}.json"));
    let frames = frames.to_string();
    let mut args: Vec<&str> = STORM_ARGS.to_vec();
    args.extend(["--frames", &frames, "--screenshot", png.to_str().unwrap(), "--stats", stats.to_str().unwrap()]);
    args.extend_from_slice(extra);
    let out = launch(&args, &[]);
    assert!(out.status.success(), "{name} failed ({}):\n{}", out.status, stderr(&out));
    assert_clean(name, &out);
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    assert_eq!(s["validation_errors"], 0, "{name}: {s}");
    let shot = image::open(&png).unwrap_or_else(|e| panic!("{name}: no screenshot of a frame after the storm ({e}): {s}"));
    (s, shot.to_rgba8())
}

/// Frames the storm run presents in all. The storm itself presents one frame per non-zero
/// size (31 measured: the first frame and 30 of the 50 sizes) and ends by asking for the
/// window's size back; with `--frames 3` the viewer exits in that same redraw, before drawing
/// at the restored size (the report's `window` then reads 250x180, the last storm size). A
/// total well above what the storm presents leaves frames to draw after it.
const STORM_FRAMES: u32 = 45;

/// The storm (the test hook cycles the window through 50 sizes, 20 of them zero in one or
/// both directions, then restores it) is judged by what the renderer did, not by the hook's
/// own tallies:
/// - after it, the surface texture of the last presented frame and the 3D target are the
///   window's 320x240, and the screenshot of that frame (a copy of the surface texture) too;
/// - frames were presented through it: one after every step to a non-zero size, and after
///   the storm at the restored size;
/// - the last frame after the storm is the image a fresh viewer at 320x240 draws;
/// - no live wgpu object leaked.
#[test]
fn resize_storm_ends_at_the_window_size_with_the_fresh_image_and_no_leaks() {
    let (s, after_storm) = storm_run("storm", STORM_FRAMES, &["--resize-storm", "50"]);
    let (fresh_stats, fresh) = storm_run("storm_fresh", 3, &[]);
    eprintln!(
        "storm: {} frames presented, {} skipped; fresh: {} presented; window {}, render size {}",
        s["frames"], s["skipped"], fresh_stats["frames"], s["window"], s["render_size"]
    );
    assert_eq!(s["window"], serde_json::json!([320, 240]), "the last presented surface texture has the window's size: {s}");
    assert_eq!(s["render_size"], serde_json::json!([320, 240]), "the 3D target follows the window: {s}");
    assert_eq!(fresh_stats["render_size"], s["render_size"]);
    // 30 non-zero storm sizes and the first frame; the zero sizes draw nothing.
    assert!(s["frames"].as_u64().unwrap() > 31, "frames were presented through and after the storm: {s}");
    assert!(s["skipped"].as_u64().unwrap() >= 1, "zero-size frames are skipped: {s}");
    // What the renderer drew, size by size: never a zero-size surface; the storm's sizes
    // (X11 applies them later, so not each one need reach a frame); and at the end the
    // window's, the 3D target following it.
    let runs = s["presented_sizes"].as_array().expect("presented_sizes");
    let presented: u64 = runs.iter().map(|r| r["frames"].as_u64().unwrap()).sum();
    assert_eq!(presented, s["frames"].as_u64().unwrap(), "every presented frame is in a run: {s}");
    for r in runs {
        let [w, h] = [0, 1].map(|i| r["surface"][i].as_u64().unwrap());
        assert!(w > 0 && h > 0, "a zero-size surface was presented: {r}");
    }
    let sizes: std::collections::BTreeSet<String> = runs.iter().map(|r| r["surface"].to_string()).collect();
    eprintln!("presented at {} surface sizes: {sizes:?}", sizes.len());
    assert!(sizes.len() >= 4, "frames must be presented at the storm's sizes, not only the window's: {sizes:?}");
    let last = runs.last().expect("frames were presented");
    assert_eq!((&last["surface"], &last["render"]), (&serde_json::json!([320, 240]), &serde_json::json!([320, 240])), "{s}");
    assert!(s["frames_after_storm"].as_u64().unwrap() >= 1, "frames were presented after the storm: {s}");

    assert_eq!(after_storm.dimensions(), (320, 240), "the frame after the storm is drawn at the window's size");
    assert_eq!(fresh.dimensions(), (320, 240));
    let differing = after_storm.pixels().zip(fresh.pixels()).filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 1)).count();
    if differing > 0 {
        eprintln!("see {} and {}", scratch().join("storm.png").display(), scratch().join("storm_fresh.png").display());
    }
    assert_eq!(differing, 0, "the frame after the storm differs from a fresh viewer's at {differing} pixels");

    let (first, last, max) = (&s["live_first"], &s["live_last"], &s["live_max"]);
    for kind in ["textures", "buffers", "texture_views", "bind_groups"] {
        assert!(first[kind].as_u64().unwrap() > 0, "{kind} are counted: {s}");
        assert_eq!(last[kind], first[kind], "live {kind} grew over the storm: {s}");
        assert_eq!(max[kind], first[kind], "live {kind} peaked above the start: {s}");
    }
}

#[test]
fn lost_device_exits_non_zero_with_a_clear_message() {
    let out = launch(&["--width", "200", "--height", "150", "--frames", "20", "--lose-device-after", "2", "--no-ssr", "--hide-panel"], &[]);
    let err = stderr(&out);
    assert!(!out.status.success() && out.status.code() != Some(2), "a lost device is a failure, not a usage error: {}", out.status);
    assert!(err.contains("GPU device was lost") && err.contains("Restart"), "{err}");
}

#[test]
fn without_a_display_it_points_to_render_and_exits_2() {
    // No display variable at all (with and without the subcommand), and one naming no server.
    for (args, display) in [(&["view", "--frames", "1"][..], None), (&[], None), (&["view", "--frames", "1"], Some(":987"))] {
        let mut cmd = Command::new(bin());
        cmd.args(args).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
        if let Some(d) = display {
            cmd.env("DISPLAY", d);
        }
        logged(&mut cmd);
        let out = run_with_timeout(cmd);
        assert_clean(&format!("{args:?} {display:?}"), &out);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?} {display:?}: {err}");
        assert!(err.contains("water-ssr render"), "{args:?} {display:?}: {err}");
        assert_eq!(err.lines().count(), 1, "one clear line: {err}");
    }
}

#[test]
fn an_existing_screenshot_is_refused_before_any_window_opens() {
    let path = scratch().join("existing.png");
    std::fs::write(&path, b"keep me").unwrap();
    let mut cmd = Command::new(bin());
    cmd.args(["view", "--frames", "1", "--screenshot", path.to_str().unwrap()]).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
    logged(&mut cmd);
    let out = run_with_timeout(cmd);
    assert_clean("existing screenshot", &out);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--force"), "{}", stderr(&out));
    assert_eq!(std::fs::read(&path).unwrap(), b"keep me");
}
