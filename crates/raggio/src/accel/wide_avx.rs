//! The eight-lane box test of [`super::wide`] in AVX2 registers, for CPUs that have
//! them (chosen at run time by [`super::MeshAccel`]).
//!
//! The arithmetic is lane for lane that of [`RayBox4::test`](super::wide::RayBox4::test) — the same `f32`
//! subtractions, products, `max`/`min` with the same NaN rule (`maxps`/`minps` return
//! their second operand when either is NaN, as the scalar `if n > t { n } else { t }`
//! does), the same unfused `tf·W + S` and ordered `≤` — so it returns the same entry
//! distances and the same mask, bit for bit, and the conservativeness argument of
//! [`super::wide`] carries over unchanged. It only does one 256-bit operation where the
//! SSE2 path does two 128-bit ones.
//!
//! Every function here is a safe `#[target_feature]` function: the intrinsics it uses
//! take no pointers (rows are gathered with `_mm256_setr_ps`, which LLVM turns into one
//! unaligned load), so the accelerator's only `unsafe` is the call into the AVX2
//! traversal after `is_x86_feature_detected!` has said yes.

use super::bvh::round_down;
#[cfg(test)]
use super::wide::RayBox4;
use super::wide::{Node8, SLACK, WIDEN};
use crate::mesh::RayTri;
use crate::ray::Ray;
use std::arch::x86_64::{
    __m128, __m128i, __m256, __m256d, _mm256_add_ps, _mm256_and_pd, _mm256_castpd_ps,
    _mm256_castpd_si256, _mm256_castps128_ps256, _mm256_castps_pd, _mm256_castps_si256,
    _mm256_castsi256_pd, _mm256_castsi256_si128, _mm256_cmp_pd, _mm256_cmp_ps, _mm256_cvtpd_ps,
    _mm256_cvtps_pd, _mm256_cvtsd_f64, _mm256_div_pd, _mm256_extract_epi32, _mm256_max_ps,
    _mm256_min_ps, _mm256_movemask_pd, _mm256_movemask_ps, _mm256_mul_ps, _mm256_or_pd,
    _mm256_permutevar8x32_epi32, _mm256_permutevar8x32_ps, _mm256_set1_epi32, _mm256_set1_epi64x,
    _mm256_set1_pd, _mm256_set1_ps, _mm256_setr_epi32, _mm256_setr_pd, _mm256_setr_ps,
    _mm256_setzero_pd, _mm256_sub_ps, _mm_add_epi32, _mm_and_si128, _mm_blendv_epi8,
    _mm_castps_si128, _mm_castsi128_ps, _mm_cvtsd_f64, _mm_div_pd, _mm_or_si128, _mm_set1_epi32,
    _mm_set1_pd, _mm_setr_pd, _mm_srai_epi32, _mm_sub_epi32, _mm_unpackhi_pd, _CMP_EQ_OQ,
    _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ,
};

/// A [`RayBox4`](super::wide::RayBox4) with its per-axis values broadcast to all eight lanes.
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

/// What [`setup`] makes of a ray (and [`prepare`], with `B` = [`RayParts`]).
// Large by design: it is returned by value into the inlined query, in registers.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Setup<B = RayBox8> {
    /// [`RayTri::new`] is `None` (a zero or non-finite direction, a non-finite origin):
    /// nothing is hit.
    Miss,
    /// The ray is off the `f32` fast path ([`RayBox4::is_fast`](super::wide::RayBox4::is_fast) is false).
    Slow,
    /// The triangle test's per-ray values and the box test's, broadcast.
    Fast(RayTri, B),
}

/// A [`RayBox8`] before its broadcasts: the per-axis values in lanes 0–2 (lane 3 is
/// unused), for the packets of `accel/mesh_accel/packet.rs`, which put one ray in
/// each lane instead.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayParts {
    /// Bit `a` set: the near plane of axis `a` is the upper row.
    pub negs: i32,
    /// The origin rounded for the near planes.
    pub o_near: __m128,
    /// The origin rounded for the far planes.
    pub o_far: __m128,
    /// `1/d` in `f32`.
    pub inv: __m128,
    /// `t_min` rounded down.
    pub t_min: f32,
}

impl RayParts {
    /// The per-axis values broadcast to eight lanes: [`setup`]'s [`RayBox8`].
    #[target_feature(enable = "avx2")]
    #[inline]
    fn broadcast(&self) -> RayBox8 {
        let lane =
            |v, a: i32| _mm256_permutevar8x32_ps(_mm256_castps128_ps256(v), _mm256_set1_epi32(a));
        let axes = |v| [lane(v, 0), lane(v, 1), lane(v, 2)];
        let n = self.negs;
        RayBox8 {
            neg: [n & 1 != 0, n & 2 != 0, n & 4 != 0],
            o_near: axes(self.o_near),
            o_far: axes(self.o_far),
            inv: axes(self.inv),
            t_min: _mm256_set1_ps(self.t_min),
        }
    }
}

/// [`prepare`] with the box test's values broadcast ([`RayBox8`]), for one ray's
/// traversal.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn setup(ray: &Ray, t_min: f64) -> Setup {
    match prepare(ray, t_min) {
        Setup::Miss => Setup::Miss,
        Setup::Slow => Setup::Slow,
        Setup::Fast(rt, parts) => Setup::Fast(rt, parts.broadcast()),
    }
}

/// `RayTri::new(ray)` and `RayBox8::new(&RayBox4::new(ray, t_min))` (before the
/// broadcasts: [`RayParts`]) at once, with the
/// same values bit for bit, computed on the three axes together: the five divisions
/// (`1/d` per axis, `d[kx]/d[kz]`, `d[ky]/d[kz]`) as two packed ones (`1/d[kz]`, the
/// triangle test's `sz`, is one of the three reciprocals, the same quotient), the
/// checks as packed comparisons and the outward rounding of the origin without
/// branches. Done separately, the two constructors and the broadcasts took about 300
/// instructions a ray, a sixth of a coherent ray's (callgrind).
///
/// # Why the values are those of the scalar constructors
///
/// Packed `vdivpd`, `vcvtpd2ps` (round to nearest, like `as f32`; Rust leaves MXCSR at
/// its default) and `vcvtps2pd` are the scalar operations per lane. `round_out(o)`
/// (`bvh.rs`) is `f = o as f32`, then one step of `f` towards `o` when `f64::from(f)`
/// is on the other side of it: `next_down(f)` when above, `next_up(f)` when below. On
/// the fast path `f` is finite (|o| ≤ 2¹⁰⁰), so a step is ±1 on the bit pattern: up is
/// +1 for a clear sign bit and −1 for a set one, down the reverse. The zeros follow the
/// same rule: `f` has `o`'s sign, so `+0` only ever steps up (to the least subnormal,
/// bits 1, as `next_up(0.0)`) and `−0` down (bits `0x8000_0001`, as `next_down(-0.0)`).
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn prepare(ray: &Ray, t_min: f64) -> Setup<RayParts> {
    let (o, d) = (ray.origin, ray.direction);
    let ov = _mm256_setr_pd(o.x, o.y, o.z, 0.0);
    let dv = _mm256_setr_pd(d.x, d.y, d.z, 1.0);
    let abs = |v: __m256d| _mm256_and_pd(v, _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX)));
    let le = |a, b| _mm256_cmp_pd::<_CMP_LE_OQ>(a, b);
    // `is_finite` per lane (NaN fails the ordered comparison).
    let finite = le(abs(ov), _mm256_set1_pd(f64::MAX));
    let finite = _mm256_and_pd(finite, le(abs(dv), _mm256_set1_pd(f64::MAX)));
    if _mm256_movemask_pd(finite) != 15 {
        return Setup::Miss;
    }
    // RayTri::new's axes, its exact branches.
    let (ax, ay, az) = (d.x.abs(), d.y.abs(), d.z.abs());
    let kz = if ax > ay {
        if ax > az {
            0
        } else {
            2
        }
    } else if ay > az {
        1
    } else {
        2
    };
    let dd = [d.x, d.y, d.z, d.z];
    let dz = dd[kz & 3];
    if dz == 0.0 {
        return Setup::Miss;
    }
    let (mut kx, mut ky) = ([1, 2, 0][kz], [2, 0, 1][kz]);
    if dz < 0.0 {
        std::mem::swap(&mut kx, &mut ky);
    }
    // 1/d per axis (lane 3: 1/1) and the two shears.
    let inv = _mm256_div_pd(_mm256_set1_pd(1.0), dv);
    let shear = _mm_div_pd(_mm_setr_pd(dd[kx & 3], dd[ky & 3]), _mm_set1_pd(dz));
    // Lane `kz` of `inv` (as the two 32-bit halves of a 64-bit lane) to lane 0.
    let k = 2 * kz as i32;
    let sz = _mm256_permutevar8x32_ps(
        _mm256_castpd_ps(inv),
        _mm256_setr_epi32(k, k + 1, 0, 0, 0, 0, 0, 0),
    );
    let rt = RayTri {
        origin: o,
        kz,
        kx,
        ky,
        sx: _mm_cvtsd_f64(shear),
        sy: _mm_cvtsd_f64(_mm_unpackhi_pd(shear, shear)),
        sz: _mm256_cvtsd_f64(_mm256_castps_pd(sz)),
    };
    // RayBox4::new's domain of the fast path.
    let ai = abs(inv);
    let in_range = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_GE_OQ>(ai, _mm256_set1_pd(7.9e-31)),
        le(ai, _mm256_set1_pd(1.2e30)),
    );
    let inv_ok = _mm256_or_pd(
        _mm256_cmp_pd::<_CMP_EQ_OQ>(ai, _mm256_set1_pd(f64::INFINITY)),
        in_range,
    );
    let ok = _mm256_and_pd(le(abs(ov), _mm256_set1_pd(1.3e30)), inv_ok);
    if _mm256_movemask_pd(ok) != 15 || !(t_min >= 0.0) {
        return Setup::Slow;
    }
    // round_out(o) per axis (see above), then near and far by the sign of 1/d.
    let f = _mm256_cvtpd_ps(ov);
    let back = _mm256_cvtps_pd(f);
    // 64-bit lane masks as 32-bit ones (the low half of each).
    let narrow = |m: __m256d| -> __m128i {
        let pick = _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0);
        _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(m), pick))
    };
    let above = narrow(_mm256_cmp_pd::<_CMP_GT_OQ>(back, ov));
    let below = narrow(_mm256_cmp_pd::<_CMP_LT_OQ>(back, ov));
    let fb = _mm_castps_si128(f);
    // +1 for a clear sign bit, −1 for a set one: the step up.
    let up = _mm_or_si128(_mm_srai_epi32::<31>(fb), _mm_set1_epi32(1));
    let lo = _mm_sub_epi32(fb, _mm_and_si128(above, up));
    let hi = _mm_add_epi32(fb, _mm_and_si128(below, up));
    let negm = _mm256_cmp_pd::<_CMP_LT_OQ>(inv, _mm256_setzero_pd());
    let neg32 = narrow(negm);
    let o_near = _mm_castsi128_ps(_mm_blendv_epi8(hi, lo, neg32));
    let o_far = _mm_castsi128_ps(_mm_blendv_epi8(lo, hi, neg32));
    Setup::Fast(
        rt,
        RayParts {
            negs: _mm256_movemask_pd(negm),
            o_near,
            o_far,
            inv: _mm256_cvtpd_ps(inv),
            t_min: round_down(t_min),
        },
    )
}

/// Panics unless `s` is what the scalar constructors make of `ray`: [`setup`]'s
/// check, run inside the AVX2 query on every ray of the crate's unit tests.
#[cfg(test)]
#[target_feature(enable = "avx2")]
pub(crate) fn check_setup(s: &Setup, ray: &Ray, t_min: f64) {
    let Some(want) = RayTri::new(ray) else {
        assert!(matches!(s, Setup::Miss), "{ray:?}: RayTri::new is None");
        return;
    };
    let rb = RayBox4::new(ray, t_min);
    match s {
        Setup::Miss => panic!("{ray:?}: a miss, but RayTri::new is Some"),
        Setup::Slow => assert!(!rb.is_fast(), "{ray:?}, t_min {t_min}: slow, but fast"),
        Setup::Fast(rt, r8) => {
            assert!(rb.is_fast(), "{ray:?}, t_min {t_min}: fast, but slow");
            let tri = |r: &RayTri| {
                let o = r.origin.to_array().map(f64::to_bits);
                let s = [r.sx, r.sy, r.sz].map(f64::to_bits);
                (o, [r.kx, r.ky, r.kz], s)
            };
            assert_eq!(tri(rt), tri(&want), "{ray:?}: RayTri");
            assert_eq!(
                r8.bits(),
                RayBox8::new(&rb).bits(),
                "{ray:?}, t_min {t_min}: RayBox8"
            );
        }
    }
}

/// [`RayBox8`]'s values as bits, for comparisons.
#[cfg(test)]
type Bits8 = ([bool; 3], [[[u32; 8]; 3]; 3], [u32; 8]);

impl RayBox8 {
    /// The values as bits: `neg`, the rows `o_near`, `o_far`, `inv`, and `t_min`.
    #[cfg(test)]
    #[target_feature(enable = "avx2")]
    fn bits(&self) -> Bits8 {
        let b = |v: __m256| lanes(v).map(f32::to_bits);
        let rows = [self.o_near, self.o_far, self.inv].map(|r| r.map(&b));
        (self.neg, rows, b(self.t_min))
    }

    /// Broadcasts `rb` (which must be on the `f32` fast path: `rb.is_fast()`).
    #[cfg(test)]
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

    /// [`RayBox4::test`](super::wide::RayBox4::test) of the eight children of `node` against `[t_min, t_max32]`:
    /// the entry distances and the mask of the children hit.
    ///
    /// `T`, `ANY` and `N` (the traversal's custom-primitive type, kind and stack size)
    /// change nothing here: they only make one copy per traversal, so that each copy
    /// has a single caller and
    /// LLVM inlines it (`#[inline(always)]` is not allowed with `#[target_feature]`).
    /// With the four traversals calling one copy, the renderer's crate kept it, and
    /// `table_avx2`, out of line: about 15 % slower rays (random rays through
    /// `nearest_many`'s one-by-one path, 1.06 against 1.24 Mrays/s).
    #[target_feature(enable = "avx2")]
    #[inline]
    #[allow(clippy::extra_unused_type_parameters)] // `T` is a tag, see above.
    pub fn test<T, const ANY: bool, const N: usize>(
        &self,
        node: &Node8,
        t_max32: f32,
    ) -> ([f32; 8], u32) {
        let b = &node.bounds;
        let mut span = (self.t_min, _mm256_set1_ps(t_max32));
        for a in 0..3 {
            let (lo, hi) = (&b[2 * a], &b[2 * a + 1]);
            let (near, far) = if self.neg[a] { (hi, lo) } else { (lo, hi) };
            let ray = (self.o_near[a], self.o_far[a], self.inv[a]);
            span = slab((row(near), row(far)), ray, span);
        }
        (lanes(span.0), entered(span))
    }
}

/// One axis of the slab test on eight lanes: the interval `(tn, tf)` narrowed by the
/// planes `(near, far)` for the ray values `(o_near, o_far, 1/d)`. Shared by
/// [`RayBox8::test`] (eight boxes, one ray) and the packets' test (one box, eight
/// rays, `accel/mesh_accel/packet.rs`), so that both do the same operations in the
/// same order, lane for lane.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn slab(
    (near, far): (__m256, __m256),
    (o_near, o_far, inv): (__m256, __m256, __m256),
    (tn, tf): (__m256, __m256),
) -> (__m256, __m256) {
    let n = _mm256_mul_ps(_mm256_sub_ps(near, o_near), inv);
    let f = _mm256_mul_ps(_mm256_sub_ps(far, o_far), inv);
    // max(n, tn) is `n > tn ? n : tn`: a NaN `n` leaves `tn`, as in `test4`.
    (_mm256_max_ps(n, tn), _mm256_min_ps(f, tf))
}

/// The lanes whose interval `(tn, tf)` after [`slab`] on all three axes is entered:
/// `tn ≤ tf·W + S` (see [`super::wide`]).
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn entered((tn, tf): (__m256, __m256)) -> u32 {
    let far = _mm256_add_ps(
        _mm256_mul_ps(tf, _mm256_set1_ps(WIDEN)),
        _mm256_set1_ps(SLACK),
    );
    _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(tn, far)) as u32
}

/// The lanes of `tn` below `e`, and those equal to it, as bit masks (the rank of a
/// node's child among its siblings in `MeshAccel`'s traversal).
#[target_feature(enable = "avx2")]
#[inline]
pub fn below(tn: &[f32; 8], e: f32) -> (u32, u32) {
    let (t, e) = (row(tn), _mm256_set1_ps(e));
    let lt = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(t, e)) as u32;
    let eq = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_EQ_OQ>(t, e)) as u32;
    (lt, eq)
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
