//! Watertightness of the triangle-mesh intersection (Woop, Benthin and Wald 2013) on
//! closed procedural meshes: no ray escapes an icosphere through an edge or a vertex,
//! and rays aimed exactly at shared edges and vertices always hit.

use raggio::math::Vec3;
use raggio::mesh::grid::grid;
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::watertight::moller_trumbore;
use raggio::mesh::{RayTri, TriangleMesh};
use raggio::ray::Ray;
use raggio::sampling::mapping::uniform_sphere;
use raggio::sampling::Pcg32;
use std::collections::HashMap;

mod support;
use support::{edge_list, in_ball, rays_from_inside, vertex};

/// Every undirected edge with the (two) triangles that use it.
fn edges(m: &TriangleMesh) -> HashMap<(u32, u32), Vec<usize>> {
    let mut e: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (t, &[a, b, c]) in m.indices().iter().enumerate() {
        for (p, q) in [(a, b), (b, c), (c, a)] {
            e.entry((p.min(q), p.max(q))).or_default().push(t);
        }
    }
    e
}

#[test]
fn a_million_rays_from_inside_an_icosphere_all_hit() {
    let m = icosphere(1).unwrap();
    let misses = rays_from_inside(&m, 1_000_000)
        .filter(|ray| !m.occludes_brute(ray, 0.0, f64::INFINITY))
        .count();
    assert_eq!(misses, 0, "rays escaped the closed mesh");
}

/// The control for the test above: the same kind of rays, aimed exactly at vertices and
/// edge midpoints, leak through a closed mesh when the intersection is the classic
/// Möller–Trumbore test, so the million-ray test can fail.
#[test]
fn the_leak_test_catches_a_non_watertight_intersector() {
    let m = icosphere(1).unwrap();
    let edge_list: Vec<(u32, u32)> = edge_list(&m);
    let mut rng = Pcg32::new(2013, 2);
    let mut leaks = 0;
    for i in 0..20_000u32 {
        let o = in_ball(&mut rng, 0.9);
        let target = if i % 2 == 0 {
            vertex(&m, rng.next_u32() % m.positions().len() as u32)
        } else {
            let (a, b) = edge_list[rng.next_u32() as usize % edge_list.len()];
            (vertex(&m, a) + vertex(&m, b)) * 0.5
        };
        let ray = Ray::new(o, target - o);
        let hit = (0..m.triangle_count()).any(|t| {
            let [p0, p1, p2] = m.vertices(t);
            moller_trumbore(&ray, p0, p1, p2).is_some_and(|h| h.t > 0.0)
        });
        leaks += u32::from(!hit);
    }
    assert!(leaks > 0, "Möller–Trumbore did not leak");
    eprintln!("Möller–Trumbore: {leaks} of 20000 rays leaked");
}

#[test]
fn rays_through_a_finer_icosphere_hit_at_the_surface() {
    // Level 3 (1280 triangles), fewer rays, checking t as well: the hit lies on the
    // mesh, between the inradius and the unit sphere.
    let m = icosphere(3).unwrap();
    let edge_list: Vec<(u32, u32)> = edge_list(&m);
    let mut rng = Pcg32::new(7, 3);
    for i in 0..3000u32 {
        let o = in_ball(&mut rng, 0.95);
        let target = if i % 2 == 0 {
            vertex(&m, rng.next_u32() % m.positions().len() as u32)
        } else {
            let (a, b) = edge_list[rng.next_u32() as usize % edge_list.len()];
            (vertex(&m, a) + vertex(&m, b)) * 0.5
        };
        let ray = Ray::new(o, target - o);
        let (_, h) = m
            .intersect_brute(&ray, 0.0, f64::INFINITY)
            .unwrap_or_else(|| panic!("ray {i} from {o:?} escaped"));
        let r = ray.at(h.t).length();
        assert!(r > 0.98 && r <= 1.0 + 1e-6, "ray {i}: hit at radius {r}");
    }
}

#[test]
fn rays_from_outside_at_shared_edges_hit_one_or_both_neighbours_consistently() {
    let m = icosphere(2).unwrap();
    let mut rng = Pcg32::new(99, 5);
    for ((a, b), tris) in edges(&m) {
        assert_eq!(tris.len(), 2);
        let (pa, pb) = (vertex(&m, a), vertex(&m, b));
        for k in 1..8 {
            // The midpoint and other exactly representable points inside the edge (only
            // its two triangles are near them; the endpoints are tested below).
            let s = f64::from(k) / 8.0;
            let target = pa + (pb - pa) * s;
            let o = target * 3.0 + uniform_sphere([rng.next_f64(), rng.next_f64()]);
            let ray = Ray::new(o, target - o);
            let rt = RayTri::new(&ray).unwrap();
            let hits: Vec<_> = tris
                .iter()
                .filter_map(|&t| {
                    let [p0, p1, p2] = m.vertices(t);
                    rt.intersect(p0, p1, p2, 0.0, f64::INFINITY)
                })
                .collect();
            assert!(!hits.is_empty(), "edge ({a}, {b}) at {s}: no triangle hit");
            if let [h0, h1] = hits[..] {
                // Both accept the edge: at the same point (to rounding).
                assert!((h0.t - h1.t).abs() <= 1e-12 * h0.t, "{h0:?} vs {h1:?}");
            }
            // The nearest hit of the whole mesh is at the edge, so the front.
            let (_, h) = m.intersect_brute(&ray, 0.0, f64::INFINITY).unwrap();
            assert!((h.t - 1.0).abs() < 1e-6, "t = {}", h.t);
        }
    }
}

#[test]
fn rays_from_outside_at_vertices_hit_a_triangle_of_the_fan_at_the_vertex() {
    let m = icosphere(2).unwrap();
    let mut fans: HashMap<u32, Vec<usize>> = HashMap::new();
    for (t, tri) in m.indices().iter().enumerate() {
        for &v in tri {
            fans.entry(v).or_default().push(t);
        }
    }
    let mut rng = Pcg32::new(4, 4);
    for (v, fan) in fans {
        assert!(fan.len() == 5 || fan.len() == 6);
        let p = vertex(&m, v);
        for _ in 0..20 {
            let o = p * 3.0 + uniform_sphere([rng.next_f64(), rng.next_f64()]);
            let ray = Ray::new(o, p - o);
            let rt = RayTri::new(&ray).unwrap();
            let hit = fan.iter().find_map(|&t| {
                let [p0, p1, p2] = m.vertices(t);
                rt.intersect(p0, p1, p2, 0.0, f64::INFINITY)
            });
            let h = hit.unwrap_or_else(|| panic!("vertex {v}: no triangle of its fan hit"));
            assert!((ray.at(h.t) - p).length() < 1e-12);
        }
    }
}

#[test]
fn rays_at_vertices_of_a_grid_hit_some_triangle_of_the_fan() {
    // Interior grid vertices at i/7, j/5 (rounded to f32), from many directions.
    let m = grid(7, 5).unwrap();
    let mut rng = Pcg32::new(5, 8);
    for (i, p) in m.positions().iter().enumerate() {
        let v = Vec3::new(p[0].into(), p[1].into(), p[2].into());
        if v.x == 0.0 || v.y == 0.0 || v.x == 1.0 || v.y == 1.0 {
            continue;
        }
        for _ in 0..50 {
            let mut d = uniform_sphere([rng.next_f64(), rng.next_f64()]);
            if d.z.abs() < 0.05 {
                continue;
            }
            if d.z > 0.0 {
                d = -d;
            }
            let ray = Ray::new(v - d * 2.0, d);
            let (_, h) = m
                .intersect_brute(&ray, 0.0, f64::INFINITY)
                .unwrap_or_else(|| panic!("vertex {i}: ray {ray:?} passed through"));
            assert!((h.t - 2.0).abs() < 1e-9);
        }
    }
}

#[test]
fn memory_per_triangle_leaves_room_for_the_bvh() {
    // Positions and normals as f32 (12 B each per vertex, ~½ vertex per triangle) and
    // u32 indices (12 B per triangle): 24 B per triangle on a closed mesh, leaving
    // 40 B of the 64-byte budget for the BVH.
    let m = icosphere(4).unwrap();
    let per_triangle = m.memory_bytes() as f64 / m.triangle_count() as f64;
    let v = m.positions().len() as f64;
    let expected = (12.0 * v * 2.0 + 12.0 * m.triangle_count() as f64) / m.triangle_count() as f64;
    assert_eq!(per_triangle, expected);
    assert!(per_triangle <= 24.01, "{per_triangle} B per triangle");
}
