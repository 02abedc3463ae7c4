//! The dielectric material: Fresnel reflection and transmission with coloured media
//! (RTFGU ch. 28).

use super::beer_lambert::beer_lambert;
use super::phong::{view, Phong};
use super::Shade;
use crate::bsdf::Interface;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;
use crate::world::offset_ray_origin;

/// A boundary between two dielectrics, of indices `ior` inside and `ior_out` outside
/// (the book's `eta_in`, `eta_out`), each medium tinted by a filter colour.
///
/// `L = Phong + kr·A·Li(r) + kt/η²·A'·Li(t)`, with `kr`, `kt` the exact Fresnel
/// reflectance and transmittance ([`fresnel_dielectric`]), `η` the relative index of the
/// crossing and `A = cf^d` the Beer–Lambert attenuation along the traced ray's length
/// `d` to its next hit, `cf` the filter of the medium the ray travels through (`cf_in`
/// inside, `cf_out` outside; RTFGU §28.6). Under total internal reflection `L = Phong +
/// A·Li(r)`. Shadow rays treat the surface as opaque, as in the book.
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// The direct part (highlights).
    pub phong: Phong,
    /// The index of refraction inside.
    pub ior: f64,
    /// The index of refraction outside.
    pub ior_out: f64,
    /// The filter colour inside: the fraction of radiance left per unit length.
    pub cf_in: Color,
    /// The filter colour outside.
    pub cf_out: Color,
}

impl Shade for Dielectric {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        let (wo, n_view) = view(hit, ray);
        let mut radiance = self.phong.direct(hit, wo, n_view, tracer);
        if tracer.depth >= tracer.integrator.max_depth() {
            return radiance;
        }
        let outward = hit.normal();
        // The reflected ray stays in wo's medium; the transmitted one crosses.
        let (cf_here, cf_there) = if outward.dot(wo) >= 0.0 {
            (self.cf_out, self.cf_in)
        } else {
            (self.cf_in, self.cf_out)
        };
        // The BSDF's delta lobes, in its frame about the outward normal: Fresnel's
        // `F` and `(1 − F)/η²`. The media's Beer–Lambert attenuation is not the
        // boundary's: it is applied along each traced ray, by its length.
        let interface = Interface::Fresnel {
            ior: self.ior,
            ior_out: self.ior_out,
        };
        let (mirror, transmitted) = interface.deltas_at(outward, wo);
        let Some(mirror) = mirror else {
            return radiance;
        };
        let reflected = Ray::new(offset_ray_origin(&hit.surface, mirror.wi), mirror.wi);
        let (li, d) = tracer.trace_secondary_with_distance(&reflected);
        radiance += beer_lambert(cf_here, d) * li * mirror.weight;
        if let Some(t) = transmitted {
            let transmitted = Ray::new(offset_ray_origin(&hit.surface, t.wi), t.wi);
            let (li, d) = tracer.trace_secondary_with_distance(&transmitted);
            radiance += beer_lambert(cf_there, d) * li * t.weight;
        }
        radiance
    }
}
