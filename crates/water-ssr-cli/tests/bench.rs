//! `water-ssr bench` end to end, small: every field of the JSON exists, is finite and is
//! positive (or, for a pass, not negative), the passes fit inside the frame they are part
//! of and with the time between them add up to it, and the trace ratios are against the
//! linear march of the same run.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

fn bench(args: &[&str]) -> std::process::Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_water-ssr"));
    water_ssr_test_support::child::run_clean(&format!("bench {}", args.join(" ")), cmd.arg("bench").args(args))
}

fn stats_ok(what: &str, s: &Value, positive: bool) {
    for key in ["mean", "median", "mode", "p99", "min", "max", "stddev"] {
        let v = s[key].as_f64().unwrap_or_else(|| panic!("{what}: `{key}` missing in {s}"));
        assert!(v.is_finite() && v >= 0.0, "{what}: {key} = {v}");
        if positive && key != "stddev" {
            assert!(v > 0.0, "{what}: {key} = {v} must be positive");
        }
    }
    let (min, max) = (s["min"].as_f64().unwrap(), s["max"].as_f64().unwrap());
    for key in ["mean", "median", "mode", "p99"] {
        let v = s[key].as_f64().unwrap();
        assert!(min <= v + 1e-9 && v <= max + 1e-9, "{what}: {key} {v} outside [{min}, {max}]");
    }
}

#[test]
fn bench_smoke_every_method_and_trace_resolution_at_160x90() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_bench");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (json, trace, plot) = (dir.join("bench.json"), dir.join("trace.json"), dir.join("plot.svg"));
    let files = [json.to_str().unwrap(), trace.to_str().unwrap(), plot.to_str().unwrap()];
    #[rustfmt::skip]
    let args = [
        "--frames", "3", "--warmup", "1", "--width", "160", "--height", "90", "--method", "all", "--trace-res", "all",
        "--json", files[0], "--trace", files[1], "--plot", files[2],
    ];
    let out = bench(&args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("| hiz | 160x90 | half |") && stdout.contains("| linear | 160x90 | full |"), "the table: {stdout}");

    let report: Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("hiz (half)") && svg.contains("megapixels"), "the plot names its lines and axes");
    let chrome: Value = serde_json::from_slice(&std::fs::read(&trace).unwrap()).unwrap();
    let events = chrome["traceEvents"].as_array().unwrap();
    let frames = events.iter().filter(|e| e["name"] == "frame").count();
    assert!(report["adapter"].as_str().is_some_and(|s| !s.is_empty()) && report["backend"].is_string(), "{report}");
    let runs = report["runs"].as_array().unwrap();
    let methods: Vec<(&str, &str)> = runs.iter().map(|r| (r["method"].as_str().unwrap(), r["trace_res"].as_str().unwrap())).collect();
    assert_eq!(methods, [("linear", "full"), ("linear", "half"), ("dda", "full"), ("dda", "half"), ("hiz", "full"), ("hiz", "half")]);
    let timestamps = report["source"] == "timestamps";
    if timestamps {
        assert_eq!(frames, 6 * 3, "the trace holds every timed frame of the six runs");
        let traces = events.iter().filter(|e| e["name"] == "trace").count();
        assert_eq!(traces, 6 * 3, "and each frame's trace pass");
        assert!(events.iter().filter(|e| e["ph"] == "X").all(|e| e["dur"].as_f64().is_some_and(|d| d >= 0.0)), "durations");
    }
    for r in runs {
        let (m, res) = (r["method"].as_str().unwrap(), r["trace_res"].as_str().unwrap());
        assert_eq!((r["width"].as_u64(), r["height"].as_u64()), (Some(160), Some(90)));
        assert_eq!(r["default"].as_bool(), Some(m == "hiz" && res == "full"), "the default run is Hi-Z's at full resolution: {r}");
        stats_ok(&format!("{m} frame"), &r["frame"], true);
        for key in ["fetches_mean", "fetches_p99"] {
            let v = r[key].as_f64().unwrap();
            assert!(v.is_finite() && v > 0.0, "{m}: {key} = {v}");
        }
        if !timestamps {
            continue;
        }
        let passes = r["passes"].as_object().unwrap();
        assert!(passes.keys().any(|k| k.contains("trace")), "a trace pass: {passes:?}");
        let mut sum = 0.0;
        for (name, s) in passes {
            // The pyramid pass is empty unless the method is Hi-Z, and the upsample and the
            // retrace unless the trace is at half resolution: they may take no time.
            // The probe only clears its targets without the planar fallback.
            let may_be_empty = name == "pyramid" || name == "probe" || ((name == "upsample" || name == "retrace") && res == "full");
            stats_ok(&format!("{m} {res} {name}"), s, !may_be_empty);
            sum += s["mean"].as_f64().unwrap();
        }
        let frame = r["frame"]["mean"].as_f64().unwrap();
        assert!(sum <= frame * (1.0 + 1e-9), "{m}: the passes ({sum:.3} ms) add up to more than the frame ({frame:.3} ms)");
        // Per frame the frame less its passes: never negative (a pass outside its frame's span,
        // or passes overlapping, would make it so), and over the same frames as the passes and
        // the frame (its mean with theirs makes the frame's).
        let between = &r["between_passes"];
        let (b_min, b_mean) = (between["min"].as_f64().unwrap(), between["mean"].as_f64().unwrap());
        assert!(b_min >= -1e-9 * frame, "{m} {res}: between passes min {b_min}");
        assert!((sum + b_mean - frame).abs() <= 1e-6 * frame, "{m} {res}: passes {sum} + between {b_mean} != frame {frame}");
        let ratio = r["trace_vs_linear"].as_f64().unwrap();
        assert!(ratio.is_finite() && ratio > 0.0, "{m}: trace_vs_linear {ratio}");
        if m == "linear" && res == "full" {
            assert!((ratio - 1.0).abs() < 1e-12, "linear against itself: {ratio}");
        }
    }
}

/// `--fallback all` times Hi-Z without and with the planar fallback; the probe is a pass of
/// its own in the JSON, and does work only with the fallback.
#[test]
fn bench_times_the_planar_probe_pass() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_bench_planar");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("bench.json");
    #[rustfmt::skip]
    let args = [
        "--frames", "2", "--warmup", "1", "--width", "160", "--height", "90", "--method", "hiz", "--fallback", "all",
        "--json", json.to_str().unwrap(),
    ];
    let out = bench(&args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("| hiz | 160x90 | full | none |") && stdout.contains("| hiz | 160x90 | full | planar |"), "{stdout}");
    let report: Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let runs = report["runs"].as_array().unwrap();
    let fallbacks: Vec<&str> = runs.iter().map(|r| r["fallback"].as_str().unwrap()).collect();
    assert_eq!(fallbacks, ["none", "planar"]);
    assert_eq!(runs.iter().map(|r| r["default"].as_bool().unwrap()).collect::<Vec<_>>(), [true, false], "the default is no fallback");
    if report["source"] == "timestamps" {
        let probe = &runs[1]["passes"]["probe"];
        stats_ok("hiz planar probe", probe, true);
        assert!(runs[0]["passes"]["probe"].is_object(), "the probe pass is listed without the fallback too");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_water-ssr")).args(["bench", "--fallback", "mirror"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--fallback") && stderr.contains("`mirror`") && stderr.contains("planar"), "{stderr}");
}

/// `--lockstep`: one line on stdin lets one round render, and each round is one JSON line on
/// stdout naming every configuration's frame and passes; stdin ending early is an error that
/// says so.
#[test]
fn lockstep_renders_a_round_per_line_and_reports_each() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_bench_lockstep");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let lines = |n: usize| {
        let path = dir.join(format!("go{n}.txt"));
        std::fs::write(&path, "go\n".repeat(n)).unwrap();
        std::fs::File::open(path).unwrap()
    };
    #[rustfmt::skip]
    let args = ["bench", "--lockstep", "--frames", "2", "--warmup", "1", "--width", "160", "--height", "90", "--method", "hiz,dda"];
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_water-ssr"));
    let out = water_ssr_test_support::child::run_clean("bench --lockstep", cmd.args(args).stdin(lines(3)));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rounds: Vec<Value> = stdout.lines().filter(|l| l.starts_with('{')).map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(rounds.len(), 3, "one line per round, warm-up included: {stdout}");
    for (i, round) in rounds.iter().enumerate() {
        assert_eq!(round["round"].as_u64(), Some(i as u64), "{round}");
        assert_eq!(round["warmup"].as_bool(), Some(i == 0), "{round}");
        let frames = round["frames"].as_array().unwrap();
        let methods: Vec<&str> = frames.iter().map(|f| f["method"].as_str().unwrap()).collect();
        assert_eq!(methods, ["hiz", "dda"], "every configuration, in --method's order: {round}");
        for f in frames {
            let frame = f["frame"].as_f64().unwrap();
            assert!(frame.is_finite() && frame > 0.0, "{f}");
            assert_eq!((f["width"].as_u64(), f["trace_res"].as_str(), f["fallback"].as_str()), (Some(160), Some("full"), Some("none")));
            let sum: f64 = f["passes"].as_object().unwrap().values().map(|v| v.as_f64().unwrap()).sum();
            match f["between_passes"].as_f64() {
                Some(between) => assert!((sum + between - frame).abs() <= 1e-6 * frame, "passes and between make the frame: {f}"),
                None => assert_eq!(sum, 0.0, "no pass times without timestamps: {f}"),
            }
        }
    }
    assert!(stdout.contains("| hiz | 160x90 | full |"), "the table still follows: {stdout}");

    let mut cmd = Command::new(env!("CARGO_BIN_EXE_water-ssr"));
    let out = cmd.args(args).stdin(lines(2)).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "two lines for three rounds: {stderr}");
    assert!(stderr.contains("--lockstep") && stderr.contains("round 3 of 3"), "{stderr}");
}

#[test]
fn bad_sizes_methods_trace_resolutions_and_plot_paths_are_usage_errors() {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_water-ssr"));
    let out = cmd.args(["bench", "--resolutions", "640x360,12x"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--resolutions") && stderr.contains("`12x`"), "{stderr}");
    let out = Command::new(env!("CARGO_BIN_EXE_water-ssr")).args(["bench", "--method", "ray"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("`ray`"));
    // Refused before anything is rendered, naming the option and what it accepts.
    let out = Command::new(env!("CARGO_BIN_EXE_water-ssr")).args(["bench", "--trace-res", "quarter"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--trace-res") && stderr.contains("`quarter`") && stderr.contains("half"), "{stderr}");
    let gif = std::env::temp_dir().join("water-ssr-bench-plot-refused.gif");
    let out = Command::new(env!("CARGO_BIN_EXE_water-ssr")).args(["bench", "--plot"]).arg(&gif).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--plot") && stderr.contains(".png") && stderr.contains(".svg") && !stderr.contains("adapter:"),
        "refused before the GPU starts: {stderr}"
    );
    assert!(!gif.exists(), "nothing written");
}
