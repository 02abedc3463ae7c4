//! Orthonormal bases: a local frame around a normal.

use super::Vec3;

/// A right-handed orthonormal frame `(u, v, w)`, `w` usually a surface normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Onb {
    /// First tangent.
    pub u: Vec3,
    /// Second tangent.
    pub v: Vec3,
    /// The axis the frame is built around.
    pub w: Vec3,
}

impl Onb {
    /// A frame around the unit vector `w`, by the branchless construction of Duff et al.,
    /// "Building an Orthonormal Basis, Revisited" (JCGT 2017).
    #[inline]
    pub fn from_w(w: Vec3) -> Onb {
        let sign = 1.0f64.copysign(w.z);
        let a = -1.0 / (sign + w.z);
        let b = w.x * w.y * a;
        let u = Vec3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x);
        let v = Vec3::new(b, sign + w.y * w.y * a, -w.y);
        Onb { u, v, w }
    }

    /// The world direction of local coordinates `(x, y, z)`: `x u + y v + z w`.
    #[inline]
    pub fn to_world(&self, local: Vec3) -> Vec3 {
        self.u * local.x + self.v * local.y + self.w * local.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_orthonormal_and_right_handed() {
        for w in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(1.0, 2.0, -3.0).normalize(),
            Vec3::new(0.0, -1e-9, -1.0).normalize(),
        ] {
            let f = Onb::from_w(w);
            for (a, b) in [(f.u, f.v), (f.v, f.w), (f.u, f.w)] {
                assert!(a.dot(b).abs() < 1e-12);
            }
            for a in [f.u, f.v, f.w] {
                assert!((a.length() - 1.0).abs() < 1e-12);
            }
            assert!((f.u.cross(f.v) - f.w).length() < 1e-12);
        }
    }
}
