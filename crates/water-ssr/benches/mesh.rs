//! CPU cost of building the water mesh for one view (`MeshView::new` then `mesh()`), as the
//! reference tracer does (the GPU builds it in its vertex shader): at the default camera and
//! from above, at 1280x720 and 1920x1080; the fixed grid for scale.
//! `cargo bench -p water-ssr --bench mesh`.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec3;
use water_ssr::scene::MeshView;
use water_ssr::{Camera, WaterMeshKind, WaterSettings};

fn mesh(c: &mut Criterion) {
    let mut group = c.benchmark_group("water mesh");
    let water = WaterSettings::default();
    let top = Camera { eye: Vec3::new(4.5, 11.0, 3.5), target: Vec3::ZERO, ..Camera::default() };
    for size in [(1280, 720), (1920, 1080)] {
        for (pose, camera) in [("default", Camera::default()), ("top-down", top)] {
            group.bench_function(format!("projected {}x{} {pose}", size.0, size.1), |b| {
                b.iter(|| MeshView::new(&water, &camera, size).mesh());
            });
        }
    }
    let fixed = WaterSettings { mesh: WaterMeshKind::Fixed, ..water };
    group.bench_function("fixed 512x512", |b| b.iter(|| MeshView::new(&fixed, &Camera::default(), (1280, 720)).mesh()));
    group.finish();
}

criterion_group!(benches, mesh);
criterion_main!(benches);
