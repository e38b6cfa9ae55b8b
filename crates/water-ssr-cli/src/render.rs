//! `water-ssr render`: the scene to a PNG, headless, with per-pass GPU times per frame.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use water_ssr::passes::debug_view::{DebugView, DebugViewFrame, DebugViewPass};
use water_ssr::{FrameInput, GpuContext, Offscreen, Renderer, RendererConfig, OFFSCREEN_FORMAT};

use crate::args::{CameraArgs, SsrArgs};
use crate::output::{check_writable, write_png};
use crate::scene_args::{ResolvedScene, SceneArgs};
use crate::UsageError;

/// Options of `water-ssr render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Image width in pixels.
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// PNG file to write (refused if it exists, unless --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite --out if it exists.
    #[arg(long)]
    pub force: bool,
    /// Animation time of the (first) frame, seconds.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub time: f32,
    /// Frames to render, 1/60 s apart; GPU times are printed per frame, the mean at the end.
    /// The last frame is written.
    #[arg(long, default_value_t = 1)]
    pub frames: u32,
    /// Write this debug view instead of the final image: final, reflection, hit-mask,
    /// coverage, fetch-heat, hit-distance, depth, normals or pyramid.
    #[arg(long, default_value = "final", value_parser = crate::view::parse_debug_view, value_name = "VIEW")]
    pub view: DebugView,
    /// The level that `--view pyramid` shows (0 = full size; clamped to the pyramid's levels).
    #[arg(long, default_value_t = 0)]
    pub pyramid_level: u32,
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub camera: CameraArgs,
    #[command(flatten)]
    pub ssr: SsrArgs,
}

/// Runs `render`.
pub fn run(a: RenderArgs) -> anyhow::Result<()> {
    if a.width == 0 || a.height == 0 {
        return Err(water_ssr::SizeError::Zero { width: a.width, height: a.height }.into());
    }
    if a.frames == 0 {
        return Err(UsageError("--frames must be at least 1".into()).into());
    }
    if !a.time.is_finite() {
        return Err(UsageError(format!("--time {} is not a finite number of seconds", a.time)).into());
    }
    check_writable(&a.out, a.force)?;
    let ResolvedScene { scene, camera, ssr } = a.scene.resolve(&a.camera, &a.ssr)?;

    let ctx = GpuContext::new_headless().context("cannot start the GPU")?;
    eprintln!("adapter: {}", ctx.adapter_name());
    let size = (a.width, a.height);
    let config = RendererConfig { size, output_format: OFFSCREEN_FORMAT, debug_outputs: a.view.needs_debug_outputs() };
    let mut renderer = Renderer::new(&ctx, config, scene, ssr)?;
    let target = Offscreen::new(&ctx.device, size)?;

    let mut totals: Vec<Vec<f64>> = Vec::new();
    // Drawn only on a terminal, and only for a run long enough to wait for.
    let progress = if a.frames > 1 { indicatif::ProgressBar::new(u64::from(a.frames)) } else { indicatif::ProgressBar::hidden() };
    progress.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames").expect("a valid template"));
    for i in 0..a.frames {
        let frame = FrameInput { camera, time: a.time + i as f32 / 60.0 };
        let start = std::time::Instant::now();
        match target.render(&ctx, &mut renderer, &frame)? {
            Some(t) => {
                let parts: Vec<String> = t.passes.iter().map(|(n, ms)| format!("{n} {ms:.3}")).collect();
                progress.suspend(|| println!("frame {:>4}/{}: {} | total {:.3} ms", i + 1, a.frames, parts.join(" "), t.total_ms()));
                totals.push(t.passes.iter().map(|p| p.1).chain([t.total_ms()]).collect());
            }
            None => {
                if i == 0 {
                    eprintln!("this adapter has no timestamp queries: frame times are CPU wall time from submit to finish, no pass times");
                }
                ctx.device.poll(wgpu::PollType::wait_indefinitely()).context("waiting for the GPU")?;
                let wall = start.elapsed().as_secs_f64() * 1e3;
                progress.suspend(|| println!("frame {:>4}/{}: wall {wall:.3} ms", i + 1, a.frames));
            }
        }
        progress.inc(1);
    }
    progress.finish_and_clear();
    if !totals.is_empty() {
        print_summary(&totals);
    }
    let image = if a.view == DebugView::Final {
        target.read(&ctx)?
    } else {
        let last = FrameInput { camera, time: a.time + (a.frames - 1) as f32 / 60.0 };
        debug_view(&ctx, &renderer, &target, &last, a.view, a.pyramid_level)?
    };
    write_png(&a.out, image.width, image.height, &image.data, a.force)?;
    if ctx.error_count() > 0 {
        anyhow::bail!("{} wgpu validation error(s) were reported (see log)", ctx.error_count());
    }
    println!("wrote {} ({}x{})", a.out.display(), a.width, a.height);
    Ok(())
}

/// `view` of the renderer's last frame, drawn by the library's debug-view pass.
fn debug_view(
    ctx: &GpuContext,
    renderer: &Renderer,
    target: &Offscreen,
    frame: &FrameInput,
    view: DebugView,
    pyramid_level: u32,
) -> anyhow::Result<water_ssr::readback::Image<u8>> {
    let pass = DebugViewPass::new(&ctx.device, OFFSCREEN_FORMAT);
    let bindings = pass.bind(&ctx.device, target.view(), renderer);
    let ssr = renderer.ssr().clone();
    let size = renderer.size();
    pass.prepare(
        &ctx.queue,
        &bindings,
        &DebugViewFrame { view, camera: &frame.camera, size, ssr: &ssr, pyramid_level, probe_region: renderer.probe_region() },
    );
    let out = Offscreen::new(&ctx.device, size)?;
    let mut encoder = ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("render::debug_view") });
    pass.record(&mut encoder, &bindings, out.view());
    ctx.queue.submit([encoder.finish()]);
    Ok(out.read(ctx)?)
}

fn print_summary(rows: &[Vec<f64>]) {
    let names: Vec<&str> = water_ssr::PASS_NAMES.iter().copied().chain(["total"]).collect();
    let n = rows.len() as f64;
    let mean: Vec<String> =
        names.iter().enumerate().map(|(k, name)| format!("{name} {:.3}", rows.iter().map(|r| r[k]).sum::<f64>() / n)).collect();
    println!("mean over {} frame(s), GPU ms: {}", rows.len(), mean.join(" | "));
}
