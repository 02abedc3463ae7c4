//! Four `f64` lanes, in whichever registers the CPU running raggio has.
//!
//! The four-ray paths (`World::nearest_t4`, `World::occluded4`, the quad paths of
//! `render.rs`) are written once, generic over [`Lanes4`]. [`wide::f64x4`] implements it
//! with the instructions the build targets (two SSE2 registers per value on the default
//! x86-64 target, which every x86-64 CPU runs); on a CPU with AVX2, `dispatch` runs the
//! same code with one 256-bit register per value instead (`lanes_avx.rs`), chosen at run
//! time. `wide` picks its instructions when it is compiled, so it cannot be the AVX2
//! type too.
//!
//! The rule that makes the AVX2 lanes fast: every function that does lane operations
//! between `dispatch` and the operations themselves must be `#[inline(always)]`, and
//! none may run in a closure (closures cannot take that attribute on stable Rust). Such
//! a function is compiled on its own without AVX2, and each operation in it becomes a
//! call (a tenfold slowdown, with the same image). `bench/run.sh` counts the calls to
//! AVX intrinsics left in the binary and warns if there are any.
//!
//! Both do the same IEEE 754 operation in every lane (`+ − × ÷ √` correctly rounded,
//! the same comparison predicates, bitwise masks), so a computation gives the same bits
//! in either: the images do not depend on the CPU.

use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, BitXor, Div, Mul, Not, Sub,
};
use wide::{f64x4, CmpEq, CmpGe, CmpGt, CmpLe, CmpLt, CmpNe};

/// Four `f64` lanes: arithmetic lane by lane, and masks (all bits of a lane set, or
/// none) from the comparisons, combined with `& | !` and used by [`Lanes4::blend`].
///
/// Every operation is IEEE 754's in each lane, with Rust's scalar semantics: `cmp_ne`
/// is true where either lane is NaN (as `!=` is), the others false there.
pub trait Lanes4:
    Copy
    + Debug
    + From<[f64; 4]>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + BitXor<Output = Self>
    + Not<Output = Self>
    + AddAssign
    + BitAndAssign
    + BitOrAssign
{
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// The lanes, in order.
    fn to_array(self) -> [f64; 4];
    /// `self == o`, lane by lane.
    fn cmp_eq(self, o: Self) -> Self;
    /// `self != o`, lane by lane.
    fn cmp_ne(self, o: Self) -> Self;
    /// `self < o`, lane by lane.
    fn cmp_lt(self, o: Self) -> Self;
    /// `self <= o`, lane by lane.
    fn cmp_le(self, o: Self) -> Self;
    /// `self > o`, lane by lane.
    fn cmp_gt(self, o: Self) -> Self;
    /// `self >= o`, lane by lane.
    fn cmp_ge(self, o: Self) -> Self;
    /// Where the mask `self` is set `t`'s lane, else `f`'s.
    fn blend(self, t: Self, f: Self) -> Self;
    /// The square root of each lane.
    fn sqrt(self) -> Self;
    /// `self`'s magnitudes with `sign`'s signs.
    fn copysign(self, sign: Self) -> Self;
    /// The lanes' sign bits, lane `k` in bit `k`.
    fn move_mask(self) -> u32;

    /// Zero in every lane.
    #[inline(always)]
    fn zero() -> Self {
        Self::splat(0.0)
    }

    /// Whether any lane of the mask is set.
    #[inline(always)]
    fn any(self) -> bool {
        self.move_mask() != 0
    }

    /// Whether every lane of the mask is set.
    #[inline(always)]
    fn all(self) -> bool {
        self.move_mask() == 0b1111
    }
}

impl Lanes4 for f64x4 {
    #[inline(always)]
    fn splat(x: f64) -> f64x4 {
        f64x4::splat(x)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        f64x4::to_array(self)
    }
    #[inline(always)]
    fn cmp_eq(self, o: f64x4) -> f64x4 {
        CmpEq::cmp_eq(self, o)
    }
    #[inline(always)]
    fn cmp_ne(self, o: f64x4) -> f64x4 {
        CmpNe::cmp_ne(self, o)
    }
    #[inline(always)]
    fn cmp_lt(self, o: f64x4) -> f64x4 {
        CmpLt::cmp_lt(self, o)
    }
    #[inline(always)]
    fn cmp_le(self, o: f64x4) -> f64x4 {
        CmpLe::cmp_le(self, o)
    }
    #[inline(always)]
    fn cmp_gt(self, o: f64x4) -> f64x4 {
        CmpGt::cmp_gt(self, o)
    }
    #[inline(always)]
    fn cmp_ge(self, o: f64x4) -> f64x4 {
        CmpGe::cmp_ge(self, o)
    }
    #[inline(always)]
    fn blend(self, t: f64x4, f: f64x4) -> f64x4 {
        f64x4::blend(self, t, f)
    }
    #[inline(always)]
    fn sqrt(self) -> f64x4 {
        f64x4::sqrt(self)
    }
    #[inline(always)]
    fn copysign(self, sign: f64x4) -> f64x4 {
        f64x4::copysign(self, sign)
    }
    #[inline(always)]
    fn move_mask(self) -> u32 {
        f64x4::move_mask(self) as u32
    }
}

/// A computation over four-lane values, run by [`dispatch`] with the lane type the CPU
/// does best. `run` is `#[inline(always)]` in every implementation: it must be
/// compiled into `dispatch`'s AVX2 function, with everything it calls on lanes, for the
/// wide registers to be used.
pub(crate) trait WithLanes {
    /// What the computation returns.
    type Output;
    /// Runs it with lanes of type `V`.
    fn run<V: Lanes4>(self) -> Self::Output;
}

/// Runs `op` with 256-bit AVX2 lanes where the CPU has them, else with [`wide::f64x4`]:
/// the same result, bit for bit (see the module's comment).
#[inline]
pub(crate) fn dispatch<Op: WithLanes>(op: Op) -> Op::Output {
    #[cfg(target_arch = "x86_64")]
    let op = match super::lanes_avx::run(op) {
        Ok(out) => return out,
        Err(op) => op,
    };
    op.run::<f64x4>()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The operations of `V` on awkward lanes (signed zeros, infinities, NaN,
    /// subnormals, values whose square roots and quotients round), as bits.
    fn table<V: Lanes4>() -> Vec<u64> {
        let xs = [
            [0.0, -0.0, 1.0, -3.5],
            [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 5e-324],
            [2.0, 3.0, 1e308, -1e-308],
            [0.1, 0.7, -2.0, 9.0],
        ];
        let mut out = vec![];
        let mut put = |v: V| out.extend(v.to_array().map(f64::to_bits));
        for a in xs {
            for b in xs {
                let (a, b) = (V::from(a), V::from(b));
                for v in [a + b, a - b, a * b, a / b, a & b, a | b, a ^ b, !a] {
                    put(v);
                }
                for m in [
                    a.cmp_eq(b),
                    a.cmp_ne(b),
                    a.cmp_lt(b),
                    a.cmp_le(b),
                    a.cmp_gt(b),
                    a.cmp_ge(b),
                ] {
                    put(m);
                    put(m.blend(a, b));
                    put(V::splat(f64::from(m.move_mask())));
                    put(V::splat(f64::from(
                        u8::from(m.any()) + 2 * u8::from(m.all()),
                    )));
                }
                put(a.sqrt());
                put(a.copysign(b));
                let mut c = a;
                c += b;
                c &= a.cmp_gt(V::zero());
                c |= b.cmp_lt(V::splat(1.0));
                put(c);
            }
        }
        out
    }

    #[test]
    fn the_lanes_are_rust_s_scalar_operations() {
        let mask = |b: bool| if b { f64::from_bits(u64::MAX) } else { 0.0 };
        let xs = [0.0, -0.0, 1.0, -3.5, f64::INFINITY, f64::NAN, 5e-324, 0.1];
        for a in xs {
            for b in xs {
                let (va, vb) = (f64x4::splat(a), f64x4::splat(b));
                let first = |v: f64x4| Lanes4::to_array(v)[0].to_bits();
                assert_eq!(first(va + vb), (a + b).to_bits());
                assert_eq!(first(va / vb), (a / b).to_bits());
                assert_eq!(first(Lanes4::sqrt(va)), a.sqrt().to_bits());
                assert_eq!(first(Lanes4::copysign(va, vb)), a.copysign(b).to_bits());
                assert_eq!(first(Lanes4::cmp_ne(va, vb)), mask(a != b).to_bits());
                assert_eq!(first(Lanes4::cmp_le(va, vb)), mask(a <= b).to_bits());
                assert_eq!(first(Lanes4::cmp_gt(va, vb)), mask(a > b).to_bits());
            }
        }
    }

    #[test]
    fn every_lane_type_gives_the_same_bits() {
        let reference = table::<f64x4>();
        #[cfg(target_arch = "x86_64")]
        {
            let avx = super::super::lanes_avx::run(Table);
            match avx {
                Ok(bits) => assert_eq!(bits, reference),
                Err(_) => eprintln!("no AVX2 here: only the SSE2 lanes were tested"),
            }
        }
    }

    /// [`table`] as a computation to dispatch.
    struct Table;

    impl WithLanes for Table {
        type Output = Vec<u64>;
        #[inline(always)]
        fn run<V: Lanes4>(self) -> Vec<u64> {
            table::<V>()
        }
    }
}
