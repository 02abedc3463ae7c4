//! The book's lobes: reciprocity, `sample` against `pdf` and `eval`, energy, and a χ²
//! test of the glossy lobe's sampling.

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

/// `f(wo, wi) = f(wi, wo)`: the book's lobes are symmetric (`r(wo)·wi = r(wi)·wo`).
#[test]
fn reflection_lobes_are_reciprocal() {
    let mut rng = Pcg32::new(1, 2);
    for (name, b) in all() {
        let mut nonzero = 0;
        for _ in 0..20_000 {
            let (wo, wi) = (random_dir(&mut rng), random_dir(&mut rng));
            let (a, c) = (b.eval(wo, wi), b.eval(wi, wo));
            assert!(close(a, c, 1e-12), "{name}: {wo:?} {wi:?}: {a:?} vs {c:?}");
            nonzero += usize::from(!a.is_black());
        }
        assert!(nonzero > 3000, "{name}: only {nonzero} non-zero values");
    }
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

/// The pdf over the sphere, by the midpoint rule in (cos θ, φ) (equal solid angles).
fn integrate_pdf(b: &BxdfKind, wo: Vec3, n: usize) -> f64 {
    let mut sum = 0.0;
    for i in 0..n {
        let z = -1.0 + (i as f64 + 0.5) * 2.0 / n as f64;
        let r = (1.0 - z * z).sqrt();
        for j in 0..2 * n {
            let phi = (j as f64 + 0.5) * PI / n as f64;
            sum += b.pdf(wo, Vec3::new(r * phi.cos(), r * phi.sin(), z));
        }
    }
    sum * (2.0 / n as f64) * (PI / n as f64)
}

/// The pdf integrates to the chance that `sample` returns a non-delta direction: 1 at
/// normal incidence for the Phong lobes (the glossy lobe about n stays above the
/// surface), less at grazing angles where glossy samples fall below it.
#[test]
fn pdf_integrates_to_the_chance_of_a_sample() {
    for (name, b) in all() {
        for theta in [0.0, 45.0, 75.0] {
            let wo = dir(theta);
            let integral = integrate_pdf(&b, wo, 400);
            let mut rng = Pcg32::new(11, 12);
            let n = 100_000;
            let hits = (0..n)
                .filter(|_| {
                    let (uc, u) = (rng.next_f64(), [rng.next_f64(), rng.next_f64()]);
                    b.sample(wo, uc, u).is_some_and(|s| !s.flags.is_specular())
                })
                .count();
            let p = hits as f64 / n as f64;
            let se = (p * (1.0 - p) / n as f64).sqrt();
            assert!(
                (integral - p).abs() < 4.0 * se + 2e-3,
                "{name} at {theta}°: ∫pdf = {integral}, P(sample) = {p} ± {se}"
            );
            if theta == 0.0 && matches!(b, BxdfKind::Phong(_)) {
                assert!((integral - 1.0).abs() < 2e-3, "{name}: {integral}");
            }
        }
    }
}

/// The upper tail quantile of χ² with `k` degrees of freedom at the normal quantile
/// `z` (Wilson and Hilferty, 1931), accurate to well under a percent for `k` ≥ 30.
fn chi2_quantile(k: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

/// Pearson's χ² of the glossy sampling against its pdf over a (cos θ, φ) grid of equal
/// solid angles, cells with fewer than 5 expected samples pooled (Mitsuba 3's
/// `mitsuba.chi2` in miniature). Rejected at significance 10⁻³ (z = 3.09); the seeds
/// are fixed, so the test is deterministic.
#[test]
fn glossy_sampling_passes_chi2() {
    let cases = [
        ("glossy lobe", phong(0.0, 1.0, 10.0), dir(40.0)),
        ("phong mix", phong(0.5, 0.4, 20.0), dir(60.0)),
        ("glossy reflector", glossy_reflector(), dir(20.0)),
    ];
    for (name, b, wo) in cases {
        let b = BxdfKind::Phong(b);
        let (nt, np, sub) = (20usize, 40usize, 8usize);
        let n = 400_000u32;
        let mut counts = vec![0u32; nt * np];
        let mut rng = Pcg32::new(21, 22);
        for _ in 0..n {
            let (uc, u) = (rng.next_f64(), [rng.next_f64(), rng.next_f64()]);
            if let Some(s) = b.sample(wo, uc, u) {
                let i = ((s.wi.z.clamp(0.0, 1.0) * nt as f64) as usize).min(nt - 1);
                let phi = s.wi.y.atan2(s.wi.x).rem_euclid(2.0 * PI);
                let j = ((phi / (2.0 * PI) * np as f64) as usize).min(np - 1);
                counts[i * np + j] += 1;
            }
        }
        // Expected counts: the pdf integrated over each cell by an 8×8 midpoint rule.
        let (dz, dphi) = (1.0 / nt as f64, 2.0 * PI / np as f64);
        let mut expected = vec![0.0; nt * np];
        for i in 0..nt {
            for j in 0..np {
                let mut s = 0.0;
                for a in 0..sub {
                    let z = (i as f64 + (a as f64 + 0.5) / sub as f64) * dz;
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    for c in 0..sub {
                        let phi = (j as f64 + (c as f64 + 0.5) / sub as f64) * dphi;
                        s += b.pdf(wo, Vec3::new(r * phi.cos(), r * phi.sin(), z));
                    }
                }
                expected[i * np + j] = s * dz * dphi / (sub * sub) as f64 * f64::from(n);
            }
        }
        let (mut chi2, mut dof) = (0.0, 0usize);
        let (mut pool_o, mut pool_e) = (0.0, 0.0);
        for (o, e) in counts.iter().zip(&expected) {
            if *e < 5.0 {
                pool_o += f64::from(*o);
                pool_e += e;
            } else {
                let d = f64::from(*o) - e;
                chi2 += d * d / e;
                dof += 1;
            }
        }
        if pool_e >= 5.0 {
            chi2 += (pool_o - pool_e).powi(2) / pool_e;
            dof += 1;
        }
        let limit = chi2_quantile((dof - 1) as f64, 3.09);
        assert!(dof > 50, "{name}: {dof} cells");
        assert!(
            chi2 < limit,
            "{name}: χ² = {chi2} over {dof} cells, limit {limit}"
        );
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
