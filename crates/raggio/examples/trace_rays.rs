//! The mesh side of the benchmark against Embree: reads a PLY mesh and files of rays,
//! builds the accelerator on 2 threads and traces every ray on 1 thread.
//!
//! ```text
//! cargo run --release -p raggio --example trace_rays -- MESH.ply RAYS.bin… [--runs N] [--hits DIR] [--no-avx2] [--packets]
//! ```
//!
//! A ray file is raw little-endian `f32`, six per ray: origin x y z, direction x y z
//! (no header; `bench/bench.py` writes them, and hands the same files to embreex). Rays
//! are widened to `f64` exactly and traced over `[0, ∞]`, as Embree's `tnear = 0` does.
//!
//! Printed, one `key=value` line per measurement (`bench/bench.py` parses them):
//! - `load`: the PLY read;
//! - `build`: the accelerator (`accel::MeshAccel`, the renderer's), wall time and the CPU
//!   time of all threads
//!   (`/proc/self/stat`) on a 2-thread rayon pool, and memory per triangle of the mesh
//!   and of the accelerator;
//! - `trace`, per ray file and run: wall time and the tracing thread's own CPU time
//!   (`/proc/thread-self/schedstat`; on a shared machine the wall time also counts the
//!   other processes' turns, the thread's CPU time does not), Mrays/s of each, hits.
//!
//! `--no-avx2` makes `MeshAccel` take its SSE2 box test even where the CPU has AVX2 (for
//! A/B measurements; the results are the same).
//!
//! With `--hits DIR`, each ray file's results are written to `DIR/NAME.hits`: `f64` t
//! per ray (`+∞` for a miss), then `u32` triangle per ray (`u32::MAX` for a miss), so
//! the caller can compare them with Embree's.

#[path = "../benches/support/cpu_time.rs"]
mod cpu_time;
use cpu_time::{process_cpu, thread_cpu};

use raggio::accel::MeshAccel;
use raggio::math::Vec3;
use raggio::ray::Ray;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The rays of a file of six little-endian `f32` per ray, widened to `f64`.
fn read_rays(path: &Path) -> Result<Vec<Ray>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.len() % 24 != 0 {
        return Err(format!(
            "{}: {} bytes is not a whole number of 24-byte rays",
            path.display(),
            bytes.len()
        ));
    }
    Ok(bytes
        .chunks_exact(24)
        .map(|r| {
            let f = |i: usize| {
                f64::from(f32::from_le_bytes([
                    r[4 * i],
                    r[4 * i + 1],
                    r[4 * i + 2],
                    r[4 * i + 3],
                ]))
            };
            Ray::new(Vec3::new(f(0), f(1), f(2)), Vec3::new(f(3), f(4), f(5)))
        })
        .collect())
}

struct Args {
    mesh: PathBuf,
    rays: Vec<PathBuf>,
    runs: usize,
    hits: Option<PathBuf>,
    no_avx2: bool,
    packets: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut mesh = None;
    let mut rays = Vec::new();
    let mut runs = 1;
    let mut hits = None;
    let mut no_avx2 = false;
    let mut packets = false;
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--runs" => {
                runs = it
                    .next()
                    .and_then(|n| n.parse().ok())
                    .filter(|&n| n > 0)
                    .ok_or("--runs needs a positive count")?;
            }
            "--no-avx2" => no_avx2 = true,
            "--packets" => packets = true,
            "--hits" => hits = Some(PathBuf::from(it.next().ok_or("--hits needs a directory")?)),
            _ if mesh.is_none() => mesh = Some(PathBuf::from(a)),
            _ => rays.push(PathBuf::from(a)),
        }
    }
    let mesh = mesh.ok_or(
        "usage: trace_rays MESH.ply RAYS.bin… [--runs N] [--hits DIR] [--no-avx2] [--packets]",
    )?;
    Ok(Args {
        mesh,
        rays,
        runs,
        hits,
        no_avx2,
        packets,
    })
}

/// Traces every ray of `rays` over `[0, ∞]`, storing `t` and the triangle of each hit;
/// returns the number of hits. With `packets`, in batches of
/// `BATCH` rays through `MeshAccel::nearest_many` (packets of eight coherent rays),
/// else ray by ray. Not inlined, so that a profiler (`valgrind --tool=callgrind
/// --toggle-collect='*trace_rays5trace*'`) can count the tracing alone.
#[inline(never)]
fn trace(
    accel: &MeshAccel,
    rays: &[Ray],
    packets: bool,
    ts: &mut [f64],
    tris: &mut [u32],
) -> usize {
    /// Rays per `nearest_many` call: its output stays in the caches.
    const BATCH: usize = 4096;
    let mut hits = 0usize;
    let mut store = |i: usize, hit: Option<(f64, u32)>| {
        if let Some((t, tri)) = hit {
            hits += 1;
            ts[i] = t;
            tris[i] = tri;
        }
    };
    if packets {
        let mut out = Vec::with_capacity(BATCH);
        for (b, batch) in rays.chunks(BATCH).enumerate() {
            accel.nearest_many(batch, 0.0, f64::INFINITY, &mut out);
            for (j, &hit) in out.iter().enumerate() {
                store(b * BATCH + j, hit.map(|(t, tri, _)| (t, tri)));
            }
        }
    } else {
        for (i, ray) in rays.iter().enumerate() {
            let hit = accel.nearest(ray, 0.0, f64::INFINITY);
            store(i, hit.map(|(t, tri, _)| (t, tri)));
        }
    }
    hits
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("trace_rays: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let t0 = Instant::now();
    let (mesh, report) = raggio::mesh::ply::load_ply(&args.mesh).map_err(|e| e.to_string())?;
    println!(
        "load file={} triangles={} vertices={} degenerate={} wall_s={:.3}",
        args.mesh.display(),
        mesh.triangle_count(),
        mesh.positions().len(),
        report.degenerate,
        t0.elapsed().as_secs_f64()
    );

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .map_err(|e| e.to_string())?;
    let (c0, t0) = (process_cpu(), Instant::now());
    let mut accel = pool.install(|| MeshAccel::build(&mesh));
    let (wall, cpu) = (t0.elapsed().as_secs_f64(), process_cpu() - c0);
    let avx2 = accel.set_avx2(!args.no_avx2);
    let n = mesh.triangle_count() as f64;
    println!(
        "build accel=MeshAccel avx2={avx2} packets={} threads=2 wall_s={wall:.3} cpu_s={cpu:.2} \
         mesh_bytes_per_tri={:.1} accel_bytes_per_tri={:.1} total_bytes_per_tri={:.1}",
        args.packets,
        mesh.memory_bytes() as f64 / n,
        accel.memory_bytes() as f64 / n,
        (mesh.memory_bytes() + accel.memory_bytes()) as f64 / n
    );

    for path in &args.rays {
        let rays = read_rays(path)?;
        let name = path
            .file_stem()
            .map_or_else(|| "rays".to_string(), |s| s.to_string_lossy().into_owned());
        let mut ts = vec![f64::INFINITY; rays.len()];
        let mut tris = vec![u32::MAX; rays.len()];
        for run in 0..args.runs {
            let (c0, t0) = (thread_cpu(), Instant::now());
            let hits = trace(&accel, &rays, args.packets, &mut ts, &mut tris);
            let (wall, cpu) = (t0.elapsed().as_secs_f64(), thread_cpu() - c0);
            let m = rays.len() as f64 * 1e-6;
            println!(
                "trace rays={name} run={run} n={} hits={hits} threads=1 wall_s={wall:.4} \
                 cpu_s={cpu:.4} mrays_wall={:.3} mrays_cpu={:.3}",
                rays.len(),
                m / wall,
                m / cpu
            );
        }
        if let Some(dir) = &args.hits {
            let out = dir.join(format!("{name}.hits"));
            let mut buf = Vec::with_capacity(rays.len() * 12);
            ts.iter()
                .for_each(|t| buf.extend_from_slice(&t.to_le_bytes()));
            tris.iter()
                .for_each(|t| buf.extend_from_slice(&t.to_le_bytes()));
            std::fs::File::create(&out)
                .and_then(|mut f| f.write_all(&buf))
                .map_err(|e| format!("{}: {e}", out.display()))?;
        }
    }
    Ok(())
}
