//! Materials: how a hit point turns the lights into a colour (seed §1, step 4).

mod beer_lambert;
pub mod brdf;
pub mod btdf;
mod dielectric;
mod direct;
mod emissive;
mod flat;
mod glossy_reflector;
mod matte;
mod phong;
mod reflective;
mod transparent;

pub use beer_lambert::beer_lambert;
pub use dielectric::Dielectric;
pub use direct::direct_lighting;
pub use emissive::Emissive;
pub use flat::Flat;
pub use glossy_reflector::GlossyReflector;
pub use matte::Matte;
pub use phong::Phong;
pub use reflective::Reflective;
pub use transparent::Transparent;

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
    /// Diffuse plus a glossy highlight (RTFGU ch. 15).
    Phong(Phong),
    /// Phong plus a perfect mirror (RTFGU ch. 24).
    Reflective(Reflective),
    /// Phong plus sampled glossy reflection (RTFGU ch. 25).
    GlossyReflector(GlossyReflector),
    /// Phong, a mirror and perfect transmission with fixed coefficients (RTFGU ch. 27).
    Transparent(Transparent),
    /// Fresnel reflection and transmission with Beer–Lambert media (RTFGU ch. 28).
    Dielectric(Dielectric),
    /// Light emitted from the front side (RTFGU §18.3).
    Emissive(Emissive),
}

impl Shade for Material {
    #[inline]
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        match self {
            Material::Flat(m) => m.shade(hit, ray, tracer),
            Material::Matte(m) => m.shade(hit, ray, tracer),
            Material::Phong(m) => m.shade(hit, ray, tracer),
            Material::Reflective(m) => m.shade(hit, ray, tracer),
            Material::GlossyReflector(m) => m.shade(hit, ray, tracer),
            Material::Transparent(m) => m.shade(hit, ray, tracer),
            Material::Dielectric(m) => m.shade(hit, ray, tracer),
            Material::Emissive(m) => m.shade(hit, ray, tracer),
        }
    }
}

impl Material {
    /// The `type` names of the materials in scene files, in the enum's order.
    pub const NAMES: &'static [&'static str] = &[
        "flat",
        "matte",
        "phong",
        "reflective",
        "glossy_reflector",
        "transparent",
        "dielectric",
        "emissive",
    ];

    /// This material's `type` name in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            Material::Flat(_) => "flat",
            Material::Matte(_) => "matte",
            Material::Phong(_) => "phong",
            Material::Reflective(_) => "reflective",
            Material::GlossyReflector(_) => "glossy_reflector",
            Material::Transparent(_) => "transparent",
            Material::Dielectric(_) => "dielectric",
            Material::Emissive(_) => "emissive",
        }
    }

    /// The colour of a material that ignores the lights and the hit point (`flat`), so the
    /// tracer can skip computing the surface.
    #[inline]
    pub fn unlit(&self) -> Option<Color> {
        match self {
            Material::Flat(m) => m.color.constant(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_list_every_material_once() {
        let m = Material::Emissive(Emissive {
            color: Color::WHITE.into(),
            intensity: 1.0,
        });
        assert!(Material::NAMES.contains(&m.name()));
        let mut names = Material::NAMES.to_vec();
        names.dedup();
        assert_eq!(names.len(), 8);
    }
}
