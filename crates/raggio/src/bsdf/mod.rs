//! BSDFs with pdfs (pbrt-v4 ch. 9; Mitsuba 3's `BSDF`): what a surface does to light,
//! as functions that the book's tracers and a path tracer share.
//!
//! A [`Bxdf`] works in a local shading frame whose normal is `+z`: `wo` and `wi` both
//! point away from the surface, `cos θ = w.z`. A [`Bsdf`] is a lobe placed in the world
//! by the frame of a hit ([`crate::material::Material::bsdf`] builds it), so integrators
//! work with world directions only.
//!
//! Conventions (those of pbrt-v4 §9.1): `eval` is the BSDF value `f(wo, wi)` without the
//! cosine; `sample` returns `f`, the pdf in solid angle, and the flags of the lobe it
//! chose; for a delta lobe `pdf` is 1 and `f · |cos θi|` is the lobe's weight (so
//! `f · |cos θi| / pdf` is the throughput for every lobe), while `eval` and `pdf` give 0
//! for directions that a delta lobe reaches only with probability zero.

mod book;
mod conductor;
mod lambertian;
pub mod microfacet;
mod plastic;
mod roughconductor;
mod roughdielectric;
#[cfg(test)]
mod validate;

pub use book::{DeltaLobe, GlossyLobe, Interface, PhongBxdf, SpecularBxdf};
pub use conductor::{fresnel_conductor, ComplexIor, ConductorBxdf, METALS};
pub use lambertian::LambertianBxdf;
pub use microfacet::TrowbridgeReitz;
pub use plastic::{fresnel_diffuse_reflectance, internal_diffuse_reflectance, PlasticBxdf};
pub use roughconductor::RoughConductorBxdf;
pub use roughdielectric::{fresnel_either_side, RoughDielectricBxdf, TransportMode};

use crate::color::Color;
use crate::math::{Onb, Vec3};

/// What kind of scattering a lobe does (pbrt-v4's `BxDFFlags`, Mitsuba's `BSDFFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BsdfFlags(u8);

impl BsdfFlags {
    /// No scattering at all.
    pub const NONE: BsdfFlags = BsdfFlags(0);
    /// Light leaves on the side it arrived from.
    pub const REFLECTION: BsdfFlags = BsdfFlags(1);
    /// Light passes to the other side.
    pub const TRANSMISSION: BsdfFlags = BsdfFlags(2);
    /// Spread over the hemisphere (Lambertian).
    pub const DIFFUSE: BsdfFlags = BsdfFlags(4);
    /// Spread about a preferred direction (Phong lobes, microfacets).
    pub const GLOSSY: BsdfFlags = BsdfFlags(8);
    /// A delta lobe: one direction only (mirror, smooth glass).
    pub const SPECULAR: BsdfFlags = BsdfFlags(16);

    /// Whether every flag of `other` is set here.
    #[inline]
    pub fn contains(self, other: BsdfFlags) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether any flag of `other` is set here.
    #[inline]
    pub fn intersects(self, other: BsdfFlags) -> bool {
        self.0 & other.0 != 0
    }

    /// Whether this is a delta lobe (or a mix of delta lobes only).
    #[inline]
    pub fn is_specular(self) -> bool {
        self.intersects(BsdfFlags::SPECULAR)
    }

    /// Whether some lobe has a pdf that is not a delta: light sampling can meet it, so
    /// next-event estimation is worth a shadow ray.
    #[inline]
    pub fn has_non_specular(self) -> bool {
        self.intersects(BsdfFlags(BsdfFlags::DIFFUSE.0 | BsdfFlags::GLOSSY.0))
    }
}

impl std::ops::BitOr for BsdfFlags {
    type Output = BsdfFlags;
    #[inline]
    fn bitor(self, rhs: BsdfFlags) -> BsdfFlags {
        BsdfFlags(self.0 | rhs.0)
    }
}

impl std::ops::BitOrAssign for BsdfFlags {
    #[inline]
    fn bitor_assign(&mut self, rhs: BsdfFlags) {
        self.0 |= rhs.0;
    }
}

/// One sampled direction of a BSDF (pbrt-v4's `BSDFSample`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The sampled incident direction, unit, pointing away from the surface.
    pub wi: Vec3,
    /// The BSDF value `f(wo, wi)` (for a delta lobe: its weight divided by `|cos θi|`).
    pub f: Color,
    /// The pdf of `wi` in solid angle (1 for a delta lobe, which `flags` says; for a
    /// delta lobe chosen among several, the chance of choosing it, as pbrt-v4's
    /// `DielectricBxDF::Sample_f` returns).
    pub pdf: f64,
    /// The lobe that was sampled.
    pub flags: BsdfFlags,
    /// The relative index of refraction along a transmitted path (η of the side `wi`
    /// points into over that of `wo`'s side), 1 for reflection: path tracers track it
    /// for Russian roulette (pbrt-v4 §14.1.2, `etaScale`).
    pub eta: f64,
}

impl BsdfSample {
    /// The throughput factor `f · |cos θi| / pdf` of this sample, with `cos_i` the
    /// cosine of `wi` to the shading normal.
    #[inline]
    pub fn weight(&self, cos_i: f64) -> Color {
        self.f * (cos_i.abs() / self.pdf)
    }
}

/// A BSDF in its local shading frame (normal `+z`; both directions point away from the
/// surface).
pub trait Bxdf {
    /// `f(wo, wi)`, without the cosine; black for delta lobes.
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color;
    /// A direction `wi` drawn from (approximately) `f · |cos θi|`, with `uc` choosing a
    /// lobe and `u` the direction within it; `None` when no light scatters (`wo` on a
    /// side the BSDF does not reflect from, total absorption).
    fn sample(&self, wo: Vec3, uc: f64, u: [f64; 2]) -> Option<BsdfSample>;
    /// The pdf in solid angle with which [`Bxdf::sample`] draws `wi`, for multiple
    /// importance sampling; 0 for delta lobes.
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64;
    /// The lobes this BSDF has.
    fn flags(&self) -> BsdfFlags;
}

/// The BSDFs raggio knows, dispatched statically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BxdfKind {
    /// Lambertian diffuse reflection.
    Lambertian(LambertianBxdf),
    /// The book's `phong` and `glossy_reflector`: diffuse plus Phong lobes.
    Phong(PhongBxdf),
    /// The book's `reflective`, `transparent` and `dielectric`: delta lobes plus a
    /// Phong part.
    Specular(SpecularBxdf),
    /// A smooth conductor (Mitsuba's `conductor`).
    Conductor(ConductorBxdf),
    /// A GGX rough conductor (Mitsuba's `roughconductor`).
    RoughConductor(RoughConductorBxdf),
    /// A GGX rough dielectric interface (Mitsuba's `roughdielectric`).
    RoughDielectric(RoughDielectricBxdf),
    /// A smooth dielectric coating over a diffuse base (Mitsuba's `plastic`).
    Plastic(PlasticBxdf),
}

impl Bxdf for BxdfKind {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        match self {
            BxdfKind::Lambertian(b) => b.eval(wo, wi),
            BxdfKind::Phong(b) => b.eval(wo, wi),
            BxdfKind::Specular(b) => b.eval(wo, wi),
            BxdfKind::Conductor(b) => b.eval(wo, wi),
            BxdfKind::RoughConductor(b) => b.eval(wo, wi),
            BxdfKind::RoughDielectric(b) => b.eval(wo, wi),
            BxdfKind::Plastic(b) => b.eval(wo, wi),
        }
    }

    #[inline]
    fn sample(&self, wo: Vec3, uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        match self {
            BxdfKind::Lambertian(b) => b.sample(wo, uc, u),
            BxdfKind::Phong(b) => b.sample(wo, uc, u),
            BxdfKind::Specular(b) => b.sample(wo, uc, u),
            BxdfKind::Conductor(b) => b.sample(wo, uc, u),
            BxdfKind::RoughConductor(b) => b.sample(wo, uc, u),
            BxdfKind::RoughDielectric(b) => b.sample(wo, uc, u),
            BxdfKind::Plastic(b) => b.sample(wo, uc, u),
        }
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        match self {
            BxdfKind::Lambertian(b) => b.pdf(wo, wi),
            BxdfKind::Phong(b) => b.pdf(wo, wi),
            BxdfKind::Specular(b) => b.pdf(wo, wi),
            BxdfKind::Conductor(b) => b.pdf(wo, wi),
            BxdfKind::RoughConductor(b) => b.pdf(wo, wi),
            BxdfKind::RoughDielectric(b) => b.pdf(wo, wi),
            BxdfKind::Plastic(b) => b.pdf(wo, wi),
        }
    }

    #[inline]
    fn flags(&self) -> BsdfFlags {
        match self {
            BxdfKind::Lambertian(b) => b.flags(),
            BxdfKind::Phong(b) => b.flags(),
            BxdfKind::Specular(b) => b.flags(),
            BxdfKind::Conductor(b) => b.flags(),
            BxdfKind::RoughConductor(b) => b.flags(),
            BxdfKind::RoughDielectric(b) => b.flags(),
            BxdfKind::Plastic(b) => b.flags(),
        }
    }
}

/// A lobe at a hit: the [`Bxdf`] and the shading frame that places it in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bsdf {
    /// The shading frame; `frame.w` is the shading normal the material chose (facing
    /// the viewer for two-sided materials, outward for those that transmit).
    pub frame: Onb,
    /// The lobe in that frame.
    pub bxdf: BxdfKind,
}

impl Bsdf {
    /// The lobe `bxdf` about the unit shading normal `n`.
    #[inline]
    pub fn new(n: Vec3, bxdf: BxdfKind) -> Bsdf {
        Bsdf {
            frame: Onb::from_w(n),
            bxdf,
        }
    }

    /// World direction → local coordinates.
    #[inline]
    pub fn to_local(&self, w: Vec3) -> Vec3 {
        Vec3::new(
            self.frame.u.dot(w),
            self.frame.v.dot(w),
            self.frame.w.dot(w),
        )
    }

    /// `f(wo, wi)` for world directions.
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        self.bxdf.eval(self.to_local(wo), self.to_local(wi))
    }

    /// [`Bxdf::sample`] for a world `wo`; the sample's `wi` is a world direction.
    #[inline]
    pub fn sample(&self, wo: Vec3, uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        let mut s = self.bxdf.sample(self.to_local(wo), uc, u)?;
        s.wi = self.frame.to_world(s.wi);
        Some(s)
    }

    /// [`Bxdf::pdf`] for world directions.
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        self.bxdf.pdf(self.to_local(wo), self.to_local(wi))
    }

    /// The lobes.
    #[inline]
    pub fn flags(&self) -> BsdfFlags {
        self.bxdf.flags()
    }
}
