//! Times loading a large binary PLY and building its mesh shape (issue 4: a
//! 1.3M-triangle PLY must load well under a second in release).
//!
//! `cargo run --release -p raggio --example ply_load [LEVEL]` writes the level-LEVEL
//! icosphere (default 8: 1 310 720 triangles) as a binary little-endian PLY with
//! normals to a temporary file, then reads it back with `mesh::ply::load_ply` and
//! builds `geometry::Mesh` (its BVH), printing each time.

use raggio::geometry::Mesh;
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::ply::load_ply;
use std::io::Write;
use std::sync::Arc;
use std::time::Instant;

fn main() {
    let level: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(8);
    let m = icosphere(level).expect("icosphere level");
    let dir = std::env::temp_dir().join(format!("raggio-ply-load-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let path = dir.join("icosphere.ply");
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).expect("create"));
    write!(
        out,
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nproperty float nx\nproperty float ny\n\
         property float nz\nelement face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        m.positions().len(),
        m.triangle_count()
    )
    .expect("write");
    let normals = m.normals().expect("icosphere normals");
    for (p, n) in m.positions().iter().zip(normals) {
        for c in p.iter().chain(n) {
            out.write_all(&c.to_le_bytes()).expect("write");
        }
    }
    for t in m.indices() {
        out.write_all(&[3]).expect("write");
        for i in t {
            out.write_all(&i.to_le_bytes()).expect("write");
        }
    }
    drop(out);
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let start = Instant::now();
    let (loaded, _) = load_ply(&path).expect("load");
    let read = start.elapsed();
    let start = Instant::now();
    let mesh = Mesh::new(Arc::new(loaded), true);
    // The hierarchy is built on first use; here, now.
    mesh.blas();
    let build = start.elapsed();
    println!(
        "{} triangles, {:.1} MB file: read {:.3} s, BVH {:.3} s, memory {:.1} B/triangle",
        mesh.triangles().triangle_count(),
        bytes as f64 / 1e6,
        read.as_secs_f64(),
        build.as_secs_f64(),
        mesh.memory_bytes() as f64 / mesh.triangles().triangle_count() as f64
    );
    let _ = std::fs::remove_dir_all(&dir);
}
