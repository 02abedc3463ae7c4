//! Instancing: a shared shape seen through an affine transform (RTFGU ch. 21; pbrt-v4
//! §3.9, §6.8.4).

use super::{Geometry, Part, Shape};
use crate::hit::SurfacePoint;
use crate::math::{Aabb, Transform, Vec3};
use crate::ray::Ray;
use std::sync::Arc;

/// The shape `shape` (in its object space) placed in the world by `transform`. Many
/// instances may share one shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    /// The shape, in object space.
    pub shape: Arc<Geometry>,
    /// Object to world, with its inverse.
    pub transform: Transform,
}

impl Instance {
    /// Places `shape` by `transform`. An instance of an instance composes the two
    /// transforms instead of nesting, so a ray is transformed once.
    pub fn new(shape: Arc<Geometry>, transform: Transform) -> Instance {
        match &*shape {
            Geometry::Instance(inner) => Instance {
                shape: inner.shape.clone(),
                transform: inner.transform.then(&transform),
            },
            _ => Instance { shape, transform },
        }
    }

    /// The ray in object space, and the parameter `dt` its origin was advanced by.
    ///
    /// The direction is not normalised, so `t` means the same in both spaces (RTFGU
    /// §21.1). The transformed origin carries rounding error; pbrt-v4 (§6.8.4, the
    /// transformation of rays) moves it forward along the direction to the edge of its
    /// error box, so that a shadow ray leaving a surface cannot start, after the
    /// transform, back on the wrong side of it. `t` in object space is then `t − dt`.
    #[inline]
    fn object_ray(&self, ray: &Ray) -> (Ray, f64) {
        let (o, e) = self
            .transform
            .inverse()
            .point_with_error(ray.origin, Vec3::ZERO);
        let d = self.transform.inverse_vector(ray.direction);
        let len2 = d.length_squared();
        let dt = if len2 > 0.0 {
            d.abs().dot(e) / len2
        } else {
            0.0
        };
        (Ray::new(o + d * dt, d), dt)
    }
}

impl Instance {
    /// [`Geometry::hit_part`] through the transform: the part of the placed shape.
    #[inline]
    pub fn hit_part(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, u32)> {
        let (r, dt) = self.object_ray(ray);
        self.shape
            .hit_part(&r, t_min, t_max - dt)
            .map(|(t, part)| (t + dt, part))
    }

    /// [`Geometry::surface_at_part`] through the transform.
    pub fn surface_at_part(&self, ray: &Ray, t: f64, part: u32) -> SurfacePoint {
        let (r, dt) = self.object_ray(ray);
        let s = self.shape.surface_at_part(&r, t - dt, Part::of(part));
        self.to_world(s)
    }

    /// An object-space surface point carried to world space.
    fn to_world(&self, s: SurfacePoint) -> SurfacePoint {
        // The object-space point and its error bound, carried to world space together
        // (pbrt-v4 §6.8.4): the world point then lies within the bound of the true
        // transformed surface, which is what the shadow-ray offset needs.
        //
        // A ray leaving the point is carried back to object space for the next test, and
        // that transform rounds again, by up to `back` per object axis. Counting `back`
        // as error of the object-space point keeps an offset origin outside the surface
        // after the round trip too: without it, a shadow ray leaving a far-off
        // instance at a grazing angle could start inside it (proptest
        // `shadow_rays_leave_transformed_surfaces_cleanly`).
        let world = self.transform.point(s.point);
        let (_, back) = self.transform.inverse().point_with_error(world, Vec3::ZERO);
        let (point, error) = self.transform.point_with_error(s.point, s.error + back);
        // Normals by the inverse transpose (RTFGU §21.2.2), renormalised.
        let n = self.transform.normal(s.normal);
        let normal = n.try_normalize().unwrap_or(s.normal);
        let shading_normal = self
            .transform
            .normal(s.shading_normal)
            .try_normalize()
            .unwrap_or(normal);
        SurfacePoint {
            point,
            normal,
            shading_normal,
            error,
            uv: s.uv,
            local: s.local,
        }
    }
}

impl Shape for Instance {
    fn bounds(&self) -> Option<Aabb> {
        self.shape.bounds().map(|b| self.transform.aabb(&b))
    }

    #[inline]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let (r, dt) = self.object_ray(ray);
        // t_min stays as it is: hits between the original and the advanced origin are
        // within the origin's rounding error, the self-intersections the advance removes.
        self.shape.hit_t(&r, t_min, t_max - dt).map(|t| t + dt)
    }

    #[inline]
    fn occludes(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let (r, dt) = self.object_ray(ray);
        self.shape.occludes(&r, t_min, t_max - dt)
    }

    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let (r, dt) = self.object_ray(ray);
        self.to_world(self.shape.surface_at(&r, t - dt))
    }
}
