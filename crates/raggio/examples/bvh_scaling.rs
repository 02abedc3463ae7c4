//! The BVH's figures: how time per primary ray grows with the number of spheres, and
//! raggio's BVH against the `obvhs` and `bvh` crates on the same spheres, mesh and rays.
//!
//! ```text
//! cargo run --release -p raggio --example bvh_scaling            # everything
//! cargo run --release -p raggio --example bvh_scaling -- scaling # only the N table
//! ```
//!
//! Timings are medians of several runs (the machine may be busy); traversal runs on one
//! thread (figures are per core), builds on a 2-thread rayon pool.

#[path = "../benches/support/bvh_common.rs"]
mod common;

use common::*;
use raggio::ray::Ray;
use std::hint::black_box;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// This thread's CPU time in seconds (Linux `/proc/thread-self/schedstat`, first field
/// in ns), or `None` elsewhere. On a shared machine wall time counts the other
/// processes' turns too; a thread's CPU time does not.
fn thread_cpu() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(s.split_whitespace().next()?.parse::<f64>().ok()? * 1e-9)
}

/// The process's CPU time (all threads) in seconds, from `/proc/self/stat` (user +
/// system, in clock ticks of 1/100 s).
fn process_cpu() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
}

/// Median seconds of `runs` calls of `f`: (wall, CPU of `cpu`).
fn time_both<R>(runs: usize, cpu: fn() -> Option<f64>, mut f: impl FnMut() -> R) -> (f64, f64) {
    let mut wall = Vec::new();
    let mut used = Vec::new();
    for _ in 0..runs {
        let c = cpu().unwrap_or(f64::NAN);
        let t = Instant::now();
        black_box(f());
        wall.push(t.elapsed().as_secs_f64());
        used.push(cpu().unwrap_or(f64::NAN) - c);
    }
    (median(wall), median(used))
}

/// Median wall seconds of `runs` calls of `f`.
fn time<R>(runs: usize, f: impl FnMut() -> R) -> f64 {
    time_both(runs, || None, f).0
}

/// Median nanoseconds per ray (wall, thread CPU) and the number of hits.
fn trace(
    b: &Which,
    rays: &[Ray],
    hit: &impl Fn(usize, &Ray, f64) -> Option<f64>,
    runs: usize,
) -> (f64, f64, usize) {
    let t = Instant::now();
    let hits = rays.iter().filter(|r| b.nearest(r, hit).is_some()).count();
    // Enough repetitions for a timed run of ≳ 50 ms: the CPU clock is coarse.
    let reps = (0.05 / t.elapsed().as_secs_f64()).ceil().clamp(1.0, 1e4) as usize;
    let (w, c) = time_both(runs, thread_cpu, || {
        (0..reps)
            .map(|_| {
                rays.iter()
                    .map(|r| b.nearest(r, hit).unwrap_or(0.0))
                    .sum::<f64>()
            })
            .sum::<f64>()
    });
    let n = (rays.len() * reps) as f64;
    (w * 1e9 / n, c * 1e9 / n, hits)
}

fn scaling(pool: &rayon::ThreadPool) {
    println!("## Time per primary ray against N (random spheres in [-1,1]^3, radius ~ N^-1/3)");
    println!(
        "256x256 orthographic rays, 1 thread, median of 5; build on 2 threads, median of 3.\n"
    );
    println!("| N | build ms (wall) | build ms (CPU) | nodes | depth | ns/ray (wall) | ns/ray (CPU) | CPU ns/ray / log2(N+1) | brute ns/ray |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let rays = coherent_rays(256);
    for e in 0..=6 {
        let n = 10usize.pow(e);
        let spheres = random_spheres(n, 42 + u64::from(e));
        let boxes = sphere_boxes(&spheres);
        let (build_s, build_cpu) = time_both(3, process_cpu, || {
            pool.install(|| raggio::accel::Bvh::build(&boxes))
        });
        let bvh = pool.install(|| raggio::accel::Bvh::build(&boxes));
        let depth = bvh.depth();
        let nodes = bvh.nodes().len();
        let w = Which::Raggio(bvh);
        let hit = sphere_hit(&spheres);
        let (ns, cpu_ns, _) = trace(&w, &rays, &hit, 5);
        let brute = if n <= 1000 {
            let s = time(3, || {
                rays.iter()
                    .map(|r| {
                        (0..n)
                            .filter_map(|i| hit(i, r, f64::INFINITY))
                            .fold(f64::INFINITY, f64::min)
                    })
                    .sum::<f64>()
            });
            format!("{:.0}", s * 1e9 / rays.len() as f64)
        } else {
            "–".into()
        };
        println!(
            "| {n} | {:.2} | {:.0} | {nodes} | {depth} | {ns:.0} | {cpu_ns:.0} | {:.1} | {brute} |",
            build_s * 1e3,
            build_cpu * 1e3,
            cpu_ns / ((n + 1) as f64).log2()
        );
    }
    println!();
}

fn compare(
    title: &str,
    boxes: &[raggio::math::Aabb],
    hit: &impl Fn(usize, &Ray, f64) -> Option<f64>,
    pool: &rayon::ThreadPool,
    build_runs: usize,
) {
    let coherent = coherent_rays(256);
    let random = random_rays(65_536, 7);
    println!("## {title}: {} primitives", boxes.len());
    println!(
        "Build on 2 threads (median of {build_runs}; wall ms, and CPU ms of all threads); \
         rays on 1 thread (median of 5; Mrays/s per wall second, and per CPU second)\n"
    );
    println!("| BVH | build ms (wall) | build ms (CPU) | coherent Mrays/s (wall / CPU) | random Mrays/s (wall / CPU) | hits (coh./rand.) |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (k, name) in NAMES.iter().enumerate() {
        let (bw, bc) = time_both(build_runs, process_cpu, || pool.install(|| build(k, boxes)));
        let b = pool.install(|| build(k, boxes));
        let (cw, cc, ch) = trace(&b, &coherent, hit, 5);
        let (rw, rc, rh) = trace(&b, &random, hit, 5);
        println!(
            "| {name} | {:.1} | {:.0} | {:.2} / {:.2} | {:.2} / {:.2} | {ch} / {rh} |",
            bw * 1e3,
            bc * 1e3,
            1e3 / cw,
            1e3 / cc,
            1e3 / rw,
            1e3 / rc
        );
    }
    println!();
}

fn main() {
    let what = std::env::args().nth(1).unwrap_or_default();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("thread pool");
    if what.is_empty() || what == "scaling" {
        scaling(&pool);
    }
    if what.is_empty() || what == "compare" {
        let spheres = random_spheres(100_000, 1);
        compare(
            "Random spheres",
            &sphere_boxes(&spheres),
            &sphere_hit(&spheres),
            &pool,
            3,
        );
        // 800 × 820 quads: 1 312 000 triangles.
        let mesh = Mesh::uv_sphere(800, 820);
        let boxes = mesh.tri_bounds();
        let hit = |i: usize, r: &Ray, tm: f64| mesh.hit_t(i, r, tm);
        compare("UV-sphere mesh", &boxes, &hit, &pool, 3);
        let bvh = pool.install(|| raggio::accel::Bvh::build(&boxes));
        let t = mesh.triangles.len() as f64;
        println!(
            "Memory per triangle: mesh {:.1} B (f64 vertices, u32 indices) + raggio BVH {:.1} B \
             ({} nodes of 32 B, 4 B indices) = {:.1} B",
            mesh.bytes() as f64 / t,
            bvh.memory_bytes() as f64 / t,
            bvh.nodes().len(),
            (mesh.bytes() + bvh.memory_bytes()) as f64 / t
        );
    }
}
