//! The emissive material: a surface that glows (RTFGU §18.2).

use super::Shade;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::math::Vec3;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};

/// Emitted radiance `intensity · color` from the front side (along the outward
/// normal), black from behind; lights nothing else by itself — an area light samples
/// the same surface for that.
#[derive(Clone, Debug, PartialEq)]
pub struct Emissive {
    /// The emitted colour.
    pub color: Texture,
    /// Its scale (the book's `ls`).
    pub intensity: f64,
}

impl Emissive {
    /// The radiance leaving `hit` in the direction `wo` (towards the viewer).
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
