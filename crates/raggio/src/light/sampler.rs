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
    fn new_lights_are_drawn_in_proportion_to_their_power() {
        use crate::geometry::{Geometry, Rectangle};
        use crate::light::{Environment, ShapeLight, ShapeSampler, SpotLight};
        use crate::texture::ImageMap;
        use std::f64::consts::PI;
        use std::sync::Arc;
        // A 2 × 1 emitting rectangle of radiance 3: Φ = π · 2 · 3 = 6π.
        let rect = Geometry::Rectangle(Box::new(
            Rectangle::new(
                Vec3::ZERO,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 0.0, 1.0),
            )
            .unwrap(),
        ));
        let shape = Light::Shape(ShapeLight {
            object: 0,
            radiance: Color::splat(3.0),
            sampler: ShapeSampler::new(&rect).unwrap(),
        });
        // A spot of intensity 5 whose cones coincide at 60°: Φ = 2π · 5 · (1 − cos 60°) = 5π.
        let spot = Light::Spot(SpotLight {
            position: Vec3::ZERO,
            direction: -Vec3::Y,
            color: Color::WHITE,
            intensity: 5.0,
            cutoff: 60f64.to_radians(),
            beam_width: 60f64.to_radians(),
            shadows: true,
        });
        // A map of constant radiance 1/4π² over a scene of radius 1: Φ = 4π · π · L = 1.
        let img = ImageMap::from_texels(4, 2, vec![[1.0 / (4.0 * PI * PI) as f32; 3]; 8]).unwrap();
        let env = Light::Environment(Environment::new(Color::WHITE, 1.0, Some(Arc::new(img)), 1));
        let s = PowerLightSampler::new(&[shape, spot, point(0.25 / PI), env], 1.0);
        let phi = [6.0 * PI, 5.0 * PI, 1.0, 1.0];
        let total: f64 = phi.iter().sum();
        for (i, p) in phi.iter().enumerate() {
            assert!(
                (s.pmf(i) - p / total).abs() < 1e-7,
                "light {i}: {} vs {}",
                s.pmf(i),
                p / total
            );
        }
    }

    #[test]
    fn powerless_lights_are_drawn_uniformly() {
        let s = PowerLightSampler::new(&[point(0.0), point(0.0)], 1.0);
        assert_eq!(s.pmf(0), 0.5);
        assert_eq!(s.sample(0.7), Some((1, 0.5)));
    }
}
