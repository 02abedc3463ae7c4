//! Scenes, rays and adapters shared by `benches/bvh.rs` and `examples/bvh_scaling.rs`:
//! the same primitives and rays for raggio's BVH, `obvhs` (BVH2 and CWBVH) and `bvh`,
//! each using the same `f64` primitive test in its callback so that only the hierarchy
//! differs.

#![allow(dead_code)]

#[path = "bvh_walk.rs"]
mod bvh_walk;

use raggio::accel::Bvh;
use raggio::geometry::{Shape, Sphere};
use raggio::math::{Aabb, Vec3};
use raggio::ray::{Ray, EPSILON};
use std::time::Duration;

/// A deterministic uniform [0, 1) stream (64-bit LCG, top 53 bits).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn vec(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next()) * (hi - lo) + Vec3::splat(lo)
    }
}

/// `n` random spheres in the cube [−1, 1]³, radius ∝ n^(−1/3) so that the picture's
/// coverage (and the depth complexity) stays about the same for every n.
pub fn random_spheres(n: usize, seed: u64) -> Vec<Sphere> {
    let mut r = Lcg(seed);
    let radius = 0.5 / (n as f64).cbrt();
    (0..n)
        .map(|_| Sphere::new(r.vec(-1.0, 1.0), radius * (0.5 + r.next())))
        .collect()
}

/// A triangle mesh: shared `f64` vertices and `u32` index triples.
pub struct Mesh {
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// A UV sphere of radius 1 with `stacks × slices` quads (two triangles each; the
    /// poles' degenerate halves are kept, as a mesh importer would).
    pub fn uv_sphere(stacks: u32, slices: u32) -> Mesh {
        let mut vertices = Vec::new();
        for i in 0..=stacks {
            let theta = std::f64::consts::PI * f64::from(i) / f64::from(stacks);
            for j in 0..slices {
                let phi = 2.0 * std::f64::consts::PI * f64::from(j) / f64::from(slices);
                vertices.push(Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                ));
            }
        }
        let mut triangles = Vec::new();
        for i in 0..stacks {
            for j in 0..slices {
                let a = i * slices + j;
                let b = i * slices + (j + 1) % slices;
                let c = a + slices;
                let d = b + slices;
                triangles.push([a, c, b]);
                triangles.push([b, c, d]);
            }
        }
        Mesh {
            vertices,
            triangles,
        }
    }

    pub fn bytes(&self) -> usize {
        self.vertices.len() * std::mem::size_of::<Vec3>()
            + self.triangles.len() * std::mem::size_of::<[u32; 3]>()
    }

    pub fn corners(&self, i: usize) -> [Vec3; 3] {
        let t = self.triangles[i];
        [
            self.vertices[t[0] as usize],
            self.vertices[t[1] as usize],
            self.vertices[t[2] as usize],
        ]
    }

    pub fn tri_bounds(&self) -> Vec<Aabb> {
        (0..self.triangles.len())
            .map(|i| {
                let [a, b, c] = self.corners(i);
                Aabb::new(a, a).include(b).include(c)
            })
            .collect()
    }

    /// Möller–Trumbore ("Fast, Minimum Storage Ray/Triangle Intersection", 1997), in
    /// `f64`: the distance of the hit on triangle `i` in `[EPSILON, t_max]`.
    #[inline(always)]
    pub fn hit_t(&self, i: usize, ray: &Ray, t_max: f64) -> Option<f64> {
        let [a, b, c] = self.corners(i);
        let e1 = b - a;
        let e2 = c - a;
        let p = ray.direction.cross(e2);
        let det = e1.dot(p);
        if det == 0.0 {
            return None;
        }
        let inv = 1.0 / det;
        let s = ray.origin - a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = ray.direction.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = e2.dot(q) * inv;
        (t >= EPSILON && t <= t_max).then_some(t)
    }
}

/// An `res × res` orthographic grid of parallel rays looking down −z over [−1.1, 1.1]²
/// (coherent, like primary rays).
pub fn coherent_rays(res: u32) -> Vec<Ray> {
    let mut v = Vec::new();
    for y in 0..res {
        for x in 0..res {
            let px = -1.1 + 2.2 * (f64::from(x) + 0.5) / f64::from(res);
            let py = -1.1 + 2.2 * (f64::from(y) + 0.5) / f64::from(res);
            v.push(Ray::new(Vec3::new(px, py, 3.0), Vec3::new(0.0, 0.0, -1.0)));
        }
    }
    v
}

/// Rays from random points in [−1.5, 1.5]³ in uniformly random directions (incoherent,
/// like diffuse bounces).
pub fn random_rays(n: usize, seed: u64) -> Vec<Ray> {
    let mut r = Lcg(seed);
    (0..n)
        .map(|_| {
            let o = r.vec(-1.5, 1.5);
            let d = loop {
                let d = r.vec(-1.0, 1.0);
                let l = d.length();
                if l > 1e-3 && l <= 1.0 {
                    break d / l;
                }
            };
            Ray::new(o, d)
        })
        .collect()
}

/// The three hierarchies built over the same boxes.
pub enum Which {
    Raggio(Bvh),
    ObvhsBvh2(obvhs::bvh2::Bvh2),
    ObvhsCwbvh(obvhs::cwbvh::CwBvh),
    BvhCrate(bvh::bvh::Bvh<f32, 3>, Vec<BvhShape>),
}

pub const NAMES: [&str; 4] = ["raggio", "obvhs bvh2", "obvhs cwbvh", "bvh 0.12"];

struct ObBox(obvhs::aabb::Aabb);
impl obvhs::Boundable for ObBox {
    fn aabb(&self) -> obvhs::aabb::Aabb {
        self.0
    }
}

fn ob_box(b: &Aabb) -> obvhs::aabb::Aabb {
    // f32 rounded to nearest; nudged out a little so no hit is lost to rounding.
    let pad = |x: f64| (x.abs() * 1e-6 + 1e-30) as f32;
    obvhs::aabb::Aabb::new(
        glam::Vec3A::new(
            b.min.x as f32 - pad(b.min.x),
            b.min.y as f32 - pad(b.min.y),
            b.min.z as f32 - pad(b.min.z),
        ),
        glam::Vec3A::new(
            b.max.x as f32 + pad(b.max.x),
            b.max.y as f32 + pad(b.max.y),
            b.max.z as f32 + pad(b.max.z),
        ),
    )
}

pub struct BvhShape {
    aabb: bvh::aabb::Aabb<f32, 3>,
    node: usize,
    pub index: usize,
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

/// Builds hierarchy `which` (0..4, as in [`NAMES`]) over `boxes` on the current rayon
/// pool.
pub fn build(which: usize, boxes: &[Aabb]) -> Which {
    match which {
        0 => Which::Raggio(Bvh::build(boxes)),
        1 | 2 => {
            let prims: Vec<ObBox> = boxes.iter().map(|b| ObBox(ob_box(b))).collect();
            let mut t = Duration::default();
            let params = obvhs::BvhBuildParams::medium_build();
            if which == 1 {
                Which::ObvhsBvh2(obvhs::bvh2::builder::build_bvh2(&prims, params, &mut t))
            } else {
                Which::ObvhsCwbvh(obvhs::cwbvh::builder::build_cwbvh(&prims, params, &mut t))
            }
        }
        _ => {
            let mut shapes: Vec<BvhShape> = boxes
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
            Which::BvhCrate(b, shapes)
        }
    }
}

impl Which {
    /// The nearest hit's distance, with `hit(prim, ray, t_max)` the primitive test.
    #[inline]
    pub fn nearest(
        &self,
        ray: &Ray,
        hit: &impl Fn(usize, &Ray, f64) -> Option<f64>,
    ) -> Option<f64> {
        match self {
            Which::Raggio(b) => bvh_walk::nearest(b, ray, EPSILON, f64::INFINITY, |i, r, tm| {
                hit(i as usize, r, tm)
            })
            .map(|(_, t)| t),
            Which::ObvhsBvh2(b) => {
                let r = ob_ray(ray);
                let mut h = obvhs::ray::RayHit::none();
                let mut best = f64::INFINITY;
                b.ray_traverse(r, &mut h, |_, id| {
                    match hit(b.primitive_indices[id] as usize, ray, best) {
                        Some(t) => {
                            best = t;
                            t as f32
                        }
                        None => f32::INFINITY,
                    }
                });
                best.is_finite().then_some(best)
            }
            Which::ObvhsCwbvh(b) => {
                let r = ob_ray(ray);
                let mut h = obvhs::ray::RayHit::none();
                let mut best = f64::INFINITY;
                b.ray_traverse(r, &mut h, |_, id| {
                    match hit(b.primitive_indices[id] as usize, ray, best) {
                        Some(t) => {
                            best = t;
                            t as f32
                        }
                        None => f32::INFINITY,
                    }
                });
                best.is_finite().then_some(best)
            }
            Which::BvhCrate(b, shapes) => {
                let r = bvh::ray::Ray::new(
                    nalgebra::Point3::new(
                        ray.origin.x as f32,
                        ray.origin.y as f32,
                        ray.origin.z as f32,
                    ),
                    nalgebra::Vector3::new(
                        ray.direction.x as f32,
                        ray.direction.y as f32,
                        ray.direction.z as f32,
                    ),
                );
                // The crate's allocation-free query visits every box the ray crosses,
                // unordered, with no t_max culling: that is its API.
                let mut best = f64::INFINITY;
                for s in b.traverse_iterator(&r, shapes) {
                    if let Some(t) = hit(s.index, ray, best) {
                        best = t;
                    }
                }
                best.is_finite().then_some(best)
            }
        }
    }
}

fn ob_ray(ray: &Ray) -> obvhs::ray::Ray {
    obvhs::ray::Ray::new(
        glam::Vec3A::new(
            ray.origin.x as f32,
            ray.origin.y as f32,
            ray.origin.z as f32,
        ),
        glam::Vec3A::new(
            ray.direction.x as f32,
            ray.direction.y as f32,
            ray.direction.z as f32,
        ),
        0.0,
        f32::INFINITY,
    )
}

/// Sphere test through the shape's own `hit_t`.
pub fn sphere_hit(spheres: &[Sphere]) -> impl Fn(usize, &Ray, f64) -> Option<f64> + '_ {
    move |i, r, tm| spheres[i].hit_t(r, EPSILON, tm)
}

/// Boxes of spheres, via `Shape::bounds`.
pub fn sphere_boxes(spheres: &[Sphere]) -> Vec<Aabb> {
    spheres.iter().map(|s| s.bounds().unwrap()).collect()
}
