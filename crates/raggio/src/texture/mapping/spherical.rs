//! The spherical mapping (RTFGU §29.4).

use super::longitude;
use crate::math::Point3;

/// `(u, v)` of the direction of `p` from the texture origin: `u` its longitude about +y
/// (`longitude`), `v = 1 − θ/π` with θ the polar angle from +y (so `v = 1` at the north
/// pole, `½` on the equator, `0` at the south pole). The origin itself maps to `(½, ½)`.
#[inline]
pub fn spherical(p: Point3) -> [f64; 2] {
    let len = p.length();
    if !(len > 0.0) {
        return [0.5, 0.5];
    }
    let cos_theta = (p.y / len).clamp(-1.0, 1.0);
    [longitude(p), 1.0 - cos_theta.acos() / std::f64::consts::PI]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn poles_equator_and_seam() {
        assert_eq!(spherical(Vec3::new(0.0, 3.0, 0.0))[1], 1.0);
        assert_eq!(spherical(Vec3::new(0.0, -3.0, 0.0))[1], 0.0);
        assert_eq!(spherical(Vec3::new(0.0, 0.0, 2.0)), [0.5, 0.5]);
        assert_eq!(spherical(Vec3::new(2.0, 0.0, 0.0)), [0.75, 0.5]);
        assert_eq!(spherical(Vec3::new(-2.0, 0.0, 0.0)), [0.25, 0.5]);
        // Either side of the seam on −z: u near 1 and near 0.
        let east = spherical(Vec3::new(1e-9, 0.0, -1.0))[0];
        let west = spherical(Vec3::new(-1e-9, 0.0, -1.0))[0];
        assert!(east > 1.0 - 1e-9 && east <= 1.0 && (0.0..1e-9).contains(&west));
        // 45° north on +z: θ = π/4, v = ¾.
        assert!((spherical(Vec3::new(0.0, 1.0, 1.0))[1] - 0.75).abs() < 1e-15);
        assert_eq!(spherical(Vec3::ZERO), [0.5, 0.5]);
    }
}
