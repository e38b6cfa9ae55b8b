//! `water-ssr view` (and `water-ssr` alone): the scene in a window, through the same
//! [`water_ssr::Renderer`] as `render`, with an egui settings panel, orbit and fly cameras,
//! debug views and a split-screen A/B comparison. The viewer itself is the
//! `water-ssr-viewer` crate, which the web build shares; this module is its command line.

use std::path::PathBuf;

use clap::{Args, FromArgMatches};
use water_ssr::passes::debug_view::DebugView;

use water_ssr_viewer::{no_display, SplitPreset, ViewerOptions, ViewerScene};

use crate::args::{CameraArgs, SsrArgs};
use crate::output::check_writable;
use crate::scene_args::SceneArgs;
use crate::UsageError;

/// Options of `water-ssr view`.
#[derive(Args, Debug, Clone)]
pub struct ViewArgs {
    /// Window width in logical pixels (scaled by the display's HiDPI factor).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Window height in logical pixels.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Render this many frames, then exit. The animation then advances exactly 1/60 s per
    /// frame, so screenshots are reproducible.
    #[arg(long)]
    pub frames: Option<u32>,
    /// With --frames: save the window contents (panel included) of the last frame to this
    /// PNG (refused if it exists, unless --force).
    #[arg(long, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// Overwrite --screenshot if it exists.
    #[arg(long)]
    pub force: bool,
    /// Start with the settings panel hidden (H shows it).
    #[arg(long)]
    pub hide_panel: bool,
    /// Start in this debug view: final, reflection, hit-mask, coverage, fetch-heat,
    /// hit-distance, depth, normals.
    #[arg(long, default_value = "final", value_parser = parse_debug_view)]
    pub debug_view: DebugView,
    /// Start in split-screen A/B mode; B is A with this change: seed (the linear march
    /// without hit validation, the default), no-refine, no-ssr or same.
    #[arg(long, value_parser = parse_split, num_args = 0..=1, default_missing_value = "seed")]
    pub split: Option<SplitPreset>,
    /// Present without waiting for vertical sync (V toggles it).
    #[arg(long)]
    pub no_vsync: bool,
    /// 3D resolution as a fraction of the window's, 0.25..1.
    #[arg(long, default_value_t = 1.0)]
    pub render_scale: f32,
    /// Animation time at start, seconds.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub time: f32,
    /// Start with the animation paused.
    #[arg(long)]
    pub paused: bool,
    /// Test hook: after the first frame, change the window size this many times (including
    /// 0x0, as a minimised window reports), rendering after each change.
    #[arg(long, hide = true)]
    pub resize_storm: Option<u32>,
    /// Test hook: write frame counts, sizes and live GPU object counts to this JSON file.
    #[arg(long, hide = true)]
    pub stats: Option<PathBuf>,
    /// Test hook: destroy the GPU device after this many frames, as a driver reset would.
    #[arg(long, hide = true)]
    pub lose_device_after: Option<u32>,
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub camera: CameraArgs,
    #[command(flatten)]
    pub ssr: SsrArgs,
}

impl Default for ViewArgs {
    /// The options of a bare `water-ssr view`: clap's defaults, so there is one source of truth.
    fn default() -> Self {
        let command = Self::augment_args(clap::Command::new("view").no_binary_name(true));
        let matches = command.try_get_matches_from(std::iter::empty::<&str>()).expect("the defaults parse");
        Self::from_arg_matches(&matches).expect("the defaults parse")
    }
}

/// Parses a split preset name.
fn parse_split(s: &str) -> Result<SplitPreset, String> {
    SplitPreset::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = SplitPreset::ALL.iter().map(|p| p.name()).collect();
        format!("unknown split preset `{s}`; one of: {}", names.join(", "))
    })
}

pub(crate) fn parse_debug_view(s: &str) -> Result<DebugView, String> {
    DebugView::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = DebugView::ALL.iter().map(|v| v.name()).collect();
        format!("unknown debug view `{s}`; one of: {}", names.join(", "))
    })
}

/// Runs the viewer until its window closes (or after `--frames`).
pub fn run(a: ViewArgs) -> anyhow::Result<()> {
    check_args(&a)?;
    let resolved = a.scene.resolve(&a.camera, &a.ssr)?;
    if let Some(path) = &a.screenshot {
        check_writable(path, a.force)?;
    }
    require_display()?;
    let crate::scene_args::ResolvedScene { scene, camera, ssr } = resolved;
    water_ssr_viewer::run(options(&a), ViewerScene { scene, camera, ssr })
}

/// The viewer's options for these command-line options.
fn options(a: &ViewArgs) -> ViewerOptions {
    ViewerOptions {
        width: a.width,
        height: a.height,
        fixed_size: false,
        frames: a.frames,
        screenshot: a.screenshot.clone(),
        force: a.force,
        hide_panel: a.hide_panel,
        debug_view: a.debug_view,
        split: a.split,
        no_vsync: a.no_vsync,
        render_scale: a.render_scale,
        time: a.time,
        paused: a.paused,
        resize_storm: a.resize_storm,
        stats: a.stats.clone(),
        lose_device_after: a.lose_device_after,
    }
}

fn check_args(a: &ViewArgs) -> Result<(), UsageError> {
    options(a).check()
}

/// Fails early, with the message pointing to `render`, where Linux has neither X11 nor Wayland.
fn require_display() -> Result<(), UsageError> {
    if cfg!(all(unix, not(target_os = "macos"), not(target_os = "android"))) {
        let set = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
        if !set("DISPLAY") && !set("WAYLAND_DISPLAY") {
            return Err(no_display("neither DISPLAY nor WAYLAND_DISPLAY is set"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        view: ViewArgs,
    }

    fn parse(args: &[&str]) -> Result<ViewArgs, clap::Error> {
        Cli::try_parse_from(std::iter::once("view").chain(args.iter().copied())).map(|c| c.view)
    }

    #[test]
    fn default_is_a_bare_view_command() {
        let d = ViewArgs::default();
        assert_eq!((d.width, d.height, d.frames, d.render_scale), (1280, 720, None, 1.0));
        assert_eq!((d.debug_view, d.split, d.hide_panel, d.no_vsync), (DebugView::Final, None, false, false));
        check_args(&d).unwrap();
        assert_eq!(options(&d), ViewerOptions::default(), "the viewer's defaults are a bare `water-ssr view`'s");
    }

    #[test]
    fn options_parse_and_bad_ones_are_refused() {
        let a = parse(&["--split", "--debug-view", "hit-mask", "--frames", "3", "--screenshot", "x.png"]).unwrap();
        assert_eq!((a.split, a.debug_view, a.frames), (Some(SplitPreset::Seed), DebugView::HitMask, Some(3)));
        assert_eq!(parse(&["--split", "no-refine"]).unwrap().split, Some(SplitPreset::NoRefine));
        assert_eq!(parse(&["--split", "no-ssr"]).unwrap().split, Some(SplitPreset::NoSsr));
        assert!(parse(&["--screenshot", "x.png"]).is_err(), "--screenshot needs --frames");
        let err = parse(&["--debug-view", "nope"]).err().unwrap().to_string();
        assert!(err.contains("hit-mask"), "{err}");
        for bad in [&["--frames", "0"][..], &["--width", "0"], &["--render-scale", "2"], &["--time", "inf"]] {
            assert!(check_args(&parse(bad).unwrap()).is_err(), "{bad:?}");
        }
    }
}
