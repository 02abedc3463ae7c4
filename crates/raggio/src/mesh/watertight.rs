//! Watertight ray/triangle intersection: Woop, Benthin and Wald, "Watertight
//! Ray/Triangle Intersection", *JCGT* 2(1), 2013 (also pbrt-v4 §6.5.3).
//!
//! The ray is turned into the +z axis by a permutation of the axes (so that its largest
//! direction component is z) and a shear; the triangle's vertices are moved into that
//! frame, and the ray hits the triangle when the origin of the xy plane lies inside the
//! projected triangle, which three 2D edge functions `e = Px·Qy − Py·Qx` decide.
//!
//! # Why this is watertight
//!
//! * Every vertex is transformed by the same operations for every triangle that shares
//!   it, so neighbouring triangles see *bit-identical* projected vertices.
//! * An edge's function is computed from its two endpoints only, and swapping them
//!   negates the result exactly (`fl(a·b) − fl(c·d) = −(fl(c·d) − fl(a·b))` under
//!   round-to-nearest), so the two triangles of a shared edge classify the ray
//!   consistently.
//! * Rounding is monotonic, so a computed edge function has the sign of the exact one
//!   or is zero. Only a zero is ambiguous; then the sign is recomputed exactly (below).
//!   With exact signs, the classification is that of exact arithmetic on the shared
//!   projected vertices, in which a closed mesh has no holes, at edges nor at vertices.
//! * Zero counts as inside for both signs (no back-face culling), so a ray through an
//!   edge or a vertex is accepted by every triangle that touches it there: never by none.
//!
//! # Precision: f32 storage, f64 arithmetic
//!
//! The paper computes in f32 and falls back to f64 when an edge function is zero. raggio
//! stores mesh vertices as `f32` (memory: see [`super::TriangleMesh::memory_bytes`]) but
//! computes in `f64`, like the rest of the renderer: widening is exact, and f64 keeps
//! the hit point and `t` accurate to 2⁻⁵³ rather than 2⁻²⁴ relative to the scene's f64
//! rays. The analogue of the paper's fallback is then an *error-free* product: for
//! `e = fl(a·b) − fl(c·d) = 0`, the products are equal, and the exact value is the
//! difference of their rounding errors `fma(a, b, −fl(a·b)) − fma(c, d, −fl(c·d))`
//! (Ogita, Rump and Oishi, "Accurate sum and dot product", *SIAM J. Sci. Comput.* 26,
//! 2005: TwoProduct), which is correctly signed (barring underflow below 2⁻⁹⁶⁰).

use crate::math::{Point3, Vec3};
use crate::ray::Ray;

/// The per-ray part of the test, computed once and reused for every triangle a BVH
/// traversal visits (the paper's §3 "precomputation per ray").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayTri {
    /// The ray origin, subtracted from every vertex.
    pub origin: Point3,
    /// The axis of the largest |direction| component: the ray's new z axis.
    pub kz: usize,
    /// The axis that becomes x (the next one after `kz`, swapped with `ky` when
    /// `direction[kz] < 0` to keep the triangles' winding).
    pub kx: usize,
    /// The axis that becomes y.
    pub ky: usize,
    /// Shear of x: `−d[kx] / d[kz]` is applied as `x − sx·z`, so `sx = d[kx] / d[kz]`.
    pub sx: f64,
    /// Shear of y: `sy = d[ky] / d[kz]`.
    pub sy: f64,
    /// Scale of z: `sz = 1 / d[kz]`, so that the sheared z is the ray parameter.
    pub sz: f64,
}

/// A ray/triangle hit: the ray parameter and the barycentric coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriHit {
    /// The ray parameter `t` of the hit.
    pub t: f64,
    /// Barycentrics `(b0, b1, b2)` of the hit point with respect to `(p0, p1, p2)`;
    /// non-negative and summing to 1 (up to rounding).
    pub b: [f64; 3],
}

impl RayTri {
    /// The per-ray precomputation. `None` for a ray whose direction is zero or not finite.
    // Always inlined: as a call (which LLVM chose for the mesh traversal) it returned
    // the 72-byte `Option` through memory, 108 instructions a ray in all.
    #[inline(always)]
    pub fn new(ray: &Ray) -> Option<RayTri> {
        let d = ray.direction;
        if !d.is_finite() || !ray.origin.is_finite() {
            return None;
        }
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z {
                0
            } else {
                2
            }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        if d[kz] == 0.0 {
            return None;
        }
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Some(RayTri {
            origin: ray.origin,
            kz,
            kx,
            ky,
            sx: d[kx] / d[kz],
            sy: d[ky] / d[kz],
            sz: 1.0 / d[kz],
        })
    }

    /// The vertex `p` in the ray's sheared frame, with z not yet scaled: `(x, y, z)`.
    ///
    /// The operations depend only on the ray and `p`, so a vertex shared by several
    /// triangles lands on the same bits for all of them.
    #[inline(always)]
    pub fn project(&self, p: Point3) -> [f64; 3] {
        // An array, not `Vec3`'s `match` indexing: the axis choice becomes address
        // arithmetic (`& 3` keeps the index in bounds without a check; `kx`, `ky`,
        // `kz` are always 0–2).
        let d = p - self.origin;
        let a = [d.x, d.y, d.z, d.z];
        let z = a[self.kz & 3];
        [
            a[self.kx & 3] - self.sx * z,
            a[self.ky & 3] - self.sy * z,
            z,
        ]
    }

    /// The intersection of the ray with triangle `(p0, p1, p2)` in `[t_min, t_max]`, or
    /// `None`. Both sides of the triangle count; a ray in the triangle's plane misses.
    #[inline]
    pub fn intersect(
        &self,
        p0: Point3,
        p1: Point3,
        p2: Point3,
        t_min: f64,
        t_max: f64,
    ) -> Option<TriHit> {
        self.intersect_projected(
            self.project(p0),
            self.project(p1),
            self.project(p2),
            t_min,
            t_max,
        )
    }

    /// [`RayTri::intersect`] on vertices already moved into the ray's frame by
    /// [`RayTri::project`]: a BVH leaf projects each of its shared vertices once and
    /// tests its triangles on the results, with bit-identical outcomes.
    #[inline]
    pub fn intersect_projected(
        &self,
        a: [f64; 3],
        b: [f64; 3],
        c: [f64; 3],
        t_min: f64,
        t_max: f64,
    ) -> Option<TriHit> {
        // The edge functions, each opposite one vertex: u for edge p1→p2, v for p2→p0,
        // w for p0→p1 (the paper's U, V, W).
        let mut u = edge(c, b);
        let mut v = edge(a, c);
        let mut w = edge(b, a);
        // Non-short-circuit `|`/`&`: one well-predicted branch instead of six
        // data-dependent ones (the sign tests are what a BVH leaf mostly does).
        if (u == 0.0) | (v == 0.0) | (w == 0.0) {
            u = edge_exact(c, b);
            v = edge_exact(a, c);
            w = edge_exact(b, a);
        }
        if ((u < 0.0) | (v < 0.0) | (w < 0.0)) & ((u > 0.0) | (v > 0.0) | (w > 0.0)) {
            return None;
        }
        self.solve([u, v, w], [a[2], b[2], c[2]], t_min, t_max)
    }

    /// The end of [`RayTri::intersect_projected`], once the edge functions `e = [u, v,
    /// w]` (none zero, or all exact) have passed the sign test: the distance from them
    /// and the vertices' unscaled `z`, checked against `[t_min, t_max]`. Shared with
    /// the four-lane test of the AVX2 traversal, so that both give the same bits.
    #[inline(always)]
    pub fn solve(&self, e: [f64; 3], z: [f64; 3], t_min: f64, t_max: f64) -> Option<TriHit> {
        let [u, v, w] = e;
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        // Scaled hit distance: t·det, compared against the interval without dividing.
        let tz = u * (self.sz * z[0]) + v * (self.sz * z[1]) + w * (self.sz * z[2]);
        let inv = 1.0 / det;
        let t = tz * inv;
        if !(t >= t_min && t <= t_max) {
            return None;
        }
        Some(TriHit {
            t,
            b: [u * inv, v * inv, w * inv],
        })
    }
}

/// The 2D edge function `p.x·q.y − p.y·q.x` (twice the signed area of the triangle
/// origin, `q`, `p`). Swapping `p` and `q` negates it exactly.
#[inline(always)]
fn edge(p: [f64; 3], q: [f64; 3]) -> f64 {
    p[0] * q[1] - p[1] * q[0]
}

/// The edge function with its sign exact: when the rounded products are equal, the
/// difference of their exact rounding errors (TwoProduct via fused multiply-add).
#[cold]
fn edge_exact(p: [f64; 3], q: [f64; 3]) -> f64 {
    let m = p[0] * q[1];
    let n = p[1] * q[0];
    if m != n {
        return m - n;
    }
    p[0].mul_add(q[1], -m) - p[1].mul_add(q[0], -n)
}

/// A reference Möller–Trumbore test ("Fast, Minimum Storage Ray/Triangle
/// Intersection", *JGT* 2(1), 1997) in f64, not watertight: for tests and benchmarks
/// against the watertight test away from edges.
pub fn moller_trumbore(ray: &Ray, p0: Point3, p1: Point3, p2: Point3) -> Option<TriHit> {
    let e1: Vec3 = p1 - p0;
    let e2: Vec3 = p2 - p0;
    let pv = ray.direction.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - p0;
    let b1 = s.dot(pv) * inv;
    if !(0.0..=1.0).contains(&b1) {
        return None;
    }
    let q = s.cross(e1);
    let b2 = ray.direction.dot(q) * inv;
    if !(b2 >= 0.0 && b1 + b2 <= 1.0) {
        return None;
    }
    Some(TriHit {
        t: e2.dot(q) * inv,
        b: [1.0 - b1 - b2, b1, b2],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3::new(x, y, z)
    }

    const P: [Vec3; 3] = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];

    fn hit(o: Vec3, d: Vec3) -> Option<TriHit> {
        RayTri::new(&Ray::new(o, d))?.intersect(P[0], P[1], P[2], 0.0, f64::INFINITY)
    }

    #[test]
    fn centre_hit_has_exact_t_and_barycentrics() {
        let h = hit(v(0.25, 0.25, 2.0), v(0.0, 0.0, -1.0)).unwrap();
        assert_eq!(h.t, 2.0);
        assert_eq!(h.b, [0.5, 0.25, 0.25]);
        // From below, the other side: also a hit (no culling).
        let h = hit(v(0.25, 0.25, -3.0), v(0.0, 0.0, 0.5)).unwrap();
        assert_eq!(h.t, 6.0);
    }

    #[test]
    fn exact_edge_and_vertex_hits() {
        // On edge p0→p1 (y = 0), on the hypotenuse (x + y = 1), and on each vertex.
        for (x, y) in [
            (0.5, 0.0),
            (0.0, 0.5),
            (0.5, 0.5),
            (0.0, 0.0),
            (1.0, 0.0),
            (0.0, 1.0),
        ] {
            let h = hit(v(x, y, 1.0), v(0.0, 0.0, -1.0));
            let h = h.unwrap_or_else(|| panic!("({x}, {y}) must hit"));
            assert_eq!(h.t, 1.0);
        }
        // Just outside each edge: misses.
        for (x, y) in [(0.5, -1e-12), (-1e-12, 0.5), (0.5 + 1e-12, 0.5)] {
            assert_eq!(hit(v(x, y, 1.0), v(0.0, 0.0, -1.0)), None, "({x}, {y})");
        }
    }

    #[test]
    fn rays_in_the_plane_or_zero_direction_miss() {
        assert_eq!(hit(v(-1.0, 0.25, 0.0), v(1.0, 0.0, 0.0)), None);
        assert_eq!(RayTri::new(&Ray::new(Vec3::ZERO, Vec3::ZERO)), None);
        assert_eq!(
            RayTri::new(&Ray::new(Vec3::ZERO, v(f64::NAN, 0.0, 1.0))),
            None
        );
    }

    #[test]
    fn interval_bounds_t() {
        let r = RayTri::new(&Ray::new(v(0.25, 0.25, 2.0), v(0.0, 0.0, -1.0))).unwrap();
        assert!(r.intersect(P[0], P[1], P[2], 0.0, 1.99).is_none());
        assert!(r.intersect(P[0], P[1], P[2], 2.01, 5.0).is_none());
        assert!(r.intersect(P[0], P[1], P[2], 2.0, 2.0).is_some());
        // Behind the origin.
        let r = RayTri::new(&Ray::new(v(0.25, 0.25, 2.0), v(0.0, 0.0, 1.0))).unwrap();
        assert!(r.intersect(P[0], P[1], P[2], 0.0, f64::INFINITY).is_none());
    }

    #[test]
    fn exact_fallback_signs_a_rounded_zero() {
        // 3·(1/3 rounded) rounds to 1 in f64 but is exactly 1 − 2⁻⁵⁴.
        let third = 1.0f64 / 3.0;
        let p = [3.0, 1.0, 0.0];
        let q = [1.0, third, 0.0];
        assert_eq!(edge(p, q), 0.0);
        let exact = edge_exact(p, q);
        assert!(exact < 0.0, "3·fl(1/3) − 1 = −2⁻⁵⁴, got {exact}");
        assert_eq!(exact, -(2f64.powi(-54)));
        assert_eq!(edge_exact(q, p), -exact);
    }

    fn coord() -> impl Strategy<Value = f64> {
        -10.0f64..10.0
    }

    proptest! {
        /// Away from the edges (all barycentrics ≥ 1e-6) the watertight test agrees
        /// with Möller–Trumbore on hit/miss, t and the barycentrics.
        #[test]
        fn agrees_with_moller_trumbore(
            p in proptest::array::uniform9(coord()),
            o in proptest::array::uniform3(coord()),
            d in proptest::array::uniform3(-1.0f64..1.0),
        ) {
            let (p0, p1, p2) = (v(p[0], p[1], p[2]), v(p[3], p[4], p[5]), v(p[6], p[7], p[8]));
            let n = (p1 - p0).cross(p2 - p0);
            let ray = Ray::new(o.into(), d.into());
            prop_assume!(n.length() > 1e-2 && ray.direction.length() > 1e-2);
            // Keep away from grazing angles, where both methods lose digits.
            prop_assume!(n.normalize().dot(ray.direction.normalize()).abs() > 1e-2);
            let reference = moller_trumbore(&ray, p0, p1, p2).filter(|h| h.t > 0.0);
            let ours = RayTri::new(&ray).unwrap().intersect(p0, p1, p2, 0.0, f64::INFINITY);
            match (reference, ours) {
                (Some(r), Some(w)) => {
                    prop_assert!((r.t - w.t).abs() <= 1e-9 * (1.0 + r.t.abs()), "{:?} {:?}", r, w);
                    for i in 0..3 {
                        prop_assert!((r.b[i] - w.b[i]).abs() <= 1e-9);
                    }
                }
                (None, None) => {}
                (r, w) => {
                    // Disagreement is allowed only at an edge or near t = 0.
                    let h = r.or(w).unwrap();
                    prop_assert!(h.b.iter().any(|b| b.abs() < 1e-6) || h.t.abs() < 1e-9,
                        "reference {:?} vs watertight {:?}", r, w);
                }
            }
        }
    }
}
