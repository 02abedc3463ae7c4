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

pub use disk::Disk;
pub use plane::Plane;
pub use rectangle::Rectangle;
pub use sphere::Sphere;

use crate::hit::SurfacePoint;
use crate::math::Aabb;
use crate::ray::Ray;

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
    /// A parallelogram (also an area light's shape).
    Rectangle(Rectangle),
    /// A disk (also an area light's shape).
    Disk(Disk),
}

impl Shape for Geometry {
    fn bounds(&self) -> Option<Aabb> {
        match self {
            Geometry::Sphere(s) => s.bounds(),
            Geometry::Plane(p) => p.bounds(),
            Geometry::Rectangle(r) => r.bounds(),
            Geometry::Disk(d) => d.bounds(),
        }
    }

    #[inline(always)]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        match self {
            Geometry::Sphere(s) => s.hit_t(ray, t_min, t_max),
            Geometry::Plane(p) => p.hit_t(ray, t_min, t_max),
            Geometry::Rectangle(r) => r.hit_t(ray, t_min, t_max),
            Geometry::Disk(d) => d.hit_t(ray, t_min, t_max),
        }
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        match self {
            Geometry::Sphere(s) => s.surface_at(ray, t),
            Geometry::Plane(p) => p.surface_at(ray, t),
            Geometry::Rectangle(r) => r.surface_at(ray, t),
            Geometry::Disk(d) => d.surface_at(ray, t),
        }
    }
}
