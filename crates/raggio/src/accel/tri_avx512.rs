//! The four-lane triangle test of [`super::tri_avx`] on eight lanes, in AVX-512
//! registers: the two quads of a leaf table's eight triangles at once, for CPUs that
//! have AVX-512 F, DQ, BW and VL (chosen at run time by [`super::MeshAccel`]).
//!
//! A quad's corner word holds one vertex byte per triangle; the words of two quads,
//! side by side, are the eight indices of one `vpermps`, which gathers the eight
//! triangles' corners from a vertex row (still eight `f32` lanes: a table has at most
//! eight vertices), and `vcvtps2pd` widens them exactly into one `zmm` register.
//!
//! # Why the results are bit for bit those of the scalar test
//!
//! Each lane does the operations of [`super::tri_avx::RayTri4::test`], which are those
//! of [`RayTri::project`] and [`RayTri::intersect_projected`], in the same order: packed
//! 512-bit `vsubpd`/`vmulpd` round per lane exactly like their scalar and 256-bit
//! forms (round to nearest under the default MXCSR; no embedded rounding is used, and
//! Rust never contracts a multiply and an add into an FMA). The zero check is the
//! same ordered `==` (now into a mask register), the sign test the same one on sign
//! bits (`vpmovq2m` is `vmovmskpd` on eight lanes), so a lane passes, falls back to the
//! scalar code, or misses exactly when the four-lane test says so. Watertightness
//! (Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection", *JCGT* 2013;
//! pbrt-v4 §6.5.3) is kept because a vertex is still transformed the same way for
//! every triangle that uses it.
//!
//! Like [`super::tri_avx`], every function here is a safe `#[target_feature]` function
//! whose intrinsics take no pointers.

use super::tri_avx::RayTri4;
use crate::mesh::RayTri;
use std::arch::x86_64::{
    __m256, __m512d, _mm256_cvtepu8_epi32, _mm256_permutevar8x32_ps, _mm512_castpd_si512,
    _mm512_cmp_pd_mask, _mm512_cvtps_pd, _mm512_cvtsd_f64, _mm512_movepi64_mask, _mm512_mul_pd,
    _mm512_permutexvar_pd, _mm512_set1_epi64, _mm512_set1_pd, _mm512_setzero_pd, _mm512_sub_pd,
    _mm_cvtsi64_si128, _CMP_EQ_OQ,
};

/// The outcome of [`RayTri8::test`] on two quads (lane `k`: triangle `k` of the pair).
pub(crate) enum Oct {
    /// No triangle passes the sign test.
    Miss,
    /// Some valid lane has an edge function of exactly zero: the caller redoes the
    /// table with the scalar test (its exact fallback), as for [`super::tri_avx::Quad::Scalar`].
    Scalar,
    /// The triangles of `mask` pass the sign test; their edge functions `u, v, w` and
    /// the corners' unscaled `z` stay in registers until [`Oct::lane`] reads them.
    Pass {
        /// The lanes that passed.
        mask: u32,
        /// `u`, `v`, `w`.
        e: [__m512d; 3],
        /// The `z` of corners 0, 1, 2.
        z: [__m512d; 3],
    },
}

/// Lane `k` of each of `v` (one permutation each: a passing lane is rare enough that
/// storing all eight lanes of six registers would cost more).
#[target_feature(enable = "avx512f")]
#[inline]
pub(crate) fn lane(v: &[__m512d; 3], k: usize) -> [f64; 3] {
    let idx = _mm512_set1_epi64(k as i64);
    v.map(|r| _mm512_cvtsd_f64(_mm512_permutexvar_pd(idx, r)))
}

/// A [`RayTri4`]'s values broadcast to eight lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayTri8 {
    /// The origin's components on the axes `kx, ky, kz`.
    o: [__m512d; 3],
    /// The shears `sx`, `sy`.
    s: [__m512d; 2],
}

impl RayTri8 {
    /// Broadcasts `rt` (whose axes are those of `r4`, [`RayTri4::axes`]).
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn new(rt: &RayTri, r4: &RayTri4) -> RayTri8 {
        let o = rt.origin.to_array();
        RayTri8 {
            o: r4.axes().map(|a| _mm512_set1_pd(o[a])),
            s: [_mm512_set1_pd(rt.sx), _mm512_set1_pd(rt.sy)],
        }
    }

    /// Tests the eight triangles of two quads, of `valid` (bit `k`: lane `k`), whose
    /// corners are `lo` (lanes 0–3) and `hi` (lanes 4–7) — word `j`: the low three bits
    /// of byte `k` name the vertex of corner `j` of triangle `k` — over the vertex rows
    /// `r` ([`RayTri4::rows`]). Lanes outside `valid` may hold any indices.
    #[target_feature(enable = "avx512f,avx512dq,avx512vl,avx512bw,avx2")]
    #[inline]
    pub(crate) fn test(&self, r: &[__m256; 3], lo: [u32; 3], hi: [u32; 3], valid: u32) -> Oct {
        // Corner `j` of the eight triangles in the ray's frame: RayTri::project per lane.
        let corner = |j: usize| {
            let w = (u64::from(hi[j]) << 32) | u64::from(lo[j]);
            let idx = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(w as i64));
            let get = |a: usize| {
                let p = _mm512_cvtps_pd(_mm256_permutevar8x32_ps(r[a], idx));
                _mm512_sub_pd(p, self.o[a])
            };
            let z = get(2);
            let x = _mm512_sub_pd(get(0), _mm512_mul_pd(self.s[0], z));
            let y = _mm512_sub_pd(get(1), _mm512_mul_pd(self.s[1], z));
            (x, y, z)
        };
        let (a, b, c) = (corner(0), corner(1), corner(2));
        // edge(p, q) = p.x·q.y − p.y·q.x; u = edge(c, b), v = edge(a, c), w = edge(b, a).
        let edge = |p: (__m512d, __m512d, __m512d), q: (__m512d, __m512d, __m512d)| {
            _mm512_sub_pd(_mm512_mul_pd(p.0, q.1), _mm512_mul_pd(p.1, q.0))
        };
        let (u, v, w) = (edge(c, b), edge(a, c), edge(b, a));
        let zero = _mm512_setzero_pd();
        let eq = |e| u32::from(_mm512_cmp_pd_mask::<_CMP_EQ_OQ>(e, zero));
        if (eq(u) | eq(v) | eq(w)) & valid != 0 {
            return Oct::Scalar;
        }
        // The sign test of `RayTri4::test` on sign bits (see there why that is the
        // scalar test's on these lanes).
        let sign = |e| u32::from(_mm512_movepi64_mask(_mm512_castpd_si512(e)));
        let (su, sv, sw) = (sign(u), sign(v), sign(w));
        let mask = valid & !((su ^ sv) | (su ^ sw));
        if mask == 0 {
            return Oct::Miss;
        }
        Oct::Pass {
            mask,
            e: [u, v, w],
            z: [a.2, b.2, c.2],
        }
    }
}
