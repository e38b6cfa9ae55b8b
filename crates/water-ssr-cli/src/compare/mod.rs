//! `water-ssr compare`: each suite case rendered by the GPU (per method, with debug outputs)
//! and by the CPU ray-traced reference, judged pixel by pixel.

mod method;
mod report;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use clap::{Args, FromArgMatches};
use water_ssr::readback::Image;
use water_ssr::{Camera, Fallback, FrameInput, GpuContext, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, OFFSCREEN_FORMAT};
use water_ssr_reference::heatmap::heat_map;
use water_ssr_reference::{compare, fallback_effect, Case, GpuFrame, MetricsConfig, ReferenceImage, Suite};

use crate::args::{CameraArgs, SsrArgs, SsrChoiceArgs, SsrTuningArgs};
use crate::output::{check_writable, write_file, write_png};
use crate::scene_args::SceneArgs;
use crate::UsageError;
pub use method::Method;
use report::{link_dir, markdown, progress_line, table, ReportInfo, Row};

/// Options of `water-ssr compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Cases to run: `all`, or case names separated by commas (`--list` shows them). Each
    /// case sets the waves, the sun, the camera and the time; the boat, the materials and the
    /// sky come from the scene options (--scene, --model); --flat flattens every case.
    #[arg(long, default_value = "all", value_name = "all|NAME[,NAME...]")]
    pub suite: String,
    /// Read the cases from this TOML file instead of the built-in suite (same format as
    /// crates/water-ssr-reference/suite.toml).
    #[arg(long, value_name = "FILE.toml")]
    pub suite_file: Option<PathBuf>,
    /// GPU methods to judge: `all`, or names separated by commas: linear (the seed, no hit
    /// validation), linear+validation, dda, hiz, hiz+half, hiz+planar (Hi-Z with the planar
    /// fallback), planar (the planar probe alone, as the peers read it).
    #[arg(long, default_value = "all", value_name = "all|linear|linear+validation|dda|hiz|hiz+half|hiz+planar|planar")]
    pub method: String,
    /// Image width in pixels.
    #[arg(long, default_value_t = 320)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 180)]
    pub height: u32,
    /// Write the results here as a JSON list, one object per case and method.
    #[arg(long, value_name = "FILE.json")]
    pub json: Option<PathBuf>,
    /// Write one heat-map PNG per case and method (`CASE-METHOD.png`) into this folder,
    /// created if missing.
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Write a Markdown report with the table and the heat maps (needs --out-dir); this is
    /// how docs/quality.md is made.
    #[arg(long, value_name = "FILE.md")]
    pub report: Option<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    /// Print the suite's cases and exit.
    #[arg(long)]
    pub list: bool,
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The tracers' tuning; which tracer, resolution and fallback run is `--method`'s.
    #[command(flatten)]
    pub ssr: SsrTuningArgs,
}

/// Runs `compare`.
pub fn run(a: CompareArgs) -> anyhow::Result<()> {
    let suite = load_suite(a.suite_file.as_deref())?;
    if a.list {
        for case in &suite.cases {
            println!("{:<20} {}", case.name, case.description);
        }
        return Ok(());
    }
    if a.width == 0 || a.height == 0 {
        return Err(water_ssr::SizeError::Zero { width: a.width, height: a.height }.into());
    }
    let cases = suite.select(&a.suite).map_err(|e| UsageError(format!("--suite: {e}")))?;
    let methods = Method::parse_list(&a.method)?;
    if a.report.is_some() && a.out_dir.is_none() {
        return Err(UsageError("--report needs --out-dir for its heat maps".into()).into());
    }
    let ssr = SsrArgs { choice: SsrChoiceArgs::default(), tuning: a.ssr.clone() };
    let resolved = a.scene.resolve(&no_camera_flags()?, &ssr)?;
    let heat_maps = plan_outputs(&a, &cases, &methods)?;

    let ctx = GpuContext::new_headless().context("cannot start the GPU")?;
    eprintln!("adapter: {}", ctx.adapter_name());
    let size = (a.width, a.height);
    let total = cases.len() * methods.len();
    let mut rows = Vec::with_capacity(total);
    // Drawn only on a terminal; the result lines print above it either way.
    let progress = indicatif::ProgressBar::new(total as u64);
    progress.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}").expect("a valid template"));
    for case in &cases {
        let mut scene = case.scene(&resolved.scene).map_err(|e| UsageError(e.to_string()))?;
        if a.scene.flat {
            scene.water = scene.water.flat();
        }
        let camera = case.camera();
        progress.set_message(format!("{}: reference", case.name));
        let start = Instant::now();
        let reference = water_ssr_reference::render(&scene, &camera, case.time, size)
            .with_context(|| format!("case `{}`: the reference render failed", case.name))?;
        let reference_ms = start.elapsed().as_secs_f64() * 1e3;
        for &method in &methods {
            progress.set_message(format!("{}: {}", case.name, method.name()));
            let job = Job { case, scene: &scene, camera, reference: &reference, reference_ms, method };
            let row = judge(&ctx, &job, &resolved.ssr, heat_maps.get(rows.len()).map(PathBuf::as_path), a.force)?;
            progress.suspend(|| eprintln!("{}", progress_line(rows.len() + 1, total, &row)));
            progress.inc(1);
            rows.push(row);
        }
    }
    progress.finish_and_clear();
    println!("{}", table(&rows));
    write_results(&a, &ctx, &rows, &cases, &methods, &resolved.ssr)?;
    if ctx.error_count() > 0 {
        anyhow::bail!("{} wgpu validation error(s) were reported (see log)", ctx.error_count());
    }
    Ok(())
}

fn load_suite(path: Option<&Path>) -> anyhow::Result<Suite> {
    let Some(path) = path else { return Ok(Suite::builtin()) };
    let text = std::fs::read_to_string(path).map_err(|e| UsageError(format!("--suite-file {}: {e}", path.display())))?;
    Ok(Suite::from_toml(&text, &path.display().to_string()).map_err(|e| UsageError(e.to_string()))?)
}

/// Camera flags as if none were given: each case brings its own camera. Parsed by clap so
/// that flags added to [`CameraArgs`] later keep their defaults here.
fn no_camera_flags() -> anyhow::Result<CameraArgs> {
    let matches = CameraArgs::augment_args(clap::Command::new("compare")).try_get_matches_from(["compare"])?;
    Ok(CameraArgs::from_arg_matches(&matches)?)
}

/// Checks every output path before any rendering; returns the heat-map paths, one per
/// case and method in run order (empty without --out-dir).
fn plan_outputs(a: &CompareArgs, cases: &[&Case], methods: &[Method]) -> anyhow::Result<Vec<PathBuf>> {
    for path in [&a.json, &a.report].into_iter().flatten() {
        check_writable(path, a.force)?;
    }
    let Some(dir) = &a.out_dir else { return Ok(Vec::new()) };
    if dir.exists() && !dir.is_dir() {
        return Err(UsageError(format!("--out-dir {} exists and is not a folder", dir.display())).into());
    }
    let paths: Vec<PathBuf> =
        cases.iter().flat_map(|c| methods.iter().map(move |m| dir.join(format!("{}-{}.png", c.name, m.name())))).collect();
    for path in &paths {
        check_writable(path, a.force)?;
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create --out-dir {}", dir.display()))?;
    Ok(paths)
}

/// One case rendered by the reference, to be judged for one method.
struct Job<'a> {
    case: &'a Case,
    scene: &'a Scene,
    camera: Camera,
    reference: &'a ReferenceImage,
    reference_ms: f64,
    method: Method,
}

fn judge(ctx: &GpuContext, job: &Job<'_>, user_ssr: &SsrSettings, heat_map_path: Option<&Path>, force: bool) -> anyhow::Result<Row> {
    let size = (job.reference.width, job.reference.height);
    let frame = FrameInput { camera: job.camera, time: job.case.time };
    let settings = job.method.settings(user_ssr);
    let failed = || format!("case `{}`, method {}: GPU render failed", job.case.name, job.method.name());
    let gpu = render_gpu(ctx, job.scene, settings.clone(), &frame, size).with_context(failed)?;
    let judged = GpuFrame { color: &gpu.color, reflection: &gpu.reflection, aux: &gpu.aux };
    let cmp = compare(job.reference, &judged, &MetricsConfig::default())?;
    // What the fallback changed: the same frame without it, judged pixel by pixel.
    let fallback = if settings.fallback == Fallback::None {
        None
    } else {
        let bare = render_gpu(ctx, job.scene, SsrSettings { fallback: Fallback::None, ..settings }, &frame, size).with_context(failed)?;
        let bare = compare(
            job.reference,
            &GpuFrame { color: &bare.color, reflection: &bare.reflection, aux: &bare.aux },
            &MetricsConfig::default(),
        )?;
        Some(fallback_effect(job.reference, &bare, &cmp))
    };
    if let Some(path) = heat_map_path {
        write_png(path, 2 * size.0, 2 * size.1, &heat_map(job.reference, &gpu.color.data, &cmp), force)?;
    }
    let (fetches_mean, fetches_p99) = fetch_stats(&gpu.aux);
    Ok(Row {
        case: job.case.name.clone(),
        fetches_mean,
        fetches_p99,
        method: job.method.name(),
        width: size.0,
        height: size.1,
        metrics: cmp.metrics,
        fallback,
        reference_ms: job.reference_ms,
        gpu_ms: gpu.ms,
        gpu_ms_source: gpu.ms_source,
        heat_map: heat_map_path.and_then(Path::file_name).map(|f| f.to_string_lossy().into_owned()),
    })
}

/// Mean and 99th percentile of the depth fetches (`aux.b`) over visible water (`aux.r`).
pub(crate) fn fetch_stats(aux: &Image<f32>) -> (f64, f64) {
    let mut fetches: Vec<f64> = aux.data.chunks_exact(4).filter(|p| p[0] > 0.5).map(|p| f64::from(p[2])).collect();
    if fetches.is_empty() {
        return (0.0, 0.0);
    }
    fetches.sort_by(f64::total_cmp);
    let mean = fetches.iter().sum::<f64>() / fetches.len() as f64;
    let p99 = fetches[((fetches.len() - 1) as f64 * 0.99).round() as usize];
    (mean, p99)
}

/// A GPU frame with its debug outputs and its time.
struct GpuResult {
    color: Image<u8>,
    reflection: Image<f32>,
    aux: Image<f32>,
    ms: f64,
    ms_source: &'static str,
}

fn render_gpu(ctx: &GpuContext, scene: &Scene, ssr: SsrSettings, frame: &FrameInput, size: (u32, u32)) -> anyhow::Result<GpuResult> {
    let config = RendererConfig { size, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
    let mut renderer = Renderer::new(ctx, config, scene.clone(), ssr)?;
    let target = Offscreen::new(&ctx.device, size)?;
    let start = Instant::now();
    let timings = target.render(ctx, &mut renderer, frame)?;
    let color = target.read(ctx)?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let (reflection, aux) = water_ssr::offscreen::read_debug(ctx, &renderer)?.context("the renderer has no debug outputs")?;
    let (ms, ms_source) = match timings {
        Some(t) => (t.total_ms(), "timestamps"),
        None => (wall_ms, "wall"),
    };
    Ok(GpuResult { color, reflection, aux, ms, ms_source })
}

fn write_results(
    a: &CompareArgs,
    ctx: &GpuContext,
    rows: &[Row],
    cases: &[&Case],
    methods: &[Method],
    ssr: &SsrSettings,
) -> anyhow::Result<()> {
    if let Some(path) = &a.json {
        let json = serde_json::to_string_pretty(rows).context("JSON encoding failed")?;
        write_file(path, (json + "\n").as_bytes(), a.force)?;
        eprintln!("wrote {}", path.display());
    }
    if let (Some(path), Some(dir)) = (&a.report, &a.out_dir) {
        let info = ReportInfo {
            adapter: ctx.adapter_name(),
            invocation: std::iter::once("water-ssr".to_string()).chain(std::env::args().skip(1)).collect::<Vec<_>>().join(" "),
            cases: cases.iter().map(|c| (c.name.as_str(), c.description.as_str())).collect(),
            methods: methods.iter().map(|m| (m.name(), m.description())).collect(),
            ssr: format!("{ssr:?}"),
            config: MetricsConfig::default(),
            image_dir: link_dir(path, dir),
        };
        write_file(path, markdown(rows, &info).as_bytes(), a.force)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(dir) = &a.out_dir {
        eprintln!("heat maps in {}", dir.display());
    }
    Ok(())
}
