//! Lattice noise: a smooth, deterministic, pseudo-random function of space built from
//! values or gradients at the integer lattice points (RTFGU ch. 31; Perlin, "Improving
//! Noise", SIGGRAPH 2002).

use crate::math::Point3;

/// The lattice permutation, a fixed shuffle of 0…255 made at compile time by a
/// Fisher–Yates shuffle driven by a 64-bit LCG (Knuth's MMIX constants), so that the
/// noise is the same on every run and platform.
const PERM: [u8; 256] = permutation(0x9e37_79b9_7f4a_7c15);

const fn permutation(seed: u64) -> [u8; 256] {
    let mut p = [0u8; 256];
    let mut i = 0;
    while i < 256 {
        p[i] = i as u8;
        i += 1;
    }
    let mut state = seed;
    let mut i = 255;
    while i > 0 {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        // The high bits of an LCG are the random ones.
        let j = ((state >> 33) % (i as u64 + 1)) as usize;
        let t = p[i];
        p[i] = p[j];
        p[j] = t;
        i -= 1;
    }
    p
}

/// The pseudo-random byte of lattice point `(i, j, k)` (only the low 8 bits of each
/// index matter, so the noise repeats every 256 units).
#[inline]
fn hash(i: i64, j: i64, k: i64) -> u8 {
    let h = PERM[(i & 255) as usize];
    let h = PERM[(i64::from(h).wrapping_add(j) & 255) as usize];
    PERM[(i64::from(h).wrapping_add(k) & 255) as usize]
}

/// Perlin's quintic fade `6t⁵ − 15t⁴ + 10t³`: 0 and 1 at the ends with zero first and
/// second derivatives, so the noise is C² across cell faces (Perlin 2002).
#[inline]
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline]
fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

/// The gradient chosen by `h` dotted with the offset `(x, y, z)` from its lattice point:
/// one of the 12 directions to the edge midpoints of a cube, `(±1, ±1, 0)` and
/// permutations, the first four repeated to make 16 (Perlin 2002), so every gradient is
/// picked equally often by the low four bits of the hash.
#[inline]
fn gradient(h: u8, x: f64, y: f64, z: f64) -> f64 {
    match h & 15 {
        0 | 12 => x + y,
        1 | 13 => -x + y,
        2 => x - y,
        3 => -x - y,
        4 => x + z,
        5 => -x + z,
        6 => x - z,
        7 => -x - z,
        8 => y + z,
        9 | 14 => -y + z,
        10 => y - z,
        _ => -y - z,
    }
}

/// The kinds of lattice noise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticeNoise {
    /// Gradient noise: zero at every lattice point, pseudo-random slopes there. Its
    /// values lie in `[−2, 2]` (each corner term is bounded by `|x| + |y| ≤ 2` and the
    /// weights are a convex combination), in practice within about `±1`.
    Perlin,
    /// Value noise: pseudo-random values in `[−1, 1]` at the lattice points, blended by
    /// the fade curve (RTFGU §31.3's lattice noise with smooth interpolation).
    Value,
}

impl LatticeNoise {
    /// The noise at `p`.
    #[inline]
    pub fn eval(self, p: Point3) -> f64 {
        let (fx, fy, fz) = (p.x.floor(), p.y.floor(), p.z.floor());
        // `as` saturates, so no coordinate can overflow the index arithmetic.
        let (i, j, k) = (fx as i64, fy as i64, fz as i64);
        let (x, y, z) = (p.x - fx, p.y - fy, p.z - fz);
        let (u, v, w) = (fade(x), fade(y), fade(z));
        let corner = |di: i64, dj: i64, dk: i64| -> f64 {
            let h = hash(i.wrapping_add(di), j.wrapping_add(dj), k.wrapping_add(dk));
            match self {
                LatticeNoise::Perlin => gradient(h, x - di as f64, y - dj as f64, z - dk as f64),
                LatticeNoise::Value => f64::from(h) * (2.0 / 255.0) - 1.0,
            }
        };
        let x00 = lerp(u, corner(0, 0, 0), corner(1, 0, 0));
        let x10 = lerp(u, corner(0, 1, 0), corner(1, 1, 0));
        let x01 = lerp(u, corner(0, 0, 1), corner(1, 0, 1));
        let x11 = lerp(u, corner(0, 1, 1), corner(1, 1, 1));
        lerp(w, lerp(v, x00, x10), lerp(v, x01, x11))
    }

    /// A bound on `|eval(p)|` for every `p`.
    pub fn bound(self) -> f64 {
        match self {
            LatticeNoise::Perlin => 2.0,
            LatticeNoise::Value => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::sampling::Pcg32;

    fn points(n: usize) -> impl Iterator<Item = Vec3> {
        let mut rng = Pcg32::new(7, 3);
        (0..n).map(move |_| {
            Vec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 40.0 - Vec3::splat(20.0)
        })
    }

    #[test]
    fn the_table_is_a_permutation() {
        let mut seen = [false; 256];
        for &v in &PERM {
            assert!(!seen[v as usize]);
            seen[v as usize] = true;
        }
        // And not the identity.
        assert!(
            PERM.iter()
                .enumerate()
                .filter(|(i, &v)| *i == v as usize)
                .count()
                < 16
        );
    }

    #[test]
    fn gradient_noise_is_zero_at_lattice_points() {
        for (i, j, k) in [
            (0, 0, 0),
            (1, 2, 3),
            (-5, 7, -1),
            (255, 256, -256),
            (1000, -3, 9),
        ] {
            let p = Vec3::new(f64::from(i), f64::from(j), f64::from(k));
            assert_eq!(LatticeNoise::Perlin.eval(p), 0.0, "{p:?}");
        }
    }

    #[test]
    fn value_noise_takes_the_lattice_value_at_lattice_points() {
        for (i, j, k) in [(0i64, 0i64, 0i64), (3, -2, 9)] {
            let p = Vec3::new(i as f64, j as f64, k as f64);
            let expect = f64::from(hash(i, j, k)) * (2.0 / 255.0) - 1.0;
            assert_eq!(LatticeNoise::Value.eval(p), expect);
        }
    }

    #[test]
    fn deterministic_bounded_and_not_constant() {
        for noise in [LatticeNoise::Perlin, LatticeNoise::Value] {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for p in points(20_000) {
                let n = noise.eval(p);
                assert_eq!(n, noise.eval(p));
                assert!(n.abs() <= noise.bound(), "{noise:?} {p:?} {n}");
                lo = lo.min(n);
                hi = hi.max(n);
            }
            // It varies over most of its range, and gradient noise stays near ±1.
            assert!(lo < -0.5 && hi > 0.5, "{noise:?}: [{lo}, {hi}]");
            if noise == LatticeNoise::Perlin {
                assert!(lo > -1.1 && hi < 1.1, "[{lo}, {hi}]");
            }
        }
    }

    #[test]
    fn continuous_including_across_cell_faces() {
        // A Lipschitz bound: along x, the fade weights' derivatives sum to at most
        // 2·max fade' = 2·15/8 = 3.75 in absolute value and multiply corner terms of at
        // most 2 (gradient) or 1 (value); the gradients add at most 1. So
        // |∂n/∂x| ≤ 8.5, and a step δ changes n by at most 8.5‖δ‖₁. Points straddling
        // cell faces would expose a wrong neighbour hash as a jump.
        let d = 1e-7;
        for noise in [LatticeNoise::Perlin, LatticeNoise::Value] {
            for p in points(2_000) {
                for q in [
                    p,
                    Vec3::new(p.x.round(), p.y, p.z),
                    Vec3::new(p.x.round(), p.y.round(), p.z.round()),
                ] {
                    for step in [
                        Vec3::new(d, 0.0, 0.0),
                        Vec3::new(0.0, -d, 0.0),
                        Vec3::new(d, d, d),
                    ] {
                        let a = noise.eval(q - step * 0.5);
                        let b = noise.eval(q + step * 0.5);
                        let l1 = step.x.abs() + step.y.abs() + step.z.abs();
                        assert!(
                            (a - b).abs() <= 8.5 * l1 + 1e-12,
                            "{noise:?} {q:?}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn non_finite_points_do_not_panic() {
        for noise in [LatticeNoise::Perlin, LatticeNoise::Value] {
            noise.eval(Vec3::new(f64::NAN, f64::INFINITY, -1e300));
        }
    }
}
