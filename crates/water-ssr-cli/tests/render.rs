//! `water-ssr render` end to end: real PNG output, refusal to overwrite, clear exit-2
//! errors for bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_water-ssr"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn render(out: &Path, extra: &[&str]) -> Output {
    let mut cmd = bin();
    cmd.args(["render", "--width", "160", "--height", "96", "--out"]).arg(out).args(extra);
    cmd.output().unwrap()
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
    assert_usage_error(&zero, "0x96");
    let cases: [(&[&str], &str); 7] = [
        (&["--bogus"], "--bogus"),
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
