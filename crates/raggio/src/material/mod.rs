//! Materials: how a hit point turns the lights into a colour (seed §1, step 4).

mod beer_lambert;
pub mod brdf;
mod bsdf_shade;
pub mod btdf;
mod conductor;
mod dielectric;
mod direct;
mod emissive;
mod flat;
mod glossy_reflector;
mod matte;
mod phong;
mod plastic;
mod reflective;
mod roughdielectric;
mod transparent;

pub use beer_lambert::beer_lambert;
pub use conductor::{Conductor, RoughConductor};
pub use dielectric::Dielectric;
pub use direct::direct_lighting;
pub use emissive::Emissive;
pub use flat::Flat;
pub use glossy_reflector::GlossyReflector;
pub use matte::Matte;
pub use phong::Phong;
pub use plastic::Plastic;
pub use reflective::Reflective;
pub use roughdielectric::RoughDielectric;
pub use transparent::Transparent;

use crate::bsdf::{Bsdf, BxdfKind, GlossyLobe, Interface, LambertianBxdf, SpecularBxdf};
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::math::Vec3;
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
    /// A smooth metal (Mitsuba 3's `conductor`).
    Conductor(Conductor),
    /// A GGX rough metal (Mitsuba 3's `roughconductor`).
    RoughConductor(RoughConductor),
    /// GGX rough glass (Mitsuba 3's `roughdielectric`).
    RoughDielectric(RoughDielectric),
    /// A diffuse base under a smooth coating (Mitsuba 3's `plastic`).
    Plastic(Plastic),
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
            Material::Conductor(m) => m.shade(hit, ray, tracer),
            Material::RoughConductor(m) => m.shade(hit, ray, tracer),
            Material::RoughDielectric(m) => m.shade(hit, ray, tracer),
            Material::Plastic(m) => m.shade(hit, ray, tracer),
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
            Material::Conductor(_) | Material::RoughConductor(_) | Material::RoughDielectric(_) => {
                false
            }
            Material::Plastic(m) => m.diffuse_reflectance.uses_uv(),
        }
    }

    /// The material's diffuse (base) reflectance at `hit`: the `albedo` AOV, what
    /// denoisers take as the surface's colour (Mitsuba 3's
    /// `BSDF::eval_diffuse_reflectance`, which its `aov` integrator writes). The
    /// diffuse lobe's `kd·cd` for matte and phong, and for the materials built on a
    /// phong (reflective, glossy reflector, transparent, dielectric) their phong's;
    /// a flat material's colour; an emissive one's `color·intensity` (it has no
    /// reflection: its colour is what it shows); plastic's `diffuse_reflectance`; a
    /// conductor's reflectance at normal incidence, `specular_reflectance · F(1)` (Open
    /// Image Denoise's advice for metals, where Mitsuba writes 0); a rough dielectric's
    /// `specular_transmittance`.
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
            Material::Conductor(m) => normal_reflectance(&m.ior, m.specular_reflectance),
            Material::RoughConductor(m) => normal_reflectance(&m.ior, m.specular_reflectance),
            Material::RoughDielectric(m) => m.specular_transmittance,
            Material::Plastic(m) => m.diffuse_reflectance.eval(&hit.surface),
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
        "conductor",
        "roughconductor",
        "roughdielectric",
        "plastic",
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
            Material::Conductor(_) => "conductor",
            Material::RoughConductor(_) => "roughconductor",
            Material::RoughDielectric(_) => "roughdielectric",
            Material::Plastic(_) => "plastic",
        }
    }

    /// The BSDF of this material at `hit`, seen from the unit direction `wo` (pointing
    /// away from the surface, towards the viewer), for the integrators that work with
    /// BSDFs and pdfs (pbrt-v4 ch. 9): `None` for materials that reflect nothing
    /// (`flat`, `emissive`). Two-sided materials put the frame's normal on the side of
    /// `wo`; those that transmit keep the outward normal, and so do the one-sided
    /// materials of Mitsuba 3 (`conductor`, `roughconductor`, `plastic`), which are
    /// black from behind as there.
    pub fn bsdf(&self, hit: &Hit, wo: Vec3) -> Option<Bsdf> {
        match self {
            Material::Matte(m) => {
                let n = hit.facing_normal(-wo);
                let r = m.color.eval(&hit.surface) * m.kd;
                Some(Bsdf::new(n, BxdfKind::Lambertian(LambertianBxdf { r })))
            }
            Material::Phong(m) => {
                let bxdf = m.bxdf(hit, GlossyLobe::NONE);
                Some(Bsdf::new(hit.facing_normal(-wo), BxdfKind::Phong(bxdf)))
            }
            Material::GlossyReflector(m) => {
                let reflection = if m.kr > 0.0 {
                    GlossyLobe::normalised(m.kr, m.cr.eval(&hit.surface), m.exp_r)
                } else {
                    GlossyLobe::NONE
                };
                let bxdf = m.phong.bxdf(hit, reflection);
                Some(Bsdf::new(hit.facing_normal(-wo), BxdfKind::Phong(bxdf)))
            }
            Material::Reflective(m) => {
                let interface = Interface::Mirror {
                    r: m.cr.eval(&hit.surface) * m.kr,
                };
                Some(specular(hit.facing_normal(-wo), &m.phong, hit, interface))
            }
            Material::Transparent(m) => {
                let interface = Interface::Fixed {
                    r: m.cr.eval(&hit.surface) * m.kr,
                    kt: m.kt,
                    ior: m.ior,
                };
                Some(specular(hit.normal(), &m.phong, hit, interface))
            }
            Material::Dielectric(m) => {
                let interface = Interface::Fresnel {
                    ior: m.ior,
                    ior_out: m.ior_out,
                };
                Some(specular(hit.normal(), &m.phong, hit, interface))
            }
            Material::Conductor(m) => Some(m.bsdf(hit)),
            Material::RoughConductor(m) => Some(m.bsdf(hit)),
            Material::RoughDielectric(m) => Some(m.bsdf(hit)),
            Material::Plastic(m) => Some(m.bsdf(hit)),
            Material::Flat(_) | Material::Emissive(_) => None,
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

/// A conductor's reflectance at normal incidence, per channel.
fn normal_reflectance(ior: &crate::bsdf::ComplexIor, scale: Color) -> Color {
    let f = crate::bsdf::fresnel_conductor;
    Color::new(
        f(1.0, ior.eta.r, ior.k.r),
        f(1.0, ior.eta.g, ior.k.g),
        f(1.0, ior.eta.b, ior.k.b),
    ) * scale
}

/// The BSDF of the book's specular materials: `interface` and the Phong part, about
/// the normal `n`.
fn specular(n: Vec3, phong: &Phong, hit: &Hit, interface: Interface) -> Bsdf {
    let bxdf = SpecularBxdf {
        phong: phong.bxdf(hit, GlossyLobe::NONE),
        interface,
    };
    Bsdf::new(n, BxdfKind::Specular(bxdf))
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
        assert_eq!(names.len(), 12);
    }

    /// The BSDF the path tracer gets is what the book's shading evaluates: for every
    /// material its `f` at random directions equals the Phong part's world-space
    /// `eval_about` (the book's direct lighting) to rounding, the delta lobes are on the
    /// BSDF, and `flat` and `emissive` have none.
    #[test]
    fn every_material_has_the_bsdf_its_shading_uses() {
        use crate::bsdf::{BsdfFlags, Bxdf};
        use crate::hit::SurfacePoint;
        use crate::texture::Texture;
        let n = Vec3::new(0.3, -0.2, 0.9).normalize();
        let hit = Hit {
            t: 1.0,
            surface: SurfacePoint::new(Vec3::ZERO, n, Vec3::ZERO, [0.0; 2], Vec3::ZERO),
            object: 0,
            material: 0,
        };
        let phong = Phong {
            color: Color::new(0.8, 0.5, 0.2).into(),
            ka: 0.1,
            kd: 0.6,
            ks: 0.3,
            exp: 15.0,
            cs: Color::new(1.0, 0.9, 0.9).into(),
        };
        let cr: Texture = Color::new(0.9, 0.8, 0.7).into();
        let materials = [
            Material::Phong(phong.clone()),
            Material::Reflective(Reflective {
                phong: phong.clone(),
                kr: 0.5,
                cr: cr.clone(),
            }),
            Material::GlossyReflector(GlossyReflector {
                phong: phong.clone(),
                kr: 0.5,
                cr: cr.clone(),
                exp_r: 40.0,
            }),
            Material::Transparent(Transparent {
                phong: phong.clone(),
                kr: 0.1,
                cr,
                kt: 0.8,
                ior: 1.5,
            }),
            Material::Dielectric(Dielectric {
                phong: phong.clone(),
                ior: 1.5,
                ior_out: 1.0,
                cf_in: Color::WHITE,
                cf_out: Color::WHITE,
            }),
        ];
        let mut rng = crate::sampling::Pcg32::new(41, 42);
        for m in &materials {
            let mut checked = 0;
            for _ in 0..2000 {
                let d = |r: &mut crate::sampling::Pcg32| {
                    crate::sampling::mapping::uniform_sphere([r.next_f64(), r.next_f64()])
                };
                let (wo, wi) = (d(&mut rng), d(&mut rng));
                let bsdf = m.bsdf(&hit, wo).unwrap();
                let facing = hit.facing_normal(-wo);
                if !(facing.dot(wi) > 0.0) {
                    continue;
                }
                let book = match m {
                    Material::GlossyReflector(g) => {
                        let reflection = crate::bsdf::GlossyLobe::normalised(
                            g.kr,
                            Color::new(0.9, 0.8, 0.7),
                            g.exp_r,
                        );
                        g.phong.bxdf(&hit, reflection)
                    }
                    _ => phong.bxdf(&hit, crate::bsdf::GlossyLobe::NONE),
                }
                .eval_about(facing, wo, wi);
                let f = bsdf.eval(wo, wi);
                let err = (f.r - book.r).abs() + (f.g - book.g).abs() + (f.b - book.b).abs();
                assert!(err < 1e-12, "{}: {f:?} vs {book:?}", m.name());
                checked += 1;
            }
            assert!(checked > 500, "{}", m.name());
            let delta = !matches!(m, Material::Phong(_) | Material::GlossyReflector(_));
            assert_eq!(bsdf_flags(m, &hit).is_specular(), delta, "{}", m.name());
            if matches!(m, Material::Transparent(_) | Material::Dielectric(_)) {
                assert!(bsdf_flags(m, &hit).contains(BsdfFlags::TRANSMISSION));
            }
        }
        let flat = Material::Flat(Flat {
            color: Color::WHITE.into(),
        });
        let emissive = Material::Emissive(Emissive {
            color: Color::WHITE.into(),
            intensity: 1.0,
        });
        assert!(flat.bsdf(&hit, n).is_none() && emissive.bsdf(&hit, n).is_none());

        fn bsdf_flags(m: &Material, hit: &Hit) -> BsdfFlags {
            m.bsdf(hit, hit.normal()).unwrap().bxdf.flags()
        }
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
