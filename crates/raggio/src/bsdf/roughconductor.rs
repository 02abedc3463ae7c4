//! Rough conductors: Torrance–Sparrow reflection from GGX microfacets with conductor
//! Fresnel (pbrt-v4 §9.6.5, `ConductorBxDF`; Mitsuba 3's `roughconductor`).

use super::conductor::ComplexIor;
use super::microfacet::{reflect_about, TrowbridgeReitz};
use super::{BsdfFlags, BsdfSample, Bxdf};
use crate::color::Color;
use crate::math::Vec3;

/// `f(wo, wi) = s · D(h) G(wo, wi) F(wo·h) / (4 cos θo cos θi)` with `h` the half
/// vector `(wo + wi)/|wo + wi|` (Torrance–Sparrow, pbrt-v4 eq. 9.33). Sampled by the
/// visible normals from `wo` (Heitz 2018) and mirrored: `pdf = D_wo(h) / (4 |wo·h|)`
/// (pbrt-v4 eq. 9.28). One-sided like Mitsuba's: black unless both directions are
/// above the surface.
///
/// Single scattering loses the light that would scatter between microfacets: even with
/// `F = 1` the albedo is below 1, the more so the rougher the surface and the more
/// grazing `wo` (Heitz 2014 §6; the validation tests measure it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughConductorBxdf {
    /// The microfacet distribution.
    pub distribution: TrowbridgeReitz,
    /// The metal's complex index of refraction.
    pub ior: ComplexIor,
    /// Mitsuba's `specular_reflectance`.
    pub specular_reflectance: Color,
}

impl Bxdf for RoughConductorBxdf {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Color::BLACK;
        }
        let Some(h) = (wo + wi).try_normalize() else {
            return Color::BLACK;
        };
        let d = self.distribution.d(h);
        let g = self.distribution.g(wo, wi);
        self.ior.fresnel(wo.dot(h)) * self.specular_reflectance * (d * g / (4.0 * wo.z * wi.z))
    }

    #[inline]
    fn sample(&self, wo: Vec3, _uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let h = self.distribution.sample_visible(wo, u);
        let wi = reflect_about(wo, h);
        if !(wi.z > 0.0) {
            return None;
        }
        let pdf = self.distribution.pdf(wo, h) / (4.0 * wo.dot(h).abs());
        if !(pdf > 0.0) || !pdf.is_finite() {
            return None;
        }
        Some(BsdfSample {
            wi,
            f: self.eval(wo, wi),
            pdf,
            flags: self.flags(),
            eta: 1.0,
        })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let Some(h) = (wo + wi).try_normalize() else {
            return 0.0;
        };
        self.distribution.pdf(wo, h) / (4.0 * wo.dot(h).abs())
    }

    #[inline]
    fn flags(&self) -> BsdfFlags {
        BsdfFlags::GLOSSY | BsdfFlags::REFLECTION
    }
}
