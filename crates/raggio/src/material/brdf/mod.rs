//! Bidirectional reflectance distribution functions (RTFGU ch. 13): the reflective
//! parts that materials are assembled from.

mod glossy_specular;
mod lambertian;

pub use glossy_specular::GlossySpecular;
pub use lambertian::Lambertian;

use crate::math::Vec3;

/// The mirror direction of `wo` about the unit normal `n`: `r = −wo + 2 (n·wo) n`
/// (RTFGU §15.2, eq. 15.2). It has the same angle to `n` as `wo` (`r·n = wo·n`) and the
/// same length, on either side of the surface.
#[inline]
pub fn reflect(wo: Vec3, n: Vec3) -> Vec3 {
    n * (2.0 * n.dot(wo)) - wo
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn axis_aligned_reflections_are_exact() {
        assert_eq!(
            reflect(Vec3::new(1.0, 1.0, 0.0), Vec3::Y),
            Vec3::new(-1.0, 1.0, 0.0)
        );
        assert_eq!(reflect(Vec3::Z, Vec3::Z), Vec3::Z);
        assert_eq!(
            reflect(Vec3::new(0.6, 0.0, 0.8), Vec3::Z),
            Vec3::new(-0.6, 0.0, 0.8)
        );
        assert_eq!(
            reflect(Vec3::new(0.0, -3.0, 4.0), -Vec3::Z),
            Vec3::new(0.0, 3.0, 4.0)
        );
    }

    fn unit() -> impl Strategy<Value = Vec3> {
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_filter_map("non-zero", |(x, y, z)| {
            let v = Vec3::new(x, y, z);
            (v.length() > 1e-3).then(|| v.normalize())
        })
    }

    proptest! {
        #[test]
        fn reflection_keeps_the_angle_and_the_length(wo in unit(), n in unit()) {
            let r = reflect(wo, n);
            prop_assert!((r.dot(n) - wo.dot(n)).abs() < 1e-14);
            prop_assert!((r.length() - 1.0).abs() < 1e-14);
            // The tangential part flips: r + wo lies along n.
            prop_assert!((r + wo).cross(n).length() < 1e-14);
        }
    }
}
