//! Stratification of a pixel's samples in every dimension of a path, as Mitsuba 3's
//! `stratified` sampler and pbrt-v4's `StratifiedSampler` (§8.5) do it: the `i`-th of
//! a pixel's `n` samples takes, in each dimension, the stratum `π_d(i)` of a random
//! permutation `π_d` of its own, jittered within it. Every sample is still uniform
//! (the permutations are random per pixel and dimension, independent of each other and
//! of the jitter), so estimates stay unbiased; but over the pixel the `n` values of a
//! dimension fill its `n` strata once each, which takes most of the variance out of
//! smooth integrands (a soft shadow, a diffuse bounce).
//!
//! A 2D dimension is an `m × m` grid when `n = m²`, else Latin hypercube (`n` strata
//! on each axis, permuted apart), as pbrt-v4's `PaddedSobolSampler` pads pairs.

use super::Pcg32;

/// The stratification of the samples of one pixel: which of `count` samples is being
/// drawn, and the dimension it draws next. With `count` at most 1 every draw is the
/// plain uniform number of the stream.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Strata {
    /// The pixel's number of samples.
    count: u32,
    /// The sample being drawn, in `0..count`.
    index: u32,
    /// The pixel's key, from which each dimension's permutation is hashed.
    key: u64,
    /// The next dimension.
    dim: u32,
    /// `m` when `count = m²` (2D dimensions are then `m × m` grids), else 0.
    side: u32,
}

/// The largest `f64` below 1, so that a jittered value stays in `[0, 1)`.
const ONE_MINUS_EPSILON: f64 = 1.0 - f64::EPSILON / 2.0;

impl Strata {
    /// The strata of a pixel of `count` samples whose stream is `rng`: the key is a
    /// hash of the stream's state, which is not advanced (the numbers drawn stay those
    /// of the unstratified stream, only their strata move).
    pub fn new(count: u32, rng: &Pcg32) -> Strata {
        Strata {
            count,
            index: 0,
            key: rng.fingerprint(),
            dim: 0,
            side: square_root(count),
        }
    }

    /// Starts sample `index` (modulo the count) at dimension 0.
    #[inline]
    pub fn start(&mut self, index: u32) {
        self.index = if self.count > 0 {
            index % self.count
        } else {
            0
        };
        self.dim = 0;
    }

    /// Moves to dimension `dim`: a path's vertex `k` starts its draws at a fixed
    /// dimension, so that the samples of a pixel stay aligned whatever the earlier
    /// vertices drew.
    #[inline]
    pub fn set_dimension(&mut self, dim: u32) {
        self.dim = dim;
    }

    /// The permutation key of the next dimension.
    #[inline]
    fn next_hash(&mut self) -> u64 {
        let h = mix64(self.key ^ u64::from(self.dim).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        self.dim = self.dim.wrapping_add(1);
        h
    }

    /// A uniform number in `[0, 1)` for the next dimension, from the jitter `j`.
    #[inline]
    pub fn sample_1d(&mut self, j: f64) -> f64 {
        if self.count <= 1 {
            return j;
        }
        let h = self.next_hash();
        let s = permutation_element(self.index, self.count, h as u32);
        ((f64::from(s) + j) / f64::from(self.count)).min(ONE_MINUS_EPSILON)
    }

    /// A uniform point of `[0, 1)²` for the next dimension, from the jitter `j`.
    #[inline]
    pub fn sample_2d(&mut self, j: [f64; 2]) -> [f64; 2] {
        if self.count <= 1 {
            return j;
        }
        let h = self.next_hash();
        let (n, m) = (self.count, self.side);
        let (sx, sy, strata) = if m > 0 {
            let s = permutation_element(self.index, n, h as u32);
            (s % m, s / m, m)
        } else {
            (
                permutation_element(self.index, n, h as u32),
                permutation_element(self.index, n, (h >> 32) as u32),
                n,
            )
        };
        let d = f64::from(strata);
        [
            ((f64::from(sx) + j[0]) / d).min(ONE_MINUS_EPSILON),
            ((f64::from(sy) + j[1]) / d).min(ONE_MINUS_EPSILON),
        ]
    }
}

/// `m` when `n = m²`, else 0.
fn square_root(n: u32) -> u32 {
    let m = (f64::from(n).sqrt().round()) as u32;
    if u64::from(m) * u64::from(m) == u64::from(n) {
        m
    } else {
        0
    }
}

/// The 64-bit finaliser of SplitMix64 (Steele, Lea and Flood 2014): a bijective mix in
/// which every input bit affects every output bit.
#[inline]
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Element `i` of a random permutation of `0..l` chosen by `p`, without storing it:
/// Kensler's hashed permutation ("Correlated Multi-Jittered Sampling", 2013), as
/// pbrt-v4's `PermutationElement`. The hash is a bijection on the smallest power of
/// two at least `l`; values outside `0..l` are hashed again (cycle walking), and the
/// result is rotated by `p`.
#[inline]
pub fn permutation_element(i: u32, l: u32, p: u32) -> u32 {
    debug_assert!(l > 0 && i < l);
    let mut w = l - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    let mut i = i;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    rotate(i, p, l)
}

/// `(i + p) mod l` for `i < l`: pbrt's `(i + p) % l`, which in 32 bits would wrap and
/// repeat elements. `i + p mod l < 2l` needs one subtraction after a 32-bit remainder
/// (a 64-bit one costs several times as many cycles, once per dimension of every
/// sample); the sum is taken in 64 bits, where it cannot wrap.
#[inline]
fn rotate(i: u32, p: u32, l: u32) -> u32 {
    let (r, l) = (u64::from(i) + u64::from(p % l), u64::from(l));
    (if r >= l { r - l } else { r }) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotation is `(i + p) mod l` in exact arithmetic, up to the largest sizes.
    #[test]
    fn rotate_is_the_sum_modulo_l() {
        for l in [1u32, 2, 3, 255, 256, 1000, 1 << 31, (1 << 31) + 1, u32::MAX] {
            for i in [0, 1, l / 2, l - 1].into_iter().filter(|&i| i < l) {
                for p in [0u32, 1, 0xdead_beef, u32::MAX, l - 1] {
                    let want = ((u64::from(i) + u64::from(p)) % u64::from(l)) as u32;
                    assert_eq!(rotate(i, p, l), want, "i {i} p {p} l {l}");
                }
            }
        }
    }

    /// The hashed permutation is one: every element once, for sizes around powers of
    /// two and keys of every kind.
    #[test]
    fn permutation_element_is_a_permutation() {
        for l in [1u32, 2, 3, 7, 16, 17, 100, 255, 256, 1000] {
            for p in [0u32, 1, 0xdead_beef, u32::MAX, 12345] {
                let mut seen = vec![false; l as usize];
                for i in 0..l {
                    let e = permutation_element(i, l, p);
                    assert!(e < l && !seen[e as usize], "l {l} p {p}: {e} twice");
                    seen[e as usize] = true;
                }
            }
        }
    }

    /// Over a pixel's samples each dimension fills its strata once each: a 1D dimension
    /// its `n` intervals, a 2D one its `m × m` cells (`n = m²`) or, otherwise, `n`
    /// intervals on each axis; dimensions are permuted apart; and with one sample the
    /// draws are the stream's own numbers.
    #[test]
    fn each_dimension_fills_its_strata_once() {
        for n in [16u32, 15, 256] {
            let rng = Pcg32::new(7, 3);
            let mut strata = Strata::new(n, &rng);
            let mut jit = Pcg32::new(1, 1);
            let m = (n as f64).sqrt().round() as u32;
            let (mut a, mut b, mut c) = (vec![0; n as usize], vec![0; n as usize], vec![]);
            for i in 0..n {
                strata.start(i);
                let x = strata.sample_1d(jit.next_f64());
                let y = strata.sample_1d(jit.next_f64());
                let p = strata.sample_2d([jit.next_f64(), jit.next_f64()]);
                a[(x * n as f64) as usize] += 1;
                b[(y * n as f64) as usize] += 1;
                c.push((x, y, p));
            }
            assert!(a.iter().chain(&b).all(|&k| k == 1), "n {n}: {a:?} {b:?}");
            // Two dimensions are not the same permutation.
            assert!(c
                .iter()
                .any(|(x, y, _)| (x * n as f64) as u32 != (y * n as f64) as u32));
            if m * m == n {
                let mut cells = vec![0; n as usize];
                for (_, _, p) in &c {
                    let (cx, cy) = ((p[0] * m as f64) as u32, (p[1] * m as f64) as u32);
                    cells[(cy * m + cx) as usize] += 1;
                }
                assert!(cells.iter().all(|&k| k == 1), "n {n}: {cells:?}");
            } else {
                for axis in 0..2 {
                    let mut rows = vec![0; n as usize];
                    for (_, _, p) in &c {
                        rows[(p[axis] * n as f64) as usize] += 1;
                    }
                    assert!(rows.iter().all(|&k| k == 1), "n {n} axis {axis}: {rows:?}");
                }
            }
        }
        let mut one = Strata::new(1, &Pcg32::new(7, 3));
        one.start(0);
        assert_eq!(one.sample_1d(0.25), 0.25);
        assert_eq!(one.sample_2d([0.5, 0.75]), [0.5, 0.75]);
    }

    /// Each draw is uniform: over many pixels (keys), the values of one sample index in
    /// one dimension spread evenly over 16 bins (χ² against 15 degrees of freedom below
    /// its 99.9 % quantile, 37.7).
    #[test]
    fn a_stratified_draw_is_uniform_over_pixels() {
        let n = 64u32;
        let trials = 32_000;
        let mut bins = [0f64; 16];
        let mut jit = Pcg32::new(5, 9);
        for k in 0..trials {
            let mut s = Strata::new(n, &Pcg32::new(k, 2));
            s.start(5);
            s.set_dimension(3);
            let x = s.sample_2d([jit.next_f64(), jit.next_f64()]);
            bins[(x[0] * 4.0) as usize * 4 + (x[1] * 4.0) as usize] += 1.0;
        }
        let e = trials as f64 / 16.0;
        let chi2: f64 = bins.iter().map(|o| (o - e) * (o - e) / e).sum();
        assert!(chi2 < 37.7, "χ² {chi2}: {bins:?}");
    }
}
