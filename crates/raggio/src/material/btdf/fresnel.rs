//! The Fresnel equations for a dielectric interface (RTFGU §28.2; pbrt-v4 §9.3.5).

/// The fractions of the light reflected and transmitted at a dielectric interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fresnel {
    /// Reflectance `kr` (unpolarised).
    pub reflectance: f64,
    /// Transmittance `kt` (unpolarised, as a fraction of the incident power).
    pub transmittance: f64,
}

/// Fresnel reflectance and transmittance for light meeting an interface at `cos_i`
/// (> 0, measured on the incident side) going into a medium of relative index `eta`
/// (`η_t/η_i`); `None` under total internal reflection (then everything is reflected).
///
/// With `cos θt` from Snell's law, the amplitude coefficients of the parallel and
/// perpendicular polarisations are (Hecht, *Optics*, §4.6.2; RTFGU eq. 28.5):
///
/// - reflected: `r∥ = (η cos θi − cos θt)/(η cos θi + cos θt)`,
///   `r⊥ = (cos θi − η cos θt)/(cos θi + η cos θt)`;
/// - transmitted: `t∥ = 2 cos θi/(η cos θi + cos θt)`, `t⊥ = 2 cos θi/(cos θi + η cos θt)`.
///
/// Reflectance is `(r∥² + r⊥²)/2`; transmittance is the transmitted power
/// `η cos θt/cos θi · (t∥² + t⊥²)/2` (the factor converts intensity to power through the
/// changed beam cross-section and speed). Computed separately from the transmission
/// coefficients, the two sum to 1, which the tests check.
///
/// At grazing incidence, `cos θi = 0` (a ray along a face, as through a box's edge),
/// the transmitted power is 0, the limit of the formula (every `t` carries a factor
/// `cos θi`), and the reflectance is 1; the formula itself would give `∞ · 0`, a NaN.
#[inline]
pub fn fresnel_dielectric(cos_i: f64, eta: f64) -> Option<Fresnel> {
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let par_d = eta * cos_i + cos_t;
    let perp_d = cos_i + eta * cos_t;
    let r_par = (eta * cos_i - cos_t) / par_d;
    let r_perp = (cos_i - eta * cos_t) / perp_d;
    let t_par = 2.0 * cos_i / par_d;
    let t_perp = 2.0 * cos_i / perp_d;
    Some(Fresnel {
        reflectance: 0.5 * (r_par * r_par + r_perp * r_perp),
        transmittance: if cos_i > 0.0 {
            eta * cos_t / cos_i * 0.5 * (t_par * t_par + t_perp * t_perp)
        } else {
            0.0
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A ray along the surface (cos θi = 0) into a denser medium: all reflected,
    /// nothing transmitted, and no NaN (a random scene of issue 13's CI run, a ray
    /// along a glass box's face, rendered NaN here).
    #[test]
    fn grazing_incidence_reflects_everything() {
        for eta in [1.0001, 1.3654132648695196, 1.5, 3.0] {
            let f = fresnel_dielectric(0.0, eta).unwrap();
            assert_eq!((f.reflectance, f.transmittance), (1.0, 0.0), "eta {eta}");
        }
    }

    #[test]
    fn normal_incidence() {
        for (n1, n2) in [(1.0, 1.5), (1.5, 1.0), (1.0, 2.0), (1.33, 1.0), (1.0, 1.0)] {
            let f = fresnel_dielectric(1.0, n2 / n1).unwrap();
            let want = ((n1 - n2) / (n1 + n2)) * ((n1 - n2) / (n1 + n2));
            assert!((f.reflectance - want).abs() < 1e-15, "{n1} {n2}");
        }
        // Glass in air: 4 %.
        assert!((fresnel_dielectric(1.0, 1.5).unwrap().reflectance - 0.04).abs() < 1e-15);
    }

    #[test]
    fn brewster_angle_reflects_no_parallel_light() {
        // At tan θB = η, r∥ = 0, so R = r⊥²/2 with r⊥ = cos(θi + θt)/… = (1 − η²)/(1 + η²).
        let eta: f64 = 1.5;
        let theta = eta.atan();
        let f = fresnel_dielectric(theta.cos(), eta).unwrap();
        let r_perp = (1.0 - eta * eta) / (1.0 + eta * eta);
        assert!((f.reflectance - 0.5 * r_perp * r_perp).abs() < 1e-15);
    }

    #[test]
    fn grazing_incidence_reflects_everything_and_tir_has_no_transmission() {
        let f = fresnel_dielectric(1e-12, 1.5).unwrap();
        assert!(f.reflectance > 1.0 - 1e-11);
        // From glass into air beyond the critical angle (sin θc = 1/1.5).
        assert!(fresnel_dielectric(0.5, 1.0 / 1.5).is_none());
        assert!(fresnel_dielectric(0.8, 1.0 / 1.5).is_some());
    }

    proptest! {
        #[test]
        fn reflectance_plus_transmittance_is_one(cos_i in 1e-6..=1.0f64, eta in 0.2..5.0f64) {
            if let Some(f) = fresnel_dielectric(cos_i, eta) {
                prop_assert!((0.0..=1.0).contains(&f.reflectance));
                prop_assert!((f.reflectance + f.transmittance - 1.0).abs() < 1e-9,
                    "R = {}, T = {}", f.reflectance, f.transmittance);
            } else {
                prop_assert!(eta < 1.0 && (1.0 - cos_i * cos_i) >= eta * eta * (1.0 - 1e-12));
            }
        }
    }
}
