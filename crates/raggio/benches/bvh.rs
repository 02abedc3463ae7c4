//! Criterion benchmarks of the BVH (short measurement times; the machine is shared, so
//! read criterion's medians): build and nearest-hit traversal of raggio's BVH against
//! the `obvhs` (BVH2, CWBVH) and `bvh` crates on the same random spheres and mesh, with
//! the same `f64` primitive tests. The full tables (scaling in N, 1.3 M triangles) are
//! printed by `cargo run --release -p raggio --example bvh_scaling`.

#[path = "support/bvh_common.rs"]
mod common;

use common::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use raggio::ray::Ray;
use std::hint::black_box;
use std::time::Duration;

fn bench_set(
    c: &mut Criterion,
    group: &str,
    boxes: &[raggio::math::Aabb],
    hit: &impl Fn(usize, &Ray, f64) -> Option<f64>,
) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    let coherent = coherent_rays(64);
    let random = random_rays(4096, 3);
    let mut g = c.benchmark_group(group);
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for (k, name) in NAMES.iter().enumerate() {
        g.bench_function(BenchmarkId::new("build", name), |b| {
            b.iter(|| pool.install(|| black_box(build(k, boxes))))
        });
        let bvh = pool.install(|| build(k, boxes));
        for (kind, rays) in [("coherent", &coherent), ("random", &random)] {
            g.bench_function(BenchmarkId::new(kind, name), |b| {
                b.iter(|| {
                    rays.iter()
                        .map(|r| bvh.nearest(r, hit).unwrap_or(0.0))
                        .sum::<f64>()
                })
            });
        }
    }
    g.finish();
}

fn spheres(c: &mut Criterion) {
    let s = random_spheres(20_000, 1);
    bench_set(c, "bvh/spheres-20k", &sphere_boxes(&s), &sphere_hit(&s));
}

fn mesh(c: &mut Criterion) {
    let m = Mesh::uv_sphere(200, 250);
    let hit = |i: usize, r: &Ray, tm: f64| m.hit_t(i, r, tm);
    bench_set(c, "bvh/uv-sphere-100k", &m.tri_bounds(), &hit);
}

criterion_group!(benches, spheres, mesh);
criterion_main!(benches);
