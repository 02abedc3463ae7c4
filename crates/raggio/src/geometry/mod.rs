//! Shapes and their ray intersection (seed §3).
//!
//! Every shape answers two questions: *where along the ray* is the nearest hit in an
//! interval ([`Shape::hit_t`]), and *what does the surface look like* at a given `t`
//! ([`Shape::surface_at`]). The nearest-hit search asks the first of every object and
//! the second only of the winner, as the seed prescribes (§1: the hit point is computed
//! only for the winning `t`).

mod disk;
mod plane;
mod rectangle;
mod sphere;
// Shapes and instancing (RTFGU ch. 19–21).
mod aa_box;
mod annulus;
mod cylinder;
mod instance;
mod torus;
// Triangle meshes and NFF (issue 4).
mod cone;
mod mesh;
mod triangle;

pub use disk::Disk;
pub use plane::{Plane, PlaneLanes};
pub use rectangle::Rectangle;
pub use sphere::{Sphere, SphereLanes};
// Shapes and instancing (RTFGU ch. 19–21).
pub use aa_box::AaBox;
pub use annulus::Annulus;
pub use cone::Cone;
pub use cylinder::Cylinder;
pub use instance::Instance;
pub use mesh::Mesh;
pub use torus::Torus;
pub use triangle::Triangle;

use crate::hit::SurfacePoint;
use crate::math::Aabb;
use crate::ray::Ray;
use std::sync::Arc;

/// Which part of a shape a nearest-hit search found: a mesh's triangle (0 for shapes of
/// one part) and, where the search has them, the triangle's barycentrics. With them the
/// surface is built without testing the triangle again ([`Geometry::surface_at_part`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Part {
    /// The triangle of a mesh, also through an instance; 0 for every other shape.
    pub index: u32,
    /// The barycentrics `(b0, b1, b2)` of the hit on triangle `index`, exactly as the
    /// watertight test computed them for this ray, when the search kept them.
    pub barycentrics: Option<[f64; 3]>,
}

impl Part {
    /// Part `index`, with no barycentrics.
    #[inline(always)]
    pub const fn of(index: u32) -> Part {
        Part {
            index,
            barycentrics: None,
        }
    }
}

/// A surface that rays can hit.
pub trait Shape: Send + Sync {
    /// The axis-aligned box enclosing the shape, or `None` when it is unbounded (a
    /// plane). Acceleration structures are built from these.
    fn bounds(&self) -> Option<Aabb>;

    /// The smallest root `t` of the surface equation along `ray` with
    /// `t_min <= t <= t_max`, or `None` when there is none.
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64>;

    /// The point, outward normal and error bound at parameter `t` of `ray`, which
    /// [`Shape::hit_t`] returned.
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint;

    /// Whether the ray hits the surface anywhere in `[t_min, t_max]` (the shadow-ray
    /// query, pbrt's `IntersectP`).
    #[inline]
    fn occludes(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.hit_t(ray, t_min, t_max).is_some()
    }

    /// The nearest hit in `[t_min, t_max]` with its surface data.
    #[inline]
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, SurfacePoint)> {
        self.hit_t(ray, t_min, t_max)
            .map(|t| (t, self.surface_at(ray, t)))
    }
}

/// The shapes raggio knows, dispatched statically in the nearest-hit loop so that the
/// hot path pays no virtual call (pbrt-v4's tagged dispatch, done with a Rust enum).
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A sphere.
    Sphere(Sphere),
    /// An infinite plane.
    Plane(Plane),
    /// A parallelogram (also an area light's shape); boxed, as its precomputed edge data
    /// would make every `Geometry` (and the seed's sphere loop) larger.
    Rectangle(Box<Rectangle>),
    /// A disk (also an area light's shape); boxed like the rectangle.
    Disk(Box<Disk>),
    // Shapes and instancing (RTFGU ch. 19–21).
    /// A triangle.
    Triangle(Triangle),
    /// An axis-aligned box.
    AaBox(AaBox),
    /// A flat ring.
    Annulus(Annulus),
    /// An open or closed cylinder about y.
    Cylinder(Cylinder),
    /// A torus about y.
    Torus(Torus),
    /// A shared shape under an affine transform; boxed, as its two matrices would
    /// otherwise make every `Geometry` (and the seed's sphere loop) five times larger.
    Instance(Box<Instance>),
    /// A triangle mesh with its hierarchy, shared by every object that uses the same
    /// mesh (issue 4).
    Mesh(Arc<Mesh>),
    /// An open truncated cone about y (NFF's `c`).
    Cone(Cone),
}

impl Geometry {
    /// The scene-file type names of the shapes, singular and plural, in enum order.
    pub const NAMES: &'static [(&'static str, &'static str)] = &[
        ("sphere", "spheres"),
        ("plane", "planes"),
        ("rectangle", "rectangles"),
        ("disk", "disks"),
        // Shapes and instancing (RTFGU ch. 19–21).
        ("triangle", "triangles"),
        ("box", "boxes"),
        ("annulus", "annuli"),
        ("cylinder", "cylinders"),
        ("torus", "tori"),
        ("mesh", "meshes"),
        ("cone", "cones"),
    ];

    /// The scene-file type name of the shape; for an instance, that of the shape placed.
    pub fn name(&self) -> &'static str {
        match self {
            Geometry::Sphere(_) => "sphere",
            Geometry::Plane(_) => "plane",
            Geometry::Rectangle(_) => "rectangle",
            Geometry::Disk(_) => "disk",
            Geometry::Triangle(_) => "triangle",
            Geometry::AaBox(_) => "box",
            Geometry::Annulus(_) => "annulus",
            Geometry::Cylinder(_) => "cylinder",
            Geometry::Torus(_) => "torus",
            Geometry::Instance(i) => i.shape.name(),
            Geometry::Mesh(_) => "mesh",
            Geometry::Cone(_) => "cone",
        }
    }

    /// The nearest hit in `[t_min, t_max]` and which part of the shape was hit: the
    /// triangle of a mesh (also through an instance), 0 for every other shape. The part
    /// is what [`Geometry::surface_at_part`] needs to find the surface again.
    #[inline]
    pub fn hit_part(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, u32)> {
        match self {
            Geometry::Mesh(m) => m.nearest(ray, t_min, t_max),
            Geometry::Instance(i) => i.hit_part(ray, t_min, t_max),
            other => other.hit_t(ray, t_min, t_max).map(|t| (t, 0)),
        }
    }

    /// The surface at parameter `t` of `ray` on part `part` (from
    /// [`Geometry::hit_part`], or the world's search with the barycentrics); shapes of
    /// one part ignore it.
    #[inline]
    pub fn surface_at_part(&self, ray: &Ray, t: f64, part: Part) -> SurfacePoint {
        match self {
            Geometry::Mesh(m) => m.surface_on(ray, t, part),
            Geometry::Instance(i) => i.surface_at_part(ray, t, part.index),
            other => other.surface_at(ray, t),
        }
    }
}

impl Geometry {
    /// [`Shape::hit_t`] for every shape but the sphere and the plane.
    #[inline(never)]
    fn hit_t_other(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        match self {
            Geometry::Sphere(s) => s.hit_t(ray, t_min, t_max),
            Geometry::Plane(p) => p.hit_t(ray, t_min, t_max),
            Geometry::Rectangle(r) => r.hit_t(ray, t_min, t_max),
            Geometry::Disk(d) => d.hit_t(ray, t_min, t_max),
            Geometry::Triangle(g) => g.hit_t(ray, t_min, t_max),
            Geometry::AaBox(g) => g.hit_t(ray, t_min, t_max),
            Geometry::Annulus(g) => g.hit_t(ray, t_min, t_max),
            Geometry::Cylinder(g) => g.hit_t(ray, t_min, t_max),
            Geometry::Torus(g) => g.hit_t(ray, t_min, t_max),
            Geometry::Instance(g) => g.hit_t(ray, t_min, t_max),
            Geometry::Mesh(g) => g.hit_t(ray, t_min, t_max),
            Geometry::Cone(g) => g.hit_t(ray, t_min, t_max),
        }
    }
}

impl Shape for Geometry {
    fn bounds(&self) -> Option<Aabb> {
        match self {
            Geometry::Sphere(s) => s.bounds(),
            Geometry::Plane(p) => p.bounds(),
            Geometry::Rectangle(r) => r.bounds(),
            Geometry::Disk(d) => d.bounds(),
            Geometry::Triangle(g) => g.bounds(),
            Geometry::AaBox(g) => g.bounds(),
            Geometry::Annulus(g) => g.bounds(),
            Geometry::Cylinder(g) => g.bounds(),
            Geometry::Torus(g) => g.bounds(),
            Geometry::Instance(g) => g.bounds(),
            Geometry::Mesh(g) => g.bounds(),
            Geometry::Cone(g) => g.bounds(),
        }
    }

    #[inline(always)]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        // The seed's two shapes are tested inline; the others out of line, so that their
        // code does not crowd the nearest-hit loop (measured: the inlined twelve-way
        // match cost the flat seed scene 14% more instructions per ray).
        match self {
            Geometry::Sphere(s) => s.hit_t(ray, t_min, t_max),
            Geometry::Plane(p) => p.hit_t(ray, t_min, t_max),
            other => other.hit_t_other(ray, t_min, t_max),
        }
    }

    #[inline]
    fn occludes(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        // A mesh stops at its first blocking triangle instead of searching the nearest.
        match self {
            Geometry::Mesh(m) => m.any(ray, t_min, t_max),
            Geometry::Instance(i) => i.occludes(ray, t_min, t_max),
            other => other.hit_t(ray, t_min, t_max).is_some(),
        }
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        match self {
            Geometry::Sphere(s) => s.surface_at(ray, t),
            Geometry::Plane(p) => p.surface_at(ray, t),
            Geometry::Rectangle(r) => r.surface_at(ray, t),
            Geometry::Disk(d) => d.surface_at(ray, t),
            Geometry::Triangle(g) => g.surface_at(ray, t),
            Geometry::AaBox(g) => g.surface_at(ray, t),
            Geometry::Annulus(g) => g.surface_at(ray, t),
            Geometry::Cylinder(g) => g.surface_at(ray, t),
            Geometry::Torus(g) => g.surface_at(ray, t),
            Geometry::Instance(g) => g.surface_at(ray, t),
            Geometry::Mesh(g) => g.surface_at(ray, t),
            Geometry::Cone(g) => g.surface_at(ray, t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_stays_small() {
        // The nearest-hit loop walks a Vec of objects: the new shapes must not bloat the
        // seed's spheres and planes (an inline Instance would make this ≈ 270 bytes).
        assert!(
            std::mem::size_of::<Geometry>() <= 104,
            "{}",
            std::mem::size_of::<Geometry>()
        );
    }
}
