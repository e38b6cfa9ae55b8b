//! Shared helpers of the water-ssr tests, so that every test judges GPU cleanliness the same
//! way:
//!
//! - [`context`]: the headless GPU context (lavapipe on a machine without a GPU), with a
//!   process-wide log capture installed first.
//! - [`assert_clean`]: fails on any wgpu validation error *and* on any warning or error that
//!   wgpu, wgpu-hal (which forwards the Vulkan validation layers), naga or water-ssr logged,
//!   not only on [`water_ssr::GpuContext::error_count`].
//! - [`child`]: the same rule for a child process (the `water-ssr` binary): its stderr is
//!   scanned for `WARN` and `ERROR` log lines, with `RUST_LOG` set explicitly on the child.
//!
//! Used as a dev-dependency only.

pub mod child;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use water_ssr::GpuContext;

/// Log targets whose warnings and errors fail a test: wgpu-core, wgpu-hal (the Vulkan
/// validation layers' messages arrive through it), naga, and this project's crates.
pub const WATCHED_TARGETS: [&str; 3] = ["wgpu", "naga", "water_ssr"];

/// Whether a record of `level` from `target` is a complaint that fails a test.
pub fn is_complaint(level: log::Level, target: &str) -> bool {
    level <= log::Level::Warn && WATCHED_TARGETS.iter().any(|t| target.starts_with(t))
}

/// Prints every record at warning level or above (so the test's output shows it) and keeps
/// the complaints of the watched targets.
struct Capture;

static COMPLAINTS: AtomicUsize = AtomicUsize::new(0);
static FIRST_COMPLAINTS: Mutex<Vec<String>> = Mutex::new(Vec::new());
/// How many complaint lines [`assert_clean`] quotes.
const QUOTED: usize = 8;

impl log::Log for Capture {
    fn enabled(&self, m: &log::Metadata<'_>) -> bool {
        m.level() <= log::Level::Warn
    }

    fn log(&self, r: &log::Record<'_>) {
        if !self.enabled(r.metadata()) {
            return;
        }
        let line = format!("[{} {}] {}", r.level(), r.target(), r.args());
        eprintln!("{line}");
        if is_complaint(r.level(), r.target()) {
            COMPLAINTS.fetch_add(1, Ordering::SeqCst);
            let mut first = FIRST_COMPLAINTS.lock().unwrap_or_else(|e| e.into_inner());
            if first.len() < QUOTED {
                first.push(line);
            }
        }
    }

    fn flush(&self) {}
}

/// Installs the log capture (once per test binary). Fails if another logger was installed
/// first, since warnings would then go unseen.
pub fn install_log_capture() {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        log::set_logger(&Capture).expect("another logger is installed: the test-support log capture must be the only one");
        log::set_max_level(log::LevelFilter::Warn);
    });
}

/// Warnings and errors the watched targets logged so far in this test binary.
pub fn complaint_count() -> usize {
    COMPLAINTS.load(Ordering::SeqCst)
}

/// A headless context with the log capture installed, or a panic telling how to get
/// lavapipe. `WGPU_VALIDATION=1` (as `.ci/run` sets) turns on the Vulkan validation layers
/// when they are installed.
pub fn context() -> GpuContext {
    install_log_capture();
    GpuContext::new_headless().expect("no GPU adapter: install mesa-vulkan-drivers (lavapipe) and set WGPU_BACKEND=vulkan")
}

/// Asserts that wgpu raised no uncaught error on `ctx` and that no watched target logged a
/// warning or error so far in this test binary (the capture is process-wide: a complaint
/// from a test running alongside fails this one too, which errs on the side of failing).
pub fn assert_clean(ctx: &GpuContext) {
    assert_eq!(ctx.error_count(), 0, "wgpu validation errors (see the log above)");
    assert_no_complaints();
}

/// The log half of [`assert_clean`], for tests that hold no context.
pub fn assert_no_complaints() {
    let n = complaint_count();
    if n > 0 {
        let first = FIRST_COMPLAINTS.lock().unwrap_or_else(|e| e.into_inner());
        panic!("wgpu, naga or water-ssr logged {n} warning(s) or error(s):\n{}", first.join("\n"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_warnings_and_errors_of_the_watched_targets_are_complaints() {
        assert!(is_complaint(log::Level::Warn, "wgpu_hal::vulkan::instance"));
        assert!(is_complaint(log::Level::Error, "wgpu_core::device"));
        assert!(is_complaint(log::Level::Warn, "naga::back::spv"));
        assert!(is_complaint(log::Level::Error, "water_ssr::context"));
        assert!(is_complaint(log::Level::Warn, "water_ssr_assets"));
        assert!(!is_complaint(log::Level::Info, "wgpu_core::device"));
        assert!(!is_complaint(log::Level::Warn, "winit::platform_impl"));
    }

    #[test]
    fn a_logged_warning_is_counted_and_fails_the_check() {
        install_log_capture();
        let before = complaint_count();
        log::warn!(target: "winit::x11", "not ours");
        assert_eq!(complaint_count(), before, "other crates' warnings are printed, not counted");
        log::warn!(target: "wgpu_hal::vulkan", "VALIDATION [test] a deliberate warning");
        assert_eq!(complaint_count(), before + 1);
        let failed = std::panic::catch_unwind(assert_no_complaints);
        assert!(failed.is_err(), "a logged wgpu warning must fail assert_no_complaints");
    }
}
