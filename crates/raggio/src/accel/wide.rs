//! Four-wide BVH nodes and the conservative `f32` ray/box test that tests a node's four
//! children at once.
//!
//! A node stores its children's boxes as structure-of-arrays `[f32; 4]` rows (all four
//! lower x, all four upper x, …), so the slab test is the same arithmetic on four lanes
//! and compiles to packed SSE2 instructions (`subps`, `mulps`, `maxps`, `minps`) without
//! `unsafe` or target flags (the layout of Embree's BVH4, Wald et al., "Embree: A Kernel
//! Framework for Efficient CPU Ray Tracing", *ACM TOG* 33(4), 2014).
//!
//! # Why the `f32` test never rejects a box the ray crosses
//!
//! pbrt-v4 §6.8.2 computes `t = (b − o)·(1/d)` in floating point and widens the far
//! distance by `1 + 2γ(3)`. That argument assumes the origin is exact; raggio's rays are
//! `f64`, so here the origin is rounded *per plane* in the direction that can only
//! enlarge the slab: for the near plane the origin is rounded away from it, for the far
//! plane towards it ([`RayBox4::new`]). With `u = 2⁻²⁴`, every computed distance is then
//! the (conservatively moved) exact one times `(1 + δ)`, `|δ| ≤ 2u + 2⁻⁵³` (one rounding
//! of the subtraction — exact when the result is subnormal —, one of the product, and
//! `1/d` rounded twice, to `f64` and to `f32`), plus at most `2⁻¹⁵⁰` when the product
//! is subnormal. The test accepts when
//!
//! `max(t_min, tn_x, tn_y, tn_z) ≤ min(t_max, tf_x, tf_y, tf_z) · W + S`
//!
//! with `W = 1 + 2⁻²⁰ = 1 + 16u` and `S = 2⁻¹²⁵`: if the exact near distances are at
//! most the exact far ones, a near distance is over-estimated by at most a factor
//! `1 + 2u` and a far one under-estimated by at most `1 − 2u`; `W` covers both with room
//! for the rounding of the product by `W`, and `S` covers the subnormal terms. `t_min`
//! is rounded down and `t_max` up to `f32`. Distances beyond the `f32` range overflow
//! to ±∞ on the safe side (a far distance only grows, a near one only shrinks, in
//! magnitude-consistent ways), and `0·∞ = NaN` (origin on the plane of a slab the ray
//! is parallel to) is ignored by the `max`/`min`, which treats the ray as inside that
//! slab — right for a closed box.
//!
//! The argument needs `t_min ≥ 0` (a far distance below zero is then a miss, whatever
//! its rounding), `|o| ≤ 2¹⁰⁰` and every non-zero `|1/d|` in `[2⁻¹⁰⁰, 2¹⁰⁰]` (no
//! overflow of `1/d` to ∞ in `f32`, which would turn a finite near distance into +∞).
//! Rays outside that domain take the same traversal with every box tested in `f64` by
//! pbrt's test ([`super::RayBox`]) instead: slow, rare and still conservative.

use super::bvh::{round_down, round_out, round_up, Node, RayBox};
use crate::ray::Ray;

/// The widening factor `W = 1 + 2⁻²⁰` of far distances (see the module notes).
pub(crate) const WIDEN: f32 = 1.0 + 1.0 / 1_048_576.0;

/// The absolute slack `S = 2⁻¹²⁵` for subnormal distances (see the module notes).
pub(crate) const SLACK: f32 = 2.350_988_7e-38; // 2⁻¹²⁵

/// [`RayBox4::limit`] of a ray on the fast path: `round_up(t_max)·W + S`.
#[inline]
pub(crate) fn fast_limit(t_max: f64) -> f32 {
    round_up(t_max) * WIDEN + SLACK
}

/// Marks an empty child slot in [`WideNode::child`].
pub const EMPTY: u32 = u32::MAX;

/// A node of a `W`-wide hierarchy: the boxes of up to `W` children and what they are,
/// aligned to a cache line ([`Node4`]: 128 bytes, [`Node8`]: 256 bytes).
///
/// A child is an interior node when `count[i] == 0` (`child[i]` is its index in the
/// node array) and a leaf of `count[i]` triangles starting at `child[i]` (an index into
/// the accelerator's leaf-ordered triangle arrays) otherwise. An empty slot has
/// `child[i] == EMPTY` and the empty box `[+∞, −∞]`, which no ray enters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct WideNode<const W: usize> {
    /// Rows `min x, max x, min y, max y, min z, max z`, one lane per child, rounded
    /// outward from the `f64` boxes.
    pub bounds: [[f32; W]; 6],
    /// Node index or first triangle, per child.
    pub child: [u32; W],
    /// Non-zero for a leaf child: its triangle count, or in [`super::MeshAccel`]'s
    /// nodes its first leaf table's shape (see `MeshAccel::leaf_triangles`); 0 for an
    /// interior child or an empty slot.
    pub count: [u8; W],
}

/// A four-wide node (128 bytes).
pub type Node4 = WideNode<4>;

/// An eight-wide node (256 bytes).
pub type Node8 = WideNode<8>;

impl<const W: usize> WideNode<W> {
    /// A node with all slots empty.
    pub const EMPTY: WideNode<W> = WideNode {
        bounds: [
            [f32::INFINITY; W],
            [f32::NEG_INFINITY; W],
            [f32::INFINITY; W],
            [f32::NEG_INFINITY; W],
            [f32::INFINITY; W],
            [f32::NEG_INFINITY; W],
        ],
        child: [EMPTY; W],
        count: [0; W],
    };

    /// Child `i`'s box as a binary [`Node`] (for the `f64` fallback test).
    #[inline]
    fn lane(&self, i: usize) -> Node {
        let b = &self.bounds;
        Node {
            min: [b[0][i], b[2][i], b[4][i]],
            max: [b[1][i], b[3][i], b[5][i]],
            offset: 0,
            meta: 0,
        }
    }

    /// Sets child `i`'s box from an `f64` box rounded outward.
    pub fn set_bounds(&mut self, i: usize, b: &crate::math::Aabb) {
        let lo = [b.min.x, b.min.y, b.min.z];
        let hi = [b.max.x, b.max.y, b.max.z];
        for a in 0..3 {
            self.bounds[2 * a][i] = round_down(lo[a]);
            self.bounds[2 * a + 1][i] = round_up(hi[a]);
        }
    }
}

/// A ray prepared for [`WideNode`] tests: per axis the reciprocal direction, which box row
/// is the near plane, and the origin rounded for the near and the far plane.
#[derive(Clone, Copy, Debug)]
pub struct RayBox4 {
    /// Per axis whether the direction is negative (−0 included): the near plane is then
    /// the box's upper row.
    neg: [bool; 3],
    /// The origin rounded away from the near plane (so near distances only shrink).
    o_near: [f32; 3],
    /// The origin rounded towards the far plane (so far distances only grow).
    o_far: [f32; 3],
    /// `1/d` in `f32`.
    inv: [f32; 3],
    /// `t_min` rounded down to `f32`.
    t_min: f32,
    /// The `f64` test for rays outside the fast path's domain.
    exact: Option<RayBox>,
    /// The `f64` interval, for the fallback.
    t_min64: f64,
}

impl RayBox4 {
    /// Prepares `ray` for boxes tested against `[t_min, …]`.
    #[inline]
    pub fn new(ray: &Ray, t_min: f64) -> RayBox4 {
        let o = ray.origin.to_array();
        let d = ray.direction.to_array();
        let mut negs = [false; 3];
        let mut o_near = [0.0; 3];
        let mut o_far = [0.0; 3];
        let mut inv = [0.0; 3];
        let mut fast = t_min >= 0.0;
        for a in 0..3 {
            let i = 1.0 / d[a];
            // −0 gives −∞ and counts as negative, as in `RayBox`.
            let neg = i < 0.0;
            let (lo, hi) = round_out(o[a]);
            negs[a] = neg;
            if neg {
                // Near plane is the max row; t = (b − o)·inv with inv < 0 shrinks as
                // b − o grows: round o down for the near plane, up for the far one.
                o_near[a] = lo;
                o_far[a] = hi;
            } else {
                o_near[a] = hi;
                o_far[a] = lo;
            }
            inv[a] = i as f32;
            let ai = i.abs();
            fast &= o[a].abs() <= 1.3e30 // 2¹⁰⁰ ≈ 1.27e30
                && (ai.is_infinite() || (7.9e-31..=1.2e30).contains(&ai));
        }
        RayBox4 {
            neg: negs,
            o_near,
            o_far,
            inv,
            t_min: round_down(t_min),
            exact: (!fast).then(|| RayBox::new(ray)),
            t_min64: t_min,
        }
    }

    /// Whether the ray is on the `f32` fast path (else every box goes through the
    /// `f64` fallback).
    #[inline]
    pub fn is_fast(&self) -> bool {
        self.exact.is_none()
    }

    /// The fast path's per-ray values: near-plane-is-upper per axis, the origin
    /// rounded for near and for far planes, `1/d` and `t_min` in `f32`.
    #[cfg(test)]
    pub(crate) fn parts(&self) -> ([bool; 3], [f32; 3], [f32; 3], [f32; 3], f32) {
        (self.neg, self.o_near, self.o_far, self.inv, self.t_min)
    }

    /// The far limit for `t_max`: `round_up(t_max)·W + S`, the value box entries are
    /// compared with (also when culling popped nodes).
    #[inline]
    pub fn limit(&self, t_max: f64) -> f32 {
        if self.exact.is_some() {
            round_up(t_max)
        } else {
            fast_limit(t_max)
        }
    }

    /// Tests the `W` children (a multiple of four) of `node` against `[t_min, t_max]`,
    /// where `t_max32 = round_up(t_max)` and `t_max` is the `f64` bound (used by the
    /// fallback only).
    /// Returns the entry distances and a bit mask of the children hit; an entry is
    /// never above the true one by more than the test's widening, and a hit child's
    /// entry is at most `limit(t_max)`.
    #[inline(always)]
    pub fn test<const W: usize>(
        &self,
        node: &WideNode<W>,
        t_max32: f32,
        t_max: f64,
    ) -> ([f32; W], u32) {
        if let Some(rb) = &self.exact {
            return self.test_exact(rb, node, t_max);
        }
        const {
            assert!(
                W.is_multiple_of(4) && W <= 32,
                "lanes come in quads, the mask is a u32"
            )
        };
        let b = &node.bounds;
        let mut tn = [self.t_min; W];
        let mut mask = 0;
        // Four lanes at a time: each quad compiles to the packed SSE2 sequence
        // (`subps/mulps/maxps/minps/cmpleps/movmskps`); written over all `W` lanes at
        // once, LLVM's SLP vectoriser splits the rows unevenly and builds the mask
        // lane by lane.
        for q in 0..W / 4 {
            let quad =
                |r: usize| -> &[f32; 4] { b[r][4 * q..4 * q + 4].try_into().expect("four lanes") };
            let (t, m) = self.test4(std::array::from_fn(quad), t_max32);
            tn[4 * q..4 * q + 4].copy_from_slice(&t);
            mask |= m << (4 * q);
        }
        (tn, mask)
    }

    /// The slab test of four lanes of box rows (`min x, max x, …`).
    #[inline(always)]
    fn test4(&self, b: [&[f32; 4]; 6], t_max32: f32) -> ([f32; 4], u32) {
        let mut tn = [self.t_min; 4];
        let mut tf = [t_max32; 4];
        for a in 0..3 {
            // Constant row indices and a select (no bounds checks on the rows).
            let (lo, hi) = (b[2 * a], b[2 * a + 1]);
            let (near, far) = if self.neg[a] { (hi, lo) } else { (lo, hi) };
            for l in 0..4 {
                let n = (near[l] - self.o_near[a]) * self.inv[a];
                let f = (far[l] - self.o_far[a]) * self.inv[a];
                // Written so that a NaN leaves the bound unchanged (maxps/minps).
                tn[l] = if n > tn[l] { n } else { tn[l] };
                tf[l] = if f < tf[l] { f } else { tf[l] };
            }
        }
        let mut mask = 0;
        for l in 0..4 {
            mask |= u32::from(tn[l] <= tf[l] * WIDEN + SLACK) << l;
        }
        (tn, mask)
    }

    /// The fallback: each child's box through pbrt's `f64` test.
    #[cold]
    #[inline(never)]
    fn test_exact<const W: usize>(
        &self,
        rb: &RayBox,
        node: &WideNode<W>,
        t_max: f64,
    ) -> ([f32; W], u32) {
        let mut tn = [0.0; W];
        let mut mask = 0;
        for (l, t) in tn.iter_mut().enumerate() {
            if node.child[l] == EMPTY {
                continue;
            }
            let e = rb.entry(&node.lane(l), self.t_min64, t_max);
            if e <= t_max {
                *t = round_down(e);
                mask |= 1 << l;
            }
        }
        (tn, mask)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Aabb, Vec3};

    #[test]
    fn node_is_128_bytes() {
        assert_eq!(std::mem::size_of::<Node4>(), 128);
        assert_eq!(std::mem::size_of::<Node8>(), 256);
    }

    fn one_box(b: Aabb) -> Node4 {
        let mut n = Node4::EMPTY;
        n.set_bounds(0, &b);
        n.child[0] = 0;
        n.count[0] = 1;
        n
    }

    fn hits(r: &Ray, n: &Node4, t_min: f64, t_max: f64) -> bool {
        let rb = RayBox4::new(r, t_min);
        rb.test(n, round_up(t_max), t_max).1 & 1 == 1
    }

    #[test]
    fn axis_parallel_ray_on_a_face_and_empty_slots() {
        let n = one_box(Aabb::new(Vec3::ZERO, Vec3::splat(1.0)));
        let r = Ray::new(Vec3::new(0.0, 0.5, -1.0), Vec3::new(0.0, 0.0, 1.0));
        assert!(hits(&r, &n, 0.0, f64::INFINITY));
        let rb = RayBox4::new(&r, 0.0);
        // Empty slots are never entered.
        assert_eq!(rb.test(&n, f32::INFINITY, f64::INFINITY).1, 1);
        let r = Ray::new(Vec3::new(-1e-9, 0.5, -1.0), Vec3::new(0.0, 0.0, 1.0));
        assert!(!hits(&r, &n, 0.0, f64::INFINITY));
        let r = Ray::new(Vec3::new(0.5, 0.5, 2.0), Vec3::new(-0.0, -0.0, -1.0));
        assert!(hits(&r, &n, 0.0, f64::INFINITY));
        assert!(!hits(&r, &n, 0.0, 0.5));
        assert!(hits(&r, &n, 1.5, 1.6));
    }

    #[test]
    fn origin_not_representable_in_f32_just_outside() {
        // The origin 1e-12 below the face z = 0.1 (not an f32): the ray along +x in
        // the plane z = 0.1 − 1e-12 misses the box [0, 1] × [0, 1] × [0.1, 1]... and
        // one just inside hits.
        let z = f64::from(0.1f32);
        let n = one_box(Aabb::new(Vec3::new(0.0, 0.0, z), Vec3::splat(1.0)));
        let out = Ray::new(Vec3::new(-1.0, 0.5, z - 1e-12), Vec3::new(1.0, 0.0, 0.0));
        let inside = Ray::new(Vec3::new(-1.0, 0.5, z + 1e-12), Vec3::new(1.0, 0.0, 0.0));
        // Conservative: the outside ray may be accepted (the origin rounds onto the
        // plane), the inside one must be.
        assert!(hits(&inside, &n, 0.0, f64::INFINITY));
        let _ = hits(&out, &n, 0.0, f64::INFINITY);
    }

    #[test]
    fn fallback_for_tiny_directions_and_negative_t_min() {
        let n = one_box(Aabb::new(Vec3::ZERO, Vec3::splat(1.0)));
        // 1/d overflows f32: the fallback must still find the box at t ≈ 0.5e40.
        let r = Ray::new(Vec3::new(-0.5, 0.5, 0.5), Vec3::new(1e-40, 0.0, 0.0));
        assert!(RayBox4::new(&r, 0.0).exact.is_some());
        assert!(hits(&r, &n, 0.0, f64::INFINITY));
        assert!(!hits(&r, &n, 0.0, 1e39));
        let r = Ray::new(Vec3::new(2.0, 0.5, 0.5), Vec3::new(1.0, 0.0, 0.0));
        assert!(hits(&r, &n, -5.0, 0.0));
    }
}
