//! The annulus: a flat ring between two concentric circles (RTFGU §19.5, exercise).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Onb, Point3, Vec3};
use crate::ray::Ray;

/// A ring in the plane through `center` with unit normal `normal`, between the radii
/// `inner` (≥ 0) and `outer` (> `inner`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Annulus {
    /// The centre.
    pub center: Point3,
    /// The unit normal.
    pub normal: Vec3,
    /// The radius of the hole.
    pub inner: f64,
    /// The outer radius.
    pub outer: f64,
}

impl Annulus {
    /// Builds an annulus; `None` for a zero normal or unless `0 ≤ inner < outer`.
    pub fn new(center: Point3, normal: Vec3, inner: f64, outer: f64) -> Option<Annulus> {
        let normal = normal.try_normalize()?;
        (inner >= 0.0 && inner < outer && outer.is_finite()).then_some(Annulus {
            center,
            normal,
            inner,
            outer,
        })
    }
}

impl Shape for Annulus {
    fn bounds(&self) -> Option<Aabb> {
        // A circle of radius R with normal n extends R √(1 − nᵢ²) along axis i.
        let n = self.normal;
        let e = Vec3::new(
            (1.0 - n.x * n.x).max(0.0).sqrt(),
            (1.0 - n.y * n.y).max(0.0).sqrt(),
            (1.0 - n.z * n.z).max(0.0).sqrt(),
        ) * self.outer
            * (1.0 + gamma(4))
            + Vec3::splat(gamma(4) * self.outer);
        Some(Aabb::new(self.center - e, self.center + e))
    }

    #[inline]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let denom = ray.direction.dot(self.normal);
        if denom == 0.0 {
            return None;
        }
        let t = (self.center - ray.origin).dot(self.normal) / denom;
        if !(t >= t_min && t <= t_max && t.is_finite()) {
            return None;
        }
        let r2 = (ray.at(t) - self.center).length_squared();
        (r2 >= self.inner * self.inner && r2 <= self.outer * self.outer).then_some(t)
    }

    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let point = ray.at(t);
        let error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        // (u, v) = (angle around the normal / 2π, (r − inner)/(outer − inner)).
        let d = point - self.center;
        let frame = Onb::from_w(self.normal);
        let (x, y) = (d.dot(frame.u), d.dot(frame.v));
        let u = 0.5 + y.atan2(x) * (0.5 / std::f64::consts::PI);
        let v = ((d.length() - self.inner) / (self.outer - self.inner)).clamp(0.0, 1.0);
        SurfacePoint {
            point,
            normal: self.normal,
            shading_normal: self.normal,
            error,
            uv: [u, v],
            local: point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::EPSILON;

    fn ring() -> Annulus {
        Annulus::new(Vec3::ZERO, Vec3::Y, 1.0, 2.0).unwrap()
    }

    fn down(x: f64, z: f64) -> Ray {
        Ray::new(Vec3::new(x, 3.0, z), Vec3::new(0.0, -1.0, 0.0))
    }

    #[test]
    fn ring_hits_hole_and_outside_miss() {
        assert_eq!(
            ring().hit_t(&down(1.5, 0.0), EPSILON, f64::INFINITY),
            Some(3.0)
        );
        assert_eq!(ring().surface_at(&down(1.5, 0.0), 3.0).normal, Vec3::Y);
        assert!(ring()
            .hit_t(&down(0.5, 0.5), EPSILON, f64::INFINITY)
            .is_none());
        assert!(ring()
            .hit_t(&down(1.5, 1.5), EPSILON, f64::INFINITY)
            .is_none());
        // Both rims count (closed ring).
        assert!(ring()
            .hit_t(&down(1.0, 0.0), EPSILON, f64::INFINITY)
            .is_some());
        assert!(ring()
            .hit_t(&down(0.0, -2.0), EPSILON, f64::INFINITY)
            .is_some());
        let v = ring().surface_at(&down(0.0, 1.5), 3.0).uv[1];
        assert!((v - 0.5).abs() < 1e-15);
    }

    #[test]
    fn edge_on_and_invalid_radii() {
        let r = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X);
        assert!(ring().hit_t(&r, EPSILON, f64::INFINITY).is_none());
        assert!(Annulus::new(Vec3::ZERO, Vec3::Y, 2.0, 2.0).is_none());
        assert!(Annulus::new(Vec3::ZERO, Vec3::Y, -1.0, 2.0).is_none());
        assert!(Annulus::new(Vec3::ZERO, Vec3::ZERO, 1.0, 2.0).is_none());
    }

    #[test]
    fn tilted_bounds_are_tight() {
        let a = Annulus::new(Vec3::ZERO, Vec3::new(0.0, 1.0, 1.0), 0.5, 1.0).unwrap();
        let b = a.bounds().unwrap();
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((b.max.x - 1.0).abs() < 1e-12 && (b.max.y - h).abs() < 1e-12);
    }
}
