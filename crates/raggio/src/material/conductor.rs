//! Smooth and rough conductors (Mitsuba 3's `conductor` and `roughconductor`).

use super::bsdf_shade::shade_bsdf;
use super::Shade;
use crate::bsdf::{Bsdf, BxdfKind, ComplexIor, ConductorBxdf, RoughConductorBxdf, TrowbridgeReitz};
use crate::color::Color;
use crate::hit::Hit;
use crate::integrator::Tracer;
use crate::ray::Ray;

/// A smooth metal: the delta reflection of [`ConductorBxdf`]. One-sided, as Mitsuba's
/// `conductor`: the frame's normal is the outward normal, and from behind the surface
/// is black (Mitsuba wraps a BSDF in `twosided` for both sides; raggio has no such
/// wrapper yet).
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    /// The metal's complex index of refraction (`eta`, `k`, or a named `material`).
    pub ior: ComplexIor,
    /// Mitsuba's `specular_reflectance`.
    pub specular_reflectance: Color,
}

impl Conductor {
    /// The BSDF at `hit`.
    pub fn bsdf(&self, hit: &Hit) -> Bsdf {
        Bsdf::new(
            hit.normal(),
            BxdfKind::Conductor(ConductorBxdf {
                ior: self.ior,
                specular_reflectance: self.specular_reflectance,
            }),
        )
    }
}

impl Shade for Conductor {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        shade_bsdf(&self.bsdf(hit), hit, ray, tracer)
    }
}

/// A rough metal: [`RoughConductorBxdf`] with GGX of roughness `alpha_u` along the
/// frame's first tangent and `alpha_v` along the second; one-sided as [`Conductor`].
///
/// The tangents are those of the frame built from the normal (Duff et al. 2017), not
/// of the surface's parameterisation (hits carry no `∂p/∂u`), so the direction of an
/// anisotropic highlight is fixed per normal but not aligned to a texture.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductor {
    /// The metal.
    pub ior: ComplexIor,
    /// Mitsuba's `specular_reflectance`.
    pub specular_reflectance: Color,
    /// GGX roughness along the first tangent.
    pub alpha_u: f64,
    /// GGX roughness along the second tangent.
    pub alpha_v: f64,
}

impl RoughConductor {
    /// The BSDF at `hit`.
    pub fn bsdf(&self, hit: &Hit) -> Bsdf {
        Bsdf::new(
            hit.normal(),
            BxdfKind::RoughConductor(RoughConductorBxdf {
                distribution: TrowbridgeReitz {
                    alpha_x: self.alpha_u,
                    alpha_y: self.alpha_v,
                },
                ior: self.ior,
                specular_reflectance: self.specular_reflectance,
            }),
        )
    }
}

impl Shade for RoughConductor {
    fn shade(&self, hit: &Hit, ray: &Ray, tracer: &mut Tracer<'_>) -> Color {
        shade_bsdf(&self.bsdf(hit), hit, ray, tracer)
    }
}
