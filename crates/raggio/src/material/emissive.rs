//! Emissive surfaces: light that a surface gives off itself (RTFGU §18.3).

use super::Shade;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::math::Vec3;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};

/// A surface that emits radiance `ls·ce` from its front side (the side its outward
/// normal points to) and nothing from the back, as the book's `Emissive`. It reflects
/// nothing: its `shade` is its emission.
#[derive(Clone, Debug, PartialEq)]
pub struct Emissive {
    /// The emitted colour `ce`.
    pub color: Texture,
    /// The radiance scale `ls`.
    pub intensity: f64,
}

impl Emissive {
    /// The radiance emitted from `hit` towards `wo` (any length, pointing away from the
    /// surface): `ls·ce` on the front side, black behind.
    #[inline]
    pub fn emitted(&self, hit: &Hit, wo: Vec3) -> Color {
        if hit.normal().dot(wo) > 0.0 {
            self.color.eval(&hit.surface) * self.intensity
        } else {
            Color::BLACK
        }
    }
}

impl Shade for Emissive {
    #[inline]
    fn shade(&self, hit: &Hit, ray: &Ray, _: &mut Tracer<'_>) -> Color {
        self.emitted(hit, -ray.direction)
    }
}
