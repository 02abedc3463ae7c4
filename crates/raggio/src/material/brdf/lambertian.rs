//! The Lambertian (perfectly diffuse) BRDF (RTFGU §13.9).

use crate::color::Color;
use std::f64::consts::FRAC_1_PI;

/// `f = kd · cd / π`, the same in every direction; its reflectance `ρ = kd · cd`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lambertian {
    /// The diffuse reflection coefficient `kd`.
    pub kd: f64,
}

impl Lambertian {
    /// The BRDF value for the diffuse colour `cd` evaluated at the hit point.
    #[inline]
    pub fn f(&self, cd: Color) -> Color {
        // kd/π folded into one factor: one multiplication per channel, no division.
        cd * (self.kd * FRAC_1_PI)
    }

    /// The bihemispherical reflectance `ρ = kd · cd` (RTFGU eq. 13.19), which scales the
    /// ambient radiance.
    #[inline]
    pub fn rho(&self, cd: Color) -> Color {
        cd * self.kd
    }
}
