//! The transparent material: Phong, a mirror and perfect transmission (RTFGU ch. 27).

use super::phong::{view, Phong};
use super::Shade;
use crate::bsdf::Interface;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};
use crate::world::offset_ray_origin;

/// `L = Phong + kr·cr·Li(r) + kt/η²·Li(t)`, with `t` the refracted direction of Snell's
/// law through a surface of index of refraction `ior` (inside, relative to the outside)
/// and `η` the relative index of the crossing (`ior` going in, `1/ior` going out).
/// Under total internal reflection there is no transmitted ray and the mirror reflects
/// everything: `L = Phong + Li(r)` (RTFGU §27.4).
///
/// The coefficients are the book's, fixed; [`super::Dielectric`] computes them from the
/// Fresnel equations instead. Shadow rays treat the surface as opaque, as in the book.
/// The two rays are the delta lobes of its BSDF ([`crate::bsdf::Interface::Fixed`]); the
/// fixed `kr + kt` need not be 1, so the BSDF conserves energy only when the scene
/// makes it so.
#[derive(Clone, Debug, PartialEq)]
pub struct Transparent {
    /// The direct part (highlights).
    pub phong: Phong,
    /// The mirror reflection coefficient `kr`.
    pub kr: f64,
    /// The mirror colour `cr`.
    pub cr: Texture,
    /// The transmission coefficient `kt`.
    pub kt: f64,
    /// The index of refraction inside the surface.
    pub ior: f64,
}

impl Shade for Transparent {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        let (wo, n) = view(hit, ray);
        let mut radiance = self.phong.direct(hit, wo, n, tracer);
        // Beyond the last bounce both rays would be black: skip building them.
        if tracer.depth >= tracer.integrator.max_depth() {
            return radiance;
        }
        // The BSDF's delta lobes, in its frame about the outward normal.
        let interface = Interface::Fixed {
            r: Color::BLACK,
            kt: self.kt,
            ior: self.ior,
        };
        let (mirror, transmitted) = interface.deltas_at(hit.normal(), wo);
        let Some(mirror) = mirror else {
            return radiance;
        };
        let reflected = Ray::new(offset_ray_origin(&hit.surface, mirror.wi), mirror.wi);
        match transmitted {
            // Total internal reflection: the mirror's weight is 1.
            None => radiance += tracer.trace_secondary(&reflected),
            Some(t) => {
                if self.kr > 0.0 {
                    let cr = self.cr.eval(&hit.surface);
                    radiance += cr * self.kr * tracer.trace_secondary(&reflected);
                }
                if t.weight.r > 0.0 {
                    let transmitted = Ray::new(offset_ray_origin(&hit.surface, t.wi), t.wi);
                    radiance += tracer.trace_secondary(&transmitted) * t.weight;
                }
            }
        }
        radiance
    }
}
