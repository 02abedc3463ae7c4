//! The axis-aligned box (RTFGU §19.2), by the slab test of Kay and Kajiya ("Ray Tracing
//! Complex Scenes", SIGGRAPH 1986).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Point3};
use crate::ray::Ray;

/// A solid axis-aligned box `[min, max]`; its normal is that of the face hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AaBox {
    /// The corner with the smallest coordinates.
    pub min: Point3,
    /// The corner with the largest coordinates.
    pub max: Point3,
}

impl AaBox {
    /// Builds a box; `None` unless `min < max` on every axis.
    pub fn new(min: Point3, max: Point3) -> Option<AaBox> {
        (min.x < max.x && min.y < max.y && min.z < max.z).then_some(AaBox { min, max })
    }

    /// The entry and exit parameters of the ray's line, `t0 ≤ t1`, or `None` when the line
    /// misses the box.
    #[inline]
    pub fn slabs(&self, ray: &Ray) -> Option<(f64, f64)> {
        let mut t0 = f64::NEG_INFINITY;
        let mut t1 = f64::INFINITY;
        for i in 0..3 {
            let (o, d) = (ray.origin[i], ray.direction[i]);
            if d == 0.0 {
                // Parallel to this pair of faces: inside the slab or never.
                if o < self.min[i] || o > self.max[i] {
                    return None;
                }
                continue;
            }
            let inv = 1.0 / d;
            let mut near = (self.min[i] - o) * inv;
            let mut far = (self.max[i] - o) * inv;
            if near > far {
                std::mem::swap(&mut near, &mut far);
            }
            t0 = t0.max(near);
            t1 = t1.min(far);
            // Compare against the exit widened by 2γ3, so that rounding cannot make a ray
            // through an edge miss (pbrt-v4 §6.8.2); the values returned stay unwidened.
            if t0 > t1 + t1.abs() * 2.0 * gamma(3) {
                return None;
            }
        }
        Some((t0, t1))
    }
}

impl Shape for AaBox {
    fn bounds(&self) -> Option<Aabb> {
        Some(Aabb::new(self.min, self.max))
    }

    #[inline]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let (t0, t1) = self.slabs(ray)?;
        // The entry, or the exit when the ray starts inside.
        [t0, t1]
            .into_iter()
            .find(|&t| t >= t_min && t <= t_max && t.is_finite())
    }

    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let mut point = ray.at(t);
        // The face hit is the one the point is nearest to, measured in box sizes.
        let size = self.max - self.min;
        let mut best = (f64::INFINITY, 0, 1.0);
        for i in 0..3 {
            for (plane, sign) in [(self.min[i], -1.0), (self.max[i], 1.0)] {
                let d = (point[i] - plane).abs() / size[i];
                if d < best.0 {
                    best = (d, i, sign);
                }
            }
        }
        let (_, axis, sign) = best;
        let mut n = [0.0; 3];
        n[axis] = sign;
        let mut p = point.to_array();
        // Snap the point onto the face: that coordinate is then exact.
        p[axis] = if sign > 0.0 {
            self.max[axis]
        } else {
            self.min[axis]
        };
        point = p.into();
        let mut error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        let mut e = error.to_array();
        e[axis] = 0.0;
        error = e.into();
        // (u, v): the two other coordinates, scaled to [0, 1] across the face.
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        let uv = [
            ((point[a] - self.min[a]) / size[a]).clamp(0.0, 1.0),
            ((point[b] - self.min[b]) / size[b]).clamp(0.0, 1.0),
        ];
        SurfacePoint {
            point,
            normal: n.into(),
            shading_normal: n.into(),
            error,
            uv,
            local: point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::ray::EPSILON;

    fn cube() -> AaBox {
        AaBox::new(Vec3::splat(-1.0), Vec3::splat(1.0)).unwrap()
    }

    #[test]
    fn each_face_from_outside_with_its_normal() {
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let mut o = [0.2, -0.3, 0.1];
                o[axis] = 5.0 * sign;
                let mut d = [0.0; 3];
                d[axis] = -sign;
                let r = Ray::new(o.into(), d.into());
                assert_eq!(cube().hit_t(&r, EPSILON, f64::INFINITY), Some(4.0));
                let s = cube().surface_at(&r, 4.0);
                let mut n = [0.0; 3];
                n[axis] = sign;
                assert_eq!(s.normal, n.into());
                assert_eq!(s.point[axis], sign);
            }
        }
    }

    #[test]
    fn from_inside_hits_the_exit_face() {
        let r = Ray::new(Vec3::new(0.5, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(cube().hit_t(&r, EPSILON, f64::INFINITY), Some(0.5));
        assert_eq!(cube().surface_at(&r, 0.5).normal, Vec3::X);
        let r = Ray::new(Vec3::ZERO, Vec3::new(0.0, -2.0, 0.0));
        assert_eq!(cube().hit_t(&r, EPSILON, f64::INFINITY), Some(0.5));
        assert_eq!(cube().surface_at(&r, 0.5).normal, -Vec3::Y);
    }

    #[test]
    fn grazing_along_an_edge_and_a_face() {
        // Along the edge x = 1, y = 1: the line touches the box, and must not be lost.
        let r = Ray::new(Vec3::new(1.0, 1.0, 5.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(cube().hit_t(&r, EPSILON, f64::INFINITY), Some(4.0));
        // Diagonal through the corner (1, 1, 1).
        let r = Ray::new(Vec3::splat(3.0), Vec3::splat(-1.0));
        assert_eq!(cube().hit_t(&r, EPSILON, f64::INFINITY), Some(2.0));
        // Just outside the edge.
        let r = Ray::new(Vec3::new(1.0 + 1e-9, 1.0, 5.0), Vec3::new(0.0, 0.0, -1.0));
        assert!(cube().hit_t(&r, EPSILON, f64::INFINITY).is_none());
        // Behind.
        let r = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::Z);
        assert!(cube().hit_t(&r, EPSILON, f64::INFINITY).is_none());
        assert!(AaBox::new(Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0)).is_none());
    }
}
