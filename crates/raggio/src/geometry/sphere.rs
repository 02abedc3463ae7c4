//! The sphere `(p − c)·(p − c) − r² = 0` (seed §3).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::lanes::{Lanes, Mask};
use crate::math::{gamma, Aabb, Point3, Vec3};
use crate::ray::{Ray, RayLanes};

/// A sphere with centre `center` and radius `radius > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// The centre `c`.
    pub center: Point3,
    /// The radius `r`.
    pub radius: f64,
}

impl Sphere {
    /// Builds a sphere; the radius must be positive and finite (the scene loader checks).
    pub fn new(center: Point3, radius: f64) -> Sphere {
        Sphere { center, radius }
    }

    /// This sphere in every lane, for its kernels ([`SphereLanes`]).
    #[inline(always)]
    pub fn lanes<V: Lanes>(&self) -> SphereLanes<V> {
        let c = self.center;
        SphereLanes {
            center: [V::splat(c.x), V::splat(c.y), V::splat(c.z)],
            radius: V::splat(self.radius),
        }
    }

    /// Both roots of `a t² + b t + c' = 0` in ascending order, or `None` when the ray
    /// misses (negative discriminant): [`SphereLanes::roots`] in one lane.
    #[inline(always)]
    pub fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let a = ray.direction.dot(ray.direction);
        let (hit, t0, t1) = self.lanes::<f64>().roots(&ray.into(), a, a == 1.0);
        hit.then_some((t0, t1))
    }

    /// Whether `ray` meets the sphere at some `t` in `[t_min, t_max]`: the shadow-ray
    /// form of [`Shape::hit_t`], [`SphereLanes::occludes`] in one lane, with `a = d·d`
    /// and `inv_a = 1 / a` computed once per ray by the caller.
    #[inline(always)]
    pub fn occludes_segment(&self, ray: &Ray, a: f64, inv_a: f64, t_min: f64, t_max: f64) -> bool {
        self.lanes::<f64>()
            .occludes(&ray.into(), a, inv_a, t_min, t_max, true)
    }
}

/// Spheres in lanes: lane `k` is the sphere with centre `center[·]`'s lane `k` and
/// radius `radius`'s lane `k` (one sphere in all lanes from [`Sphere::lanes`], or one per
/// lane, as the integrator's packets gather them). Its kernels are the sphere's only
/// intersection, occlusion and surface-point code: [`Sphere`]'s scalar methods run them
/// in one lane (`f64`), the packet paths in SIMD lanes, so both give the same bits.
#[derive(Clone, Copy, Debug)]
pub struct SphereLanes<V> {
    /// The centres' x, y and z.
    pub center: [V; 3],
    /// The radii.
    pub radius: V,
}

impl<V: Lanes> SphereLanes<V> {
    /// Where the roots of each lane's ray are: the lanes with real roots (`a t² + b t +
    /// c' = 0` with a non-negative discriminant), and the smaller and larger root there
    /// (unspecified elsewhere). `a` is `d·d`; `unit` says that it is exactly 1 in every
    /// lane, when the divisions by it are exact no-ops and are skipped (the divider is
    /// the busiest unit of the nearest-hit loop).
    ///
    /// This is the numerically stable form of Haines et al., "Precision Improvements for
    /// Ray/Sphere Intersection", *Ray Tracing Gems* ch. 7 (2019): the discriminant is
    /// computed from the component of `o − c` perpendicular to the ray, which does not
    /// cancel catastrophically when the sphere is small and far away, and the two roots
    /// come from `q = −½(b + sign(b)√Δ)` as `c'/q` and `q/a`, which avoids subtracting
    /// nearly equal numbers (Press et al., *Numerical Recipes* §5.6).
    #[inline(always)]
    pub fn roots(&self, rays: &RayLanes<V>, a: V, unit: bool) -> (V::Mask, V, V) {
        let [ox, oy, oz] = rays.origin;
        let [dx, dy, dz] = rays.direction;
        let [cx, cy, cz] = self.center;
        let (fx, fy, fz) = (ox - cx, oy - cy, oz - cz);
        // Half of b: b = 2 f·d.
        let b_half = fx * dx + fy * dy + fz * dz;
        // f − (f·d / d·d) d is the offset of the centre from the ray's line.
        let k = if unit { b_half } else { b_half / a };
        let (px, py, pz) = (fx - dx * k, fy - dy * k, fz - dz * k);
        // A quarter of Δ = b² − 4ac', rewritten as a (r² − |perp|²).
        let r2 = self.radius * self.radius;
        let disc = a * (r2 - (px * px + py * py + pz * pz));
        // False for NaN too.
        let real = disc.cmp_ge(V::zero());
        if !real.any() {
            return (real, V::zero(), V::zero());
        }
        let c = (fx * fx + fy * fy + fz * fz) - r2;
        let q = (b_half + disc.sqrt().copysign(b_half)).negate();
        let (t0, t1) = (c / q, if unit { q } else { q / a });
        // q = 0: b = 0 and Δ = 0, a double root at t = 0 (the ray grazes the sphere at
        // its origin).
        let zero = q.cmp_eq(V::zero());
        let ordered = t0.cmp_le(t1);
        let lo = V::select(zero, V::zero(), V::select(ordered, t0, t1));
        let hi = V::select(zero, V::zero(), V::select(ordered, t1, t0));
        (real, lo, hi)
    }

    /// The lanes whose ray meets the sphere at some `t` in `[t_min, t_max]`, and that
    /// `t`: the smaller root if it is in range, else the larger (the origin may be
    /// inside the sphere). [`SphereLanes::roots`]'s `a` and `unit`.
    #[inline(always)]
    pub fn hit(&self, rays: &RayLanes<V>, a: V, unit: bool, t_min: V, t_max: V) -> (V::Mask, V) {
        let (real, lo, hi) = self.roots(rays, a, unit);
        if !real.any() {
            return (real, hi);
        }
        let lo_ok = lo.cmp_ge(t_min) & lo.cmp_le(t_max);
        let hi_ok = hi.cmp_ge(t_min) & hi.cmp_le(t_max);
        (real & (lo_ok | hi_ok), V::select(lo_ok, lo, hi))
    }

    /// The lanes of `active` whose ray meets the sphere at some `t` in `[t_min,
    /// t_max]`: the shadow-ray form of [`SphereLanes::hit`], with `a = d·d` and `inv_a =
    /// 1 / a` computed once per ray by the caller instead of three divisions per sphere.
    ///
    /// The same stable roots as [`SphereLanes::roots`], but `b/a` is taken as `b · inv_a`
    /// and the roots `q/a` and `c/q` are compared with the segment's ends multiplied
    /// through (`a > 0`, and `q`'s sign is known). The answer can differ from `hit` only
    /// where rounding decides anyway: a ray grazing the sphere (Δ within rounding of 0),
    /// or a root within an ulp of `t_min` or `t_max`. Shadow rays spent much of their
    /// time waiting on those divisions.
    #[inline(always)]
    pub fn occludes(
        &self,
        rays: &RayLanes<V>,
        a: V,
        inv_a: V,
        t_min: V,
        t_max: V,
        active: V::Mask,
    ) -> V::Mask {
        let zero = V::zero();
        let [ox, oy, oz] = rays.origin;
        let [dx, dy, dz] = rays.direction;
        let [cx, cy, cz] = self.center;
        let (fx, fy, fz) = (ox - cx, oy - cy, oz - cz);
        let b_half = fx * dx + fy * dy + fz * dz;
        let k = b_half * inv_a;
        let (px, py, pz) = (fx - dx * k, fy - dy * k, fz - dz * k);
        let r2 = self.radius * self.radius;
        let disc = a * (r2 - (px * px + py * py + pz * pz));
        let test = disc.cmp_ge(zero) & active;
        if !test.any() {
            return test;
        }
        let c = (fx * fx + fy * fy + fz * fz) - r2;
        let q = (b_half + disc.sqrt().copysign(b_half)).negate();
        // t = q / a, a > 0.
        let far = q.cmp_ge(t_min * a) & q.cmp_le(t_max * a);
        // t = c / q.
        let (min_q, max_q) = (t_min * q, t_max * q);
        let positive = c.cmp_ge(min_q) & c.cmp_le(max_q);
        let negative = c.cmp_le(min_q) & c.cmp_ge(max_q);
        let near = q.cmp_gt(zero).blend(positive, negative);
        // The double root t = 0 of a ray grazing the sphere at its origin (q = 0).
        let graze = t_min.cmp_le(zero) & zero.cmp_le(t_max);
        test & q.cmp_eq(zero).blend(graze, far | near)
    }

    /// The hit point and the seed's normal `(o − c + t d) / r` at parameter `t` of each
    /// lane's ray, the point re-projected onto the sphere (pbrt-v4 §6.8.5): this leaves
    /// an error of a few ulps of |o − c + t d| instead of one proportional to t |d|.
    /// Returns `(point, normal, offset)`, `offset` being the re-projected `p − c`.
    #[inline(always)]
    pub fn surface(&self, rays: &RayLanes<V>, t: V) -> ([V; 3], [V; 3], [V; 3]) {
        let [ox, oy, oz] = rays.origin;
        let [dx, dy, dz] = rays.direction;
        let [cx, cy, cz] = self.center;
        let r = self.radius;
        let (fx, fy, fz) = ((ox - cx) + dx * t, (oy - cy) + dy * t, (oz - cz) + dz * t);
        let normal = [fx / r, fy / r, fz / r];
        let len = (fx * fx + fy * fy + fz * fz).sqrt();
        let scale = r / len;
        let scaled = len.cmp_gt(V::zero());
        let projected = [
            V::select(scaled, fx * scale, fx),
            V::select(scaled, fy * scale, fy),
            V::select(scaled, fz * scale, fz),
        ];
        let point = [cx + projected[0], cy + projected[1], cz + projected[2]];
        (point, normal, projected)
    }
}

impl Shape for Sphere {
    fn bounds(&self) -> Option<Aabb> {
        let r = Vec3::splat(self.radius);
        Some(Aabb::new(self.center - r, self.center + r))
    }

    #[inline(always)]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let a = ray.direction.dot(ray.direction);
        let (hit, t) = self
            .lanes::<f64>()
            .hit(&ray.into(), a, a == 1.0, t_min, t_max);
        hit.then_some(t)
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        self.surface_point(ray, t, true)
    }
}

impl Sphere {
    /// [`Shape::surface_at`], with the (u, v) parameters only when `uv` is set: their
    /// `atan2` and `acos` were a tenth of the lit seed scene's time, and only the `uv`
    /// texture mapping reads them. Without, `uv` is NaN, so a reader would show.
    #[inline(always)]
    pub fn surface_point(&self, ray: &Ray, t: f64, uv: bool) -> SurfacePoint {
        let (point, normal, projected) = self.lanes::<f64>().surface(&ray.into(), t);
        let [point, normal, projected] = [point, normal, projected].map(Vec3::from);
        // Error of the projected offset (γ5 |offset|) plus that of adding the centre.
        let error = (projected.abs() * gamma(5)) + (self.center.abs() + projected.abs()) * gamma(1);
        // Spherical (u, v): u from the azimuth about +y, v from the polar angle
        // (RTFGU §29.5, with v = 0 at the south pole).
        let uv = if uv {
            [
                0.5 + normal.x.atan2(normal.z) * (0.5 / std::f64::consts::PI),
                1.0 - normal.y.clamp(-1.0, 1.0).acos() / std::f64::consts::PI,
            ]
        } else {
            [f64::NAN; 2]
        };
        SurfacePoint {
            point,
            normal,
            shading_normal: normal,
            error,
            uv,
            local: point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::EPSILON;

    fn unit() -> Sphere {
        Sphere::new(Vec3::ZERO, 1.0)
    }

    fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
        Ray::new(o.into(), d.into())
    }

    #[test]
    fn miss() {
        let r = ray([0.0, 2.0, 5.0], [0.0, 0.0, -1.0]);
        assert_eq!(unit().roots(&r), None);
        assert_eq!(unit().hit_t(&r, EPSILON, f64::INFINITY), None);
    }

    #[test]
    fn two_roots_nearest_first() {
        let r = ray([0.0, 0.0, 5.0], [0.0, 0.0, -1.0]);
        assert_eq!(unit().roots(&r), Some((4.0, 6.0)));
        assert_eq!(unit().hit_t(&r, EPSILON, f64::INFINITY), Some(4.0));
        let s = unit().surface_at(&r, 4.0);
        assert_eq!(s.point, Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(s.normal, Vec3::new(0.0, 0.0, 1.0));
    }

    #[test]
    fn tangent_is_a_double_root() {
        let r = ray([1.0, 0.0, 5.0], [0.0, 0.0, -1.0]);
        assert_eq!(unit().roots(&r), Some((5.0, 5.0)));
        assert_eq!(unit().hit_t(&r, EPSILON, f64::INFINITY), Some(5.0));
    }

    #[test]
    fn origin_inside_takes_the_larger_root() {
        let r = ray([0.0, 0.0, 0.5], [0.0, 0.0, -1.0]);
        assert_eq!(unit().roots(&r), Some((-0.5, 1.5)));
        assert_eq!(unit().hit_t(&r, EPSILON, f64::INFINITY), Some(1.5));
        // The normal is the outward one, as the seed's formula gives.
        assert_eq!(unit().surface_at(&r, 1.5).normal, Vec3::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn sphere_behind_the_ray() {
        let r = ray([0.0, 0.0, 5.0], [0.0, 0.0, 1.0]);
        assert_eq!(unit().roots(&r), Some((-6.0, -4.0)));
        assert_eq!(unit().hit_t(&r, EPSILON, f64::INFINITY), None);
    }

    #[test]
    fn roots_below_epsilon_are_rejected() {
        // Starting on the surface, heading out: the root at 0 must not count.
        let r = ray([0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
        assert_eq!(unit().hit_t(&r, EPSILON, f64::INFINITY), None);
        // Starting on the surface, heading in: only the far side counts.
        let r = ray([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]);
        assert_eq!(unit().hit_t(&r, EPSILON, f64::INFINITY), Some(2.0));
        // A root at half of ε is rejected, one at twice ε accepted.
        let r = ray([0.0, 0.0, 1.0 + 0.5e-6], [0.0, 0.0, -1.0]);
        assert_eq!(unit().hit_t(&r, EPSILON, 1e-3), None);
        let r = ray([0.0, 0.0, 1.0 + 2e-6], [0.0, 0.0, -1.0]);
        assert!(unit().hit_t(&r, EPSILON, 1e-3).is_some());
    }

    #[test]
    fn t_max_prunes() {
        let r = ray([0.0, 0.0, 5.0], [0.0, 0.0, -1.0]);
        assert_eq!(unit().hit_t(&r, EPSILON, 3.0), None);
        assert_eq!(unit().hit_t(&r, EPSILON, 5.0), Some(4.0));
    }

    #[test]
    fn unnormalised_direction() {
        let r = ray([0.0, 0.0, 5.0], [0.0, 0.0, -2.0]);
        assert_eq!(unit().roots(&r), Some((2.0, 3.0)));
    }

    /// The textbook formula, for comparison: `(−b ± √(b² − 4ac)) / 2a`.
    fn naive_roots(s: &Sphere, r: &Ray) -> Option<(f64, f64)> {
        let f = r.origin - s.center;
        let a = r.direction.dot(r.direction);
        let b = 2.0 * f.dot(r.direction);
        let c = f.dot(f) - s.radius * s.radius;
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        let e = disc.sqrt();
        Some(((-b - e) / (2.0 * a), (-b + e) / (2.0 * a)))
    }

    #[test]
    fn small_far_sphere_is_hit_exactly_where_the_naive_formula_fails() {
        // A sphere of radius 1 at distance 1e9, ray aimed at 0.99 from its centre: the
        // naive discriminant b² − 4ac loses every significant digit (b² ≈ 4e18, and
        // 4ac differs from it by only ≈ 0.08) and reports a miss or a wrong root.
        let s = Sphere::new(Vec3::new(0.0, 0.0, -1e9), 1.0);
        let r = ray([0.99, 0.0, 0.0], [0.0, 0.0, -1.0]);
        let exact_half_chord = (1.0f64 - 0.99 * 0.99).sqrt();
        let exact_t0 = 1e9 - exact_half_chord;
        let (t0, t1) = s.roots(&r).expect("stable formula hits");
        assert!(
            (t0 - exact_t0).abs() <= 2.0 * f64::EPSILON * 1e9,
            "t0 = {t0}"
        );
        assert!((t1 - (1e9 + exact_half_chord)).abs() <= 2.0 * f64::EPSILON * 1e9);
        let p = s.surface_at(&r, t0);
        assert!(
            (p.normal.length() - 1.0).abs() < 1e-6,
            "normal {:?}",
            p.normal
        );
        match naive_roots(&s, &r) {
            None => {}
            Some((n0, _)) => assert!(
                (n0 - exact_t0).abs() > 1e-3,
                "naive formula unexpectedly exact: {n0}"
            ),
        }
    }
}
