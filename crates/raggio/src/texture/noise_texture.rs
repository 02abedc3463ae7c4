//! Noise, fBm and turbulence as colours: a blend of two colours by the noise value
//! (RTFGU §31.3–31.5's noise-based textures).

use super::fractal::Fractal;
use super::space::{mix, unit, TextureSpace};
use crate::color::Color;
use crate::hit::SurfacePoint;
use crate::math::Point3;

/// Which sum of octaves drives the blend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoisePattern {
    /// Fractional Brownian motion, mapped from about `[−1, 1]` to `[0, 1]`:
    /// `t = (fbm/W + 1)/2` with `W = Σ gainⁱ`. With one octave this is the plain noise.
    Fbm,
    /// Turbulence, `t = turbulence/W`.
    Turbulence,
}

/// `color1 + t (color2 − color1)` for the pattern's value `t ∈ [0, 1]` (clamped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseTexture {
    /// Fbm or turbulence.
    pub pattern: NoisePattern,
    /// The noise and its octaves.
    pub fractal: Fractal,
    /// The colour at `t = 0`.
    pub color1: Color,
    /// The colour at `t = 1`.
    pub color2: Color,
    /// Where the noise sits on the object and the size of its lattice cells.
    pub space: TextureSpace,
}

impl NoiseTexture {
    /// The blend factor `t ∈ [0, 1]` at texture-space point `p`.
    #[inline]
    pub fn value(&self, p: Point3) -> f64 {
        let w = self.fractal.weight();
        let t = match self.pattern {
            NoisePattern::Fbm => 0.5 * (self.fractal.fbm(p) / w + 1.0),
            NoisePattern::Turbulence => self.fractal.turbulence(p) / w,
        };
        unit(t)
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
