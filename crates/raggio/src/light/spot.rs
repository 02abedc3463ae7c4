//! The spot light: a point light whose intensity falls off away from an axis (pbrt-v4
//! §12.1.1 `SpotLight`, with Mitsuba 3's parameters and falloff).

use super::{Illuminate, LiSample, LightSample};
use crate::color::Color;
use crate::math::{Point3, Vec3};
use std::f64::consts::PI;

/// A point light at `position` radiating `I(θ) = intensity · color · falloff(θ)`, θ the
/// angle to the unit axis `direction`.
///
/// The falloff is Mitsuba 3's (`src/emitters/spot.cpp`, `falloff_curve`): 1 inside
/// `beam_width`, then *linear in the angle* down to 0 at `cutoff_angle`,
/// `(θ_c − θ) / (θ_c − θ_b)`. pbrt-v4's `SpotLight` uses a smoothstep in cos θ
/// between the same two cones instead; raggio follows Mitsuba, whose parameter names it
/// takes, so that a scene renders the same in both (the brief's comparison with
/// Mitsuba 3 is the check that matters).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// Where the light is.
    pub position: Point3,
    /// The unit axis of the cone.
    pub direction: Vec3,
    /// The colour.
    pub color: Color,
    /// Its scale: the radiant intensity on the axis, W/sr.
    pub intensity: f64,
    /// The half-angle beyond which nothing is emitted, radians.
    pub cutoff: f64,
    /// The half-angle within which the full intensity is emitted, radians
    /// (`≤ cutoff`).
    pub beam_width: f64,
    /// Whether shadow rays are cast towards it.
    pub shadows: bool,
}

impl SpotLight {
    /// The falloff factor in `[0, 1]` for the unit direction `w` leaving the light.
    pub fn falloff(&self, w: Vec3) -> f64 {
        let cos = w.dot(self.direction).clamp(-1.0, 1.0);
        if !(cos > self.cutoff.cos()) {
            return 0.0;
        }
        if cos >= self.beam_width.cos() {
            return 1.0;
        }
        ((self.cutoff - cos.acos()) / (self.cutoff - self.beam_width)).clamp(0.0, 1.0)
    }
}

impl Illuminate for SpotLight {
    /// `Li = I(θ) / d²` from the one direction to the light, pdf 1 (pbrt-v4 §12.1.1;
    /// Mitsuba's `sample_direction`).
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        self.sample_irradiance(p, n, u).map(LiSample::delta)
    }

    #[inline]
    fn pdf_li(&self, _: Point3, _: Vec3, _: Point3, _: Vec3) -> f64 {
        0.0
    }

    /// `Φ = I · 2π ∫₀^θc falloff(θ) sin θ dθ = 2π I [1 − (sin θc − sin θb) / (θc − θb)]`
    /// for the linear falloff (integrated by parts), `2π I (1 − cos θc)` when the two
    /// cones coincide (pbrt-v4 `SpotLight::Phi` is the same integral for its smoothstep).
    fn power(&self, _: f64) -> f64 {
        let (c, b) = (self.cutoff, self.beam_width);
        let w = c - b;
        let solid = if w > 1e-9 {
            1.0 - (c.sin() - b.sin()) / w
        } else {
            1.0 - c.cos()
        };
        2.0 * PI * solid * (self.color * self.intensity).average()
    }

    fn sample_irradiance(&self, p: Point3, _: Vec3, _: [f64; 2]) -> Option<LightSample> {
        let to = self.position - p;
        let d2 = to.length_squared();
        let distance = d2.sqrt();
        if !(distance > 0.0) {
            return None;
        }
        let wi = to / distance;
        let f = self.falloff(-wi);
        (f > 0.0).then_some(LightSample {
            wi,
            distance,
            irradiance: self.color * (self.intensity * f / d2),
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

    fn spot(cutoff_deg: f64, beam_deg: f64) -> SpotLight {
        SpotLight {
            position: Vec3::new(0.0, 2.0, 0.0),
            direction: -Vec3::Y,
            color: Color::WHITE,
            intensity: 8.0,
            cutoff: cutoff_deg.to_radians(),
            beam_width: beam_deg.to_radians(),
            shadows: true,
        }
    }

    #[test]
    fn falloff_is_linear_in_the_angle_between_the_cones() {
        let s = spot(20.0, 10.0);
        let dir = |deg: f64| {
            let t = deg.to_radians();
            Vec3::new(t.sin(), -t.cos(), 0.0)
        };
        assert_eq!(s.falloff(dir(0.0)), 1.0);
        assert_eq!(s.falloff(dir(9.9)), 1.0);
        assert!((s.falloff(dir(15.0)) - 0.5).abs() < 1e-9);
        assert!((s.falloff(dir(17.5)) - 0.25).abs() < 1e-9);
        assert_eq!(s.falloff(dir(20.1)), 0.0);
        assert_eq!(s.falloff(-dir(0.0)), 0.0);
        // On the axis, 2 below: Li = I / d² = 2, delta.
        let li = s.sample_li(Vec3::ZERO, Vec3::Y, [0.5; 2]).unwrap();
        assert_eq!(li.radiance, Color::splat(2.0));
        assert_eq!(
            (li.wi, li.distance, li.pdf, li.delta),
            (Vec3::Y, 2.0, 1.0, true)
        );
        assert_eq!(s.pdf_li(Vec3::ZERO, Vec3::Y, s.position, Vec3::Y), 0.0);
        // Outside the cone: nothing.
        assert!(s
            .sample_li(Vec3::new(5.0, 0.0, 0.0), Vec3::Y, [0.5; 2])
            .is_none());
    }

    #[test]
    fn power_is_the_integral_of_the_intensity() {
        for (c, b) in [(20.0, 15.0), (45.0, 0.0), (30.0, 30.0), (90.0, 60.0)] {
            let s = spot(c, b);
            // Midpoint rule in θ over [0, π] of 2π I falloff(θ) sin θ.
            let n = 200_000;
            let h = PI / f64::from(n);
            let mut sum = 0.0;
            for k in 0..n {
                let t = (f64::from(k) + 0.5) * h;
                let w = Vec3::new(t.sin(), -t.cos(), 0.0);
                sum += s.falloff(w) * t.sin() * h;
            }
            let numeric = 2.0 * PI * 8.0 * sum;
            assert!(
                (s.power(1.0) - numeric).abs() < 1e-4 * numeric,
                "{c}/{b}: {} vs {numeric}",
                s.power(1.0)
            );
        }
    }
}
