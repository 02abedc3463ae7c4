//! The planar mapping (RTFGU §29.6).

use crate::math::Point3;

/// `(u, v)` from the xz coordinates of `p`: the image covers the square
/// `−1 ≤ x, z ≤ 1` of texture space, seen from +y with −z at the top
/// (`u = (x + 1)/2`, `v = (1 − z)/2`), and repeats with period 2 in both directions.
#[inline]
pub fn planar(p: Point3) -> [f64; 2] {
    [
        (0.5 * (p.x + 1.0)).rem_euclid(1.0),
        (0.5 * (1.0 - p.z)).rem_euclid(1.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn corners_centre_and_repeat() {
        assert_eq!(planar(Vec3::new(0.0, 7.0, 0.0)), [0.5, 0.5]);
        assert_eq!(planar(Vec3::new(-1.0, 0.0, 1.0)), [0.0, 0.0]);
        assert_eq!(planar(Vec3::new(0.5, 0.0, -0.5)), [0.75, 0.75]);
        assert_eq!(planar(Vec3::new(2.5, 0.0, -2.5)), [0.75, 0.75]);
        assert_eq!(planar(Vec3::new(-1.5, 0.0, 1.5)), [0.75, 0.75]);
    }
}
