//! Renders the procedural test meshes with the standalone mesh module (before meshes are
//! hooked into scenes): an orthographic view, brute-force watertight intersection, and
//! `0.1 + 0.9 max(0, n·l)` shading with the geometric normal (left: flat facets) and the
//! interpolated vertex normal (right: smooth). Writes `docs/images/meshes-icosphere.png`
//! or the path given as the first argument.
//!
//! `cargo run -p raggio --example mesh_preview [out.png]`

use raggio::film::{Encoding, Film, ImageFormat};
use raggio::math::Vec3;
use raggio::mesh::icosphere::icosphere;
use raggio::ray::Ray;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/images/meshes-icosphere.png".into());
    let mesh = icosphere(2)?;
    let (w, h) = (400u32, 200u32);
    let mut film = Film::new(w, h)?;
    let light = Vec3::new(-1.0, 1.0, 1.5).normalize();
    for row in 0..h {
        for col in 0..w {
            // Two unit-sphere-sized windows side by side, 90 pixels per unit.
            let half = col >= w / 2;
            let x = (f64::from(col % (w / 2)) + 0.5 - 100.0) / 90.0;
            let y = (100.0 - f64::from(row) - 0.5) / 90.0;
            let ray = Ray::new(Vec3::new(x, y, 5.0), Vec3::new(0.0, 0.0, -1.0));
            let c = match mesh.intersect_brute(&ray, 1e-6, f64::INFINITY) {
                Some((tri, hit)) => {
                    let s = mesh.surface_at(&ray, tri, &hit);
                    let n = if half {
                        s.shading_normal
                    } else {
                        s.surface.normal
                    };
                    let v = (0.1 + 0.9 * n.dot(light).max(0.0)) as f32;
                    [v, v * 0.85, v * 0.6]
                }
                None => [0.02, 0.02, 0.05],
            };
            film.pixels_mut()[(row * w + col) as usize] = c;
        }
    }
    std::fs::write(&out, film.encode(ImageFormat::Png, &Encoding::default())?)?;
    println!("wrote {out}");
    Ok(())
}
