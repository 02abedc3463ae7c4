//! Rough glass (Mitsuba 3's `roughdielectric`).

use super::bsdf_shade::shade_bsdf;
use super::Shade;
use crate::bsdf::{Bsdf, BxdfKind, RoughDielectricBxdf, TransportMode, TrowbridgeReitz};
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;

/// A rough interface of index `int_ior` inside and `ext_ior` outside:
/// [`RoughDielectricBxdf`] about the outward normal, in radiance transport. Under the
/// book's tracers it is lit directly from both sides (through it, too); it casts
/// shadows as any object does.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughDielectric {
    /// The index of refraction inside.
    pub int_ior: f64,
    /// The index of refraction outside.
    pub ext_ior: f64,
    /// GGX roughness along the first tangent.
    pub alpha_u: f64,
    /// GGX roughness along the second tangent.
    pub alpha_v: f64,
    /// Mitsuba's `specular_reflectance`.
    pub specular_reflectance: Color,
    /// Mitsuba's `specular_transmittance`.
    pub specular_transmittance: Color,
}

impl RoughDielectric {
    /// The BSDF at `hit`.
    pub fn bsdf(&self, hit: &Hit) -> Bsdf {
        Bsdf::new(
            hit.normal(),
            BxdfKind::RoughDielectric(RoughDielectricBxdf {
                distribution: TrowbridgeReitz {
                    alpha_x: self.alpha_u,
                    alpha_y: self.alpha_v,
                },
                eta: self.int_ior / self.ext_ior,
                specular_reflectance: self.specular_reflectance,
                specular_transmittance: self.specular_transmittance,
                mode: TransportMode::Radiance,
            }),
        )
    }
}

impl Shade for RoughDielectric {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        shade_bsdf(&self.bsdf(hit), hit, ray, tracer)
    }
}
