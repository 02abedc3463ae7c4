//! Materials: how a hit point turns the lights into a colour (seed §1, step 4).

mod emissive;
mod flat;
mod matte;

pub use emissive::Emissive;
pub use flat::Flat;
pub use matte::Matte;

use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;

/// A material shades a hit: the outgoing radiance towards the ray's origin.
pub trait Shade {
    /// The radiance leaving `hit` back along `ray`. The `tracer` gives the world and its
    /// lights, casts shadow and secondary rays, and supplies random samples.
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color;
}

/// The materials raggio knows, dispatched statically.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// The seed's per-object colour, unlit.
    Flat(Flat),
    /// Lambertian diffuse with an ambient term (RTFGU ch. 14).
    Matte(Matte),
    /// A glowing surface (the visible part of an area light, RTFGU §18.2).
    Emissive(Emissive),
}

impl Shade for Material {
    #[inline]
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        match self {
            Material::Flat(m) => m.shade(hit, ray, tracer),
            Material::Matte(m) => m.shade(hit, ray, tracer),
            Material::Emissive(m) => m.shade(hit, ray, tracer),
        }
    }
}

impl Material {
    /// The colour of a material that ignores the lights and the hit point (`flat`), so the
    /// tracer can skip computing the surface.
    #[inline]
    pub fn unlit(&self) -> Option<Color> {
        match self {
            Material::Flat(m) => m.color.constant(),
            Material::Matte(_) | Material::Emissive(_) => None,
        }
    }
}
