//! The water-ssr viewer: the scene in a window (or a web page's canvas), through the same
//! [`water_ssr::Renderer`] as `water-ssr render`, with an egui settings panel, orbit and fly
//! cameras, debug views and a split-screen A/B comparison.
//!
//! One code base for both platforms: `water-ssr view` runs it natively ([`run`]), the
//! `water-ssr-web` crate in a browser on WebGPU ([`web::start`]). The command line stays in
//! the CLI; this crate takes a plain [`ViewerOptions`].
//!
//! Layout: [`app`] owns the winit event loop and turns events into calls on `viewer`, which
//! owns the window's GPU state (`surface`), the scene renderers (`scene`), the panel
//! (`panel`), the camera (`camera`) and the statistics (`stats`); `frame` draws a frame,
//! `overlay` what egui puts over the 3D view, `keys` lists the controls.

#[cfg(not(target_arch = "wasm32"))]
mod app;
mod camera;
mod frame;
mod keys;
pub mod model;
mod overlay;
mod panel;
mod scene;
#[cfg(not(target_arch = "wasm32"))]
mod screenshot;
mod stats;
mod surface;
mod viewer;
#[cfg(target_arch = "wasm32")]
pub mod web;

#[cfg(not(target_arch = "wasm32"))]
pub mod files;

use std::path::PathBuf;

use glam::Vec3;
use water_ssr::passes::debug_view::DebugView;
use water_ssr::{Camera, Scene, SsrSettings};

#[cfg(not(target_arch = "wasm32"))]
pub use app::run;

/// An error caused by the user's input (a file that exists, no display): the CLI reports it
/// in one line with exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// What the viewer shows and how it starts: the options of `water-ssr view`, or of the web
/// page's URL query.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewerOptions {
    /// Window width in logical pixels (scaled by the display's HiDPI factor); on the web, the
    /// canvas's CSS width when [`Self::fixed_size`] is set.
    pub width: u32,
    /// Window height in logical pixels.
    pub height: u32,
    /// Web only: keep the canvas at `width` x `height` CSS pixels instead of following the
    /// page's size (the browser test's fixed framing).
    pub fixed_size: bool,
    /// Render this many frames, then stop (natively: exit). The animation then advances
    /// exactly 1/60 s per frame, so screenshots are reproducible.
    pub frames: Option<u32>,
    /// With `frames`: save the window contents (panel included) of the last frame to this PNG
    /// (native only; refused if it exists, unless `force`).
    pub screenshot: Option<PathBuf>,
    /// Overwrite `screenshot` and `stats` if they exist.
    pub force: bool,
    /// Start with the settings panel hidden (H shows it).
    pub hide_panel: bool,
    /// The debug view at start.
    pub debug_view: DebugView,
    /// Start in split-screen A/B mode with B changed from A as this says.
    pub split: Option<SplitPreset>,
    /// Present without waiting for vertical sync (V toggles it).
    pub no_vsync: bool,
    /// 3D resolution as a fraction of the window's, 0.25..1.
    pub render_scale: f32,
    /// Animation time at start, seconds.
    pub time: f32,
    /// Start with the animation paused.
    pub paused: bool,
    /// Test hook: after the first frame, change the window size this many times (including
    /// 0x0, as a minimised window reports), rendering after each change.
    pub resize_storm: Option<u32>,
    /// Test hook: write frame counts, sizes and live GPU object counts to this JSON file
    /// (native only).
    pub stats: Option<PathBuf>,
    /// Test hook: destroy the GPU device after this many frames, as a driver reset would.
    pub lose_device_after: Option<u32>,
}

impl Default for ViewerOptions {
    /// The options of a bare `water-ssr view`.
    fn default() -> Self {
        Self {
            width: 1280,
            height: 720,
            fixed_size: false,
            frames: None,
            screenshot: None,
            force: false,
            hide_panel: false,
            debug_view: DebugView::Final,
            split: None,
            no_vsync: false,
            render_scale: 1.0,
            time: 0.0,
            paused: false,
            resize_storm: None,
            stats: None,
            lose_device_after: None,
        }
    }
}

impl ViewerOptions {
    /// Refuses values the viewer cannot start with; the messages name the CLI's flags, which
    /// are the web page's query keys with `_` for `-`.
    pub fn check(&self) -> Result<(), UsageError> {
        let (w, h) = (self.width, self.height);
        if w == 0 || h == 0 || w > 16384 || h > 16384 {
            return Err(UsageError(format!("window size {w}x{h} is not allowed: --width and --height must be in 1..16384")));
        }
        if self.frames == Some(0) {
            return Err(UsageError("--frames must be at least 1".into()));
        }
        if !(self.render_scale.is_finite() && (0.25..=1.0).contains(&self.render_scale)) {
            return Err(UsageError(format!("--render-scale {} is not allowed: it must be in 0.25..1", self.render_scale)));
        }
        if !self.time.is_finite() {
            return Err(UsageError(format!("--time {} is not a finite number of seconds", self.time)));
        }
        Ok(())
    }
}

/// The scene to view, with the camera and SSR settings to start from.
#[derive(Debug, Clone)]
pub struct ViewerScene {
    /// The scene.
    pub scene: Scene,
    /// The starting camera.
    pub camera: Camera,
    /// Side A's SSR settings at start.
    pub ssr: SsrSettings,
}

/// What side B of the split screen changes relative to side A.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SplitPreset {
    /// The seed's method: the linear march without hit validation (A's other settings).
    Seed,
    /// A without the binary-search refinement (the seed's Fig. 5; the linear march only).
    NoRefine,
    /// A with SSR off: sky reflections only.
    NoSsr,
    /// The same settings as A, to edit B from there.
    Same,
}

impl SplitPreset {
    /// Every preset, in the order the help lists them.
    pub const ALL: [SplitPreset; 4] = [SplitPreset::Seed, SplitPreset::NoRefine, SplitPreset::NoSsr, SplitPreset::Same];

    /// The preset's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SplitPreset::Seed => "seed",
            SplitPreset::NoRefine => "no-refine",
            SplitPreset::NoSsr => "no-ssr",
            SplitPreset::Same => "same",
        }
    }

    /// The preset called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// B's settings for A's `ssr`.
    pub fn apply(self, ssr: &SsrSettings) -> SsrSettings {
        match self {
            SplitPreset::Seed => SsrSettings {
                method: water_ssr::TraceMethod::Linear,
                validation: water_ssr::HitValidation::off(),
                reshade: false,
                ..ssr.clone()
            },
            SplitPreset::NoRefine => SsrSettings { refine: false, ..ssr.clone() },
            SplitPreset::NoSsr => SsrSettings { enabled: false, ..ssr.clone() },
            SplitPreset::Same => ssr.clone(),
        }
    }
}

/// `camera` as the options that place it (`--eye x,y,z --target x,y,z --fov DEG`), to paste
/// into `water-ssr render` or `view`; the viewer prints them (P). Rust prints the shortest
/// decimal that parses back to the same `f32`, so the pasted options give exactly this camera.
pub fn camera_options(camera: &Camera) -> String {
    let v = |v: Vec3| format!("{},{},{}", v.x, v.y, v.z);
    format!("--eye {} --target {} --fov {}", v(camera.eye), v(camera.target), camera.fov_y_deg)
}

/// The message for a machine where no window can open.
pub fn no_display(detail: &str) -> UsageError {
    UsageError(format!(
        "cannot open a window: {detail}. The viewer needs a display; to render without one, use \
         `water-ssr render --out image.png` (see `water-ssr render --help`)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_options_start_and_bad_ones_are_refused() {
        ViewerOptions::default().check().unwrap();
        let bad = [
            ViewerOptions { frames: Some(0), ..Default::default() },
            ViewerOptions { width: 0, ..Default::default() },
            ViewerOptions { render_scale: 2.0, ..Default::default() },
            ViewerOptions { time: f32::INFINITY, ..Default::default() },
        ];
        for o in bad {
            assert!(o.check().is_err(), "{o:?}");
        }
    }

    #[test]
    fn split_presets_change_only_what_they_say_and_parse_by_name() {
        let a = SsrSettings::default();
        assert_eq!(SplitPreset::NoRefine.apply(&a), SsrSettings { refine: false, ..a.clone() });
        assert_eq!(SplitPreset::NoSsr.apply(&a), SsrSettings { enabled: false, ..a.clone() });
        assert_eq!(SplitPreset::Same.apply(&a), a);
        assert_eq!(SplitPreset::Seed.apply(&a), SsrSettings::seed());
        for p in SplitPreset::ALL {
            assert_eq!(SplitPreset::from_name(p.name()), Some(p));
        }
        assert_eq!(SplitPreset::from_name("nope"), None);
    }

    #[test]
    fn no_display_message_points_to_render() {
        let msg = no_display("test").to_string();
        assert!(msg.contains("water-ssr render"), "{msg}");
    }
}
