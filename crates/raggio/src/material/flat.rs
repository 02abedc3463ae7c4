//! The seed's material: a constant colour wherever the object is hit.

use super::Shade;
use crate::color::Color;
use crate::hit::Hit;
use crate::ray::{Ray, RayStats};
use crate::world::World;

/// An unlit colour: the seed's "red where hit" (RTFGU ch. 3's single-colour tracer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flat {
    /// The colour returned for every hit.
    pub color: Color,
}

impl Shade for Flat {
    #[inline]
    fn shade(&self, _: &Hit, _: &Ray, _: &World, _: &mut RayStats) -> Color {
        self.color
    }
}
