//! [`Lanes4`] in one 256-bit AVX register, for the CPUs that have AVX2 (chosen at run
//! time by [`super::lanes::dispatch`]).
//!
//! Why `unsafe`: `wide::f64x4` is two SSE2 registers in a default x86-64 build (it
//! picks its instructions at compile time), and the four-lane paths spend their time in
//! f64 divisions, square roots and blends that one AVX instruction does where SSE2 needs
//! two. Building the whole crate for x86-64-v3 made the lit benchmark scene 23 % faster
//! with the same image, but a binary that needs AVX2 does not run everywhere; this
//! module gets the gain at run time instead: the lit bench scene (1920×1080, 16 spp,
//! 2 threads) renders in 0.583 s against 0.784 s without it (−26 %), the flat one in
//! 0.331 s against 0.367 s (medians of 5 alternating processes, `bench/README.md`).
//! Operator impls (`Add::add`, …) cannot be `#[target_feature]` functions, so each
//! calls its intrinsic in an `unsafe` block.
//!
//! Why it is sound: [`Avx`] is private to this module, so only [`run`] makes or sees
//! one, and `run` calls the computation only after `is_x86_feature_detected!` has
//! found AVX2 (and so AVX) on this CPU. Every value of type `Avx`, and every call of its
//! operations, therefore happens on a CPU that executes them. The intrinsics take no
//! pointers but `_mm256_loadu_pd` / `_mm256_storeu_pd`, which read and write exactly
//! one `[f64; 4]` that a reference holds (unaligned access is what `u` means).
//!
//! The arithmetic is that of `wide::f64x4` on SSE2, lane for lane: the same IEEE 754
//! operations, comparison predicates matching SSE2's (`cmpneqpd` is unordered: NaN ≠
//! anything; the others ordered), `copysign` and the masks bitwise. `blendv` takes each
//! lane's sign bit where SSE2's bitwise select takes every bit; the two agree on masks,
//! all bits set or none, which is all [`Lanes4::blend`] is given. The test
//! `every_lane_type_gives_the_same_bits` (in `lanes.rs`) checks the table of them.
#![allow(unsafe_code)]

use super::lanes::{Lanes4, WithLanes};
use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_and_pd, _mm256_andnot_pd, _mm256_blendv_pd, _mm256_cmp_pd,
    _mm256_div_pd, _mm256_loadu_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_or_pd,
    _mm256_set1_pd, _mm256_sqrt_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_xor_pd, _CMP_EQ_OQ,
    _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ,
};
use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, Div, Mul, Not, Sub,
};

/// Four `f64` lanes in one AVX register. Private: see the module's comment.
#[derive(Clone, Copy, Debug)]
struct Avx(__m256d);

/// Runs `op` with [`Avx`] lanes if this CPU has AVX2, else hands it back.
#[inline]
pub(super) fn run<Op: WithLanes>(op: Op) -> Result<Op::Output, Op> {
    if is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 (and with it AVX, which every intrinsic here needs) was just
        // detected on this CPU, as `run_avx2`'s target features require.
        Ok(unsafe { run_avx2(op) })
    } else {
        Err(op)
    }
}

/// `op` with [`Avx`] lanes, compiled with AVX2 enabled: `op.run` and everything it
/// inlines (the four-lane paths are `#[inline(always)]`) use the 256-bit instructions.
#[target_feature(enable = "avx2")]
fn run_avx2<Op: WithLanes>(op: Op) -> Op::Output {
    op.run::<Avx>()
}

/// One binary operator on [`Avx`] by one intrinsic.
macro_rules! binary {
    ($trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for Avx {
            type Output = Avx;
            #[inline(always)]
            fn $method(self, o: Avx) -> Avx {
                // SAFETY: an `Avx` exists only on a CPU with AVX (module comment).
                Avx(unsafe { $intrinsic(self.0, o.0) })
            }
        }
    };
}

binary!(Add, add, _mm256_add_pd);
binary!(Sub, sub, _mm256_sub_pd);
binary!(Mul, mul, _mm256_mul_pd);
binary!(Div, div, _mm256_div_pd);
binary!(BitAnd, bitand, _mm256_and_pd);
binary!(BitOr, bitor, _mm256_or_pd);
binary!(BitXor, bitxor, _mm256_xor_pd);

impl Not for Avx {
    type Output = Avx;
    #[inline(always)]
    fn not(self) -> Avx {
        self ^ Avx::splat(f64::from_bits(u64::MAX))
    }
}

impl AddAssign for Avx {
    #[inline(always)]
    fn add_assign(&mut self, o: Avx) {
        *self = *self + o;
    }
}

impl BitAndAssign for Avx {
    #[inline(always)]
    fn bitand_assign(&mut self, o: Avx) {
        *self = *self & o;
    }
}

impl BitOrAssign for Avx {
    #[inline(always)]
    fn bitor_assign(&mut self, o: Avx) {
        *self = *self | o;
    }
}

impl From<[f64; 4]> for Avx {
    #[inline(always)]
    fn from(a: [f64; 4]) -> Avx {
        // SAFETY: AVX is there (module comment); the load reads the four f64 of `a`.
        Avx(unsafe { _mm256_loadu_pd(a.as_ptr()) })
    }
}

/// One comparison by `_mm256_cmp_pd` with predicate `P`.
#[inline(always)]
fn compare<const P: i32>(a: Avx, b: Avx) -> Avx {
    // SAFETY: AVX is there (module comment).
    Avx(unsafe { _mm256_cmp_pd::<P>(a.0, b.0) })
}

impl Lanes4 for Avx {
    #[inline(always)]
    fn splat(x: f64) -> Avx {
        // SAFETY: AVX is there (module comment).
        Avx(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        let mut a = [0.0; 4];
        // SAFETY: AVX is there (module comment); the store writes the four f64 of `a`.
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn cmp_eq(self, o: Avx) -> Avx {
        compare::<_CMP_EQ_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_ne(self, o: Avx) -> Avx {
        compare::<_CMP_NEQ_UQ>(self, o)
    }
    #[inline(always)]
    fn cmp_lt(self, o: Avx) -> Avx {
        compare::<_CMP_LT_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_le(self, o: Avx) -> Avx {
        compare::<_CMP_LE_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_gt(self, o: Avx) -> Avx {
        compare::<_CMP_GT_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_ge(self, o: Avx) -> Avx {
        compare::<_CMP_GE_OQ>(self, o)
    }
    #[inline(always)]
    fn blend(self, t: Avx, f: Avx) -> Avx {
        // SAFETY: AVX is there (module comment).
        Avx(unsafe { _mm256_blendv_pd(f.0, t.0, self.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Avx {
        // SAFETY: AVX is there (module comment).
        Avx(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn copysign(self, sign: Avx) -> Avx {
        let bit = Avx::splat(-0.0);
        // SAFETY: AVX is there (module comment).
        (Avx(unsafe { _mm256_andnot_pd(bit.0, self.0) })) | (sign & bit)
    }
    #[inline(always)]
    fn move_mask(self) -> u32 {
        // SAFETY: AVX is there (module comment).
        unsafe { _mm256_movemask_pd(self.0) as u32 }
    }
}
