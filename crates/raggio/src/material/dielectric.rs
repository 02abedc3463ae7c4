//! The dielectric material: Fresnel reflection and transmission with coloured media
//! (RTFGU ch. 28).

use super::beer_lambert::beer_lambert;
use super::brdf::reflect;
use super::btdf::{fresnel_dielectric, oriented, refract};
use super::phong::{view, Phong};
use super::Shade;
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
        let (n, eta) = oriented(wo, outward, self.ior, self.ior_out);
        // The reflected ray stays in wo's medium; the transmitted one crosses.
        let (cf_here, cf_there) = if n == outward {
            (self.cf_out, self.cf_in)
        } else {
            (self.cf_in, self.cf_out)
        };
        let wr = reflect(wo, n);
        let reflected = Ray::new(offset_ray_origin(&hit.surface, wr), wr);
        let cos_i = n.dot(wo);
        match refract(wo, n, eta).zip(fresnel_dielectric(cos_i, eta)) {
            None => {
                let (li, d) = tracer.trace_secondary_with_distance(&reflected);
                radiance += beer_lambert(cf_here, d) * li;
            }
            Some((wt, fresnel)) => {
                let (li, d) = tracer.trace_secondary_with_distance(&reflected);
                radiance += beer_lambert(cf_here, d) * li * fresnel.reflectance;
                let transmitted = Ray::new(offset_ray_origin(&hit.surface, wt), wt);
                let (li, d) = tracer.trace_secondary_with_distance(&transmitted);
                radiance += beer_lambert(cf_there, d) * li * (fresnel.transmittance / (eta * eta));
            }
        }
        radiance
    }
}
