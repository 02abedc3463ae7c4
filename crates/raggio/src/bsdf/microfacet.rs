//! The Trowbridge–Reitz (GGX) microfacet distribution, anisotropic, with Smith masking
//! and the sampling of visible normals (pbrt-v4 §9.6, `TrowbridgeReitzDistribution`;
//! Mitsuba 3's `MicrofacetDistribution` with `type = "ggx"`; Heitz 2018).

use crate::math::Vec3;
use std::f64::consts::PI;

/// GGX with roughness `alpha_x` along the frame's `u` and `alpha_y` along `v`
/// (Mitsuba's `alpha_u`, `alpha_v`), in a frame whose normal is `+z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrowbridgeReitz {
    /// Roughness along the first tangent.
    pub alpha_x: f64,
    /// Roughness along the second tangent.
    pub alpha_y: f64,
}

impl TrowbridgeReitz {
    /// The distribution of microfacet normals, in projected-area measure:
    /// `D(m) = 1 / (π αx αy ((mx/αx)² + (my/αy)² + mz²)²)` (pbrt-v4 eq. 9.16, here
    /// in the form of Heitz 2014, eq. 85, which needs no tangent); 0 below the surface.
    #[inline]
    pub fn d(&self, m: Vec3) -> f64 {
        if !(m.z > 0.0) {
            return 0.0;
        }
        let (x, y) = (m.x / self.alpha_x, m.y / self.alpha_y);
        let t = x * x + y * y + m.z * m.z;
        1.0 / (PI * self.alpha_x * self.alpha_y * t * t)
    }

    /// Smith's auxiliary function `Λ(w) = (√(1 + α² tan² θ) − 1) / 2`, with
    /// `α² tan² θ = ((αx wx)² + (αy wy)²) / wz²` (pbrt-v4 eq. 9.20).
    #[inline]
    pub fn lambda(&self, w: Vec3) -> f64 {
        let a = self.alpha_x * w.x;
        let b = self.alpha_y * w.y;
        let z2 = w.z * w.z;
        if z2 == 0.0 {
            return f64::INFINITY;
        }
        let alpha2_tan2 = (a * a + b * b) / z2;
        0.5 * ((1.0 + alpha2_tan2).sqrt() - 1.0)
    }

    /// Smith's masking function `G1(w) = 1 / (1 + Λ(w))` (pbrt-v4 eq. 9.18).
    #[inline]
    pub fn g1(&self, w: Vec3) -> f64 {
        1.0 / (1.0 + self.lambda(w))
    }

    /// Masking–shadowing `G(wo, wi) = G1(wo) G1(wi)`: the separable form Mitsuba 3
    /// uses (`MicrofacetDistribution::G`), so that renders compare with its references;
    /// pbrt-v4 uses the height-correlated `1 / (1 + Λ(wo) + Λ(wi))` (eq. 9.22), which is
    /// a little larger.
    #[inline]
    pub fn g(&self, wo: Vec3, wi: Vec3) -> f64 {
        self.g1(wo) * self.g1(wi)
    }

    /// The distribution of normals visible from `w`:
    /// `D_w(m) = G1(w) / |cos θ_w| · D(m) · |w · m|` (pbrt-v4 eq. 9.23).
    #[inline]
    pub fn d_visible(&self, w: Vec3, m: Vec3) -> f64 {
        let cos = w.z.abs();
        if cos == 0.0 {
            return 0.0;
        }
        self.g1(w) / cos * self.d(m) * w.dot(m).abs()
    }

    /// The pdf of [`TrowbridgeReitz::sample_visible`]: [`TrowbridgeReitz::d_visible`].
    #[inline]
    pub fn pdf(&self, w: Vec3, m: Vec3) -> f64 {
        self.d_visible(w, m)
    }

    /// A microfacet normal drawn from `D_w` for unit `w` on either side (taken as if
    /// above: the distribution is symmetric), by Heitz's method ("Sampling the GGX
    /// Distribution of Visible Normals", JCGT 7(4), 2018; pbrt-v4 §9.6.4,
    /// `Sample_wm`): stretch `w` to the isotropic configuration with α = 1, sample the
    /// projected hemisphere there (a disk, its far half squashed by `(1 + cos θ)/2`),
    /// lift the point onto the hemisphere and unstretch the normal.
    #[inline]
    pub fn sample_visible(&self, w: Vec3, u: [f64; 2]) -> Vec3 {
        let mut wh = Vec3::new(self.alpha_x * w.x, self.alpha_y * w.y, w.z).normalize();
        if wh.z < 0.0 {
            wh = -wh;
        }
        // An orthonormal basis about wh (T1 horizontal).
        let t1 = if wh.z < 0.99999 {
            Vec3::Z.cross(wh).normalize()
        } else {
            Vec3::X
        };
        let t2 = wh.cross(t1);
        // A uniform point on the unit disk (polar map: the warp below is along y).
        let r = u[0].sqrt();
        let phi = 2.0 * PI * u[1];
        let (px, mut py) = (r * phi.cos(), r * phi.sin());
        let h = (1.0 - px * px).max(0.0).sqrt();
        let s = 0.5 * (1.0 + wh.z);
        py = (1.0 - s) * h + s * py;
        let pz = (1.0 - px * px - py * py).max(0.0).sqrt();
        let nh = t1 * px + t2 * py + wh * pz;
        Vec3::new(self.alpha_x * nh.x, self.alpha_y * nh.y, nh.z.max(1e-6)).normalize()
    }
}

/// The mirror direction of `w` about the unit normal `m`: `2 (w·m) m − w`.
#[inline]
pub(crate) fn reflect_about(w: Vec3, m: Vec3) -> Vec3 {
    m * (2.0 * w.dot(m)) - w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::mapping::uniform_sphere;
    use crate::sampling::Pcg32;

    /// `∫ D(m) cos θm dm = 1` (the projected microfacet area is the macro-surface's;
    /// pbrt-v4 eq. 9.13), and for every `w`, `∫ G1(w) max(0, w·m) D(m) dm = cos θw`
    /// (Heitz 2014, eq. 2): the visible projected area. Monte Carlo with 2·10⁶ uniform
    /// directions over the hemisphere of `m`; the tolerance is 4 standard errors.
    #[test]
    fn normalisation_and_visible_area() {
        let mut rng = Pcg32::new(7, 1);
        for (ax, ay) in [(0.3, 0.3), (0.5, 0.2), (0.8, 0.8)] {
            let d = TrowbridgeReitz {
                alpha_x: ax,
                alpha_y: ay,
            };
            let w = Vec3::new(0.5, -0.3, 0.7).normalize();
            let n = 2_000_000;
            let (mut s1, mut s1q, mut s2, mut s2q) = (0.0, 0.0, 0.0, 0.0);
            for _ in 0..n {
                let mut m = uniform_sphere([rng.next_f64(), rng.next_f64()]);
                m.z = m.z.abs();
                let x = d.d(m) * m.z * 2.0 * PI;
                let y = d.g1(w) * w.dot(m).max(0.0) * d.d(m) * 2.0 * PI;
                (s1, s1q, s2, s2q) = (s1 + x, s1q + x * x, s2 + y, s2q + y * y);
            }
            let nf = n as f64;
            let (m1, m2) = (s1 / nf, s2 / nf);
            let e1 = ((s1q / nf - m1 * m1) / nf).sqrt();
            let e2 = ((s2q / nf - m2 * m2) / nf).sqrt();
            assert!((m1 - 1.0).abs() < 4.0 * e1, "∫D cos = {m1} ± {e1}");
            assert!(
                (m2 - w.z).abs() < 4.0 * e2,
                "visible area {m2} ± {e2} vs {}",
                w.z
            );
        }
    }
}
