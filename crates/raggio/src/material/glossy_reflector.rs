//! The glossy reflector: Phong plus blurred, sampled mirror reflection (RTFGU ch. 25).

use super::brdf::GlossySpecular;
use super::phong::{view, Phong};
use super::Shade;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};
use crate::world::offset_ray_origin;

/// `L = Phong + kr·cr·Li(wi)`, `wi` drawn from the cosine-power lobe of exponent
/// `exp_r` about the mirror direction (RTFGU §25.2, one sample per camera sample).
///
/// The book's estimator `f·Li·cos θ / pdf` uses the lobe value `kr·cr·cos^e α` as `f`
/// and `cos^e α · cos θ` as the "pdf" (§25.2), so it reduces to `kr·cr·Li(wi)`: the
/// lobe-weighted average of the incoming radiance, scaled by `kr·cr`, like a mirror
/// whose image is blurred. A large exponent gives the mirror; averaging many pixel
/// samples smooths the blur's noise.
///
/// Its BSDF ([`crate::material::Material::bsdf`]) is the Phong part plus the reflection
/// lobe normalised, `kr·cr·(e+2)/(2π)·cos^e α` ([`crate::bsdf::GlossyLobe::normalised`]),
/// whose throughput is `kr·cr` at normal incidence as the book's estimate is. The
/// tracer here keeps the book's own estimate and its folding of samples that fall
/// below the surface, so its images stay the book's; a path tracer uses the BSDF.
#[derive(Clone, Debug, PartialEq)]
pub struct GlossyReflector {
    /// The direct part.
    pub phong: Phong,
    /// The reflection coefficient `kr`.
    pub kr: f64,
    /// The reflection colour `cr`.
    pub cr: Texture,
    /// The exponent of the reflection lobe.
    pub exp_r: f64,
}

impl Shade for GlossyReflector {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        let (wo, n) = view(hit, ray);
        let mut radiance = self.phong.direct(hit, wo, n, tracer);
        // Beyond the last bounce the reflection is black: draw no sample for it.
        if self.kr > 0.0 && tracer.depth < tracer.integrator.max_depth() {
            let lobe = GlossySpecular {
                ks: self.kr,
                exp: self.exp_r,
            };
            let wi = lobe.sample_wi(wo, n, tracer.next_2d());
            let cr = self.cr.eval(&hit.surface);
            let reflected = Ray::new(offset_ray_origin(&hit.surface, wi), wi);
            radiance += cr * self.kr * tracer.trace_secondary(&reflected);
        }
        radiance
    }
}
