//! Mesh rays: the 1.3 M-triangle icosphere (`icosphere(8)`) against 2 M coherent and
//! 2 M random rays, traced with [`raggio::accel::MeshAccel`] and `obvhs`'s CWBVH (the
//! `bvh` crate once, with `--bvh-crate`), all calling the same `f64` watertight triangle
//! test.
//!
//! ```text
//! cargo run --release -p raggio --example mesh_rays -- [rounds] [--bvh-crate] [--dump DIR]
//! ```
//!
//! Builds run on a 2-thread rayon pool (wall time, and CPU time of the process); rays on
//! this one thread, reported per wall second and per second of this thread's CPU time
//! (`/proc/thread-self/schedstat`), medians over `rounds` (default 3) interleaved
//! rounds. `--dump DIR` writes the mesh and both ray sets as raw little-endian arrays
//! for `bench/embree_rays.py` (vertices `f32×3`, indices `u32×3`, rays `f32×6`).

#[path = "../benches/support/cpu_time.rs"]
mod cpu_time;
use cpu_time::{median, process_cpu, thread_cpu};

use raggio::accel::MeshAccel;
use raggio::math::{Aabb, Point3, Vec3};
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::{RayTri, TriangleMesh};
use raggio::ray::Ray;
use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

/// A deterministic uniform [0, 1) stream (64-bit LCG, top 53 bits).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn in_ball(&mut self) -> Vec3 {
        loop {
            let p = Vec3::new(self.next(), self.next(), self.next()) * 2.0 - Vec3::splat(1.0);
            if p.length_squared() <= 1.0 {
                return p;
            }
        }
    }
}

/// `res × res` pinhole rays from (0, 0, 3) towards the origin, the field of view just
/// wider than the unit sphere's silhouette (half-angle tangent 0.36 > 1/√8).
fn coherent_rays(res: u32) -> Vec<Ray> {
    let mut v = Vec::with_capacity((res * res) as usize);
    let o = Point3::new(0.0, 0.0, 3.0);
    for y in 0..res {
        for x in 0..res {
            let px = (2.0 * (f64::from(x) + 0.5) / f64::from(res) - 1.0) * 0.36;
            let py = (1.0 - 2.0 * (f64::from(y) + 0.5) / f64::from(res)) * 0.36;
            v.push(Ray::new(o, Vec3::new(px, py, -1.0).normalize()));
        }
    }
    v
}

/// Rays from uniform points on the sphere of radius 3 towards uniform points in the
/// unit ball (unit directions).
fn random_rays(n: usize, seed: u64) -> Vec<Ray> {
    let mut r = Lcg(seed);
    (0..n)
        .map(|_| {
            let o = r.in_ball().normalize() * 3.0;
            let target = r.in_ball();
            Ray::new(o, (target - o).normalize())
        })
        .collect()
}

struct ObBox(obvhs::aabb::Aabb);
impl obvhs::Boundable for ObBox {
    fn aabb(&self) -> obvhs::aabb::Aabb {
        self.0
    }
}

/// An `f64` box to `f32` for obvhs, nudged out so that no hit is lost to rounding.
fn ob_box(b: &Aabb) -> obvhs::aabb::Aabb {
    let pad = |x: f64| (x.abs() * 1e-6 + 1e-30) as f32;
    let lo = |x: f64| x as f32 - pad(x);
    let hi = |x: f64| x as f32 + pad(x);
    obvhs::aabb::Aabb::new(
        glam::Vec3A::new(lo(b.min.x), lo(b.min.y), lo(b.min.z)),
        glam::Vec3A::new(hi(b.max.x), hi(b.max.y), hi(b.max.z)),
    )
}

enum Accel {
    Wide(MeshAccel),
    Cwbvh(obvhs::cwbvh::CwBvh),
    BvhCrate(bvh::bvh::Bvh<f32, 3>, Vec<BvhShape>),
}

struct BvhShape {
    aabb: bvh::aabb::Aabb<f32, 3>,
    node: usize,
    index: usize,
}
impl bvh::aabb::Bounded<f32, 3> for BvhShape {
    fn aabb(&self) -> bvh::aabb::Aabb<f32, 3> {
        self.aabb
    }
}
impl bvh::bounding_hierarchy::BHShape<f32, 3> for BvhShape {
    fn set_bh_node_index(&mut self, i: usize) {
        self.node = i;
    }
    fn bh_node_index(&self) -> usize {
        self.node
    }
}

fn boxes(mesh: &TriangleMesh) -> Vec<Aabb> {
    use rayon::prelude::*;
    (0..mesh.triangle_count())
        .into_par_iter()
        .map(|t| mesh.triangle_bounds(t))
        .collect()
}

fn build(which: usize, mesh: &TriangleMesh) -> Accel {
    match which {
        0 => Accel::Wide(MeshAccel::build(mesh)),
        1 => {
            let prims: Vec<ObBox> = boxes(mesh).iter().map(|b| ObBox(ob_box(b))).collect();
            let mut t = std::time::Duration::default();
            let params = obvhs::BvhBuildParams::medium_build();
            Accel::Cwbvh(obvhs::cwbvh::builder::build_cwbvh(&prims, params, &mut t))
        }
        _ => {
            let mut shapes: Vec<BvhShape> = boxes(mesh)
                .iter()
                .enumerate()
                .map(|(index, b)| {
                    let o = ob_box(b);
                    BvhShape {
                        aabb: bvh::aabb::Aabb::with_bounds(
                            nalgebra::Point3::new(o.min.x, o.min.y, o.min.z),
                            nalgebra::Point3::new(o.max.x, o.max.y, o.max.z),
                        ),
                        node: 0,
                        index,
                    }
                })
                .collect();
            use bvh::bounding_hierarchy::BoundingHierarchy;
            let b = bvh::bvh::Bvh::build_par(&mut shapes);
            Accel::BvhCrate(b, shapes)
        }
    }
}

const NAMES: [&str; 3] = ["raggio MeshAccel (BVH8)", "obvhs CWBVH", "bvh 0.12"];

fn f32v(v: Vec3) -> glam::Vec3A {
    glam::Vec3A::new(v.x as f32, v.y as f32, v.z as f32)
}

impl Accel {
    /// The nearest hit's `t` in `[0, ∞)`.
    #[inline]
    fn nearest(&self, mesh: &TriangleMesh, ray: &Ray) -> Option<f64> {
        let (t_min, t_max) = (0.0, f64::INFINITY);
        match self {
            Accel::Wide(a) => a.nearest(ray, t_min, t_max).map(|h| h.0),
            Accel::Cwbvh(b) => {
                let rt = RayTri::new(ray)?;
                let r =
                    obvhs::ray::Ray::new(f32v(ray.origin), f32v(ray.direction), 0.0, f32::INFINITY);
                let mut h = obvhs::ray::RayHit::none();
                let mut best = f64::INFINITY;
                b.ray_traverse(r, &mut h, |_, id| {
                    let [p, q, s] = mesh.vertices(b.primitive_indices[id] as usize);
                    match rt.intersect(p, q, s, t_min, best) {
                        Some(x) => {
                            best = x.t;
                            // Rounded up, so that obvhs never culls a box at ≤ t.
                            (x.t as f32).next_up()
                        }
                        None => f32::INFINITY,
                    }
                });
                best.is_finite().then_some(best)
            }
            Accel::BvhCrate(b, shapes) => {
                let rt = RayTri::new(ray)?;
                let o = f32v(ray.origin);
                let d = f32v(ray.direction);
                let r = bvh::ray::Ray::new(
                    nalgebra::Point3::new(o.x, o.y, o.z),
                    nalgebra::Vector3::new(d.x, d.y, d.z),
                );
                let mut best = f64::INFINITY;
                for s in b.traverse_iterator(&r, shapes) {
                    let [p, q, w] = mesh.vertices(s.index);
                    if let Some(x) = rt.intersect(p, q, w, t_min, best) {
                        best = x.t;
                    }
                }
                best.is_finite().then_some(best)
            }
        }
    }
}

/// One timed pass over `rays`: (wall s, thread CPU s, hits, Σt).
fn trace(a: &Accel, mesh: &TriangleMesh, rays: &[Ray]) -> (f64, f64, usize, f64) {
    let c = thread_cpu();
    let t = Instant::now();
    let mut hits = 0;
    let mut sum = 0.0;
    for r in rays {
        if let Some(x) = black_box(a.nearest(mesh, r)) {
            hits += 1;
            sum += x;
        }
    }
    (t.elapsed().as_secs_f64(), thread_cpu() - c, hits, sum)
}

fn dump(dir: &str, mesh: &TriangleMesh, sets: &[(&str, &[Ray])]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut f = std::io::BufWriter::new(std::fs::File::create(format!("{dir}/vertices.f32"))?);
    for p in mesh.positions() {
        for c in p {
            f.write_all(&c.to_le_bytes())?;
        }
    }
    let mut f = std::io::BufWriter::new(std::fs::File::create(format!("{dir}/indices.u32"))?);
    for t in mesh.indices() {
        for c in t {
            f.write_all(&c.to_le_bytes())?;
        }
    }
    for (name, rays) in sets {
        let mut f = std::io::BufWriter::new(std::fs::File::create(format!("{dir}/{name}.f32"))?);
        for r in *rays {
            for c in r
                .origin
                .to_array()
                .into_iter()
                .chain(r.direction.to_array())
            {
                f.write_all(&(c as f32).to_le_bytes())?;
            }
        }
    }
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rounds: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(3).max(1);
    let with_bvh_crate = args.iter().any(|a| a == "--bvh-crate");
    let only: Option<usize> = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1)?.parse().ok());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("thread pool");
    let mesh = icosphere(8).expect("icosphere");
    let mut coherent = coherent_rays(1414);
    let mut random = random_rays(2_000_000, 7);
    if let Some(i) = args.iter().position(|a| a == "--dump") {
        let dir = args.get(i + 1).map_or("/tmp/mesh-rays", String::as_str);
        dump(dir, &mesh, &[("coherent", &coherent), ("random", &random)]).expect("dump");
        println!("wrote {dir}");
        return;
    }
    // `--rays coherent` or `--rays random`: trace only that set (for profiling).
    match args
        .iter()
        .position(|a| a == "--rays")
        .and_then(|i| args.get(i + 1))
    {
        Some(s) if s == "coherent" => random.truncate(1),
        Some(s) if s == "random" => coherent.truncate(1),
        _ => {}
    }
    let tris = mesh.triangle_count() as f64;
    println!(
        "icosphere(8): {} triangles, {} vertices; {} coherent and {} random rays; load average {}",
        mesh.triangle_count(),
        mesh.positions().len(),
        coherent.len(),
        random.len(),
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
    let which: Vec<usize> = match only {
        Some(k) if k < NAMES.len() => vec![k],
        Some(k) => {
            eprintln!(
                "mesh_rays: --only {k}: the accelerators are 0 to {}",
                NAMES.len() - 1
            );
            std::process::exit(2);
        }
        None if with_bvh_crate => vec![0, 1, 2],
        None => vec![0, 1],
    };
    // name → (build wall, build CPU, coherent wall, coherent CPU, random wall, random CPU)
    let mut samples: Vec<[Vec<f64>; 6]> = (0..NAMES.len()).map(|_| Default::default()).collect();
    let mut hits = [(0usize, 0usize, 0.0f64, 0.0f64); NAMES.len()];
    for round in 0..rounds {
        for &k in &which {
            // The bvh crate's traversal is slow: one round only.
            if k == 2 && round > 0 {
                continue;
            }
            let (c, t) = (process_cpu(), Instant::now());
            let a = pool.install(|| build(k, &mesh));
            let s = &mut samples[k];
            s[0].push(t.elapsed().as_secs_f64());
            s[1].push(process_cpu() - c);
            let (cw, cc, ch, csum) = trace(&a, &mesh, &coherent);
            let (rw, rc, rh, rsum) = trace(&a, &mesh, &random);
            s[2].push(cw);
            s[3].push(cc);
            s[4].push(rw);
            s[5].push(rc);
            hits[k] = (ch, rh, csum, rsum);
            if let Accel::Wide(w) = &a {
                if round == 0 {
                    println!(
                        "MeshAccel: {} nodes of {} B, depth {}, {:.1} B/triangle; mesh {:.1} B/triangle; total {:.1} B/triangle",
                        w.nodes().len(),
                        std::mem::size_of_val(&w.nodes()[0]),
                        w.depth(),
                        w.memory_bytes() as f64 / tris,
                        mesh.memory_bytes() as f64 / tris,
                        (w.memory_bytes() + mesh.memory_bytes()) as f64 / tris
                    );
                }
            }
        }
    }
    println!(
        "\nBuild on 2 threads (wall ms / process CPU ms); rays on 1 thread (Mrays/s per wall \
         second / per thread-CPU second); medians of {rounds} interleaved rounds\n"
    );
    println!("| accelerator | build ms | coherent Mrays/s | random Mrays/s | hits (coh. / rand.) | Σt (coh. / rand.) | best round coh. / rand. |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for &k in &which {
        let s = &samples[k];
        let m = |i: usize| median(s[i].clone());
        let (ch, rh, cs, rs) = hits[k];
        // The best round per thread-CPU second: the least disturbed by other processes'
        // cache pressure (for A/B comparisons on a shared machine).
        let best = |i: usize| s[i].iter().copied().fold(f64::INFINITY, f64::min);
        println!(
            "| {} | {:.0} / {:.0} | {:.2} / {:.2} | {:.2} / {:.2} | {ch} / {rh} | {cs:.6} / {rs:.6} | {:.2} / {:.2} |",
            NAMES[k],
            m(0) * 1e3,
            m(1) * 1e3,
            coherent.len() as f64 / m(2) * 1e-6,
            coherent.len() as f64 / m(3) * 1e-6,
            random.len() as f64 / m(4) * 1e-6,
            random.len() as f64 / m(5) * 1e-6,
            coherent.len() as f64 / best(3) * 1e-6,
            random.len() as f64 / best(5) * 1e-6,
        );
    }
}
