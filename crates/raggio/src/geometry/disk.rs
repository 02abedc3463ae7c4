//! The disk: the points of a plane within `radius` of `center` (RTFGU §18.8 for its
//! use as an area light; pbrt-v4 §6.4).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Onb, Point3, Vec3};
use crate::ray::Ray;
use crate::sampling::mapping::concentric_disk;
use std::f64::consts::PI;

/// A one-sided-normal flat disk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// The centre.
    pub center: Point3,
    /// The unit normal (the front side, for a disk light).
    pub normal: Vec3,
    /// The radius, `> 0`.
    pub radius: f64,
    /// A frame around the normal, for `(u, v)` and sampling.
    frame: Onb,
}

impl Disk {
    /// Builds a disk; `normal` is normalised here. `None` for a zero or non-finite
    /// normal or a radius that is not positive and finite.
    pub fn new(center: Point3, normal: Vec3, radius: f64) -> Option<Disk> {
        let normal = normal.try_normalize()?;
        (center.is_finite() && radius > 0.0 && radius.is_finite()).then_some(Disk {
            center,
            normal,
            radius,
            frame: Onb::from_w(normal),
        })
    }

    /// The area `π r²`.
    #[inline]
    pub fn area(&self) -> f64 {
        PI * self.radius * self.radius
    }

    /// A point distributed uniformly over the disk, by Shirley and Chiu's concentric
    /// map (RTFGU §6.2), with its density with respect to area, `1 / (π r²)`.
    #[inline]
    pub fn sample(&self, u: [f64; 2]) -> (Point3, f64) {
        let (x, y) = concentric_disk(u);
        let p = self.center + (self.frame.u * x + self.frame.v * y) * self.radius;
        (p, 1.0 / self.area())
    }
}

impl Shape for Disk {
    fn bounds(&self) -> Option<Aabb> {
        // The disk's extent along axis i is r·sqrt(1 − n_i²) (pbrt-v4 §6.4 uses the
        // square; this is the tight box).
        let n = self.normal;
        let e = Vec3::new(
            (1.0 - n.x * n.x).max(0.0).sqrt(),
            (1.0 - n.y * n.y).max(0.0).sqrt(),
            (1.0 - n.z * n.z).max(0.0).sqrt(),
        ) * self.radius;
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
        let q = ray.at(t) - self.center;
        // The rim is inside.
        (q.length_squared() <= self.radius * self.radius).then_some(t)
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let point = ray.at(t);
        let error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        // u: the angle about the normal from the frame's first tangent, v: the distance
        // from the centre as a fraction of the radius (pbrt-v4 §6.4 with v reversed).
        let q = point - self.center;
        let (x, y) = (q.dot(self.frame.u), q.dot(self.frame.v));
        let u = (y.atan2(x) / (2.0 * PI)).rem_euclid(1.0);
        let v = (q.length() / self.radius).min(1.0);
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

    fn disk() -> Disk {
        Disk::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 2.0, 0.0), 2.0).unwrap()
    }

    #[test]
    fn hit_centre_rim_and_miss() {
        let d = disk();
        let down = |x: f64, z: f64| Ray::new(Vec3::new(x, 7.0, z), Vec3::new(0.0, -1.0, 0.0));
        assert_eq!(d.hit_t(&down(1.0, 3.0), EPSILON, f64::INFINITY), Some(5.0));
        let s = d.surface_at(&down(1.0, 3.0), 5.0);
        assert_eq!((s.point, s.normal), (Vec3::new(1.0, 2.0, 3.0), Vec3::Y));
        // On the rim (exactly representable): inside. Beyond it: a miss.
        assert_eq!(d.hit_t(&down(3.0, 3.0), EPSILON, f64::INFINITY), Some(5.0));
        assert_eq!(d.hit_t(&down(1.0, 1.0), EPSILON, f64::INFINITY), Some(5.0));
        assert_eq!(
            d.hit_t(&down(3.0 + 1e-12, 3.0), EPSILON, f64::INFINITY),
            None
        );
        // Diagonal: x² + z² = 4.5 > 4.
        assert_eq!(d.hit_t(&down(2.5, 4.5), EPSILON, f64::INFINITY), None);
        assert_eq!(d.hit_t(&down(1.0, 3.0), EPSILON, 4.0), None);
    }

    #[test]
    fn oblique_and_grazing_rays() {
        let d = Disk::new(Vec3::ZERO, Vec3::Z, 1.0).unwrap();
        // From (0,0,1) toward (0.6, 0, 0): t = 1 with d = (0.6, 0, -1).
        let r = Ray::new(Vec3::Z, Vec3::new(0.6, 0.0, -1.0));
        assert_eq!(d.hit_t(&r, EPSILON, f64::INFINITY), Some(1.0));
        // Parallel in the plane: no hit and no NaN.
        let r = Ray::new(Vec3::new(-2.0, 0.0, 0.0), Vec3::X);
        assert_eq!(d.hit_t(&r, EPSILON, f64::INFINITY), None);
        // Nearly grazing from above, landing at x = 0.5.
        let r = Ray::new(Vec3::new(0.5 - 1e6, 0.0, 1e-6), Vec3::new(1.0, 0.0, -1e-12));
        let t = d.hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 1e6).abs() < 1e-3);
    }

    #[test]
    fn samples_are_on_the_disk_and_bounds_are_tight() {
        let d = Disk::new(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0), 2.0).unwrap();
        let b = d.bounds().unwrap();
        let s2 = 2f64.sqrt();
        assert!((b.diagonal() - Vec3::new(2.0 * s2, 2.0 * s2, 4.0)).length() < 1e-12);
        let mut rng = crate::sampling::Pcg32::new(5, 5);
        for _ in 0..1000 {
            let (p, pdf) = d.sample([rng.next_f64(), rng.next_f64()]);
            assert!(p.length() <= 2.0 + 1e-12);
            assert!(p.dot(d.normal).abs() < 1e-12);
            assert_eq!(pdf, 1.0 / (4.0 * PI));
        }
    }

    #[test]
    fn invalid_disks_are_rejected() {
        assert!(Disk::new(Vec3::ZERO, Vec3::ZERO, 1.0).is_none());
        assert!(Disk::new(Vec3::ZERO, Vec3::Z, 0.0).is_none());
        assert!(Disk::new(Vec3::ZERO, Vec3::Z, f64::INFINITY).is_none());
    }
}
