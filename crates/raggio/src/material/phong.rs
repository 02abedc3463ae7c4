//! The Phong material: ambient, Lambertian diffuse and a glossy highlight (RTFGU ch. 15).

use super::brdf::{GlossySpecular, Lambertian};
use super::direct::direct_lighting;
use super::Shade;
use crate::bsdf::{GlossyLobe, PhongBxdf};
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::math::Vec3;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};

/// `L = ka·cd·La + Σ (kd·cd/π + ks·cs·(r·wo)^e) · E · cos θ`, `r` the mirror direction
/// of the light direction `wi` (RTFGU eq. 15.8).
///
/// The highlight is the book's, **not energy-normalised** (see [`GlossySpecular`]):
/// `ks·cs` is its peak BRDF value, reached where the viewer sits in the mirror
/// direction of the light, whatever the exponent. Both sides shade alike, as matte.
#[derive(Clone, Debug, PartialEq)]
pub struct Phong {
    /// The diffuse colour `cd`.
    pub color: Texture,
    /// The ambient reflection coefficient `ka`.
    pub ka: f64,
    /// The diffuse reflection coefficient `kd`.
    pub kd: f64,
    /// The specular reflection coefficient `ks`.
    pub ks: f64,
    /// The specular exponent `e`.
    pub exp: f64,
    /// The specular colour `cs`.
    pub cs: Texture,
}

impl Phong {
    /// The ambient and direct radiance towards the unit direction `wo`, with `n` the
    /// normal facing the viewer: the part every Phong-based material starts from.
    pub fn direct(&self, hit: &Hit, wo: Vec3, n: Vec3, tracer: &mut Tracer<'_>) -> Color {
        let cd = self.color.eval(&hit.surface);
        // La: constant, or occlusion-weighted (RTFGU ch. 17); with ka = 0 the term is
        // zero, so the occlusion rays are skipped.
        let ambient = if self.ka > 0.0 {
            Lambertian { kd: self.ka }.rho(cd) * tracer.ambient(&hit.surface, n)
        } else {
            Color::BLACK
        };
        // The BSDF's f (`Material::bsdf`), evaluated about `n` in world space.
        let bxdf = self.bxdf_with(cd, hit, GlossyLobe::NONE);
        if bxdf.is_diffuse() {
            let diffuse = bxdf.diffuse.f(cd);
            return ambient + direct_lighting(hit, n, tracer, |_| diffuse);
        }
        ambient + direct_lighting(hit, n, tracer, |wi| bxdf.eval_about(n, wo, wi))
    }
}

impl Phong {
    /// The BSDF of the Phong part at `hit` (see [`crate::bsdf::PhongBxdf`]), with
    /// `extra` as its second glossy lobe (the glossy reflector's).
    pub fn bxdf(&self, hit: &Hit, extra: GlossyLobe) -> PhongBxdf {
        self.bxdf_with(self.color.eval(&hit.surface), hit, extra)
    }

    /// [`Phong::bxdf`] with the diffuse colour `cd` evaluated already.
    fn bxdf_with(&self, cd: Color, hit: &Hit, extra: GlossyLobe) -> PhongBxdf {
        let highlight = if self.ks > 0.0 {
            GlossyLobe {
                cs: self.cs.eval(&hit.surface),
                lobe: GlossySpecular {
                    ks: self.ks,
                    exp: self.exp,
                },
            }
        } else {
            GlossyLobe::NONE
        };
        PhongBxdf {
            cd,
            diffuse: Lambertian { kd: self.kd },
            lobes: [highlight, extra],
        }
    }
}

/// The unit direction back along `ray` and the normal turned to face it.
#[inline]
pub(crate) fn view(hit: &Hit, ray: &Ray) -> (Vec3, Vec3) {
    (-ray.direction.normalize(), hit.facing_normal(ray.direction))
}

impl Shade for Phong {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        let (wo, n) = view(hit, ray);
        self.direct(hit, wo, n, tracer)
    }
}
