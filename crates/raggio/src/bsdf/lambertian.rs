//! Lambertian reflection (pbrt-v4 §9.2, `DiffuseBxDF`; Mitsuba 3's `diffuse`).

use super::{BsdfFlags, BsdfSample, Bxdf};
use crate::color::Color;
use crate::math::Vec3;
use crate::sampling::mapping::hemisphere_cosine_power;
use std::f64::consts::FRAC_1_PI;

/// `f = R / π` on the side of the normal; one-sided, like Mitsuba's `diffuse`: a
/// material that is diffuse on both sides builds its frame facing the viewer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LambertianBxdf {
    /// The reflectance `R` (the book's `kd · cd`).
    pub r: Color,
}

impl Bxdf for LambertianBxdf {
    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z > 0.0 && wi.z > 0.0 {
            self.r * FRAC_1_PI
        } else {
            Color::BLACK
        }
    }

    #[inline]
    fn sample(&self, wo: Vec3, _uc: f64, u: [f64; 2]) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        // Cosine-weighted hemisphere (Malley's method, pbrt-v4 §A.5.3): pdf = cos θ / π.
        let wi = hemisphere_cosine_power(u, 1.0);
        let pdf = wi.z * FRAC_1_PI;
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wi,
            f: self.r * FRAC_1_PI,
            pdf,
            flags: BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION,
            eta: 1.0,
        })
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f64 {
        if wo.z > 0.0 && wi.z > 0.0 {
            wi.z * FRAC_1_PI
        } else {
            0.0
        }
    }

    #[inline]
    fn flags(&self) -> BsdfFlags {
        BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION
    }
}
