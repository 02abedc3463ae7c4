//! Smooth plastic: a diffuse base under a smooth dielectric coating, with the light
//! that the coating reflects back inside accounted for in closed form (Mitsuba 3's
//! `plastic`, `src/bsdfs/plastic.cpp`; the model of Weidlich and Wilkie, "Arbitrarily
//! Layered Micro-Facet Surfaces", 2007, with a smooth interface).

use super::roughdielectric::fresnel_either_side;
use super::{BsdfFlags, BsdfSample, Bxdf};
use crate::color::Color;
use crate::math::Vec3;
use crate::sampling::mapping::hemisphere_cosine_power;
use std::f64::consts::FRAC_1_PI;

/// The diffuse Fresnel reflectance `Fdr(η)`: the fraction of uniformly diffuse light
/// that a dielectric interface of relative index `η` reflects, as Mitsuba 3's
/// `fresnel_diffuse_reflectance` (`include/mitsuba/render/fresnel.h`) fits it: for
/// `η < 1` Egan and Hilgeman's polynomial (1973), `−1.4399 η² + 0.7099 η + 0.6681 +
/// 0.0636/η`; else d'Eon and Irving's (2011), `0.919317 − 3.4793/η + 6.75335/η² −
/// 7.80989/η³ + 4.98554/η⁴ − 1.36881/η⁵` (relative error ≤ 0.2 % for η in [1, 10]).
pub fn fresnel_diffuse_reflectance(eta: f64) -> f64 {
    if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    } else {
        let i = 1.0 / eta;
        0.919317 + i * (-3.4793 + i * (6.75335 + i * (-7.80989 + i * (4.98554 - 1.36881 * i))))
    }
}

/// `Fdr(1/η)`, the diffuse reflectance of the coating seen from inside: Mitsuba's
/// fit for `η ≤ 2`, where Egan and Hilgeman's polynomial is within 0.6 %; beyond, where
/// that fit leaves `[0, 1]` (from `η ≈ 4` on it exceeds 1, and the diffuse lobe would
/// turn negative), the reciprocity of hemispherical transmittance,
/// `1 − Fdr(1/η) = (1 − Fdr(η)) / η²`, with d'Eon and Irving's `Fdr(η)` (0.2 % to
/// η = 10). Mitsuba uses the first form everywhere.
pub fn internal_diffuse_reflectance(eta: f64) -> f64 {
    if eta <= 2.0 {
        fresnel_diffuse_reflectance(1.0 / eta)
    } else {
        1.0 - (1.0 - fresnel_diffuse_reflectance(eta)) / (eta * eta)
    }
}

/// Mitsuba's `plastic`, one-sided (black from below, as Mitsuba's: the material turns
/// the normal to the viewer). With `Fi = F(cos θo)`, `Fo = F(cos θi)` the coating's
/// Fresnel reflectance at the two directions and `η = int_ior / ext_ior`:
/// - a delta reflection of weight `sr · Fi` in the mirror direction;
/// - a diffuse lobe `f = ρ' / π · (1 − Fi)(1 − Fo) / η²`, with
///   `ρ' = ρ / (1 − Fdr(1/η))` (linear) or `ρ / (1 − ρ Fdr(1/η))` (`nonlinear`;
///   `Fdr(1/η)` by [`internal_diffuse_reflectance`]): the
///   geometric series of the light reflected back to the base by the coating from
///   inside. With `ρ = 1` the two lobes sum to an albedo of 1 up to the fit of `Fdr`,
///   since `∫ (1 − F(cos θ)) cos θ / π dω = 1 − Fdr(η) = η² (1 − Fdr(1/η))`.
///
/// Sampling (as Mitsuba's `sample`): the delta lobe is chosen with probability
/// `p = Fi·w / (Fi·w + (1 − Fi)(1 − w))`, with Mitsuba's `specular_sampling_weight`
/// `w = mean(sr) / (mean(ρ) + mean(sr))`; else a cosine-weighted direction, whose pdf
/// is `(1 − p) cos θ / π`. The delta sample's `pdf` is `p` and its `f` is
/// `sr · Fi / cos θ`, so that `f cos θ / pdf` is its throughput.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlasticBxdf {
    /// The base's `diffuse_reflectance` ρ.
    pub diffuse_reflectance: Color,
    /// Mitsuba's `specular_reflectance` `sr` on the coating's reflection.
    pub specular_reflectance: Color,
    /// The relative index of the coating, inside over outside.
    pub eta: f64,
    /// Mitsuba's `nonlinear`: whether internal scattering shifts the colour.
    pub nonlinear: bool,
}

impl PlasticBxdf {
    /// Mitsuba's `specular_sampling_weight`.
    #[inline]
    fn specular_sampling_weight(&self) -> f64 {
        let s = self.specular_reflectance.average();
        let d = self.diffuse_reflectance.average();
        if s + d > 0.0 {
            s / (d + s)
        } else {
            0.5
        }
    }

    /// The probability of choosing the delta lobe for `wo` with `Fi`.
    #[inline]
    fn prob_specular(&self, fi: f64) -> f64 {
        let w = self.specular_sampling_weight();
        let ps = fi * w;
        let pd = (1.0 - fi) * (1.0 - w);
        if ps + pd > 0.0 {
            ps / (ps + pd)
        } else {
            0.0
        }
    }

    /// The diffuse lobe's value for the two Fresnel terms.
    #[inline]
    fn diffuse(&self, fi: f64, fo: f64) -> Color {
        let fdr_int = internal_diffuse_reflectance(self.eta);
        let rho = self.diffuse_reflectance;
        let base = if self.nonlinear {
            // The series `ρ Σ (ρ Fdr)ᵏ` converges for `ρ ≤ 1` only; a texture may exceed
            // 1 (a scene's choice), and there the ratio would turn negative: the
            // denominator takes `ρ` at most 1, which is Mitsuba's value for every
            // physical `ρ`.
            let nl = |r: f64| r / (1.0 - r.min(1.0) * fdr_int);
            Color::new(nl(rho.r), nl(rho.g), nl(rho.b))
        } else {
            rho * (1.0 / (1.0 - fdr_int))
        };
        base * (FRAC_1_PI * (1.0 - fi) * (1.0 - fo) / (self.eta * self.eta))
    }
}

impl Bxdf for PlasticBxdf {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Color::BLACK;
        }
        let fi = fresnel_either_side(wo.z, self.eta);
        let fo = fresnel_either_side(wi.z, self.eta);
        self.diffuse(fi, fo)
    }

    fn sample(&self, wo: Vec3, uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let fi = fresnel_either_side(wo.z, self.eta);
        let p = self.prob_specular(fi);
        if uc < p {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            return Some(BsdfSample {
                wi,
                f: self.specular_reflectance * (fi / wo.z),
                pdf: p,
                flags: BsdfFlags::SPECULAR | BsdfFlags::REFLECTION,
                eta: 1.0,
            });
        }
        let wi = hemisphere_cosine_power(u, 1.0);
        let pdf = (1.0 - p) * wi.z * FRAC_1_PI;
        if !(pdf > 0.0) {
            return None;
        }
        let fo = fresnel_either_side(wi.z, self.eta);
        Some(BsdfSample {
            wi,
            f: self.diffuse(fi, fo),
            pdf,
            flags: BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION,
            eta: 1.0,
        })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let p = self.prob_specular(fresnel_either_side(wo.z, self.eta));
        (1.0 - p) * wi.z * FRAC_1_PI
    }

    #[inline]
    fn flags(&self) -> BsdfFlags {
        BsdfFlags::SPECULAR | BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Fdr(1/η)` stays a reflectance for every index the loader accepts, and is
    /// continuous to 1 % where its two forms meet.
    #[test]
    fn internal_diffuse_reflectance_is_a_reflectance() {
        let mut eta = 1e-3;
        while eta <= 1e3 {
            let f = internal_diffuse_reflectance(eta);
            assert!((0.0..1.0).contains(&f), "η {eta}: {f}");
            eta *= 1.01;
        }
        let (below, above) = (
            internal_diffuse_reflectance(2.0),
            internal_diffuse_reflectance(2.0 + 1e-12),
        );
        assert!((below - above).abs() < 0.01 * below, "{below} {above}");
    }
}
