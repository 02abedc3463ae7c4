//! The open truncated cone about the y axis (the NFF `c` primitive; pbrt-v3 §3.8.1,
//! cones). Other placements come from a transform.

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Vec3};
use crate::ray::Ray;

/// The surface `x² + z² = r(y)²` for `y0 ≤ y ≤ y1`, where the radius varies linearly
/// from `r0` at `y0` to `r1` at `y1`: `r(y) = r0 + k (y − y0)`, `k = (r1 − r0)/(y1 − y0)`.
/// Open at both ends, like NFF's cones. With `r0 = r1` it is an open cylinder, and with
/// one radius 0 a cone with its apex on the axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// The bottom, `y0`.
    pub y0: f64,
    /// The top, `y1 > y0`.
    pub y1: f64,
    /// The radius at `y0`, `≥ 0`.
    pub r0: f64,
    /// The radius at `y1`, `≥ 0`.
    pub r1: f64,
}

impl Cone {
    /// Builds a cone; `None` unless `y0 < y1`, both radii `≥ 0` and not both 0, all
    /// finite.
    pub fn new(y0: f64, y1: f64, r0: f64, r1: f64) -> Option<Cone> {
        let finite = [y0, y1, r0, r1].iter().all(|x| x.is_finite());
        (finite && y0 < y1 && r0 >= 0.0 && r1 >= 0.0 && (r0 > 0.0 || r1 > 0.0)).then_some(Cone {
            y0,
            y1,
            r0,
            r1,
        })
    }

    /// The slope `k = dr/dy`.
    #[inline]
    fn slope(&self) -> f64 {
        (self.r1 - self.r0) / (self.y1 - self.y0)
    }

    /// The radius at height `y`.
    #[inline]
    fn radius_at(&self, y: f64) -> f64 {
        self.r0 + self.slope() * (y - self.y0)
    }

    /// The roots of `(ox + t dx)² + (oz + t dz)² − (r(oy) + k t dy)² = 0`, in no order.
    ///
    /// `a t² + 2 b t + c` with `a = dx² + dz² − k² dy²`, `b = ox dx + oz dz − k dy r(oy)`,
    /// `c = ox² + oz² − r(oy)²`; the roots in the stable form `q = −(b + sign(b)√(b² −
    /// a c))`, `t = q/a` and `c/q` (Press et al., *Numerical Recipes* §5.6), and the
    /// single root `−c/(2b)` when the ray is parallel to a generator line (`a = 0`).
    fn roots(&self, ray: &Ray) -> [Option<f64>; 2] {
        let (o, d) = (ray.origin, ray.direction);
        let k = self.slope();
        let r = self.radius_at(o.y);
        let kd = k * d.y;
        let a = d.x * d.x + d.z * d.z - kd * kd;
        let b = o.x * d.x + o.z * d.z - kd * r;
        let c = o.x * o.x + o.z * o.z - r * r;
        if a == 0.0 {
            return [(b != 0.0).then(|| -c / (2.0 * b)), None];
        }
        let disc = b * b - a * c;
        if !(disc >= 0.0) {
            return [None, None];
        }
        let q = -(b + disc.sqrt().copysign(b));
        if q == 0.0 {
            return [Some(0.0), None];
        }
        [Some(q / a), Some(c / q)]
    }
}

impl Shape for Cone {
    fn bounds(&self) -> Option<Aabb> {
        let r = self.r0.max(self.r1);
        Some(Aabb::new(
            Vec3::new(-r, self.y0, -r),
            Vec3::new(r, self.y1, r),
        ))
    }

    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let mut best: Option<f64> = None;
        for t in self.roots(ray).into_iter().flatten() {
            let y = ray.origin.y + t * ray.direction.y;
            // Within the height range; the nappe beyond the apex has r(y) < 0 there only
            // outside [y0, y1], so this also rejects it.
            if t >= t_min
                && t <= t_max
                && t.is_finite()
                && y >= self.y0
                && y <= self.y1
                && best.is_none_or(|b| t < b)
            {
                best = Some(t);
            }
        }
        best
    }

    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let p = ray.at(t);
        let y = p.y.clamp(self.y0, self.y1);
        let r = self.radius_at(y).max(0.0);
        let rho = (p.x * p.x + p.z * p.z).sqrt();
        // Re-project onto the circle of radius r(y), as for the cylinder (pbrt-v4
        // §6.8.5), which leaves the error of x and z at a few ulps of their magnitude.
        let (x, z) = if rho > 0.0 {
            (p.x * (r / rho), p.z * (r / rho))
        } else {
            (p.x, p.z)
        };
        let point = Vec3::new(x, y, z);
        let ray_error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        // x and z: the rounding of the re-projection, plus the radius's share of y's
        // error (r moves by |k| per unit of y); on the axis, the ray's own error.
        let k = self.slope();
        let (ex, ez) = if rho > 0.0 {
            let from_y = k.abs() * ray_error.y;
            (x.abs() * gamma(5) + from_y, z.abs() * gamma(5) + from_y)
        } else {
            (ray_error.x, ray_error.z)
        };
        let error = Vec3::new(ex, ray_error.y, ez);
        // The gradient of x² + z² − r(y)²: (x, −k r(y), z), outward.
        let normal =
            Vec3::new(x, -k * r, z)
                .try_normalize()
                .unwrap_or(Vec3::new(0.0, -k.signum(), 0.0));
        let phi = x.atan2(z);
        let u = 0.5 + phi * (0.5 / std::f64::consts::PI);
        let v = ((y - self.y0) / (self.y1 - self.y0)).clamp(0.0, 1.0);
        SurfacePoint::new(point, normal, error, [u, v], point)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::EPSILON;

    /// The cone of apex (0, 1, 0) and base radius 1 at y = 0: r(y) = 1 − y.
    fn cone() -> Cone {
        Cone::new(0.0, 1.0, 1.0, 0.0).unwrap()
    }

    #[test]
    fn horizontal_ray_hits_at_the_radius_of_its_height() {
        // At y = 0.25 the radius is 0.75: from z = 5 along −z, t = 5 − 0.75.
        let r = Ray::new(Vec3::new(0.0, 0.25, 5.0), Vec3::new(0.0, 0.0, -1.0));
        let t = cone().hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 4.25).abs() < 1e-15, "{t}");
        let s = cone().surface_at(&r, t);
        assert!((s.point - Vec3::new(0.0, 0.25, 0.75)).length() < 1e-15);
        // The 45° cone's outward normal at the +z side: (0, 1, 1)/√2.
        let n = Vec3::new(0.0, 1.0, 1.0).normalize();
        assert!((s.normal - n).length() < 1e-15, "{:?}", s.normal);
        assert_eq!(s.shading_normal, s.normal);
    }

    #[test]
    fn down_the_axis_hits_the_apex_and_open_ends_see_through() {
        // From above along −y: the apex at y = 1 (the apex counts, t = 2).
        let r = Ray::new(Vec3::new(0.0, 3.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
        let t = cone().hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 2.0).abs() < 1e-15, "{t}");
        // Up the open base from below, off axis at x = 0.5: inside, hits where
        // 1 − y = 0.5, y = 0.5, t = 1.5; the normal faces outward (+x, +y).
        let r = Ray::new(Vec3::new(0.5, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
        let t = cone().hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 1.5).abs() < 1e-15, "{t}");
        let n = cone().surface_at(&r, t).normal;
        assert!((n - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-15);
        // Above the apex, horizontally: the other nappe (y > 1) is not part of it.
        let r = Ray::new(Vec3::new(-5.0, 1.5, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert!(cone().hit_t(&r, EPSILON, f64::INFINITY).is_none());
    }

    #[test]
    fn oblique_rays_agree_with_the_implicit_equation() {
        // A truncated cone r = 0.5 → 1.5 over y ∈ [−1, 2]; rays from a ring of origins
        // towards points near the axis: every hit satisfies x² + z² = r(y)², y in range.
        let c = Cone::new(-1.0, 2.0, 0.5, 1.5).unwrap();
        let mut hits = 0;
        for i in 0..64 {
            let a = i as f64 * 0.7;
            let o = Vec3::new(4.0 * a.cos(), -2.0 + 0.1 * i as f64, 4.0 * a.sin());
            let target = Vec3::new(0.05 * a.sin(), 0.5, 0.1);
            let r = Ray::new(o, target - o);
            let Some(t) = c.hit_t(&r, EPSILON, f64::INFINITY) else {
                continue;
            };
            hits += 1;
            let p = r.at(t);
            let radius = 0.5 + (p.y + 1.0) / 3.0;
            let f = p.x * p.x + p.z * p.z - radius * radius;
            assert!(f.abs() < 1e-12, "{i}: {f}");
            assert!(p.y >= -1.0 && p.y <= 2.0);
            // Nothing nearer: the entry point is the first crossing.
            let mut found = false;
            for s in 1..200 {
                let q = r.at(t * s as f64 / 200.0);
                let rq = 0.5 + (q.y + 1.0) / 3.0;
                if q.y >= -1.0 && q.y <= 2.0 && q.x * q.x + q.z * q.z <= rq * rq && s < 199 {
                    found = true;
                }
            }
            assert!(!found || t < 1e-9, "{i}: a nearer point is inside");
        }
        assert!(hits >= 48, "{hits}");
        // A cylinder's degenerate case: equal radii.
        let cyl = Cone::new(0.0, 1.0, 1.0, 1.0).unwrap();
        let r = Ray::new(Vec3::new(-3.0, 0.5, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(cyl.hit_t(&r, EPSILON, f64::INFINITY), Some(2.0));
        assert!(Cone::new(0.0, 1.0, 0.0, 0.0).is_none());
        assert!(Cone::new(1.0, 1.0, 1.0, 0.0).is_none());
        assert!(Cone::new(0.0, 1.0, -1.0, 1.0).is_none());
    }
}
