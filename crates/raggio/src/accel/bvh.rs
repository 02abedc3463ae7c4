//! A binary BVH built with the binned surface area heuristic, flattened into one array
//! of 32-byte nodes (pbrt-v4 §7.3).
//!
//! Memory: node bounds are stored as `f32`, rounded *outward* from the `f64` boxes, so a
//! node is 24 bytes of bounds plus two `u32`s = 32 bytes, half of what `f64` bounds
//! would take. With leaves of [`MIN_LEAF_SIZE`] to [`MAX_LEAF_SIZE`] primitives a
//! build has about one node per primitive (1.05 measured on a 1.3 M-triangle mesh, 1.2
//! on random spheres), so the hierarchy costs ≈ 34–39 bytes per primitive with the
//! 4-byte index, which keeps a triangle mesh (24 bytes per triangle of shared `f64`
//! vertices and `u32` indices) under the 64-byte budget the project set. Outward
//! rounding only ever enlarges a box, so it can cost a few extra box visits, never a
//! miss.
//!
//! The ray/box slab test runs in `f64` on the `f32` bounds (exactly representable), with
//! pbrt-v4's conservative widening of the far distance by `1 + 2γ(3)` (§6.8.2, "Robust
//! Ray-Bounds Intersections"): a box the ray truly crosses is never rejected because of
//! rounding in `(b − o)/d`.

use super::Primitive;
use crate::math::{gamma, Aabb, Vec3};
use crate::ray::Ray;
use wide::f32x4;

/// The most primitives a leaf holds. Small leaves favour expensive primitives (spheres,
/// triangles in `f64`); pbrt-v4 allows up to 255 but splits as long as the SAH says so.
pub const MAX_LEAF_SIZE: usize = 4;

/// Nodes of this many primitives or fewer become leaves without consulting the SAH.
/// For a pair the SAH's two answers cost about the same (two box tests and up to two
/// primitive tests, or two primitive tests), and pairs halve the node count: that is
/// what keeps a triangle mesh and its BVH under 64 bytes per triangle.
pub const MIN_LEAF_SIZE: usize = 2;

/// Depth below which the build stops trusting the SAH and splits at the object median
/// instead. The median halves the count, so the tree is at most
/// `SAH_DEPTH + 32` deep for any `N < 2³²` — this bounds [`MAX_DEPTH`].
const SAH_DEPTH: u32 = 64;

/// The deepest a leaf can lie (the root is at depth 0), whatever the input: the fixed
/// traversal stack has this many entries, so no input can overflow it.
pub const MAX_DEPTH: usize = SAH_DEPTH as usize + 32;

/// The number of SAH bins (pbrt-v4 uses 12; 16 costs little more and finds slightly
/// better splits).
const BINS: usize = 16;

/// Nodes with at least this many primitives build their two children in parallel (and
/// bin in parallel); below it a single thread builds the whole subtree in place.
const PARALLEL_MIN: usize = 8 * 1024;

/// Builds of at most this many primitives bin all three axes at every node, as Embree
/// does; larger ones only the axis of largest centroid extent, as pbrt-v4 does. A
/// small scene's few large primitives (a room's walls, the boxes on its floor) need the
/// other axes to be told apart, and its build takes milliseconds either way; a large
/// mesh's fine triangles are split well enough along one, and binning three would make
/// its build, most of its load time, half as slow again (`docs/bvh.md`).
const ALL_AXES_MAX: usize = 1 << 16;

/// The SAH's cost of visiting a node, relative to one primitive test (pbrt-v4 §7.3.2
/// uses ½).
const TRAVERSAL_COST: f64 = 1.0;

/// Marks an interior node in [`Node::meta`]; the low bits hold the split axis.
const INTERIOR: u32 = 1 << 31;

/// One node of the flattened hierarchy: 32 bytes.
///
/// An interior node's first child is the next node in the array (depth-first order) and
/// `offset` is the index of its second child; a leaf's primitives are
/// `indices[offset .. offset + meta]`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Node {
    /// The lower corner, rounded down to `f32`.
    pub min: [f32; 3],
    /// The upper corner, rounded up to `f32`.
    pub max: [f32; 3],
    /// Second child (interior) or first primitive slot (leaf).
    pub offset: u32,
    /// `INTERIOR | axis` for an interior node, the primitive count for a leaf.
    pub meta: u32,
}

impl Node {
    /// Whether the node is a leaf.
    #[inline(always)]
    pub fn is_leaf(&self) -> bool {
        self.meta & INTERIOR == 0
    }

    /// The split axis of an interior node (0, 1, 2 = x, y, z).
    #[inline(always)]
    pub fn axis(&self) -> usize {
        (self.meta & 3) as usize
    }

    /// The node's box, widened back to `f64` (exactly).
    pub fn bounds(&self) -> Aabb {
        Aabb::new(
            Vec3::new(self.min[0].into(), self.min[1].into(), self.min[2].into()),
            Vec3::new(self.max[0].into(), self.max[1].into(), self.max[2].into()),
        )
    }
}

/// The largest `f32` not above `x` (NaN becomes −∞, so a bad box can only grow).
#[inline]
pub(crate) fn round_down(x: f64) -> f32 {
    if x.is_nan() {
        return f32::NEG_INFINITY;
    }
    // `as` rounds to nearest (and overflows to ±∞); step down once if that went up.
    let f = x as f32;
    if f64::from(f) > x {
        f.next_down()
    } else {
        f
    }
}

/// The smallest `f32` not below `x` (NaN becomes +∞).
#[inline]
pub(crate) fn round_up(x: f64) -> f32 {
    if x.is_nan() {
        return f32::INFINITY;
    }
    let f = x as f32;
    if f64::from(f) < x {
        f.next_up()
    } else {
        f
    }
}

/// `(round_down(x), round_up(x))` with one conversion: the nearest `f32` is one of
/// the two and the other is its neighbour or itself (`RayBox4::new` rounds the origin
/// both ways per ray; two separate roundings cost two conversions and four branches).
#[inline]
pub(crate) fn round_out(x: f64) -> (f32, f32) {
    let f = x as f32;
    let back = f64::from(f);
    if back == x {
        (f, f)
    } else if x.is_nan() {
        (f32::NEG_INFINITY, f32::INFINITY)
    } else if back > x {
        (f.next_down(), f)
    } else {
        (f, f.next_up())
    }
}

/// A ray prepared for many box tests: the reciprocal direction and its signs
/// (pbrt-v4 §6.8.2).
#[derive(Clone, Copy, Debug)]
pub struct RayBox {
    origin: [f64; 3],
    inv_dir: [f64; 3],
    /// Whether each direction component is negative (−0 counts, by its reciprocal −∞).
    neg: [bool; 3],
}

impl RayBox {
    /// Prepares `ray`. A zero direction component gives an infinite reciprocal; the slab
    /// test below copes with the resulting ±∞ and NaN.
    #[inline]
    pub fn new(ray: &Ray) -> RayBox {
        let o = ray.origin.to_array();
        let d = ray.direction.to_array();
        let inv_dir = [1.0 / d[0], 1.0 / d[1], 1.0 / d[2]];
        RayBox {
            origin: o,
            inv_dir,
            neg: [inv_dir[0] < 0.0, inv_dir[1] < 0.0, inv_dir[2] < 0.0],
        }
    }

    /// Whether the ray's segment `[t_min, t_max]` meets the node's closed box.
    ///
    /// For each axis the entry and exit distances come from the near and far planes
    /// (chosen by the direction's sign, so no swap). When the origin lies on a slab
    /// plane of an axis the direction is parallel to, `0 · ∞` is NaN: the comparisons
    /// below are written so that a NaN leaves the interval unchanged, which treats the
    /// ray as inside that slab — right for a closed box, and conservative. The far
    /// distance is widened by `1 + 2γ(3)` to cover the rounding of `(b − o) · (1/d)`
    /// (pbrt-v4 §6.8.2).
    #[inline(always)]
    pub fn hits(&self, node: &Node, t_min: f64, t_max: f64) -> bool {
        self.entry(node, t_min, t_max) <= t_max
    }

    /// The distance at which the segment `[t_min, t_max]` enters the node's box, or NaN
    /// when it misses (the same test as [`RayBox::hits`]). NaN rather than +∞ so that a
    /// miss fails `entry <= t_max` even when `t_max` is +∞.
    #[inline(always)]
    pub fn entry(&self, node: &Node, t_min: f64, t_max: f64) -> f64 {
        let widen = 1.0 + 2.0 * gamma(3);
        let mut t0 = t_min;
        let mut t1 = t_max;
        for a in 0..3 {
            let (near, far) = if self.neg[a] {
                (node.max[a], node.min[a])
            } else {
                (node.min[a], node.max[a])
            };
            let tn = (f64::from(near) - self.origin[a]) * self.inv_dir[a];
            let tf = (f64::from(far) - self.origin[a]) * self.inv_dir[a] * widen;
            if tn > t0 {
                t0 = tn;
            }
            if tf < t1 {
                t1 = tf;
            }
        }
        if t0 <= t1 {
            t0
        } else {
            f64::NAN
        }
    }
}

/// A bounding volume hierarchy over `N` primitives, flattened into one node array.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bvh {
    /// The nodes, root first, each interior node followed by its first child.
    nodes: Vec<Node>,
    /// The primitives' indices (into the slice the BVH was built from) in leaf order.
    indices: Vec<u32>,
}

/// A primitive as the build sees it: its box (rounded outward to `f32`), its centroid
/// and its index in the caller's slice, as three 16-byte rows that load straight into
/// SIMD registers (Wald 2007, "On fast Construction of SAH-based Bounding Volume
/// Hierarchies": the binning pass is the build's inner loop). The index rides in
/// the fourth lane of `lo`; box operations carry that lane along and ignore it. 48
/// bytes.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct PrimRef {
    /// The lower corner, then the index's bits.
    lo: [f32; 4],
    /// The upper corner, then zero.
    hi: [f32; 4],
    /// The centroid, then zero.
    c: [f32; 4],
}

impl PrimRef {
    #[inline(always)]
    fn index(&self) -> u32 {
        self.lo[3].to_bits()
    }
}

/// An `f32` box during the build, in SIMD lanes 0–2 (lane 3 is not part of the box).
///
/// `fast_min`/`fast_max` equal `f32::min`/`max` here: no lane 0–2 of a [`PrimRef`] is
/// NaN (the build maps NaN bounds to ±∞ and NaN centroids to 0).
#[derive(Clone, Copy, Debug)]
struct Box32 {
    lo: f32x4,
    hi: f32x4,
}

impl Box32 {
    const EMPTY: Box32 = Box32 {
        lo: f32x4::new([f32::INFINITY; 4]),
        hi: f32x4::new([f32::NEG_INFINITY; 4]),
    };

    #[inline(always)]
    fn grow(&mut self, lo: f32x4, hi: f32x4) {
        self.lo = self.lo.fast_min(lo);
        self.hi = self.hi.fast_max(hi);
    }

    #[inline(always)]
    fn union(mut self, o: &Box32) -> Box32 {
        self.grow(o.lo, o.hi);
        self
    }

    #[inline(always)]
    fn min(&self) -> [f32; 3] {
        let a = self.lo.to_array();
        [a[0], a[1], a[2]]
    }

    #[inline(always)]
    fn max(&self) -> [f32; 3] {
        let a = self.hi.to_array();
        [a[0], a[1], a[2]]
    }

    /// Half the surface area, in `f64` so that large boxes do not overflow (∞ or NaN
    /// only for truly infinite boxes, which the split search then ignores).
    #[inline(always)]
    fn half_area(&self) -> f64 {
        let (lo, hi) = (self.lo.to_array(), self.hi.to_array());
        let d: [f64; 3] = std::array::from_fn(|a| (f64::from(hi[a]) - f64::from(lo[a])).max(0.0));
        d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
    }
}

/// What the split search decided for a node.
enum Split {
    /// Make a leaf of all the node's primitives.
    Leaf,
    /// The first `mid` primitives (after partitioning) go to the first child. The SAH
    /// also knows both children's extents from its bins, which saves each child a pass
    /// over its primitives; the median split does not.
    At {
        mid: usize,
        axis: usize,
        children: Option<(Extent, Extent)>,
    },
}

/// Per-node statistics gathered in one pass: the node box and the centroid box.
#[derive(Clone, Copy)]
struct Extent {
    bounds: Box32,
    centroids: Box32,
}

impl Extent {
    const EMPTY: Extent = Extent {
        bounds: Box32::EMPTY,
        centroids: Box32::EMPTY,
    };

    fn of(refs: &[PrimRef]) -> Extent {
        let mut e = Extent::EMPTY;
        for r in refs {
            e.add(r);
        }
        e
    }

    #[inline(always)]
    fn add(&mut self, r: &PrimRef) {
        let c = f32x4::from(r.c);
        self.bounds.grow(f32x4::from(r.lo), f32x4::from(r.hi));
        self.centroids.grow(c, c);
    }

    fn merge(self, o: Extent) -> Extent {
        Extent {
            bounds: self.bounds.union(&o.bounds),
            centroids: self.centroids.union(&o.centroids),
        }
    }

    /// Both boxes, in parallel over chunks for large nodes. `min`/`max` are exact and
    /// order-independent, so the result does not depend on the number of threads.
    fn of_par(refs: &[PrimRef]) -> Extent {
        use rayon::prelude::*;
        if refs.len() < PARALLEL_MIN {
            return Extent::of(refs);
        }
        refs.par_chunks(PARALLEL_MIN / 2)
            .map(Extent::of)
            .reduce(|| Extent::EMPTY, Extent::merge)
    }
}

/// SAH bins along `A` axes (one, or all three): how many centroids fall in each bin
/// and their boxes.
#[derive(Clone, Copy)]
struct Bins<const A: usize> {
    count: [[u32; BINS]; A],
    extent: [[Extent; BINS]; A],
}

impl<const A: usize> Bins<A> {
    const EMPTY: Bins<A> = Bins {
        count: [[0; BINS]; A],
        extent: [[Extent::EMPTY; BINS]; A],
    };

    /// Adds `refs` to the bins, in one pass for all the binners. Bins are filled and
    /// merged in place, never returned by value: a set is a kilobyte, and most nodes
    /// are so small that copying their bins cost more than filling them.
    ///
    /// Neighbouring primitives of a mesh often fall into the same bin, and then each
    /// update waits for the one before it to reach memory; two sets of bins, for the
    /// even and the odd primitives, let two chains run side by side. Counts are
    /// integers and boxes exact `min`/`max`, so the merged bins are the same.
    fn fill(&mut self, refs: &[PrimRef], binners: &[Binner; A]) {
        if refs.len() < 32 {
            self.add(refs, binners);
            return;
        }
        let mut odd = Bins::EMPTY;
        let mut pairs = refs.chunks_exact(2);
        for pair in &mut pairs {
            self.add(&pair[..1], binners);
            odd.add(&pair[1..], binners);
        }
        self.add(pairs.remainder(), binners);
        self.merge(&odd);
    }

    #[inline(always)]
    fn add(&mut self, refs: &[PrimRef], binners: &[Binner; A]) {
        for r in refs {
            for (k, binner) in binners.iter().enumerate() {
                let i = binner.bin(r);
                self.count[k][i] += 1;
                self.extent[k][i].add(r);
            }
        }
    }

    fn merge(&mut self, o: &Bins<A>) {
        for k in 0..A {
            for i in 0..BINS {
                self.count[k][i] += o.count[k][i];
                self.extent[k][i] = self.extent[k][i].merge(o.extent[k][i]);
            }
        }
    }

    /// The bins of `refs`, in parallel over chunks for large nodes. Integer counts and
    /// exact `min`/`max`: independent of how the work was split.
    fn fill_par(&mut self, refs: &[PrimRef], binners: &[Binner; A]) {
        use rayon::prelude::*;
        if refs.len() < PARALLEL_MIN {
            return self.fill(refs, binners);
        }
        let parts: Vec<Bins<A>> = refs
            .par_chunks(PARALLEL_MIN / 2)
            .map(|c| {
                let mut b = Bins::EMPTY;
                b.fill(c, binners);
                b
            })
            .collect();
        for p in &parts {
            self.merge(p);
        }
    }

    /// The cheapest boundary of any binner's axis: its `(cost, bin)`
    /// ([`Bins::best_boundary`]), binner, and the extents of the primitives on either
    /// side of it; on a tie the earlier binner, and binner `first` when no boundary
    /// has primitives on both sides.
    fn best(&self, binners: [Binner; A], first: usize) -> ((f64, usize), Binner, (Extent, Extent)) {
        let mut best = ((f64::INFINITY, 0), first);
        for k in 0..A {
            let b = self.best_boundary(k);
            if b.0 < best.0 .0 {
                best = (b, k);
            }
        }
        let (cost, k) = best;
        let (mut below, mut above) = (Extent::EMPTY, Extent::EMPTY);
        for (i, (e, &c)) in self.extent[k].iter().zip(&self.count[k]).enumerate() {
            if c == 0 {
                continue;
            }
            if i <= cost.1 {
                below = below.merge(*e);
            } else {
                above = above.merge(*e);
            }
        }
        (cost, binners[k], (below, above))
    }

    /// The cheapest boundary of binner `k`'s axis by the SAH: `(Σ count · half area,
    /// bin)`, the boundary after `bin`; an infinite cost when no boundary has
    /// primitives on both sides.
    fn best_boundary(&self, k: usize) -> (f64, usize) {
        let (count, extent) = (&self.count[k], &self.extent[k]);
        // Only the boundaries just after a non-empty bin are looked at. Any other has
        // the same primitives on each side, so the same cost, as the boundary after
        // the last non-empty bin before it (or none below it), which comes first and
        // wins the tie: the same answer, and small nodes (most of them) sweep a few
        // bins instead of all of them.
        let mut used = [0usize; BINS];
        let mut m = 0;
        for (i, &c) in count.iter().enumerate() {
            used[m] = i;
            m += usize::from(c != 0);
        }
        let used = &used[..m];
        // Sweep from the right for the boxes and counts above each boundary.
        let mut above_area = [0.0f64; BINS];
        let mut above_count = [0u32; BINS];
        let mut acc = Box32::EMPTY;
        let mut cnt = 0;
        for (j, &i) in used.iter().enumerate().skip(1).rev() {
            acc = acc.union(&extent[i].bounds);
            cnt += count[i];
            above_area[j] = acc.half_area();
            above_count[j] = cnt;
        }
        let mut best = (f64::INFINITY, 0);
        let mut acc = Box32::EMPTY;
        let mut cnt = 0;
        for (j, &i) in used.iter().enumerate().take(m.saturating_sub(1)) {
            acc = acc.union(&extent[i].bounds);
            cnt += count[i];
            let (ca, cb) = (cnt, above_count[j + 1]);
            let cost = f64::from(ca) * acc.half_area() + f64::from(cb) * above_area[j + 1];
            // `<` is false for NaN (infinite boxes): such boundaries are never chosen.
            if cost < best.0 {
                best = (cost, i);
            }
        }
        best
    }
}

/// Maps a centroid coordinate to its bin (pbrt-v4 §7.3.2's bucket formula).
#[derive(Clone, Copy)]
struct Binner {
    axis: usize,
    min: f64,
    scale: f64,
}

impl Binner {
    #[inline(always)]
    fn bin(&self, r: &PrimRef) -> usize {
        // `as usize` saturates (and maps NaN to 0), so the index is always in range.
        (((f64::from(r.c[self.axis]) - self.min) * self.scale) as usize).min(BINS - 1)
    }

    /// `bin(r) <= split` for a split boundary (`split < BINS − 1`), without the
    /// float-to-integer conversion: `⌊v⌋ ≤ s ⇔ v < s + 1` for `v ≥ 0`, and a negative `v`
    /// is bin 0 on both sides. `v` is never NaN: centroids and the bin origin are finite
    /// and the scale is finite and positive, so `v` is finite too.
    #[inline(always)]
    fn at_most(&self, r: &PrimRef, split: usize) -> bool {
        (f64::from(r.c[self.axis]) - self.min) * self.scale < (split + 1) as f64
    }
}

/// Moves the primitives for which `front` holds to the front of `refs`, in place, and
/// returns how many there are; deterministic, the order within either part is not
/// otherwise specified (the build's boxes and leaves depend only on which primitives
/// go where). Branch-free: which side a primitive goes to is a coin toss for the
/// branch predictor, and the cyclic Lomuto partition of Rust's own sort (after Orson
/// Peters and Lukas Bergdoll, `core::slice::sort`) moves every element with two copies
/// and no branch on the outcome.
fn partition(refs: &mut [PrimRef], front: impl Fn(&PrimRef) -> bool) -> usize {
    let Some(&first) = refs.first() else {
        return 0;
    };
    // `refs[0]` is held aside, leaving a gap. Invariant before step `r`: the first `k`
    // slots hold the front primitives of `refs[1..r]`, slots `k..r − 1` the others,
    // and the gap is at `r − 1`.
    let mut gap = 0;
    let mut k = 0;
    for r in 1..refs.len() {
        let e = refs[r];
        let is_front = front(&e);
        refs[gap] = refs[k];
        refs[k] = e;
        gap = r;
        k += usize::from(is_front);
    }
    refs[gap] = refs[k];
    refs[k] = first;
    k + usize::from(front(&first))
}

/// Splits `refs` into halves at the object median along `axis` (by centroid, ties
/// broken by index so the order does not depend on the input order's accidents).
fn median_split(refs: &mut [PrimRef], axis: usize) -> Split {
    let mid = refs.len() / 2;
    refs.select_nth_unstable_by(mid, |a, b| {
        a.c[axis]
            .total_cmp(&b.c[axis])
            .then(a.index().cmp(&b.index()))
    });
    Split::At {
        mid,
        axis,
        children: None,
    }
}

/// Chooses how to split a node (pbrt-v4 §7.3.2): [`BINS`] buckets on the axis of
/// largest centroid extent, or with `all_axes` on every axis along which the centroids
/// spread (Embree's way, see [`ALL_AXES_MAX`]), the cheapest of the bucket boundaries
/// by the SAH, or a leaf when that is cheaper and small enough. The widest axis alone
/// cannot separate a room's floor from the boxes standing on it (the floor is wide,
/// the split it needs is vertical): such leaves mix far-apart primitives that every
/// ray then tests. Falls back to the median when the centroids
/// cannot be binned (all equal, or spread over an infinite range) or past
/// [`SAH_DEPTH`].
fn choose_split(refs: &mut [PrimRef], extent: &Extent, depth: u32, all_axes: bool) -> Split {
    let n = refs.len();
    if n <= MIN_LEAF_SIZE {
        return Split::Leaf;
    }
    let c = Centroids::of(extent);
    let widest = c.widest;
    if c.binner(widest).scale == 0.0 {
        // Every centroid is the same point (or the spread is infinite): no plane
        // separates them. Small sets make a leaf, larger ones halve by count so the
        // depth stays logarithmic.
        return if n <= MAX_LEAF_SIZE {
            Split::Leaf
        } else {
            median_split(refs, widest)
        };
    }
    if depth >= SAH_DEPTH {
        return median_split(refs, widest);
    }
    let (best, binner, (below, above)) = if all_axes {
        let binners = [0, 1, 2].map(|a| c.binner(a));
        let mut bins = Bins::EMPTY;
        bins.fill_par(refs, &binners);
        bins.best(binners, widest)
    } else {
        let binner = c.binner(widest);
        let mut bins = Bins::EMPTY;
        bins.fill_par(refs, &[binner]);
        bins.best([binner], 0)
    };
    let axis = binner.axis;
    let parent_area = extent.bounds.half_area();
    let split_cost = TRAVERSAL_COST + best.0 / parent_area;
    if n <= MAX_LEAF_SIZE && !(split_cost < n as f64) {
        return Split::Leaf;
    }
    if !best.0.is_finite() || !(parent_area > 0.0) || !parent_area.is_finite() {
        // The SAH is undefined here (degenerate or infinite boxes); split by count.
        return median_split(refs, axis);
    }
    // Partition: bins 0..=best.1 to the front.
    let split_bin = best.1;
    let i = partition(refs, |r| binner.at_most(r, split_bin));
    if i == 0 || i == n {
        // Cannot happen when the counts above were nonzero, but never make an empty
        // child.
        return median_split(refs, axis);
    }
    Split::At {
        mid: i,
        axis,
        children: Some((below, above)),
    }
}

/// What the split search needs of a node's centroids: their box's low corner, its
/// extent per axis and the axis of largest extent (the first of equals).
struct Centroids {
    min: [f32; 3],
    spread: [f64; 3],
    widest: usize,
}

impl Centroids {
    fn of(extent: &Extent) -> Centroids {
        let (min, max) = (extent.centroids.min(), extent.centroids.max());
        let spread: [f64; 3] = std::array::from_fn(|a| f64::from(max[a]) - f64::from(min[a]));
        let mut widest = 0;
        for a in 1..3 {
            if spread[a] > spread[widest] {
                widest = a;
            }
        }
        Centroids {
            min,
            spread,
            widest,
        }
    }

    /// The binner of the centroids' range along `axis`. An axis along which the
    /// centroids do not spread gets a binner of scale 0: every primitive in its bin 0,
    /// so no boundary of it has primitives on both sides.
    fn binner(&self, axis: usize) -> Binner {
        let spread = self.spread[axis];
        let scale = BINS as f64 / spread;
        if spread > 0.0 && scale.is_finite() && scale > 0.0 {
            Binner {
                axis,
                min: f64::from(self.min[axis]),
                scale,
            }
        } else {
            Binner {
                axis,
                min: 0.0,
                scale: 0.0,
            }
        }
    }
}

fn leaf(bounds: &Box32, first: usize, count: usize) -> Node {
    Node {
        min: bounds.min(),
        max: bounds.max(),
        offset: first as u32,
        meta: count as u32,
    }
}

fn interior(bounds: &Box32, second: usize, axis: usize) -> Node {
    Node {
        min: bounds.min(),
        max: bounds.max(),
        offset: second as u32,
        meta: INTERIOR | axis as u32,
    }
}

/// Builds the subtree of `refs` (which start at slot `base` of the final index array)
/// depth-first into `out`, on the current thread.
fn build_serial(
    refs: &mut [PrimRef],
    extent: Option<Extent>,
    base: usize,
    depth: u32,
    all_axes: bool,
    out: &mut Vec<Node>,
) {
    let extent = extent.unwrap_or_else(|| Extent::of(refs));
    match choose_split(refs, &extent, depth, all_axes) {
        Split::Leaf => out.push(leaf(&extent.bounds, base, refs.len())),
        Split::At {
            mid,
            axis,
            children,
        } => {
            let me = out.len();
            out.push(interior(&extent.bounds, 0, axis));
            let (a, b) = refs.split_at_mut(mid);
            let (ea, eb) = children.unzip();
            build_serial(a, ea, base, depth + 1, all_axes, out);
            let second = out.len();
            build_serial(b, eb, base + mid, depth + 1, all_axes, out);
            out[me].offset = second as u32;
        }
    }
}

/// A subtree built by [`build_parallel`]: a flat array from a serial build, or a node
/// over two subtrees built in parallel. The pieces are joined once, by [`flatten`], so
/// that no node is copied more than once however deep the parallel levels go.
enum Subtree {
    /// Nodes in depth-first order, child links relative to the array's start.
    Flat(Vec<Node>),
    /// An interior node (its second-child link is set by [`flatten`]) and its children.
    Split(Node, Box<(Subtree, Subtree)>),
}

/// Builds the subtree of `refs` with the two children in parallel ([`rayon::join`]) while
/// nodes are large. The parts are joined in a fixed order by [`flatten`], so the result
/// is the same for any number of threads.
fn build_parallel(
    refs: &mut [PrimRef],
    extent: Option<Extent>,
    base: usize,
    depth: u32,
    all_axes: bool,
) -> Subtree {
    let n = refs.len();
    if n < PARALLEL_MIN {
        // A binary tree of `n` leaves or fewer has fewer than `2n` nodes; reserving that
        // (address space only, until written) saves growing and copying the array.
        let mut out = Vec::with_capacity(2 * n);
        build_serial(refs, extent, base, depth, all_axes, &mut out);
        return Subtree::Flat(out);
    }
    let extent = extent.unwrap_or_else(|| Extent::of_par(refs));
    match choose_split(refs, &extent, depth, all_axes) {
        Split::Leaf => Subtree::Flat(vec![leaf(&extent.bounds, base, n)]),
        Split::At {
            mid,
            axis,
            children,
        } => {
            let (a, b) = refs.split_at_mut(mid);
            let (ea, eb) = children.unzip();
            let pair = rayon::join(
                || build_parallel(a, ea, base, depth + 1, all_axes),
                || build_parallel(b, eb, base + mid, depth + 1, all_axes),
            );
            Subtree::Split(interior(&extent.bounds, 0, axis), Box::new(pair))
        }
    }
}

/// The number of nodes of a subtree.
fn count(t: &Subtree) -> usize {
    match t {
        Subtree::Flat(v) => v.len(),
        Subtree::Split(_, pair) => 1 + count(&pair.0) + count(&pair.1),
    }
}

/// Appends a subtree in depth-first order, moving its child links by where it lands.
fn flatten(t: Subtree, out: &mut Vec<Node>) {
    match t {
        Subtree::Flat(sub) => {
            let shift = out.len() as u32;
            out.extend(sub.iter().map(|n| {
                let mut n = *n;
                if !n.is_leaf() {
                    n.offset += shift;
                }
                n
            }));
        }
        Subtree::Split(node, pair) => {
            let me = out.len();
            out.push(node);
            let (a, b) = *pair;
            flatten(a, out);
            out[me].offset = out.len() as u32;
            flatten(b, out);
        }
    }
}

impl Bvh {
    /// Builds the hierarchy over `prims` with the binned SAH (pbrt-v4 §7.3).
    ///
    /// Work runs on the current rayon pool (call inside `ThreadPool::install` to choose
    /// one; outside any pool rayon uses its global one). The result is identical for any
    /// number of threads. Panics only if there are 2³² primitives or more.
    pub fn build<P: Primitive + Sync>(prims: &[P]) -> Bvh {
        use rayon::prelude::*;
        assert!(u32::try_from(prims.len()).is_ok(), "too many primitives");
        if prims.is_empty() {
            return Bvh::default();
        }
        let mut refs: Vec<PrimRef> = prims
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let (b, c) = p.bounds_and_centroid();
                // Clamped so that the centroid box is finite unless the input is wild;
                // an unusable spread only makes the build split by count.
                let cf = |x: f64| {
                    if x.is_nan() {
                        0.0
                    } else {
                        (x as f32).clamp(f32::MIN, f32::MAX)
                    }
                };
                PrimRef {
                    lo: [
                        round_down(b.min.x),
                        round_down(b.min.y),
                        round_down(b.min.z),
                        f32::from_bits(i as u32),
                    ],
                    hi: [round_up(b.max.x), round_up(b.max.y), round_up(b.max.z), 0.0],
                    c: [cf(c.x), cf(c.y), cf(c.z), 0.0],
                }
            })
            .collect();
        let all_axes = refs.len() <= ALL_AXES_MAX;
        let tree = build_parallel(&mut refs, None, 0, 0, all_axes);
        let mut nodes = Vec::with_capacity(count(&tree));
        flatten(tree, &mut nodes);
        let indices = refs.iter().map(PrimRef::index).collect();
        Bvh { nodes, indices }
    }

    /// The flattened nodes, root first.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The primitive indices in leaf order.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// The number of primitives.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether there are no primitives.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// The box around everything, or `None` when empty.
    pub fn bounds(&self) -> Option<Aabb> {
        self.nodes.first().map(Node::bounds)
    }

    /// Bytes of heap the hierarchy uses (nodes and indices), for memory reports.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.indices.capacity() * std::mem::size_of::<u32>()
    }

    /// The depth of the deepest leaf (0 for a lone root leaf or an empty hierarchy).
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(0usize, 0usize)];
        if self.nodes.is_empty() {
            return 0;
        }
        while let Some((i, d)) = stack.pop() {
            deepest = deepest.max(d);
            let n = &self.nodes[i];
            if !n.is_leaf() {
                stack.push((i + 1, d + 1));
                stack.push((n.offset as usize, d + 1));
            }
        }
        deepest
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_is_32_bytes() {
        assert_eq!(std::mem::size_of::<Node>(), 32);
    }

    #[test]
    fn rounding_is_outward() {
        for x in [0.1, -0.1, 1e-300, -1e-300, 1e39, -1e39, 3.0, 1.0 / 3.0] {
            assert!(f64::from(round_down(x)) <= x, "{x}");
            assert!(f64::from(round_up(x)) >= x, "{x}");
        }
        // Exactly representable values stay.
        assert_eq!(round_down(0.5), 0.5);
        assert_eq!(round_up(0.5), 0.5);
        // Tight: an inexact value is bracketed by adjacent f32s.
        for x in [0.1, -0.1, 1.0 / 3.0, 1e-300] {
            assert_eq!(round_down(x).next_up(), round_up(x), "{x}");
        }
    }

    proptest::proptest! {
        /// `round_out` is `(round_down, round_up)` bit for bit: on any bits (NaN,
        /// ±∞, subnormals, beyond the `f32` range) and on the `f32` values themselves.
        #[test]
        fn round_out_is_both_roundings(bits in proptest::num::u64::ANY, g in proptest::num::f32::ANY) {
            for x in [f64::from_bits(bits), f64::from(g)] {
                let (lo, hi) = round_out(x);
                proptest::prop_assert_eq!(lo.to_bits(), round_down(x).to_bits(), "{}", x);
                proptest::prop_assert_eq!(hi.to_bits(), round_up(x).to_bits(), "{}", x);
            }
        }
    }

    proptest::proptest! {
        /// The partition's test is the binning's `bin(r) <= split`, for every split
        /// boundary, on centroids anywhere in the `f32` range and bins of any width: the
        /// two must agree or the partition would not match the bins' counts.
        #[test]
        fn partition_test_is_the_bin_comparison(
            c in proptest::num::f32::NORMAL | proptest::num::f32::SUBNORMAL | proptest::num::f32::ZERO,
            lo in proptest::num::f32::NORMAL | proptest::num::f32::ZERO,
            spread in proptest::num::f32::POSITIVE,
        ) {
            let scale = BINS as f64 / f64::from(spread);
            proptest::prop_assume!(scale.is_finite());
            let binner = Binner { axis: 1, min: f64::from(lo), scale };
            let r = PrimRef { lo: [0.0; 4], hi: [0.0; 4], c: [0.0, c, 0.0, 0.0] };
            for split in 0..BINS - 1 {
                proptest::prop_assert_eq!(binner.at_most(&r, split), binner.bin(&r) <= split);
            }
        }
    }

    /// A primitive for the tests below: index `i`, centroid and box on `x` at `x`.
    fn prim(i: u32, x: f32) -> PrimRef {
        PrimRef {
            lo: [x - 1.0, 0.0, 0.0, f32::from_bits(i)],
            hi: [x + 1.0, 1.0, 1.0, 0.0],
            c: [x, 0.5, 0.5, 0.0],
        }
    }

    proptest::proptest! {
        /// The branch-free partition puts exactly the primitives that pass in front,
        /// each primitive once, and counts them right: on any lengths (empty, one)
        /// and any pattern.
        #[test]
        fn partition_moves_every_primitive_once_to_its_side(
            xs in proptest::collection::vec(0u8..8, 0..200),
            cut in 0u8..9,
        ) {
            let mut refs: Vec<PrimRef> =
                xs.iter().enumerate().map(|(i, &x)| prim(i as u32, f32::from(x))).collect();
            let front = |r: &PrimRef| r.c[0] < f32::from(cut);
            let k = partition(&mut refs, front);
            proptest::prop_assert_eq!(k, xs.iter().filter(|&&x| x < cut).count());
            proptest::prop_assert!(refs[..k].iter().all(front));
            proptest::prop_assert!(!refs[k..].iter().any(front));
            let mut seen: Vec<u32> = refs.iter().map(PrimRef::index).collect();
            seen.sort_unstable();
            proptest::prop_assert_eq!(seen, (0..xs.len() as u32).collect::<Vec<_>>());
            for r in &refs {
                proptest::prop_assert_eq!(r.c[0], f32::from(xs[r.index() as usize]));
            }
        }

        /// The sweep over non-empty bins only picks what the sweep over every boundary
        /// (the reference, kept here) picks: the same cost bit for bit and the same
        /// bin, ties included. The centroids sit on few distinct values, so bins are
        /// often empty and costs often tie.
        #[test]
        fn the_sparse_sweep_is_the_full_sweep(
            xs in proptest::collection::vec((0u8..16, 0u8..3), 0..40),
        ) {
            let refs: Vec<PrimRef> = xs
                .iter()
                .enumerate()
                .map(|(i, &(x, w))| {
                    let mut r = prim(i as u32, f32::from(x));
                    r.hi[1] = 1.0 + f32::from(w);
                    r
                })
                .collect();
            let binner = Binner { axis: 0, min: 0.0, scale: 1.0 };
            let mut bins = Bins::<1>::EMPTY;
            bins.fill(&refs, &[binner]);
            let (count, extent) = (&bins.count[0], &bins.extent[0]);
            let mut want = (f64::INFINITY, 0);
            for i in 0..BINS - 1 {
                let (mut below, mut above) = (Box32::EMPTY, Box32::EMPTY);
                let (mut ca, mut cb) = (0, 0);
                for j in 0..BINS {
                    if j <= i {
                        below = below.union(&extent[j].bounds);
                        ca += count[j];
                    } else {
                        above = above.union(&extent[j].bounds);
                        cb += count[j];
                    }
                }
                if ca == 0 || cb == 0 {
                    continue;
                }
                let cost = f64::from(ca) * below.half_area() + f64::from(cb) * above.half_area();
                if cost < want.0 {
                    want = (cost, i);
                }
            }
            let got = bins.best_boundary(0);
            proptest::prop_assert_eq!((got.0.to_bits(), got.1), (want.0.to_bits(), want.1));
        }

        /// Bins filled in two interleaved sets (long runs) are the bins filled one
        /// primitive at a time.
        #[test]
        fn two_sets_of_bins_are_one(xs in proptest::collection::vec(0u8..16, 0..100)) {
            let refs: Vec<PrimRef> =
                xs.iter().enumerate().map(|(i, &x)| prim(i as u32, f32::from(x))).collect();
            let binner = Binner { axis: 0, min: 0.0, scale: 1.0 };
            let mut two = Bins::<1>::EMPTY;
            two.fill(&refs, &[binner]);
            let mut one = Bins::<1>::EMPTY;
            for r in &refs {
                one.add(std::slice::from_ref(r), &[binner]);
            }
            proptest::prop_assert_eq!(one.count, two.count);
            for (a, b) in one.extent[0].iter().zip(&two.extent[0]) {
                for (p, q) in [(&a.bounds, &b.bounds), (&a.centroids, &b.centroids)] {
                    proptest::prop_assert_eq!((p.min(), p.max()), (q.min(), q.max()));
                }
            }
        }
    }

    #[test]
    fn slab_test_axis_parallel_ray_on_a_face() {
        let node = Node {
            min: [0.0; 3],
            max: [1.0; 3],
            offset: 0,
            meta: 1,
        };
        // Origin on the x = 0 face, direction parallel to it: 0 · ∞ = NaN, still a hit.
        let r = Ray::new(Vec3::new(0.0, 0.5, -1.0), Vec3::new(0.0, 0.0, 1.0));
        assert!(RayBox::new(&r).hits(&node, 0.0, f64::INFINITY));
        // The same on the z = 0 face, with the NaN on the last axis tested.
        let r = Ray::new(Vec3::new(-1.0, 0.5, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert!(RayBox::new(&r).hits(&node, 0.0, f64::INFINITY));
        assert_eq!(RayBox::new(&r).entry(&node, 0.0, f64::INFINITY), 1.0);
        // Just outside the face, parallel: a miss.
        let r = Ray::new(Vec3::new(-1e-9, 0.5, -1.0), Vec3::new(0.0, 0.0, 1.0));
        assert!(!RayBox::new(&r).hits(&node, 0.0, f64::INFINITY));
        // −0 components behave like +0.
        let r = Ray::new(Vec3::new(0.5, 0.5, 2.0), Vec3::new(-0.0, -0.0, -1.0));
        assert!(RayBox::new(&r).hits(&node, 0.0, f64::INFINITY));
        // Segment ending before the box: a miss; starting inside: a hit.
        assert!(!RayBox::new(&r).hits(&node, 0.0, 0.5));
        assert!(RayBox::new(&r).hits(&node, 1.5, 1.6));
    }
}
