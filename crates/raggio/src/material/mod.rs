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
use crate::texture::Evaluate;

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
    // Always inlined: the dispatch is a jump table, and out of line it was a call of its
    // own per shading point on top of the material's.
    #[inline(always)]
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
    /// Whether shading reads the surface's (u, v) parameters, which the nearest-hit
    /// search then computes (see [`crate::world::World::hit_at`]). Always inlined: it
    /// is asked once per hit.
    #[inline(always)]
    pub fn uses_uv(&self) -> bool {
        let phong = |p: &Phong| p.color.uses_uv() || p.cs.uses_uv();
        match self {
            Material::Flat(m) => m.color.uses_uv(),
            Material::Matte(m) => m.color.uses_uv(),
            Material::Phong(m) => phong(m),
            Material::Reflective(m) => phong(&m.phong) || m.cr.uses_uv(),
            Material::GlossyReflector(m) => phong(&m.phong) || m.cr.uses_uv(),
            Material::Transparent(m) => phong(&m.phong) || m.cr.uses_uv(),
            Material::Dielectric(m) => phong(&m.phong),
            Material::Emissive(m) => m.color.uses_uv(),
        }
    }

    /// The material's diffuse (base) reflectance at `hit`: the `albedo` AOV, what
    /// denoisers take as the surface's colour (Mitsuba 3's
    /// `BSDF::eval_diffuse_reflectance`, which its `aov` integrator writes). The
    /// diffuse lobe's `kd·cd` for matte and phong, and for the materials built on a
    /// phong (reflective, glossy reflector, transparent, dielectric) their phong's;
    /// a flat material's colour; an emissive one's `color·intensity` (it has no
    /// reflection: its colour is what it shows).
    pub fn albedo(&self, hit: &Hit) -> Color {
        let phong = |p: &Phong| p.color.eval(&hit.surface) * p.kd;
        match self {
            Material::Flat(m) => m.color.eval(&hit.surface),
            Material::Matte(m) => m.color.eval(&hit.surface) * m.kd,
            Material::Phong(m) => phong(m),
            Material::Reflective(m) => phong(&m.phong),
            Material::GlossyReflector(m) => phong(&m.phong),
            Material::Transparent(m) => phong(&m.phong),
            Material::Dielectric(m) => phong(&m.phong),
            Material::Emissive(m) => m.color.eval(&hit.surface) * m.intensity,
        }
    }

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

    #[test]
    fn uses_uv_sees_a_uv_image_in_any_texture_slot() {
        use crate::texture::mapping::Mapping;
        use crate::texture::{ImageMap, ImageTexture, Texture, TextureSpace};
        use std::sync::Arc;
        let image = |mapping| {
            Texture::Image(ImageTexture {
                image: Arc::new(ImageMap::from_texels(1, 1, vec![[1.0; 3]]).unwrap()),
                mapping,
                space: TextureSpace::default(),
            })
        };
        let plain = Texture::Constant(Color::WHITE);
        let phong = |color: Texture, cs: Texture| Phong {
            color,
            ka: 0.0,
            kd: 1.0,
            ks: 0.0,
            exp: 1.0,
            cs,
        };
        let all = |color: Texture, cs: Texture, cr: Texture| {
            vec![
                Material::Flat(Flat {
                    color: color.clone(),
                }),
                Material::Matte(Matte {
                    color: color.clone(),
                    ka: 0.0,
                    kd: 1.0,
                }),
                Material::Phong(phong(color.clone(), cs.clone())),
                Material::Reflective(Reflective {
                    phong: phong(color.clone(), cs.clone()),
                    kr: 1.0,
                    cr: cr.clone(),
                }),
                Material::Emissive(Emissive {
                    color,
                    intensity: 1.0,
                }),
            ]
        };
        // Nothing reads (u, v): constants and the point-based spherical mapping.
        let spherical = image(Mapping::Spherical);
        for m in all(plain.clone(), spherical.clone(), spherical.clone()) {
            assert!(!m.uses_uv(), "{}", m.name());
        }
        // A uv image in the colour slot is seen by every material; in cs and cr by
        // those that have them.
        let uv = image(Mapping::Uv);
        for m in all(uv.clone(), plain.clone(), plain.clone()) {
            assert!(m.uses_uv(), "{}", m.name());
        }
        assert!(Material::Phong(phong(plain.clone(), uv.clone())).uses_uv());
        assert!(Material::Reflective(Reflective {
            phong: phong(plain.clone(), plain),
            kr: 1.0,
            cr: uv,
        })
        .uses_uv());
    }
}
