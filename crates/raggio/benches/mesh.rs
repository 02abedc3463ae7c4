//! Criterion benchmarks of the triangle meshes: icosphere construction and brute-force
//! watertight intersection throughput (the per-triangle cost a BVH leaf pays), against
//! the non-watertight Möller–Trumbore reference.
//!
//! Short runs: `cargo bench -p raggio --bench mesh -- --warm-up-time 1 --measurement-time 2`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::watertight::moller_trumbore;
use raggio::mesh::RayTri;
use raggio::ray::Ray;
use raggio::sampling::mapping::uniform_sphere;
use raggio::sampling::Pcg32;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("icosphere build");
    for level in [4u32, 6] {
        g.throughput(Throughput::Elements(20 * 4u64.pow(level)));
        g.bench_function(format!("level {level}"), |b| {
            b.iter(|| icosphere(black_box(level)).unwrap())
        });
    }
    // The benchmark mesh: 1 310 720 triangles.
    g.sample_size(10);
    g.throughput(Throughput::Elements(20 * 4u64.pow(8)));
    g.bench_function("level 8", |b| b.iter(|| icosphere(black_box(8)).unwrap()));
    g.finish();

    // 1000 rays from inside the level-2 icosphere (320 triangles): 320 000 tests a pass.
    let mesh = icosphere(2).unwrap();
    let mut rng = Pcg32::new(1, 1);
    let rays: Vec<Ray> = (0..1000)
        .map(|_| {
            let o = uniform_sphere([rng.next_f64(), rng.next_f64()]) * (0.5 * rng.next_f64());
            Ray::new(o, uniform_sphere([rng.next_f64(), rng.next_f64()]))
        })
        .collect();
    let tests = (rays.len() * mesh.triangle_count()) as u64;
    let mut g = c.benchmark_group("ray/triangle, brute force");
    g.throughput(Throughput::Elements(tests));
    g.bench_function("watertight (RayTri per ray)", |b| {
        b.iter(|| {
            let mut hits = 0u32;
            for r in &rays {
                let rt = RayTri::new(black_box(r)).unwrap();
                for t in 0..mesh.triangle_count() {
                    let [p0, p1, p2] = mesh.vertices(t);
                    hits += u32::from(rt.intersect(p0, p1, p2, 0.0, f64::INFINITY).is_some());
                }
            }
            hits
        })
    });
    g.bench_function("Möller–Trumbore reference", |b| {
        b.iter(|| {
            let mut hits = 0u32;
            for r in &rays {
                for t in 0..mesh.triangle_count() {
                    let [p0, p1, p2] = mesh.vertices(t);
                    hits += u32::from(moller_trumbore(black_box(r), p0, p1, p2).is_some());
                }
            }
            hits
        })
    });
    g.bench_function("nearest hit (intersect_brute)", |b| {
        b.iter(|| {
            rays.iter()
                .filter_map(|r| mesh.intersect_brute(black_box(r), 0.0, f64::INFINITY))
                .count()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
