//! What several test files share: the rays of the watertightness tests (Woop, Benthin
//! and Wald 2013 promise that no ray slips between the triangles of a closed mesh).

// Each test crate uses its own part of this module.
#![allow(dead_code)]

use raggio::math::Vec3;
use raggio::mesh::TriangleMesh;
use raggio::ray::Ray;
use raggio::sampling::mapping::uniform_sphere;
use raggio::sampling::Pcg32;

/// Vertex `i` of `m` in f64.
pub fn vertex(m: &TriangleMesh, i: u32) -> Vec3 {
    let p = m.positions()[i as usize];
    Vec3::new(p[0].into(), p[1].into(), p[2].into())
}

/// A uniformly random point in the ball of radius `r` (rejection from the cube).
pub fn in_ball(rng: &mut Pcg32, r: f64) -> Vec3 {
    loop {
        let p = Vec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 2.0 - Vec3::splat(1.0);
        if p.length_squared() <= 1.0 {
            return p * r;
        }
    }
}

/// Every undirected edge of `m` once, as (lower, higher) vertex index, sorted.
pub fn edge_list(m: &TriangleMesh) -> Vec<(u32, u32)> {
    let mut edges: Vec<(u32, u32)> = m
        .indices()
        .iter()
        .flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)])
        .map(|(p, q)| (p.min(q), p.max(q)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// `n` rays from inside an icosphere (every tenth from its centre, the others from the
/// ball of radius 0.9, inside a level-1 icosphere's inradius ≈ 0.934), aimed in turn
/// exactly at a vertex, exactly at an edge's midpoint (exact in f64 for f32 ends) and
/// anywhere. Always the same rays for the same mesh and `n`.
pub fn rays_from_inside(m: &TriangleMesh, n: u32) -> impl Iterator<Item = Ray> + '_ {
    let n_vertices = m.positions().len() as u32;
    let edges = edge_list(m);
    let mut rng = Pcg32::new(2013, 1);
    (0..n).map(move |i| {
        let o = if i % 10 == 0 {
            Vec3::ZERO
        } else {
            in_ball(&mut rng, 0.9)
        };
        let target = match i % 3 {
            0 => vertex(m, rng.next_u32() % n_vertices),
            1 => {
                let (a, b) = edges[rng.next_u32() as usize % edges.len()];
                (vertex(m, a) + vertex(m, b)) * 0.5
            }
            _ => o + uniform_sphere([rng.next_f64(), rng.next_f64()]),
        };
        Ray::new(o, target - o)
    })
}
