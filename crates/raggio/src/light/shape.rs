//! Objects that emit: any object with the key `emission` is an area light (pbrt-v4
//! §12.2.1 `DiffuseAreaLight` over its shape; Mitsuba 3's `area` emitter attached to a
//! shape). Spheres are sampled by the solid angle they subtend, every other shape
//! uniformly by area (pbrt-v4 §6.1–§6.5), through an instance's transform when placed.

use super::area::{sample_sphere_cone, sphere_cone_pdf};
use super::{Illuminate, LiSample, LightSample};
use crate::color::Color;
use crate::geometry::{AaBox, Annulus, Cone, Disk, Geometry, Mesh, Sphere, Torus};
use crate::math::{Onb, Point3, Transform, Vec3};
use crate::sampling::distribution::Distribution1D;
use crate::sampling::mapping::sample_uniform_triangle;
use std::f64::consts::PI;
use std::sync::Arc;

/// The emission of object `object`: radiance `radiance` from the front side of its
/// surface (the side its outward geometric normal points to).
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeLight {
    /// The index of the emitting object in the world.
    pub object: usize,
    /// The emitted radiance `Le`.
    pub radiance: Color,
    /// How points (or directions) on the shape are drawn.
    pub sampler: ShapeSampler,
}

/// How a [`ShapeLight`] draws points of its shape.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeSampler {
    /// A sphere not under a transform: directions uniform in the cone it subtends
    /// (pbrt-v4 §6.2.4), shared with [`super::AreaLight`]'s spheres.
    SphereCone(Sphere),
    /// Points uniform over the area of the surface, carried to the world by `transform`
    /// when there is one.
    Area {
        /// The surface in its own space.
        surface: AreaSurface,
        /// Object to world, for instances (boxed: two matrices).
        transform: Option<Box<Transform>>,
    },
}

/// A surface sampled uniformly by area: a set of patches, or a triangle mesh, each
/// part drawn in proportion to its area (pbrt-v4 §12.2.1 samples a mesh's triangles
/// by area the same way, via one light per triangle and a power light sampler).
#[derive(Clone, Debug, PartialEq)]
pub enum AreaSurface {
    /// Patches of simple shapes, with the distribution of their areas.
    Patches(Vec<Patch>, Distribution1D, f64),
    /// A triangle mesh, with the distribution of its triangles' areas.
    Mesh(Arc<Mesh>, Distribution1D, f64),
}

/// A piece of surface that can be sampled exactly uniformly by area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Patch {
    /// A triangle `v0 + b1 e1 + b2 e2`, normal along `e1 × e2`.
    Triangle {
        /// The first vertex.
        v0: Point3,
        /// The edge to the second vertex.
        e1: Vec3,
        /// The edge to the third vertex.
        e2: Vec3,
    },
    /// A parallelogram `p0 + s a + t b`, with its outward unit normal `n`.
    Parallelogram {
        /// The corner.
        p0: Point3,
        /// The first edge.
        a: Vec3,
        /// The second edge.
        b: Vec3,
        /// The outward unit normal.
        n: Vec3,
    },
    /// A disk.
    Disk(Disk),
    /// A ring.
    Annulus(Annulus),
    /// The side of a cylinder about y of radius `r` between `y0` and `y1`.
    CylinderSide {
        /// The bottom.
        y0: f64,
        /// The top.
        y1: f64,
        /// The radius.
        r: f64,
    },
    /// The side of a truncated cone about y.
    ConeSide(Cone),
    /// A torus about y.
    Torus(Torus),
    /// A whole sphere (under an instance's transform, where the cone is not the
    /// transformed shape's).
    Sphere(Sphere),
}

impl Patch {
    /// The area.
    fn area(&self) -> f64 {
        match *self {
            Patch::Triangle { e1, e2, .. } => 0.5 * e1.cross(e2).length(),
            Patch::Parallelogram { a, b, .. } => a.cross(b).length(),
            Patch::Disk(d) => d.area(),
            Patch::Annulus(a) => PI * (a.outer * a.outer - a.inner * a.inner),
            Patch::CylinderSide { y0, y1, r } => 2.0 * PI * r * (y1 - y0),
            Patch::ConeSide(c) => {
                // π (r0 + r1) · slant height.
                let slant = (c.y1 - c.y0).hypot(c.r1 - c.r0);
                PI * (c.r0 + c.r1) * slant
            }
            // Pappus: 2π a · 2π b.
            Patch::Torus(t) => 4.0 * PI * PI * t.a * t.b,
            Patch::Sphere(s) => 4.0 * PI * s.radius * s.radius,
        }
    }

    /// A point uniform over the patch, and its outward unit normal.
    fn sample(&self, u: [f64; 2]) -> (Point3, Vec3) {
        match *self {
            Patch::Triangle { v0, e1, e2 } => {
                let [_, b1, b2] = sample_uniform_triangle(u);
                (v0 + e1 * b1 + e2 * b2, e1.cross(e2).normalize())
            }
            Patch::Parallelogram { p0, a, b, n } => (p0 + a * u[0] + b * u[1], n),
            Patch::Disk(d) => (d.sample(u).0, d.normal),
            Patch::Annulus(a) => {
                // Uniform in r² between the radii (pbrt-v4 §6.5.3's disk with an inner
                // radius), uniform in the angle.
                let (ri2, ro2) = (a.inner * a.inner, a.outer * a.outer);
                let r = (ri2 + u[0] * (ro2 - ri2)).sqrt();
                let phi = 2.0 * PI * u[1];
                let f = Onb::from_w(a.normal);
                (a.center + (f.u * phi.cos() + f.v * phi.sin()) * r, a.normal)
            }
            Patch::CylinderSide { y0, y1, r } => {
                // dA = r dφ dy: uniform in both (pbrt-v4 §6.3.3).
                let phi = 2.0 * PI * u[1];
                let (c, s) = (phi.cos(), phi.sin());
                (
                    Point3::new(r * c, y0 + u[0] * (y1 - y0), r * s),
                    Vec3::new(c, 0.0, s),
                )
            }
            Patch::ConeSide(c) => {
                // dA = r(t) dφ · slant dt with r linear in t, so t has density ∝ r(t):
                // r(t)² is uniform between r0² and r1² (the annulus's inversion).
                let t = if (c.r1 - c.r0).abs() <= 1e-12 * (c.r0 + c.r1) {
                    u[0]
                } else {
                    let r = (c.r0 * c.r0 + u[0] * (c.r1 * c.r1 - c.r0 * c.r0)).sqrt();
                    ((r - c.r0) / (c.r1 - c.r0)).clamp(0.0, 1.0)
                };
                let r = c.r0 + t * (c.r1 - c.r0);
                let phi = 2.0 * PI * u[1];
                let (cp, sp) = (phi.cos(), phi.sin());
                // The gradient of √(x² + z²) − r(y): (cos φ, −r'(y), sin φ).
                let slope = (c.r1 - c.r0) / (c.y1 - c.y0);
                (
                    Point3::new(r * cp, c.y0 + t * (c.y1 - c.y0), r * sp),
                    Vec3::new(cp, -slope, sp).normalize(),
                )
            }
            Patch::Torus(t) => {
                // dA = b (a + b cos θ) dθ dφ: φ uniform, θ by inverting its CDF
                // F(θ) = (a θ + b sin θ) / (2π a) numerically (monotone, as b < a).
                let theta = torus_theta(t.a, t.b, u[0]);
                let phi = 2.0 * PI * u[1];
                let (ct, st) = (theta.cos(), theta.sin());
                let (cp, sp) = (phi.cos(), phi.sin());
                let n = Vec3::new(ct * cp, st, ct * sp);
                let ring = Vec3::new(t.a * cp, 0.0, t.a * sp);
                (ring + n * t.b, n)
            }
            Patch::Sphere(s) => {
                let n = crate::sampling::mapping::uniform_sphere(u);
                (s.center + n * s.radius, n)
            }
        }
    }
}

/// The θ ∈ [−π, π) of a torus point whose area CDF is `u`: the root of
/// `a θ + b sin θ = 2π a (u − ½)` on [−π, π], by safeguarded Newton steps (bisection
/// when a step leaves the bracket), to rounding.
fn torus_theta(a: f64, b: f64, u: f64) -> f64 {
    let target = 2.0 * PI * a * (u - 0.5);
    let (mut lo, mut hi) = (-PI, PI);
    let mut x = target / (a + b);
    for _ in 0..60 {
        let g = a * x + b * x.sin() - target;
        if g > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let step = g / (a + b * x.cos());
        let next = x - step;
        let next = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 1e-15 * (1.0 + x.abs()) {
            return next;
        }
        x = next;
    }
    x
}

/// A point uniform over the mesh's area and its outward normal: a triangle by area,
/// then a point uniform in it (pbrt-v4 §6.5.4). The normal is the one hits report:
/// the winding's, turned to agree with the interpolated vertex normals on a smooth
/// mesh ([`crate::mesh::TriangleMesh::surface_at`]).
fn sample_mesh(mesh: &Mesh, dist: &Distribution1D, u: [f64; 2]) -> (Point3, Vec3) {
    let (tri, _, u0) = dist.sample_discrete(u[0]);
    let m = mesh.triangles();
    let [p0, p1, p2] = m.vertices(tri);
    let b = sample_uniform_triangle([u0, u[1]]);
    let q = p0 * b[0] + p1 * b[1] + p2 * b[2];
    let mut n = (p1 - p0).cross(p2 - p0).normalize();
    if mesh.smooth() {
        if let Some(ns) = m.normals() {
            let idx = m.indices()[tri];
            let [n0, n1, n2] = idx.map(|i| {
                let v = ns[i as usize];
                Vec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
            });
            if let Some(s) = (n0 * b[0] + n1 * b[1] + n2 * b[2]).try_normalize() {
                if s.dot(n) < 0.0 {
                    n = -n;
                }
            }
        }
    }
    (q, n)
}

impl AreaSurface {
    /// The surface of `g` in its own space, `None` for shapes without an exact area
    /// sampler here (the infinite plane) or of zero area.
    fn of(g: &Geometry) -> Option<AreaSurface> {
        let patches = match g {
            Geometry::Plane(_) | Geometry::Instance(_) => return None,
            Geometry::Mesh(m) => {
                let tm = m.triangles();
                let areas: Vec<f64> = (0..tm.triangle_count())
                    .map(|t| {
                        let [a, b, c] = tm.vertices(t);
                        0.5 * (b - a).cross(c - a).length()
                    })
                    .collect();
                let total: f64 = areas.iter().sum();
                if !(total > 0.0 && total.is_finite()) {
                    return None;
                }
                return Some(AreaSurface::Mesh(
                    m.clone(),
                    Distribution1D::new(&areas)?,
                    total,
                ));
            }
            Geometry::Sphere(s) => vec![Patch::Sphere(*s)],
            Geometry::Rectangle(r) => vec![Patch::Parallelogram {
                p0: r.p0,
                a: r.a,
                b: r.b,
                n: r.normal(),
            }],
            Geometry::Disk(d) => vec![Patch::Disk(**d)],
            Geometry::Triangle(t) => vec![Patch::Triangle {
                v0: t.v0,
                e1: t.v1 - t.v0,
                e2: t.v2 - t.v0,
            }],
            Geometry::AaBox(b) => box_faces(b),
            Geometry::Annulus(a) => vec![Patch::Annulus(*a)],
            Geometry::Cylinder(c) => {
                let mut v = vec![Patch::CylinderSide {
                    y0: c.y0,
                    y1: c.y1,
                    r: c.radius,
                }];
                if c.closed {
                    for (y, n) in [(c.y0, -Vec3::Y), (c.y1, Vec3::Y)] {
                        v.extend(Disk::new(Point3::new(0.0, y, 0.0), n, c.radius).map(Patch::Disk));
                    }
                }
                v
            }
            Geometry::Cone(c) => vec![Patch::ConeSide(*c)],
            Geometry::Torus(t) => vec![Patch::Torus(*t)],
        };
        let areas: Vec<f64> = patches.iter().map(Patch::area).collect();
        let total: f64 = areas.iter().sum();
        (total > 0.0 && total.is_finite())
            .then(|| Distribution1D::new(&areas).map(|d| AreaSurface::Patches(patches, d, total)))
            .flatten()
    }

    /// The total area.
    fn area(&self) -> f64 {
        match self {
            AreaSurface::Patches(_, _, a) | AreaSurface::Mesh(_, _, a) => *a,
        }
    }

    /// A point uniform over the area, with its outward unit normal.
    fn sample(&self, u: [f64; 2]) -> (Point3, Vec3) {
        match self {
            AreaSurface::Patches(p, d, _) => {
                let (i, _, u0) = d.sample_discrete(u[0]);
                p[i].sample([u0, u[1]])
            }
            AreaSurface::Mesh(m, d, _) => sample_mesh(m, d, u),
        }
    }
}

/// The six faces of a box, with outward normals.
fn box_faces(b: &AaBox) -> Vec<Patch> {
    let d = b.max - b.min;
    let (x, y, z) = (
        Vec3::new(d.x, 0.0, 0.0),
        Vec3::new(0.0, d.y, 0.0),
        Vec3::new(0.0, 0.0, d.z),
    );
    let face = |p0: Point3, a: Vec3, b: Vec3, n: Vec3| Patch::Parallelogram { p0, a, b, n };
    vec![
        face(b.min, y, z, -Vec3::X),
        face(b.min + x, y, z, Vec3::X),
        face(b.min, x, z, -Vec3::Y),
        face(b.min + y, x, z, Vec3::Y),
        face(b.min, x, y, -Vec3::Z),
        face(b.min + z, x, y, Vec3::Z),
    ]
}

impl ShapeSampler {
    /// The sampler of `g`: `None` for the infinite plane (it has no finite power) and
    /// shapes of zero area.
    pub fn new(g: &Geometry) -> Option<ShapeSampler> {
        match g {
            Geometry::Sphere(s) => Some(ShapeSampler::SphereCone(*s)),
            Geometry::Instance(i) => Some(ShapeSampler::Area {
                surface: AreaSurface::of(&i.shape)?,
                transform: Some(Box::new(i.transform)),
            }),
            _ => Some(ShapeSampler::Area {
                surface: AreaSurface::of(g)?,
                transform: None,
            }),
        }
    }

    /// The surface area in the world.
    pub fn area(&self) -> f64 {
        match self {
            ShapeSampler::SphereCone(s) => 4.0 * PI * s.radius * s.radius,
            ShapeSampler::Area {
                surface,
                transform: None,
            } => surface.area(),
            // The transformed area has no closed form in general (a sheared torus):
            // the mean area scale over 64 stratified points of the surface estimates
            // it, exactly under similarities (rotation, uniform scale). It only ranks
            // the light for selection; the pdfs use the exact scale at each point.
            ShapeSampler::Area {
                surface,
                transform: Some(t),
            } => {
                let n = 8;
                let mut sum = 0.0;
                for k in 0..n * n {
                    let u = [
                        ((k % n) as f64 + 0.5) / n as f64,
                        ((k / n) as f64 + 0.5) / n as f64,
                    ];
                    let (_, no) = surface.sample(u);
                    sum += area_scale(t, no);
                }
                surface.area() * sum / (n * n) as f64
            }
        }
    }

    /// A point on the shape with its outward unit normal and its density with respect
    /// to world area; for the sphere cone, `None` (it samples directions instead).
    fn sample_area(&self, u: [f64; 2]) -> Option<(Point3, Vec3, f64)> {
        match self {
            ShapeSampler::SphereCone(_) => None,
            ShapeSampler::Area {
                surface,
                transform: None,
            } => {
                let (q, n) = surface.sample(u);
                Some((q, n, 1.0 / surface.area()))
            }
            ShapeSampler::Area {
                surface,
                transform: Some(t),
            } => {
                // The object-space density 1/A carried to the world: divided by the
                // factor dA_world / dA_object at the point (pbrt-v4 §6.8.4 transforms
                // shapes the same way; the factor is |det M| · |M⁻ᵀ n| for unit n).
                let (qo, no) = surface.sample(u);
                let n = t.normal(no).try_normalize()?;
                Some((t.point(qo), n, 1.0 / (surface.area() * area_scale(t, no))))
            }
        }
    }

    /// The area density of [`ShapeSampler::sample_area`] at a point with world unit
    /// normal `nq` (uniform in object space, so only the transform's local scaling
    /// matters: `dA_object / dA_world = |det M⁻¹| · |Mᵀ nq|`).
    fn pdf_area(&self, nq: Vec3) -> f64 {
        match self {
            ShapeSampler::SphereCone(_) => 0.0,
            ShapeSampler::Area {
                surface,
                transform: None,
            } => 1.0 / surface.area(),
            ShapeSampler::Area {
                surface,
                transform: Some(t),
            } => {
                let back = t.inverse().normal(nq).length() / t.determinant().abs();
                back / surface.area()
            }
        }
    }
}

/// `dA_world / dA_object` of the linear part of `t` at a surface with object-space
/// unit normal `n`: `|det M| · |M⁻ᵀ n|` (Nanson's formula).
fn area_scale(t: &Transform, n: Vec3) -> f64 {
    t.determinant().abs() * t.normal(n).length()
}

impl Illuminate for ShapeLight {
    /// A point uniform over the area (or a direction in the sphere's cone), as
    /// [`super::AreaLight`]: the solid-angle pdf is `pdf_A · d² / cos θ_l`, one-sided.
    fn sample_li(&self, p: Point3, _n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        if let ShapeSampler::SphereCone(s) = &self.sampler {
            let e = sample_sphere_cone(s, self.radiance, p, u)?;
            return Some(LiSample {
                radiance: self.radiance,
                wi: e.wi,
                distance: e.distance,
                pdf: sphere_cone_pdf(s, p),
                delta: false,
            });
        }
        let (q, nq, pdf_area) = self.sampler.sample_area(u)?;
        let to = q - p;
        let d2 = to.length_squared();
        let distance = d2.sqrt();
        if !(distance > 0.0) {
            return None;
        }
        let wi = to / distance;
        let cos_l = -nq.dot(wi);
        if !(cos_l > 0.0) {
            return None;
        }
        let pdf = pdf_area * d2 / cos_l;
        (pdf > 0.0 && pdf.is_finite()).then_some(LiSample {
            radiance: self.radiance,
            wi,
            distance,
            pdf,
            delta: false,
        })
    }

    fn pdf_li(&self, p: Point3, wi: Vec3, q: Point3, nq: Vec3) -> f64 {
        if let ShapeSampler::SphereCone(s) = &self.sampler {
            return sphere_cone_pdf(s, p);
        }
        let cos_l = -nq.dot(wi);
        if !(cos_l > 0.0) {
            return 0.0;
        }
        self.sampler.pdf_area(nq) * (q - p).length_squared() / cos_l
    }

    /// `Φ = π A L` (pbrt-v4 `DiffuseAreaLight::Phi`, one-sided).
    fn power(&self, _: f64) -> f64 {
        PI * self.sampler.area() * self.radiance.average()
    }

    /// The estimate `Li / pdf_ω` of [`Illuminate::sample_li`]'s sample, for the book's
    /// direct-lighting loop (RTFGU eq. 18.4).
    fn sample_irradiance(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LightSample> {
        let s = self.sample_li(p, n, u)?;
        Some(LightSample {
            wi: s.wi,
            distance: s.distance,
            irradiance: s.radiance / s.pdf,
        })
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        true
    }

    #[inline]
    fn is_delta(&self) -> bool {
        false
    }

    #[inline]
    fn samples(&self) -> u32 {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cylinder, Instance, Rectangle, Shape, Triangle};
    use crate::mesh::TriangleMesh;
    use crate::ray::Ray;
    use crate::sampling::Pcg32;

    fn light(g: &Geometry, l: f64) -> ShapeLight {
        ShapeLight {
            object: 0,
            radiance: Color::splat(l),
            sampler: ShapeSampler::new(g).unwrap(),
        }
    }

    /// The mean and standard error of the irradiance `E = ∫ Li cos θ dω` at `p` with
    /// normal `n`, from `count` samples of `sample_li` (`Li cos θ / pdf` each).
    fn irradiance(l: &ShapeLight, p: Point3, n: Vec3, count: u32) -> (f64, f64) {
        let mut rng = Pcg32::new(7, 11);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..count {
            let u = [rng.next_f64(), rng.next_f64()];
            let e = l
                .sample_li(p, n, u)
                .map_or(0.0, |s| s.radiance.r * s.wi.dot(n).max(0.0) / s.pdf);
            sum += e;
            sum2 += e * e;
        }
        let m = sum / f64::from(count);
        let var = (sum2 / f64::from(count) - m * m).max(0.0);
        (m, (var / f64::from(count)).sqrt())
    }

    fn assert_close(what: &str, (m, se): (f64, f64), exact: f64) {
        // 5 standard errors: a correct estimator fails with probability < 10⁻⁶.
        assert!(
            (m - exact).abs() < 5.0 * se + 1e-12 * exact.abs(),
            "{what}: {m} vs {exact} ± {se}"
        );
    }

    /// The irradiance from a 2a × 2a square at height h facing a point below its
    /// centre (Howell's catalogue, B-3, four quadrants; as in `area.rs`).
    fn square_irradiance(a: f64, h: f64, l: f64) -> f64 {
        let x = a / h;
        let s = (1.0 + x * x).sqrt();
        4.0 * 0.5 * 2.0 * (x / s) * (x / s).atan() * l
    }

    /// A 2a × 2a square at height h facing down, as a mesh of three triangles of
    /// unequal area (a fan from a point on one edge).
    fn square_mesh(a: f64, h: f64) -> Geometry {
        let (a, h) = (a as f32, h as f32);
        let positions = vec![
            [-a, h, -a],
            [a, h, -a],
            [a, h, a],
            [-a, h, a],
            [-a + 0.5 * a, h, -a],
        ];
        // Wound so that (v1 − v0) × (v2 − v0) points down (−y).
        let indices = vec![[4, 1, 2], [4, 2, 3], [4, 3, 0]];
        let (m, _) = TriangleMesh::new(positions, None, None, indices).unwrap();
        Geometry::Mesh(Arc::new(Mesh::new(Arc::new(m), false)))
    }

    #[test]
    fn mesh_emitter_irradiance_matches_the_analytic_square() {
        let (a, h) = (1.0, 1.5);
        let l = light(&square_mesh(a, h), 2.0);
        let exact = square_irradiance(a, h, 2.0);
        assert_close("mesh", irradiance(&l, Vec3::ZERO, Vec3::Y, 200_000), exact);
        // Area 4a², power π A L.
        assert!((l.power(1.0) - PI * 4.0 * 2.0).abs() < 1e-5);
        // Seen from above, the back: nothing.
        assert_eq!(
            irradiance(&l, Vec3::new(0.0, 3.0, 0.0), -Vec3::Y, 1000).0,
            0.0
        );
    }

    #[test]
    fn emissive_sphere_irradiance_is_that_of_a_point_of_equal_power() {
        // E = L π r² / d² facing the centre (as for the area light's sphere).
        let (r, d) = (0.5, 2.0);
        let g = Geometry::Sphere(Sphere::new(Vec3::new(0.0, 0.0, d), r));
        let l = light(&g, 1.0);
        assert!(matches!(l.sampler, ShapeSampler::SphereCone(_)));
        assert_close(
            "sphere",
            irradiance(&l, Vec3::ZERO, Vec3::Z, 100_000),
            PI * r * r / (d * d),
        );
        // The same sphere as an instance of a unit sphere scaled by r, sampled by area
        // (half the samples face away and are dropped).
        let t = Transform::scale(Vec3::splat(r))
            .unwrap()
            .then(&Transform::translate(Vec3::new(0.0, 0.0, d)));
        let inst = Geometry::Instance(Box::new(Instance::new(
            Arc::new(Geometry::Sphere(Sphere::new(Vec3::ZERO, 1.0))),
            t,
        )));
        let li = light(&inst, 1.0);
        assert_close(
            "instanced sphere",
            irradiance(&li, Vec3::ZERO, Vec3::Z, 400_000),
            PI * r * r / (d * d),
        );
        assert!((li.power(1.0) - l.power(1.0)).abs() < 1e-9 * l.power(1.0));
    }

    #[test]
    fn flat_shapes_irradiance_matches_the_analytic_forms() {
        let (a, h, rr) = (1.0, 1.5, 1.2);
        let y = Vec3::new(0.0, h, 0.0);
        let square = square_irradiance(a, h, 1.0);
        let disk = |r: f64| PI * r * r / (h * h + r * r);
        let cases: Vec<(&str, Geometry, f64)> = vec![
            (
                "rectangle",
                Geometry::Rectangle(Box::new(
                    Rectangle::new(
                        Vec3::new(-a, h, -a),
                        Vec3::new(2.0 * a, 0.0, 0.0),
                        Vec3::new(0.0, 0.0, 2.0 * a),
                    )
                    .unwrap(),
                )),
                square,
            ),
            (
                "disk",
                Geometry::Disk(Box::new(Disk::new(y, -Vec3::Y, rr).unwrap())),
                disk(rr),
            ),
            (
                "annulus",
                Geometry::Annulus(Annulus::new(y, -Vec3::Y, 0.4, rr).unwrap()),
                disk(rr) - disk(0.4),
            ),
            (
                // Only the bottom face faces the point.
                "box",
                Geometry::AaBox(
                    AaBox::new(Vec3::new(-a, h, -a), Vec3::new(a, h + 0.7, a)).unwrap(),
                ),
                square,
            ),
            (
                // Only the bottom cap faces a point on the axis.
                "closed cylinder",
                Geometry::Cylinder(Cylinder::new(h, h + 2.0, rr, true).unwrap()),
                disk(rr),
            ),
            (
                // The square as an instance of a unit square, rotated and scaled: the
                // area density is corrected by the transform's scaling.
                "instanced rectangle",
                Geometry::Instance(Box::new(Instance::new(
                    Arc::new(Geometry::Rectangle(Box::new(
                        Rectangle::new(
                            Vec3::new(-0.5, -0.5, 0.0),
                            Vec3::new(1.0, 0.0, 0.0),
                            Vec3::new(0.0, 1.0, 0.0),
                        )
                        .unwrap(),
                    ))),
                    // The unit square's normal is +z; rotated about x by 90°, −y... then
                    // scaled by 2a in the plane and moved up.
                    Transform::rotate(Vec3::X, 90.0)
                        .unwrap()
                        .then(&Transform::scale(Vec3::new(2.0 * a, 1.0, 2.0 * a)).unwrap())
                        .then(&Transform::translate(y)),
                ))),
                square,
            ),
        ];
        for (what, g, exact) in cases {
            let l = light(&g, 1.0);
            assert_close(what, irradiance(&l, Vec3::ZERO, Vec3::Y, 200_000), exact);
        }
        // A single triangle: half of the square, by symmetry half its irradiance.
        let t = Triangle::new(
            Vec3::new(-a, h, -a),
            Vec3::new(a, h, -a),
            Vec3::new(a, h, a),
        )
        .unwrap();
        assert_eq!(t.normal(), -Vec3::Y);
        let l = light(&Geometry::Triangle(t), 1.0);
        assert_close(
            "triangle",
            irradiance(&l, Vec3::ZERO, Vec3::Y, 200_000),
            square / 2.0,
        );
    }

    /// Every sampleable shape, some under transforms.
    fn shapes() -> Vec<(&'static str, Geometry)> {
        let skew = Transform::scale(Vec3::new(2.0, 0.5, 1.5))
            .unwrap()
            .then(&Transform::rotate(Vec3::new(1.0, 2.0, 3.0), 40.0).unwrap())
            .then(&Transform::translate(Vec3::new(0.3, 4.0, -0.2)));
        let place = |g: Geometry| Geometry::Instance(Box::new(Instance::new(Arc::new(g), skew)));
        let bx = Geometry::AaBox(AaBox::new(Vec3::splat(-1.0), Vec3::new(1.0, 0.5, 2.0)).unwrap());
        vec![
            (
                "sphere",
                Geometry::Sphere(Sphere::new(Vec3::new(0.0, 3.0, 1.0), 0.8)),
            ),
            ("mesh", square_mesh(1.0, 2.0)),
            ("box", bx.clone()),
            ("skewed box", place(bx)),
            (
                "cylinder",
                Geometry::Cylinder(Cylinder::new(1.0, 3.0, 0.7, true).unwrap()),
            ),
            (
                "cone",
                Geometry::Cone(Cone::new(1.0, 2.5, 1.0, 0.3).unwrap()),
            ),
            ("torus", Geometry::Torus(Torus::new(1.0, 0.3).unwrap())),
            (
                "skewed sphere",
                place(Geometry::Sphere(Sphere::new(Vec3::ZERO, 1.0))),
            ),
            (
                "skewed torus",
                place(Geometry::Torus(Torus::new(1.0, 0.3).unwrap())),
            ),
            ("skewed mesh", place(square_mesh(1.0, 0.0))),
        ]
    }

    #[test]
    fn sample_li_pdf_is_pdf_li_at_the_sampled_point() {
        let n = Vec3::Y;
        let mut rng = Pcg32::new(3, 5);
        for (what, g) in shapes() {
            let l = light(&g, 1.0);
            let mut some = 0;
            // From below and from the side (a cone's outside faces up and out).
            for k in 0..4000 {
                let p = if k % 2 == 0 {
                    Vec3::new(0.2, -3.0, 0.1)
                } else {
                    Vec3::new(5.0, 2.0, 0.3)
                };
                let u = [rng.next_f64(), rng.next_f64()];
                let Some(s) = l.sample_li(p, n, u) else {
                    continue;
                };
                some += 1;
                let (q, nq) = match l.sampler.sample_area(u) {
                    Some((q, nq, pdf_area)) => {
                        // The area density at the point is the one pdf_li uses.
                        assert!((l.sampler.pdf_area(nq) - pdf_area).abs() < 1e-9 * pdf_area);
                        assert!(((q - p).length() - s.distance).abs() < 1e-9 * s.distance);
                        (q, nq)
                    }
                    // The cone: the point where the direction meets the sphere.
                    None => {
                        let q = p + s.wi * s.distance;
                        let ShapeSampler::SphereCone(sp) = &l.sampler else {
                            unreachable!()
                        };
                        (q, (q - sp.center).normalize())
                    }
                };
                let pdf = l.pdf_li(p, s.wi, q, nq);
                assert!(
                    (pdf - s.pdf).abs() <= 1e-9 * s.pdf,
                    "{what}: {pdf} vs {}",
                    s.pdf
                );
                assert!(s.wi.dot(nq) < 0.0, "{what}: the sample faces away");
            }
            assert!(some > 100, "{what}: {some} samples");
        }
    }

    #[test]
    fn sampled_points_lie_on_the_surface_with_its_outward_normal() {
        // A ray from outside towards a sampled point of a convex shape meets the shape
        // there first, with the normal the sampler reported (so that the side a BSDF ray
        // sees emitting is the side the light samples).
        let mut rng = Pcg32::new(9, 2);
        for (what, g) in shapes() {
            if matches!(
                what,
                "cone" | "torus" | "skewed torus" | "mesh" | "skewed mesh"
            ) {
                continue;
            }
            let l = light(&g, 1.0);
            for _ in 0..2000 {
                let u = [rng.next_f64(), rng.next_f64()];
                let Some((q, nq, _)) = l.sampler.sample_area(u) else {
                    continue;
                };
                let origin = q + nq * 3.0;
                let ray = Ray::new(origin, -nq);
                let (t, s) = g.intersect(&ray, 1e-9, f64::INFINITY).unwrap();
                assert!((t - 3.0).abs() < 1e-6, "{what}: t = {t}");
                assert!(
                    (s.normal - nq).length() < 1e-6,
                    "{what}: {:?} vs {nq:?}",
                    s.normal
                );
            }
        }
    }

    #[test]
    fn area_samples_are_uniform_on_curved_shapes() {
        let mut rng = Pcg32::new(4, 4);
        let n = 200_000;
        // The cone's side: uniform in area puts the mean height at the centroid of the
        // lateral surface, y0 + (y1 − y0)(r0 + 2 r1) / (3 (r0 + r1)).
        let c = Cone::new(1.0, 2.5, 1.0, 0.3).unwrap();
        let l = light(&Geometry::Cone(c), 1.0);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let (q, nq, _) = l
                .sampler
                .sample_area([rng.next_f64(), rng.next_f64()])
                .unwrap();
            let r = c.r0 + (q.y - c.y0) / (c.y1 - c.y0) * (c.r1 - c.r0);
            assert!((q.x.hypot(q.z) - r).abs() < 1e-9);
            assert!(nq.y > 0.0 && (nq.length() - 1.0).abs() < 1e-12);
            sum += q.y;
            sum2 += q.y * q.y;
        }
        let m = sum / f64::from(n);
        let se = ((sum2 / f64::from(n) - m * m) / f64::from(n)).sqrt();
        let exact = c.y0 + (c.y1 - c.y0) * (c.r0 + 2.0 * c.r1) / (3.0 * (c.r0 + c.r1));
        assert_close("cone centroid", (m, se), exact);
        // The torus: the density of θ is ∝ a + b cos θ, so E[cos θ] = b / 2a.
        let t = Torus::new(1.0, 0.4).unwrap();
        let l = light(&Geometry::Torus(t), 1.0);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let (q, nq, _) = l
                .sampler
                .sample_area([rng.next_f64(), rng.next_f64()])
                .unwrap();
            let rho = q.x.hypot(q.z);
            assert!(((rho - t.a).hypot(q.y) - t.b).abs() < 1e-9);
            let cos = (rho - t.a) / t.b;
            assert!((nq.y - q.y / t.b).abs() < 1e-9);
            sum += cos;
            sum2 += cos * cos;
        }
        let m = sum / f64::from(n);
        let se = ((sum2 / f64::from(n) - m * m) / f64::from(n)).sqrt();
        assert_close("torus cos θ", (m, se), t.b / (2.0 * t.a));
        // The torus θ inversion is exact at the quarter points.
        assert!(torus_theta(1.0, 0.4, 0.5).abs() < 1e-15);
        let q = torus_theta(1.0, 0.4, 0.75);
        assert!((q + 0.4 * q.sin() - 0.5 * PI).abs() < 1e-12);
    }

    #[test]
    fn transformed_area_density_integrates_to_the_world_area() {
        // E[1 / pdf_A] over samples is the area: a box scaled by (2, 3, 4) has area
        // 2 (2·3 + 3·4 + 2·4) = 52 and a unit disk scaled by (2, 1, 3) in its plane is
        // an ellipse of area 6π, whatever the rotation.
        let rot = Transform::rotate(Vec3::new(1.0, 1.0, 0.0), 33.0).unwrap();
        let cases = [
            (
                Geometry::AaBox(AaBox::new(Vec3::ZERO, Vec3::splat(1.0)).unwrap()),
                Transform::scale(Vec3::new(2.0, 3.0, 4.0))
                    .unwrap()
                    .then(&rot),
                52.0,
            ),
            (
                Geometry::Disk(Box::new(Disk::new(Vec3::ZERO, Vec3::Y, 1.0).unwrap())),
                Transform::scale(Vec3::new(2.0, 1.0, 3.0))
                    .unwrap()
                    .then(&rot),
                6.0 * PI,
            ),
        ];
        let mut rng = Pcg32::new(1, 8);
        for (g, t, area) in cases {
            let inst = Geometry::Instance(Box::new(Instance::new(Arc::new(g), t)));
            let l = light(&inst, 1.0);
            let n = 100_000;
            let (mut sum, mut sum2) = (0.0, 0.0);
            for _ in 0..n {
                let (_, _, pdf) = l
                    .sampler
                    .sample_area([rng.next_f64(), rng.next_f64()])
                    .unwrap();
                sum += 1.0 / pdf;
                sum2 += 1.0 / (pdf * pdf);
            }
            let m = sum / f64::from(n);
            let se = ((sum2 / f64::from(n) - m * m).max(0.0) / f64::from(n)).sqrt();
            assert_close("area", (m, se), area);
        }
    }

    #[test]
    fn planes_do_not_emit() {
        let p = crate::geometry::Plane::new(Vec3::ZERO, Vec3::Y).unwrap();
        assert!(ShapeSampler::new(&Geometry::Plane(p)).is_none());
    }
}
