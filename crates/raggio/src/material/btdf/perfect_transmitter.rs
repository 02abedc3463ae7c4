//! Perfect transmission through a dielectric boundary (RTFGU §27.2).

use super::{oriented, refract};
use crate::math::Vec3;

/// A perfect transmitter: a fraction `kt` of the light passes along Snell's direction.
///
/// The transmitted radiance is scaled by `1/η²` (η the relative index of the crossing),
/// because radiance is flux per solid angle and the solid angle of a beam is compressed
/// by η² on entering a denser medium (RTFGU eq. 27.9; pbrt-v4 §9.5.2). The book's
/// `sample_f` returns `kt/η² / |n·wt|`, which the cosine of the integral cancels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerfectTransmitter {
    /// The transmission coefficient `kt`.
    pub kt: f64,
    /// The index of refraction inside the surface (relative to the outside).
    pub ior: f64,
}

impl PerfectTransmitter {
    /// The transmitted direction of `wo` at a surface with outward unit normal `outward`
    /// and the factor `kt/η²` on the radiance arriving along it; `None` under total
    /// internal reflection.
    #[inline]
    pub fn sample(&self, wo: Vec3, outward: Vec3) -> Option<(Vec3, f64)> {
        let (n, eta) = oriented(wo, outward, self.ior, 1.0);
        refract(wo, n, eta).map(|wt| (wt, self.kt / (eta * eta)))
    }
}
