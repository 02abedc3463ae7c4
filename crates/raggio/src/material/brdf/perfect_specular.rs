//! The perfect mirror (RTFGU §24.2).

use super::reflect;
use crate::color::Color;
use crate::math::Vec3;

/// A perfect specular reflector: all reflected light leaves along the mirror direction,
/// scaled by `kr · cr`. Its BRDF is a delta, so it is never evaluated, only sampled: the
/// book's `sample_f` returns `kr · cr / (n·wi)`, which the `cos θ` of the reflection
/// integral cancels, so the reflected radiance is `kr · cr · Li(r)` (RTFGU eq. 24.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerfectSpecular {
    /// The mirror reflection coefficient `kr`.
    pub kr: f64,
}

impl PerfectSpecular {
    /// The mirror direction of `wo` and the factor `kr · cr` applied to the radiance
    /// arriving from it.
    #[inline]
    pub fn sample(&self, cr: Color, wo: Vec3, n: Vec3) -> (Vec3, Color) {
        (reflect(wo, n), cr * self.kr)
    }
}
