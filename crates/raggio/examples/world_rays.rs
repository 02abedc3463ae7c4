//! The world's queries one ray at a time against its batches (packets of eight
//! coherent rays through the scene accelerator): `World::nearest_t` against
//! `World::nearest_many` on a camera's rays, and `World::occluded` against
//! `World::occluded_many` on the shadow rays from their hits towards a point light,
//! with the answers compared ray by ray.
//!
//! `cargo run --release -p raggio --example world_rays [LEVEL] [WIDTH] [FRAME]`: a
//! level-LEVEL icosphere (default 8: 1 310 720 triangles, radius 1) above a plane,
//! WIDTH × WIDTH·9/16 orthographic rays (default 960) over a view FRAME units wide
//! (default 4.8, bench case 3's; 1.4 puts the sphere in every pixel), row by row as a
//! tile's, batches of one row; on the calling thread. Prints the rate of each way
//! (wall time, best of 3) and whether the answers agree.

use raggio::color::Color;
use raggio::geometry::{Geometry, Mesh, Plane};
use raggio::material::{Flat, Material};
use raggio::math::Vec3;
use raggio::mesh::icosphere::icosphere;
use raggio::ray::Ray;
use raggio::world::{NearestHit, Object, World};
use std::sync::Arc;
use std::time::Instant;

/// The best of three runs of `f`, in seconds.
fn best(mut f: impl FnMut()) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let level: u32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(8);
    let width: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(960);
    let height = width * 9 / 16;
    let mesh = Arc::new(Mesh::new(Arc::new(icosphere(level).expect("level")), true));
    let plane = Plane::new(Vec3::new(0.0, -1.5, 0.0), Vec3::new(0.0, 1.0, 1.0)).unwrap();
    let objects = [Geometry::Mesh(mesh), Geometry::Plane(plane)]
        .into_iter()
        .map(|geometry| Object {
            geometry,
            material: 0,
        })
        .collect();
    let flat = Material::Flat(Flat {
        color: Color::WHITE.into(),
    });
    let world = World::new(objects, vec![flat]);
    let frame: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(4.8);
    let pixel = frame / width as f64;
    let rays: Vec<Ray> = (0..width * height)
        .map(|k| {
            let (i, j) = ((k % width) as f64, (k / width) as f64);
            let x = (i + 0.5 - width as f64 / 2.0) * pixel;
            let y = (height as f64 / 2.0 - j - 0.5) * pixel;
            Ray::new(Vec3::new(x, y, 10.0), Vec3::new(0.0, 0.0, -1.0))
        })
        .collect();
    let n = rays.len() as f64;
    let mut one = vec![None; rays.len()];
    let t_one = best(|| {
        for (o, r) in one.iter_mut().zip(&rays) {
            *o = world.nearest_t(r, f64::INFINITY);
        }
    });
    let mut many = vec![None; rays.len()];
    let t_many = best(|| {
        for (o, r) in many.chunks_mut(width).zip(rays.chunks(width)) {
            world.nearest_many(r, f64::INFINITY, o);
        }
    });
    let bits =
        |h: &Option<NearestHit>| h.map(|(t, i, p)| (t.to_bits(), i, p.index, p.barycentrics));
    let same = one.iter().zip(&many).all(|(a, b)| bits(a) == bits(b));
    println!(
        "{} triangles, {n} camera rays: one by one {:.2} Mrays/s, batches {:.2} Mrays/s; \
         same hits: {same}",
        20 * 4usize.pow(level),
        n / t_one / 1e6,
        n / t_many / 1e6
    );
    // Shadow rays from the hit points towards a point light (no offset: a flat
    // material's hit points, for timing only).
    let light = Vec3::new(2.0, 2.0, 4.0);
    let (mut shadow, mut t_max) = (Vec::new(), Vec::new());
    for (r, h) in rays.iter().zip(&one) {
        if let Some((t, _, _)) = h {
            let p = r.origin + r.direction * *t;
            let d = light - p;
            let p = p + d * 1e-6;
            shadow.push(Ray::new(p, d));
            t_max.push(1.0 - 2e-6);
        }
    }
    let m = shadow.len() as f64;
    let mut a = vec![false; shadow.len()];
    let t_a = best(|| {
        for ((o, r), &t) in a.iter_mut().zip(&shadow).zip(&t_max) {
            *o = world.occluded(r, t);
        }
    });
    let mut b = vec![false; shadow.len()];
    let t_b = best(|| {
        for ((o, r), t) in b
            .chunks_mut(width)
            .zip(shadow.chunks(width))
            .zip(t_max.chunks(width))
        {
            world.occluded_many(r, t, o);
        }
    });
    println!(
        "{m} shadow rays: one by one {:.2} Mrays/s, batches {:.2} Mrays/s; same answers: {}",
        m / t_a / 1e6,
        m / t_b / 1e6,
        a == b
    );
}
