//! Affine transforms as 4×4 matrices kept together with their inverses (RTFGU ch. 20–21;
//! pbrt-v4 §3.9–3.10).
//!
//! Every elementary transform has an exact closed-form inverse, and a composite keeps the
//! product of the inverses in reverse order, so no general matrix inversion (and none of
//! its rounding) is ever needed.

use super::{gamma, Aabb, Point3, Vec3};

/// A row-major 4×4 matrix.
pub type Matrix4 = [[f64; 4]; 4];

const IDENTITY: Matrix4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn mul(a: &Matrix4, b: &Matrix4) -> Matrix4 {
    let mut r = [[0.0; 4]; 4];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// Whether a [`Transform`] can be used: see [`Transform::conditioning`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Conditioning {
    /// Finite and far from singular.
    Good,
    /// A matrix entry, the determinant or the size of the transform is beyond the
    /// largest `f64` (about 1.8e308).
    Overflow,
    /// The determinant or the size of the transform is below the smallest `f64`.
    Underflow,
    /// It flattens space: the determinant is negligible against the size.
    Singular,
}

/// An affine transform `m` and its inverse `inv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// The forward matrix: object space to world space.
    pub m: Matrix4,
    /// The inverse matrix: world space to object space.
    pub inv: Matrix4,
}

impl Default for Transform {
    fn default() -> Transform {
        Transform::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        m: IDENTITY,
        inv: IDENTITY,
    };

    /// A translation by `v` (RTFGU §20.1.1).
    pub fn translate(v: Vec3) -> Transform {
        let mut m = IDENTITY;
        let mut inv = IDENTITY;
        for i in 0..3 {
            m[i][3] = v[i];
            inv[i][3] = -v[i];
        }
        Transform { m, inv }
    }

    /// A scale by `s` per axis (RTFGU §20.1.2); `None` when a factor is zero or not
    /// finite, as the transform would have no inverse.
    pub fn scale(s: Vec3) -> Option<Transform> {
        let mut m = IDENTITY;
        let mut inv = IDENTITY;
        for i in 0..3 {
            let r = 1.0 / s[i];
            if !(s[i] != 0.0 && s[i].is_finite() && r.is_finite()) {
                return None;
            }
            m[i][i] = s[i];
            inv[i][i] = r;
        }
        Some(Transform { m, inv })
    }

    /// A right-handed rotation by `degrees` about the unit-or-not `axis` (Rodrigues'
    /// formula, pbrt-v4 §3.9.6); `None` for a zero axis. The inverse is the transpose.
    pub fn rotate(axis: Vec3, degrees: f64) -> Option<Transform> {
        let a = axis.try_normalize()?;
        let (s, c) = degrees.to_radians().sin_cos();
        // Exact values for the quarter turns, so that `rotate_x = 90` maps y to z exactly.
        let (s, c) = snap(degrees).unwrap_or((s, c));
        let r = [
            [
                a.x * a.x + (1.0 - a.x * a.x) * c,
                a.x * a.y * (1.0 - c) - a.z * s,
                a.x * a.z * (1.0 - c) + a.y * s,
            ],
            [
                a.x * a.y * (1.0 - c) + a.z * s,
                a.y * a.y + (1.0 - a.y * a.y) * c,
                a.y * a.z * (1.0 - c) - a.x * s,
            ],
            [
                a.x * a.z * (1.0 - c) - a.y * s,
                a.y * a.z * (1.0 - c) + a.x * s,
                a.z * a.z + (1.0 - a.z * a.z) * c,
            ],
        ];
        let mut m = IDENTITY;
        let mut inv = IDENTITY;
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = r[i][j];
                inv[j][i] = r[i][j];
            }
        }
        Some(Transform { m, inv })
    }

    /// A shear (RTFGU §20.1.4): `h[i][j]` adds `h[i][j]` times coordinate `j` to
    /// coordinate `i` (`h[0][1]` is the scene file's `xy`: `x' = x + xy·y`); the diagonal
    /// is ignored. `None` when the shear is singular.
    pub fn shear(h: [[f64; 3]; 3]) -> Option<Transform> {
        let mut a = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = if i == j { 1.0 } else { h[i][j] };
            }
        }
        let inv3 = inverse3(&a)?;
        let mut m = IDENTITY;
        let mut inv = IDENTITY;
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = a[i][j];
                inv[i][j] = inv3[i][j];
            }
        }
        Some(Transform { m, inv })
    }

    /// `self` followed by `next`: the matrix `next.m · self.m`, whose inverse is
    /// `self.inv · next.inv`.
    pub fn then(&self, next: &Transform) -> Transform {
        Transform {
            m: mul(&next.m, &self.m),
            inv: mul(&self.inv, &next.inv),
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Transform {
        Transform {
            m: self.inv,
            inv: self.m,
        }
    }

    /// The determinant of the linear (upper-left 3×3) part.
    pub fn determinant(&self) -> f64 {
        det3(&self.m)
    }

    /// Whether the forward and inverse matrices are finite and the transform is far from
    /// singular (see [`Transform::conditioning`]).
    pub fn is_well_conditioned(&self) -> bool {
        self.conditioning() == Conditioning::Good
    }

    /// Whether the transform can be used, and if not why: a matrix entry, the
    /// determinant or the product of the row lengths beyond the range of `f64`
    /// (overflow, or underflow to zero), or `|det|` negligible against the product of
    /// the row lengths (Hadamard's bound), so that the inverse would amplify rounding
    /// beyond ~1e-12. That last ratio is computed from the rows scaled to unit length
    /// (the determinant is linear in each row), so that a huge or tiny scale, which
    /// does not make a transform singular, is not mistaken for one.
    pub fn conditioning(&self) -> Conditioning {
        if !self
            .m
            .iter()
            .chain(&self.inv)
            .flatten()
            .all(|x| x.is_finite())
        {
            return Conditioning::Overflow;
        }
        let mut unit = [[0.0; 3]; 3];
        let mut rows = 1.0;
        for (i, u) in unit.iter_mut().enumerate() {
            let row = [self.m[i][0], self.m[i][1], self.m[i][2]];
            // The length without overflow in the squares: scaled by the largest entry.
            let big = row.iter().map(|x| x.abs()).fold(0.0, f64::max);
            if big == 0.0 {
                return Conditioning::Singular;
            }
            let len = big * row.iter().map(|x| (x / big).powi(2)).sum::<f64>().sqrt();
            *u = row.map(|x| x / len);
            rows *= len;
        }
        if !(det3(&unit).abs() > 1e-12) {
            return Conditioning::Singular;
        }
        let det = self.determinant();
        if !(det.is_finite() && rows.is_finite()) {
            Conditioning::Overflow
        } else if det == 0.0 || rows == 0.0 {
            Conditioning::Underflow
        } else {
            Conditioning::Good
        }
    }

    /// The image of the point `p`.
    #[inline]
    pub fn point(&self, p: Point3) -> Point3 {
        apply_point(&self.m, p)
    }

    /// The image of the direction `v` (no translation).
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        apply_vector(&self.m, v)
    }

    /// The image of the point `p` under the inverse.
    #[inline]
    pub fn inverse_point(&self, p: Point3) -> Point3 {
        apply_point(&self.inv, p)
    }

    /// The image of the direction `v` under the inverse.
    #[inline]
    pub fn inverse_vector(&self, v: Vec3) -> Vec3 {
        apply_vector(&self.inv, v)
    }

    /// The image of the normal `n`: multiplied by the inverse transpose, which keeps it
    /// perpendicular to transformed tangents (RTFGU §20.3.2; pbrt-v4 §3.10.3). Not
    /// normalised.
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        let i = &self.inv;
        Vec3::new(
            i[0][0] * n.x + i[1][0] * n.y + i[2][0] * n.z,
            i[0][1] * n.x + i[1][1] * n.y + i[2][1] * n.z,
            i[0][2] * n.x + i[1][2] * n.y + i[2][2] * n.z,
        )
    }

    /// The image of the point `p`, known to within `error` per axis, with a conservative
    /// bound on the error of the result (pbrt-v4 §6.8.4, eq. 6.31, affine case): the
    /// rounding of the transform itself, γ3 (|m00 x| + |m01 y| + |m02 z| + |m03|), plus
    /// the input error carried through, (1 + γ3)(|m00| ex + |m01| ey + |m02| ez).
    pub fn point_with_error(&self, p: Point3, error: Vec3) -> (Point3, Vec3) {
        let m = &self.m;
        let g = gamma(3);
        let mut e = [0.0; 3];
        for (i, slot) in e.iter_mut().enumerate() {
            let own = (m[i][0] * p.x).abs()
                + (m[i][1] * p.y).abs()
                + (m[i][2] * p.z).abs()
                + m[i][3].abs();
            let carried =
                m[i][0].abs() * error.x + m[i][1].abs() * error.y + m[i][2].abs() * error.z;
            *slot = g * own + (1.0 + g) * carried;
        }
        (self.point(p), e.into())
    }

    /// The box enclosing the image of `b`: the bounds of its 8 transformed corners,
    /// widened by the rounding of the transform (RTFGU §21.4; pbrt-v4 §3.10.4).
    pub fn aabb(&self, b: &Aabb) -> Aabb {
        let mut out: Option<Aabb> = None;
        for k in 0..8 {
            let c = Vec3::new(
                if k & 1 == 0 { b.min.x } else { b.max.x },
                if k & 2 == 0 { b.min.y } else { b.max.y },
                if k & 4 == 0 { b.min.z } else { b.max.z },
            );
            let (p, e) = self.point_with_error(c, Vec3::ZERO);
            let corner = Aabb::new(p - e, p + e);
            out = Some(match out {
                Some(o) => o.union(&corner),
                None => corner,
            });
        }
        out.unwrap_or(*b)
    }
}

#[inline]
fn apply_point(m: &Matrix4, p: Point3) -> Point3 {
    Vec3::new(
        m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
        m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
        m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3],
    )
}

#[inline]
fn apply_vector(m: &Matrix4, v: Vec3) -> Vec3 {
    Vec3::new(
        m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
        m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
        m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
    )
}

/// sin and cos of a multiple of 90°, exactly.
fn snap(degrees: f64) -> Option<(f64, f64)> {
    let q = degrees / 90.0;
    if q != q.round() || !q.is_finite() {
        return None;
    }
    Some(match (q as i64).rem_euclid(4) {
        0 => (0.0, 1.0),
        1 => (1.0, 0.0),
        2 => (0.0, -1.0),
        _ => (-1.0, 0.0),
    })
}

fn det3<const N: usize>(a: &[[f64; N]; N]) -> f64 {
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

/// The inverse of a 3×3 matrix by cofactors, or `None` when it is (numerically) singular.
fn inverse3(a: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let det = det3(a);
    let norm: f64 = a.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
    if !(det.abs() > 1e-12 * norm * norm * norm) {
        return None;
    }
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            // Cofactor of a[j][i] (the adjugate is the transposed cofactor matrix).
            let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
            let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
            *cell = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
        }
    }
    Some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
        (a - b).abs().max_component() <= tol
    }

    #[test]
    fn quarter_turns_are_exact_and_right_handed() {
        let rx = Transform::rotate(Vec3::X, 90.0).unwrap();
        assert_eq!(rx.vector(Vec3::Y), Vec3::Z);
        let ry = Transform::rotate(Vec3::Y, 90.0).unwrap();
        assert_eq!(ry.vector(Vec3::Z), Vec3::X);
        let rz = Transform::rotate(Vec3::Z, -90.0).unwrap();
        assert_eq!(rz.vector(Vec3::X), -Vec3::Y);
    }

    #[test]
    fn composite_times_inverse_is_identity() {
        let t = Transform::scale(Vec3::new(1.0, 2.0, 0.5))
            .unwrap()
            .then(&Transform::rotate(Vec3::new(0.0, 1.0, 1.0), 45.0).unwrap())
            .then(&Transform::shear([[0.0, 0.5, 0.0], [0.0, 0.0, 0.3], [0.2, 0.0, 0.0]]).unwrap())
            .then(&Transform::translate(Vec3::new(1.0, -2.0, 3.0)));
        let p = Vec3::new(0.3, -0.7, 2.0);
        assert!(close(t.inverse_point(t.point(p)), p, 1e-14));
        let prod = mul(&t.m, &t.inv);
        for (i, row) in prod.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((x - want).abs() < 1e-14, "{i}{j}: {x}");
            }
        }
        assert!(t.is_well_conditioned());
    }

    #[test]
    fn conditioning_tells_range_from_singularity() {
        let scale = |s: f64| Transform::scale(Vec3::splat(s)).unwrap();
        assert_eq!(scale(1e300).conditioning(), Conditioning::Overflow);
        assert_eq!(scale(1e-300).conditioning(), Conditioning::Underflow);
        assert_eq!(scale(1e100).conditioning(), Conditioning::Good);
        assert_eq!(scale(1e-100).conditioning(), Conditioning::Good);
        // Two equal rows (the inverse does not matter here).
        let mut flat = Transform::IDENTITY;
        flat.m[1] = flat.m[0];
        assert_eq!(flat.conditioning(), Conditioning::Singular);
        // A scale alone is never singular, however uneven.
        let uneven = Transform::scale(Vec3::new(1.0, 1.0, 1e-13)).unwrap();
        assert_eq!(uneven.conditioning(), Conditioning::Good);
        // Singular at any size: a huge scale of a flat transform is still flat.
        assert_eq!(
            flat.then(&scale(1e200)).conditioning(),
            Conditioning::Singular
        );
        let far = Transform::translate(Vec3::splat(1e308)).then(&scale(10.0));
        assert_eq!(far.conditioning(), Conditioning::Overflow);
    }

    #[test]
    fn operations_apply_in_order() {
        // Scale then translate: (1,0,0) → (2,0,0) → (3,0,0); the other order gives 4.
        let s = Transform::scale(Vec3::new(2.0, 1.0, 1.0)).unwrap();
        let tr = Transform::translate(Vec3::X);
        assert_eq!(s.then(&tr).point(Vec3::X), Vec3::new(3.0, 0.0, 0.0));
        assert_eq!(tr.then(&s).point(Vec3::X), Vec3::new(4.0, 0.0, 0.0));
    }

    #[test]
    fn shear_semantics_and_singularity() {
        let h = Transform::shear([[0.0, 0.5, 0.0], [0.0; 3], [0.0; 3]]).unwrap();
        assert_eq!(h.point(Vec3::new(0.0, 2.0, 0.0)), Vec3::new(1.0, 2.0, 0.0));
        // x' = x + y, y' = x + y collapses the plane onto a line.
        assert!(Transform::shear([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0; 3]]).is_none());
        assert!(Transform::scale(Vec3::new(1.0, 0.0, 1.0)).is_none());
        assert!(Transform::rotate(Vec3::ZERO, 10.0).is_none());
    }

    #[test]
    fn normals_stay_perpendicular_to_tangents() {
        let t = Transform::scale(Vec3::new(3.0, 0.2, 1.0))
            .unwrap()
            .then(&Transform::rotate(Vec3::new(1.0, 2.0, 3.0), 33.0).unwrap());
        let n = Vec3::new(1.0, 1.0, 0.0);
        let tangent = Vec3::new(1.0, -1.0, 5.0);
        assert!(n.dot(tangent).abs() < 1e-15);
        assert!(t.normal(n).dot(t.vector(tangent)).abs() < 1e-13);
    }

    #[test]
    fn error_bound_covers_the_exact_image() {
        // A point with a known input error: every point of its error box maps inside the
        // transformed box.
        let t = Transform::rotate(Vec3::new(1.0, 1.0, 0.0), 30.0)
            .unwrap()
            .then(&Transform::translate(Vec3::new(1e3, 0.0, -5.0)));
        let p = Vec3::new(1.0, 2.0, 3.0);
        let e = Vec3::splat(1e-6);
        let (q, qe) = t.point_with_error(p, e);
        for k in 0..8 {
            let c = p + Vec3::new(
                if k & 1 == 0 { -e.x } else { e.x },
                if k & 2 == 0 { -e.y } else { e.y },
                if k & 4 == 0 { -e.z } else { e.z },
            );
            let d = (t.point(c) - q).abs();
            assert!(d.x <= qe.x && d.y <= qe.y && d.z <= qe.z);
        }
    }

    #[test]
    fn aabb_of_rotated_box() {
        let b = Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0));
        let r = Transform::rotate(Vec3::Z, 45.0).unwrap().aabb(&b);
        let s = std::f64::consts::SQRT_2;
        assert!((r.max.x - s).abs() < 1e-12 && (r.min.y + s).abs() < 1e-12);
        assert!(r.max.x >= s && r.max.z >= 1.0);
    }
}
