//! The glossy specular lobe of the Phong model (RTFGU §15.2–15.3, ch. 25).

use super::reflect;
use crate::color::Color;
use crate::math::{Onb, Vec3};
use crate::sampling::mapping::hemisphere_cosine_power;

/// `f = ks · cs · (r·wo)^e` where `r` is the mirror direction of `wi` (RTFGU eq. 15.4),
/// zero where `r·wo ≤ 0`.
///
/// As in the book this is **not energy-normalised**: the lobe's integral depends on `e`,
/// so a sharper highlight is also a dimmer one in total. (A normalised lobe would carry
/// the factor `(e + 2)/(2π)`; we keep the book's, so `ks` is the highlight's peak value.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlossySpecular {
    /// The specular reflection coefficient `ks`.
    pub ks: f64,
    /// The exponent `e`: larger is a smaller, sharper highlight.
    pub exp: f64,
}

impl GlossySpecular {
    /// The BRDF value for the specular colour `cs`, unit `wo`, `wi` and normal `n`.
    #[inline]
    pub fn f(&self, cs: Color, wo: Vec3, wi: Vec3, n: Vec3) -> Color {
        let r_dot_wo = reflect(wi, n).dot(wo);
        if r_dot_wo > 0.0 {
            // A cosine of unit vectors, but rounding can put it a few ulps above 1, which
            // a large exponent (up to 1e30) raises to infinity, and a black `cs` then
            // turns into NaN (0 · ∞). At most 1, it stays a value in [0, 1].
            cs * (self.ks * r_dot_wo.min(1.0).powf(self.exp))
        } else {
            Color::BLACK
        }
    }

    /// A direction `wi` from the lobe around the mirror direction of `wo`, with density
    /// `(e + 1)/(2π) · cos^e α` in the angle `α` to the mirror direction (RTFGU §25.2:
    /// the lobe sampled through [`hemisphere_cosine_power`] in a frame around `r`).
    ///
    /// A sample that falls below the surface is mirrored back above it by negating its
    /// tangential components in that frame, as the book does, so that every sample
    /// contributes.
    #[inline]
    pub fn sample_wi(&self, wo: Vec3, n: Vec3, u: [f64; 2]) -> Vec3 {
        let r = reflect(wo, n);
        let frame = Onb::from_w(r);
        let s = hemisphere_cosine_power(u, self.exp);
        let wi = frame.to_world(s);
        if wi.dot(n) < 0.0 {
            frame.to_world(Vec3::new(-s.x, -s.y, s.z))
        } else {
            wi
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_is_ks_cs_at_the_mirror_direction() {
        let g = GlossySpecular { ks: 0.5, exp: 10.0 };
        let cs = Color::new(1.0, 0.5, 0.25);
        let wi = Vec3::new(0.6, 0.0, 0.8);
        let wo = Vec3::new(-0.6, 0.0, 0.8);
        assert_eq!(g.f(cs, wo, wi, Vec3::Z), Color::new(0.5, 0.25, 0.125));
        // 60° from the mirror direction: cos = 1/2, f = ks (1/2)^10.
        let got = g.f(
            Color::WHITE,
            Vec3::new(-0.6 * 0.5 + 0.0, 0.75f64.sqrt(), 0.4),
            wi,
            Vec3::Z,
        );
        assert!((got.r - 0.5 * 0.5f64.powi(10)).abs() < 1e-15, "{got:?}");
        // Facing away from the mirror direction: nothing.
        assert_eq!(g.f(cs, Vec3::X, wi, Vec3::Z), Color::BLACK);
    }

    #[test]
    fn samples_stay_above_the_surface_and_near_the_mirror() {
        let g = GlossySpecular {
            ks: 1.0,
            exp: 100.0,
        };
        let n = Vec3::Z;
        let wo = Vec3::new(0.8, 0.0, 0.6);
        let r = reflect(wo, n);
        let mut rng = crate::sampling::Pcg32::new(7, 7);
        let mut mean_cos = 0.0;
        for _ in 0..10_000 {
            let wi = g.sample_wi(wo, n, [rng.next_f64(), rng.next_f64()]);
            assert!(wi.dot(n) >= 0.0 && (wi.length() - 1.0).abs() < 1e-12);
            mean_cos += wi.dot(r) / 10_000.0;
        }
        // E[cos α] under density ∝ cos^e α is (e + 1)/(e + 2).
        assert!((mean_cos - 101.0 / 102.0).abs() < 1e-3, "{mean_cos}");
    }

    /// Where rounding puts the cosine `r·wo` above 1 (`wo` the mirror direction itself,
    /// of length 1 only to rounding), the largest exponent the scene format allows gives
    /// `ks·1`, not infinity, and a black `cs` gives black, not NaN (0 · ∞): a random
    /// scene of issue 13's CI run rendered NaN here.
    #[test]
    fn a_cosine_rounded_above_one_stays_finite() {
        let g = GlossySpecular { ks: 0.5, exp: 1e30 };
        let mut rng = crate::sampling::Pcg32::new(3, 5);
        let mut above = 0;
        for _ in 0..10_000 {
            let u = |r: &mut crate::sampling::Pcg32| 2.0 * r.next_f64() - 1.0;
            let wi = Vec3::new(u(&mut rng), u(&mut rng), u(&mut rng).abs() + 0.1).normalize();
            let n = Vec3::new(u(&mut rng) * 0.3, u(&mut rng) * 0.3, 1.0).normalize();
            let wo = reflect(wi, n);
            if reflect(wi, n).dot(wo) <= 1.0 {
                continue;
            }
            above += 1;
            assert_eq!(g.f(Color::BLACK, wo, wi, n), Color::BLACK);
            assert_eq!(g.f(Color::WHITE, wo, wi, n), Color::new(0.5, 0.5, 0.5));
        }
        assert!(
            above > 100,
            "only {above} cosines above 1: the test tests little"
        );
    }
}
