//! The world's one accelerator over the scene (`world.rs`, `accel/mesh_accel.rs`):
//! many small meshes, spheres, rectangles, instanced meshes and planes in one world
//! give, ray by ray and in batches (packets), the hits of brute force over every
//! object: the same `t` bit for bit, the same object and part, the first object on an
//! exact tie, and the same shadow-ray answers.

use raggio::color::Color;
use raggio::geometry::{Geometry, Instance, Mesh, Part, Plane, Rectangle, Shape, Sphere};
use raggio::material::{Flat, Material};
use raggio::math::{Transform, Vec3};
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::{RayTri, TriangleMesh};
use raggio::ray::Ray;
use raggio::world::{NearestHit, Object, World};
use std::sync::Arc;

/// A 64-bit LCG (Knuth's MMIX constants): uniform in `[lo, hi)`.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// An icosphere of `level` scaled by `r` and moved to `c`, in world space.
fn ball_mesh(level: u32, c: Vec3, r: f32) -> Arc<Mesh> {
    let m = icosphere(level).unwrap();
    let positions = m
        .positions()
        .iter()
        .map(|p| {
            [
                p[0] * r + c.x as f32,
                p[1] * r + c.y as f32,
                p[2] * r + c.z as f32,
            ]
        })
        .collect();
    let m = TriangleMesh::new(positions, None, None, m.indices().to_vec())
        .unwrap()
        .0;
    Arc::new(Mesh::new(Arc::new(m), false))
}

fn world_of(geoms: Vec<Geometry>) -> World {
    let objects = geoms
        .into_iter()
        .map(|geometry| Object {
            geometry,
            material: 0,
        })
        .collect();
    World::new(
        objects,
        vec![Material::Flat(Flat {
            color: Color::WHITE.into(),
        })],
    )
}

/// The nearest hit over all objects, each tested on its own (a mesh triangle by
/// triangle): the smallest `(t, object, part)`, with a mesh triangle's barycentrics.
fn brute(w: &World, ray: &Ray, t_max: f64) -> Option<NearestHit> {
    let eps = w.epsilon;
    let mut best: Option<NearestHit> = None;
    let mut offer = |t: f64, i: usize, part: Part| {
        let key = (t, i, part.index);
        if best.is_none_or(|(bt, bi, bp)| key < (bt, bi, bp.index)) && t <= t_max {
            best = Some((t, i, part));
        }
    };
    for (i, o) in w.objects().iter().enumerate() {
        match &o.geometry {
            Geometry::Mesh(m) => {
                let Some(rt) = RayTri::new(ray) else { continue };
                let tris = m.triangles();
                for tri in 0..tris.triangle_count() {
                    let [a, b, c] = tris.vertices(tri);
                    if let Some(h) = rt.intersect(a, b, c, eps, t_max) {
                        let part = Part {
                            index: tri as u32,
                            barycentrics: Some(h.b),
                        };
                        offer(h.t, i, part);
                    }
                }
            }
            g => {
                if let Some((t, part)) = g.hit_part(ray, eps, t_max) {
                    offer(t, i, Part::of(part));
                }
            }
        }
    }
    best
}

/// Whether any object blocks the ray, each tested on its own.
fn brute_occluded(w: &World, ray: &Ray, t_max: f64) -> bool {
    w.objects()
        .iter()
        .any(|o| o.geometry.occludes(ray, w.epsilon, t_max))
}

/// A hit's bits: a mesh triangle's barycentrics, which the world keeps for its
/// surface, must be the watertight test's, bit for bit.
type HitBits = (u64, usize, u32, Option<[u64; 3]>);

fn bits(h: Option<NearestHit>) -> Option<HitBits> {
    h.map(|(t, i, p)| {
        let b = p.barycentrics.map(|b| b.map(f64::to_bits));
        (t.to_bits(), i, p.index, b)
    })
}

/// Twelve small meshes, thirty spheres, rectangles, two instances of a shared mesh,
/// and two planes: far more than `LINEAR_MAX`, so all bounded objects go into one
/// accelerator (and the mesh objects build no hierarchy of their own).
fn mixed_scene(seed: u64) -> World {
    let mut rng = Lcg(seed);
    let mut g = Vec::new();
    g.push(Geometry::Plane(
        Plane::new(Vec3::new(0.0, -3.0, 0.0), Vec3::Y).unwrap(),
    ));
    for k in 0..12 {
        let c = Vec3::new(
            rng.next(-4.0, 4.0),
            rng.next(-2.0, 2.0),
            rng.next(-4.0, 4.0),
        );
        g.push(Geometry::Mesh(ball_mesh(
            k % 3,
            c,
            rng.next(0.3, 1.2) as f32,
        )));
        let s = Vec3::new(
            rng.next(-4.0, 4.0),
            rng.next(-2.0, 2.0),
            rng.next(-4.0, 4.0),
        );
        g.push(Geometry::Sphere(Sphere::new(s, rng.next(0.1, 0.8))));
        if k % 4 == 0 {
            let p = Vec3::new(
                rng.next(-4.0, 4.0),
                rng.next(-2.0, 2.0),
                rng.next(-4.0, 4.0),
            );
            let r = Rectangle::new(p, Vec3::new(1.5, 0.0, 0.3), Vec3::new(0.0, 1.0, 0.2));
            g.push(Geometry::Rectangle(Box::new(r.unwrap())));
        }
    }
    let shared = Arc::new(Geometry::Mesh(ball_mesh(2, Vec3::ZERO, 1.0)));
    for k in 0..2 {
        let t = Transform::scale(Vec3::new(0.7, 1.3, 0.9))
            .unwrap()
            .then(&Transform::translate(Vec3::new(
                2.5 * k as f64 - 1.0,
                2.5,
                -1.0,
            )));
        g.push(Geometry::Instance(Box::new(Instance::new(
            shared.clone(),
            t,
        ))));
    }
    for _ in 0..18 {
        let s = Vec3::new(
            rng.next(-4.0, 4.0),
            rng.next(-2.0, 2.0),
            rng.next(-4.0, 4.0),
        );
        g.push(Geometry::Sphere(Sphere::new(s, rng.next(0.1, 0.8))));
    }
    g.push(Geometry::Plane(
        Plane::new(Vec3::new(0.0, 0.0, -9.0), Vec3::Z).unwrap(),
    ));
    world_of(g)
}

/// A pinhole's `n × n` rays from `eye` towards `at`, row by row.
fn pinhole(eye: Vec3, at: Vec3, n: usize, half: f64) -> Vec<Ray> {
    let fwd = (at - eye).normalize();
    let right = fwd.cross(Vec3::Y).normalize();
    let up = right.cross(fwd);
    let s = |k: usize| ((k as f64 + 0.5) / n as f64 * 2.0 - 1.0) * half;
    (0..n * n)
        .map(|k| Ray::new(eye, fwd + right * s(k % n) - up * s(k / n)))
        .collect()
}

#[test]
fn mixed_scene_agrees_with_brute_force_ray_by_ray_and_in_packets() {
    for seed in [0x5eed, 1, 2] {
        agrees_with_brute_force(&mixed_scene(seed));
    }
}

/// Every ray's hit and shadow answer, alone and in batches, against brute force.
fn agrees_with_brute_force(w: &World) {
    // Meshes placed directly in the world are in the scene's accelerator: none built
    // a hierarchy of its own.
    for o in w.objects() {
        if let Geometry::Mesh(m) = &o.geometry {
            assert!(!m.has_blas(), "a world mesh built its own BLAS");
        }
    }
    let mut rays = pinhole(Vec3::new(1.0, 2.0, 12.0), Vec3::ZERO, 48, 0.7);
    rays.extend(pinhole(
        Vec3::new(0.2, 0.1, 0.3),
        Vec3::new(1.0, 0.0, 0.0),
        24,
        2.0,
    ));
    let mut rng = Lcg(7);
    for _ in 0..3000 {
        let o = Vec3::new(
            rng.next(-6.0, 6.0),
            rng.next(-2.5, 4.0),
            rng.next(-6.0, 6.0),
        );
        let d = Vec3::new(
            rng.next(-1.0, 1.0),
            rng.next(-1.0, 1.0),
            rng.next(-1.0, 1.0),
        );
        rays.push(Ray::new(o, d));
    }
    let mut kinds = std::collections::BTreeSet::new();
    for t_max in [f64::INFINITY, 9.0] {
        let mut many = vec![None; rays.len()];
        w.nearest_many(&rays, t_max, &mut many);
        let mut shadow = vec![false; rays.len()];
        let t_maxes = vec![t_max; rays.len()];
        w.occluded_many(&rays, &t_maxes, &mut shadow);
        for (k, ray) in rays.iter().enumerate() {
            let want = brute(w, ray, t_max);
            let got = w.nearest_t(ray, t_max);
            assert_eq!(bits(got), bits(want), "ray {k} {ray:?}");
            assert_eq!(bits(many[k]), bits(want), "batch, ray {k} {ray:?}");
            let blocked = brute_occluded(w, ray, t_max);
            assert_eq!(w.occluded(ray, t_max), blocked, "ray {k} {ray:?}");
            assert_eq!(shadow[k], blocked, "batch, ray {k} {ray:?}");
            if let Some((t, i, part)) = got.filter(|(_, _, p)| p.barycentrics.is_some()) {
                // The surface built from the barycentrics the search kept is the one
                // the triangle's test found again gives, bit for bit.
                let again = w.hit_at(ray, t, i, Part::of(part.index));
                assert_eq!(w.hit_at(ray, t, i, part), again, "ray {k} {ray:?}");
            }
            if let Some((_, i, _)) = want {
                let kind = match &w.objects()[i].geometry {
                    Geometry::Mesh(_) => "mesh",
                    Geometry::Sphere(_) => "sphere",
                    Geometry::Plane(_) => "plane",
                    Geometry::Rectangle(_) => "rectangle",
                    Geometry::Instance(_) => "instance",
                    _ => "other",
                };
                kinds.insert(kind);
            }
        }
    }
    // Every kind of object was hit somewhere (the test can see each path).
    let all = ["instance", "mesh", "plane", "rectangle", "sphere"];
    assert_eq!(kinds.into_iter().collect::<Vec<_>>(), all);
}

/// Exact ties between objects at the same `t`: the same mesh twice, a rectangle and a
/// plane on a mesh's face, in either order, with other objects so that the
/// accelerator holds them; the first object in the scene wins, as when tested one by
/// one; within a mesh, the triangle with the smaller number.
#[test]
fn exact_ties_go_to_the_first_object() {
    // A flat square of two triangles at z = 0, its diagonal from (0,0) to (1,1).
    let square = || {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let m = TriangleMesh::new(p, None, None, vec![[0, 1, 2], [0, 2, 3]]).unwrap();
        Geometry::Mesh(Arc::new(Mesh::new(Arc::new(m.0), false)))
    };
    let rect = || {
        let r = Rectangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
        Geometry::Rectangle(Box::new(r))
    };
    let plane = || Geometry::Plane(Plane::new(Vec3::ZERO, Vec3::Z).unwrap());
    let filler = |n: usize| {
        (0..n).map(|k| Geometry::Sphere(Sphere::new(Vec3::new(k as f64, 5.0, 5.0), 0.2)))
    };
    let down = Ray::new(Vec3::new(0.3, 0.6, 2.0), Vec3::new(0.0, 0.0, -1.0));
    // Through the shared diagonal: both triangles at the same t.
    let diag = Ray::new(Vec3::new(0.5, 0.5, 2.0), Vec3::new(0.0, 0.0, -1.0));
    let cases: Vec<(Vec<Geometry>, usize)> = vec![
        (vec![square(), square()], 0),
        (vec![rect(), square()], 0),
        (vec![square(), rect()], 0),
        (vec![plane(), square()], 0),
        (vec![square(), plane()], 0),
        (
            vec![
                Geometry::Sphere(Sphere::new(Vec3::new(9.0, 9.0, 9.0), 0.1)),
                square(),
                square(),
            ],
            1,
        ),
    ];
    for (geoms, first) in cases {
        let mut g: Vec<Geometry> = filler(10).collect();
        let at = g.len();
        g.extend(geoms);
        let w = world_of(g);
        for ray in [down, diag] {
            let hit = w.nearest_t(&ray, f64::INFINITY).expect("the square is hit");
            assert_eq!((hit.0, hit.1), (2.0, at + first), "{ray:?}");
            assert_eq!(bits(Some(hit)), bits(brute(&w, &ray, f64::INFINITY)));
            let mut many = [None; 9];
            w.nearest_many(&[ray; 9], f64::INFINITY, &mut many);
            assert!(many.iter().all(|&m| bits(m) == bits(Some(hit))));
        }
        // The diagonal's tie inside the mesh: triangle 0 (when a mesh wins).
        let hit = w.nearest_t(&diag, f64::INFINITY).unwrap();
        if matches!(w.objects()[hit.1].geometry, Geometry::Mesh(_)) {
            assert_eq!(hit.2.index, 0);
        }
    }
}

/// Instances of one mesh, many of them (the accelerator is their TLAS), and the
/// mesh's own hierarchy built once, at world build time, and shared.
#[test]
fn instanced_meshes_share_one_blas_under_the_scene_accelerator() {
    let mesh = ball_mesh(2, Vec3::ZERO, 1.0);
    let shared = Arc::new(Geometry::Mesh(mesh.clone()));
    let mut g = Vec::new();
    for k in 0..20 {
        let t = Transform::rotate(Vec3::new(1.0, 2.0, 0.5), 17.0 * k as f64)
            .unwrap()
            .then(&Transform::translate(Vec3::new(
                (k % 5) as f64 * 2.2 - 4.4,
                (k / 5) as f64 * 2.2 - 3.3,
                0.0,
            )));
        g.push(Geometry::Instance(Box::new(Instance::new(
            shared.clone(),
            t,
        ))));
    }
    let w = world_of(g);
    assert!(
        mesh.has_blas(),
        "the instanced mesh's BLAS is built with the world"
    );
    let rays = pinhole(Vec3::new(0.5, 0.3, 15.0), Vec3::ZERO, 40, 0.45);
    let mut many = vec![None; rays.len()];
    w.nearest_many(&rays, f64::INFINITY, &mut many);
    let mut hits = 0;
    for (ray, m) in rays.iter().zip(many) {
        let want = brute(&w, ray, f64::INFINITY);
        assert_eq!(bits(w.nearest_t(ray, f64::INFINITY)), bits(want));
        assert_eq!(bits(m), bits(want));
        hits += usize::from(want.is_some());
    }
    assert!(hits > 100);
}

/// A world with only meshes (no custom primitive) and rays that the triangle test
/// rejects: no hit, no panic; a sphere among them is still found by such a ray's
/// own test where it can be.
#[test]
fn degenerate_rays_through_the_scene_accelerator() {
    let g = (0..10)
        .map(|k| Geometry::Mesh(ball_mesh(1, Vec3::new(k as f64 * 3.0, 0.0, 0.0), 1.0)))
        .chain([Geometry::Sphere(Sphere::new(Vec3::ZERO, 5.0))])
        .collect();
    let w = world_of(g);
    for ray in [
        Ray::new(Vec3::ZERO, Vec3::ZERO),
        Ray::new(Vec3::new(f64::NAN, 0.0, 0.0), Vec3::X),
        Ray::new(Vec3::ZERO, Vec3::new(f64::INFINITY, 0.0, 0.0)),
    ] {
        assert_eq!(
            bits(w.nearest_t(&ray, f64::INFINITY)),
            bits(brute(&w, &ray, f64::INFINITY))
        );
        assert_eq!(w.occluded(&ray, 10.0), brute_occluded(&w, &ray, 10.0));
    }
}

/// The shadow rays from hit points of the mixed scenes towards eight samples of a
/// light, as one batch (`World::visible_many`, packets through the accelerator) and
/// one by one (`World::visible`): the same answers and the same ray counts. The
/// samples spread from a square light so that some rays are blocked and some not.
#[test]
fn shadow_ray_batches_agree_with_single_shadow_rays() {
    use raggio::ray::RayStats;
    for seed in 1..=3 {
        let w = mixed_scene(seed);
        let rays = pinhole(Vec3::new(1.0, 2.0, 12.0), Vec3::ZERO, 24, 0.7);
        let (mut blocked, mut open) = (0, 0);
        for ray in &rays {
            let Some(h) = w.nearest_hit(ray, f64::INFINITY) else {
                continue;
            };
            let p = h.surface.point;
            let (mut wi, mut dist) = (Vec::new(), Vec::new());
            for k in 0..8 {
                let light = Vec3::new(
                    -3.0 + f64::from(k % 4) * 2.0,
                    6.0,
                    -1.0 + f64::from(k / 4) * 2.0,
                );
                let d = light - p;
                wi.push(d.normalize());
                dist.push(if k == 7 { f64::INFINITY } else { d.length() });
            }
            let (mut one, mut many) = (RayStats::default(), RayStats::default());
            let want: Vec<bool> = wi
                .iter()
                .zip(&dist)
                .map(|(&wi, &d)| w.visible(&h.surface, h.object, wi, d, &mut one))
                .collect();
            let mut got = vec![false; wi.len()];
            w.visible_many(&h.surface, h.object, &wi, &dist, &mut got, &mut many);
            assert_eq!(got, want, "seed {seed}, from {p:?} on object {}", h.object);
            assert_eq!(one, many, "ray counts");
            blocked += want.iter().filter(|v| !**v).count();
            open += want.iter().filter(|v| **v).count();
        }
        assert!(
            blocked > 20 && open > 20,
            "seed {seed}: {blocked} blocked, {open} open"
        );
    }
}
