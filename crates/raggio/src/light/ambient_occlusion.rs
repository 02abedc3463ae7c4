//! Ambient occlusion (RTFGU ch. 17): ambient light dimmed where nearby geometry hides
//! the sky.

use crate::color::Color;

/// The ambient occluder: `La = intensity · color` scaled by the fraction of
/// cosine-distributed hemisphere rays that escape, an occluded ray counting
/// `min_amount` instead of 0 (the book's `min_amount`, so corners never go fully black).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientOcclusion {
    /// The ambient colour.
    pub color: Color,
    /// Its scale.
    pub intensity: f64,
    /// What an occluded ray contributes, as a fraction of `La` (in `[0, 1]`).
    pub min_amount: f64,
    /// Rays per shading point (≥ 1).
    pub samples: u32,
    /// How far a blocker counts (∞: anywhere).
    pub distance: f64,
}

impl AmbientOcclusion {
    /// The ambient radiance when `open` of `samples` rays escaped:
    /// `La · (open + min_amount · (samples − open)) / samples`, computed so that all
    /// rays open gives exactly `La`.
    #[inline]
    pub fn radiance(&self, open: u32) -> Color {
        let n = f64::from(self.samples);
        let open = f64::from(open);
        let fraction = (open + self.min_amount * (n - open)) / n;
        self.color * self.intensity * fraction
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fully_open_is_exactly_la() {
        let ao = AmbientOcclusion {
            color: Color::new(0.1, 0.2, 0.3),
            intensity: 0.7,
            min_amount: 0.25,
            samples: 3,
            distance: f64::INFINITY,
        };
        assert_eq!(ao.radiance(3), Color::new(0.1, 0.2, 0.3) * 0.7);
        assert_eq!(ao.radiance(0), Color::new(0.1, 0.2, 0.3) * 0.7 * 0.25);
    }
}
