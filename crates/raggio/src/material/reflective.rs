//! The reflective material: Phong plus a perfect mirror (RTFGU ch. 24).

use super::phong::{view, Phong};
use super::Shade;
use crate::bsdf::Interface;
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};
use crate::world::offset_ray_origin;

/// `L = Phong + kr·cr·Li(r)`, with `r = −wo + 2(n·wo)n` the mirror direction
/// (RTFGU eq. 24.4): the delta lobe of its BSDF ([`crate::bsdf::Interface::Mirror`]). `Li(r)` is traced one bounce deeper, so it is black under ray
/// casting (no secondary rays) and recursive under Whitted tracing.
#[derive(Clone, Debug, PartialEq)]
pub struct Reflective {
    /// The direct part.
    pub phong: Phong,
    /// The mirror reflection coefficient `kr`.
    pub kr: f64,
    /// The mirror colour `cr`.
    pub cr: Texture,
}

impl Shade for Reflective {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        let (wo, n) = view(hit, ray);
        let mut radiance = self.phong.direct(hit, wo, n, tracer);
        if self.kr > 0.0 {
            // The BSDF's delta lobe (`Material::bsdf`'s frame about `n`): direction and
            // weight `kr · cr`.
            let r = self.cr.eval(&hit.surface) * self.kr;
            if let (Some(m), _) = (Interface::Mirror { r }).deltas_at(n, wo) {
                let reflected = Ray::new(offset_ray_origin(&hit.surface, m.wi), m.wi);
                radiance += m.weight * tracer.trace_secondary(&reflected);
            }
        }
        radiance
    }
}
