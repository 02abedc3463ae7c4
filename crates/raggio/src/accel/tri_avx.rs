//! The watertight triangle test of [`crate::mesh::watertight`] on four triangles at
//! once, in AVX2 registers, for the leaf groups of [`super::MeshAccel`].
//!
//! A leaf group holds up to four triangles over up to eight distinct vertices, stored
//! as three rows of `f32` (all x, all y, all z) and, per corner, one byte per triangle
//! naming its vertex. One `vpermps` per row and corner gathers the four triangles'
//! corners from a row, `vcvtps2pd` widens them exactly, and the projection into the
//! ray's frame, the edge functions and the sign test run on four `f64` lanes.
//!
//! # Why the results are bit for bit those of the scalar test
//!
//! Every lane does the operations of [`RayTri::project`] and
//! [`RayTri::intersect_projected`], in the same order and with the same roundings:
//! `(p − o)` per axis, `x − sx·z`, `y − sy·z`, `p·q − r·s` (packed `vsubpd`/`vmulpd`
//! round exactly like their scalar forms, and Rust never fuses a multiply and an add
//! on its own). The comparisons are the ordered ones of the scalar code (`==`, `<`,
//! `>` are false on NaN). A vertex is still transformed the same way for every
//! triangle that uses it, so watertightness is kept. The rare cases the vector code
//! does not do itself go to the scalar code: a group with an edge function of zero
//! (the exact TwoProduct fallback) is redone by the caller with the scalar test, and
//! the distance of a triangle that passes the sign test is computed by
//! [`RayTri::solve`], the scalar test's own tail.
//!
//! Like [`super::wide_avx`], every function here is a safe `#[target_feature]` function
//! whose intrinsics take no pointers.

use crate::mesh::RayTri;
use std::arch::x86_64::{
    __m256, __m256d, __m256i, _mm256_castpd_si256, _mm256_castps256_ps128, _mm256_castsi256_ps,
    _mm256_cmp_pd, _mm256_cvtepu8_epi32, _mm256_cvtps_pd, _mm256_extract_epi64, _mm256_movemask_pd,
    _mm256_mul_pd, _mm256_or_pd, _mm256_permutevar8x32_ps, _mm256_set1_pd, _mm256_setr_epi32,
    _mm256_setzero_pd, _mm256_sub_pd, _mm_cvtsi32_si128, _CMP_EQ_OQ,
};

/// The outcome of [`RayTri4::test`] on one group.
pub(crate) enum Quad {
    /// No triangle of the group passes the sign test.
    Miss,
    /// Some triangle has an edge function of exactly zero: the caller redoes the
    /// group with the scalar test (its exact fallback).
    Scalar,
    /// The triangles of `mask` (bit `k`: lane `k`) pass the sign test: their edge
    /// functions `[u, v, w]` and the vertices' unscaled `z`, per lane, for
    /// [`RayTri::solve`].
    Pass {
        /// The lanes that passed.
        mask: u32,
        /// `u`, `v`, `w` per lane.
        e: [[f64; 4]; 3],
        /// The `z` of corners 0, 1, 2 per lane.
        z: [[f64; 4]; 3],
    },
}

/// A [`RayTri`] with its origin, in the order of the ray's axes `kx, ky, kz`, and its
/// shears broadcast to four lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayTri4 {
    /// The origin's components on the axes `kx, ky, kz`.
    o: [__m256d; 3],
    /// The shears `sx`, `sy`.
    s: [__m256d; 2],
    /// `kx, ky, kz` (each 0–2).
    k: [usize; 3],
}

/// Eight words as the bits of eight `f32` lanes (LLVM folds this into one `vmovups`).
#[target_feature(enable = "avx2")]
#[inline]
fn row(r: &[u32; 8]) -> __m256 {
    let i = |j: usize| r[j] as i32;
    _mm256_castsi256_ps(_mm256_setr_epi32(
        i(0),
        i(1),
        i(2),
        i(3),
        i(4),
        i(5),
        i(6),
        i(7),
    ))
}

/// The four bytes of `w` as the indices of a permutation (lanes 4–7 are 0; `vpermps`
/// reads only the low three bits of each).
#[target_feature(enable = "avx2")]
#[inline]
fn indices(w: u32) -> __m256i {
    _mm256_cvtepu8_epi32(_mm_cvtsi32_si128(w as i32))
}

/// The four lanes of `v` as an array.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn lanes(v: __m256d) -> [f64; 4] {
    let i = _mm256_castpd_si256(v);
    [
        _mm256_extract_epi64::<0>(i),
        _mm256_extract_epi64::<1>(i),
        _mm256_extract_epi64::<2>(i),
        _mm256_extract_epi64::<3>(i),
    ]
    .map(|b| f64::from_bits(b as u64))
}

impl RayTri4 {
    /// Broadcasts `rt`.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn new(rt: &RayTri) -> RayTri4 {
        let o = rt.origin.to_array();
        let k = [rt.kx, rt.ky, rt.kz];
        RayTri4 {
            o: k.map(|a| _mm256_set1_pd(o[a])),
            s: [_mm256_set1_pd(rt.sx), _mm256_set1_pd(rt.sy)],
            k,
        }
    }

    /// The axes `kx, ky, kz`: the rows a group's corners are gathered from, in order.
    #[inline]
    pub(crate) fn axes(&self) -> [usize; 3] {
        self.k
    }

    /// A table's vertex rows on the axes `kx, ky, kz` (lanes beyond the table's
    /// vertices are never used), in registers for [`RayTri4::test`].
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn rows(&self, rows: [&[u32; 8]; 3]) -> [__m256; 3] {
        rows.map(|r| row(r))
    }

    /// Tests the quad of triangles of `valid` (bit `k`: lane `k`) whose corners are
    /// `corners` (word `j`: the low three bits of byte `k` name the vertex of corner `j`
    /// of triangle `k`) over the vertex rows `r`.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn test(&self, r: &[__m256; 3], corners: [u32; 3], valid: u32) -> Quad {
        // Corner `j` of the four triangles in the ray's frame: RayTri::project per lane.
        let corner = |j: usize| {
            let idx = indices(corners[j]);
            let get = |a: usize| {
                let p =
                    _mm256_cvtps_pd(_mm256_castps256_ps128(_mm256_permutevar8x32_ps(r[a], idx)));
                _mm256_sub_pd(p, self.o[a])
            };
            let z = get(2);
            let x = _mm256_sub_pd(get(0), _mm256_mul_pd(self.s[0], z));
            let y = _mm256_sub_pd(get(1), _mm256_mul_pd(self.s[1], z));
            (x, y, z)
        };
        let (a, b, c) = (corner(0), corner(1), corner(2));
        // edge(p, q) = p.x·q.y − p.y·q.x; u = edge(c, b), v = edge(a, c), w = edge(b, a).
        let edge = |p: (__m256d, __m256d, __m256d), q: (__m256d, __m256d, __m256d)| {
            _mm256_sub_pd(_mm256_mul_pd(p.0, q.1), _mm256_mul_pd(p.1, q.0))
        };
        let (u, v, w) = (edge(c, b), edge(a, c), edge(b, a));
        let zero = _mm256_setzero_pd();
        let eq = |e| _mm256_cmp_pd::<_CMP_EQ_OQ>(e, zero);
        let zeros = _mm256_or_pd(_mm256_or_pd(eq(u), eq(v)), eq(w));
        if _mm256_movemask_pd(zeros) as u32 & valid != 0 {
            return Quad::Scalar;
        }
        // The scalar sign test `(u < 0 | v < 0 | w < 0) & (u > 0 | v > 0 | w > 0)`, on
        // the sign bits: no valid lane has a zero now, and none is NaN on the fast
        // path (|x|, |y| < 2¹³⁰ and |sx|, |sy| ≤ 1, so no product overflows), so each
        // value is < 0 exactly when its sign bit is set, and the signs are mixed
        // exactly when they are not all equal. (A NaN from a non-finite vertex would
        // only decide whether `solve` rejects the lane instead: its `t` is NaN.)
        let sign = |e| _mm256_movemask_pd(e) as u32;
        let (su, sv, sw) = (sign(u), sign(v), sign(w));
        let out = (su ^ sv) | (su ^ sw);
        let mask = valid & !out;
        if mask == 0 {
            return Quad::Miss;
        }
        Quad::Pass {
            mask,
            e: [lanes(u), lanes(v), lanes(w)],
            z: [lanes(a.2), lanes(b.2), lanes(c.2)],
        }
    }
}
