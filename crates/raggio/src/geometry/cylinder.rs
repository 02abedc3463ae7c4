//! The cylinder about the y axis, open or closed by two caps (RTFGU §19.6). Other
//! orientations come from a `transform`.

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Vec3};
use crate::ray::Ray;

/// The tube `x² + z² = r²` for `y0 ≤ y ≤ y1`, with the discs `y = y0` and `y = y1` when
/// `closed`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// The bottom, `y0`.
    pub y0: f64,
    /// The top, `y1 > y0`.
    pub y1: f64,
    /// The radius `r > 0`.
    pub radius: f64,
    /// Whether the caps are present.
    pub closed: bool,
}

impl Cylinder {
    /// Builds a cylinder; `None` unless `y0 < y1` and `radius > 0`, all finite.
    pub fn new(y0: f64, y1: f64, radius: f64, closed: bool) -> Option<Cylinder> {
        (y0 < y1 && radius > 0.0 && y0.is_finite() && y1.is_finite() && radius.is_finite())
            .then_some(Cylinder {
                y0,
                y1,
                radius,
                closed,
            })
    }

    /// The roots of the side's quadratic `(ox + t dx)² + (oz + t dz)² = r²`, ascending,
    /// in the stable form the sphere uses (Press et al., *Numerical Recipes* §5.6).
    fn side_roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let (ox, oz, dx, dz) = (ray.origin.x, ray.origin.z, ray.direction.x, ray.direction.z);
        let a = dx * dx + dz * dz;
        if a == 0.0 {
            return None;
        }
        let b_half = ox * dx + oz * dz;
        // The discriminant from the offset of the axis from the ray's line, as for the
        // sphere (Ray Tracing Gems ch. 7), to avoid cancellation.
        let (px, pz) = (ox - dx * (b_half / a), oz - dz * (b_half / a));
        let r2 = self.radius * self.radius;
        let disc = a * (r2 - (px * px + pz * pz));
        if !(disc >= 0.0) {
            return None;
        }
        let c = ox * ox + oz * oz - r2;
        let q = -(b_half + disc.sqrt().copysign(b_half));
        if q == 0.0 {
            return Some((0.0, 0.0));
        }
        let (t0, t1) = (c / q, q / a);
        Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
    }
}

impl Shape for Cylinder {
    fn bounds(&self) -> Option<Aabb> {
        let r = self.radius;
        Some(Aabb::new(
            Vec3::new(-r, self.y0, -r),
            Vec3::new(r, self.y1, r),
        ))
    }

    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let mut best: Option<f64> = None;
        let mut consider = |t: f64| {
            if t >= t_min && t <= t_max && t.is_finite() && best.is_none_or(|b| t < b) {
                best = Some(t);
            }
        };
        if let Some((t0, t1)) = self.side_roots(ray) {
            for t in [t0, t1] {
                let y = ray.origin.y + t * ray.direction.y;
                if y >= self.y0 && y <= self.y1 {
                    consider(t);
                }
            }
        }
        if self.closed && ray.direction.y != 0.0 {
            let r2 = self.radius * self.radius;
            for y in [self.y0, self.y1] {
                let t = (y - ray.origin.y) / ray.direction.y;
                let (x, z) = (
                    ray.origin.x + t * ray.direction.x,
                    ray.origin.z + t * ray.direction.z,
                );
                if x * x + z * z <= r2 {
                    consider(t);
                }
            }
        }
        best
    }

    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let p = ray.at(t);
        let rho = (p.x * p.x + p.z * p.z).sqrt();
        let side = (rho - self.radius).abs() / self.radius;
        let cap0 = (p.y - self.y0).abs() / self.radius;
        let cap1 = (p.y - self.y1).abs() / self.radius;
        let ray_error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        let phi = p.x.atan2(p.z);
        let u = 0.5 + phi * (0.5 / std::f64::consts::PI);
        if self.closed && cap0.min(cap1) < side {
            // A cap: snap y onto it.
            let (y, ny) = if cap0 <= cap1 {
                (self.y0, -1.0)
            } else {
                (self.y1, 1.0)
            };
            let point = Vec3::new(p.x, y, p.z);
            let v = (rho / self.radius).clamp(0.0, 1.0);
            return SurfacePoint {
                point,
                normal: Vec3::new(0.0, ny, 0.0),
                shading_normal: Vec3::new(0.0, ny, 0.0),
                error: Vec3::new(ray_error.x, 0.0, ray_error.z),
                uv: [u, v],
                local: point,
            };
        }
        // The side: re-project onto the circle of radius r (pbrt-v4 §6.8.5, cylinders).
        let (x, z) = if rho > 0.0 {
            (p.x * (self.radius / rho), p.z * (self.radius / rho))
        } else {
            (p.x, p.z)
        };
        let point = Vec3::new(x, p.y, z);
        let error = Vec3::new(x.abs() * gamma(3), ray_error.y, z.abs() * gamma(3));
        let v = ((p.y - self.y0) / (self.y1 - self.y0)).clamp(0.0, 1.0);
        SurfacePoint {
            point,
            normal: Vec3::new(x / self.radius, 0.0, z / self.radius),
            shading_normal: Vec3::new(x / self.radius, 0.0, z / self.radius),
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

    fn open() -> Cylinder {
        Cylinder::new(-1.0, 1.0, 1.0, false).unwrap()
    }

    fn closed() -> Cylinder {
        Cylinder::new(-1.0, 1.0, 1.0, true).unwrap()
    }

    #[test]
    fn side_hit_and_normal() {
        let r = Ray::new(Vec3::new(0.0, 0.5, 5.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(open().hit_t(&r, EPSILON, f64::INFINITY), Some(4.0));
        let s = open().surface_at(&r, 4.0);
        assert_eq!(s.normal, Vec3::Z);
        assert_eq!(s.point, Vec3::new(0.0, 0.5, 1.0));
        // Oblique: x = z, hits where 2x² = 1.
        let r = Ray::new(Vec3::new(-3.0, 0.0, -3.0), Vec3::new(1.0, 0.0, 1.0));
        let want = 3.0 - std::f64::consts::FRAC_1_SQRT_2;
        assert!((open().hit_t(&r, EPSILON, f64::INFINITY).unwrap() - want).abs() < 1e-15);
    }

    #[test]
    fn open_tube_is_seen_through_its_end() {
        // Down the axis: no side hit, no cap; the closed one hits the top cap.
        let r = Ray::new(Vec3::new(0.2, 5.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
        assert!(open().hit_t(&r, EPSILON, f64::INFINITY).is_none());
        assert_eq!(closed().hit_t(&r, EPSILON, f64::INFINITY), Some(4.0));
        assert_eq!(closed().surface_at(&r, 4.0).normal, Vec3::Y);
        // Slanting into the open top: hits the inside of the far wall.
        let r = Ray::new(Vec3::new(0.0, 2.0, 0.0), Vec3::new(1.0, -1.5, 0.0));
        let t = open().hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 1.0).abs() < 1e-15);
        assert_eq!(open().surface_at(&r, t).normal, Vec3::X);
    }

    #[test]
    fn from_inside_and_tangent() {
        let r = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.0, -2.0));
        assert_eq!(open().hit_t(&r, EPSILON, f64::INFINITY), Some(0.5));
        let r = Ray::new(Vec3::ZERO, Vec3::new(0.0, -1.0, 0.0));
        assert_eq!(closed().hit_t(&r, EPSILON, f64::INFINITY), Some(1.0));
        assert_eq!(closed().surface_at(&r, 1.0).normal, -Vec3::Y);
        // Tangent to the side at x = 1.
        let r = Ray::new(Vec3::new(1.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(open().hit_t(&r, EPSILON, f64::INFINITY), Some(5.0));
        // Passing above the top.
        let r = Ray::new(Vec3::new(0.0, 1.5, 5.0), Vec3::new(0.0, 0.0, -1.0));
        assert!(closed().hit_t(&r, EPSILON, f64::INFINITY).is_none());
        assert!(Cylinder::new(1.0, 1.0, 1.0, false).is_none());
    }
}
