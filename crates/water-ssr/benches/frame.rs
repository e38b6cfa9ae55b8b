//! Wall time of a whole frame (all passes, submit and wait) on the machine's adapter, for
//! the seed's method with and without refinement, DDA and Hi-Z at their defaults, and with
//! SSR off (the cost floor).
//! `cargo bench -p water-ssr --bench frame`; `WATER_SSR_BENCH_SIZE=1920x1080` for a real GPU.

use criterion::{criterion_group, criterion_main, Criterion};
use water_ssr::{Camera, FrameInput, GpuContext, Offscreen, Renderer, RendererConfig, Scene, SsrSettings, TraceMethod, OFFSCREEN_FORMAT};

fn size() -> (u32, u32) {
    std::env::var("WATER_SSR_BENCH_SIZE")
        .ok()
        .and_then(|s| s.split_once('x').and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?))))
        .unwrap_or((320, 180))
}

fn frame(c: &mut Criterion) {
    let ctx = GpuContext::new_headless().expect("a GPU adapter (lavapipe: mesa-vulkan-drivers)");
    let size = size();
    let target = Offscreen::new(&ctx.device, size).unwrap();
    let mut group = c.benchmark_group(format!("frame {}x{} {}", size.0, size.1, ctx.adapter_name()));
    group.sample_size(10);
    let variants = [
        ("seed_linear_refined", SsrSettings::seed()),
        ("seed_linear_unrefined", SsrSettings { refine: false, ..SsrSettings::seed() }),
        ("dda", SsrSettings { method: TraceMethod::Dda, ..SsrSettings::default() }),
        ("hiz", SsrSettings { method: TraceMethod::HiZ, ..SsrSettings::default() }),
        ("ssr_off", SsrSettings { enabled: false, ..SsrSettings::default() }),
    ];
    for (name, ssr) in variants {
        let config = RendererConfig { size, output_format: OFFSCREEN_FORMAT, debug_outputs: false };
        let mut renderer = Renderer::new(&ctx, config, Scene::default(), ssr).unwrap();
        let mut t = 0.0;
        group.bench_function(name, |b| {
            b.iter(|| {
                t += 1.0 / 60.0;
                target.render(&ctx, &mut renderer, &FrameInput { camera: Camera::default(), time: t }).unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
