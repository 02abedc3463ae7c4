//! The point light (RTFGU ch. 14; pbrt-v4 §12.1).

use super::{Illuminate, LiSample, LightSample};
use crate::color::Color;
use crate::math::lanes::Lanes;
use crate::math::{Point3, Vec3};

/// How a point light's irradiance falls off with distance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Falloff {
    /// Physically based: `E = I / d²` (pbrt, Mitsuba). The default.
    InverseSquare,
    /// The book's model (RTFGU §14.4): `E = I`, independent of distance.
    None,
}

/// A light at one point, radiating `intensity · color` in every direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Where the light is.
    pub position: Point3,
    /// The light's colour.
    pub color: Color,
    /// Its scale (the book's `ls`; radiant intensity in W/sr with inverse-square falloff).
    pub intensity: f64,
    /// How irradiance falls off with distance.
    pub falloff: Falloff,
    /// Whether shadow rays are cast towards it.
    pub shadows: bool,
}

impl PointLight {
    /// [`Illuminate::sample_irradiance`] at the points `p` of a packet's lanes, for lights at
    /// `position` (a lane each) radiating `radiance = color · intensity`: the direction
    /// `wi` to the light, its distance and the irradiance `E` at normal incidence, and
    /// the lanes where the light reaches the point (`distance > 0`). The scalar
    /// `sample_irradiance` is this kernel in one lane, so the lit packets give its bits.
    #[inline(always)]
    pub fn sample_lanes<V: Lanes>(
        position: [V; 3],
        radiance: [V; 3],
        inverse_square: bool,
        p: [V; 3],
    ) -> ([V; 3], V, [V; 3], V::Mask) {
        let (tx, ty, tz) = (position[0] - p[0], position[1] - p[1], position[2] - p[2]);
        let d2 = tx * tx + ty * ty + tz * tz;
        let distance = d2.sqrt();
        // Reciprocals taken once: two divisions per shading point instead of six.
        let [rr, rg, rb] = radiance;
        let irradiance = if inverse_square {
            let k = V::splat(1.0) / d2;
            [rr * k, rg * k, rb * k]
        } else {
            radiance
        };
        let k = V::splat(1.0) / distance;
        let valid = distance.cmp_gt(V::zero());
        ([tx * k, ty * k, tz * k], distance, irradiance, valid)
    }
}

impl Illuminate for PointLight {
    /// The delta light's `Li = I / d²` (or `I` without falloff) from the one direction
    /// towards it, pdf 1 (pbrt-v4 §12.1).
    #[inline]
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        self.sample_irradiance(p, n, u).map(LiSample::delta)
    }

    #[inline]
    fn pdf_li(&self, _: Point3, _: Vec3, _: Point3, _: Vec3) -> f64 {
        0.0
    }

    /// `Φ = 4π I` (pbrt-v4 `PointLight::Phi`); without falloff the book's light has no
    /// physical power, and the same `4π I` ranks it.
    fn power(&self, _: f64) -> f64 {
        4.0 * std::f64::consts::PI * (self.color * self.intensity).average()
    }

    #[inline]
    fn sample_irradiance(&self, p: Point3, _: Vec3, _: [f64; 2]) -> Option<LightSample> {
        let radiance = self.color * self.intensity;
        let (wi, distance, e, valid) = PointLight::sample_lanes::<f64>(
            [self.position.x, self.position.y, self.position.z],
            [radiance.r, radiance.g, radiance.b],
            self.falloff == Falloff::InverseSquare,
            [p.x, p.y, p.z],
        );
        valid.then_some(LightSample {
            wi: wi.into(),
            distance,
            irradiance: Color::new(e[0], e[1], e[2]),
        })
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        self.shadows
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn inverse_square() {
        let l = PointLight {
            position: Vec3::new(0.0, 4.0, 0.0),
            color: Color::WHITE,
            intensity: 32.0,
            falloff: Falloff::InverseSquare,
            shadows: true,
        };
        let s = l.sample_irradiance(Vec3::ZERO, Vec3::Y, [0.5; 2]).unwrap();
        assert_eq!(s.wi, Vec3::Y);
        assert_eq!(s.distance, 4.0);
        assert_eq!(s.irradiance, Color::new(2.0, 2.0, 2.0));
        let flat = PointLight {
            falloff: Falloff::None,
            ..l
        };
        assert_eq!(
            flat.sample_irradiance(Vec3::ZERO, Vec3::Y, [0.5; 2])
                .unwrap()
                .irradiance,
            Color::splat(32.0)
        );
        assert_eq!(l.sample_irradiance(l.position, Vec3::Y, [0.5; 2]), None);
    }
}
