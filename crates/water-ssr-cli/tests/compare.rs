//! `water-ssr compare` end to end on two small cases (issue 3's CI check): the seed's method
//! must keep the calm (flat water) reflection layer's mean FLIP at most 0.2 (and its hit-mask
//! IoU at least 0.85); the top-down false-hit rate is measured and printed. Plus the exit-2 errors,
//! which fail before any rendering.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The bound for the seed's method on `calm`.
const CALM_MAX_FLIP: f64 = 0.2;
/// The hit-mask IoU the seed's method keeps on flat water (the library's planar-mirror test
/// uses the same bound).
const CALM_MIN_IOU: f64 = 0.85;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_water-ssr"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn compare(args: &[&str]) -> Output {
    bin().arg("compare").args(args).output().unwrap()
}

fn assert_usage_error(output: &Output, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "exit code, stderr: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "stderr should mention `{needle}`: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

fn number(row: &Value, key: &str) -> f64 {
    row[key].as_f64().unwrap_or_else(|| panic!("`{key}` missing or not a number in {row}"))
}

#[test]
fn compare_on_calm_and_top_down() {
    let dir = temp_dir("cli_compare");
    let (json, maps) = (dir.join("results.json"), dir.join("maps"));
    let (json_s, maps_s) = (json.to_str().unwrap(), maps.to_str().unwrap());
    let args = ["--suite", "calm,top-down", "--method", "all", "--width", "256", "--height", "144", "--json", json_s, "--out-dir", maps_s];
    let out = compare(&args);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("[1/2] calm") && stderr.contains("[2/2] top-down"), "a progress line per case: {stderr}");
    assert!(stdout.contains("| case | method | hit IoU |") && stdout.contains("| top-down | linear |"), "the table: {stdout}");

    let rows: Vec<Value> = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(rows.len(), 2, "one object per case and method");
    for row in &rows {
        for key in ["iou", "false_hit_rate", "missed_hit_rate", "flip_mean", "psnr", "reference_ms", "gpu_ms"] {
            let v = number(row, key);
            assert!(v.is_finite() && v >= 0.0, "{key} = {v}");
        }
        for key in ["iou", "false_hit_rate", "missed_hit_rate", "flip_mean"] {
            assert!(number(row, key) <= 1.0, "{key} is a fraction: {row}");
        }
        assert!(number(row, "truth_hits") > 100.0, "the boat must be reflected in the case: {row}");
        let name = format!("{}-{}.png", row["case"].as_str().unwrap(), row["method"].as_str().unwrap());
        let map = image::open(maps.join(&name)).unwrap_or_else(|e| panic!("heat map {name}: {e}"));
        assert_eq!((map.width(), map.height()), (512, 288), "2 x 2 panels");
    }
    let (calm, top) = (&rows[0], &rows[1]);
    assert_eq!((calm["case"].as_str(), top["case"].as_str()), (Some("calm"), Some("top-down")));
    eprintln!(
        "calm: reflection FLIP {:.3} (hit pixels {:.3}), IoU {:.3}; top-down: false-hit rate {:.3} ({} GPU hits), missed-hit rate {:.3}, IoU {:.3}",
        number(calm, "flip_mean"),
        number(calm, "flip_hits"),
        number(calm, "iou"),
        number(top, "false_hit_rate"),
        number(top, "gpu_hits"),
        number(top, "missed_hit_rate"),
        number(top, "iou")
    );
    let flip = number(calm, "flip_mean");
    assert!(flip <= CALM_MAX_FLIP, "calm: reflection-layer mean FLIP {flip:.3} > {CALM_MAX_FLIP}");
    let iou = number(calm, "iou");
    assert!(iou >= CALM_MIN_IOU, "calm: hit-mask IoU {iou:.3} < {CALM_MIN_IOU}");
    assert!(number(calm, "water_iou") >= 0.99, "calm: the reference and the GPU must agree on the water: {calm}");
    assert!(number(top, "gpu_hits") > 0.0, "top-down: the false-hit rate needs GPU hits to mean anything");
}

#[test]
fn bad_requests_are_usage_errors_before_rendering() {
    let dir = temp_dir("cli_compare_errors");
    assert_usage_error(&compare(&["--suite", "calm,nope"]), &["`nope`", "calm", "top-down"]);
    assert_usage_error(&compare(&["--method", "hiz"]), &["`hiz`", "linear"]);
    assert_usage_error(&compare(&["--width", "0"]), &["0x180"]);
    assert_usage_error(&compare(&["--report", "r.md"]), &["--out-dir"]);

    let json = dir.join("mine.json");
    std::fs::write(&json, b"user data").unwrap();
    assert_usage_error(&compare(&["--suite", "calm", "--json", json.to_str().unwrap()]), &["already exists"]);
    assert_eq!(std::fs::read(&json).unwrap(), b"user data");

    let suite = dir.join("suite.toml");
    std::fs::write(&suite, "[[case]]\nname = \"x\"\n").unwrap();
    assert_usage_error(&compare(&["--suite-file", suite.to_str().unwrap()]), &["suite.toml", "description"]);

    let list = compare(&["--list"]);
    assert!(list.status.success());
    let listed = String::from_utf8_lossy(&list.stdout);
    assert!(["calm", "gentle", "top-down", "low-sun"].iter().all(|c| listed.contains(c)), "{listed}");
}
