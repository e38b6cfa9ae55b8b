//! The interactive viewer driven by real input: X events injected by `xdotool` (XTEST) into
//! a private Xvfb, one viewer session walking through the controls a user would touch:
//! drag to orbit, wheel to zoom, F and WASD to fly, H to hide the panel, F12 to save a
//! screenshot, a resize to 1x1 and back, Esc to quit.
//!
//! Each step is judged by what it changed: the camera, read back with the viewer's C key
//! (which prints the camera as `--eye x,y,z --target x,y,z --fov DEG` on standard output),
//! or the screenshots F12 saves in the viewer's working folder.
//!
//! Needs `Xvfb` (Debian: `apt-get install xvfb`) and `xdotool` (`apt-get install xdotool`);
//! `.ci/run` installs both. The test starts its own X server even where `DISPLAY` is set, so
//! that its key presses and drags never land on the developer's desktop.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use glam::Vec3;
use water_ssr_test_support::child::{assert_no_gpu_complaints, logged};

/// Window size in pixels (no HiDPI under Xvfb): the scene on the left, the panel on the right.
const WIDTH: u32 = 610;
const HEIGHT: u32 = 240;
/// How long any one awaited reaction may take. Generous: lavapipe on two cores draws a frame
/// in tens of milliseconds, but the machine may be busy (or the processes paused) for a while.
const PATIENCE: Duration = Duration::from_secs(180);
/// How long W is held down in orbit mode, where it must not move the camera.
const HOLD: Duration = Duration::from_millis(400);
/// The camera's documented controls (`view/camera.rs`): radians per pixel dragged, distance
/// factor per wheel step, fly speed in metres per second.
const TURN_PER_PIXEL: f32 = 0.005;
const ZOOM_PER_STEP: f32 = 0.85;
const FLY_SPEED: f32 = 4.0;

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(program).is_file()))
}

/// Lines a child writes to one of its pipes, collected by a thread as they come.
#[derive(Clone, Default)]
struct Lines(Arc<Mutex<Vec<String>>>);

impl Lines {
    fn follow(pipe: impl Read + Send + 'static) -> Self {
        let lines = Self::default();
        let sink = lines.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                sink.0.lock().unwrap_or_else(|e| e.into_inner()).push(line);
            }
        });
        lines
    }

    fn snapshot(&self) -> Vec<String> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    fn len(&self) -> usize {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).len()
    }
}

/// A private X server and the viewer on it; both are killed if the test fails midway.
struct Session {
    xvfb: Child,
    display: String,
    viewer: Option<Child>,
    window: String,
    stdout: Lines,
    stderr: Lines,
    dir: PathBuf,
}

impl Drop for Session {
    fn drop(&mut self) {
        if let Some(v) = &mut self.viewer {
            let _ = v.kill();
            let _ = v.wait();
        }
        // SIGTERM, not Child::kill's SIGKILL: Xvfb then removes its lock file and socket,
        // which a later server on the same display number would otherwise trip over.
        let _ = Command::new("kill").args(["-TERM", &self.xvfb.id().to_string()]).status();
        let _ = self.xvfb.wait();
    }
}

/// A camera as the C key prints it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cam {
    eye: Vec3,
    target: Vec3,
    fov: f32,
}

impl Cam {
    fn parse(line: &str) -> Option<Self> {
        let words: Vec<&str> = line.split_whitespace().collect();
        let ["--eye", eye, "--target", target, "--fov", fov] = words.as_slice() else { return None };
        let v = |s: &str| {
            let n: Vec<f32> = s.split(',').map(|t| t.parse().ok()).collect::<Option<_>>()?;
            Some(Vec3::new(*n.first()?, *n.get(1)?, *n.get(2)?))
        };
        Some(Self { eye: v(eye)?, target: v(target)?, fov: fov.parse().ok()? })
    }

    fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize()
    }

    fn right(&self) -> Vec3 {
        self.forward().cross(Vec3::Y).normalize()
    }

    fn distance(&self) -> f32 {
        self.eye.distance(self.target)
    }

    /// Yaw and pitch of the view direction, radians, as the viewer's camera defines them.
    fn angles(&self) -> (f32, f32) {
        let d = self.forward();
        (d.z.atan2(d.x), d.y.asin())
    }
}

fn close(a: Vec3, b: Vec3, tolerance: f32) -> bool {
    a.distance(b) <= tolerance
}

impl Session {
    /// Starts Xvfb on a free display (it picks one and writes its number to `-displayfd`),
    /// then the viewer in `dir`, and waits for the viewer's window.
    fn start(dir: &Path) -> Self {
        assert!(on_path("Xvfb"), "this test needs Xvfb (Debian: apt-get install xvfb)");
        assert!(on_path("xdotool"), "this test needs xdotool (Debian: apt-get install xdotool)");
        let mut xvfb = Command::new("Xvfb")
            // -noreset: an X server resets when its last client leaves, and the probe below is
            // such a client; a viewer connecting during that reset was refused ("Failed to open
            // connection to X server", seen under load).
            .args(["-displayfd", "1", "-screen", "0", "1280x1024x24", "-nolisten", "tcp", "-noreset"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("cannot start Xvfb");
        let mut number = String::new();
        BufReader::new(xvfb.stdout.take().unwrap()).read_line(&mut number).expect("Xvfb's display number");
        let number = number.trim();
        assert!(!number.is_empty() && number.chars().all(|c| c.is_ascii_digit()), "Xvfb did not start: {number:?}");
        let display = format!(":{number}");
        // Xvfb reports its number once it listens; connect anyway, retrying, before the
        // viewer does: the viewer once failed its first connection (1 run in 20, while
        // SIGKILLed servers had left their sockets behind), and the probe costs nothing.
        let start = Instant::now();
        while !Command::new("xdotool").arg("getdisplaygeometry").env("DISPLAY", &display).output().is_ok_and(|o| o.status.success()) {
            assert!(start.elapsed() < PATIENCE, "Xvfb on {display} accepts no connection");
            std::thread::sleep(Duration::from_millis(50));
        }

        let mut cmd = Command::new(env!("CARGO_BIN_EXE_water-ssr"));
        // Paused: screenshots taken at different moments show the same instant of the waves.
        // The stats hook reports, at exit, every size frames were presented at.
        let stats = dir.join("stats.json");
        cmd.args(["view", "--width", &WIDTH.to_string(), "--height", &HEIGHT.to_string(), "--paused", "--stats"])
            .arg(&stats)
            .current_dir(dir)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY");
        if std::env::var_os("WGPU_BACKEND").is_none() {
            cmd.env("WGPU_BACKEND", "vulkan");
        }
        // As in .ci/run and tests/viewer.rs: Debian's validation layers reject the SPIR-V of
        // naga's debug info; validation itself stays on.
        if std::env::var_os("WGPU_DEBUG").is_none() {
            cmd.env("WGPU_DEBUG", "0");
        }
        logged(&mut cmd);
        let mut viewer = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("cannot start the viewer");
        let stdout = Lines::follow(viewer.stdout.take().unwrap());
        let stderr = Lines::follow(viewer.stderr.take().unwrap());
        let mut s = Self { xvfb, display, viewer: Some(viewer), window: String::new(), stdout, stderr, dir: dir.to_owned() };

        // Without a window manager the window is mapped at once; keyboard input goes where
        // the focus is set, independent of the pointer (which a 1x1 window would lose).
        let start = Instant::now();
        s.window = loop {
            let found = s.xdotool_output(&["search", "--onlyvisible", "--name", "^water-ssr$"]);
            if let Some(id) = found.lines().next() {
                break id.to_owned();
            }
            s.assert_running("waiting for its window");
            assert!(start.elapsed() < PATIENCE, "no viewer window after {PATIENCE:?}:\n{}", s.stderr.snapshot().join("\n"));
            std::thread::sleep(Duration::from_millis(100));
        };
        let w = s.window.clone();
        s.xdotool(&["windowfocus", "--sync", &w]);
        s
    }

    fn assert_running(&mut self, doing: &str) {
        if let Some(status) = self.viewer.as_mut().and_then(|v| v.try_wait().unwrap()) {
            panic!("the viewer exited ({status}) while {doing}:\n{}", self.stderr.snapshot().join("\n"));
        }
    }

    fn xdotool_output(&self, args: &[&str]) -> String {
        let out = Command::new("xdotool").args(args).env("DISPLAY", &self.display).output().expect("cannot run xdotool");
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    fn xdotool(&self, args: &[&str]) {
        let out = Command::new("xdotool").args(args).env("DISPLAY", &self.display).output().expect("cannot run xdotool");
        assert!(out.status.success(), "xdotool {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    }

    /// Moves the pointer to (`x`, `y`) in the window.
    fn pointer(&self, x: u32, y: u32) {
        self.xdotool(&["mousemove", "--window", &self.window, &x.to_string(), &y.to_string()]);
    }

    /// Waits until `lines` has more than `seen` lines and returns the first new one that
    /// `pick` accepts, polling.
    fn await_line<T>(&mut self, stderr: bool, seen: usize, what: &str, pick: impl Fn(&str) -> Option<T>) -> T {
        let start = Instant::now();
        loop {
            let lines = if stderr { &self.stderr } else { &self.stdout }.snapshot();
            if let Some(found) = lines.iter().skip(seen).find_map(|l| pick(l)) {
                return found;
            }
            self.assert_running(what);
            assert!(start.elapsed() < PATIENCE, "{what}: nothing after {PATIENCE:?}; stdout:\n{}", lines.join("\n"));
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Presses C and reads the camera it prints. The viewer handles X events in order, so
    /// the line shows the camera after every input sent before.
    fn camera(&mut self) -> Cam {
        let seen = self.stdout.len();
        self.xdotool(&["key", "c"]);
        self.await_line(false, seen, "waiting for the camera line of C", Cam::parse)
    }

    /// Presses F12 and loads the screenshot the viewer reports saving.
    fn screenshot(&mut self) -> image::RgbaImage {
        let seen = self.stderr.len();
        self.xdotool(&["key", "F12"]);
        let path = self.await_line(true, seen, "waiting for the screenshot of F12", |l| l.strip_prefix("saved ").map(PathBuf::from));
        assert_eq!(path.parent(), Some(self.dir.as_path()), "F12 saves in the working folder");
        image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8()
    }

    /// Holds `key` down for [`HOLD`].
    fn hold(&self, key: &str) {
        self.xdotool(&["keydown", key]);
        std::thread::sleep(HOLD);
        self.xdotool(&["keyup", key]);
    }

    /// Holds `key` down until the eye has moved from `from` (polling with C; the held key
    /// stays down meanwhile), then releases it. Returns the camera after the release and how
    /// long the key was held at most. Polling instead of a fixed hold: a busy machine may
    /// draw few frames in any fixed time.
    fn hold_until_moved(&mut self, key: &str, from: Cam) -> (Cam, Duration) {
        let start = Instant::now();
        self.xdotool(&["keydown", key]);
        while self.camera().eye.distance(from.eye) < 0.05 {
            assert!(start.elapsed() < PATIENCE, "holding {key} did not move the camera within {PATIENCE:?}");
            std::thread::sleep(Duration::from_millis(20));
        }
        self.xdotool(&["keyup", key]);
        let held = start.elapsed();
        (self.camera(), held)
    }

    /// A left drag across the 3D view by (`dx`, `dy`) pixels, in small moves as a hand makes.
    fn drag(&self, from: (u32, u32), dx: i32, dy: i32) {
        self.pointer(from.0, from.1);
        self.xdotool(&["mousedown", "1"]);
        for i in 1..=4 {
            self.pointer((from.0 as i32 + dx * i / 4) as u32, (from.1 as i32 + dy * i / 4) as u32);
        }
        self.xdotool(&["mouseup", "1"]);
    }

    /// Waits for the viewer to exit and returns its output.
    fn wait_exit(&mut self) -> Output {
        let mut viewer = self.viewer.take().expect("the viewer runs");
        let start = Instant::now();
        let status: ExitStatus = loop {
            if let Some(status) = viewer.try_wait().unwrap() {
                break status;
            }
            if start.elapsed() > PATIENCE {
                let _ = viewer.kill();
                panic!("the viewer did not exit within {PATIENCE:?} of Esc:\n{}", self.stderr.snapshot().join("\n"));
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        // The pipes close with the process; give the reader threads a moment to finish.
        std::thread::sleep(Duration::from_millis(100));
        let join = |l: &Lines| l.snapshot().join("\n").into_bytes();
        Output { status, stdout: join(&self.stdout), stderr: join(&self.stderr) }
    }
}

/// The most common colour among `pixels` of `image`, and how many have it.
fn dominant(image: &image::RgbaImage, pixels: &[(u32, u32)]) -> ([u8; 4], usize) {
    let mut counts = std::collections::HashMap::<[u8; 4], usize>::new();
    for &(x, y) in pixels {
        *counts.entry(image.get_pixel(x, y).0).or_default() += 1;
    }
    counts.into_iter().max_by_key(|c| c.1).unwrap()
}

#[test]
fn real_input_orbits_zooms_flies_hides_the_panel_saves_resizes_and_quits() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer_input");
    // F12 never overwrites: a fresh folder, so that this run's screenshots are numbered 1, 2...
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // As the viewer's working folder reports it (symbolic links resolved).
    let dir = dir.canonicalize().unwrap();
    let mut s = Session::start(&dir);
    let started = Instant::now();

    // The starting camera: the built-in scene's (`render --help` documents the defaults).
    let home = s.camera();
    eprintln!("home: {home:?}");
    assert!(close(home.eye, Vec3::new(10.0, 3.2, 8.5), 1e-4) && close(home.target, Vec3::new(0.0, 0.6, 0.0), 1e-4), "{home:?}");
    let with_panel = s.screenshot();
    assert_eq!(with_panel.dimensions(), (WIDTH, HEIGHT), "F12 saves the whole window");

    // A left drag over the scene (the panel is on the right) orbits: the target and the
    // distance stay, the view turns by the documented angle per pixel.
    s.drag((60, 120), 60, 20);
    let orbited = s.camera();
    let ((yaw0, pitch0), (yaw1, pitch1)) = (home.angles(), orbited.angles());
    eprintln!("drag by (60, 20): {orbited:?}; yaw {:+.4} rad, pitch {:+.4} rad", yaw1 - yaw0, pitch1 - pitch0);
    assert!(close(orbited.target, home.target, 1e-4), "orbiting keeps the target: {orbited:?}");
    assert!((orbited.distance() - home.distance()).abs() < 1e-3, "orbiting keeps the distance: {orbited:?}");
    assert!(((yaw1 - yaw0) - 60.0 * TURN_PER_PIXEL).abs() < 1e-3, "yaw turned by {} rad", yaw1 - yaw0);
    assert!(((pitch1 - pitch0) + 20.0 * TURN_PER_PIXEL).abs() < 1e-3, "pitch turned by {} rad", pitch1 - pitch0);

    // Two wheel steps up (X buttons 4) zoom toward the target.
    s.pointer(100, 100);
    s.xdotool(&["click", "4", "click", "4"]);
    let zoomed = s.camera();
    let ratio = zoomed.distance() / orbited.distance();
    eprintln!("two wheel steps: distance {:.3} -> {:.3} m (x{ratio:.4})", orbited.distance(), zoomed.distance());
    assert!(close(zoomed.target, orbited.target, 1e-4) && close(zoomed.forward(), orbited.forward(), 1e-4), "{zoomed:?}");
    // Each click is one step, or two where winit counts an emulated wheel button's release as
    // a second step (winit 0.30 on X11, rust-windowing/winit#4386; real wheels arrive as XI2
    // scroll motion and count once).
    let steps = ratio.ln() / ZOOM_PER_STEP.ln();
    assert!((steps - 2.0).abs() < 1e-2 || (steps - 4.0).abs() < 1e-2, "two wheel clicks scale the distance by {ratio} ({steps} steps)");

    // In orbit mode W does nothing; F switches to fly mode without moving the camera.
    s.hold("w");
    assert_eq!(s.camera(), zoomed, "W must not move the orbit camera");
    s.xdotool(&["key", "f"]);
    let flying = s.camera();
    assert_eq!(flying, zoomed, "switching to fly mode does not move the camera");

    // Each of WASD moves eye and target together along its direction, at most at fly speed.
    let mut at = flying;
    for (key, direction) in [("w", at.forward()), ("a", -at.right()), ("s", -at.forward()), ("d", at.right())] {
        let (moved, held) = s.hold_until_moved(key, at);
        let step = moved.eye - at.eye;
        eprintln!("{key} held {held:?}: moved {:.3} m", step.length());
        assert!(close(moved.target - moved.eye, at.target - at.eye, 1e-3), "{key}: eye and target move together: {moved:?}");
        assert!(step.normalize().dot(direction) > 0.999, "{key} moved along {step}, not {direction}");
        // The viewer clamps one frame's step to half a second; the key may be seen as held
        // a little longer than this thread held it.
        let most = FLY_SPEED * (held.as_secs_f32() + 1.0);
        assert!(step.length() < most, "{key} held for {held:?} moved {} m, more than {most} m", step.length());
        at = moved;
    }

    // In fly mode a drag looks around: the eye stays, the target turns about it.
    s.drag((60, 120), -40, 0);
    let looked = s.camera();
    eprintln!("fly drag by (-40, 0): {looked:?}");
    assert!(close(looked.eye, at.eye, 1e-3), "looking around keeps the eye: {looked:?} vs {at:?}");
    assert!(looked.target.distance(at.target) > 0.1, "looking around turns the view: {looked:?}");
    assert!(((looked.angles().0 - at.angles().0) + 40.0 * TURN_PER_PIXEL).abs() < 1e-3, "{looked:?}");

    // H hides the panel: its fill colour, filling the right of the first screenshot, is gone.
    s.xdotool(&["key", "h"]);
    let hidden = s.screenshot();
    assert_eq!(hidden.dimensions(), (WIDTH, HEIGHT));
    let right: Vec<(u32, u32)> = (0..HEIGHT).flat_map(|y| (WIDTH - 150..WIDTH).map(move |x| (x, y))).collect();
    let (fill, n) = dominant(&with_panel, &right);
    let left_in_hidden = right.iter().filter(|&&(x, y)| hidden.get_pixel(x, y).0 == fill).count();
    eprintln!("panel fill {fill:?}: {n} of {} pixels with the panel, {left_in_hidden} after H", right.len());
    assert!(fill[0] == fill[1] && fill[1] == fill[2] && n * 10 > right.len() * 4, "the panel's grey fill: {fill:?} at {n} pixels");
    assert!(left_in_hidden * 100 < right.len() * 2, "after H the scene covers the panel's place ({left_in_hidden} fill pixels)");

    // A resize to 1x1 and back: frames are drawn at 1x1 (F12 there saves a 1x1 window), and
    // at the restored size the scene is drawn as before (paused, same camera). The bottom
    // rows are left out: F12's status message is drawn there.
    s.xdotool(&["windowsize", "--sync", &s.window.clone(), "1", "1"]);
    let tiny = s.screenshot();
    assert_eq!(tiny.dimensions(), (1, 1), "a frame at 1x1 was drawn");
    s.xdotool(&["windowsize", "--sync", &s.window.clone(), &WIDTH.to_string(), &HEIGHT.to_string()]);
    let back = s.screenshot();
    assert_eq!(back.dimensions(), (WIDTH, HEIGHT), "drawn at the restored size");
    let differing = (0..HEIGHT / 2)
        .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
        .filter(|&(x, y)| (0..3).any(|c| back.get_pixel(x, y)[c].abs_diff(hidden.get_pixel(x, y)[c]) > 1))
        .count();
    eprintln!("after 1x1 and back: {differing} pixels of the top half differ from before");
    assert_eq!(differing, 0, "after the resize the scene differs at {differing} pixels; see {}", dir.display());
    let last = s.camera();
    assert_eq!(last, looked, "resizing does not move the camera");

    // Esc quits, successfully, with wgpu's validation clean throughout.
    s.xdotool(&["key", "Escape"]);
    let out = s.wait_exit();
    eprintln!("session of {:?}, exit {}", started.elapsed(), out.status);
    assert_eq!(out.status.code(), Some(0), "Esc quits with exit code 0:\n{}", String::from_utf8_lossy(&out.stderr));
    assert_no_gpu_complaints("viewer input session", &out);
    let stats: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["validation_errors"], 0, "{stats}");
    let runs = stats["presented_sizes"].as_array().expect("presented_sizes");
    let surfaces: Vec<&serde_json::Value> = runs.iter().map(|r| &r["surface"]).collect();
    assert!(surfaces.contains(&&serde_json::json!([1, 1])), "frames were presented at 1x1: {surfaces:?}");
    assert_eq!(surfaces.last(), Some(&&serde_json::json!([WIDTH, HEIGHT])), "the last frames at the restored size");
    let eye: Vec<f32> = stats["camera_eye"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
    assert!(close(Vec3::from_slice(&eye), last.eye, 1e-4), "the exit report agrees with C: {eye:?} vs {last:?}");
}
