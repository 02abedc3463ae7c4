//! The rectangle (parallelogram) `p0 + u a + v b`, `(u, v) ∈ [0, 1]²` (RTFGU §18.7 for
//! its use as an area light; pbrt-v4 §6.5 for the triangle-like barycentric solve).

use super::Shape;
use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Point3, Vec3};
use crate::ray::Ray;

/// A flat parallelogram with corner `p0` and edge vectors `a`, `b`; its normal is
/// `a × b` normalised (so the edges' order decides which side is the front).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rectangle {
    /// The corner at `(u, v) = (0, 0)`.
    pub p0: Point3,
    /// The edge from `p0` to `(1, 0)`.
    pub a: Vec3,
    /// The edge from `p0` to `(0, 1)`.
    pub b: Vec3,
    /// `a × b`: its length is the area, its direction the normal.
    cross: Vec3,
    /// The unit normal.
    normal: Vec3,
    /// `1 / |a × b|²`, for the `(u, v)` solve.
    inv_cross2: f64,
    /// `|b| / |a × b|` and `|a| / |a × b|`: how much `u`, resp. `v`, changes per unit
    /// of position error (`1 / (|a| sin θ)`), for the edge tolerance.
    du_per_length: f64,
    dv_per_length: f64,
}

impl Rectangle {
    /// Builds a rectangle; `None` when the edges are zero, parallel or not finite (the
    /// shape would have no area).
    pub fn new(p0: Point3, a: Vec3, b: Vec3) -> Option<Rectangle> {
        let cross = a.cross(b);
        let normal = cross.try_normalize()?;
        let inv_cross2 = 1.0 / cross.length_squared();
        let area = cross.length();
        (p0.is_finite() && inv_cross2.is_finite()).then_some(Rectangle {
            p0,
            a,
            b,
            cross,
            normal,
            inv_cross2,
            du_per_length: b.length() / area,
            dv_per_length: a.length() / area,
        })
    }

    /// The unit normal `a × b / |a × b|`.
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.normal
    }

    /// The area `|a × b|`.
    #[inline]
    pub fn area(&self) -> f64 {
        self.cross.length()
    }

    /// A point distributed uniformly over the area, from `u ∈ [0, 1)²`, with its
    /// density with respect to area, `1 / area` (RTFGU §18.7).
    #[inline]
    pub fn sample(&self, u: [f64; 2]) -> (Point3, f64) {
        (self.p0 + self.a * u[0] + self.b * u[1], 1.0 / self.area())
    }

    /// The parameters `(u, v)` of a point `q` in the plane: `q − p0 = u a + v b`
    /// solved with cross products, which also works for non-perpendicular edges.
    #[inline]
    fn params(&self, q: Vec3) -> (f64, f64) {
        let u = q.cross(self.b).dot(self.cross) * self.inv_cross2;
        let v = self.a.cross(q).dot(self.cross) * self.inv_cross2;
        (u, v)
    }
}

impl Shape for Rectangle {
    fn bounds(&self) -> Option<Aabb> {
        let b = Aabb::new(self.p0, self.p0)
            .include(self.p0 + self.a)
            .include(self.p0 + self.b)
            .include(self.p0 + self.a + self.b);
        Some(b)
    }

    #[inline]
    fn hit_t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let denom = ray.direction.dot(self.normal);
        if denom == 0.0 {
            return None;
        }
        let t = (self.p0 - ray.origin).dot(self.normal) / denom;
        if !(t >= t_min && t <= t_max && t.is_finite()) {
            return None;
        }
        let q = ray.at(t) - self.p0;
        let (u, v) = self.params(q);
        // Edges are inside, with a margin of the rounding error of (u, v): the hit point
        // is off by at most ≈ γ7 (|o| + 2 |t d|) (as in `surface_at`), the subtraction
        // and the cross products add a few ulps of |q|. Without it a ray through an edge
        // shared by two rectangles can miss both (a light leak in a closed box; pbrt-v4
        // §6.8 makes its triangles watertight for the same reason).
        let err = (ray.origin.abs() + (ray.direction * t).abs() * 2.0 + self.p0.abs()).length()
            * gamma(8)
            + q.length() * gamma(6);
        let (tu, tv) = (err * self.du_per_length, err * self.dv_per_length);
        (u >= -tu && u <= 1.0 + tu && v >= -tv && v <= 1.0 + tv).then_some(t)
    }

    #[inline]
    fn surface_at(&self, ray: &Ray, t: f64) -> SurfacePoint {
        let point = ray.at(t);
        let (u, v) = self.params(point - self.p0);
        // As for the plane: o + t d over the error of t (dot product and division).
        let error = (ray.origin.abs() + (ray.direction * t).abs() * 2.0) * gamma(7);
        SurfacePoint {
            point,
            normal: self.normal,
            shading_normal: self.normal,
            error,
            uv: [u.clamp(0.0, 1.0), v.clamp(0.0, 1.0)],
            local: point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::EPSILON;

    /// The unit square in the z = 0 plane, normal +z.
    fn square() -> Rectangle {
        Rectangle::new(Vec3::ZERO, Vec3::X, Vec3::new(0.0, 1.0, 0.0)).unwrap()
    }

    fn down(x: f64, y: f64) -> Ray {
        Ray::new(Vec3::new(x, y, 2.0), Vec3::new(0.0, 0.0, -1.0))
    }

    #[test]
    fn hits_inside_and_reports_uv() {
        let s = square();
        assert_eq!(
            s.hit_t(&down(0.25, 0.75), EPSILON, f64::INFINITY),
            Some(2.0)
        );
        let p = s.surface_at(&down(0.25, 0.75), 2.0);
        assert_eq!(p.point, Vec3::new(0.25, 0.75, 0.0));
        assert_eq!(p.normal, Vec3::Z);
        assert_eq!(p.uv, [0.25, 0.75]);
        // From below: same hit, same (outward) normal.
        let up = Ray::new(Vec3::new(0.5, 0.5, -3.0), Vec3::Z);
        assert_eq!(s.hit_t(&up, EPSILON, f64::INFINITY), Some(3.0));
    }

    #[test]
    fn edges_and_corners_are_inside_just_outside_misses() {
        let s = square();
        for (x, y) in [
            (0.0, 0.5),
            (1.0, 0.5),
            (0.5, 0.0),
            (0.5, 1.0),
            (0.0, 0.0),
            (1.0, 1.0),
        ] {
            assert_eq!(
                s.hit_t(&down(x, y), EPSILON, f64::INFINITY),
                Some(2.0),
                "{x},{y}"
            );
        }
        for (x, y) in [
            (-1e-12, 0.5),
            (1.0 + 1e-12, 0.5),
            (0.5, -1e-12),
            (0.5, 1.0 + 1e-12),
        ] {
            assert_eq!(
                s.hit_t(&down(x, y), EPSILON, f64::INFINITY),
                None,
                "{x},{y}"
            );
        }
    }

    #[test]
    fn grazing_and_interval() {
        let s = square();
        // In the plane, parallel: no hit, no NaN.
        let r = Ray::new(Vec3::new(-1.0, 0.5, 0.0), Vec3::X);
        assert_eq!(s.hit_t(&r, EPSILON, f64::INFINITY), None);
        // Almost grazing: t = 1/sin, hit point at x = 0.5 analytically.
        let d = Vec3::new(1.0, 0.0, -1e-3);
        let r = Ray::new(Vec3::new(-999.5, 0.5, 1.0), d);
        let t = s.hit_t(&r, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 1000.0).abs() < 1e-9);
        assert_eq!(s.hit_t(&down(0.5, 0.5), EPSILON, 1.5), None);
        assert_eq!(s.hit_t(&down(0.5, 0.5), 2.5, f64::INFINITY), None);
    }

    #[test]
    fn oblique_parallelogram_matches_the_analytic_solve() {
        // Edges a = (2, 0, 0), b = (1, 1, 1): the point p0 + 0.3 a + 0.6 b.
        let r = Rectangle::new(
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 1.0),
        )
        .unwrap();
        let target = Vec3::new(1.0, 2.0, 3.0) + Vec3::new(0.6, 0.0, 0.0) + Vec3::splat(0.6);
        let n = r.normal();
        assert!((n - Vec3::new(0.0, -1.0, 1.0).normalize()).length() < 1e-15);
        let ray = Ray::new(target + n * 5.0, -n);
        let t = r.hit_t(&ray, EPSILON, f64::INFINITY).unwrap();
        assert!((t - 5.0).abs() < 1e-12);
        let uv = r.surface_at(&ray, t).uv;
        assert!((uv[0] - 0.3).abs() < 1e-12 && (uv[1] - 0.6).abs() < 1e-12);
        assert!((r.area() - 2.0 * 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn degenerate_edges_are_rejected() {
        assert!(Rectangle::new(Vec3::ZERO, Vec3::X, Vec3::X * 2.0).is_none());
        assert!(Rectangle::new(Vec3::ZERO, Vec3::ZERO, Vec3::Z).is_none());
    }

    #[test]
    fn samples_lie_on_the_rectangle_with_uniform_density() {
        let s = Rectangle::new(Vec3::ZERO, Vec3::X * 2.0, Vec3::Y * 3.0).unwrap();
        let (p, pdf) = s.sample([0.5, 0.25]);
        assert_eq!(p, Vec3::new(1.0, 0.75, 0.0));
        assert_eq!(pdf, 1.0 / 6.0);
        let b = s.bounds().unwrap();
        assert!(b.contains(p));
    }
}
