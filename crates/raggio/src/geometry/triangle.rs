//! The triangle (RTFGU §19.3), intersected by the Möller–Trumbore test ("Fast, Minimum
//! Storage Ray/Triangle Intersection", JGT 1997).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Point3, Vec3};
use crate::ray::Ray;

/// A triangle with vertices `v0, v1, v2`; its normal is `(v1 − v0) × (v2 − v0)`,
/// normalised (counter-clockwise vertices seen from the front).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// The first vertex.
    pub v0: Point3,
    /// The second vertex.
    pub v1: Point3,
    /// The third vertex.
    pub v2: Point3,
    normal: Vec3,
}

impl Triangle {
    /// Builds a triangle; `None` when it has zero (or non-finite) area.
    pub fn new(v0: Point3, v1: Point3, v2: Point3) -> Option<Triangle> {
        let normal = (v1 - v0).cross(v2 - v0).try_normalize()?;
        Some(Triangle { v0, v1, v2, normal })
    }

    /// The unit normal.
    pub fn normal(&self) -> Vec3 {
        self.normal
    }

    /// `(t, b1, b2)` of the ray's crossing of the triangle's plane, where the point is
    /// `(1 − b1 − b2) v0 + b1 v1 + b2 v2`; `None` when the ray is parallel to it.
    #[inline]
    fn solve(&self, ray: &Ray) -> Option<(f64, f64, f64)> {
        let e1 = self.v1 - self.v0;
        let e2 = self.v2 - self.v0;
        let p = ray.direction.cross(e2);
        let det = e1.dot(p);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let s = ray.origin - self.v0;
        let b1 = s.dot(p) * inv;
        let q = s.cross(e1);
        let b2 = ray.direction.dot(q) * inv;
        let t = e2.dot(q) * inv;
        Some((t, b1, b2))
    }
}

impl Shape for Triangle {
    fn bounds(&self) -> Option<Aabb> {
        Some(
            Aabb::new(self.v0, self.v0)
                .include(self.v1)
                .include(self.v2),
        )
    }

    #[inline]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let (t, b1, b2) = self.solve(ray)?;
        // Inclusive tests: a ray through an edge or a vertex hits.
        let inside = b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0;
        (inside && t >= t_min && t <= t_max && t.is_finite()).then_some(t)
    }

    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let (b1, b2) = match self.solve(ray) {
            Some((_, b1, b2)) => (b1.clamp(0.0, 1.0), b2.clamp(0.0, 1.0)),
            None => (0.0, 0.0),
        };
        let b0 = (1.0 - b1 - b2).max(0.0);
        let _ = t;
        // The point from the barycentrics rather than o + t d: it lies in the triangle's
        // plane up to γ7 of the vertex magnitudes (pbrt-v4 §6.8.5, triangles).
        let (a, b, c) = (self.v0 * b0, self.v1 * b1, self.v2 * b2);
        let point = a + b + c;
        let error = (a.abs() + b.abs() + c.abs()) * gamma(7);
        SurfacePoint {
            point,
            normal: self.normal,
            shading_normal: self.normal,
            error,
            uv: [b1, b2],
            local: point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::EPSILON;

    fn tri() -> Triangle {
        Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap()
    }

    fn down(x: f64, y: f64) -> Ray {
        Ray::new(Vec3::new(x, y, 2.0), Vec3::new(0.0, 0.0, -1.0))
    }

    #[test]
    fn hit_inside_with_barycentrics() {
        let r = down(0.25, 0.5);
        assert_eq!(tri().hit_t(&r, EPSILON, f64::INFINITY), Some(2.0));
        let s = tri().surface_at(&r, 2.0);
        // p = b0 v0 + b1 v1 + b2 v2 with v1 = x, v2 = y: b1 = x, b2 = y.
        assert_eq!(s.uv, [0.25, 0.5]);
        assert_eq!(s.point, Vec3::new(0.25, 0.5, 0.0));
        assert_eq!(s.normal, Vec3::Z);
    }

    #[test]
    fn edges_and_vertices_hit_outside_misses() {
        for (x, y) in [(0.5, 0.0), (0.0, 0.5), (0.5, 0.5), (0.0, 0.0), (1.0, 0.0)] {
            assert!(
                tri().hit_t(&down(x, y), EPSILON, f64::INFINITY).is_some(),
                "{x},{y}"
            );
        }
        for (x, y) in [(0.6, 0.6), (-0.01, 0.5), (0.5, -1e-9)] {
            assert!(
                tri().hit_t(&down(x, y), EPSILON, f64::INFINITY).is_none(),
                "{x},{y}"
            );
        }
    }

    #[test]
    fn oblique_hit_matches_plane_formula() {
        let t = Triangle::new(
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
        )
        .unwrap();
        // The plane x + y + z = 1 hit by o + t d: t = (1 − Σo)/Σd.
        let r = Ray::new(Vec3::new(-1.0, -1.0, -1.0), Vec3::new(1.0, 1.2, 1.4));
        let want = (1.0 - (-3.0)) / 3.6;
        let got = t.hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((got - want).abs() < 1e-15);
        let n = 1.0 / 3f64.sqrt();
        assert!((t.normal() - Vec3::splat(n)).length() < 1e-15);
    }

    #[test]
    fn parallel_and_behind_miss_and_zero_area_is_rejected() {
        let r = Ray::new(Vec3::new(0.1, 0.1, 0.0), Vec3::X);
        assert!(tri().hit_t(&r, EPSILON, f64::INFINITY).is_none());
        let r = Ray::new(Vec3::new(0.1, 0.1, 1.0), Vec3::Z);
        assert!(tri().hit_t(&r, EPSILON, f64::INFINITY).is_none());
        assert!(Triangle::new(Vec3::ZERO, Vec3::X, Vec3::X * 2.0).is_none());
    }
}
