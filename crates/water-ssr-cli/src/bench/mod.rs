//! `water-ssr bench`: frame and per-pass GPU times of every method and resolution, with
//! the depth fetches per water pixel and each trace's cost against the seed's march, as a
//! table and as JSON, and optionally a Chrome trace and a plot ([`output`]). The
//! configurations at one size take turns frame by frame, so that they are compared at the
//! same machine speed.

mod output;

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use serde::Serialize;
use water_ssr::{
    Fallback, FrameInput, FramePass, GpuContext, Offscreen, Renderer, RendererConfig, SsrSettings, TraceMethod, TraceResolution,
    OFFSCREEN_FORMAT,
};

use crate::args::{CameraArgs, SsrArgs};
use crate::output::{check_writable, write_file};
use crate::scene_args::{ResolvedScene, SceneArgs};
use crate::UsageError;

/// Options of `water-ssr bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Image width in pixels (with --height; ignored with --resolutions).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Several sizes, `WxH` separated by commas, e.g. 640x360,1280x720,1920x1080.
    #[arg(long, value_name = "WxH[,WxH...]")]
    pub resolutions: Option<String>,
    /// Methods to time, each at its defaults: `all`, or names separated by commas (linear,
    /// dda, hiz).
    #[arg(long, default_value = "all", value_name = "all|linear|dda|hiz")]
    pub method: String,
    /// Trace resolutions to time: full, half (one ray per 2x2 pixels, upsampled) or all.
    #[arg(long, default_value = "full", value_name = "full|half|all")]
    pub trace_res: String,
    /// Fallbacks to time where the trace has no answer: none (the sky), planar (the planar
    /// probe and its lookup) or all.
    #[arg(long, default_value = "none", value_name = "none|planar|all")]
    pub fallback: String,
    /// Timed frames per configuration (method, trace resolution, fallback) and size; the
    /// configurations at one size take turns frame by frame. The waves move 1/60 s a frame.
    #[arg(long, default_value_t = 60)]
    pub frames: u32,
    /// Frames rendered first and not timed (shader compilation, caches).
    #[arg(long, default_value_t = 5)]
    pub warmup: u32,
    /// Write the results here as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
    /// Write every timed frame and pass here as a Chrome trace (chrome://tracing, Perfetto).
    #[arg(long, value_name = "FILE.json")]
    pub trace: Option<PathBuf>,
    /// Draw median frame time against resolution, one line per method, as PNG or SVG (by the
    /// file's extension).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Overwrite --json, --trace and --plot files that exist.
    #[arg(long)]
    pub force: bool,
    /// Let another program pace the frames: before each round of frames (one frame of every
    /// configuration, warm-up included) read one line from standard input, and after each
    /// frame print one JSON line on standard output. `scripts/ab-bench.py` runs two builds
    /// this way, frame by frame against each other, so that the machine's drift falls on
    /// both alike.
    #[arg(long)]
    pub lockstep: bool,
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub camera: CameraArgs,
}

/// Summary statistics of a series of times, milliseconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// Arithmetic mean.
    pub mean: f64,
    /// Middle value (mean of the two middle values for an even count).
    pub median: f64,
    /// Centre of the most populated of 20 equal buckets between min and max.
    pub mode: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Population standard deviation.
    pub stddev: f64,
}

impl Stats {
    /// The statistics of `values` (at least one).
    pub fn of(values: &[f64]) -> Self {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let median = if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) };
        let p99 = v[((0.99 * n as f64).ceil() as usize).clamp(1, n) - 1];
        let (min, max) = (v[0], v[n - 1]);
        let stddev = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        const BUCKETS: usize = 20;
        let width = (max - min) / BUCKETS as f64;
        let mut counts = [0usize; BUCKETS];
        for x in &v {
            let i = if width > 0.0 { (((x - min) / width) as usize).min(BUCKETS - 1) } else { 0 };
            counts[i] += 1;
        }
        let best = (0..BUCKETS).max_by_key(|&i| (counts[i], std::cmp::Reverse(i))).unwrap_or(0);
        let mode = min + (best as f64 + 0.5) * width;
        Self { mean, median, mode, p99, min, max, stddev }
    }
}

/// One method at one size.
#[derive(Debug, Serialize)]
pub struct Run {
    /// Tracing method.
    pub method: &'static str,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Trace resolution: `full` or `half`.
    pub trace_res: &'static str,
    /// Fallback where the trace has no answer: `none` or `planar`.
    pub fallback: &'static str,
    /// Whether this run used the default settings (the default method, no SSR flags).
    pub default: bool,
    /// Whole frame: from the first pass's start to the last one's end (GPU timestamps), or
    /// submit-to-finish wall time.
    pub frame: Stats,
    /// Each pass, by name (empty without timestamps).
    pub passes: BTreeMap<&'static str, Stats>,
    /// Per frame, the frame less the sum of its passes: the time between and around the
    /// timed passes (`None` without timestamps). On lavapipe mostly one gap before the
    /// first compute pass, most likely render work its passes' end timestamps did not cover
    /// (`docs/performance.md`, "What the per-pass times leave out").
    pub between_passes: Option<Stats>,
    /// Mean depth (or pyramid) fetches per visible water pixel.
    pub fetches_mean: f64,
    /// 99th percentile of the fetches per visible water pixel.
    pub fetches_p99: f64,
    /// Mean trace time over the linear march's at the same size (`None` without a linear
    /// run or without timestamps).
    pub trace_vs_linear: Option<f64>,
    /// Every timed frame's passes, for `--trace`.
    #[serde(skip)]
    pub timeline: Vec<water_ssr::PassTimings>,
}

/// The whole result.
#[derive(Debug, Serialize)]
pub struct Report {
    /// GPU adapter.
    pub adapter: String,
    /// wgpu backend.
    pub backend: String,
    /// Where the times come from: `timestamps` or `wall`.
    pub source: &'static str,
    /// Every method at every size.
    pub runs: Vec<Run>,
}

/// Runs `bench`.
pub fn run(a: BenchArgs) -> anyhow::Result<()> {
    let sizes = parse_sizes(&a)?;
    let methods = parse_methods(&a.method)?;
    let resolutions = parse_trace_res(&a.trace_res)?;
    let fallbacks = parse_fallbacks(&a.fallback)?;
    if a.frames == 0 {
        return Err(UsageError("--frames must be at least 1".into()).into());
    }
    for path in [&a.json, &a.trace, &a.plot].into_iter().flatten() {
        check_writable(path, a.force)?;
    }
    if let Some(path) = &a.plot {
        output::check_plot_path(path).map_err(|e| UsageError(e.to_string()))?;
    }
    let ResolvedScene { scene, camera, ssr } = a.scene.resolve(&a.camera, &no_ssr_flags()?)?;
    // A scene file's [ssr] table is honoured; the default run is the default method with the
    // library's defaults.
    let is_default = ssr == SsrSettings::default();

    let ctx = GpuContext::new_headless().context("cannot start the GPU")?;
    let source = if ctx.has_timestamps() { "timestamps" } else { "wall" };
    eprintln!("adapter: {}", ctx.adapter_name());
    if source == "wall" {
        eprintln!("this adapter has no timestamp queries: frame times are CPU wall time from submit to finish, and no pass times");
    }
    let total = sizes.len() * methods.len() * resolutions.len() * fallbacks.len();
    let progress = indicatif::ProgressBar::new((total as u64) * u64::from(a.warmup + a.frames + 1));
    progress.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames {msg}").expect("a valid template"));
    let mut runs = Vec::with_capacity(total);
    for &size in &sizes {
        let mut configs = Vec::new();
        for &method in &methods {
            for &resolution in &resolutions {
                for &fallback in &fallbacks {
                    let default = is_default
                        && method == TraceMethod::default()
                        && resolution == TraceResolution::default()
                        && fallback == Fallback::default();
                    configs.push(Config { settings: SsrSettings { method, resolution, fallback, ..ssr.clone() }, default });
                }
            }
        }
        progress.set_message(format!("{}x{}: {} configurations, interleaved", size.0, size.1, configs.len()));
        let job = Job { ctx: &ctx, scene: &scene, camera, size, frames: a.frames, warmup: a.warmup, lockstep: a.lockstep };
        runs.extend(time_size(&job, &configs, &progress)?);
    }
    progress.finish_and_clear();
    fill_ratios(&mut runs);
    println!("{}", table(&runs));
    let report = Report { adapter: ctx.adapter_name(), backend: format!("{:?}", ctx.adapter.get_info().backend), source, runs };
    if let Some(path) = &a.json {
        let json = serde_json::to_string_pretty(&report).context("JSON encoding failed")?;
        write_file(path, (json + "\n").as_bytes(), a.force)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &a.trace {
        let trace = serde_json::to_string(&output::chrome_trace(&report.runs)).context("JSON encoding failed")?;
        write_file(path, (trace + "\n").as_bytes(), a.force)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &a.plot {
        output::plot(path, &report.runs, &report.adapter).map_err(|e| UsageError(e.to_string()))?;
        eprintln!("wrote {}", path.display());
    }
    if ctx.error_count() > 0 {
        anyhow::bail!("{} wgpu validation error(s) were reported (see log)", ctx.error_count());
    }
    Ok(())
}

/// SSR flags as if none were given: each run takes one method at its defaults. Parsed by
/// clap so that flags added to [`SsrArgs`] later keep their defaults here.
fn no_ssr_flags() -> anyhow::Result<SsrArgs> {
    use clap::FromArgMatches;
    let matches = SsrArgs::augment_args(clap::Command::new("bench")).try_get_matches_from(["bench"])?;
    Ok(SsrArgs::from_arg_matches(&matches)?)
}

/// What the timed runs at one size share.
struct Job<'a> {
    ctx: &'a GpuContext,
    scene: &'a water_ssr::Scene,
    camera: water_ssr::Camera,
    size: (u32, u32),
    frames: u32,
    warmup: u32,
    /// Paced from standard input, each frame reported on standard output ([`BenchArgs::lockstep`]).
    lockstep: bool,
}

/// One configuration to time: its settings, and whether they are the defaults.
struct Config {
    settings: SsrSettings,
    default: bool,
}

impl Config {
    fn describe(&self, size: (u32, u32)) -> String {
        let s = &self.settings;
        format!("{} at {}x{}, {} resolution, fallback {}", s.method.name(), size.0, size.1, s.resolution.name(), s.fallback.name())
    }
}

/// One configuration's renderer and the times it has gathered.
struct Timed {
    renderer: Renderer,
    frames: Vec<f64>,
    passes: BTreeMap<&'static str, Vec<f64>>,
    timeline: Vec<water_ssr::PassTimings>,
}

impl Timed {
    /// Keeps one timed frame: its time and, with timestamps, its passes'.
    fn keep(&mut self, frame_ms: f64, timings: Option<water_ssr::PassTimings>) {
        self.frames.push(frame_ms);
        if let Some(timings) = timings {
            for &(name, ms) in &timings.passes {
                self.passes.entry(name).or_default().push(ms);
            }
            self.timeline.push(timings);
        }
    }
}

/// Renders one frame; its time ([`Run::frame`]) and, with timestamps, its passes'.
fn render_timed(
    ctx: &GpuContext,
    target: &Offscreen,
    renderer: &mut Renderer,
    input: &FrameInput,
) -> anyhow::Result<(f64, Option<water_ssr::PassTimings>)> {
    let start = std::time::Instant::now();
    let timings = target.render(ctx, renderer, input)?;
    let frame_ms = match &timings {
        Some(timings) => timings.span_ms,
        None => {
            ctx.device.poll(wgpu::PollType::wait_indefinitely()).context("waiting for the GPU")?;
            start.elapsed().as_secs_f64() * 1e3
        }
    };
    Ok((frame_ms, timings))
}

/// Times every configuration at one size, taking turns frame by frame. A machine's speed can
/// drift within a run (lavapipe here: by a fifth or more from one minute to the next, see
/// docs/performance.md), and configurations timed one after the other would then be compared
/// across different speeds; taking turns, a drift falls on all of them alike.
fn time_size(job: &Job<'_>, configs: &[Config], progress: &indicatif::ProgressBar) -> anyhow::Result<Vec<Run>> {
    let ctx = job.ctx;
    let config = RendererConfig { size: job.size, output_format: OFFSCREEN_FORMAT, debug_outputs: false };
    let mut timed = Vec::with_capacity(configs.len());
    for c in configs {
        let renderer = Renderer::new(ctx, config, job.scene.clone(), c.settings.clone()).with_context(|| c.describe(job.size))?;
        timed.push(Timed { renderer, frames: Vec::new(), passes: BTreeMap::new(), timeline: Vec::new() });
    }
    let target = Offscreen::new(&ctx.device, job.size)?;
    let rounds = job.warmup + job.frames;
    for i in 0..rounds {
        if job.lockstep {
            wait_for_go(i, rounds)?;
        }
        let input = FrameInput { camera: job.camera, time: i as f32 / 60.0 };
        let warmup = i < job.warmup;
        let mut round = Vec::new();
        for (t, c) in timed.iter_mut().zip(configs) {
            let (frame_ms, timings) = render_timed(ctx, &target, &mut t.renderer, &input).with_context(|| c.describe(job.size))?;
            progress.inc(1);
            if job.lockstep {
                round.push(frame_json(job.size, c, frame_ms, timings.as_ref()));
            }
            if !warmup {
                t.keep(frame_ms, timings);
            }
        }
        if job.lockstep {
            report_round(i, warmup, round)?;
        }
    }
    let mut runs = Vec::with_capacity(configs.len());
    for (t, c) in timed.into_iter().zip(configs) {
        drop(t.renderer);
        let (fetches_mean, fetches_p99) = fetches(job, &c.settings).with_context(|| c.describe(job.size))?;
        progress.inc(1);
        runs.push(Run {
            method: c.settings.method.name(),
            width: job.size.0,
            height: job.size.1,
            trace_res: c.settings.resolution.name(),
            fallback: c.settings.fallback.name(),
            default: c.default,
            frame: Stats::of(&t.frames),
            passes: t.passes.into_iter().map(|(name, v)| (name, Stats::of(&v))).collect(),
            between_passes: between_passes(&t.timeline),
            fetches_mean,
            fetches_p99,
            trace_vs_linear: None,
            timeline: t.timeline,
        });
    }
    Ok(runs)
}

/// Blocks until the pacing program's line for round `i` (of `rounds`) arrives on standard
/// input ([`BenchArgs::lockstep`]).
fn wait_for_go(i: u32, rounds: u32) -> anyhow::Result<()> {
    let mut line = String::new();
    let read = std::io::stdin().read_line(&mut line).context("--lockstep: cannot read standard input")?;
    if read == 0 {
        anyhow::bail!("--lockstep: standard input ended before round {} of {rounds} (one line per round)", i + 1);
    }
    Ok(())
}

/// One frame of one configuration, for [`report_round`]: its configuration, its time as in
/// [`Run::frame`], and its passes (summed by name; empty and `between_passes` null without
/// timestamps).
fn frame_json(size: (u32, u32), c: &Config, frame_ms: f64, timings: Option<&water_ssr::PassTimings>) -> serde_json::Value {
    let s = &c.settings;
    let mut passes = BTreeMap::<&str, f64>::new();
    for &(name, ms) in timings.map_or(&[][..], |t| &t.passes[..]) {
        *passes.entry(name).or_default() += ms;
    }
    serde_json::json!({
        "method": s.method.name(),
        "width": size.0,
        "height": size.1,
        "trace_res": s.resolution.name(),
        "fallback": s.fallback.name(),
        "frame": frame_ms,
        "passes": passes,
        "between_passes": timings.map(water_ssr::PassTimings::between_ms),
    })
}

/// One round (every configuration's frame) as one JSON line on standard output, flushed at
/// once ([`BenchArgs::lockstep`]).
fn report_round(round: u32, warmup: bool, frames: Vec<serde_json::Value>) -> anyhow::Result<()> {
    use std::io::Write;
    let line = serde_json::json!({ "round": round, "warmup": warmup, "frames": frames });
    let mut out = std::io::stdout().lock();
    writeln!(out, "{line}").and_then(|()| out.flush()).context("--lockstep: cannot write standard output")
}

/// Per timed frame, its span less its passes' sum; `None` without timestamps.
fn between_passes(timeline: &[water_ssr::PassTimings]) -> Option<Stats> {
    let between: Vec<f64> = timeline.iter().map(water_ssr::PassTimings::between_ms).collect();
    (!between.is_empty()).then(|| Stats::of(&between))
}

/// Fetches per visible water pixel, from one frame with the trace data read back.
fn fetches(job: &Job<'_>, ssr: &SsrSettings) -> anyhow::Result<(f64, f64)> {
    let config = RendererConfig { size: job.size, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(job.ctx, config, job.scene.clone(), ssr.clone())?;
    let target = Offscreen::new(&job.ctx.device, job.size)?;
    target.render(job.ctx, &mut renderer, &FrameInput { camera: job.camera, time: 0.0 })?;
    let (_, aux) = water_ssr::offscreen::read_debug(job.ctx, &renderer)?.context("the renderer has no debug outputs")?;
    Ok(crate::compare::fetch_stats(&aux))
}

/// Each run's mean trace time over the linear march's at the same size.
fn fill_ratios(runs: &mut [Run]) {
    let trace = |r: &Run| r.passes.get(FramePass::Trace.name()).map(|s| s.mean);
    // The full-resolution linear march is the baseline of every run at its size.
    let linear: Vec<((u32, u32), f64)> = runs
        .iter()
        .filter(|r| r.method == TraceMethod::Linear.name() && r.trace_res == TraceResolution::Full.name())
        .filter_map(|r| Some(((r.width, r.height), trace(r)?)))
        .collect();
    for r in runs.iter_mut() {
        let base = linear.iter().find(|(size, _)| *size == (r.width, r.height)).map(|(_, ms)| *ms);
        r.trace_vs_linear = match (trace(r), base) {
            (Some(ms), Some(base)) if base > 0.0 => Some(ms / base),
            _ => None,
        };
    }
}

/// The runs as a Markdown table: frame statistics, the trace pass, fetches, the ratio.
pub fn table(runs: &[Run]) -> String {
    use std::fmt::Write;
    let mut s = String::from(
        "| method | size | trace res | fallback | frame mean | median | mode | p99 | min | max | stddev | trace mean | trace vs linear | between passes | fetches mean | fetches p99 |\n\
         |---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in runs {
        let f = &r.frame;
        let trace = r.passes.get(FramePass::Trace.name()).map_or("-".to_owned(), |t| format!("{:.3}", t.mean));
        let ratio = r.trace_vs_linear.map_or("-".to_owned(), |x| format!("{x:.2}x"));
        let between = r.between_passes.as_ref().map_or("-".to_owned(), |b| format!("{:.3}", b.mean));
        let _ = writeln!(
            s,
            "| {} | {}x{} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {trace} | {ratio} | {between} | {:.1} | {:.0} |",
            r.method,
            r.width,
            r.height,
            r.trace_res,
            r.fallback,
            f.mean,
            f.median,
            f.mode,
            f.p99,
            f.min,
            f.max,
            f.stddev,
            r.fetches_mean,
            r.fetches_p99
        );
    }
    s += "\nms of GPU time per frame; between passes: the frame less its passes' sum (mean); passes: ";
    if let Some(r) = runs.first() {
        s += &r.passes.keys().copied().collect::<Vec<_>>().join(", ");
    }
    s
}

fn parse_sizes(a: &BenchArgs) -> Result<Vec<(u32, u32)>, UsageError> {
    let Some(spec) = &a.resolutions else {
        if a.width == 0 || a.height == 0 {
            return Err(UsageError(format!("--width/--height {}x{}: both must be at least 1", a.width, a.height)));
        }
        return Ok(vec![(a.width, a.height)]);
    };
    spec.split(',')
        .map(str::trim)
        .map(|item| {
            let parsed = item.split_once('x').and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
            match parsed {
                Some((w, h)) if w > 0 && h > 0 => Ok((w, h)),
                _ => Err(UsageError(format!("--resolutions: `{item}` is not WIDTHxHEIGHT with both at least 1, e.g. 1280x720"))),
            }
        })
        .collect()
}

fn parse_trace_res(spec: &str) -> Result<Vec<TraceResolution>, UsageError> {
    match spec.trim() {
        "all" => Ok(TraceResolution::ALL.to_vec()),
        name => crate::args::parse_resolution(name).map(|r| vec![r]).map_err(|e| UsageError(format!("--trace-res: {e}, all"))),
    }
}

fn parse_fallbacks(spec: &str) -> Result<Vec<Fallback>, UsageError> {
    match spec.trim() {
        "all" => Ok(Fallback::ALL.to_vec()),
        name => crate::args::parse_fallback(name).map(|f| vec![f]).map_err(|e| UsageError(format!("--fallback: {e}, all"))),
    }
}

fn parse_methods(spec: &str) -> Result<Vec<TraceMethod>, UsageError> {
    if spec.trim() == "all" {
        return Ok(TraceMethod::ALL.to_vec());
    }
    spec.split(',')
        .map(str::trim)
        .map(|name| {
            TraceMethod::from_name(name)
                .ok_or_else(|| UsageError(format!("--methods: unknown method `{name}`; known: all, linear, dda, hiz")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_by_hand() {
        let s = Stats::of(&[4.0, 1.0, 2.0, 3.0, 10.0]);
        assert_eq!((s.mean, s.median, s.min, s.max, s.p99), (4.0, 3.0, 1.0, 10.0, 10.0));
        // Population variance of 1, 2, 3, 4, 10 around 4: (9 + 4 + 1 + 0 + 36) / 5 = 10.
        assert!((s.stddev - 10f64.sqrt()).abs() < 1e-12);
        // 20 buckets of 0.45 ms from 1: 1, 2 and 3 fall in buckets 0, 2 and 4; the first of
        // the ties wins.
        assert!((s.mode - 1.225).abs() < 1e-12, "{}", s.mode);
        let even = Stats::of(&[1.0, 2.0, 2.0, 9.0]);
        assert_eq!(even.median, 2.0);
        // Buckets of 0.4 ms from 1: 2.0 twice in bucket 2, centred on 1 + 2.5 x 0.4 = 2.0.
        assert!((even.mode - 2.0).abs() < 1e-12, "{}", even.mode);
        let one = Stats::of(&[5.0]);
        assert_eq!((one.mean, one.median, one.mode, one.p99, one.stddev), (5.0, 5.0, 5.0, 5.0, 0.0));
    }

    #[test]
    fn sizes_and_methods_parse_or_name_the_problem() {
        assert_eq!(parse_methods("all").unwrap(), TraceMethod::ALL.to_vec());
        assert_eq!(parse_methods("hiz, linear").unwrap(), vec![TraceMethod::HiZ, TraceMethod::Linear]);
        assert!(parse_methods("ray").unwrap_err().0.contains("`ray`"));
    }
}
