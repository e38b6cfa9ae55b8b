//! `water-ssr compare` end to end on two small cases, every method: each case and method is
//! held to the hit IoU, false-hit and missed-hit rates and the FLIP over hit pixels it reaches
//! (plus a stated margin); every miss is explained; Hi-Z fetches a quarter of the linear
//! march's depth texels or fewer. Plus the exit-2 errors, which fail before any rendering.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_water-ssr"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `water-ssr compare ARGS`, failing on any warning or error wgpu, naga or water-ssr
/// logs (with `RUST_LOG=warn` set on the child).
fn compare(args: &[&str]) -> Output {
    water_ssr_test_support::child::run_clean(&format!("compare {}", args.join(" ")), bin().arg("compare").args(args))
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

/// Figures measured at 256x144 on lavapipe (llvmpipe, LLVM 15) by this test's run, on the
/// projected water mesh: `(case, method, IoU, false-hit rate, missed-hit rate, FLIP over hit
/// pixels)`. From above every reflected ray comes toward the eye, and Hi-Z walks those at its
/// finest level, which the DDA's row on `top-down` is close to. (`hiz+half` runs too; its cost is judged by the mirror test and in
/// `docs/quality.md`.) On flat water the planar probe alone is the exact mirror, and
/// `hiz+planar` shows it; from above it is the peers' offset lookup, wrong wherever the waves
/// tilt the rays. Since the fallback answers only what the screen cannot (docs/method.md, "The
/// planar fallback"), `top-down`'s `hiz+planar` row at this size fell from (0.932, 0.047,
/// 0.046, 0.201): the hull's side is a pixel wide or less here, the camera holds it, and the
/// trace's own misses of it are left unfilled. Since the probe answers only where its texels
/// are wholly covered, it fell again from (0.879, 0.046, 0.100, 0.280), trading the false
/// hits of its outline for misses: little here is wholly covered. At 640x360 the issue's
/// bounds hold (below).
const MEASURED: [(&str, &str, f64, f64, f64, f64); 12] = [
    ("calm", "linear", 0.919, 0.072, 0.032, 0.186),
    ("calm", "linear+validation", 0.918, 0.032, 0.059, 0.168),
    ("calm", "dda", 0.953, 0.008, 0.043, 0.099),
    ("calm", "hiz", 0.958, 0.003, 0.041, 0.094),
    ("top-down", "linear", 0.705, 0.455, 0.162, 0.506),
    ("top-down", "linear+validation", 0.282, 0.220, 0.703, 0.462),
    ("top-down", "dda", 0.612, 0.006, 0.386, 0.362),
    ("top-down", "hiz", 0.623, 0.006, 0.375, 0.352),
    ("calm", "hiz+planar", 1.000, 0.000, 0.000, 0.005),
    ("calm", "planar", 1.000, 0.000, 0.000, 0.005),
    ("top-down", "hiz+planar", 0.827, 0.005, 0.170, 0.294),
    ("top-down", "planar", 0.249, 0.940, 0.351, 0.554),
];
/// Margin on every figure: the test images are small, and lavapipe's rasterisation moves a
/// few silhouette pixels between LLVM versions; 0.02 is about 2% of the hit pixels.
const MARGIN: f64 = 0.02;

/// `compare`'s rows for `hiz` and `hiz+planar` on `case` at the size, 640x360 (JSON
/// written under `dir`).
fn hiz_with_and_without_planar(dir: &Path, case: &str) -> (Value, Value) {
    let json = dir.join(format!("{case}-640.json"));
    let args = ["--suite", case, "--method", "hiz,hiz+planar", "--width", "640", "--height", "360", "--json"];
    let out = compare(&[&args[..], &[json.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows: Vec<Value> = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!((&rows[0]["method"], &rows[1]["method"]), (&Value::from("hiz"), &Value::from("hiz+planar")));
    (rows[0].clone(), rows[1].clone())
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
    assert!(stderr.contains("[1/14] calm") && stderr.contains("[14/14] top-down"), "a progress line per case and method: {stderr}");
    assert!(stdout.contains("| case | method | hit IoU |") && stdout.contains("| top-down | hiz |"), "the table: {stdout}");

    let rows: Vec<Value> = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(rows.len(), 14, "one object per case and method");
    for row in &rows {
        let fractions = [
            "iou",
            "false_hit_rate",
            "missed_hit_rate",
            "avoidable_miss_rate",
            "unavoidable_miss_rate",
            "unsampled_miss_rate",
            "flip_mean",
            "flip_hits",
        ];
        for key in fractions {
            let v = number(row, key);
            assert!((0.0..=1.0).contains(&v), "{key} is a fraction: {row}");
        }
        for key in ["psnr", "reference_ms", "gpu_ms", "fetches_mean", "fetches_p99"] {
            let v = number(row, key);
            assert!(v.is_finite() && v >= 0.0, "{key} = {v}");
        }
        let explained = number(row, "avoidable_miss_rate") + number(row, "unavoidable_miss_rate");
        assert!(explained + 1e-9 >= number(row, "missed_hit_rate"), "every miss is explained: {row}");
        assert!(number(row, "unsampled_miss_rate") <= number(row, "unavoidable_miss_rate"), "unsampled is part of unavoidable: {row}");
        assert!(number(row, "truth_hits") > 100.0, "the boat must be reflected in the case: {row}");
        assert!(number(row, "water_iou") >= 0.99, "the reference and the GPU must agree on the water: {row}");
        let name = format!("{}-{}.png", row["case"].as_str().unwrap(), row["method"].as_str().unwrap());
        let map = image::open(maps.join(&name)).unwrap_or_else(|e| panic!("heat map {name}: {e}"));
        assert_eq!((map.width(), map.height()), (512, 288), "2 x 2 panels");
    }
    let row = |case: &str, method: &str| {
        rows.iter().find(|r| r["case"] == case && r["method"] == method).unwrap_or_else(|| panic!("no row {case}/{method}"))
    };
    let mut failures = Vec::new();
    for (case, method, iou, false_rate, missed, flip) in MEASURED {
        let r = row(case, method);
        let got = [number(r, "iou"), number(r, "false_hit_rate"), number(r, "missed_hit_rate"), number(r, "flip_hits")];
        eprintln!("(\"{case}\", \"{method}\", {:.3}, {:.3}, {:.3}, {:.3}),", got[0], got[1], got[2], got[3]);
        let checks = [
            (got[0] >= iou - MARGIN, format!("IoU {:.3} < {iou:.3} - {MARGIN}", got[0])),
            (got[1] <= false_rate + MARGIN, format!("false-hit rate {:.3} > {false_rate:.3} + {MARGIN}", got[1])),
            (got[2] <= missed + MARGIN, format!("missed-hit rate {:.3} > {missed:.3} + {MARGIN}", got[2])),
            (got[3] <= flip + MARGIN, format!("FLIP over hit pixels {:.3} > {flip:.3} + {MARGIN}", got[3])),
        ];
        failures.extend(checks.into_iter().filter(|(ok, _)| !ok).map(|(_, why)| format!("{case}/{method}: {why}")));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The seed's Fig. 7: from above, the linear march's false hits; validation removes them.
    let seed_false = number(row("top-down", "linear"), "false_hit_rate");
    assert!(seed_false >= 0.455 - MARGIN, "the seed's top-down false hits must show: {seed_false:.3}");
    // From above, the hull's outside is hidden from the camera: the planar fallback fills
    // those misses (the rims of the heat map). Judged at the size, 640x360, where the
    // hull's side owns pixels, beside Hi-Z alone. Measured: Hi-Z alone misses 14.9% with 0.2%
    // false; with the fallback 1.8% and 0.19%, 213 of 239 unavoidable misses filled, none made
    // wrong (docs/method.md; 180 before the probe's faces seen from behind were its own). The
    // probe is cut at the lowest the water reaches: cut at the plane, two contact pixels were
    // placed 0.2 m off and the false hits were 0.32%.
    let (alone, filled) = &hiz_with_and_without_planar(&dir, "top-down");
    let missed = number(filled, "missed_hit_rate");
    let (false_alone, false_filled) = (number(alone, "false_hit_rate"), number(filled, "false_hit_rate"));
    eprintln!("top-down 640x360 hiz+planar: missed {missed:.3}, false {false_filled:.3} (hiz {false_alone:.3}), {}", filled["fallback"]);
    assert!(missed <= 0.05, "top-down with the planar fallback misses {missed:.3} of the true hits (the issue's bound: 0.05)");
    // The issue asks for no more false hits than Hi-Z alone; one pixel of its hits is allowed
    // for rasterisation moving a silhouette pixel (measured: 0.0019 of 1.6k hits against
    // 0.0022 of 1.4k, three pixels each).
    let pixel = 1.0 / number(filled, "gpu_hits");
    assert!(false_filled <= false_alone + pixel, "top-down with the planar fallback: false hits {false_filled:.4}, hiz {false_alone:.4}");
    let effect = &filled["fallback"];
    let (unavoidable, fills, wrong) = (number(effect, "unavoidable_misses"), number(effect, "filled"), number(effect, "made_wrong"));
    assert!(unavoidable > 50.0 && fills >= 0.85 * unavoidable, "top-down: {fills} of {unavoidable} unavoidable misses filled");
    assert!(wrong <= 0.05 * fills, "top-down: {wrong} pixels made wrong for {fills} filled");
    assert!(row("top-down", "hiz").get("fallback").is_none(), "no fallback figures without a fallback");
    // The boat cut by the frame's left edge: the probe fills what is off screen without a
    // false hit more than Hi-Z alone. Measured: 20 wrong hits of 7.8k with the fallback
    // (0.258%) against 20 of 7.5k (0.266%); before the probe drew the boat's sharp edges, 23
    // (0.296%): three rays through a face seen edge-on from the mirrored eye (docs/method.md).
    let (alone, filled) = &hiz_with_and_without_planar(&dir, "partly-off-screen");
    let (false_alone, false_filled) = (number(alone, "false_hit_rate"), number(filled, "false_hit_rate"));
    let missed = number(filled, "missed_hit_rate");
    eprintln!("partly-off-screen 640x360 hiz+planar: missed {missed:.4}, false {false_filled:.5} (hiz {false_alone:.5})");
    assert!(false_filled <= false_alone, "partly-off-screen with the planar fallback: false hits {false_filled:.5}, hiz {false_alone:.5}");
    assert!(missed <= 0.05, "partly-off-screen with the planar fallback misses {missed:.3} of the true hits (the issue's bound: 0.05)");
    // Hi-Z's fetches against the seed's march, at the seed's defaults.
    let (hiz, linear) = (row("calm", "hiz"), row("calm", "linear"));
    let ratio = |key: &str| number(hiz, key) / number(linear, key);
    eprintln!("hiz/linear fetches: mean {:.3}, p99 {:.3}", ratio("fetches_mean"), ratio("fetches_p99"));
    // The issue asks for at most 0.25x (mean) and 0.5x (p99); measured here 0.022x and 0.18x,
    // held to 0.10x and 0.20x.
    assert!(ratio("fetches_mean") <= 0.10 && ratio("fetches_p99") <= 0.20, "Hi-Z must fetch far less than the linear march");

    // The exact hit test removes the false hits beside thin and edge-on surfaces: without it
    // (measured at this size) calm 0.025 and top-down 0.089, with it 0.006 and 0.025.
    let no_exact = dir.join("no-exact.json");
    let args = ["--suite", "calm,top-down", "--method", "hiz", "--width", "256", "--height", "144", "--no-exact", "--json"];
    let out = compare(&[&args[..], &[no_exact.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows_off: Vec<Value> = serde_json::from_slice(&std::fs::read(&no_exact).unwrap()).unwrap();
    for (case, least_gain) in [("calm", 0.01), ("top-down", 0.04)] {
        let off = rows_off.iter().find(|r| r["case"] == case).unwrap_or_else(|| panic!("no --no-exact row {case}"));
        let (with, without) = (number(row(case, "hiz"), "false_hit_rate"), number(off, "false_hit_rate"));
        eprintln!("{case}: false-hit rate {with:.3} with the exact test, {without:.3} without");
        assert!(with + least_gain <= without, "{case}: the exact test must remove false hits: {with:.3} with, {without:.3} without");
    }

    // Hits seen from the water point, not from the camera (docs/method.md): measured at this
    // size on calm, FLIP over hit pixels 0.100 with, 0.140 without.
    let camera_colour = dir.join("no-reshade.json");
    let args = ["--suite", "calm", "--method", "hiz", "--width", "256", "--height", "144", "--no-reshade", "--json"];
    let out = compare(&[&args[..], &[camera_colour.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows_off: Vec<Value> = serde_json::from_slice(&std::fs::read(&camera_colour).unwrap()).unwrap();
    let (with, without) = (number(row("calm", "hiz"), "flip_hits"), number(&rows_off[0], "flip_hits"));
    eprintln!("calm: FLIP over hit pixels {with:.3} seen from the water, {without:.3} in the camera's colour");
    assert!(with + 0.03 <= without, "seeing hits from the water must lower the error: {with:.3} with, {without:.3} without");
}

#[test]
fn bad_requests_are_usage_errors_before_rendering() {
    let dir = temp_dir("cli_compare_errors");
    assert_usage_error(&compare(&["--suite", "calm,nope"]), &["`nope`", "calm", "top-down"]);
    assert_usage_error(&compare(&["--method", "ray"]), &["`ray`", "linear", "hiz"]);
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
