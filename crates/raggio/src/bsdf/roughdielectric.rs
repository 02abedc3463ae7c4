//! Rough dielectrics: reflection and refraction through GGX microfacets (Walter et al.,
//! "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007; pbrt-v4 §9.7,
//! `DielectricBxDF`; Mitsuba 3's `roughdielectric`).

use super::microfacet::{reflect_about, TrowbridgeReitz};
use super::{BsdfFlags, BsdfSample, Bxdf};
use crate::color::Color;
use crate::material::btdf::fresnel_dielectric;
use crate::math::Vec3;

/// What a path carries, which decides the `1/η²` factor of refraction (pbrt-v4
/// §9.5.2, `TransportMode`; Veach's thesis §5.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    /// Radiance, traced from the camera: refraction into a medium of relative index η
    /// compresses the solid angle, so radiance is scaled by `1/η²`.
    Radiance,
    /// Importance (or light traced from the lights): no scaling. The BTDF is then
    /// energy-conserving in the white furnace.
    Importance,
}

/// The unpolarised Fresnel reflectance for `cos_i` on either side of an interface of
/// relative index `eta` (inside over outside, the normal pointing outside): from
/// inside the index is `1/eta` (pbrt-v4 §9.3.6, `FrDielectric`); 1 under total internal
/// reflection.
#[inline]
pub fn fresnel_either_side(cos_i: f64, eta: f64) -> f64 {
    let (c, e) = if cos_i < 0.0 {
        (-cos_i, 1.0 / eta)
    } else {
        (cos_i, eta)
    };
    fresnel_dielectric(c.min(1.0), e).map_or(1.0, |f| f.reflectance)
}

/// A rough interface between the outside (the side `+z` points to) and an inside of
/// relative index `eta = int_ior / ext_ior`.
///
/// With `η'` the index of `wi`'s side over `wo`'s (1 for reflection) and the
/// generalised half vector `m = ±(η' wi + wo)/|…|` turned to `+z` (Walter et al. eq. 16):
/// - reflection: `f = sr · D(m) G(wo, wi) F(wo·m) / (4 |cos θo cos θi|)`;
/// - transmission: `f = st · D(m) G(wo, wi) (1 − F) |wi·m| |wo·m| /
///   (|cos θi cos θo| (wi·m + wo·m/η')²)`, divided by `η'²` in
///   [`TransportMode::Radiance`] (Walter eq. 21; pbrt-v4 eq. 9.40).
///
/// `sr`, `st` are Mitsuba's `specular_reflectance`, `specular_transmittance`. Microfacets
/// that face away from either direction scatter nothing. Sampling draws a visible normal
/// from `wo` (Heitz 2018) and picks reflection with probability `F` and refraction
/// with `1 − F` (pbrt-v4 §9.7.2); the pdfs are `D_wo(m)/(4|wo·m|) · F` and
/// `D_wo(m) |wi·m| / (wi·m + wo·m/η')² · (1 − F)` (Walter eq. 17).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDielectricBxdf {
    /// The microfacet distribution.
    pub distribution: TrowbridgeReitz,
    /// The relative index of refraction, inside over outside.
    pub eta: f64,
    /// Mitsuba's `specular_reflectance`.
    pub specular_reflectance: Color,
    /// Mitsuba's `specular_transmittance`.
    pub specular_transmittance: Color,
    /// Radiance or importance transport.
    pub mode: TransportMode,
}

impl RoughDielectricBxdf {
    /// The relative index `η'` of `wi`'s side over `wo`'s and the generalised half
    /// vector on the `+z` side; `None` for degenerate configurations and for
    /// microfacets that face away from `wo` or `wi`.
    #[inline]
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(f64, Vec3)> {
        let (co, ci) = (wo.z, wi.z);
        if co == 0.0 || ci == 0.0 {
            return None;
        }
        let reflect = co * ci > 0.0;
        let etap = if reflect {
            1.0
        } else if co > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let mut m = (wi * etap + wo).try_normalize()?;
        if m.z < 0.0 {
            m = -m;
        }
        if m.dot(wi) * ci <= 0.0 || m.dot(wo) * co <= 0.0 {
            return None;
        }
        Some((etap, m))
    }
}

impl Bxdf for RoughDielectricBxdf {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        let Some((etap, m)) = self.half_vector(wo, wi) else {
            return Color::BLACK;
        };
        let (co, ci) = (wo.z, wi.z);
        let d = self.distribution.d(m);
        let g = self.distribution.g(wo, wi);
        let f = fresnel_either_side(wo.dot(m), self.eta);
        if co * ci > 0.0 {
            self.specular_reflectance * (d * g * f / (4.0 * (co * ci).abs()))
        } else {
            let (im, om) = (wi.dot(m), wo.dot(m));
            let denom = (im + om / etap) * (im + om / etap) * ci * co;
            let mut ft = d * (1.0 - f) * g * (im * om / denom).abs();
            if self.mode == TransportMode::Radiance {
                ft /= etap * etap;
            }
            self.specular_transmittance * ft
        }
    }

    fn sample(&self, wo: Vec3, uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let m = self.distribution.sample_visible(wo, u);
        let om = wo.dot(m);
        let r = fresnel_either_side(om, self.eta);
        let (wi, flags, eta) = if uc < r {
            let wi = reflect_about(wo, m);
            if !(wi.z * wo.z > 0.0) {
                return None;
            }
            (wi, BsdfFlags::GLOSSY | BsdfFlags::REFLECTION, 1.0)
        } else {
            // Refraction about m (pbrt-v4 `Refract`): from inside, index 1/η and −m.
            let (n, e) = if om < 0.0 {
                (-m, 1.0 / self.eta)
            } else {
                (m, self.eta)
            };
            let cos_i = n.dot(wo);
            let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (e * e);
            if sin2_t >= 1.0 {
                return None;
            }
            let cos_t = (1.0 - sin2_t).sqrt();
            let wi = -wo / e + n * (cos_i / e - cos_t);
            if !(wi.z * wo.z < 0.0) {
                return None;
            }
            (wi, BsdfFlags::GLOSSY | BsdfFlags::TRANSMISSION, e)
        };
        let f = self.eval(wo, wi);
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) || !pdf.is_finite() {
            return None;
        }
        Some(BsdfSample {
            wi,
            f,
            pdf,
            flags,
            eta,
        })
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        let Some((etap, m)) = self.half_vector(wo, wi) else {
            return 0.0;
        };
        let (im, om) = (wi.dot(m), wo.dot(m));
        let r = fresnel_either_side(om, self.eta);
        let pdf_m = self.distribution.pdf(wo, m);
        if wo.z * wi.z > 0.0 {
            pdf_m / (4.0 * om.abs()) * r
        } else {
            let denom = (im + om / etap) * (im + om / etap);
            pdf_m * im.abs() / denom * (1.0 - r)
        }
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::GLOSSY | BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION
    }
}
