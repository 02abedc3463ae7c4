//! Times loading mesh files and building their hierarchies (issue 13, *Loading is part
//! of the wait*).
//!
//! ```text
//! cargo run --release -p raggio --example mesh_load -- [--threads N] [--rounds R] FILE… [--build LEVEL]
//! ```
//!
//! Each `FILE` (`.ply` or `.obj`) is read with the library's loader, `R` times
//! (default 5) interleaved with the others, on a rayon pool of `N` threads (default 2);
//! the wall-time median is printed. `--build LEVEL` also times, on the same pool,
//! [`Bvh::build`] over the triangles of the level-LEVEL icosphere (8: 1 310 720
//! triangles) and the whole [`MeshAccel::build`], and prints the binary tree's SAH cost
//! (pbrt-v4 §7.3.2, with this builder's traversal cost of 1), so that a faster build can
//! be checked not to have made a worse tree, and a hash of the tree, to tell whether it
//! changed. `--dump DIR` writes the icosphere for `bench/embree_build.py`.

#[path = "../benches/support/cpu_time.rs"]
mod cpu_time;
use cpu_time::{median, process_cpu};

use raggio::accel::{Bvh, MeshAccel, Primitive};
use raggio::math::{Aabb, Point3};
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::TriangleMesh;
use std::path::PathBuf;
use std::time::Instant;

/// One triangle of a mesh, as the builder sees it.
struct Tri<'a> {
    mesh: &'a TriangleMesh,
    t: usize,
}

impl Primitive for Tri<'_> {
    fn bounds(&self) -> Aabb {
        self.mesh.triangle_bounds(self.t)
    }
    fn centroid(&self) -> Point3 {
        self.mesh.centroid(self.t)
    }
}

/// The SAH cost of a binary tree, relative to its root's area: Σ over interior nodes
/// of area · 1 + Σ over leaves of area · count, divided by the root's area.
fn sah(bvh: &Bvh) -> f64 {
    let area = |b: Aabb| {
        let d = b.max - b.min;
        d.x * d.y + d.y * d.z + d.z * d.x
    };
    let nodes = bvh.nodes();
    let root = area(nodes[0].bounds());
    nodes
        .iter()
        .map(|n| {
            let a = area(n.bounds());
            if n.is_leaf() {
                a * f64::from(n.meta)
            } else {
                a
            }
        })
        .sum::<f64>()
        / root
}

/// An FNV-1a hash of the tree's nodes and leaf order, to tell whether two builds made
/// the same tree.
fn tree_hash(bvh: &Bvh) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u32| {
        h = (h ^ u64::from(x)).wrapping_mul(0x100_0000_01b3);
    };
    for n in bvh.nodes() {
        for c in n.min.iter().chain(&n.max) {
            eat(c.to_bits());
        }
        eat(n.offset);
        eat(n.meta);
    }
    for &i in bvh.indices() {
        eat(i);
    }
    h
}

/// An FNV-1a hash of a mesh's arrays, to tell whether two loaders read the same mesh.
fn mesh_hash(m: &TriangleMesh) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u32| {
        h = (h ^ u64::from(x)).wrapping_mul(0x100_0000_01b3);
    };
    for p in m.positions().iter().flatten() {
        eat(p.to_bits());
    }
    for p in m.normals().unwrap_or(&[]).iter().flatten() {
        eat(p.to_bits());
    }
    for p in m.uvs().unwrap_or(&[]).iter().flatten() {
        eat(p.to_bits());
    }
    for &i in m.indices().iter().flatten() {
        eat(i);
    }
    h
}

/// Writes the mesh as raw little-endian arrays (`vertices.f32`, `indices.u32`) for a
/// comparison with Embree (as `mesh_rays --dump` does).
fn dump(mesh: &TriangleMesh, dir: &std::path::Path) {
    std::fs::create_dir_all(dir).expect("dump directory");
    let v: Vec<u8> = mesh
        .positions()
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    std::fs::write(dir.join("vertices.f32"), v).expect("write vertices");
    let i: Vec<u8> = mesh
        .indices()
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    std::fs::write(dir.join("indices.u32"), i).expect("write indices");
}

fn main() {
    let mut threads = 2;
    let mut dump_to = None;
    let mut rounds = 5;
    let mut files: Vec<PathBuf> = Vec::new();
    let mut build = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |what: &str| -> usize {
            args.next()
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("{what} needs a number"))
        };
        match a.as_str() {
            "--threads" => threads = value("--threads"),
            "--rounds" => rounds = value("--rounds"),
            "--build" => build = Some(value("--build") as u32),
            "--dump" => dump_to = args.next().map(PathBuf::from),
            _ => files.push(PathBuf::from(a)),
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let mut times = vec![Vec::new(); files.len()];
    let mut triangles = vec![(0, 0); files.len()];
    let mut cpus = vec![Vec::new(); files.len()];
    for _ in 0..rounds {
        for (k, f) in files.iter().enumerate() {
            let (start, cpu) = (Instant::now(), process_cpu());
            let n = pool.install(|| match f.extension().and_then(|e| e.to_str()) {
                Some("obj") => raggio::mesh::obj::load_obj(f)
                    .expect("load")
                    .groups
                    .iter()
                    .map(|g| (g.mesh.triangle_count(), mesh_hash(&g.mesh)))
                    .fold((0, 0), |a, b| (a.0 + b.0, a.1 ^ b.1)),
                _ => {
                    let m = raggio::mesh::ply::load_ply(f).expect("load").0;
                    (m.triangle_count(), mesh_hash(&m))
                }
            });
            times[k].push(start.elapsed().as_secs_f64());
            cpus[k].push(process_cpu() - cpu);
            triangles[k] = n;
        }
    }
    for (k, f) in files.iter().enumerate() {
        println!(
            "load {}: {} triangles (mesh hash {:016x}), median {:.3} s wall ({:.2} s CPU) of {rounds} ({threads} threads), all {:?}",
            f.display(),
            triangles[k].0,
            triangles[k].1,
            median(times[k].clone()),
            median(cpus[k].clone()),
            times[k]
                .iter()
                .map(|t| (t * 1e3).round() as u64)
                .collect::<Vec<_>>()
        );
    }
    if let Some(level) = build {
        let mesh = icosphere(level).expect("icosphere level");
        if let Some(d) = &dump_to {
            dump(&mesh, d);
        }
        let tris: Vec<Tri> = (0..mesh.triangle_count())
            .map(|t| Tri { mesh: &mesh, t })
            .collect();
        let (mut bin, mut whole) = (Vec::new(), Vec::new());
        let (mut bin_cpu, mut whole_cpu) = (Vec::new(), Vec::new());
        let mut cost = 0.0;
        let mut hash = 0;
        for _ in 0..rounds {
            let (start, cpu) = (Instant::now(), process_cpu());
            let bvh = pool.install(|| Bvh::build(&tris));
            bin.push(start.elapsed().as_secs_f64());
            bin_cpu.push(process_cpu() - cpu);
            cost = sah(&bvh);
            hash = tree_hash(&bvh);
            drop(bvh);
            let (start, cpu) = (Instant::now(), process_cpu());
            let accel = pool.install(|| MeshAccel::build(&mesh));
            whole.push(start.elapsed().as_secs_f64());
            whole_cpu.push(process_cpu() - cpu);
            drop(accel);
        }
        println!(
            "build of {} triangles ({threads} threads): Bvh::build median {:.3} s wall ({:.2} s CPU), MeshAccel::build median {:.3} s wall ({:.2} s CPU); binary SAH cost {cost:.4}, tree hash {hash:016x}",
            mesh.triangle_count(),
            median(bin),
            median(bin_cpu),
            median(whole),
            median(whole_cpu)
        );
    }
    println!(
        "load average: {}",
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
}
