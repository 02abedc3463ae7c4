//! Wood: concentric rings about the y axis, wobbled by noise (RTFGU §31.8; Perlin 1985).

use super::fractal::Fractal;
use super::space::{mix, TextureSpace};
use crate::color::Color;
use crate::hit::SurfacePoint;
use crate::math::Point3;

/// `t = frac(rings · (r + amplitude · fbm(p)/W))` with `r = √(x² + z²)` the distance from
/// the y axis of texture space and `W = Σ gainⁱ`: each ring ramps from `color1` (early
/// wood) to `color2` (late wood) and starts again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wood {
    /// The noise that bends the rings.
    pub fractal: Fractal,
    /// Rings per texture unit, `> 0`.
    pub rings: f64,
    /// How far (texture units) the noise moves the rings.
    pub amplitude: f64,
    /// The colour at the start of a ring.
    pub color1: Color,
    /// The colour at its end.
    pub color2: Color,
    /// Where the trunk's axis is and how large its units are.
    pub space: TextureSpace,
}

impl Wood {
    /// The blend factor `t ∈ [0, 1)` at texture-space point `p`.
    #[inline]
    pub fn value(&self, p: Point3) -> f64 {
        let r = (p.x * p.x + p.z * p.z).sqrt();
        let s = self.rings * (r + self.amplitude * self.fractal.fbm(p) / self.fractal.weight());
        let t = s - s.floor();
        // `s − ⌊s⌋` can round to 1 for tiny negative s; NaN for a non-finite point.
        if (0.0..1.0).contains(&t) {
            t
        } else {
            0.0
        }
    }

    /// The colour at a surface point.
    #[inline]
    pub fn eval(&self, surface: &SurfacePoint) -> Color {
        mix(
            self.color1,
            self.color2,
            self.value(self.space.point(surface)),
        )
    }
}
