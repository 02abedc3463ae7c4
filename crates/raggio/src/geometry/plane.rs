//! The plane `(p − a)·n = 0` (seed §3).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Point3, Vec3};
use crate::ray::Ray;

/// An infinite plane through `point` with unit normal `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the plane, `a`.
    pub point: Point3,
    /// The unit normal, `n`.
    pub normal: Vec3,
}

impl Plane {
    /// Builds a plane; `normal` is normalised here. Returns `None` for a zero or
    /// non-finite normal.
    pub fn new(point: Point3, normal: Vec3) -> Option<Plane> {
        Some(Plane {
            point,
            normal: normal.try_normalize()?,
        })
    }
}

impl Shape for Plane {
    /// A plane is unbounded: acceleration structures keep it outside.
    fn bounds(&self) -> Option<Aabb> {
        None
    }

    #[inline(always)]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let denom = ray.direction.dot(self.normal);
        // Parallel ray: no hit. The check also covers the sign-less zero of a subnormal
        // product; the finiteness test below catches the rest (tiny denominators).
        if denom == 0.0 {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.normal) / denom;
        (t >= t_min && t <= t_max && t.is_finite()).then_some(t)
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let point = ray.at(t);
        // o + t d: one multiply and one add per component, over the error of t itself
        // (a dot product and a division, ≈ γ5 relative).
        let error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        SurfacePoint {
            point,
            normal: self.normal,
            shading_normal: self.normal,
            error,
            uv: [0.0, 0.0],
            local: point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::EPSILON;

    fn ground() -> Plane {
        Plane::new(Vec3::ZERO, Vec3::Y).unwrap()
    }

    #[test]
    fn hit_from_above() {
        let r = Ray::new(Vec3::new(1.0, 5.0, 2.0), Vec3::new(0.0, -1.0, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), Some(5.0));
        let s = ground().surface_at(&r, 5.0);
        assert_eq!(s.point, Vec3::new(1.0, 0.0, 2.0));
        assert_eq!(s.normal, Vec3::Y);
    }

    #[test]
    fn hit_from_below_has_the_same_normal() {
        let r = Ray::new(Vec3::new(0.0, -2.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), Some(2.0));
        assert_eq!(ground().surface_at(&r, 2.0).normal, Vec3::Y);
    }

    #[test]
    fn parallel_ray_misses_without_nan() {
        let r = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), None);
        // Parallel and in the plane: 0/0 must not leak out as NaN.
        let r = Ray::new(Vec3::ZERO, Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), None);
        // Almost parallel: a subnormal denominator gives t = ∞, which is no hit either.
        let r = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, -1e-320, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), None);
    }

    #[test]
    fn plane_behind_the_ray() {
        let r = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), None);
    }

    #[test]
    fn t_below_epsilon() {
        let r = Ray::new(Vec3::new(0.0, 0.5e-6, 0.0), Vec3::new(0.0, -1.0, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), None);
        let r = Ray::new(Vec3::new(0.0, 2e-6, 0.0), Vec3::new(0.0, -1.0, 0.0));
        assert_eq!(ground().hit_t(&r, EPSILON, f64::INFINITY), Some(2e-6));
    }

    #[test]
    fn oblique_normal_is_normalised() {
        let p = Plane::new(Vec3::ZERO, Vec3::new(0.0, 1.0, 1.0)).unwrap();
        assert!((p.normal.length() - 1.0).abs() < 1e-15);
        assert_eq!(Plane::new(Vec3::ZERO, Vec3::ZERO), None);
        // The seed's plane seen from z = 100 straight down -z: t = y + 100.
        let r = Ray::new(Vec3::new(3.0, -20.0, 100.0), Vec3::new(0.0, 0.0, -1.0));
        let t = p.hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 80.0).abs() < 1e-12);
    }
}
