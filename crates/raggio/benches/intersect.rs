//! Criterion benchmarks of the seed's intersection routines and the nearest-hit loop.

use criterion::{criterion_group, criterion_main, Criterion};
use raggio::color::Color;
use raggio::geometry::{Geometry, Plane, Shape, Sphere};
use raggio::material::{Flat, Material};
use raggio::math::Vec3;
use raggio::ray::{Ray, EPSILON};
use raggio::world::{Object, World};
use std::hint::black_box;

/// The seed's multiple-objects world (RTFGU ch. 3).
fn seed_world() -> World {
    let flat = |r, g, b| {
        Material::Flat(Flat {
            color: Color::new(r, g, b).into(),
        })
    };
    World::new(
        vec![
            Object {
                geometry: Geometry::Sphere(Sphere::new(Vec3::new(0.0, -25.0, 0.0), 80.0)),
                material: 0,
            },
            Object {
                geometry: Geometry::Sphere(Sphere::new(Vec3::new(0.0, 30.0, 0.0), 60.0)),
                material: 1,
            },
            Object {
                geometry: Geometry::Plane(
                    Plane::new(Vec3::ZERO, Vec3::new(0.0, 1.0, 1.0)).unwrap(),
                ),
                material: 2,
            },
        ],
        vec![
            flat(1.0, 0.0, 0.0),
            flat(1.0, 1.0, 0.0),
            flat(0.0, 0.3, 0.0),
        ],
    )
}

/// Orthographic rays over the 200×200 window, one per pixel centre.
fn rays() -> Vec<Ray> {
    (0..200)
        .flat_map(|r| (0..200).map(move |c| (c, r)))
        .map(|(c, r)| {
            Ray::new(
                Vec3::new(f64::from(c) - 99.5, f64::from(r) - 99.5, 100.0),
                Vec3::new(0.0, 0.0, -1.0),
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let rays = rays();
    let sphere = Sphere::new(Vec3::new(0.0, -25.0, 0.0), 80.0);
    let plane = Plane::new(Vec3::ZERO, Vec3::new(0.0, 1.0, 1.0)).unwrap();
    let hit = Ray::new(Vec3::new(1.0, 2.0, 100.0), Vec3::new(0.0, 0.0, -1.0));
    let miss = Ray::new(Vec3::new(150.0, 2.0, 100.0), Vec3::new(0.0, 0.0, -1.0));

    c.bench_function("sphere hit_t (hit)", |b| {
        b.iter(|| sphere.hit_t(black_box(&hit), EPSILON, f64::INFINITY))
    });
    c.bench_function("sphere hit_t (miss)", |b| {
        b.iter(|| sphere.hit_t(black_box(&miss), EPSILON, f64::INFINITY))
    });
    c.bench_function("sphere intersect (t + surface)", |b| {
        b.iter(|| sphere.intersect(black_box(&hit), EPSILON, f64::INFINITY))
    });
    c.bench_function("plane hit_t", |b| {
        b.iter(|| plane.hit_t(black_box(&hit), EPSILON, f64::INFINITY))
    });
    c.bench_function("plane intersect (t + surface)", |b| {
        b.iter(|| plane.intersect(black_box(&hit), EPSILON, f64::INFINITY))
    });

    let world = seed_world();
    let mut g = c.benchmark_group("seed world");
    g.throughput(criterion::Throughput::Elements(rays.len() as u64));
    g.bench_function("nearest_hit, 40000 rays", |b| {
        b.iter(|| {
            rays.iter()
                .filter_map(|r| world.nearest_hit(black_box(r), f64::INFINITY))
                .count()
        })
    });
    g.bench_function("occluded, 40000 rays", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| world.occluded(black_box(r), f64::INFINITY))
                .count()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
