//! [`Lanes`] in one 256-bit AVX register (four lanes) or one 512-bit AVX-512 register
//! (eight lanes), for the CPUs that have them (chosen at run time by
//! [`super::lanes::dispatch`]).
//!
//! Why `unsafe`: `wide::f64x4` is two SSE2 registers in a default x86-64 build (it
//! picks its instructions at compile time), and the lane paths spend their time in f64
//! divisions, square roots and blends that one AVX instruction does where SSE2 needs
//! two; building the whole crate for x86-64-v3 gave most of the gain, but a binary that
//! needs AVX2 does not run everywhere. This module gets the gain at run time instead
//! (measured in `bench/README.md`, "Lane width"). Operator impls (`Add::add`, …) cannot
//! be `#[target_feature]` functions, so each calls its intrinsic in an `unsafe` block.
//!
//! Why it is sound: [`Avx`] and [`Avx512`] are private to this module, so only [`run`]
//! makes or sees one, and `run` calls the computation with `Avx` only after
//! `is_x86_feature_detected!` has found AVX2 (and so AVX) on this CPU, with `Avx512`
//! only after it has found AVX-512 F, DQ and VL. Every value of either type, and every
//! call of its operations, therefore happens on a CPU that executes them. The
//! intrinsics take no pointers but the unaligned loads and stores, which read and write
//! exactly the one `[f64; 4]` or `[f64; 8]` that a reference holds.
//!
//! The arithmetic is that of `wide::f64x4` on SSE2, lane for lane: the same IEEE 754
//! operations, comparison predicates matching SSE2's (`cmpneqpd` is unordered: NaN ≠
//! anything; the others ordered), `copysign` and negation on the sign bit. AVX2's
//! `blendv` takes each lane's sign bit where SSE2's bitwise select takes every bit; the
//! two agree on masks, all bits set or none, which is all a selection is given.
//! AVX-512's masks are bits in a `k` register (Intel SDM vol. 1 §15.6). The test
//! `every_lane_type_gives_the_same_bits` (in `lanes.rs`) checks the table of them.
#![allow(unsafe_code)]

use super::lanes::{Isa, Lanes, Mask, WithLanes};
use std::arch::x86_64::{
    __m256d, __m512d, __mmask8, _mm256_add_pd, _mm256_and_pd, _mm256_andnot_pd, _mm256_blendv_pd,
    _mm256_cmp_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_or_pd,
    _mm256_set1_pd, _mm256_sqrt_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_xor_pd, _mm512_add_pd,
    _mm512_and_pd, _mm512_andnot_pd, _mm512_cmp_pd_mask, _mm512_div_pd, _mm512_loadu_pd,
    _mm512_mask_blend_pd, _mm512_maskz_mov_pd, _mm512_mul_pd, _mm512_or_pd, _mm512_set1_pd,
    _mm512_sqrt_pd, _mm512_storeu_pd, _mm512_sub_pd, _mm512_xor_pd, _CMP_EQ_OQ, _CMP_GE_OQ,
    _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ,
};
use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, Div, Mul, Not, Sub,
};
use wide::f64x4;

/// Four `f64` lanes in one AVX register. Private: see the module's comment.
#[derive(Clone, Copy, Debug)]
struct Avx(__m256d);

/// Eight `f64` lanes in one AVX-512 register. Private: see the module's comment.
#[derive(Clone, Copy, Debug)]
struct Avx512(__m512d);

/// An AVX-512 comparison's result: lane `k` in bit `k`. Plain integer operations.
#[derive(Clone, Copy, Debug)]
struct K8(__mmask8);

/// Whether this CPU has what [`Avx512`] needs.
fn has_avx512() -> bool {
    is_x86_feature_detected!("avx512f")
        && is_x86_feature_detected!("avx512dq")
        && is_x86_feature_detected!("avx512vl")
}

/// Runs `op` with the lanes of `isa` if this CPU has them, else hands it back.
/// [`Isa::Best`] is the widest this CPU has: AVX-512, else AVX2. Eight lanes were
/// measured faster than four on the seed scenes on the AVX-512 machine the bench runs
/// on (`bench/README.md`, "Lane width"); where a CPU's 512-bit units are slower, this
/// is the one place to choose otherwise.
#[inline]
pub(super) fn run<Op: WithLanes>(isa: Isa, op: Op) -> Result<Op::Output, Op> {
    match isa {
        Isa::Avx512 | Isa::Best if has_avx512() => {
            // SAFETY: AVX-512 F, DQ and VL were just detected on this CPU, as
            // `run_avx512`'s target features require.
            Ok(unsafe { run_avx512(op) })
        }
        Isa::Avx2 | Isa::Best if is_x86_feature_detected!("avx2") => {
            // SAFETY: AVX2 (and with it AVX, which every intrinsic of `Avx` needs) was
            // just detected on this CPU, as `run_avx2`'s target features require.
            Ok(unsafe { run_avx2(op) })
        }
        Isa::Portable => Ok(op.run::<f64x4>()),
        _ => Err(op),
    }
}

/// `op` with [`Avx`] lanes, compiled with AVX2 enabled: `op.run` and everything it
/// inlines (the lane paths are `#[inline(always)]`) use the 256-bit instructions.
#[target_feature(enable = "avx2")]
fn run_avx2<Op: WithLanes>(op: Op) -> Op::Output {
    op.run::<Avx>()
}

/// `op` with [`Avx512`] lanes, compiled with AVX-512 enabled.
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn run_avx512<Op: WithLanes>(op: Op) -> Op::Output {
    op.run::<Avx512>()
}

/// One binary operator on `$ty` by one intrinsic.
macro_rules! binary {
    ($ty:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $method(self, o: $ty) -> $ty {
                // SAFETY: a value of this type exists only on a CPU with its
                // instructions (module comment).
                $ty(unsafe { $intrinsic(self.0, o.0) })
            }
        }
    };
}

binary!(Avx, Add, add, _mm256_add_pd);
binary!(Avx, Sub, sub, _mm256_sub_pd);
binary!(Avx, Mul, mul, _mm256_mul_pd);
binary!(Avx, Div, div, _mm256_div_pd);
binary!(Avx, BitAnd, bitand, _mm256_and_pd);
binary!(Avx, BitOr, bitor, _mm256_or_pd);
binary!(Avx, BitXor, bitxor, _mm256_xor_pd);
binary!(Avx512, Add, add, _mm512_add_pd);
binary!(Avx512, Sub, sub, _mm512_sub_pd);
binary!(Avx512, Mul, mul, _mm512_mul_pd);
binary!(Avx512, Div, div, _mm512_div_pd);
binary!(Avx512, BitAnd, bitand, _mm512_and_pd);
binary!(Avx512, BitOr, bitor, _mm512_or_pd);
binary!(Avx512, BitXor, bitxor, _mm512_xor_pd);

/// The compound assignments and `!` of a lane or mask type from its operators.
macro_rules! assign {
    ($ty:ident) => {
        impl BitAndAssign for $ty {
            #[inline(always)]
            fn bitand_assign(&mut self, o: $ty) {
                *self = *self & o;
            }
        }
        impl BitOrAssign for $ty {
            #[inline(always)]
            fn bitor_assign(&mut self, o: $ty) {
                *self = *self | o;
            }
        }
    };
}

assign!(Avx);
assign!(K8);

impl AddAssign for Avx {
    #[inline(always)]
    fn add_assign(&mut self, o: Avx) {
        *self = *self + o;
    }
}

impl AddAssign for Avx512 {
    #[inline(always)]
    fn add_assign(&mut self, o: Avx512) {
        *self = *self + o;
    }
}

impl Not for Avx {
    type Output = Avx;
    #[inline(always)]
    fn not(self) -> Avx {
        self ^ Avx::splat(f64::from_bits(u64::MAX))
    }
}

impl BitAnd for K8 {
    type Output = K8;
    #[inline(always)]
    fn bitand(self, o: K8) -> K8 {
        K8(self.0 & o.0)
    }
}

impl BitOr for K8 {
    type Output = K8;
    #[inline(always)]
    fn bitor(self, o: K8) -> K8 {
        K8(self.0 | o.0)
    }
}

impl Not for K8 {
    type Output = K8;
    #[inline(always)]
    fn not(self) -> K8 {
        // All eight bits are lanes.
        K8(!self.0)
    }
}

impl Mask for Avx {
    #[inline(always)]
    fn bits(self) -> u32 {
        // SAFETY: AVX is there (module comment).
        unsafe { _mm256_movemask_pd(self.0) as u32 }
    }
    #[inline(always)]
    fn all(self) -> bool {
        self.bits() == 0b1111
    }
    #[inline(always)]
    fn blend(self, t: Avx, f: Avx) -> Avx {
        Avx::select(self, t, f)
    }
}

impl Mask for K8 {
    #[inline(always)]
    fn bits(self) -> u32 {
        u32::from(self.0)
    }
    #[inline(always)]
    fn all(self) -> bool {
        self.0 == u8::MAX
    }
    #[inline(always)]
    fn blend(self, t: K8, f: K8) -> K8 {
        K8((self.0 & t.0) | (!self.0 & f.0))
    }
}

/// One comparison by `_mm256_cmp_pd` with predicate `P`.
#[inline(always)]
fn compare<const P: i32>(a: Avx, b: Avx) -> Avx {
    // SAFETY: AVX is there (module comment).
    Avx(unsafe { _mm256_cmp_pd::<P>(a.0, b.0) })
}

/// One comparison by `_mm512_cmp_pd_mask` with predicate `P`.
#[inline(always)]
fn compare8<const P: i32>(a: Avx512, b: Avx512) -> K8 {
    // SAFETY: AVX-512 F is there (module comment).
    K8(unsafe { _mm512_cmp_pd_mask::<P>(a.0, b.0) })
}

impl Lanes for Avx {
    const N: usize = 4;
    type Mask = Avx;
    type Array = [f64; 4];

    #[inline(always)]
    fn splat(x: f64) -> Avx {
        // SAFETY: AVX is there (module comment).
        Avx(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    fn from_array(a: [f64; 4]) -> Avx {
        // SAFETY: AVX is there (module comment); the load reads the four f64 of `a`.
        Avx(unsafe { _mm256_loadu_pd(a.as_ptr()) })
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
    fn select(m: Avx, t: Avx, f: Avx) -> Avx {
        // SAFETY: AVX is there (module comment).
        Avx(unsafe { _mm256_blendv_pd(f.0, t.0, m.0) })
    }
    #[inline(always)]
    fn keep(m: Avx, x: Avx) -> Avx {
        // A mask's lanes are all ones or all zeros: `m & x` is `x` or +0.
        m & x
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
    fn negate(self) -> Avx {
        self ^ Avx::splat(-0.0)
    }
}

impl Lanes for Avx512 {
    const N: usize = 8;
    type Mask = K8;
    type Array = [f64; 8];

    #[inline(always)]
    fn splat(x: f64) -> Avx512 {
        // SAFETY: AVX-512 F is there (module comment).
        Avx512(unsafe { _mm512_set1_pd(x) })
    }
    #[inline(always)]
    fn from_array(a: [f64; 8]) -> Avx512 {
        // SAFETY: AVX-512 F is there (module comment); the load reads the eight f64 of
        // `a`.
        Avx512(unsafe { _mm512_loadu_pd(a.as_ptr()) })
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 8] {
        let mut a = [0.0; 8];
        // SAFETY: AVX-512 F is there (module comment); the store writes the eight f64
        // of `a`.
        unsafe { _mm512_storeu_pd(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn cmp_eq(self, o: Avx512) -> K8 {
        compare8::<_CMP_EQ_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_ne(self, o: Avx512) -> K8 {
        compare8::<_CMP_NEQ_UQ>(self, o)
    }
    #[inline(always)]
    fn cmp_lt(self, o: Avx512) -> K8 {
        compare8::<_CMP_LT_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_le(self, o: Avx512) -> K8 {
        compare8::<_CMP_LE_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_gt(self, o: Avx512) -> K8 {
        compare8::<_CMP_GT_OQ>(self, o)
    }
    #[inline(always)]
    fn cmp_ge(self, o: Avx512) -> K8 {
        compare8::<_CMP_GE_OQ>(self, o)
    }
    #[inline(always)]
    fn select(m: K8, t: Avx512, f: Avx512) -> Avx512 {
        // SAFETY: AVX-512 F is there (module comment). The blend takes its second
        // operand where the mask bit is set.
        Avx512(unsafe { _mm512_mask_blend_pd(m.0, f.0, t.0) })
    }
    #[inline(always)]
    fn keep(m: K8, x: Avx512) -> Avx512 {
        // SAFETY: AVX-512 F is there (module comment). Zero-masking writes +0.
        Avx512(unsafe { _mm512_maskz_mov_pd(m.0, x.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Avx512 {
        // SAFETY: AVX-512 F is there (module comment).
        Avx512(unsafe { _mm512_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn copysign(self, sign: Avx512) -> Avx512 {
        let bit = Avx512::splat(-0.0);
        // SAFETY: AVX-512 DQ is there (module comment).
        (Avx512(unsafe { _mm512_andnot_pd(bit.0, self.0) })) | (sign & bit)
    }
    #[inline(always)]
    fn negate(self) -> Avx512 {
        self ^ Avx512::splat(-0.0)
    }
}
