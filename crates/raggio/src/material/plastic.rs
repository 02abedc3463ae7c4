//! Smooth plastic (Mitsuba 3's `plastic`).

use super::bsdf_shade::shade_bsdf;
use super::Shade;
use crate::bsdf::{Bsdf, BxdfKind, PlasticBxdf};
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;
use crate::texture::{Evaluate, Texture};

/// A diffuse base under a smooth coating of index `int_ior` in a medium of `ext_ior`:
/// [`PlasticBxdf`], one-sided as Mitsuba's (outward normal; black from behind).
#[derive(Clone, Debug, PartialEq)]
pub struct Plastic {
    /// The base's `diffuse_reflectance`.
    pub diffuse_reflectance: Texture,
    /// Mitsuba's `specular_reflectance`.
    pub specular_reflectance: Color,
    /// The coating's index of refraction.
    pub int_ior: f64,
    /// The outside's index of refraction.
    pub ext_ior: f64,
    /// Mitsuba's `nonlinear`.
    pub nonlinear: bool,
}

impl Plastic {
    /// The BSDF at `hit`.
    pub fn bsdf(&self, hit: &Hit) -> Bsdf {
        Bsdf::new(
            hit.normal(),
            BxdfKind::Plastic(PlasticBxdf {
                diffuse_reflectance: self.diffuse_reflectance.eval(&hit.surface),
                specular_reflectance: self.specular_reflectance,
                eta: self.int_ior / self.ext_ior,
                nonlinear: self.nonlinear,
            }),
        )
    }
}

impl Shade for Plastic {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        shade_bsdf(&self.bsdf(hit), hit, ray, tracer)
    }
}
