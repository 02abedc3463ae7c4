//! Choosing one light per shading point in proportion to its power (pbrt-v4 §12.6.3,
//! `PowerLightSampler`; Mitsuba 3 samples emitters uniformly, which this generalises).

use super::{Illuminate, Light};

/// The lights' discrete distribution: `pmf[i] ∝ Φ_i`, uniform when no light has power.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PowerLightSampler {
    /// The probability of each light.
    pmf: Vec<f64>,
    /// The running sums of `pmf`; the last is 1.
    cdf: Vec<f64>,
}

impl PowerLightSampler {
    /// The distribution over `lights`, with lights at infinity measured over a scene of
    /// bounding-sphere radius `scene_radius`.
    pub fn new(lights: &[Light], scene_radius: f64) -> PowerLightSampler {
        let mut power: Vec<f64> = lights
            .iter()
            .map(|l| {
                let p = l.power(scene_radius);
                if p.is_finite() && p > 0.0 {
                    p
                } else {
                    0.0
                }
            })
            .collect();
        let total: f64 = power.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            power.iter_mut().for_each(|p| *p = 1.0);
        }
        let total: f64 = power.iter().sum();
        let pmf: Vec<f64> = power.iter().map(|p| p / total).collect();
        let mut cdf = Vec::with_capacity(pmf.len());
        let mut sum = 0.0;
        for p in &pmf {
            sum += p;
            cdf.push(sum);
        }
        if let Some(last) = cdf.last_mut() {
            *last = 1.0;
        }
        PowerLightSampler { pmf, cdf }
    }

    /// A light index drawn with `u` in `[0, 1)`, and its probability; `None` without
    /// lights. Lights of zero power are never drawn.
    #[inline]
    pub fn sample(&self, u: f64) -> Option<(usize, f64)> {
        if self.cdf.is_empty() {
            return None;
        }
        // The first light whose running sum exceeds u.
        let i = self
            .cdf
            .partition_point(|&c| c <= u)
            .min(self.cdf.len() - 1);
        Some((i, self.pmf[i]))
    }

    /// The probability of drawing light `i`.
    #[inline]
    pub fn pmf(&self, i: usize) -> f64 {
        self.pmf.get(i).copied().unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Color;
    use crate::light::{Falloff, PointLight};
    use crate::math::Vec3;

    fn point(intensity: f64) -> Light {
        Light::Point(PointLight {
            position: Vec3::ZERO,
            color: Color::WHITE,
            intensity,
            falloff: Falloff::InverseSquare,
            shadows: true,
        })
    }

    #[test]
    fn lights_are_drawn_in_proportion_to_their_power() {
        let s = PowerLightSampler::new(&[point(1.0), point(3.0), point(0.0)], 1.0);
        assert_eq!(s.pmf(0), 0.25);
        assert_eq!(s.pmf(1), 0.75);
        assert_eq!(s.pmf(2), 0.0);
        assert_eq!(s.sample(0.0), Some((0, 0.25)));
        assert_eq!(s.sample(0.2499), Some((0, 0.25)));
        assert_eq!(s.sample(0.25), Some((1, 0.75)));
        assert_eq!(s.sample(0.999_999), Some((1, 0.75)));
        assert_eq!(PowerLightSampler::new(&[], 1.0).sample(0.5), None);
    }

    #[test]
    fn powerless_lights_are_drawn_uniformly() {
        let s = PowerLightSampler::new(&[point(0.0), point(0.0)], 1.0);
        assert_eq!(s.pmf(0), 0.5);
        assert_eq!(s.sample(0.7), Some((1, 0.5)));
    }
}
