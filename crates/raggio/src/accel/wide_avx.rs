//! The eight-lane box test of [`super::wide`] in AVX2 registers, for CPUs that have
//! them (chosen at run time by [`super::MeshAccel`]).
//!
//! The arithmetic is lane for lane that of [`RayBox4::test`] — the same `f32`
//! subtractions, products, `max`/`min` with the same NaN rule (`maxps`/`minps` return
//! their second operand when either is NaN, as the scalar `if n > t { n } else { t }`
//! does), the same unfused `tf·W + S` and ordered `≤` — so it returns the same entry
//! distances and the same mask, bit for bit, and the conservativeness argument of
//! [`super::wide`] carries over unchanged. It only does one 256-bit operation where the
//! SSE2 path does two 128-bit ones.
//!
//! Every function here is a safe `#[target_feature]` function: the intrinsics it uses
//! take no pointers (rows are gathered with `_mm256_setr_ps`, which LLVM turns into one
//! unaligned load), so the only `unsafe` is the call into the AVX2 traversal after
//! `is_x86_feature_detected!` has said yes.

use super::wide::{Node8, RayBox4, SLACK, WIDEN};
use std::arch::x86_64::{
    __m256, _mm256_add_ps, _mm256_castps_si256, _mm256_cmp_ps, _mm256_extract_epi32, _mm256_max_ps,
    _mm256_min_ps, _mm256_movemask_ps, _mm256_mul_ps, _mm256_set1_ps, _mm256_setr_ps,
    _mm256_sub_ps, _CMP_LE_OQ,
};

/// A [`RayBox4`] with its per-axis values broadcast to all eight lanes.
#[derive(Clone, Copy, Debug)]
pub struct RayBox8 {
    /// Per axis whether the near plane is the upper row.
    neg: [bool; 3],
    /// The origin rounded for the near planes, per axis.
    o_near: [__m256; 3],
    /// The origin rounded for the far planes, per axis.
    o_far: [__m256; 3],
    /// `1/d` in `f32`, per axis.
    inv: [__m256; 3],
    /// `t_min` rounded down.
    t_min: __m256,
}

/// One row of eight lanes (LLVM folds this into one `vmovups`).
#[target_feature(enable = "avx2")]
#[inline]
fn row(r: &[f32; 8]) -> __m256 {
    _mm256_setr_ps(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7])
}

impl RayBox8 {
    /// Broadcasts `rb` (which must be on the `f32` fast path: `rb.is_fast()`).
    #[target_feature(enable = "avx2")]
    #[inline]
    pub fn new(rb: &RayBox4) -> RayBox8 {
        let (neg, o_near, o_far, inv, t_min) = rb.parts();
        RayBox8 {
            neg,
            o_near: o_near.map(|x| _mm256_set1_ps(x)),
            o_far: o_far.map(|x| _mm256_set1_ps(x)),
            inv: inv.map(|x| _mm256_set1_ps(x)),
            t_min: _mm256_set1_ps(t_min),
        }
    }

    /// [`RayBox4::test`] of the eight children of `node` against `[t_min, t_max32]`:
    /// the entry distances and the mask of the children hit.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub fn test(&self, node: &Node8, t_max32: f32) -> ([f32; 8], u32) {
        let b = &node.bounds;
        let mut tn = self.t_min;
        let mut tf = _mm256_set1_ps(t_max32);
        for a in 0..3 {
            let (lo, hi) = (&b[2 * a], &b[2 * a + 1]);
            let (near, far) = if self.neg[a] { (hi, lo) } else { (lo, hi) };
            let n = _mm256_mul_ps(_mm256_sub_ps(row(near), self.o_near[a]), self.inv[a]);
            let f = _mm256_mul_ps(_mm256_sub_ps(row(far), self.o_far[a]), self.inv[a]);
            // max(n, tn) is `n > tn ? n : tn`: a NaN `n` leaves `tn`, as in `test4`.
            tn = _mm256_max_ps(n, tn);
            tf = _mm256_min_ps(f, tf);
        }
        let far = _mm256_add_ps(
            _mm256_mul_ps(tf, _mm256_set1_ps(WIDEN)),
            _mm256_set1_ps(SLACK),
        );
        let mask = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(tn, far)) as u32;
        (lanes(tn), mask)
    }
}

/// The eight lanes of `v` as an array.
#[target_feature(enable = "avx2")]
#[inline]
fn lanes(v: __m256) -> [f32; 8] {
    let i = _mm256_castps_si256(v);
    let bits = [
        _mm256_extract_epi32::<0>(i),
        _mm256_extract_epi32::<1>(i),
        _mm256_extract_epi32::<2>(i),
        _mm256_extract_epi32::<3>(i),
        _mm256_extract_epi32::<4>(i),
        _mm256_extract_epi32::<5>(i),
        _mm256_extract_epi32::<6>(i),
        _mm256_extract_epi32::<7>(i),
    ];
    bits.map(|b| f32::from_bits(b as u32))
}
