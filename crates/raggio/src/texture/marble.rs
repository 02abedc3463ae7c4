//! Marble: stripes bent by turbulence (RTFGU §31.7; Perlin, "An Image Synthesizer",
//! SIGGRAPH 1985, §"marble").

use super::fractal::Fractal;
use super::space::{mix, unit, TextureSpace};
use crate::color::Color;
use crate::hit::SurfacePoint;
use crate::math::Point3;

/// `t = ½ (1 + sin 2π (x + amplitude · turbulence(p)/W))`, `W = Σ gainⁱ`: veins across
/// the x axis of texture space, one per unit, displaced by up to `amplitude` units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marble {
    /// The turbulence that bends the stripes.
    pub fractal: Fractal,
    /// How far (texture units) the turbulence displaces the stripes.
    pub amplitude: f64,
    /// The colour at `t = 0` (the veins).
    pub color1: Color,
    /// The colour at `t = 1` (the stone).
    pub color2: Color,
    /// Where the pattern sits on the object and how large its units are.
    pub space: TextureSpace,
}

impl Marble {
    /// The blend factor `t ∈ [0, 1]` at texture-space point `p`.
    #[inline]
    pub fn value(&self, p: Point3) -> f64 {
        let phase = p.x + self.amplitude * self.fractal.turbulence(p) / self.fractal.weight();
        let t = 0.5 * (1.0 + (std::f64::consts::TAU * phase).sin());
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
