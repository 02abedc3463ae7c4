//! The book's materials as BSDFs (RTFGU ch. 13–15 and 24–28): Phong lobes with their
//! sampling (ch. 25–26), the perfect mirror (§24.2), fixed-coefficient transmission
//! (ch. 27) and Fresnel transmission (ch. 28).
//!
//! The lobes are built from the book's own BRDF pieces ([`Lambertian`],
//! [`GlossySpecular`], [`reflect`], [`refract`], [`fresnel_dielectric`]), so a value
//! here is the value the book's shading computes, to rounding: the book's tracers and
//! the path tracer see one material.
//!
//! What has no BSDF meaning stays with the tracers: the ambient term `ka·cd·La`, the
//! Beer–Lambert attenuation of `dielectric` (a property of the medium along the path,
//! not of the boundary), and shadow rays that treat glass as opaque.

use super::{BsdfFlags, BsdfSample, Bxdf};
use crate::color::Color;
use crate::material::brdf::{reflect, GlossySpecular, Lambertian};
use crate::material::btdf::{fresnel_dielectric, oriented, refract};
use crate::math::{Onb, Vec3};
use crate::sampling::mapping::{hemisphere_cosine_power, hemisphere_cosine_power_pdf};
use std::f64::consts::PI;

/// The book's glossy lobe `f = ks · cs · (r·wi)^e`, `r` the mirror direction of `wo`
/// (RTFGU eq. 15.4; symmetric in `wo` and `wi`, so reciprocal), sampled with the
/// density `(e + 1)/(2π) · cos^e α` in the angle `α` to `r` (RTFGU §25.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlossyLobe {
    /// The colour `cs` (`cr` for the glossy reflector's reflection lobe).
    pub cs: Color,
    /// `ks` and the exponent `e`.
    pub lobe: GlossySpecular,
}

impl GlossyLobe {
    /// A lobe that reflects nothing.
    pub const NONE: GlossyLobe = GlossyLobe {
        cs: Color::BLACK,
        lobe: GlossySpecular { ks: 0.0, exp: 1.0 },
    };

    /// The lobe normalised as Lafortune and Willems's modified Phong model ("Using the
    /// modified Phong reflectance model for physically based rendering", 1994):
    /// `k · cs · (e + 2)/(2π) · cos^e α`, whose albedo at normal incidence is exactly
    /// `k · cs` and never more at other angles. This is the glossy reflector's
    /// reflection lobe: the book's path tracer (RTFGU §26.3) weights its samples by
    /// `kr · cr` whatever the exponent, which only a normalised lobe does.
    pub fn normalised(k: f64, cs: Color, exp: f64) -> GlossyLobe {
        GlossyLobe {
            cs,
            lobe: GlossySpecular {
                ks: k * (exp + 2.0) / (2.0 * PI),
                exp,
            },
        }
    }

    /// The lobe's value for `wo`, `wi` above the surface.
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        self.lobe.f(self.cs, wo, wi, Vec3::Z)
    }

    /// A direction from the cosine-power density about the mirror direction of `wo`;
    /// `None` below the surface (the book folds such samples back up, which changes
    /// the density near the horizon into one with no closed form; rejecting them keeps
    /// `pdf` exact, the missing mass being the chance of `None`).
    #[inline]
    fn sample(&self, wo: Vec3, u: [f64; 2]) -> Option<Vec3> {
        let r = reflect(wo, Vec3::Z);
        let wi = Onb::from_w(r).to_world(hemisphere_cosine_power(u, self.lobe.exp));
        (wi.z > 0.0).then_some(wi)
    }

    /// The density of [`GlossyLobe::sample`].
    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        if !(wi.z > 0.0) {
            return 0.0;
        }
        let cos_alpha = reflect(wo, Vec3::Z).dot(wi).min(1.0);
        hemisphere_cosine_power_pdf(cos_alpha, self.lobe.exp)
    }

    /// The share of samples this lobe gets: its albedo at normal incidence,
    /// `ks · cs · 2π/(e + 2)`, averaged over the channels.
    #[inline]
    fn weight(&self) -> f64 {
        if self.lobe.ks > 0.0 {
            self.lobe.ks * self.cs.average() * (2.0 * PI / (self.lobe.exp + 2.0))
        } else {
            0.0
        }
    }
}

/// The `phong` and `glossy_reflector` materials: `f = kd·cd/π + ks·cs·cos^e α` plus,
/// for the glossy reflector, its normalised reflection lobe (RTFGU ch. 15, 25).
/// One-sided: the material builds the frame facing the viewer.
///
/// Sampling picks a lobe with `uc` in proportion to its albedo at normal incidence
/// (diffuse `kd·cd`, glossy `ks·cs·2π/(e+2)`) and draws from it (cosine-weighted
/// hemisphere, cosine-power lobe); the pdf is the mixture `Σ pᵢ pdfᵢ` (pbrt-v4 §9.1's
/// one-sample model) and `f` the sum of all lobes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhongBxdf {
    /// The diffuse colour `cd`.
    pub cd: Color,
    /// `kd`.
    pub diffuse: Lambertian,
    /// The highlight and (glossy reflector) the reflection lobe; [`GlossyLobe::NONE`]
    /// for none.
    pub lobes: [GlossyLobe; 2],
}

impl PhongBxdf {
    /// The lobes' selection weights: diffuse, then each glossy lobe.
    #[inline]
    fn weights(&self) -> [f64; 3] {
        let d = if self.diffuse.kd > 0.0 {
            self.diffuse.rho(self.cd).average()
        } else {
            0.0
        };
        [d, self.lobes[0].weight(), self.lobes[1].weight()]
    }

    /// The sum of the selection weights: 0 when nothing reflects.
    #[inline]
    fn total_weight(&self) -> f64 {
        self.weights().iter().sum()
    }
}

impl PhongBxdf {
    /// `f(wo, wi)` for world directions about the unit normal `n` (facing the viewer),
    /// as the book's direct lighting evaluates it: the same lobes as [`Bxdf::eval`], in
    /// the same order, without the change of frame (whose rounding would move the
    /// book's images by an ulp) and without the side tests (the direct-lighting loop
    /// passes only `wi` above `n`, and the book shades a `wo` that a shading normal
    /// leaves just below it all the same).
    #[inline]
    pub fn eval_about(&self, n: Vec3, wo: Vec3, wi: Vec3) -> Color {
        let mut f = self.diffuse.f(self.cd);
        for lobe in &self.lobes {
            if lobe.lobe.ks > 0.0 {
                f += lobe.lobe.f(lobe.cs, wo, wi, n);
            }
        }
        f
    }

    /// Whether any glossy lobe reflects: without one `f` is the constant `kd·cd/π`.
    #[inline]
    pub fn is_diffuse(&self) -> bool {
        self.lobes.iter().all(|l| !(l.lobe.ks > 0.0))
    }
}

impl Bxdf for PhongBxdf {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Color::BLACK;
        }
        let mut f = self.diffuse.f(self.cd);
        for lobe in &self.lobes {
            if lobe.lobe.ks > 0.0 {
                f += lobe.eval(wo, wi);
            }
        }
        f
    }

    fn sample(&self, wo: Vec3, uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let w = self.weights();
        let total: f64 = w.iter().sum();
        if !(total > 0.0) {
            return None;
        }
        let x = uc * total;
        let (wi, flags) = if x < w[0] || w[1] + w[2] == 0.0 {
            (hemisphere_cosine_power(u, 1.0), BsdfFlags::DIFFUSE)
        } else if x < w[0] + w[1] || w[2] == 0.0 {
            (self.lobes[0].sample(wo, u)?, BsdfFlags::GLOSSY)
        } else {
            (self.lobes[1].sample(wo, u)?, BsdfFlags::GLOSSY)
        };
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0 && wi.z > 0.0).then(|| BsdfSample {
            wi,
            f: self.eval(wo, wi),
            pdf,
            flags: flags | BsdfFlags::REFLECTION,
            eta: 1.0,
        })
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let w = self.weights();
        let total: f64 = w.iter().sum();
        if !(total > 0.0) {
            return 0.0;
        }
        let mut pdf = w[0] * hemisphere_cosine_power_pdf(wi.z, 1.0);
        for (lobe, wl) in self.lobes.iter().zip(&w[1..]) {
            if *wl > 0.0 {
                pdf += wl * lobe.pdf(wo, wi);
            }
        }
        pdf / total
    }

    fn flags(&self) -> BsdfFlags {
        let w = self.weights();
        let mut flags = BsdfFlags::NONE;
        if w[0] > 0.0 {
            flags |= BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION;
        }
        if w[1] > 0.0 || w[2] > 0.0 {
            flags |= BsdfFlags::GLOSSY | BsdfFlags::REFLECTION;
        }
        flags
    }
}

/// What the delta lobes of a [`SpecularBxdf`] do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Interface {
    /// `reflective`: a perfect mirror of weight `kr · cr` (RTFGU §24.2).
    Mirror {
        /// `kr · cr`.
        r: Color,
    },
    /// `transparent`: a mirror of weight `kr · cr` and transmission of weight `kt/η²`
    /// (RTFGU ch. 27), the book's fixed coefficients (so `kr + kt` may exceed 1);
    /// under total internal reflection the mirror has weight 1.
    Fixed {
        /// `kr · cr`.
        r: Color,
        /// `kt`.
        kt: f64,
        /// The index of refraction inside (outside is 1).
        ior: f64,
    },
    /// `dielectric`: Fresnel reflection `F` and transmission `(1 − F)/η²` (RTFGU
    /// ch. 28; pbrt-v4 §9.5's `DielectricBxDF` with roughness 0).
    Fresnel {
        /// The index of refraction inside.
        ior: f64,
        /// The index of refraction outside.
        ior_out: f64,
    },
}

/// The book's `reflective`, `transparent` and `dielectric` materials: delta lobes
/// ([`Interface`]) plus their Phong part (highlights). The frame's normal is the
/// outward one for the transmitting interfaces (the Phong part is then mirrored to the
/// side of `wo`, as the book shades both sides alike) and faces the viewer for the
/// mirror.
///
/// Transmitted radiance is scaled by `1/η²`, η the index of `wi`'s side over `wo`'s
/// (radiance is flux per solid angle, and the beam's solid angle changes by η² across
/// the boundary: RTFGU eq. 27.9, pbrt-v4 §9.5.2), the sample's `eta`. Sampling picks
/// a delta lobe or the Phong part with `uc` in proportion to their weights (the delta
/// lobes' weights in power, averaged over the channels); a delta sample's `pdf` is the
/// chance of its lobe, so `f · |cos θi| / pdf` stays the throughput.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularBxdf {
    /// The highlights and diffuse part.
    pub phong: PhongBxdf,
    /// The delta lobes.
    pub interface: Interface,
}

/// One delta lobe: its direction, its weight `f · |cos θi|`, and the relative index η.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaLobe {
    /// The direction (local frame).
    pub wi: Vec3,
    /// The weight applied to the radiance arriving along `wi`.
    pub weight: Color,
    /// η of `wi`'s side over `wo`'s (1 for reflection).
    pub eta: f64,
}

/// The reflection of `w` through the tangent plane, which puts the Phong part of a
/// transmitting interface on the side of `wo`.
#[inline]
fn flip(w: Vec3) -> Vec3 {
    Vec3::new(w.x, w.y, -w.z)
}

impl Interface {
    /// The mirror and the transmitted lobe seen from `wo` (local; on either side of a
    /// transmitting interface): the weights the book's tracers apply to the rays they
    /// trace. `None` for a lobe that carries nothing (no transmission under total
    /// internal reflection).
    pub fn deltas(&self, wo: Vec3) -> (Option<DeltaLobe>, Option<DeltaLobe>) {
        let mirror = |weight: Color| {
            Some(DeltaLobe {
                wi: Vec3::new(-wo.x, -wo.y, wo.z),
                weight,
                eta: 1.0,
            })
        };
        match *self {
            // On either side: a shading normal (smooth meshes) may leave a grazing `wo`
            // just below the frame, and the book's mirror reflects it all the same.
            Interface::Mirror { r } => (mirror(r), None),
            Interface::Fixed { r, kt, ior } => {
                let (n, eta) = oriented(wo, Vec3::Z, ior, 1.0);
                match refract(wo, n, eta) {
                    None => (mirror(Color::WHITE), None),
                    Some(wt) => (
                        mirror(r),
                        Some(DeltaLobe {
                            wi: wt,
                            weight: Color::WHITE * (kt / (eta * eta)),
                            eta,
                        }),
                    ),
                }
            }
            Interface::Fresnel { ior, ior_out } => {
                let (n, eta) = oriented(wo, Vec3::Z, ior, ior_out);
                let cos_i = n.dot(wo);
                match refract(wo, n, eta).zip(fresnel_dielectric(cos_i, eta)) {
                    None => (mirror(Color::WHITE), None),
                    Some((wt, f)) => (
                        mirror(Color::WHITE * f.reflectance),
                        Some(DeltaLobe {
                            wi: wt,
                            weight: Color::WHITE * (f.transmittance / (eta * eta)),
                            eta,
                        }),
                    ),
                }
            }
        }
    }

    /// [`Interface::deltas`] for the world direction `wo` at a surface whose frame has
    /// the normal `n` (as [`super::Bsdf`]'s), the lobes' directions in the world: the
    /// secondary rays of the book's tracers.
    pub fn deltas_at(&self, n: Vec3, wo: Vec3) -> (Option<DeltaLobe>, Option<DeltaLobe>) {
        let frame = Onb::from_w(n);
        let local = Vec3::new(frame.u.dot(wo), frame.v.dot(wo), frame.w.dot(wo));
        let world = |l: Option<DeltaLobe>| {
            l.map(|l| DeltaLobe {
                wi: frame.to_world(l.wi),
                ..l
            })
        };
        let (m, t) = self.deltas(local);
        (world(m), world(t))
    }
}

impl SpecularBxdf {
    /// The delta lobes seen from `wo` (local): [`Interface::deltas`].
    #[inline]
    pub fn deltas(&self, wo: Vec3) -> (Option<DeltaLobe>, Option<DeltaLobe>) {
        self.interface.deltas(wo)
    }

    /// `wo` and `wi` taken to the side of the Phong part (`+z`), or `None` when `wi` is
    /// not on `wo`'s side.
    #[inline]
    fn phong_side(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, Vec3)> {
        if wo.z > 0.0 && wi.z > 0.0 {
            Some((wo, wi))
        } else if wo.z < 0.0 && wi.z < 0.0 && !matches!(self.interface, Interface::Mirror { .. }) {
            Some((flip(wo), flip(wi)))
        } else {
            None
        }
    }

    /// The selection weights: mirror, transmission, Phong part.
    #[inline]
    fn weights(&self, wo: Vec3) -> ([f64; 3], (Option<DeltaLobe>, Option<DeltaLobe>)) {
        let lobes = self.deltas(wo);
        // The transmitted lobe is chosen by its power, `η²` times its radiance weight,
        // as pbrt-v4's `DielectricBxDF` chooses by `T`: a lossless interface then
        // carries exactly `F + T = 1` of the power in every sample.
        let w = |l: Option<DeltaLobe>| {
            l.map_or(0.0, |l| (l.weight.average() * (l.eta * l.eta)).max(0.0))
        };
        let phong = if wo.z > 0.0 || !matches!(self.interface, Interface::Mirror { .. }) {
            self.phong.total_weight()
        } else {
            0.0
        };
        ([w(lobes.0), w(lobes.1), phong], lobes)
    }
}

impl Bxdf for SpecularBxdf {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        match self.phong_side(wo, wi) {
            Some((o, i)) => self.phong.eval(o, i),
            None => Color::BLACK,
        }
    }

    fn sample(&self, wo: Vec3, uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let (w, (mirror, transmitted)) = self.weights(wo);
        let total = w[0] + w[1] + w[2];
        if !(total > 0.0) {
            return None;
        }
        let x = uc * total;
        let delta = |l: DeltaLobe, p: f64, flags: BsdfFlags| {
            let cos = l.wi.z.abs();
            (cos > 0.0).then(|| BsdfSample {
                wi: l.wi,
                f: l.weight / cos,
                pdf: p / total,
                flags: flags | BsdfFlags::SPECULAR,
                eta: l.eta,
            })
        };
        if let Some(m) = mirror.filter(|_| x < w[0] || w[1] + w[2] == 0.0) {
            return delta(m, w[0], BsdfFlags::REFLECTION);
        }
        if let Some(t) = transmitted.filter(|_| x < w[0] + w[1] || w[2] == 0.0) {
            return delta(t, w[1], BsdfFlags::TRANSMISSION);
        }
        // The Phong part, with `uc` rescaled to its share.
        let uc = ((x - w[0] - w[1]) / w[2]).clamp(0.0, 1.0 - f64::EPSILON / 2.0);
        let side = wo.z < 0.0;
        let o = if side { flip(wo) } else { wo };
        let mut s = self.phong.sample(o, uc, u)?;
        if side {
            s.wi = flip(s.wi);
        }
        s.pdf *= w[2] / total;
        Some(s)
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        let Some((o, i)) = self.phong_side(wo, wi) else {
            return 0.0;
        };
        let (w, _) = self.weights(wo);
        let total = w[0] + w[1] + w[2];
        if !(total > 0.0 && w[2] > 0.0) {
            return 0.0;
        }
        self.phong.pdf(o, i) * (w[2] / total)
    }

    fn flags(&self) -> BsdfFlags {
        let phong = self.phong.flags();
        match self.interface {
            Interface::Mirror { .. } => phong | BsdfFlags::SPECULAR | BsdfFlags::REFLECTION,
            _ => phong | BsdfFlags::SPECULAR | BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION,
        }
    }
}

#[cfg(test)]
mod tests;
