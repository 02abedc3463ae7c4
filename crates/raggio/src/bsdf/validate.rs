//! Validation of every lobe in [`BxdfKind`] (issue 14, "Every BSDF"): white furnace,
//! reciprocity, the normalisation of `pdf`, the agreement of `sample` with `eval` and
//! `pdf`, and a χ² goodness-of-fit test of `sample` against `pdf` as Mitsuba 3's
//! `mitsuba.chi2.ChiSquareTest` does it.
//!
//! The harness works on `BxdfKind` values: a new lobe joins by adding cases to
//! [`cases`] and an arm to [`expect`], whose match is exhaustive so that the compiler
//! asks for it. Every random number comes from a `Pcg32` with a fixed seed, so the
//! tests are deterministic; the statistical tolerances are stated where they are used.

use super::*;
use crate::sampling::mapping::uniform_sphere;
use crate::sampling::Pcg32;
use std::f64::consts::PI;

/// What a lobe promises.
struct Expect {
    /// Whether, with the parameters of the case, no energy is lost: the albedo is 1
    /// for every `wo` (to `tolerance`, for lobes built on fitted terms).
    lossless: bool,
    /// The allowed deviation of a lossless lobe's albedo from 1 beyond the Monte Carlo
    /// error.
    tolerance: f64,
    /// The absolute index of refraction on the side of a direction (1 outside), for
    /// the η²-scaled reciprocity of transmission.
    ior_of: fn(&BxdfKind, Vec3) -> f64,
    /// Whether the BTDF is scaled by `1/η'²` (radiance) rather than not (importance).
    radiance: bool,
}

fn outside(_: &BxdfKind, _: Vec3) -> f64 {
    1.0
}

/// The expectations of `b`: exhaustive over the variants.
fn expect(b: &BxdfKind) -> Expect {
    let reflect = |lossless, tolerance| Expect {
        lossless,
        tolerance,
        ior_of: outside,
        radiance: false,
    };
    match b {
        BxdfKind::Lambertian(l) => reflect(l.r == Color::WHITE, 0.0),
        BxdfKind::Conductor(c) => reflect(
            c.ior.fresnel(0.3) == Color::WHITE && c.specular_reflectance == Color::WHITE,
            0.0,
        ),
        // Single scattering loses energy (see `RoughConductorBxdf`): never lossless.
        BxdfKind::RoughConductor(_) => reflect(false, 0.0),
        // Likewise; in radiance mode the albedo from inside may exceed 1 (η² > 1),
        // so such cases are used only for reciprocity.
        BxdfKind::RoughDielectric(d) => Expect {
            lossless: false,
            tolerance: 0.0,
            ior_of: |b, w| match b {
                BxdfKind::RoughDielectric(d) if w.z < 0.0 => d.eta,
                _ => 1.0,
            },
            radiance: d.mode == TransportMode::Radiance,
        },
        // Lossless for ρ = 1, sr = 1, up to Mitsuba's fit of Fdr (≤ 0.2 % relative).
        BxdfKind::Plastic(p) => reflect(
            p.diffuse_reflectance == Color::WHITE && p.specular_reflectance == Color::WHITE,
            5e-3,
        ),
        // The book's Phong is lossless only as a white Lambertian (the highlight is not
        // normalised).
        BxdfKind::Phong(p) => reflect(
            p.diffuse.kd == 1.0 && p.cd == Color::WHITE && p.is_diffuse(),
            0.0,
        ),
        BxdfKind::Specular(s) => match s.interface {
            Interface::Mirror { r } => reflect(
                r == Color::WHITE && s.phong.diffuse.kd == 0.0 && s.phong.is_diffuse(),
                0.0,
            ),
            // Transmission in radiance (`1/η²`): the furnace from inside does not apply;
            // `bsdf::book`'s tests weigh its power instead.
            Interface::Fixed { .. } | Interface::Fresnel { .. } => Expect {
                lossless: false,
                tolerance: 0.0,
                ior_of: |b, w| match b {
                    BxdfKind::Specular(SpecularBxdf {
                        interface: Interface::Fixed { ior, .. },
                        ..
                    }) if w.z < 0.0 => *ior,
                    BxdfKind::Specular(SpecularBxdf {
                        interface: Interface::Fresnel { ior, ior_out },
                        ..
                    }) => {
                        if w.z < 0.0 {
                            *ior
                        } else {
                            *ior_out
                        }
                    }
                    _ => 1.0,
                },
                radiance: true,
            },
        },
    }
}

/// A lobe under test, with a name for the messages.
struct Case {
    name: String,
    bxdf: BxdfKind,
    /// The `wo` to test from.
    wos: Vec<Vec3>,
}

fn dir(theta_deg: f64, phi_deg: f64) -> Vec3 {
    let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
    Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

fn ggx(ax: f64, ay: f64) -> TrowbridgeReitz {
    TrowbridgeReitz {
        alpha_x: ax,
        alpha_y: ay,
    }
}

/// Every lobe, with parameter sets from smooth to rough and anisotropic.
fn cases() -> Vec<Case> {
    let above = vec![
        dir(0.0, 0.0),
        dir(30.0, 20.0),
        dir(60.0, 200.0),
        dir(85.0, 110.0),
    ];
    let both = {
        let mut w = above.clone();
        w.extend([dir(150.0, 40.0), dir(120.0, 300.0)]);
        w
    };
    let perfect = ComplexIor {
        eta: Color::BLACK,
        k: Color::BLACK,
    };
    let au = ComplexIor::named("Au").unwrap();
    let mut out = vec![];
    let mut add = |name: String, bxdf: BxdfKind, wos: &Vec<Vec3>| {
        out.push(Case {
            name,
            bxdf,
            wos: wos.clone(),
        })
    };
    add(
        "lambertian R=1".into(),
        BxdfKind::Lambertian(LambertianBxdf { r: Color::WHITE }),
        &above,
    );
    add(
        "lambertian R=(.5,.3,.8)".into(),
        BxdfKind::Lambertian(LambertianBxdf {
            r: Color::new(0.5, 0.3, 0.8),
        }),
        &above,
    );
    for (n, ior) in [("perfect", perfect), ("Au", au)] {
        add(
            format!("conductor {n}"),
            BxdfKind::Conductor(ConductorBxdf {
                ior,
                specular_reflectance: Color::WHITE,
            }),
            &above,
        );
    }
    for (ax, ay, ior, n) in [
        (0.05, 0.05, perfect, "perfect"),
        (0.2, 0.2, perfect, "perfect"),
        (0.5, 0.5, perfect, "perfect"),
        (0.8, 0.8, perfect, "perfect"),
        (0.1, 0.6, perfect, "perfect"),
        (0.6, 0.15, au, "Au"),
        (0.3, 0.3, au, "Au"),
    ] {
        add(
            format!("roughconductor {n} α=({ax},{ay})"),
            BxdfKind::RoughConductor(RoughConductorBxdf {
                distribution: ggx(ax, ay),
                ior,
                specular_reflectance: Color::WHITE,
            }),
            &above,
        );
    }
    for (ax, ay, eta, mode) in [
        (0.05, 0.05, 1.5, TransportMode::Importance),
        (0.2, 0.2, 1.5, TransportMode::Importance),
        (0.5, 0.5, 1.5, TransportMode::Importance),
        (0.8, 0.8, 1.5, TransportMode::Importance),
        (0.1, 0.4, 1.5, TransportMode::Importance),
        (0.3, 0.3, 0.7, TransportMode::Importance),
        (0.3, 0.3, 1.5, TransportMode::Radiance),
        (0.15, 0.5, 1.33, TransportMode::Radiance),
    ] {
        add(
            format!("roughdielectric η={eta} α=({ax},{ay}) {mode:?}"),
            BxdfKind::RoughDielectric(RoughDielectricBxdf {
                distribution: ggx(ax, ay),
                eta,
                specular_reflectance: Color::WHITE,
                specular_transmittance: Color::WHITE,
                mode,
            }),
            &both,
        );
    }
    for (rho, sr, eta, nonlinear) in [
        (Color::WHITE, Color::WHITE, 1.5, false),
        (Color::WHITE, Color::WHITE, 1.49, true),
        (Color::new(0.2, 0.5, 0.8), Color::splat(0.5), 1.9, true),
        (Color::new(0.7, 0.1, 0.1), Color::WHITE, 1.3, false),
        // Beyond η = 2, where `Fdr(1/η)` comes from reciprocity.
        (Color::WHITE, Color::WHITE, 2.419, false),
        (Color::WHITE, Color::WHITE, 6.0, true),
    ] {
        add(
            format!("plastic ρ={rho:?} sr={sr:?} η={eta} nonlinear={nonlinear}"),
            BxdfKind::Plastic(PlasticBxdf {
                diffuse_reflectance: rho,
                specular_reflectance: sr,
                eta,
                nonlinear,
            }),
            &above,
        );
    }
    // The book's materials (RTFGU ch. 15, 24–28) as `bsdf::book` builds them.
    let phong = |kd: f64, cd: Color, ks: f64, exp: f64, reflection: GlossyLobe| PhongBxdf {
        cd,
        diffuse: crate::material::brdf::Lambertian { kd },
        lobes: [
            GlossyLobe {
                cs: Color::new(1.0, 0.8, 0.5),
                lobe: crate::material::brdf::GlossySpecular { ks, exp },
            },
            reflection,
        ],
    };
    let tint = Color::new(0.9, 0.6, 0.3);
    let none = GlossyLobe::NONE;
    for (name, b) in [
        ("phong white kd=1", phong(1.0, Color::WHITE, 0.0, 1.0, none)),
        ("phong kd=.5 ks=.4 e=20", phong(0.5, tint, 0.4, 20.0, none)),
        ("phong kd=.3 ks=.2 e=1", phong(0.3, tint, 0.2, 1.0, none)),
        (
            "glossy_reflector kr=.6 e=8",
            phong(
                0.2,
                tint,
                0.1,
                30.0,
                GlossyLobe::normalised(0.6, Color::new(1.0, 0.9, 0.8), 8.0),
            ),
        ),
        (
            "glossy_reflector kr=1 e=200",
            phong(
                0.0,
                tint,
                0.0,
                1.0,
                GlossyLobe::normalised(1.0, Color::WHITE, 200.0),
            ),
        ),
    ] {
        add(name.into(), BxdfKind::Phong(b), &above);
    }
    let dull = phong(0.1, tint, 0.2, 12.0, none);
    let black = phong(0.0, Color::BLACK, 0.0, 1.0, none);
    for (name, phong, interface, wos) in [
        (
            "reflective white",
            black,
            Interface::Mirror { r: Color::WHITE },
            &above,
        ),
        (
            "reflective with highlights",
            dull,
            Interface::Mirror {
                r: Color::new(0.5, 0.6, 0.7),
            },
            &above,
        ),
        (
            "transparent kr=.1 kt=.5 η=1.5",
            dull,
            Interface::Fixed {
                r: Color::WHITE * 0.1,
                kt: 0.5,
                ior: 1.5,
            },
            &both,
        ),
        (
            "dielectric η=1.5",
            dull,
            Interface::Fresnel {
                ior: 1.5,
                ior_out: 1.0,
            },
            &both,
        ),
        (
            "dielectric η=1.33/1.5, no highlights",
            black,
            Interface::Fresnel {
                ior: 1.33,
                ior_out: 1.5,
            },
            &both,
        ),
    ] {
        add(
            name.into(),
            BxdfKind::Specular(SpecularBxdf { phong, interface }),
            wos,
        );
    }
    out
}

/// Mean and standard error of a sample.
fn mean_se(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (v / n).sqrt())
}

/// The samples of `b` from `wo`: `(sample or None)` for `n` random `(uc, u)`.
fn draw(b: &BxdfKind, wo: Vec3, n: usize, seed: u64) -> Vec<Option<BsdfSample>> {
    let mut rng = Pcg32::new(seed, 11);
    (0..n)
        .map(|_| {
            let uc = rng.next_f64();
            let u = [rng.next_f64(), rng.next_f64()];
            b.sample(wo, uc, u)
        })
        .collect()
}

/// White furnace: the albedo `∫ f |cos θi| dω` estimated by the lobe's own sampling
/// (`f |cos| / pdf`, delta lobes included) is 1 for lossless lobes and at most 1 for
/// all (each channel), within 5 standard errors (and the lobe's stated tolerance:
/// plastic's fitted `Fdr` puts its albedo 0.1 % above 1 at η = 1.5) (a false alarm has probability below
/// 10⁻⁶ per estimate); and the non-delta part agrees with an independent estimate by
/// uniform sphere sampling, `4π f |cos θi|`, within 5 combined standard errors.
#[test]
fn white_furnace() {
    let n = 100_000;
    for case in cases() {
        let e = expect(&case.bxdf);
        if e.radiance {
            continue;
        }
        for (i, &wo) in case.wos.iter().enumerate() {
            let samples = draw(&case.bxdf, wo, n, 1 + i as u64);
            for ch in 0..3 {
                let pick = |c: Color| c.to_array()[ch];
                let all: Vec<f64> = samples
                    .iter()
                    .map(|s| s.map_or(0.0, |s| pick(s.weight(s.wi.z))))
                    .collect();
                let (albedo, se) = mean_se(&all);
                assert!(
                    albedo <= 1.0 + 5.0 * se + e.tolerance + 1e-12,
                    "{} wo={wo:?} ch {ch}: albedo {albedo} ± {se} > 1",
                    case.name
                );
                if e.lossless {
                    assert!(
                        (albedo - 1.0).abs() <= 5.0 * se + e.tolerance + 1e-12,
                        "{} wo={wo:?} ch {ch}: lossless albedo {albedo} ± {se}",
                        case.name
                    );
                }
                if case.bxdf.flags().has_non_specular() {
                    let smooth: Vec<f64> = samples
                        .iter()
                        .map(|s| match s {
                            Some(s) if !s.flags.is_specular() => pick(s.weight(s.wi.z)),
                            _ => 0.0,
                        })
                        .collect();
                    let (a, sa) = mean_se(&smooth);
                    let mut rng = Pcg32::new(100 + i as u64, 3);
                    let uniform: Vec<f64> = (0..n)
                        .map(|_| {
                            let wi = uniform_sphere([rng.next_f64(), rng.next_f64()]);
                            4.0 * PI * pick(case.bxdf.eval(wo, wi)) * wi.z.abs()
                        })
                        .collect();
                    let (b, sb) = mean_se(&uniform);
                    assert!(
                        (a - b).abs() <= 5.0 * (sa * sa + sb * sb).sqrt() + 1e-12,
                        "{} wo={wo:?} ch {ch}: sampled {a} ± {sa}, uniform {b} ± {sb}",
                        case.name
                    );
                }
            }
        }
    }
}

/// The energy loss of single scattering, analytically: GGX with α = 1 has `D = 1/π`,
/// so a perfect rough conductor seen at normal incidence has albedo
/// `∫ G1(wi)/(4π) dω = ∫₀¹ c/(1 + c) dc = 1 − ln 2` (`G1 = 2c/(1 + c)`). 400 000
/// samples; 5 standard errors.
#[test]
fn rough_conductor_loses_the_energy_of_multiple_scattering() {
    let b = BxdfKind::RoughConductor(RoughConductorBxdf {
        distribution: ggx(1.0, 1.0),
        ior: ComplexIor {
            eta: Color::BLACK,
            k: Color::BLACK,
        },
        specular_reflectance: Color::WHITE,
    });
    let w: Vec<f64> = draw(&b, Vec3::Z, 400_000, 21)
        .iter()
        .map(|s| s.map_or(0.0, |s| s.weight(s.wi.z).r))
        .collect();
    let (albedo, se) = mean_se(&w);
    let want = 1.0 - 2f64.ln();
    assert!(
        (albedo - want).abs() < 5.0 * se,
        "{albedo} ± {se} vs {want}"
    );
}

/// The lossless lobes reach 1 exactly where they can: Lambertian with R = 1 and the
/// perfect conductor give weight 1 to every sample.
#[test]
fn lossless_lobes_weigh_every_sample_one() {
    for case in cases() {
        if !expect(&case.bxdf).lossless || expect(&case.bxdf).tolerance > 0.0 {
            continue;
        }
        for &wo in &case.wos {
            for s in draw(&case.bxdf, wo, 1000, 5).into_iter().flatten() {
                let w = s.weight(s.wi.z);
                for c in w.to_array() {
                    assert!((c - 1.0).abs() < 1e-12, "{}: weight {w:?}", case.name);
                }
            }
        }
    }
}

/// A sample's `f` and `pdf` are what `eval` and `pdf` give for its direction (non-delta
/// samples), its direction is unit, its flags are among the lobe's, and reflection and
/// transmission samples are on the sides they claim.
#[test]
fn samples_agree_with_eval_and_pdf() {
    for case in cases() {
        for &wo in &case.wos {
            for s in draw(&case.bxdf, wo, 20_000, 9).into_iter().flatten() {
                assert!((s.wi.length() - 1.0).abs() < 1e-9, "{}", case.name);
                assert!(case.bxdf.flags().contains(s.flags), "{}", case.name);
                assert!(s.pdf > 0.0 && s.pdf.is_finite(), "{}", case.name);
                let same_side = s.wi.z * wo.z > 0.0;
                assert_eq!(
                    same_side,
                    s.flags.contains(BsdfFlags::REFLECTION),
                    "{}",
                    case.name
                );
                if s.flags.is_specular() {
                    continue;
                }
                let f = case.bxdf.eval(wo, s.wi);
                let pdf = case.bxdf.pdf(wo, s.wi);
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-7 * a.abs().max(b.abs());
                assert!(close(pdf, s.pdf), "{}: pdf {pdf} vs {}", case.name, s.pdf);
                for (a, b) in f.to_array().into_iter().zip(s.f.to_array()) {
                    assert!(close(a, b), "{}: f {f:?} vs {:?}", case.name, s.f);
                }
            }
        }
    }
}

/// Reciprocity (Veach's thesis §5.3): `f(wo, wi) = f(wi, wo)` for reflection; for
/// transmission the generalised form `f(wo, wi)/η(wo)² = f(wi, wo)/η(wi)²` in radiance
/// mode, `f(wo, wi)/η(wi)² = f(wi, wo)/η(wo)²` in importance mode (η the absolute
/// index of a direction's side). Relative tolerance 10⁻⁶ on 20 000 random pairs (the
/// generalised half vector of transmission carries a few ulps of rounding into the
/// far tail of `D`; a wrong η² factor would be off by 50 % and more).
#[test]
fn reciprocity() {
    let mut rng = Pcg32::new(2024, 5);
    for case in cases() {
        let e = expect(&case.bxdf);
        let mut nonzero = 0;
        for _ in 0..20_000 {
            let a = uniform_sphere([rng.next_f64(), rng.next_f64()]);
            let b = uniform_sphere([rng.next_f64(), rng.next_f64()]);
            let (ea, eb) = ((e.ior_of)(&case.bxdf, a), (e.ior_of)(&case.bxdf, b));
            let (sa, sb) = if e.radiance {
                (1.0 / (ea * ea), 1.0 / (eb * eb))
            } else {
                (1.0 / (eb * eb), 1.0 / (ea * ea))
            };
            let fab = case.bxdf.eval(a, b) * sa;
            let fba = case.bxdf.eval(b, a) * sb;
            for (x, y) in fab.to_array().into_iter().zip(fba.to_array()) {
                assert!(
                    (x - y).abs() <= 1e-6 * x.abs().max(y.abs()),
                    "{}: f({a:?}, {b:?}) = {x}, reversed {y}",
                    case.name
                );
                nonzero += usize::from(x > 0.0);
            }
        }
        // The test saw the lobe: non-delta lobes are non-zero somewhere.
        assert_eq!(
            nonzero > 0,
            case.bxdf.flags().has_non_specular(),
            "{}",
            case.name
        );
    }
}

/// `∫ pdf dω` over the sphere, by 400 000 uniform directions, equals the probability
/// that `sample` returns a non-delta direction (estimated from 100 000 samples): 1 for
/// Lambertian, less for microfacet lobes whose reflected direction may fall below the
/// horizon, and `1 − P(delta)` for plastic. Tolerance: 5 combined standard errors.
#[test]
fn pdf_integrates_to_the_non_delta_sample_probability() {
    for case in cases() {
        if !case.bxdf.flags().has_non_specular() {
            continue;
        }
        for (i, &wo) in case.wos.iter().enumerate() {
            let mut rng = Pcg32::new(77 + i as u64, 8);
            let xs: Vec<f64> = (0..400_000)
                .map(|_| {
                    let wi = uniform_sphere([rng.next_f64(), rng.next_f64()]);
                    4.0 * PI * case.bxdf.pdf(wo, wi)
                })
                .collect();
            let (integral, se) = mean_se(&xs);
            let hits: Vec<f64> = draw(&case.bxdf, wo, 100_000, 3 + i as u64)
                .iter()
                .map(|s| f64::from(u8::from(matches!(s, Some(s) if !s.flags.is_specular()))))
                .collect();
            let (p, sp) = mean_se(&hits);
            assert!(
                (integral - p).abs() <= 5.0 * (se * se + sp * sp).sqrt() + 1e-12,
                "{} wo={wo:?}: ∫pdf = {integral} ± {se}, P(non-delta) = {p} ± {sp}",
                case.name
            );
            if matches!(case.bxdf, BxdfKind::Lambertian(_)) {
                assert!((integral - 1.0).abs() < 5.0 * se, "{}", case.name);
            }
        }
    }
}

/// The lobes against Mitsuba 3 itself: `f` (its `eval` divided by `|cos θi|`) and `pdf`
/// at fixed direction pairs, computed by Mitsuba 3.9.1 `scalar_rgb` (single precision,
/// so a relative tolerance of 2·10⁻⁴). Directions are `(θ, φ)` in degrees; Mitsuba's
/// `si.wi` is `wo` here.
#[test]
fn matches_mitsuba_values() {
    type Row = ((i32, i32), (i32, i32), [f64; 3], f64);
    const ROWS: &[Row] = &[
        // rc_au
        (
            (30, 20),
            (40, 190),
            [1.8828042899e+00, 1.5616503758e+00, 6.3914861524e-01],
            1.5155414343e+00,
        ),
        (
            (60, 200),
            (10, 0),
            [2.1066971162e-01, 1.7473557496e-01, 7.1501640753e-02],
            2.1487659216e-01,
        ),
        (
            (0, 0),
            (75, 100),
            [2.1858180449e-02, 1.8129621695e-02, 7.4537157140e-03],
            6.3198972493e-03,
        ),
        (
            (30, 20),
            (150, 210),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (150, 40),
            (160, 250),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (120, 300),
            (20, 80),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        // rc_cu
        (
            (30, 20),
            (40, 190),
            [4.0176922659e-01, 2.6160524803e-01, 2.1611005157e-01],
            3.3717307448e-01,
        ),
        (
            (60, 200),
            (10, 0),
            [2.1930541732e-01, 1.4279618302e-01, 1.1795771044e-01],
            2.2745709121e-01,
        ),
        (
            (0, 0),
            (75, 100),
            [1.6829553987e-01, 1.0960114514e-01, 9.0633097942e-02],
            7.1376681328e-02,
        ),
        (
            (30, 20),
            (150, 210),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (150, 40),
            (160, 250),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (120, 300),
            (20, 80),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        // rd_15
        (
            (30, 20),
            (40, 190),
            [4.5200200740e-02, 4.5200200740e-02, 4.5200200740e-02],
            3.5165470093e-02,
        ),
        (
            (60, 200),
            (10, 0),
            [8.8492235262e-03, 8.8492235262e-03, 8.8492235262e-03],
            8.7208757177e-03,
        ),
        (
            (0, 0),
            (75, 100),
            [5.3601357193e-03, 5.3601357193e-03, 5.3601357193e-03],
            1.7349491827e-03,
        ),
        (
            (30, 20),
            (150, 210),
            [1.0919395144e+00, 1.0919395144e+00, 1.0919395144e+00],
            2.1435468197e+00,
        ),
        (
            (150, 40),
            (160, 250),
            [3.2345052326e-02, 3.2345052326e-02, 3.2345052326e-02],
            3.0484735966e-02,
        ),
        (
            (120, 300),
            (20, 80),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        // rd_133
        (
            (30, 20),
            (40, 190),
            [2.1309012032e-02, 2.1309012032e-02, 2.1309012032e-02],
            1.6399858519e-02,
        ),
        (
            (60, 200),
            (10, 0),
            [9.6268625334e-04, 9.6268625334e-04, 9.6268625334e-04],
            9.4822648680e-04,
        ),
        (
            (0, 0),
            (75, 100),
            [7.4674690732e-03, 7.4674690732e-03, 7.4674690732e-03],
            2.6871266309e-03,
        ),
        (
            (30, 20),
            (150, 210),
            [1.3451233955e+00, 1.3451233955e+00, 1.3451233955e+00],
            2.0703320503e+00,
        ),
        (
            (150, 40),
            (160, 250),
            [9.4450527734e-03, 9.4450527734e-03, 9.4450527734e-03],
            8.9175496250e-03,
        ),
        (
            (120, 300),
            (20, 80),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        // pl_1
        (
            (30, 20),
            (40, 190),
            [6.0370803588e-02, 1.5092700168e-01, 2.4148321435e-01],
            2.0026940107e-01,
        ),
        (
            (60, 200),
            (10, 0),
            [5.7445778692e-02, 1.4361443917e-01, 2.2978311477e-01],
            2.3254288733e-01,
        ),
        (
            (0, 0),
            (75, 100),
            [4.7117726711e-02, 1.1779431678e-01, 1.8847090684e-01],
            6.7919909954e-02,
        ),
        (
            (30, 20),
            (150, 210),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (150, 40),
            (160, 250),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (120, 300),
            (20, 80),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        // pl_2
        (
            (30, 20),
            (40, 190),
            [1.5700981437e-01, 1.3984639653e-02, 1.3984639653e-02],
            2.1398541331e-01,
        ),
        (
            (60, 200),
            (10, 0),
            [1.5015714436e-01, 1.3374281724e-02, 1.3374281724e-02],
            2.3758029938e-01,
        ),
        (
            (0, 0),
            (75, 100),
            [1.2323519372e-01, 1.0976383393e-02, 1.0976383393e-02],
            7.2643510997e-02,
        ),
        (
            (30, 20),
            (150, 210),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (150, 40),
            (160, 250),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (120, 300),
            (20, 80),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        // c_cr
        (
            (30, 20),
            (40, 190),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (60, 200),
            (10, 0),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (0, 0),
            (75, 100),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (30, 20),
            (150, 210),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (150, 40),
            (160, 250),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
        (
            (120, 300),
            (20, 80),
            [0.0000000000e+00, 0.0000000000e+00, 0.0000000000e+00],
            0.0000000000e+00,
        ),
    ];
    let au = ComplexIor::named("Au").unwrap();
    let cu = ComplexIor::named("Cu").unwrap();
    let cr = ComplexIor::named("Cr").unwrap();
    let rd = |eta, ax, ay| {
        BxdfKind::RoughDielectric(RoughDielectricBxdf {
            distribution: ggx(ax, ay),
            eta,
            specular_reflectance: Color::WHITE,
            specular_transmittance: Color::WHITE,
            mode: TransportMode::Radiance,
        })
    };
    let pl = |rho: Color, eta, nonlinear| {
        BxdfKind::Plastic(PlasticBxdf {
            diffuse_reflectance: rho,
            specular_reflectance: Color::WHITE,
            eta,
            nonlinear,
        })
    };
    let lobes = [
        BxdfKind::RoughConductor(RoughConductorBxdf {
            distribution: ggx(0.3, 0.15),
            ior: au,
            specular_reflectance: Color::WHITE,
        }),
        BxdfKind::RoughConductor(RoughConductorBxdf {
            distribution: ggx(0.5, 0.5),
            ior: cu,
            specular_reflectance: Color::WHITE,
        }),
        rd(1.5, 0.3, 0.3),
        rd(1.33, 0.15, 0.4),
        pl(Color::new(0.2, 0.5, 0.8), 1.9 / 1.000277, false),
        pl(Color::new(0.7, 0.1, 0.1), 1.49 / 1.000277, true),
        BxdfKind::Conductor(ConductorBxdf {
            ior: cr,
            specular_reflectance: Color::WHITE,
        }),
    ];
    let close = |a: f64, b: f64| (a - b).abs() <= 2e-4 * a.abs().max(b.abs()) + 1e-12;
    for (i, row) in ROWS.iter().enumerate() {
        let b = &lobes[i / 6];
        let deg = |(t, p): (i32, i32)| dir(f64::from(t), f64::from(p));
        let (wo, wi) = (deg(row.0), deg(row.1));
        let f = b.eval(wo, wi).to_array();
        let pdf = b.pdf(wo, wi);
        for c in 0..3 {
            assert!(
                close(f[c], row.2[c]),
                "row {i}: f {f:?} vs Mitsuba {:?}",
                row.2
            );
        }
        assert!(close(pdf, row.3), "row {i}: pdf {pdf} vs Mitsuba {}", row.3);
    }
    // The smooth conductor's sampled weight at 50°: Mitsuba gives F per channel.
    let s = lobes[6].sample(dir(50.0, 0.0), 0.5, [0.5; 2]).unwrap();
    let w = s.weight(s.wi.z).to_array();
    for (a, b) in w
        .iter()
        .zip([0.673314094543457, 0.6366705894470215, 0.6769015789031982])
    {
        assert!(close(*a, b), "conductor weight {w:?}");
    }
}

// ---------------------------------------------------------------------------------
// χ² test, after Mitsuba 3's `mitsuba.chi2.ChiSquareTest` (src/python/python/chi2.py):
// histogram the sampled directions over a (cos θ, φ) grid, integrate the pdf over each
// cell for the expected counts, pool the cells expected to hold fewer than 5 samples,
// and reject when the p-value of the χ² statistic is below a significance level
// corrected for the number of tests (Šidák).

/// The regularised upper incomplete gamma function `Q(a, x) = Γ(a, x)/Γ(a)`, the
/// survival function of the χ² distribution with `2a` degrees of freedom at `2x`:
/// its series for `x < a + 1`, else Lentz's continued fraction (Press et al.,
/// *Numerical Recipes*, 3rd ed., §6.2, `gser` and `gcf`).
fn gamma_q(a: f64, x: f64) -> f64 {
    assert!(a > 0.0 && x >= 0.0);
    if x == 0.0 {
        return 1.0;
    }
    let ln_pre = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        let (mut ap, mut sum, mut del) = (a, 1.0 / a, 1.0 / a);
        for _ in 0..10_000 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        1.0 - sum * ln_pre.exp()
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        ln_pre.exp() * h
    }
}

/// `ln Γ(x)` for `x > 0`, Lanczos' approximation with g = 7, n = 9 (relative error
/// about 10⁻¹⁵; the coefficients of Godfrey, as in Numerical Recipes §6.1).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[test]
fn incomplete_gamma_matches_known_values() {
    // Γ(n) = (n − 1)!.
    assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
    assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-13);
    // Q(1, x) = e^{−x}; Q(1/2, x) = erfc(√x): erfc(1) = 0.157299207050285.
    for x in [0.1, 1.0, 3.0, 20.0] {
        assert!((gamma_q(1.0, x) - (-x).exp()).abs() < 1e-13, "{x}");
    }
    assert!((gamma_q(0.5, 1.0) - 0.157_299_207_050_285_1).abs() < 1e-13);
    // χ² with 10 degrees of freedom: P(X > 18.307) = 0.05 (tables).
    assert!((gamma_q(5.0, 18.307 / 2.0) - 0.05).abs() < 1e-4);
}

/// The histogram grid: `Z` bands of cos θ over [−1, 1] (so z = 0, where one-sided
/// lobes stop, is a band edge) by `P` bands of φ.
const Z: usize = 20;
const P: usize = 40;

fn cell_of(w: Vec3) -> usize {
    let z = ((w.z + 1.0) * 0.5 * Z as f64)
        .floor()
        .clamp(0.0, Z as f64 - 1.0) as usize;
    let phi = w.y.atan2(w.x);
    let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
    let p = (phi / (2.0 * PI) * P as f64)
        .floor()
        .clamp(0.0, P as f64 - 1.0) as usize;
    z * P + p
}

/// The pdf at `(z, φ)`: `dω = dz dφ`, so this is the density in the grid's coordinates.
fn pdf_at(b: &BxdfKind, wo: Vec3, z: f64, phi: f64) -> f64 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    b.pdf(wo, Vec3::new(r * phi.cos(), r * phi.sin(), z))
}

/// Gauss–Legendre with 3 nodes per axis on a rectangle.
fn gauss3(f: &impl Fn(f64, f64) -> f64, z0: f64, z1: f64, p0: f64, p1: f64) -> f64 {
    const X: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
    const W: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
    let (zc, zh, pc, ph) = (
        0.5 * (z0 + z1),
        0.5 * (z1 - z0),
        0.5 * (p0 + p1),
        0.5 * (p1 - p0),
    );
    let mut s = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            s += W[i] * W[j] * f(zc + zh * X[i], pc + ph * X[j]);
        }
    }
    s * zh * ph
}

/// The integral over a rectangle, refined by quadrants where the rule and its four
/// quadrants disagree by more than `tol` (which each level divides among the quadrants).
fn adaptive(f: &impl Fn(f64, f64) -> f64, r: [f64; 4], whole: f64, tol: f64, depth: u32) -> f64 {
    let [z0, z1, p0, p1] = r;
    let (zm, pm) = (0.5 * (z0 + z1), 0.5 * (p0 + p1));
    let quads = [
        [z0, zm, p0, pm],
        [z0, zm, pm, p1],
        [zm, z1, p0, pm],
        [zm, z1, pm, p1],
    ];
    let parts = quads.map(|q| gauss3(f, q[0], q[1], q[2], q[3]));
    let sum: f64 = parts.iter().sum();
    if depth == 0 || (sum - whole).abs() <= tol {
        return sum;
    }
    quads
        .iter()
        .zip(parts)
        .map(|(q, w)| adaptive(f, *q, w, 0.25 * tol, depth - 1))
        .sum()
}

/// The expected probability of each cell: the pdf integrated over it.
fn expected(b: &BxdfKind, wo: Vec3) -> Vec<f64> {
    let f = |z: f64, phi: f64| pdf_at(b, wo, z, phi);
    let mut out = vec![0.0; Z * P];
    for zi in 0..Z {
        for pi in 0..P {
            let z0 = -1.0 + 2.0 * zi as f64 / Z as f64;
            let z1 = -1.0 + 2.0 * (zi + 1) as f64 / Z as f64;
            let p0 = 2.0 * PI * pi as f64 / P as f64;
            let p1 = 2.0 * PI * (pi + 1) as f64 / P as f64;
            let whole = gauss3(&f, z0, z1, p0, p1);
            out[zi * P + pi] = adaptive(&f, [z0, z1, p0, p1], whole, 1e-8, 10);
        }
    }
    out
}

/// The χ² test of one lobe from one `wo`: the p-value, or an error when samples fall
/// where the pdf says none can.
fn chi2_p_value(b: &BxdfKind, wo: Vec3, n: usize, seed: u64) -> Result<f64, String> {
    let mut observed = vec![0.0; Z * P];
    for s in draw(b, wo, n, seed).into_iter().flatten() {
        if !s.flags.is_specular() {
            observed[cell_of(s.wi)] += 1.0;
        }
    }
    let expected: Vec<f64> = expected(b, wo).iter().map(|p| p * n as f64).collect();
    // Pool the cells expected to hold fewer than 5 samples into one (Mitsuba's
    // `chi2_test`, after the rule of thumb for the χ² approximation).
    let (mut chi2, mut dof) = (0.0, 0usize);
    let (mut pool_o, mut pool_e) = (0.0, 0.0);
    for (o, e) in observed.iter().zip(&expected) {
        if *e == 0.0 && *o > 0.0 {
            return Err(format!("{o} samples in a cell of expected count 0"));
        }
        if *e < 5.0 {
            pool_o += o;
            pool_e += e;
        } else {
            chi2 += (o - e) * (o - e) / e;
            dof += 1;
        }
    }
    if pool_e > 0.0 {
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        dof += 1;
    }
    if dof < 2 {
        return Err(format!("only {dof} cells to test"));
    }
    Ok(gamma_q((dof - 1) as f64 / 2.0, chi2 / 2.0))
}

/// `sample` draws its non-delta directions with the density `pdf` says: a χ² test per
/// lobe and `wo`, 200 000 samples each, at significance 1 % for the whole suite (Šidák:
/// each test at `1 − 0.99^(1/n)`).
#[test]
fn chi2_sample_matches_pdf() {
    let cases = cases();
    let runs: Vec<(&Case, Vec3)> = cases
        .iter()
        .filter(|c| c.bxdf.flags().has_non_specular())
        .flat_map(|c| c.wos.iter().map(move |&wo| (c, wo)))
        .collect();
    let alpha = 1.0 - 0.99f64.powf(1.0 / runs.len() as f64);
    let mut failures = vec![];
    for (i, (case, wo)) in runs.iter().enumerate() {
        match chi2_p_value(&case.bxdf, *wo, 200_000, 1000 + i as u64) {
            Ok(p) if p >= alpha => {}
            Ok(p) => failures.push(format!("{} wo={wo:?}: p = {p:e} < {alpha:e}", case.name)),
            Err(e) => failures.push(format!("{} wo={wo:?}: {e}", case.name)),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The χ² test can fail: a lobe whose `pdf` is not its sampling density (Lambertian
/// sampled cosine-weighted but claiming a uniform hemisphere) is rejected.
#[test]
fn chi2_rejects_a_wrong_pdf() {
    let b = BxdfKind::Lambertian(LambertianBxdf { r: Color::WHITE });
    let mut observed = vec![0.0; Z * P];
    let n = 200_000;
    for s in draw(&b, Vec3::Z, n, 4).into_iter().flatten() {
        observed[cell_of(s.wi)] += 1.0;
    }
    // Expected counts of the uniform hemisphere: cells above z = 0 equally.
    let (mut chi2, mut dof) = (0.0, 0usize);
    for (i, o) in observed.iter().enumerate() {
        if i / P >= Z / 2 {
            let e = n as f64 / (Z * P / 2) as f64;
            chi2 += (o - e) * (o - e) / e;
            dof += 1;
        }
    }
    assert!(gamma_q((dof - 1) as f64 / 2.0, chi2 / 2.0) < 1e-10);
}
