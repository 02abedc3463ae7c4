//! The seed's material: a constant colour wherever the object is hit.

use super::Shade;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};

/// An unlit colour: the seed's "red where hit" (RTFGU ch. 3's single-colour tracer).
#[derive(Clone, Debug, PartialEq)]
pub struct Flat {
    /// The colour returned for every hit.
    pub color: Texture,
}

impl Shade for Flat {
    #[inline]
    fn shade(&self, hit: &Hit, _: &Ray, _: &mut Tracer<'_>) -> Color {
        self.color.eval(&hit.surface)
    }
}
