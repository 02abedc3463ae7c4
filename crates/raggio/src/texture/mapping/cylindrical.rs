//! The cylindrical mapping (RTFGU §29.5).

use super::longitude;
use crate::math::Point3;

/// `(u, v)` on the cylinder of axis +y through the texture origin: `u` the longitude of
/// `p` about the axis (`longitude`), `v = (y + 1)/2`, so the image covers the height
/// `−1 ≤ y ≤ 1` of texture space (its top and bottom rows repeat beyond).
#[inline]
pub fn cylindrical(p: Point3) -> [f64; 2] {
    [longitude(p), 0.5 * (p.y + 1.0)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn height_and_longitude() {
        assert_eq!(cylindrical(Vec3::new(0.0, -1.0, 5.0)), [0.5, 0.0]);
        assert_eq!(cylindrical(Vec3::new(5.0, 1.0, 0.0)), [0.75, 1.0]);
        assert_eq!(cylindrical(Vec3::new(-5.0, 0.0, 0.0)), [0.25, 0.5]);
        // The radius does not matter.
        assert_eq!(
            cylindrical(Vec3::new(0.3, 0.2, 0.3)),
            cylindrical(Vec3::new(3.0, 0.2, 3.0))
        );
        // The seam on −z.
        assert!(cylindrical(Vec3::new(1e-12, 0.0, -1.0))[0] > 1.0 - 1e-9);
        assert!(cylindrical(Vec3::new(-1e-12, 0.0, -1.0))[0] < 1e-9);
    }
}
