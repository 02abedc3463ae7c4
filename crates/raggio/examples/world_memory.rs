//! Memory of a world holding one large mesh: the mesh's arrays and the world's index
//! (the scene accelerator) per triangle, and the process's resident set.
//!
//! `cargo run --release -p raggio --example world_memory [LEVEL]` (icosphere level,
//! default 8: 1 310 720 triangles) prints `TriangleMesh::memory_bytes`,
//! `World::index_memory_bytes` and their sum per triangle, and `VmRSS`/`VmHWM` from
//! `/proc/self/status` (Linux) before and after the index is built.

use raggio::color::Color;
use raggio::geometry::{Geometry, Mesh, Plane};
use raggio::material::{Flat, Material};
use raggio::math::Vec3;
use raggio::mesh::icosphere::icosphere;
use raggio::world::{Object, World};
use std::sync::Arc;

/// `VmRSS` and `VmHWM` in MB, if the system reports them.
fn rss() -> String {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let field = |k: &str| {
        s.lines()
            .find(|l| l.starts_with(k))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse::<f64>().ok())
            .map_or("?".to_string(), |kb| format!("{:.1} MB", kb / 1024.0))
    };
    format!("VmRSS {}, VmHWM {}", field("VmRSS:"), field("VmHWM:"))
}

fn main() {
    let level: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(8);
    let m = Arc::new(icosphere(level).expect("icosphere level"));
    let tris = m.triangle_count() as f64;
    println!("{} triangles; mesh loaded: {}", m.triangle_count(), rss());
    let mesh = Arc::new(Mesh::new(m.clone(), true));
    let objects = vec![
        Object {
            geometry: Geometry::Mesh(mesh.clone()),
            material: 0,
        },
        Object {
            geometry: Geometry::Plane(Plane::new(Vec3::new(0.0, -1.5, 0.0), Vec3::Y).unwrap()),
            material: 0,
        },
    ];
    let t = std::time::Instant::now();
    let world = World::new(
        objects,
        vec![Material::Flat(Flat {
            color: Color::WHITE.into(),
        })],
    );
    let build = t.elapsed().as_secs_f64();
    let (mb, ib) = (mesh.memory_bytes(), world.index_memory_bytes());
    println!(
        "index built in {build:.2} s; mesh {:.1} B/triangle, index {:.1} B/triangle, \
         total {:.1} B/triangle; own BLAS built: {}; {}",
        mb as f64 / tris,
        ib as f64 / tris,
        (mb + ib) as f64 / tris,
        mesh.has_blas(),
        rss()
    );
}
