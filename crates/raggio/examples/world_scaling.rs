//! How the renderer's nearest-hit search scales: a `World` of N random spheres for
//! N = 1, 10, …, 10⁶ (linear lists up to `LINEAR_MAX` bounded objects, the scene
//! accelerator beyond),
//! 256×256 orthographic primary rays through `World::nearest_t`, on one thread.
//!
//! ```text
//! cargo run --release -p raggio --example world_scaling
//! ```
//!
//! Prints a table of nanoseconds per ray (this thread's CPU time, from
//! `/proc/thread-self/schedstat`, so that other processes' turns on a shared machine
//! do not count; medians of 5) and its ratio to log₂ N: a BVH makes the time per ray
//! grow like log N, so the ratio should stay within a small factor while N grows a
//! million-fold.

#[path = "../benches/support/bvh_common.rs"]
mod common;

use common::{coherent_rays, random_spheres};
use raggio::color::Color;
use raggio::geometry::Geometry;
use raggio::material::{Flat, Material};
use raggio::world::{Object, World, LINEAR_MAX};
use std::hint::black_box;
use std::time::Instant;

/// This thread's CPU time in seconds, or the wall clock where `/proc` is missing.
fn thread_cpu(start: Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or_else(|| start.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a 2-thread pool");
    let rays = coherent_rays(256);
    let clock = Instant::now();
    println!("## World::nearest_t against N random spheres (LINEAR_MAX = {LINEAR_MAX})");
    println!("256x256 orthographic rays on 1 thread, CPU ns per ray, median of 5; index built on 2 threads.\n");
    println!("| N | index build ms | hits | ns/ray | ns/ray / log2(N+1) |");
    // log₂(N + 1), so that N = 1 has a finite ratio.
    println!("|---:|---:|---:|---:|---:|");
    for e in 0..=6 {
        let n = 10usize.pow(e);
        let objects: Vec<Object> = random_spheres(n, 42 + u64::from(e))
            .into_iter()
            .map(|s| Object {
                geometry: Geometry::Sphere(s),
                material: 0,
            })
            .collect();
        let built = Instant::now();
        let world = pool.install(|| {
            World::new(
                objects,
                vec![Material::Flat(Flat {
                    color: Color::WHITE.into(),
                })],
            )
        });
        let build_ms = built.elapsed().as_secs_f64() * 1e3;
        let trace = || {
            rays.iter()
                .filter(|r| black_box(world.nearest_t(r, f64::INFINITY)).is_some())
                .count()
        };
        // Repeat small cases so that each timing spans ~0.1 s: the kernel accounts a
        // thread's CPU time in scheduler ticks.
        let once = Instant::now();
        let hits = trace();
        let reps = (0.1 / once.elapsed().as_secs_f64().max(1e-6)).ceil() as usize;
        let mut times = Vec::new();
        for _ in 0..5 {
            let c = thread_cpu(clock);
            for _ in 0..reps {
                black_box(trace());
            }
            times.push((thread_cpu(clock) - c) / reps as f64);
        }
        let ns = median(times) * 1e9 / rays.len() as f64;
        println!(
            "| {n} | {build_ms:.1} | {hits} | {ns:.0} | {:.1} |",
            ns / ((n + 1) as f64).log2()
        );
    }
}
