//! The book's lobes where they are the book's: `sample` against `pdf`, `eval` and the
//! delta lobes' weights, energy in the power measure of transmission, and the delta
//! lobes' formulas. Reciprocity, the pdf's integral and the χ² test of sampling are
//! the shared harness's, over every lobe (`bsdf/validate.rs`).

use super::*;
use crate::bsdf::BxdfKind;
use crate::sampling::Pcg32;

fn phong(kd: f64, ks: f64, exp: f64) -> PhongBxdf {
    PhongBxdf {
        cd: Color::new(0.9, 0.6, 0.3),
        diffuse: Lambertian { kd },
        lobes: [
            GlossyLobe {
                cs: Color::new(1.0, 0.8, 0.5),
                lobe: GlossySpecular { ks, exp },
            },
            GlossyLobe::NONE,
        ],
    }
}

/// A glossy reflector's BSDF: diffuse, a highlight and the normalised reflection lobe.
fn glossy_reflector() -> PhongBxdf {
    let mut b = phong(0.2, 0.1, 30.0);
    b.lobes[1] = GlossyLobe::normalised(0.6, Color::new(1.0, 0.9, 0.8), 8.0);
    b
}

fn specular(interface: Interface) -> SpecularBxdf {
    SpecularBxdf {
        phong: phong(0.1, 0.2, 12.0),
        interface,
    }
}

/// Every book lobe with the parameters the tests use.
fn all() -> Vec<(&'static str, BxdfKind)> {
    vec![
        ("phong", BxdfKind::Phong(phong(0.5, 0.4, 20.0))),
        ("phong, low exponent", BxdfKind::Phong(phong(0.3, 0.2, 1.0))),
        ("glossy_reflector", BxdfKind::Phong(glossy_reflector())),
        (
            "reflective",
            BxdfKind::Specular(specular(Interface::Mirror {
                r: Color::new(0.5, 0.6, 0.7),
            })),
        ),
        (
            "transparent",
            BxdfKind::Specular(specular(Interface::Fixed {
                r: Color::WHITE * 0.1,
                kt: 0.5,
                ior: 1.5,
            })),
        ),
        (
            "dielectric",
            BxdfKind::Specular(specular(Interface::Fresnel {
                ior: 1.5,
                ior_out: 1.0,
            })),
        ),
    ]
}

fn random_dir(rng: &mut Pcg32) -> Vec3 {
    crate::sampling::mapping::uniform_sphere([rng.next_f64(), rng.next_f64()])
}

fn close(a: Color, b: Color, rel: f64) -> bool {
    let d = (a.r - b.r)
        .abs()
        .max((a.g - b.g).abs())
        .max((a.b - b.b).abs());
    d <= rel * a.max_channel().abs().max(b.max_channel().abs()).max(1e-300)
}

/// A non-delta sample's pdf is `pdf(wo, wi)` and its `f` is `eval(wo, wi)`; a delta
/// sample's direction has no density and the weights of the delta lobes are the
/// book's (`deltas`).
#[test]
fn samples_agree_with_pdf_and_eval() {
    let mut rng = Pcg32::new(3, 4);
    for (name, b) in all() {
        let (mut glossy, mut delta) = (0, 0);
        for _ in 0..20_000 {
            let wo = random_dir(&mut rng);
            let (uc, u) = (rng.next_f64(), [rng.next_f64(), rng.next_f64()]);
            let Some(s) = b.sample(wo, uc, u) else {
                continue;
            };
            assert!((s.wi.length() - 1.0).abs() < 1e-12, "{name}");
            if s.flags.is_specular() {
                delta += 1;
                let BxdfKind::Specular(sb) = b else {
                    panic!("{name}: a delta sample")
                };
                let (m, t) = sb.deltas(wo);
                let lobe = if s.flags.contains(BsdfFlags::TRANSMISSION) {
                    t
                } else {
                    m
                };
                let lobe = lobe.unwrap();
                assert_eq!(s.wi, lobe.wi, "{name}");
                assert!(close(s.f * s.wi.z.abs(), lobe.weight, 1e-12), "{name}");
                assert!(b.flags().is_specular(), "{name}");
            } else {
                glossy += 1;
                let pdf = b.pdf(wo, s.wi);
                assert!(
                    (s.pdf - pdf).abs() <= 1e-9 * pdf,
                    "{name}: sample pdf {} vs pdf {pdf}",
                    s.pdf
                );
                assert_eq!(s.f, b.eval(wo, s.wi), "{name}");
                assert!(b.flags().has_non_specular(), "{name}");
                // The pdf is of the side the Phong part is on.
                assert!(s.wi.z * wo.z > 0.0, "{name}");
            }
        }
        assert!(glossy > 1000, "{name}: {glossy} non-delta samples");
        if matches!(b, BxdfKind::Specular(_)) {
            assert!(delta > 1000, "{name}: {delta} delta samples");
        }
    }
}

/// The mean and standard error of `f · |cos θi| / pdf` (times `η²` when
/// `radiance_scale` is false, the energy measure for transmission) from `wo`.
fn albedo(b: &BxdfKind, wo: Vec3, n: u32, seed: u64, power: bool) -> (f64, f64) {
    let mut rng = Pcg32::new(seed, 9);
    let (mut sum, mut sum2) = (0.0, 0.0);
    for _ in 0..n {
        let (uc, u) = (rng.next_f64(), [rng.next_f64(), rng.next_f64()]);
        let x = b.sample(wo, uc, u).map_or(0.0, |s| {
            let w = s.weight(s.wi.z).average();
            if power {
                w * s.eta * s.eta
            } else {
                w
            }
        });
        sum += x;
        sum2 += x * x;
    }
    let m = sum / f64::from(n);
    (
        m,
        ((sum2 / f64::from(n) - m * m).max(0.0) / f64::from(n)).sqrt(),
    )
}

fn dir(theta_deg: f64) -> Vec3 {
    let t = theta_deg.to_radians();
    Vec3::new(t.sin(), 0.0, t.cos())
}

/// With parameters that conserve energy, the reflected (for transmission: the
/// transmitted power, `η²` times the radiance weight) is at most 1 from every side, to
/// four standard errors; the analytic albedos where they are known. Glass loses its
/// Phong part here: under total internal reflection the book's mirror reflects
/// everything, and the highlights come on top (RTFGU §27.4), so `transparent` and
/// `dielectric` with `kd` or `ks` above 0 are not energy-conserving.
#[test]
fn energy_is_at_most_one() {
    for (name, mut b) in all() {
        if let BxdfKind::Specular(s) = &mut b {
            if !matches!(s.interface, Interface::Mirror { .. }) {
                s.phong = glass_like().phong;
            }
        }
        for theta in [0.0, 30.0, 60.0, 85.0, 120.0, 170.0] {
            let (m, se) = albedo(&b, dir(theta), 50_000, 5, true);
            assert!(
                m <= 1.0 + 4.0 * se + 1e-12,
                "{name} at {theta}°: {m} ± {se}"
            );
        }
    }
    // Normal incidence: the Phong lobe about n lies whole in the hemisphere, so its
    // albedo is kd·cd + ks·cs·2π/(e + 2) exactly (∫ cos^e θ cos θ dω = 2π/(e + 2)).
    let b = BxdfKind::Phong(phong(0.5, 0.4, 20.0));
    let want = 0.5 * Color::new(0.9, 0.6, 0.3).average()
        + 0.4 * Color::new(1.0, 0.8, 0.5).average() * 2.0 * PI / 22.0;
    let (m, se) = albedo(&b, Vec3::Z, 200_000, 6, false);
    assert!(
        (m - want).abs() < 4.0 * se.max(1e-6),
        "{m} ± {se} vs {want}"
    );
    // The normalised lobe reflects exactly k·cs at normal incidence.
    let lobe = GlossyLobe::normalised(1.0, Color::WHITE, 8.0);
    let b = BxdfKind::Phong(PhongBxdf {
        cd: Color::BLACK,
        diffuse: Lambertian { kd: 0.0 },
        lobes: [GlossyLobe::NONE, lobe],
    });
    let (m, se) = albedo(&b, Vec3::Z, 200_000, 7, false);
    assert!((m - 1.0).abs() < 4.0 * se.max(1e-6), "{m} ± {se}");
    // A lossless dielectric with no Phong part: F + T = 1 in power, per sample (to
    // rounding: the standard error is that of `Σx²/n − m²`).
    let glass = BxdfKind::Specular(SpecularBxdf {
        phong: PhongBxdf {
            cd: Color::BLACK,
            diffuse: Lambertian { kd: 0.0 },
            lobes: [GlossyLobe::NONE; 2],
        },
        interface: Interface::Fresnel {
            ior: 1.5,
            ior_out: 1.0,
        },
    });
    for theta in [0.0, 40.0, 80.0, 100.0, 150.0] {
        let (m, se) = albedo(&glass, dir(theta), 10_000, 8, true);
        assert!((m - 1.0).abs() < 1e-12 && se < 1e-9, "{theta}°: {m} ± {se}");
    }
    // The mirror reflects kr·cr exactly.
    let mirror = BxdfKind::Specular(SpecularBxdf {
        interface: Interface::Mirror {
            r: Color::WHITE * 0.7,
        },
        ..glass_like()
    });
    let (m, _) = albedo(&mirror, dir(35.0), 1000, 9, false);
    assert!((m - 0.7).abs() < 1e-12, "{m}");
}

fn glass_like() -> SpecularBxdf {
    SpecularBxdf {
        phong: PhongBxdf {
            cd: Color::BLACK,
            diffuse: Lambertian { kd: 0.0 },
            lobes: [GlossyLobe::NONE; 2],
        },
        interface: Interface::Mirror { r: Color::BLACK },
    }
}

/// The delta lobes' weights against the book's formulas: the fixed `kt/η²` with the
/// mirror taking everything under total internal reflection (RTFGU §27.4), Fresnel's
/// 4 % at normal incidence on glass, and the world directions of `deltas_at` against
/// the world-space mirror and Snell directions.
#[test]
fn delta_lobes_have_the_books_weights_and_directions() {
    let fixed = Interface::Fixed {
        r: Color::WHITE * 0.1,
        kt: 0.8,
        ior: 1.5,
    };
    let (m, t) = fixed.deltas(Vec3::Z);
    assert_eq!(m.unwrap().weight, Color::WHITE * 0.1);
    let t = t.unwrap();
    assert_eq!((t.wi, t.eta), (-Vec3::Z, 1.5));
    assert!((t.weight.g - 0.8 / 2.25).abs() < 1e-15);
    // From inside at 60° to the normal: beyond the critical angle asin(1/1.5) ≈ 41.8°.
    let (m, t) = fixed.deltas(dir(120.0));
    assert_eq!((m.unwrap().weight, t), (Color::WHITE, None));
    // Leaving the glass at normal incidence the radiance gains η² = 2.25.
    let (_, t) = fixed.deltas(-Vec3::Z);
    assert!((t.unwrap().weight.r - 0.8 * 2.25).abs() < 1e-14);

    let glass = Interface::Fresnel {
        ior: 1.5,
        ior_out: 1.0,
    };
    let (m, t) = glass.deltas(Vec3::Z);
    assert!((m.unwrap().weight.r - 0.04).abs() < 1e-15);
    assert!((t.unwrap().weight.b - 0.96 / 2.25).abs() < 1e-15);

    let mut rng = Pcg32::new(31, 32);
    for _ in 0..1000 {
        let n = random_dir(&mut rng);
        let wo = random_dir(&mut rng);
        let (m, t) = glass.deltas_at(n, wo);
        let (nf, eta) = oriented(wo, n, 1.5, 1.0);
        assert!((m.unwrap().wi - reflect(wo, nf)).length() < 1e-14);
        match (t, refract(wo, nf, eta)) {
            (Some(t), Some(w)) => assert!((t.wi - w).length() < 1e-14),
            (None, None) => {}
            (t, w) => panic!("{t:?} vs {w:?}"),
        }
    }
}
