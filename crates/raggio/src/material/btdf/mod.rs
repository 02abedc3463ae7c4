//! Transmission (RTFGU ch. 27–28): Snell's law and the Fresnel equations.

mod fresnel;

pub use fresnel::{fresnel_dielectric, Fresnel};

use crate::math::Vec3;

/// The smallest index of refraction a scene may give (`ior`, `ior_out`).
///
/// Real media lie between about 1 − 10⁻⁶ (X-rays) and 4 (germanium in the infrared);
/// `[10⁻³, 10³]` is far wider, yet keeps every relative index `η` within `[10⁻⁶, 10⁶]`,
/// so that `η²` and the radiance factor `1/η²` stay finite and normal (an `ior` of
/// 10³⁰⁰ made `η²` infinite inside, `0` leaving, and `(1 − cos²)/η²` a `0/0`: NaN).
pub const IOR_MIN: f64 = 1e-3;

/// The largest index of refraction a scene may give; see [`IOR_MIN`].
pub const IOR_MAX: f64 = 1e3;

/// The direction of the ray refracted from unit `wo` (pointing away from the surface,
/// on the side `n` points to) through a surface with unit normal `n` into a medium whose
/// index of refraction is `eta` times that of `wo`'s medium; `None` under total internal
/// reflection.
///
/// Snell's law `sin θt = sin θi / η`, in the vector form of RTFGU eq. 27.5 and pbrt-v4
/// §9.3 (`Refract`): `wt = −wo/η + (cos θi/η − cos θt) n`, with
/// `cos θt = √(1 − (1 − cos² θi)/η²)`. Total internal reflection when `sin² θt ≥ 1`.
#[inline]
pub fn refract(wo: Vec3, n: Vec3, eta: f64) -> Option<Vec3> {
    let cos_i = n.dot(wo);
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(-wo / eta + n * (cos_i / eta - cos_t))
}

/// The surface normal facing `wo`'s side and the relative index of refraction for
/// leaving that side: `(n, eta_inside/eta_outside)` when `wo` is outside (on the side
/// of the outward normal), `(−n, eta_outside/eta_inside)` when inside (RTFGU §27.3).
#[inline]
pub fn oriented(wo: Vec3, outward: Vec3, eta_inside: f64, eta_outside: f64) -> (Vec3, f64) {
    if outward.dot(wo) >= 0.0 {
        (outward, eta_inside / eta_outside)
    } else {
        (-outward, eta_outside / eta_inside)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-15
    }

    #[test]
    fn snell_45_degrees_into_root_2_gives_30_degrees() {
        // sin θt = sin 45° / √2 = 1/2: θt = 30°, transmitted along (sin 30°, 0, −cos 30°)
        // below a surface with normal +z, for wo coming from the −x side.
        let h = 0.5f64.sqrt();
        let wo = Vec3::new(-h, 0.0, h);
        let wt = refract(wo, Vec3::Z, 2.0f64.sqrt()).unwrap();
        assert!(close(wt, Vec3::new(0.5, 0.0, -(0.75f64.sqrt()))), "{wt:?}");
    }

    #[test]
    fn snell_30_degrees_out_of_root_3_is_60_degrees() {
        // From glass of index √3 into air (η = 1/√3): sin θt = √3 · 1/2, θt = 60°.
        let wo = Vec3::new(-0.5, 0.0, 0.75f64.sqrt());
        let wt = refract(wo, Vec3::Z, 1.0 / 3.0f64.sqrt()).unwrap();
        assert!(close(wt, Vec3::new(0.75f64.sqrt(), 0.0, -0.5)), "{wt:?}");
    }

    #[test]
    fn normal_incidence_goes_straight_through() {
        assert_eq!(refract(Vec3::Z, Vec3::Z, 1.5), Some(-Vec3::Z));
    }

    #[test]
    fn total_internal_reflection_beyond_the_critical_angle() {
        // From index 2 into 1 the critical angle is 30° (sin θc = 1/2).
        let eta = 0.5;
        let at = |deg: f64| {
            let r = deg.to_radians();
            refract(Vec3::new(-r.sin(), 0.0, r.cos()), Vec3::Z, eta)
        };
        assert!(at(29.9).is_some());
        assert!(at(30.1).is_none());
        assert!(at(60.0).is_none());
        assert!(at(89.0).is_none());
    }

    #[test]
    fn orientation_flips_inside() {
        assert_eq!(oriented(Vec3::Z, Vec3::Z, 1.5, 1.0), (Vec3::Z, 1.5));
        assert_eq!(oriented(-Vec3::Z, Vec3::Z, 1.5, 1.0), (-Vec3::Z, 1.0 / 1.5));
    }

    #[test]
    fn refraction_and_fresnel_are_finite_at_the_ior_bounds() {
        // The extreme relative indices: going in and out of IOR_MAX glass in IOR_MIN.
        let eta_max = IOR_MAX / IOR_MIN;
        for eta in [eta_max, 1.0 / eta_max, IOR_MAX, IOR_MIN] {
            for theta in [0.0, 1e-9, 0.3, 1.0, 1.5, std::f64::consts::FRAC_PI_2] {
                let wo = Vec3::new(-f64::sin(theta), 0.0, f64::cos(theta));
                let t = refract(wo, Vec3::Z, eta);
                let f = fresnel_dielectric(wo.z.max(1e-300), eta);
                assert_eq!(t.is_some(), f.is_some(), "η {eta}, θ {theta}");
                if let (Some(t), Some(f)) = (t, f) {
                    // Unit to within 1e-6: at η = 1e-6 a 1e-9 rad incidence has
                    // cos² θi = 1 in f64, and `1 − cos²` loses the 1e-3 of sin θt.
                    assert!((t.length() - 1.0).abs() < 1e-6, "η {eta}, θ {theta}: {t:?}");
                    let scale = f.transmittance / (eta * eta);
                    assert!(
                        f.reflectance.is_finite() && scale.is_finite(),
                        "η {eta}: {f:?}"
                    );
                    assert!((0.0..=1.0).contains(&f.reflectance), "η {eta}: {f:?}");
                }
            }
        }
    }

    proptest! {
        #[test]
        fn snell_holds_for_any_angle(theta in 0.0..1.5f64, eta in 0.2..4.0f64) {
            let wo = Vec3::new(-theta.sin(), 0.0, theta.cos());
            let sin_t = theta.sin() / eta;
            match refract(wo, Vec3::Z, eta) {
                Some(wt) => {
                    prop_assert!(sin_t < 1.0 + 1e-12);
                    prop_assert!((wt.length() - 1.0).abs() < 1e-12);
                    prop_assert!((wt.x - sin_t).abs() < 1e-12, "{} vs {}", wt.x, sin_t);
                    prop_assert!(wt.z < 0.0);
                }
                None => prop_assert!(sin_t > 1.0 - 1e-12),
            }
        }
    }
}
