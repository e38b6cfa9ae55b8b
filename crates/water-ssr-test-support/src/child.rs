//! Child processes (the `water-ssr` binary) judged as the in-process tests are: every `WARN`
//! or `ERROR` log line that wgpu, wgpu-hal, naga or water-ssr writes to the child's stderr
//! fails the test.
//!
//! The binary logs through env_logger, whose lines read `[TIME LEVEL target] message`. What
//! it logs depends on `RUST_LOG`, so [`logged`] sets it explicitly on the child, instead of
//! inheriting whatever the developer's shell has (`RUST_LOG=off` would hide everything).

use std::process::{Command, Output};

use crate::is_complaint;

/// The filter the children run with: every warning and error, of every crate.
pub const CHILD_RUST_LOG: &str = "warn";

/// Sets `RUST_LOG` on `cmd` to [`CHILD_RUST_LOG`], so that [`assert_no_gpu_complaints`] sees
/// every warning the child logs.
pub fn logged(cmd: &mut Command) -> &mut Command {
    cmd.env("RUST_LOG", CHILD_RUST_LOG)
}

/// The log lines of `stderr` that are warnings or errors of wgpu, wgpu-hal, naga or
/// water-ssr (env_logger's `[TIME LEVEL target] message` lines; other lines are the
/// program's own output).
pub fn gpu_complaints(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|line| {
            let mut words = line.strip_prefix('[').unwrap_or("").split_whitespace().skip(1);
            let (level, target) = (words.next().unwrap_or(""), words.next().unwrap_or("").trim_end_matches(']'));
            match level {
                "WARN" => is_complaint(log::Level::Warn, target),
                "ERROR" => is_complaint(log::Level::Error, target),
                _ => false,
            }
        })
        .collect()
}

/// Fails if the child's stderr holds a wgpu, naga or water-ssr warning or error, or a panic.
pub fn assert_no_gpu_complaints(what: &str, output: &Output) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    let complaints = gpu_complaints(&stderr);
    assert!(complaints.is_empty(), "{what}: wgpu, naga or water-ssr logged warnings or errors:\n{}", complaints.join("\n"));
    assert!(!stderr.contains("panicked"), "{what}: the child panicked:\n{stderr}");
}

/// Runs `cmd` with [`logged`] and returns its output after [`assert_no_gpu_complaints`].
pub fn run_clean(what: &str, cmd: &mut Command) -> Output {
    let output = logged(cmd).output().unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
    assert_no_gpu_complaints(what, &output);
    output
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gpu_complaints_are_recognised() {
        let log = "[2026-01-01T00:00:00Z WARN  wgpu_hal::vulkan::instance] VALIDATION x\n\
                   [2026-01-01T00:00:00Z WARN  winit::x11] fine\n\
                   [2026-01-01T00:00:00Z ERROR water_ssr::context] wgpu validation error: y\n\
                   [2026-01-01T00:00:00Z INFO  wgpu_core::device] not a complaint\n\
                   [2026-01-01T00:00:00Z WARN  naga] bare target\n\
                   warning: model.obj: the program's own warning line\n\
                   plain";
        assert_eq!(
            gpu_complaints(log),
            vec![
                "[2026-01-01T00:00:00Z WARN  wgpu_hal::vulkan::instance] VALIDATION x",
                "[2026-01-01T00:00:00Z ERROR water_ssr::context] wgpu validation error: y",
                "[2026-01-01T00:00:00Z WARN  naga] bare target",
            ]
        );
    }

    #[test]
    fn the_child_filter_is_set_explicitly() {
        let mut cmd = Command::new("true");
        logged(&mut cmd);
        let set = cmd.get_envs().find(|(k, _)| *k == "RUST_LOG").and_then(|(_, v)| v);
        assert_eq!(set, Some(std::ffi::OsStr::new(CHILD_RUST_LOG)));
    }
}
