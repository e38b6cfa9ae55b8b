//! Time of one reference frame at 320x180, per case of the built-in suite, including the
//! per-frame set-up (boat BVH, displaced water triangles and their BVH).
//!
//! `cargo bench -p water-ssr-reference`; a quick run: `cargo bench -p water-ssr-reference --
//! --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use water_ssr::Scene;
use water_ssr_reference::{render, Suite};

const SIZE: (u32, u32) = (320, 180);

fn reference_per_case(c: &mut Criterion) {
    let suite = Suite::builtin();
    let base = Scene::default();
    let mut group = c.benchmark_group("reference_320x180");
    group.sample_size(10);
    for case in &suite.cases {
        let scene = case.scene(&base).expect("the built-in suite is valid");
        let camera = case.camera();
        group.bench_function(&case.name, |b| b.iter(|| render(&scene, &camera, case.time, SIZE).expect("reference render")));
    }
    group.finish();
}

criterion_group!(benches, reference_per_case);
criterion_main!(benches);
