//! The torus about the y axis (RTFGU §19.7): the points at distance `b` from the circle of
//! radius `a` in the plane y = 0, `(x² + y² + z² + a² − b²)² = 4a²(x² + z²)`.

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, poly, Aabb, Vec3};
use crate::ray::Ray;

/// A torus with swept radius `a` and tube radius `b`, centred on the origin, around +y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torus {
    /// The swept radius `a` (centre of the tube to the axis).
    pub a: f64,
    /// The tube radius `b`.
    pub b: f64,
}

impl Torus {
    /// Builds a ring torus; `None` unless `0 < b < a`, finite. (With `b ≥ a` the quartic
    /// also holds on an inner "lemon" surface, not the tube the normal here assumes.)
    pub fn new(a: f64, b: f64) -> Option<Torus> {
        (b > 0.0 && b < a && a.is_finite()).then_some(Torus { a, b })
    }

    fn aabb(&self) -> Aabb {
        let r = self.a + self.b;
        Aabb::new(Vec3::new(-r, -self.b, -r), Vec3::new(r, self.b, r))
    }
}

impl Shape for Torus {
    fn bounds(&self) -> Option<Aabb> {
        Some(self.aabb())
    }

    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        // Clip to the bounding box first: a cheap miss test, and a short interval that
        // keeps the quartic well conditioned.
        let b = self.aabb();
        let (mut lo, mut hi) = (t_min, t_max);
        for i in 0..3 {
            let (o, d) = (ray.origin[i], ray.direction[i]);
            if d == 0.0 {
                if o < b.min[i] || o > b.max[i] {
                    return None;
                }
                continue;
            }
            let (mut n, mut f) = ((b.min[i] - o) / d, (b.max[i] - o) / d);
            if n > f {
                std::mem::swap(&mut n, &mut f);
            }
            lo = lo.max(n - (n.abs() + 1.0) * 1e-9);
            hi = hi.min(f + (f.abs() + 1.0) * 1e-9);
        }
        if !(lo <= hi) {
            return None;
        }
        // Work from an origin moved up to the box entry and a unit direction: the
        // coefficients then stay of the size of the torus, not of the ray's distance.
        let len = ray.direction.length();
        let dn = ray.direction / len;
        let shift = lo.max(0.0).min(hi);
        let o = ray.at(shift);
        let (a2, b2) = (self.a * self.a, self.b * self.b);
        let f = o.dot(dn);
        let e = o.dot(o) - a2 - b2;
        // With G = |p|² − a² − b², the torus is G² + 4a²(y² − b²) = 0.
        let c = [
            e * e + 4.0 * a2 * (o.y * o.y - b2),
            4.0 * f * e + 8.0 * a2 * o.y * dn.y,
            4.0 * f * f + 2.0 * e + 4.0 * a2 * dn.y * dn.y,
            4.0 * f,
            1.0,
        ];
        let mut roots = [0.0; 4];
        let n = poly::roots_in(&c, (lo - shift) * len, (hi - shift) * len, &mut roots);
        roots[..n]
            .iter()
            .map(|s| shift + s / len)
            .find(|&t| t >= t_min && t <= t_max)
    }

    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let p = ray.at(t);
        // The nearest point of the tube's centre circle, and the normal from it
        // (the gradient's direction, without the quartic's large terms).
        let rho = (p.x * p.x + p.z * p.z).sqrt();
        let centre = if rho > 0.0 {
            Vec3::new(p.x * (self.a / rho), 0.0, p.z * (self.a / rho))
        } else {
            Vec3::new(self.a, 0.0, 0.0)
        };
        let normal = (p - centre).try_normalize().unwrap_or(Vec3::Y);
        // Re-project onto the tube (pbrt-v4 §6.8.5 style), leaving rounding of a few ulps.
        let point = centre + normal * self.b;
        let error = (centre.abs() + (normal * self.b).abs()) * gamma(12);
        let two_pi = 2.0 * std::f64::consts::PI;
        let u = 0.5 + p.x.atan2(p.z) / two_pi;
        let v = 0.5 + normal.y.atan2(rho - self.a) / two_pi;
        SurfacePoint {
            point,
            normal,
            shading_normal: normal,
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

    fn torus() -> Torus {
        Torus::new(2.0, 0.5).unwrap()
    }

    #[test]
    fn along_x_through_all_four_crossings() {
        // The x axis crosses at ±(a ± b) = ±2.5, ±1.5.
        let t = torus();
        let r = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X);
        let mut x = -5.0;
        let mut hits = vec![];
        while let Some(h) = t.hit_t(&r, x + 5.0 + 1e-6, f64::INFINITY) {
            hits.push(h - 5.0);
            x = h - 5.0;
        }
        let want = [-2.5, -1.5, 1.5, 2.5];
        assert_eq!(hits.len(), 4, "{hits:?}");
        for (g, w) in hits.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{g} vs {w}");
        }
        let s = t.surface_at(&r, 2.5);
        assert!((s.normal - (-Vec3::X)).length() < 1e-12);
    }

    #[test]
    fn only_ring_tori() {
        assert!(Torus::new(1.0, 1.0).is_none());
        assert!(Torus::new(1.0, 0.0).is_none());
        assert!(Torus::new(1.0, 0.99).is_some());
    }

    #[test]
    fn hole_top_tangent_and_inside() {
        let t = torus();
        // Down the axis: through the hole.
        let r = Ray::new(Vec3::new(0.0, 5.0, 0.0), -Vec3::Y);
        assert!(t.hit_t(&r, EPSILON, f64::INFINITY).is_none());
        // Down onto the top of the tube at x = 2.
        let r = Ray::new(Vec3::new(2.0, 5.0, 0.0), -Vec3::Y);
        let h = t.hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((h - 4.5).abs() < 1e-12);
        assert!((t.surface_at(&r, h).normal - Vec3::Y).length() < 1e-9);
        // Tangent to the top of the tube (a double root): y = b, along z.
        let r = Ray::new(Vec3::new(0.0, 0.5, -5.0), Vec3::Z);
        let h = t.hit_t(&r, EPSILON, f64::INFINITY).expect("tangent hit");
        assert!((h - 3.0).abs() < 1e-5, "{h}");
        // Just above: a miss.
        let r = Ray::new(Vec3::new(0.0, 0.5 + 1e-6, -5.0), Vec3::Z);
        assert!(t.hit_t(&r, EPSILON, f64::INFINITY).is_none());
        // From inside the tube at (2, 0, 0), upwards: exits at y = b.
        let r = Ray::new(Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0));
        let h = t.hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((h - 0.25).abs() < 1e-12, "{h}");
    }
}
