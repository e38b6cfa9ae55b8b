//! The CLI on user files: every file of the bad-input corpus (tests/data/bad/expected.toml)
//! gives exit code 2 and one `error:` line naming the file, without panicking and before any
//! GPU work; the default scene prints, reloads and checks; models load with their placement
//! printed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use water_ssr_test_support::child::run_clean;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs the binary with `RUST_LOG=warn` set on it, and fails on any warning or error that
/// wgpu, naga or water-ssr logged (the `warning:` lines about the user's files are the
/// program's own output, not log records).
fn water_ssr(args: &[&str]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_water-ssr"));
    run_clean(&format!("water-ssr {args:?}"), cmd.args(args))
}

struct Case {
    file: String,
    names: Option<String>,
    expect: String,
    mentions: Option<String>,
}

/// The `[[case]]` tables of expected.toml: one `key = "string"` per line (the file is kept
/// that simple so this test needs no TOML parser).
fn cases() -> Vec<Case> {
    let text = std::fs::read_to_string(root().join("tests/data/bad/expected.toml")).unwrap();
    let string =
        |line: &str| line.split_once(" = \"").map(|(_, v)| v.strip_suffix('"').unwrap().replace("\\\"", "\"").replace("\\\\", "\\"));
    let mut cases: Vec<Case> = Vec::new();
    for line in text.lines() {
        if line == "[[case]]" {
            cases.push(Case { file: String::new(), names: None, expect: String::new(), mentions: None });
        } else if let (Some(case), Some(value)) = (cases.last_mut(), string(line)) {
            match line.split(' ').next() {
                Some("file") => case.file = value,
                Some("names") => case.names = Some(value),
                Some("expect") => case.expect = value,
                Some("mentions") => case.mentions = Some(value),
                _ => panic!("unexpected line in expected.toml: {line}"),
            }
        }
    }
    cases
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn every_bad_file_gives_exit_code_2_and_one_line_naming_it() {
    let dir = root().join("tests/data/bad");
    let out_png = std::env::temp_dir().join(format!("water-ssr-scenes-test-{}.png", std::process::id()));
    let cases = cases();
    assert!(cases.len() >= 40, "read only {} cases", cases.len());
    let mut failures = Vec::new();
    for case in &cases {
        let path = dir.join(&case.file);
        let flag = if case.file.ends_with(".toml") { "--scene" } else { "--model" };
        let out =
            water_ssr(&["render", "--width", "16", "--height", "9", "--out", out_png.to_str().unwrap(), flag, path.to_str().unwrap()]);
        let err = stderr(&out);
        let named = dir.join(case.names.as_deref().unwrap_or(&case.file));
        let mentions = case.mentions.as_deref().is_none_or(|m| err.contains(m));
        let line_ok =
            err.lines().count() == 1 && err.starts_with(&format!("error: {}", named.display())) && err.contains(&case.expect) && mentions;
        if out.status.code() != Some(2) || !line_ok {
            failures.push(format!("{}: exit {:?}, stderr `{}`", case.file, out.status.code(), err.trim_end()));
        }
    }
    assert!(!out_png.exists(), "a bad input still wrote an image");
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

#[test]
fn scene_check_refuses_bad_scene_files_too() {
    let path = root().join("tests/data/bad/unknown-key.toml");
    let out = water_ssr(&["scene", "--check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    // The project's words: the file, line and column, and the key as the file spells it.
    let err = stderr(&out);
    assert!(err.contains("unknown-key.toml:2:1: ") && err.contains("(at `colour = [1.0, 0.9, 0.8]`)"), "{err}");
}

#[test]
fn printed_default_scene_round_trips_through_the_cli() {
    let out = water_ssr(&["scene", "--print-default"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text, water_ssr_assets::default_scene_toml());
    let spec = water_ssr_assets::parse_scene_str(&text, Path::new(".")).unwrap();
    assert_eq!(spec, water_ssr_assets::SceneSpec::default());

    let dir = std::env::temp_dir().join(format!("water-ssr-scene-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("default.toml");
    let _ = std::fs::remove_file(&file);
    let write = |force: bool| {
        let mut args = vec!["scene", "--print-default", "--out", file.to_str().unwrap()];
        if force {
            args.push("--force");
        }
        water_ssr(&args)
    };
    assert!(write(false).status.success());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), text);
    // Never overwritten without --force.
    let again = write(false);
    assert_eq!(again.status.code(), Some(2));
    assert!(stderr(&again).contains("already exists; pass --force"), "{}", stderr(&again));
    assert!(write(true).status.success());
    let check = water_ssr(&["scene", "--check", file.to_str().unwrap()]);
    assert!(check.status.success(), "{}", stderr(&check));
    assert!(String::from_utf8_lossy(&check.stdout).contains("ok (4 wave(s)"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn models_report_their_placement_and_warnings() {
    let scene = root().join("scenes/skiff-gltf.toml");
    let out = water_ssr(&["scene", "--check", scene.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("skiff.glb: 840 triangles; placement: up axis +Y") && stdout.contains("scale 1.5"), "{stdout}");

    // A missing MTL is a warning on stderr; the model still loads.
    let dir = std::env::temp_dir().join(format!("water-ssr-scenes-no-mtl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("no-mtl.toml");
    let model = root().join("tests/data/models/dinghy-no-mtl.obj");
    std::fs::write(&file, format!("[model]\npath = {:?}\nup = \"z\"\n", model.to_str().unwrap())).unwrap();
    let out = water_ssr(&["scene", "--check", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).starts_with("warning: ") && stderr(&out).contains("missing.mtl"), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("up axis +Z (given)"));
    std::fs::remove_dir_all(&dir).unwrap();

    let out = water_ssr(&["render", "--out", "/tmp/unused.png", "--scale", "2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--scale, --up and --clip need a model"), "{}", stderr(&out));
}

#[test]
fn the_water_clip_chosen_is_printed_and_bad_clips_are_refused() {
    let dir = std::env::temp_dir().join(format!("water-ssr-scenes-clip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = root().join("tests/data/models/open-hull.glb");
    let file = dir.join("open-hull.toml");
    std::fs::write(&file, format!("[model]\npath = {:?}\n", model.to_str().unwrap())).unwrap();
    let out = water_ssr(&["scene", "--check", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("water clip: automatic cap at y = 0.90 m, 1 loop, "), "{stdout}");
    // A closed model says so; an open stern that no cap can close is a warning.
    let skiff = root().join("scenes/skiff-gltf.toml");
    let out = water_ssr(&["scene", "--check", skiff.to_str().unwrap()]);
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("water clip: none: the opening around"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    std::fs::remove_dir_all(&dir).unwrap();

    let png = std::env::temp_dir().join(format!("water-ssr-clip-{}.png", std::process::id()));
    let render = |clip: &str| {
        water_ssr(&[
            "render",
            "--model",
            model.to_str().unwrap(),
            "--clip",
            clip,
            "--width",
            "32",
            "--height",
            "18",
            "--force",
            "--out",
            png.to_str().unwrap(),
        ])
    };
    let out = render("none");
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).lines().any(|l| l == "water clip: none (asked for)"), "{}", stderr(&out));
    let cap = root().join("tests/data/models/open-hull-cap.obj");
    let out = render(cap.to_str().unwrap());
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains(&format!("water clip: {} (", cap.display())), "{}", stderr(&out));
    let _ = std::fs::remove_file(&png);
    for (clip, says) in [
        ("hull.fbx", "is not a water clip: use auto, none or the path of a .gltf, .glb or .obj mesh file"),
        ("no-such-cap.obj", "(the water clip of "),
    ] {
        let out = render(clip);
        assert_eq!(out.status.code(), Some(2), "{clip}: {}", stderr(&out));
        assert!(stderr(&out).contains(says), "{clip}: {}", stderr(&out));
    }
}

#[test]
fn every_rendering_subcommand_refuses_a_bad_model_before_opening_anything() {
    let model = root().join("tests/data/bad/indices-out-of-range.gltf");
    let scene = root().join("tests/data/bad/type-error.toml");
    for sub in ["view", "compare"] {
        let out = water_ssr(&[sub, "--model", model.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{sub}: {}", stderr(&out));
        assert!(stderr(&out).contains("index 7 is out of range for 3 vertices"), "{sub}: {}", stderr(&out));
        let out = water_ssr(&[sub, "--scene", scene.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{sub}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.contains("type-error.toml:3:13: ") && err.contains("(at `intensity = \"bright\"`)"), "{sub}: {err}");
    }
}
