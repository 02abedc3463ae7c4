//! The plane `(p − a)·n = 0` (seed §3).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::lanes::Lanes;
use crate::math::{gamma, Aabb, Point3, Vec3};
use crate::ray::{Ray, RayLanes};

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

impl Plane {
    /// The one root `t = (a − o)·n / d·n` of the plane equation along `ray`, wherever
    /// it lies (behind the origin too), or `None` when there is none: a parallel ray, or
    /// a non-finite `t`. The kernel of [`PlaneLanes::hit`] over the whole line, so the
    /// value is the renderer's to the bit (`explain` lists it).
    pub fn root(&self, ray: &Ray) -> Option<f64> {
        let (hit, t) = self
            .lanes::<f64>()
            .hit(&ray.into(), f64::NEG_INFINITY, f64::INFINITY);
        hit.then_some(t)
    }

    /// This plane in every lane, for its kernels ([`PlaneLanes`]).
    #[inline(always)]
    pub fn lanes<V: Lanes>(&self) -> PlaneLanes<V> {
        let (p, n) = (self.point, self.normal);
        PlaneLanes {
            point: [V::splat(p.x), V::splat(p.y), V::splat(p.z)],
            normal: [V::splat(n.x), V::splat(n.y), V::splat(n.z)],
        }
    }
}

/// Planes in lanes: lane `k` is the plane through `point`'s lane `k` with unit normal
/// `normal`'s lane `k` (one plane in all lanes from [`Plane::lanes`], or one per lane).
/// Its kernels are the plane's only intersection and surface-point code: [`Plane`]'s
/// scalar methods run them in one lane (`f64`), the packet paths in SIMD lanes.
#[derive(Clone, Copy, Debug)]
pub struct PlaneLanes<V> {
    /// A point on each plane.
    pub point: [V; 3],
    /// Each plane's unit normal.
    pub normal: [V; 3],
}

impl<V: Lanes> PlaneLanes<V> {
    /// The lanes whose ray meets the plane at a finite `t = (a − o)·n / d·n` in
    /// `[t_min, t_max]`, and that `t`. A parallel ray (`d·n = 0`, also the sign-less
    /// zero of a subnormal product) misses; the finiteness test catches the rest (tiny
    /// denominators, and the 0/0 of a ray in the plane).
    #[inline(always)]
    pub fn hit(&self, rays: &RayLanes<V>, t_min: V, t_max: V) -> (V::Mask, V) {
        let [ox, oy, oz] = rays.origin;
        let [dx, dy, dz] = rays.direction;
        let [ax, ay, az] = self.point;
        let [nx, ny, nz] = self.normal;
        let denom = dx * nx + dy * ny + dz * nz;
        let t = ((ax - ox) * nx + (ay - oy) * ny + (az - oz) * nz) / denom;
        let finite = t.cmp_lt(V::splat(f64::INFINITY)) & t.cmp_gt(V::splat(f64::NEG_INFINITY));
        let ok = denom.cmp_ne(V::zero()) & t.cmp_ge(t_min) & t.cmp_le(t_max) & finite;
        (ok, t)
    }

    /// The hit point `o + t d` of each lane's ray, and its normal.
    #[inline(always)]
    pub fn surface(&self, rays: &RayLanes<V>, t: V) -> ([V; 3], [V; 3]) {
        let [ox, oy, oz] = rays.origin;
        let [dx, dy, dz] = rays.direction;
        ([ox + dx * t, oy + dy * t, oz + dz * t], self.normal)
    }
}

impl Shape for Plane {
    /// A plane is unbounded: acceleration structures keep it outside.
    fn bounds(&self) -> Option<Aabb> {
        None
    }

    #[inline(always)]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let (hit, t) = self.lanes::<f64>().hit(&ray.into(), t_min, t_max);
        hit.then_some(t)
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let (point, normal) = self.lanes::<f64>().surface(&ray.into(), t);
        let (point, normal) = (Vec3::from(point), Vec3::from(normal));
        // o + t d: one multiply and one add per component, over the error of t itself
        // (a dot product and a division, ≈ γ5 relative).
        let error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        SurfacePoint {
            point,
            normal,
            shading_normal: normal,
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
