//! Smooth conductors: a mirror with the Fresnel reflectance of a complex index of
//! refraction (pbrt-v4 §9.4–9.5, `ConductorBxDF`, `FrComplex`; Mitsuba 3's
//! `conductor`).

use super::{BsdfFlags, BsdfSample, Bxdf};
use crate::color::Color;
use crate::math::Vec3;

/// The unpolarised Fresnel reflectance of a conductor of complex relative index
/// `η + i k`, for light arriving at `cos θi` (≥ 0) from the dielectric side.
///
/// The closed form of Mitsuba 3's `fresnel_conductor` (`include/mitsuba/render/
/// fresnel.h`, after K. D. Möller, *Optics*, 1988), which equals pbrt-v4's `FrComplex`
/// (§9.5) without complex arithmetic: with `t = η² − k² − sin²θ`,
/// `a² + b² = √(t² + 4η²k²)`, `a = √((a² + b² + t)/2)`,
/// `Rs = (a² + b² + cos²θ − 2a cos θ)/(a² + b² + cos²θ + 2a cos θ)`,
/// `Rp = Rs (( a² + b²) cos²θ + sin⁴θ − 2a cos θ sin²θ)/((a² + b²) cos²θ + sin⁴θ +
/// 2a cos θ sin²θ)`, `F = (Rs + Rp)/2`. With `η = k = 0`, or `k` alone, `F = 1`
/// at every angle (a perfect reflector).
#[inline]
pub fn fresnel_conductor(cos_i: f64, eta: f64, k: f64) -> f64 {
    let c = cos_i.clamp(0.0, 1.0);
    let c2 = c * c;
    let s2 = 1.0 - c2;
    let s4 = s2 * s2;
    let t = eta * eta - k * k - s2;
    let a2pb2 = (t * t + 4.0 * eta * eta * k * k).max(0.0).sqrt();
    let a = (0.5 * (a2pb2 + t)).max(0.0).sqrt();
    let term1 = a2pb2 + c2;
    let term2 = 2.0 * c * a;
    let rs = if term1 + term2 > 0.0 {
        (term1 - term2) / (term1 + term2)
    } else {
        1.0
    };
    let term3 = a2pb2 * c2 + s4;
    let term4 = term2 * s2;
    let rp = if term3 + term4 > 0.0 {
        rs * (term3 - term4) / (term3 + term4)
    } else {
        rs
    };
    0.5 * (rs + rp)
}

/// The complex index of refraction of a conductor, per RGB channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplexIor {
    /// The real part η.
    pub eta: Color,
    /// The extinction coefficient k.
    pub k: Color,
}

impl ComplexIor {
    /// Mitsuba's `material = "none"`, its default: `η = 0, k = 1`, a perfect mirror.
    pub const NONE: ComplexIor = ComplexIor {
        eta: Color::splat(0.0),
        k: Color::splat(1.0),
    };

    /// [`fresnel_conductor`] per channel.
    #[inline]
    pub fn fresnel(&self, cos_i: f64) -> Color {
        Color::new(
            fresnel_conductor(cos_i, self.eta.r, self.k.r),
            fresnel_conductor(cos_i, self.eta.g, self.k.g),
            fresnel_conductor(cos_i, self.eta.b, self.k.b),
        )
    }

    /// The named metal `name` (case as in Mitsuba: `"Au"`), or `None`.
    pub fn named(name: &str) -> Option<ComplexIor> {
        METALS
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|&(_, eta, k)| ComplexIor {
                eta: Color::from(eta),
                k: Color::from(k),
            })
    }
}

/// The conductors of Mitsuba 3's table (`conductor-ior-list`, the spectra of
/// `data/ior/*.eta.spd`, `*.k.spd`), as its RGB variants see them: the spectra are
/// reduced to linear sRGB by `ior_from_file` (`include/mitsuba/render/ior.h`,
/// `spectrum_to_rgb`). The values were read from Mitsuba 3.9.1, `scalar_rgb`, with
/// `mi.traverse(mi.load_dict({'type': 'conductor', 'material': NAME}))`, rounded to
/// 6 digits, so that a scene here and the same scene in Mitsuba use the same numbers.
/// (Mitsuba clamps out-of-gamut k to 0 in a few dielectric-like entries; so does this.)
pub const METALS: &[(&str, [f64; 3], [f64; 3])] = &[
    ("none", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
    (
        "a-C",
        [2.94405, 2.22714, 1.96816],
        [0.887465, 0.799299, 0.815290],
    ),
    (
        "Ag",
        [0.155276, 0.116728, 0.138388],
        [4.82835, 3.12222, 2.14690],
    ),
    (
        "Al",
        [1.65750, 0.880405, 0.521244],
        [9.22381, 6.26950, 4.83700],
    ),
    (
        "AlAs",
        [3.60530, 3.23294, 2.21632],
        [0.000679437, 0.0, 0.00751271],
    ),
    ("AlSb", [0.0, 4.13937, 4.66925], [0.0, 0.0940091, 1.30057]),
    (
        "Au",
        [0.143036, 0.375307, 1.44205],
        [3.98300, 2.38556, 1.60336],
    ),
    (
        "Be",
        [4.18501, 3.18503, 2.78406],
        [3.83547, 3.01012, 2.86899],
    ),
    (
        "Cr",
        [4.36967, 2.91651, 1.65490],
        [5.20655, 4.23131, 3.75470],
    ),
    ("CsI", [2.14490, 1.70232, 1.66243], [0.0, 0.0, 0.0]),
    (
        "Cu",
        [0.201005, 0.923750, 1.10222],
        [3.91326, 2.45305, 2.14209],
    ),
    (
        "Cu2O",
        [3.55177, 2.94987, 2.75188],
        [0.114207, 0.193897, 0.606134],
    ),
    (
        "CuO",
        [3.24754, 2.44781, 2.21022],
        [0.521090, 0.570031, 0.722179],
    ),
    ("d-C", [2.70872, 2.31883, 2.22890], [0.0, 0.0, 0.0]),
    (
        "Hg",
        [2.39894, 1.44003, 0.909570],
        [6.32759, 4.37192, 3.42176],
    ),
    (
        "HgTe",
        [4.77904, 3.23120, 2.65990],
        [1.63161, 1.58081, 1.72929],
    ),
    (
        "Ir",
        [3.08630, 2.08219, 1.61791],
        [5.59215, 4.06709, 3.26731],
    ),
    (
        "K",
        [0.0640432, 0.0464098, 0.0381849],
        [2.10420, 1.34894, 0.913126],
    ),
    (
        "Li",
        [0.265791, 0.195618, 0.220949],
        [3.54015, 2.31112, 1.66861],
    ),
    ("MgO", [2.08958, 1.65072, 1.59488], [0.0, 0.0, 0.0]),
    (
        "Mo",
        [4.48397, 3.52513, 2.77631],
        [4.11144, 3.42083, 3.15061],
    ),
    (
        "Na_palik",
        [0.0602694, 0.0561409, 0.0619884],
        [3.17927, 2.11249, 1.57904],
    ),
    (
        "Nb",
        [3.42007, 2.79009, 2.39563],
        [3.44139, 2.73767, 2.57975],
    ),
    (
        "Ni_palik",
        [2.36730, 1.66337, 1.46708],
        [4.49881, 3.05015, 2.34544],
    ),
    (
        "Rh",
        [2.58579, 1.86022, 1.55426],
        [6.78226, 4.70299, 3.97607],
    ),
    (
        "Se",
        [4.05831, 2.84294, 2.82085],
        [0.754050, 0.638444, 0.521808],
    ),
    ("SiC", [3.17234, 2.52597, 2.47937], [0.0, 0.0, 0.0000101925]),
    ("SnTe", [4.52425, 1.98164, 1.28159], [0.0, 0.0, 0.0]),
    (
        "Ta",
        [2.06272, 2.39294, 2.62793],
        [2.40836, 1.74149, 1.94703],
    ),
    (
        "Te",
        [7.39023, 4.48210, 2.63711],
        [3.25602, 3.52706, 3.29205],
    ),
    ("ThF4", [1.83071, 1.44223, 1.38765], [0.0, 0.0, 0.0]),
    (
        "TiC",
        [3.70053, 2.83742, 2.58229],
        [3.26564, 2.35159, 2.17279],
    ),
    (
        "TiN",
        [1.64845, 1.15052, 1.37982],
        [3.36833, 1.94350, 1.10207],
    ),
    (
        "TiO2",
        [3.45661, 2.80174, 2.90517],
        [0.000105265, 0.0, 0.000652887],
    ),
    (
        "VC",
        [3.65757, 2.75274, 2.53267],
        [3.06830, 2.19869, 1.96319],
    ),
    (
        "V_palik",
        [4.27758, 3.51295, 2.76107],
        [3.49130, 2.88945, 3.11152],
    ),
    (
        "VN",
        [2.86560, 2.11919, 1.94009],
        [3.03224, 2.05612, 1.61631],
    ),
    (
        "W",
        [4.37082, 3.30025, 2.99841],
        [3.50064, 2.60487, 2.27323],
    ),
];

/// A smooth conductor: the delta reflection `f = s · F(cos θ) / cos θ` in the mirror
/// direction, `s` the `specular_reflectance`. One-sided, as Mitsuba's `conductor`
/// (black for `wo` below the surface); the material puts the normal on the viewer's
/// side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConductorBxdf {
    /// The complex index of refraction of the metal over that of the outside.
    pub ior: ComplexIor,
    /// Mitsuba's `specular_reflectance`, a factor on `F` (1 for realism).
    pub specular_reflectance: Color,
}

impl Bxdf for ConductorBxdf {
    #[inline]
    fn eval(&self, _wo: Vec3, _wi: Vec3) -> Color {
        Color::BLACK
    }

    #[inline]
    fn sample(&self, wo: Vec3, _uc: f64, _u: [f64; 2]) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let wi = Vec3::new(-wo.x, -wo.y, wo.z);
        let f = self.ior.fresnel(wo.z) * self.specular_reflectance * (1.0 / wo.z);
        Some(BsdfSample {
            wi,
            f,
            pdf: 1.0,
            flags: self.flags(),
            eta: 1.0,
        })
    }

    #[inline]
    fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f64 {
        0.0
    }

    #[inline]
    fn flags(&self) -> BsdfFlags {
        BsdfFlags::SPECULAR | BsdfFlags::REFLECTION
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At normal incidence `F = ((η − 1)² + k²)/((η + 1)² + k²)` (Born & Wolf); at
    /// grazing incidence 1; a perfect reflector at every angle for `η = 0`.
    #[test]
    fn fresnel_conductor_limits() {
        for (eta, k) in [(0.2, 3.9), (1.5, 0.0), (4.37, 5.2), (0.14, 3.98)] {
            let want = ((eta - 1.0) * (eta - 1.0) + k * k) / ((eta + 1.0) * (eta + 1.0) + k * k);
            let f: f64 = fresnel_conductor(1.0, eta, k);
            assert!((f - want).abs() < 1e-12, "{eta} {k}: {f} vs {want}");
            assert!((fresnel_conductor(0.0, eta, k) - 1.0).abs() < 1e-12);
        }
        for c in [0.0, 0.1, 0.5, 0.9, 1.0] {
            assert_eq!(fresnel_conductor(c, 0.0, 0.0), 1.0);
            assert!((fresnel_conductor(c, 0.0, 1.0) - 1.0).abs() < 1e-15);
        }
    }

    /// With `k = 0` the conductor formula is the dielectric one.
    #[test]
    fn fresnel_conductor_without_extinction_is_dielectric() {
        use crate::material::btdf::fresnel_dielectric;
        for c in [0.05, 0.3, 0.7, 1.0] {
            let d = fresnel_dielectric(c, 1.5).unwrap().reflectance;
            assert!((fresnel_conductor(c, 1.5, 0.0) - d).abs() < 1e-12, "{c}");
        }
    }

    #[test]
    fn named_metals() {
        for name in ["Au", "Ag", "Cu", "Al", "Cr"] {
            let m = ComplexIor::named(name).unwrap();
            // Metals reflect more than half the red and green light at normal incidence.
            let f = m.fresnel(1.0);
            assert!(f.r > 0.5 && f.g > 0.5, "{name} {f:?}");
        }
        // Gold is yellow: red reflects more than blue.
        let au = ComplexIor::named("Au").unwrap().fresnel(1.0);
        assert!(au.r > au.b + 0.3);
        assert!(ComplexIor::named("Unobtainium").is_none());
    }
}
