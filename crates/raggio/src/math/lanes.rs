//! `f64` lanes, in whichever registers the CPU running raggio has: one `f64`, two SSE2
//! registers (`wide::f64x4`), one AVX2 register, or one AVX-512 register of eight lanes.
//!
//! Each shape's intersection, occlusion and surface-point code is written once, generic
//! over [`Lanes`] (`geometry/sphere.rs`, `geometry/plane.rs`), as Mitsuba 3 writes its
//! kernels over `FloatP` (Jakob et al., "Dr.Jit", 2022): the scalar `Shape::hit_t` is
//! that kernel at `f64`, one lane; the packet paths (`World::nearest_lanes`,
//! `World::occluded_lanes`, the integrator's packets) run it at the widest lane type.
//! [`wide::f64x4`] uses the instructions the build targets (two SSE2 registers per value
//! on the default x86-64 target, which every x86-64 CPU runs); on a CPU with AVX2 or
//! AVX-512, `dispatch` runs the same code with one 256-bit or 512-bit register per
//! value instead (`lanes_avx.rs`), chosen at run time. `wide` picks its instructions
//! when it is compiled, so it cannot be the AVX types too.
//!
//! Comparisons give a [`Mask`]: a `bool` for one lane, a lane of all-one or all-zero
//! bits for SSE2 and AVX2, an `__mmask8` bit per lane for AVX-512.
//!
//! The rule that makes the AVX lanes fast: every function that does lane operations
//! between `dispatch` and the operations themselves must be `#[inline(always)]`, and
//! none may run in a closure (closures cannot take that attribute on stable Rust). Such
//! a function is compiled on its own without AVX, and each operation in it becomes a
//! call (a tenfold slowdown, with the same image). `bench/run.sh` counts the calls to
//! AVX intrinsics left in the binary and warns if there are any.
//!
//! All do the same IEEE 754 operation in every lane (`+ − × ÷ √` correctly rounded,
//! the same comparison predicates, bitwise sign operations), so a computation gives the
//! same bits in any of them: the images do not depend on the CPU.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, BitAnd, BitAndAssign, BitOr, BitOrAssign, Div, Mul, Not, Sub};
use wide::{f64x4, CmpEq, CmpGe, CmpGt, CmpLe, CmpLt, CmpNe};

/// The most lanes any [`Lanes`] type has (AVX-512's eight `f64`).
pub const MAX_LANES: usize = 8;

/// Which lanes a comparison holds in, combined with `& | !`.
pub trait Mask:
    Copy
    + Debug
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + Not<Output = Self>
    + BitAndAssign
    + BitOrAssign
{
    /// The lanes as bits, lane `k` in bit `k`.
    fn bits(self) -> u32;
    /// Whether every lane is set.
    fn all(self) -> bool;
    /// Where `self` is set `t`'s lane, else `f`'s: a selection of masks.
    fn blend(self, t: Self, f: Self) -> Self;
    /// Whether any lane is set.
    #[inline(always)]
    fn any(self) -> bool {
        self.bits() != 0
    }
}

/// `N` `f64` lanes: arithmetic lane by lane, and [`Mask`]s from the comparisons, used by
/// [`Lanes::select`].
///
/// Every operation is IEEE 754's in each lane, with Rust's scalar semantics: `cmp_ne`
/// is true where either lane is NaN (as `!=` is), the others false there.
pub trait Lanes:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
{
    /// The number of lanes (at most [`MAX_LANES`]).
    const N: usize;
    /// A comparison's result.
    type Mask: Mask;
    /// The lanes as an array of `N`.
    type Array: Copy + Debug + Default + AsRef<[f64]> + AsMut<[f64]>;

    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// The lanes of an array.
    fn from_array(a: Self::Array) -> Self;
    /// The lanes, in order.
    fn to_array(self) -> Self::Array;
    /// `self == o`, lane by lane.
    fn cmp_eq(self, o: Self) -> Self::Mask;
    /// `self != o`, lane by lane.
    fn cmp_ne(self, o: Self) -> Self::Mask;
    /// `self < o`, lane by lane.
    fn cmp_lt(self, o: Self) -> Self::Mask;
    /// `self <= o`, lane by lane.
    fn cmp_le(self, o: Self) -> Self::Mask;
    /// `self > o`, lane by lane.
    fn cmp_gt(self, o: Self) -> Self::Mask;
    /// `self >= o`, lane by lane.
    fn cmp_ge(self, o: Self) -> Self::Mask;
    /// Where `m` is set `t`'s lane, else `f`'s.
    fn select(m: Self::Mask, t: Self, f: Self) -> Self;
    /// The square root of each lane.
    fn sqrt(self) -> Self;
    /// `self`'s magnitudes with `sign`'s signs.
    fn copysign(self, sign: Self) -> Self;
    /// Each lane with its sign bit flipped, as `-x` does on an `f64`.
    fn negate(self) -> Self;

    /// Where `m` is set `x`'s lane, else +0.
    #[inline(always)]
    fn keep(m: Self::Mask, x: Self) -> Self {
        Self::select(m, x, Self::zero())
    }

    /// Zero in every lane.
    #[inline(always)]
    fn zero() -> Self {
        Self::splat(0.0)
    }

    /// Lane `k` is `f(k)` (`f` is scalar: no lane operation in a closure).
    #[inline(always)]
    fn from_fn(f: impl Fn(usize) -> f64) -> Self {
        let mut a = Self::Array::default();
        for (k, x) in a.as_mut().iter_mut().enumerate() {
            *x = f(k);
        }
        Self::from_array(a)
    }

    /// Lane `k`.
    #[inline(always)]
    fn lane(self, k: usize) -> f64 {
        self.to_array().as_ref()[k]
    }
}

impl Mask for bool {
    #[inline(always)]
    fn bits(self) -> u32 {
        u32::from(self)
    }
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
    #[inline(always)]
    fn blend(self, t: bool, f: bool) -> bool {
        (self & t) | (!self & f)
    }
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
}

/// One lane: the scalar code of the shapes is their kernel at this type.
impl Lanes for f64 {
    const N: usize = 1;
    type Mask = bool;
    type Array = [f64; 1];

    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn from_array(a: [f64; 1]) -> f64 {
        a[0]
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 1] {
        [self]
    }
    #[inline(always)]
    fn cmp_eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn cmp_ne(self, o: f64) -> bool {
        self != o
    }
    #[inline(always)]
    fn cmp_lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn cmp_le(self, o: f64) -> bool {
        self <= o
    }
    #[inline(always)]
    fn cmp_gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn cmp_ge(self, o: f64) -> bool {
        self >= o
    }
    #[inline(always)]
    fn select(m: bool, t: f64, f: f64) -> f64 {
        if m {
            t
        } else {
            f
        }
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn copysign(self, sign: f64) -> f64 {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn negate(self) -> f64 {
        -self
    }
}

/// Masks as lanes of all-one or all-zero bits, as SSE2 compares make them.
impl Mask for f64x4 {
    #[inline(always)]
    fn bits(self) -> u32 {
        f64x4::move_mask(self) as u32
    }
    #[inline(always)]
    fn all(self) -> bool {
        self.bits() == 0b1111
    }
    #[inline(always)]
    fn blend(self, t: f64x4, f: f64x4) -> f64x4 {
        f64x4::blend(self, t, f)
    }
}

impl Lanes for f64x4 {
    const N: usize = 4;
    type Mask = f64x4;
    type Array = [f64; 4];

    #[inline(always)]
    fn splat(x: f64) -> f64x4 {
        f64x4::splat(x)
    }
    #[inline(always)]
    fn from_array(a: [f64; 4]) -> f64x4 {
        f64x4::from(a)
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
    fn select(m: f64x4, t: f64x4, f: f64x4) -> f64x4 {
        f64x4::blend(m, t, f)
    }
    #[inline(always)]
    fn keep(m: f64x4, x: f64x4) -> f64x4 {
        // A mask's lanes are all ones or all zeros: `m & x` is `x` or +0.
        m & x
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
    fn negate(self) -> f64x4 {
        self ^ f64x4::splat(-0.0)
    }
}

/// The lane types [`dispatch`] can run a computation with: the tests compare them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) enum Isa {
    /// The widest this CPU has that pays (see [`dispatch`]).
    Best,
    /// Eight lanes in one AVX-512 register.
    Avx512,
    /// Four lanes in one AVX2 register.
    Avx2,
    /// [`wide::f64x4`]: what the build targets (SSE2 on default x86-64).
    Portable,
}

/// A computation over lanes, run by [`dispatch`] with the lane type the CPU does best.
/// `run` is `#[inline(always)]` in every implementation: it must be compiled into
/// `dispatch`'s AVX functions, with everything it calls on lanes, for the wide registers
/// to be used.
pub(crate) trait WithLanes {
    /// What the computation returns.
    type Output;
    /// Runs it with lanes of type `V`.
    fn run<V: Lanes>(self) -> Self::Output;
}

/// Runs `op` with the widest lanes this CPU has that pay, else with [`wide::f64x4`]:
/// the same result, bit for bit (see the module's comment). Which ones pay is measured
/// (`bench/README.md`, "Lane width").
#[inline]
pub(crate) fn dispatch<Op: WithLanes>(op: Op) -> Op::Output {
    match run_on(Isa::Best, op) {
        Ok(out) => out,
        Err(op) => op.run::<f64x4>(),
    }
}

/// Runs `op` with the lanes of `isa` if this CPU has them, else hands it back.
#[inline]
pub(crate) fn run_on<Op: WithLanes>(isa: Isa, op: Op) -> Result<Op::Output, Op> {
    #[cfg(target_arch = "x86_64")]
    {
        super::lanes_avx::run(isa, op)
    }
    #[cfg(not(target_arch = "x86_64"))]
    match isa {
        Isa::Best | Isa::Portable => Ok(op.run::<f64x4>()),
        _ => Err(op),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The operations of `V` on awkward lanes (signed zeros, infinities, NaN,
    /// subnormals, values whose square roots and quotients round), as bits, lane by
    /// lane: the same list for any width (the values are cycled over the lanes).
    fn table<V: Lanes>() -> Vec<u64> {
        let xs = [
            0.0,
            -0.0,
            1.0,
            -3.5,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            5e-324,
            2.0,
            3.0,
            1e308,
            -1e-308,
            0.1,
            0.7,
            -2.0,
            9.0,
        ];
        let mask = |m: V::Mask| V::select(m, V::splat(1.0), V::splat(-1.0));
        // Every pair of values, N pairs at a time; the results of pair `p` in row `p`.
        let pairs: Vec<(f64, f64)> = xs.iter().flat_map(|&a| xs.map(|b| (a, b))).collect();
        let mut rows = vec![vec![]; pairs.len()];
        for (c, chunk) in pairs.chunks_exact(V::N).enumerate() {
            let a = V::from_fn(|k| chunk[k].0);
            let b = V::from_fn(|k| chunk[k].1);
            // Any NaN as one: its sign and payload are the CPU's (and the constant
            // folder's) choice, not IEEE 754's, and no image holds a NaN.
            let bits = |x: f64| if x.is_nan() { u64::MAX } else { x.to_bits() };
            let mut put = |v: V| {
                for k in 0..V::N {
                    rows[c * V::N + k].push(bits(v.lane(k)));
                }
            };
            for v in [
                a + b,
                a - b,
                a * b,
                a / b,
                a.sqrt(),
                a.copysign(b),
                a.negate(),
            ] {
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
                put(mask(m));
                put(V::select(m, a, b));
                put(V::keep(m, a));
                put(mask(!m));
                put(mask(m & a.cmp_gt(V::zero())));
                put(mask(m | b.cmp_lt(V::splat(1.0))));
                put(mask(m.blend(a.cmp_lt(b), b.cmp_ge(V::splat(0.5)))));
                let mut c = m;
                c &= a.cmp_lt(V::splat(2.0));
                c |= b.cmp_ge(V::splat(3.0));
                put(mask(c));
            }
            let mut c = a;
            c += b;
            put(c);
        }
        rows.concat()
    }

    /// The masks' bits, `any` and `all` of `V` on lanes that compare true from
    /// lane `k` on.
    fn mask_bits<V: Lanes>() -> Vec<(u32, bool, bool)> {
        (0..=V::N)
            .map(|k| {
                let m = V::from_fn(|j| j as f64).cmp_ge(V::splat(k as f64));
                (m.bits(), m.any(), m.all())
            })
            .collect()
    }

    #[test]
    fn the_lanes_are_rust_s_scalar_operations() {
        // The one-lane type is f64 itself; its table is the reference of the others.
        let xs = [0.0, -0.0, 1.0, -3.5, f64::INFINITY, f64::NAN, 5e-324, 0.1];
        for a in xs {
            for b in xs {
                let (va, vb) = (f64x4::splat(a), f64x4::splat(b));
                let first = |v: f64x4| Lanes::to_array(v)[0].to_bits();
                assert_eq!(first(va + vb), (a + b).to_bits());
                assert_eq!(first(va / vb), (a / b).to_bits());
                assert_eq!(first(Lanes::sqrt(va)), a.sqrt().to_bits());
                assert_eq!(first(Lanes::copysign(va, vb)), a.copysign(b).to_bits());
                assert_eq!(first(Lanes::negate(va)), (-a).to_bits());
                assert_eq!(Lanes::cmp_ne(va, vb).all(), a != b);
                assert_eq!(Lanes::cmp_le(va, vb).all(), a <= b);
                assert_eq!(Lanes::cmp_gt(va, vb).any(), a > b);
            }
        }
        let (four, one) = (table::<f64x4>(), table::<f64>());
        assert_eq!(four.iter().zip(&one).position(|(a, b)| a != b), None);
        assert_eq!(four.len(), one.len());
        assert_eq!(
            mask_bits::<f64x4>(),
            [
                (15, true, true),
                (14, true, false),
                (12, true, false),
                (8, true, false),
                (0, false, false)
            ]
        );
        assert_eq!(mask_bits::<f64>(), [(1, true, true), (0, false, false)]);
    }

    #[test]
    fn every_lane_type_gives_the_same_bits() {
        let reference = table::<f64>();
        for isa in [Isa::Portable, Isa::Avx2, Isa::Avx512, Isa::Best] {
            match run_on(isa, Table) {
                Ok((bits, masks, n)) => {
                    let first = bits.iter().zip(&reference).position(|(a, b)| a != b);
                    assert_eq!(first, None, "{isa:?}");
                    assert_eq!(bits.len(), reference.len());
                    // Lane k of N set from k on: bits N−k… high.
                    let expect: Vec<_> = (0..=n)
                        .map(|k| {
                            (
                                (((1u64 << n) - 1) & !((1u64 << k) - 1)) as u32,
                                k < n,
                                k == 0,
                            )
                        })
                        .collect();
                    assert_eq!(masks, expect, "{isa:?}");
                }
                Err(_) => eprintln!("no {isa:?} here: not tested"),
            }
        }
    }

    /// [`table`] and [`mask_bits`] as a computation to dispatch.
    struct Table;

    impl WithLanes for Table {
        type Output = (Vec<u64>, Vec<(u32, bool, bool)>, usize);
        #[inline(always)]
        fn run<V: Lanes>(self) -> Self::Output {
            (table::<V>(), mask_bits::<V>(), V::N)
        }
    }
}
