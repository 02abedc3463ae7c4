//! The triangle-mesh accelerator: an eight-wide BVH ([`MeshNode`]) collapsed from the binned
//! SAH binary [`Bvh`], with its triangles in leaf order, traversed near-first with the
//! conservative `f32` box test of [`super::wide`] and intersected with the `f64`
//! watertight test of [`crate::mesh::watertight`] (Woop, Benthin and Wald 2013), so every
//! hit is bit-identical to the brute-force reference [`TriangleMesh::intersect_brute`].
//!
//! Collapsing (Wald, Benthin and Boulos, "Getting Rid of Packets", *IEEE RT* 2008; the
//! usual way Embree and pbrt-style builders make wide trees): each wide node takes a
//! binary node's two children and repeatedly replaces the interior child of largest
//! surface area by its own two children, until it has [`WIDTH`] or only leaves are left.
//! The binary build is parallel and deterministic for any thread count, and so is the
//! collapse: large subtrees collapse in parallel into arrays of their own, joined in
//! the order one thread would have written them.
//!
//! The same tree is the scene's accelerator ([`MeshAccel::build_scene`]): the triangles
//! of several meshes, numbered by key, and custom primitives (any bounded shape, an
//! instance with its own hierarchy inside) whose tests the owner supplies through
//! [`Customs`]; so one traversal, and one ray setup, serves the whole scene, as in
//! Embree's scenes and pbrt-v4's aggregate (§7.1.4).
//!
//! Batches of rays ([`MeshAccel::nearest_many_with`], [`MeshAccel::any_many_with`]) go
//! through the tree eight coherent rays at a time (`mesh_accel/packet.rs`), with the
//! same hits.

use super::bvh::{round_up, Node, MAX_DEPTH};
#[cfg(target_arch = "x86_64")]
use super::tri_avx::{Quad, RayTri4};
use super::wide::{fast_limit, RayBox4, WideNode, EMPTY};
#[cfg(target_arch = "x86_64")]
use super::wide_avx::{below, setup, RayBox8, Setup};
use super::{Bvh, Primitive};
use crate::math::{Aabb, Point3};
use crate::mesh::{RayTri, TriangleMesh};
use crate::ray::Ray;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};

#[cfg(target_arch = "x86_64")]
mod packet;

/// The branching factor of the tree.
pub const WIDTH: usize = 8;

/// The tree's nodes.
pub type MeshNode = WideNode<WIDTH>;

/// The traversal stack's size: at most `WIDTH − 1` siblings are pushed per level (all
/// `WIDTH` children at the deepest one, for `any`) and the wide tree is no deeper than
/// the binary one ([`MAX_DEPTH`]).
const STACK: usize = (WIDTH - 1) * MAX_DEPTH + WIDTH;

/// The stack of the usual traversal. A ray that would push more entries starts again
/// with the [`STACK`]-sized array, which visits the same nodes in the same order, so
/// the hit does not change. The benchmark's 4 M rays against 1.3 M triangles push at
/// most 17 entries (coherent and random alike); 32 entries are zeroed with a dozen
/// stores, where the 64 before took a `memset` call (56 instructions a ray, 3 % of a
/// coherent ray's, callgrind) and the full 3.5 kB array measurably more.
const SMALL_STACK: usize = 32;

/// A traversal ran out of stack.
struct Overflow;

/// The number of rays that restarted with the full stack (for the tests).
#[cfg(test)]
static RESTARTS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

#[cfg(test)]
thread_local! {
    /// The number of per-ray setups on this thread, one per query of a non-empty tree
    /// (for the tests; per thread, so that tests running alongside do not count).
    pub(crate) static SETUPS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// An eight-wide BVH over the triangles of one [`TriangleMesh`], with its own copy of
/// the vertices, so queries need only the ray.
///
/// # Leaves
///
/// A leaf child `(offset, shape)` of a `MeshNode` is a run of *tables* in `leaves`
/// starting at `offset`, which hold its triangles in leaf order. A table is
/// consecutive triangles over at most `TABLE_VERTICES` = 8 distinct vertices, in
/// *quads* of up to `QUAD_LANES` = 4 (all full but the last): per quad three corner
/// words (word `j`, byte `k`: the vertex of corner `j` of triangle `k`, in the byte's
/// low three bits) and its triangles' numbers in the mesh; then the vertices' positions
/// as three rows (`v` x, `v` y, `v` z: the mesh's exact `f32` bits). The table's
/// triangle and vertex counts and whether it is the leaf's last live in the spare high
/// bits of its first corner word (`table_header`), and those of the first table also
/// in the node's `count` byte (`leaf_shape`), so that the traversal can load the
/// first table's rows without waiting for its first word. A shared vertex is thus
/// stored once per table, and a leaf is one contiguous run of memory (two or three
/// cache lines) instead of an index triple plus three scattered vertex reads per
/// triangle; the AVX2 traversal tests a quad's four triangles at once
/// (`accel/tri_avx.rs`), gathering their corners from the rows with one permutation
/// each. The copies carry the mesh's exact `f32` bits, so the
/// intersection, and watertightness, are unchanged. `leaves` ends with `TABLE_SPAN`
/// spare words, so that a row can always be read as eight words and a table as
/// `TABLE_SPAN`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshAccel {
    /// The nodes, root first.
    nodes: Vec<MeshNode>,
    /// The leaf blocks, in leaf order.
    leaves: Vec<u32>,
    /// The number of triangles.
    len: usize,
    /// The number of custom primitives.
    customs: usize,
    /// Whether queries take the AVX2 traversal ([`MeshAccel::set_avx2`]).
    avx2: bool,
}

/// The most triangles a quad of a leaf table holds (the four `f64` lanes of an AVX2
/// register).
pub const QUAD_LANES: usize = 4;

/// The most distinct vertices a leaf table holds (the eight `f32` lanes one `vpermps`
/// gathers from).
pub const TABLE_VERTICES: usize = 8;

/// The most triangles a leaf table holds (four bits of its header).
const TABLE_TRIANGLES: usize = 16;

/// The words a table's last row, read as eight words, reaches past the table's end.
const ROW_PAD: usize = TABLE_VERTICES - 1;

/// The spare words at the end of `leaves`, and the span the AVX2 path reads a table
/// as: at least the largest table (`table_words(TABLE_TRIANGLES, TABLE_VERTICES)` =
/// 52 words) and its `ROW_PAD`.
const TABLE_SPAN: usize = 64;

/// The triangles and vertices of the leaf table whose first word is `w`, and whether
/// it is the leaf's last: bits 3–6 hold the triangles − 1, bits 11–13 the vertices − 1,
/// bit 19 the last flag (spare high bits of the first three corner bytes, which the
/// permutation ignores and the scalar test masks off).
#[inline(always)]
fn table_header(w: u32) -> (usize, usize, bool) {
    (
        ((w >> 3) & 15) as usize + 1,
        ((w >> 11) & 7) as usize + 1,
        w & (1 << 19) != 0,
    )
}

/// The first table's [`table_header`] from a leaf child's `count` byte: bits 0–2 the
/// triangles − 1 (a leaf has at most [`LEAF_MAX`] = 8), bits 3–5 the vertices − 1, bit
/// 6 the last flag; bit 7 is always set, so that a leaf's byte is never 0.
#[inline(always)]
fn leaf_shape(b: u8) -> (usize, usize, bool) {
    (
        usize::from(b & 7) + 1,
        usize::from((b >> 3) & 7) + 1,
        b & 64 != 0,
    )
}

/// The words of a table of `n` triangles over `nv` vertices.
#[inline(always)]
const fn table_words(n: usize, nv: usize) -> usize {
    3 * n.div_ceil(QUAD_LANES) + n + 3 * nv
}

/// A hit as the queries return it: `t`, the triangle, its barycentrics `(b0, b1, b2)`.
type Hit = (f64, u32, [f64; 3]);

/// The triangles of one mesh as [`MeshAccel::build_scene`] takes them: the mesh, in
/// world space, and the key of its first triangle (triangle `t` gets key `key + t`).
#[derive(Clone, Copy, Debug)]
pub struct MeshPart<'a> {
    /// The mesh.
    pub mesh: &'a TriangleMesh,
    /// The key of its triangle 0.
    pub key: u32,
}

/// The custom primitives of an accelerator: bounded shapes that the tree holds by
/// number (in leaf order, [`MeshAccel::build_scene`]) and whose tests its owner
/// supplies. A hit reports a *key*: on an exact tie in `t` the smaller key wins, for
/// triangles and custom primitives alike (pbrt-v4's aggregate has no such rule; it
/// is what keeps a world's "first object wins" across one tree).
pub trait Customs {
    /// Whether there may be any: `false` compiles the custom tests away.
    const SOME: bool = true;

    /// How many there are.
    fn count(&self) -> u32;

    /// The nearest hit of primitive `k` in `[t_min, t_max]`: `(t, key, part)`.
    fn nearest(&self, k: u32, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, u32, u32)>;

    /// Whether primitive `k` is hit in `[t_min, t_max]`.
    fn occludes(&self, k: u32, ray: &Ray, t_min: f64, t_max: f64) -> bool;
}

/// No custom primitives: a mesh's own accelerator.
#[derive(Clone, Copy, Debug)]
pub struct NoCustoms;

impl Customs for NoCustoms {
    const SOME: bool = false;

    fn count(&self) -> u32 {
        0
    }

    fn nearest(&self, _: u32, _: &Ray, _: f64, _: f64) -> Option<(f64, u32, u32)> {
        None
    }

    fn occludes(&self, _: u32, _: &Ray, _: f64, _: f64) -> bool {
        false
    }
}

/// The second barycentric a custom primitive's hit carries (the first is its part):
/// never a triangle's, whose barycentrics are not negative.
pub const CUSTOM_HIT: f64 = -1.0;

/// What the build reads: the meshes' triangles (primitive numbers `0..tris`, mesh by
/// mesh), then the custom boxes.
struct Source<'a> {
    meshes: &'a [MeshPart<'a>],
    /// The first primitive number of each mesh, and the total.
    tri_start: Vec<u32>,
    /// The first global vertex number of each mesh (vertex identity in a leaf table).
    vert_start: Vec<u64>,
    customs: &'a [Aabb],
}

/// A primitive as a leaf table stores it.
#[derive(Clone, Copy)]
enum Item {
    /// A triangle: its corners' global vertex numbers and positions, and its key.
    Tri([u64; 3], [[f32; 3]; 3], u32),
    /// A custom primitive, by its number in the build's list.
    Custom(u32),
}

impl<'a> Source<'a> {
    fn new(meshes: &'a [MeshPart<'a>], customs: &'a [Aabb]) -> Source<'a> {
        let mut tri_start = vec![0u32];
        let mut vert_start = vec![0u64];
        for m in meshes {
            let t = tri_start.last().copied().unwrap_or(0) as usize + m.mesh.triangle_count();
            tri_start.push(u32::try_from(t).expect("fewer than 2³² triangles"));
            let v = vert_start.last().copied().unwrap_or(0) + m.mesh.positions().len() as u64;
            vert_start.push(v);
        }
        Source {
            meshes,
            tri_start,
            vert_start,
            customs,
        }
    }

    fn triangles(&self) -> usize {
        self.tri_start.last().copied().unwrap_or(0) as usize
    }

    fn len(&self) -> usize {
        self.triangles() + self.customs.len()
    }

    /// Mesh and triangle of primitive `p < triangles()`.
    #[inline]
    fn tri(&self, p: usize) -> (usize, usize) {
        let m = if self.meshes.len() == 1 {
            0
        } else {
            self.tri_start.partition_point(|&s| s as usize <= p) - 1
        };
        (m, p - self.tri_start[m] as usize)
    }

    fn item(&self, p: usize) -> Item {
        if p >= self.triangles() {
            return Item::Custom((p - self.triangles()) as u32);
        }
        let (m, t) = self.tri(p);
        let mesh = self.meshes[m].mesh;
        let idx = mesh.indices()[t];
        let pos = idx.map(|v| mesh.positions()[v as usize]);
        let base = self.vert_start[m];
        let key = self.meshes[m].key.checked_add(t as u32);
        Item::Tri(
            idx.map(|v| base + u64::from(v)),
            pos,
            key.expect("fewer than 2³² keys"),
        )
    }
}

/// A primitive as the binary build sees it: its number and the source, which give its
/// box and centroid on demand (16 bytes a triangle instead of a 72-byte copy of both,
/// i.e. 94 MB less peak memory on 1.3 M triangles: the build reads each once).
struct PrimRef<'a> {
    src: &'a Source<'a>,
    p: usize,
}

impl Primitive for PrimRef<'_> {
    #[inline]
    fn bounds(&self) -> Aabb {
        if self.p >= self.src.triangles() {
            return self.src.customs[self.p - self.src.triangles()];
        }
        let (m, t) = self.src.tri(self.p);
        self.src.meshes[m].mesh.triangle_bounds(t)
    }
    #[inline]
    fn centroid(&self) -> Point3 {
        if self.p >= self.src.triangles() {
            return self.bounds().center();
        }
        let (m, t) = self.src.tri(self.p);
        self.src.meshes[m].mesh.centroid(t)
    }
    #[inline]
    fn bounds_and_centroid(&self) -> (Aabb, Point3) {
        if self.p >= self.src.triangles() {
            let b = self.bounds();
            return (b, b.center());
        }
        let (m, t) = self.src.tri(self.p);
        self.src.meshes[m].mesh.bounds_and_centroid(t)
    }
}

impl MeshAccel {
    /// Builds the accelerator over all triangles of `mesh` (keys: the triangle
    /// numbers) on the current rayon pool (call inside `ThreadPool::install` to choose
    /// it). Identical for any number of threads.
    pub fn build(mesh: &TriangleMesh) -> MeshAccel {
        MeshAccel::build_scene(&[MeshPart { mesh, key: 0 }], &[]).0
    }

    /// Builds one accelerator over the triangles of all `meshes` and the custom
    /// primitives with boxes `customs` (the scene's TLAS, pbrt-v4 §7.1.4, with the
    /// meshes flattened into it as Embree's scenes do), on the current rayon pool;
    /// identical for any number of threads. Returns it and the custom primitives in
    /// leaf order: number `k` in the tree (the `k` of [`Customs::nearest`]) is
    /// `customs[order[k]]`, so that a leaf's primitives are adjacent in the owner's
    /// array too. Boxes must not be NaN.
    pub fn build_scene(meshes: &[MeshPart], customs: &[Aabb]) -> (MeshAccel, Vec<u32>) {
        MeshAccel::build_collapsing(meshes, customs, COLLAPSE_PARALLEL_MIN)
    }

    /// [`MeshAccel::build_scene`], collapsing subtrees of at least `parallel_min`
    /// primitives in parallel (the tests compare thresholds).
    fn build_collapsing(
        meshes: &[MeshPart],
        customs: &[Aabb],
        parallel_min: u32,
    ) -> (MeshAccel, Vec<u32>) {
        use rayon::prelude::*;
        let src = Source::new(meshes, customs);
        let refs: Vec<PrimRef> = (0..src.len())
            .into_par_iter()
            .map(|p| PrimRef { src: &src, p })
            .collect();
        let bvh = Bvh::build(&refs);
        drop(refs);
        if bvh.is_empty() {
            return (MeshAccel::default(), Vec::new());
        }
        let bin = bvh.nodes();
        let c = Collapse::new(bin, bvh.indices(), &src, parallel_min);
        let mut w = Written {
            nodes: Vec::with_capacity(bin.len() / 3 + 1),
            leaves: Vec::with_capacity(bvh.indices().len() * LEAF_WORDS),
            custom_order: Vec::with_capacity(customs.len()),
            custom_slots: Vec::new(),
        };
        w.nodes.push(MeshNode::EMPTY);
        w.nodes[0] = if c.is_leaf(0) {
            let mut n = MeshNode::EMPTY;
            c.set_child(&mut n, 0, 0, 0, &mut w);
            n
        } else {
            c.subtree(0, &mut w)
        };
        let Written {
            mut nodes,
            mut leaves,
            custom_order,
            ..
        } = w;
        nodes.shrink_to_fit();
        const { assert!(table_words(TABLE_TRIANGLES, TABLE_VERTICES) + ROW_PAD <= TABLE_SPAN) };
        leaves.extend([0; TABLE_SPAN]);
        leaves.shrink_to_fit();
        let accel = MeshAccel {
            nodes,
            leaves,
            len: src.triangles(),
            customs: customs.len(),
            avx2: avx2_available(),
        };
        (accel, custom_order)
    }

    /// The number of custom primitives.
    pub fn customs(&self) -> usize {
        self.customs
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no triangles and no custom primitives.
    pub fn is_empty(&self) -> bool {
        self.len == 0 && self.customs == 0
    }

    /// The triangle numbers of the leaf child `(offset, count)` of a node (`count` is
    /// the node's non-zero `count` byte, which encodes the leaf's first table).
    pub fn leaf_triangles(&self, offset: u32, count: u8) -> impl Iterator<Item = u32> + '_ {
        let mut g = Some(offset as usize);
        let mut shape = leaf_shape(count);
        std::iter::from_fn(move || {
            let t = g?;
            let (n, nv, last) = shape;
            g = (!last).then(|| t + table_words(n, nv));
            if let Some(next) = g {
                shape = table_header(self.leaves[next]);
            }
            Some((0..n).map(move |k| self.leaves[t + 7 * (k / 4) + 3 + k % 4]))
        })
        .flatten()
    }

    /// The nodes, root first.
    pub fn nodes(&self) -> &[MeshNode] {
        &self.nodes
    }

    /// Heap bytes of the accelerator (nodes and leaf blocks); the mesh's own arrays
    /// are [`TriangleMesh::memory_bytes`].
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.nodes.capacity() * size_of::<MeshNode>() + self.leaves.capacity() * size_of::<u32>()
    }

    /// The depth of the deepest node (0 for a lone root or an empty accelerator).
    pub fn depth(&self) -> usize {
        if self.nodes.is_empty() {
            return 0;
        }
        let mut deepest = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, d)) = stack.pop() {
            deepest = deepest.max(d);
            let n = &self.nodes[i];
            for c in 0..WIDTH {
                if n.child[c] != EMPTY && n.count[c] == 0 {
                    stack.push((n.child[c] as usize, d + 1));
                }
            }
        }
        deepest
    }

    /// Starts fetching child `(index, count)` into the caches with `fetch` (a cache
    /// line per call): an interior node's four lines, or the lines a leaf block of
    /// `count` triangles typically spans; with `last_only` just the last of them.
    ///
    /// Random rays wait on memory (the same nodes and triangle tests per ray as
    /// coherent ones, five times slower): a node's hit children are all requested at
    /// once instead of one dependent miss after another, and the line with a node's
    /// child indices (which the traversal reads only after the box test) or a leaf's
    /// triangle records (whose place depends on the vertex count) with the rest.
    #[inline(always)]
    fn prefetch(&self, index: u32, count: u32, last_only: bool, fetch: &impl Fn(*const u8)) {
        // Pointers from `wrapping_add` are never dereferenced here: a prefetch is a
        // hint and never faults, whatever the address.
        let (start, len) = if count == 0 {
            let p = self.nodes.as_ptr().wrapping_add(index as usize);
            (p.cast::<u8>(), std::mem::size_of::<MeshNode>())
        } else {
            // A lone table exactly, with the seven words its last row may be read
            // beyond; else about what `LEAF_MAX` = 8 triangles take.
            let p = self.leaves.as_ptr().wrapping_add(index as usize);
            let (n, nv, last) = leaf_shape(count as u8);
            let len = if last {
                4 * (table_words(n, nv) + ROW_PAD)
            } else {
                leaf_bytes(LEAF_MAX as usize)
            };
            (p.cast::<u8>(), len)
        };
        // A run of at most 256 bytes spans at most four lines: those of its first
        // byte, of the bytes 64 and 128 further, and of its last byte. No loop and no
        // branch (repeated lines cost next to nothing).
        const {
            assert!(
                std::mem::size_of::<MeshNode>() <= 256
                    && leaf_bytes(LEAF_MAX as usize) <= 256
                    && 4 * (table_words(LEAF_MAX as usize, TABLE_VERTICES) + ROW_PAD) <= 256
            )
        };
        fetch(start.wrapping_add(len - 1));
        if !last_only {
            fetch(start);
            fetch(start.wrapping_add(64));
            fetch(start.wrapping_add(128));
        }
    }

    /// Tests the `n` triangles over `nv` vertices of the leaf table at `g` one by one
    /// (each vertex projected into the ray's frame once), in order, against
    /// `[t_min, *t_max]`; a hit nearer than `best`, or as near with a smaller key
    /// (`key0` until there is a `best`), shrinks `t_max` and becomes `best`. Returns
    /// whether there was such a hit (with `ANY`, stops at the first hit).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn table_scalar<const ANY: bool>(
        &self,
        rt: &RayTri,
        (g, n, nv): (usize, usize, usize),
        t_min: f64,
        t_max: &mut f64,
        best: &mut Option<Hit>,
        key0: u32,
    ) -> bool {
        let mut p = [[0.0; 3]; TABLE_VERTICES];
        let at = g + table_words(n, 0);
        let rows = &self.leaves[at..at + 3 * nv];
        for (i, q) in p[..nv].iter_mut().enumerate() {
            let w = |a: usize| f64::from(f32::from_bits(rows[a * nv + i]));
            *q = rt.project(Point3::new(w(0), w(1), w(2)));
        }
        let mut key = best.map_or(key0, |h| h.1);
        let mut found = false;
        for k in 0..n {
            let quad = g + 7 * (k / QUAD_LANES);
            let lane = 8 * (k % QUAD_LANES);
            // `& 7` drops the header bits and keeps the index in bounds.
            let at = |j: usize| p[((self.leaves[quad + j] >> lane) & 7) as usize];
            if let Some(h) = rt.intersect_projected(at(0), at(1), at(2), t_min, *t_max) {
                let id = self.leaves[quad + 3 + k % QUAD_LANES];
                if ANY || h.t < *t_max || id < key {
                    *t_max = h.t;
                    key = id;
                    *best = Some((h.t, id, h.b));
                    found = true;
                    if ANY {
                        return true;
                    }
                }
            }
        }
        found
    }

    /// Custom primitive `c` against `[t_min, *t_max]`, as a triangle of a table: a hit
    /// nearer than `best`, or as near with a smaller key (`key0` until there is a
    /// `best`), shrinks `t_max` and becomes `best` (its part as the first
    /// barycentric, [`CUSTOM_HIT`] as the second). With `ANY`, any hit does.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn offer_custom<C: Customs, const ANY: bool>(
        cust: &C,
        c: u32,
        ray: &Ray,
        t_min: f64,
        t_max: &mut f64,
        best: &mut Option<Hit>,
        key0: u32,
    ) -> bool {
        if ANY {
            let hit = cust.occludes(c, ray, t_min, *t_max);
            if hit {
                *best = Some((*t_max, c, [0.0, CUSTOM_HIT, 0.0]));
            }
            return hit;
        }
        let Some((t, key, part)) = cust.nearest(c, ray, t_min, *t_max) else {
            return false;
        };
        let take = t < *t_max || (t == *t_max && key < best.map_or(key0, |h| h.1));
        if take {
            *t_max = t;
            *best = Some((t, key, [f64::from(part), CUSTOM_HIT, 0.0]));
        }
        take
    }

    /// The custom primitives of the table at `g` (`n` of them, `nv` = 1) one by one, in
    /// order, with [`MeshAccel::offer_custom`]: whether one became `best`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn table_custom<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        (g, n, _): (usize, usize, usize),
        t_min: f64,
        t_max: &mut f64,
        best: &mut Option<Hit>,
        key0: u32,
    ) -> bool {
        let mut found = false;
        for k in 0..n {
            let c = self.leaves[g + 7 * (k / QUAD_LANES) + 3 + k % QUAD_LANES];
            if Self::offer_custom::<C, ANY>(cust, c, ray, t_min, t_max, best, key0) {
                found = true;
                if ANY {
                    return true;
                }
            }
        }
        found
    }

    /// Every custom primitive, one by one: the query of a ray the triangle test
    /// rejects (a zero or non-finite direction, a non-finite origin), which no
    /// triangle can hit but a custom shape's own test decides about.
    #[cold]
    #[inline(never)]
    fn customs_alone<C: Customs, const ANY: bool>(
        cust: &C,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Option<Hit> {
        let (mut t_max, mut best) = (t_max, None);
        for c in 0..cust.count() {
            if Self::offer_custom::<C, ANY>(cust, c, ray, t_min, &mut t_max, &mut best, key0) && ANY
            {
                break;
            }
        }
        best
    }

    /// The `TABLE_SPAN` words from `g`, for the table there: one bounds check for the
    /// table (at most 59 words; `leaves` ends with `TABLE_SPAN` spare words) instead of
    /// one per word read. The offsets read within it are masked or clamped, which never
    /// changes one that is in the table.
    #[inline(always)]
    fn table_span(&self, g: usize) -> &[u32; TABLE_SPAN] {
        self.leaves[g..g + TABLE_SPAN]
            .try_into()
            .expect("TABLE_SPAN spare words")
    }

    /// [`MeshAccel::table_scalar`] with the four-lane AVX2 test per quad: the same
    /// hits, bit for bit, in the same order. `C` (the custom primitives' type) and `N`
    /// (the calling traversal's stack size) are tags that give each traversal its own
    /// copy to inline (see [`RayBox8::test`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline]
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::extra_unused_type_parameters)] // `C` is a tag, see above.
    fn table_avx2<C, const ANY: bool, const N: usize>(
        &self,
        rt: &RayTri,
        r4: &RayTri4,
        (g, n, nv): (usize, usize, usize),
        t_min: f64,
        t_max: &mut f64,
        best: &mut Option<Hit>,
        key0: u32,
    ) -> bool {
        let tab = self.table_span(g);
        let word = |i: usize| tab[i % TABLE_SPAN];
        let rows = table_words(n, 0);
        let row = |a: usize| -> &[u32; 8] {
            let r = (rows + a * nv).min(TABLE_SPAN - 8);
            tab[r..r + 8].try_into().expect("eight words")
        };
        let [kx, ky, kz] = r4.axes();
        let r = r4.rows([row(kx), row(ky), row(kz)]);
        // Local copies, kept in registers (through the references they were stored
        // and reloaded for every quad).
        let mut tm = *t_max;
        let mut key = best.map_or(key0, |h| h.1);
        let mut hit = None;
        let mut quad = 0;
        let mut left = n;
        loop {
            let lanes = left.min(QUAD_LANES);
            let corners = [word(quad), word(quad + 1), word(quad + 2)];
            match r4.test(&r, corners, (1 << lanes) - 1) {
                Quad::Miss => {}
                // Rare (an edge function of zero): the whole table again, one by one,
                // which is what this loop would have found.
                Quad::Scalar => {
                    return self.table_scalar::<ANY>(rt, (g, n, nv), t_min, t_max, best, key0)
                }
                Quad::Pass { mut mask, e, z } => {
                    while mask != 0 {
                        let k = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        let lane = |v: &[[f64; 4]; 3]| [v[0][k], v[1][k], v[2][k]];
                        if let Some(h) = rt.solve(lane(&e), lane(&z), t_min, tm) {
                            let id = word(quad + 3 + k);
                            if ANY || h.t < tm || id < key {
                                tm = h.t;
                                key = id;
                                hit = Some((h.t, id, h.b));
                                if ANY {
                                    break;
                                }
                            }
                        }
                    }
                }
            }
            if left <= QUAD_LANES || (ANY && hit.is_some()) {
                break;
            }
            left -= QUAD_LANES;
            quad += 3 + QUAD_LANES;
        }
        if hit.is_some() {
            *t_max = tm;
            *best = hit;
            return true;
        }
        false
    }

    /// The nearest hit of `ray` in `[t_min, t_max]`: `(t, triangle, [b0, b1, b2])`, the
    /// barycentrics of the triangle's three vertices. `t` and the barycentrics
    /// are those of the `f64` watertight test, bit for bit; on a tie (a ray through a
    /// shared edge) the triangle with the smallest number is reported.
    ///
    /// Near-first traversal: a node's hit children are sorted by entry distance, the
    /// farther ones pushed with it and skipped on pop once a nearer hit is known.
    #[inline]
    pub fn nearest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        self.query::<NoCustoms, false>(&NoCustoms, ray, t_min, t_max, u32::MAX)
    }

    /// The nearest hit of `ray` in `[t_min, t_max]` among the triangles and the custom
    /// primitives `cust` that is nearer than `t_max` or at `t_max` with a key below
    /// `key`: `(t, key, b)`, where `b` is a triangle's barycentrics, or for a custom
    /// primitive its part, [`CUSTOM_HIT`] and 0. One ray setup for the whole tree.
    /// An exact tie in `t` goes to the smallest key.
    #[inline]
    pub fn nearest_with<C: Customs>(
        &self,
        cust: &C,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        key: u32,
    ) -> Option<Hit> {
        self.query::<C, false>(cust, ray, t_min, t_max, key)
    }

    /// Whether a triangle or a custom primitive of `cust` is hit in `[t_min, t_max]`
    /// (shadow rays): stops at the first hit found, unordered.
    #[inline]
    pub fn any_with<C: Customs>(&self, cust: &C, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.query::<C, true>(cust, ray, t_min, t_max, u32::MAX)
            .is_some()
    }

    /// The nearest hits of `rays` in `[t_min, t_max]`, in order, in `out` (cleared
    /// first): for each ray what [`MeshAccel::nearest`] returns, bit for bit.
    /// [`MeshAccel::nearest_many_with`] without custom primitives.
    pub fn nearest_many(&self, rays: &[Ray], t_min: f64, t_max: f64, out: &mut Vec<Option<Hit>>) {
        out.clear();
        out.resize(rays.len(), None);
        let init = vec![(t_max, u32::MAX); rays.len()];
        self.nearest_many_with(&NoCustoms, rays, t_min, &init, out);
    }

    /// For each ray `rays[i]`, with `init[i] = (t_max, key)`, what
    /// [`MeshAccel::nearest_with`] returns, bit for bit, in `out[i]` (the three slices
    /// have one length).
    ///
    /// With the AVX2 traversal, each run of eight consecutive rays goes through the tree
    /// as one packet when at least four of them have the same direction signs and
    /// dominant axis (`accel/mesh_accel/packet.rs`): faster for coherent rays, such as a
    /// camera's through neighbouring pixels in order (see `bench/README.md`); other
    /// rays go one by one, at `nearest`'s speed.
    ///
    /// # Panics
    /// If the slices' lengths differ.
    pub fn nearest_many_with<C: Customs>(
        &self,
        cust: &C,
        rays: &[Ray],
        t_min: f64,
        init: &[(f64, u32)],
        out: &mut [Option<Hit>],
    ) {
        assert!(rays.len() == init.len() && rays.len() == out.len());
        self.many::<C, false>(cust, rays, t_min, init, out);
    }

    /// [`MeshAccel::nearest_many_with`], or with `ANY` some hit of each ray that is
    /// blocked: whole packets through the AVX2 packet traversal when the CPU has it, the
    /// rest (and everything without AVX2) one by one.
    fn many<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        rays: &[Ray],
        t_min: f64,
        init: &[(f64, u32)],
        out: &mut [Option<Hit>],
    ) {
        #[cfg(target_arch = "x86_64")]
        let done = if self.avx2 && !self.nodes.is_empty() {
            let whole = rays.len() - rays.len() % packet::PACKET;
            // SAFETY: `self.avx2` is set only when `avx2_available()` (run-time CPUID
            // detection of every feature `many_avx2` enables) said yes.
            // Why `unsafe` (calling a `#[target_feature]` function needs it): packets
            // of coherent rays, measured in `bench/README.md`.
            #[allow(unsafe_code)]
            unsafe {
                self.many_avx2::<C, ANY>(
                    cust,
                    &rays[..whole],
                    t_min,
                    &init[..whole],
                    &mut out[..whole],
                )
            };
            whole
        } else {
            0
        };
        #[cfg(not(target_arch = "x86_64"))]
        let done = 0;
        for ((o, r), &(t_max, key)) in out[done..].iter_mut().zip(&rays[done..]).zip(&init[done..])
        {
            *o = self.query::<C, ANY>(cust, r, t_min, t_max, key);
        }
    }

    /// For each ray `rays[i]`, whether a triangle or a custom primitive of `cust` is
    /// hit in `[t_min, t_max[i]]`, in `out[i]`: [`MeshAccel::any_with`]'s answer, in
    /// packets of eight coherent rays as [`MeshAccel::nearest_many_with`] (a ray
    /// leaves its packet once blocked).
    ///
    /// # Panics
    /// If the slices' lengths differ.
    pub fn any_many_with<C: Customs>(
        &self,
        cust: &C,
        rays: &[Ray],
        t_min: f64,
        t_max: &[f64],
        out: &mut [bool],
    ) {
        assert!(rays.len() == t_max.len() && rays.len() == out.len());
        const CHUNK: usize = 64;
        let mut init = [(0.0, u32::MAX); CHUNK];
        let mut hits = [None; CHUNK];
        for ((rays, t_max), out) in rays
            .chunks(CHUNK)
            .zip(t_max.chunks(CHUNK))
            .zip(out.chunks_mut(CHUNK))
        {
            let n = rays.len();
            for (i, &t) in init.iter_mut().zip(t_max) {
                *i = (t, u32::MAX);
            }
            self.many::<C, true>(cust, rays, t_min, &init[..n], &mut hits[..n]);
            for (o, h) in out.iter_mut().zip(&hits[..n]) {
                *o = h.is_some();
            }
        }
    }

    /// Whether any triangle is hit in `[t_min, t_max]` (shadow rays): stops at the
    /// first hit found, unordered.
    #[inline]
    pub fn any(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.query::<NoCustoms, true>(&NoCustoms, ray, t_min, t_max, u32::MAX)
            .is_some()
    }

    /// Whether queries take the AVX2 box test (`accel/wide_avx.rs`); on by default
    /// when the CPU has it.
    pub fn uses_avx2(&self) -> bool {
        self.avx2
    }

    /// Chooses the AVX2 box test (when the CPU has it; returns whether it is now on)
    /// or the SSE2 one. Both give the same results bit for bit, and visit the same
    /// nodes; this is for tests and A/B measurements.
    pub fn set_avx2(&mut self, on: bool) -> bool {
        self.avx2 = on && avx2_available();
        self.avx2
    }

    /// [`MeshAccel::nearest_with`], or with `ANY` [`MeshAccel::any_with`] (then the hit
    /// is some hit, not the nearest): picks the traversal.
    #[inline(always)]
    fn query<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        #[cfg(test)]
        SETUPS.set(SETUPS.get() + 1);
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `self.avx2` is set only when `avx2_available()` (run-time CPUID
            // detection of every feature `query_avx2` enables) said yes.
            // Why `unsafe` at all (calling a `#[target_feature]` function needs it): on
            // the benchmark's coherent rays the AVX2 traversal runs fewer instructions
            // and is faster per core (`bench/README.md`); the accelerator's only
            // `unsafe` (the renderer's is `math/lanes_avx.rs`).
            #[allow(unsafe_code)]
            return unsafe { self.query_avx2::<C, ANY>(cust, ray, t_min, t_max, key0) };
        }
        self.query_sse2::<C, ANY>(cust, ray, t_min, t_max, key0)
    }

    /// The query with the SSE2 box test (any ray, any CPU): the small stack first, the
    /// full one if it overflows.
    #[inline(always)]
    fn query_sse2<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Option<Hit> {
        let Some(rt) = RayTri::new(ray) else {
            return Self::customs_alone::<C, ANY>(cust, ray, t_min, t_max, key0);
        };
        let rb = RayBox4::new(ray, t_min);
        // One closure per call (a shared one was not inlined: 38 % more instructions).
        let group = |g: (usize, usize, usize), t_max: &mut f64, best: &mut Option<Hit>| {
            if C::SOME && g.2 == 1 {
                self.table_custom::<C, ANY>(cust, ray, g, t_min, t_max, best, key0)
            } else {
                self.table_scalar::<ANY>(&rt, g, t_min, t_max, best, key0)
            }
        };
        let test = |n: &MeshNode, t32, t| rb.test(n, t32, t);
        let limit = |t| rb.limit(t);
        let rank = |_: &_, _| (0, 0);
        match self.traverse::<SMALL_STACK, ANY, false>(limit, t_max, test, rank, |_| {}, group) {
            Ok(hit) => hit,
            Err(Overflow) => {
                self.query_sse2_deep::<C, ANY>(cust, ray, &rt, &rb, t_min, t_max, key0)
            }
        }
    }

    /// [`MeshAccel::query_sse2`] again with the full stack, out of line (a ray whose
    /// traversal overflowed [`SMALL_STACK`]; the same visits, so the same hit). Apart,
    /// so that the closures of `query_sse2` are used once each and inlined.
    #[cold]
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn query_sse2_deep<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        rt: &RayTri,
        rb: &RayBox4,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Option<Hit> {
        #[cfg(test)]
        RESTARTS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let group = |g: (usize, usize, usize), t_max: &mut f64, best: &mut Option<Hit>| {
            if C::SOME && g.2 == 1 {
                self.table_custom::<C, ANY>(cust, ray, g, t_min, t_max, best, key0)
            } else {
                self.table_scalar::<ANY>(rt, g, t_min, t_max, best, key0)
            }
        };
        let test = |n: &MeshNode, t32, t| rb.test(n, t32, t);
        let limit = |t| rb.limit(t);
        let rank = |_: &_, _| (0, 0);
        self.traverse::<STACK, ANY, false>(limit, t_max, test, rank, |_| {}, group)
            .unwrap_or_else(|_| unreachable!("STACK holds any traversal"))
    }

    /// [`MeshAccel::query_sse2`] out of line: the AVX2 query's way for rays off the
    /// `f32` fast path (tiny directions, huge origins, `t_min < 0`).
    #[cold]
    #[inline(never)]
    fn query_slow<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Option<Hit> {
        self.query_sse2::<C, ANY>(cust, ray, t_min, t_max, key0)
    }

    /// The query compiled for AVX2, with the eight-lane box test in one register and
    /// the four-lane triangle test. The per-ray setup is done here too, so that its
    /// results stay in registers (as a call from the baseline caller, `RayTri` and
    /// `RayBox4` went through memory and were reloaded and broadcast here).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,popcnt")]
    fn query_avx2<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Option<Hit> {
        let s = setup(ray, t_min);
        #[cfg(test)]
        super::wide_avx::check_setup(&s, ray, t_min);
        let (rt, r8) = match s {
            Setup::Miss => return Self::customs_alone::<C, ANY>(cust, ray, t_min, t_max, key0),
            Setup::Slow => return self.query_slow::<C, ANY>(cust, ray, t_min, t_max, key0),
            Setup::Fast(rt, r8) => (rt, r8),
        };
        match self.traverse_avx2::<C, SMALL_STACK, ANY>(cust, ray, &rt, &r8, t_min, t_max, key0) {
            Ok(hit) => hit,
            Err(Overflow) => {
                self.query_avx2_deep::<C, ANY>(cust, ray, &rt, &r8, t_min, t_max, key0)
            }
        }
    }

    /// [`MeshAccel::query_avx2`] again with the full stack, out of line (a ray whose
    /// traversal overflowed [`SMALL_STACK`]: it visits the same nodes in the same order,
    /// so the hit is the one the small stack would have found).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,popcnt")]
    #[cold]
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn query_avx2_deep<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        rt: &RayTri,
        r8: &RayBox8,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Option<Hit> {
        #[cfg(test)]
        RESTARTS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.traverse_avx2::<C, STACK, ANY>(cust, ray, rt, r8, t_min, t_max, key0)
            .unwrap_or_else(|_| unreachable!("STACK holds any traversal"))
    }

    /// The traversal with AVX2 box and triangle tests and a stack of `N` entries.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,popcnt")]
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn traverse_avx2<C: Customs, const N: usize, const ANY: bool>(
        &self,
        cust: &C,
        ray: &Ray,
        rt: &RayTri,
        r8: &RayBox8,
        t_min: f64,
        t_max: f64,
        key0: u32,
    ) -> Result<Option<Hit>, Overflow> {
        // `_mm_prefetch` is a safe function, callable without `unsafe` only from a
        // function that enables its target feature (`sse`, implied by `avx2`), like
        // this one; so the SSE2 traversal, for CPUs without AVX2, does not prefetch.
        // Prefetching pays on random rays (`bench/README.md`).
        let fetch = |p: *const u8| _mm_prefetch::<_MM_HINT_T0>(p.cast());
        let r4 = RayTri4::new(rt);
        let group = |g: (usize, usize, usize), t_max: &mut f64, best: &mut Option<Hit>| {
            if C::SOME && g.2 == 1 {
                self.table_custom::<C, ANY>(cust, ray, g, t_min, t_max, best, key0)
            } else {
                self.table_avx2::<C, ANY, N>(rt, &r4, g, t_min, t_max, best, key0)
            }
        };
        let test = |n: &MeshNode, t32, _| r8.test::<C, ANY, N>(n, t32);
        let rank = |tn: &[f32; WIDTH], e| below(tn, e);
        self.traverse::<N, ANY, true>(fast_limit, t_max, test, rank, fetch, group)
    }

    /// The traversal with a stack of `N` entries, the far limit of box entries for a
    /// `t_max` (`RayBox4::limit`), the box test
    /// `test(node, round_up(t_max), t_max) -> (entries, hit mask)` and the leaf table
    /// test `table((offset, triangles, vertices), &mut t_max, &mut best) -> hit` (which
    /// shrinks `t_max` to a hit's `t`). Nearest-hit order, or with `ANY` the first hit
    /// found (children pushed unsorted). With `RANK`, the children are ordered by their
    /// ranks, from `rank(entries, e)`: the masks of the lanes whose entry is below `e`
    /// and equal to it (packed comparisons and `popcnt` in the AVX2 traversal); else by
    /// an insertion sort (the SSE2 one, where baseline x86-64 has no `popcnt`).
    /// `Err(Overflow)` if the stack ran out (never with [`STACK`] entries); the
    /// traversal does not depend on `N` otherwise.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn traverse<const N: usize, const ANY: bool, const RANK: bool>(
        &self,
        limit_of: impl Fn(f64) -> f32,
        t_max: f64,
        test: impl Fn(&MeshNode, f32, f64) -> ([f32; WIDTH], u32),
        rank: impl Fn(&[f32; WIDTH], f32) -> (u32, u32),
        fetch: impl Fn(*const u8),
        table: impl Fn((usize, usize, usize), &mut f64, &mut Option<Hit>) -> bool,
    ) -> Result<Option<Hit>, Overflow> {
        let mut t_max = t_max;
        let mut t_max32 = round_up(t_max);
        let mut limit = limit_of(t_max);
        let mut best: Option<Hit> = None;
        // (child, count, entry): count 0 is an interior node.
        let mut stack = [(0u32, 0u32, 0f32); N];
        let mut sp = 0usize;
        // The check that replaces the bounds check of every push.
        macro_rules! push {
            ($e:expr) => {{
                if sp >= N {
                    return Err(Overflow);
                }
                stack[sp] = $e;
                sp += 1;
            }};
        }
        let (mut at, mut count) = (0u32, 0u32);
        loop {
            if count == 0 {
                let node = &self.nodes[at as usize];
                let (tn, mut mask) = test(node, t_max32, t_max);
                let child = |l: u32| {
                    let l = l as usize;
                    (node.child[l], u32::from(node.count[l]), tn[l])
                };
                // The number of hits, without `popcnt` (not in baseline x86-64).
                let rest = mask & mask.wrapping_sub(1);
                // Every hit child's cache lines are asked for now, so that the misses
                // of the siblings overlap with the work on the nearest one; of the
                // child visited next only the last line (the others are loaded at
                // once anyway).
                let pf = |e: (u32, u32, f32)| self.prefetch(e.0, e.1, false, &fetch);
                let pf_last = |e: (u32, u32, f32)| self.prefetch(e.0, e.1, true, &fetch);
                let hits = if mask == 0 {
                    0
                } else if rest == 0 {
                    1
                } else if rest & (rest - 1) == 0 {
                    2
                } else {
                    3
                };
                match hits {
                    0 => {}
                    1 => {
                        let c = child(mask.trailing_zeros());
                        pf_last(c);
                        (at, count, _) = c;
                        continue;
                    }
                    2 => {
                        let a = child(mask.trailing_zeros());
                        let b = child(31 - mask.leading_zeros());
                        let (near, far) = if !ANY && b.2 < a.2 { (b, a) } else { (a, b) };
                        pf_last(near);
                        pf(far);
                        push!(far);
                        (at, count, _) = near;
                        continue;
                    }
                    _ if ANY => {
                        let c = child(mask.trailing_zeros());
                        pf_last(c);
                        (at, count, _) = c;
                        mask &= mask - 1;
                        while mask != 0 {
                            let c = child(mask.trailing_zeros());
                            pf(c);
                            push!(c);
                            mask &= mask - 1;
                        }
                        continue;
                    }
                    _ if !RANK => {
                        // Sort the hit children by entry (insertion sort of three to
                        // `WIDTH`), push the farther ones farthest first.
                        let mut order = [(0u32, 0u32, 0f32); WIDTH];
                        let mut k = 0;
                        while mask != 0 {
                            let e = child(mask.trailing_zeros());
                            pf(e);
                            mask &= mask - 1;
                            let mut j = k;
                            while j > 0 && order[j - 1].2 > e.2 {
                                order[j] = order[j - 1];
                                j -= 1;
                            }
                            order[j] = e;
                            k += 1;
                        }
                        for &e in order[1..k].iter().rev() {
                            push!(e);
                        }
                        (at, count, _) = order[0];
                        continue;
                    }
                    _ => {
                        // The hit children in order of entry, ties in lane order (what
                        // a stable sort gives): each one's rank is the number of hit
                        // lanes before it, and the farther ones go on the stack
                        // farthest first, the nearest is next. The ranks take one
                        // packed comparison per child (an insertion sort moved 12-byte
                        // entries: 180 instructions a coherent ray, callgrind).
                        let k = mask.count_ones() as usize;
                        if sp + k - 1 > N {
                            return Err(Overflow);
                        }
                        let mut m = mask;
                        while m != 0 {
                            let i = m.trailing_zeros();
                            m &= m - 1;
                            let e = child(i);
                            pf(e);
                            let (lt, eq) = rank(&tn, e.2);
                            let before = (lt | (eq & ((1 << i) - 1))) & mask;
                            let r = before.count_ones() as usize;
                            if r == 0 {
                                (at, count, _) = e;
                            } else {
                                stack[sp + k - 1 - r] = e;
                            }
                        }
                        sp += k - 1;
                        continue;
                    }
                }
            } else {
                // The first table's shape comes with the node, later ones' with the
                // table before.
                let mut g = at as usize;
                let (mut n, mut nv, mut last) = leaf_shape(count as u8);
                loop {
                    if table((g, n, nv), &mut t_max, &mut best) && ANY {
                        return Ok(best);
                    }
                    if last {
                        break;
                    }
                    g += table_words(n, nv);
                    (n, nv, last) = table_header(self.leaves[g]);
                }
                if let Some((t, _, _)) = best {
                    t_max32 = round_up(t);
                    limit = limit_of(t);
                }
            }
            loop {
                if sp == 0 {
                    return Ok(best);
                }
                sp -= 1;
                let (c, n, e) = stack[sp];
                if e <= limit {
                    (at, count) = (c, n);
                    break;
                }
            }
        }
    }
}

/// Whether this CPU runs [`MeshAccel`]'s AVX2 traversal (run-time detection).
fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx2")
            && is_x86_feature_detected!("fma")
            && is_x86_feature_detected!("popcnt")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
/// The most triangles a leaf of the wide tree holds: a binary subtree with this many
/// or fewer becomes one leaf (its triangles are contiguous in leaf order) unless its
/// parts lie far apart ([`Collapse::new`]), which fills the wide nodes and cuts
/// their number (memory, and cache misses while tracing).
/// At most 85, so that a leaf's vertices have byte indices.
pub const LEAF_MAX: u32 = 8;

/// How much larger than its parts' boxes together a subtree's box may be and still
/// become one leaf ([`Collapse::new`]). A fine mesh's neighbouring leaves, bent along
/// its surface, have a union box a little larger than their sum; a room's walls, far
/// apart, one much larger (`docs/bvh.md`, *Leaves of the wide tree*, has the figures).
const MERGE_SLACK: f32 = 1.2;

/// What the collapse needs per binary node: its subtree's primitive count and first
/// leaf slot, and whether it becomes a leaf of the wide tree.
struct Collapse<'a> {
    bin: &'a [Node],
    count: Vec<u32>,
    first: Vec<u32>,
    leaf: Vec<bool>,
    /// The binary BVH's primitive numbers in leaf order.
    order: &'a [u32],
    src: &'a Source<'a>,
    /// Subtrees of at least this many primitives collapse their interior children in
    /// parallel ([`COLLAPSE_PARALLEL_MIN`]).
    parallel_min: u32,
}

/// Binary subtrees of at least this many primitives collapse their interior children
/// in parallel, each into its own [`Written`], joined in order afterwards; smaller ones
/// on one thread. Each parallel level copies its part once more when it is joined, so
/// the threshold keeps those levels few (two or three on a million triangles).
const COLLAPSE_PARALLEL_MIN: u32 = 64 * 1024;

/// Leaf words reserved per primitive: a fine mesh's tables take a little over 6 (a
/// triangle's number, three corners per four triangles and about half a vertex's three
/// coordinates), so the arrays seldom grow and copy themselves; the reserve is address
/// space until it is written, and the excess goes at the end.
const LEAF_WORDS: usize = 8;

/// What the collapse writes, in the order it writes it.
#[derive(Default)]
struct Written {
    /// The wide nodes.
    nodes: Vec<MeshNode>,
    /// The leaf tables.
    leaves: Vec<u32>,
    /// The custom primitives' numbers in the order their tables were written.
    custom_order: Vec<u32>,
    /// The words of `leaves` that hold a position in `custom_order` (a custom table's
    /// numbers), which move when a part written apart is joined after others.
    custom_slots: Vec<usize>,
}

impl Written {
    /// Appends `part`, written apart as if from empty, as if it had been written here:
    /// its node links, leaf offsets and custom numbers move by what is already here.
    fn append(&mut self, part: Written) {
        let nodes = u32::try_from(self.nodes.len()).expect("fewer nodes than triangles");
        let words = u32::try_from(self.leaves.len()).expect("leaf blocks beyond 2³² words");
        let customs = self.custom_order.len() as u32;
        self.nodes
            .extend(part.nodes.into_iter().map(|n| shifted(n, nodes, words)));
        let base = self.leaves.len();
        self.leaves.extend(part.leaves);
        for s in part.custom_slots {
            self.leaves[base + s] += customs;
            self.custom_slots.push(base + s);
        }
        self.custom_order.extend(part.custom_order);
    }
}

/// Node `n` of a part written apart, once the part lands after `nodes` nodes and
/// `words` leaf words.
fn shifted(mut n: MeshNode, nodes: u32, words: u32) -> MeshNode {
    for (child, &count) in n.child.iter_mut().zip(&n.count) {
        if *child != EMPTY {
            *child += if count == 0 { nodes } else { words };
        }
    }
    n
}

/// The bytes a leaf of `c` triangles typically spans (for prefetching): per quad
/// three words, a number per triangle and about `c + 2` vertices.
const fn leaf_bytes(c: usize) -> usize {
    4 * (3 * c.div_ceil(QUAD_LANES) + c + 3 * (c + 2))
}

impl<'a> Collapse<'a> {
    fn new(
        bin: &'a [Node],
        order: &'a [u32],
        src: &'a Source<'a>,
        parallel_min: u32,
    ) -> Collapse<'a> {
        let mut count = vec![0; bin.len()];
        let mut first = vec![0; bin.len()];
        let mut leaf = vec![false; bin.len()];
        // Per node, the summed half areas of the wide leaves its subtree becomes: the
        // SAH's cost of the subtree with every leaf test costing the same and the
        // nodes nothing (pbrt-v4 §7.3.2).
        let mut cost = vec![0f32; bin.len()];
        // Children come after their parent (depth-first order), so one backward pass.
        for i in (0..bin.len()).rev() {
            let n = &bin[i];
            let area = half_area(n);
            if n.is_leaf() {
                count[i] = n.meta;
                first[i] = n.offset;
                leaf[i] = true;
                cost[i] = area;
            } else {
                let (a, b) = (i + 1, n.offset as usize);
                count[i] = count[a] + count[b];
                first[i] = first[a];
                // A subtree of at most LEAF_MAX primitives becomes one leaf, unless its
                // box is clearly larger than the leaves it would replace together (the
                // SAH says a ray would then test it more often than them): a fine
                // mesh's neighbouring triangles share a box (one test instead of a
                // few, and fewer nodes), but the walls of a room would otherwise meet
                // in one leaf that every ray inside the room tests.
                let parts = cost[a] + cost[b];
                leaf[i] = count[i] <= LEAF_MAX && area <= parts * MERGE_SLACK;
                cost[i] = if leaf[i] { area } else { parts };
            }
        }
        Collapse {
            bin,
            count,
            first,
            leaf,
            order,
            src,
            parallel_min,
        }
    }

    /// Writes the leaf tables of the binary subtree `c`; returns the first's offset and
    /// the node's `count` byte for it ([`leaf_shape`]).
    ///
    /// The triangles come first: each table takes the next ones in leaf order while
    /// they have at most [`TABLE_VERTICES`] distinct vertices (a vertex is the same
    /// when it is the same vertex of the same mesh). Then the custom primitives, in
    /// one table of the same layout with one "vertex" (`nv` = 1, which no triangle
    /// table has: the mark the traversals test), their numbers where a triangle
    /// table has its keys and zero rows.
    fn write_leaf(&self, c: usize, w: &mut Written) -> (u32, u8) {
        let offset = w.leaves.len();
        let (first, count) = (self.first[c] as usize, self.count[c] as usize);
        // Triangles first, then the custom primitives, each in leaf order.
        let mut items = [Item::Custom(0); LEAF_MAX as usize];
        let mut customs = [0u32; LEAF_MAX as usize];
        let (mut k, mut n_customs) = (0, 0);
        for &p in &self.order[first..first + count] {
            match self.src.item(p as usize) {
                Item::Custom(n) => {
                    customs[n_customs] = n;
                    n_customs += 1;
                }
                tri => {
                    items[k] = tri;
                    k += 1;
                }
            }
        }
        for &n in &customs[..n_customs] {
            items[k] = Item::Custom(n);
            k += 1;
        }
        let mut items = &items[..k];
        let mut first_shape = None;
        while !items.is_empty() {
            let mut verts = [0u64; TABLE_VERTICES];
            let mut pos = [[0f32; 3]; TABLE_VERTICES];
            let mut nv = 0;
            let mut local = [[0u32; 3]; TABLE_TRIANGLES];
            let mut ids = [0u32; TABLE_TRIANGLES];
            let mut n = 0;
            if let Item::Custom(_) = items[0] {
                nv = 1;
                for item in items.iter().take(TABLE_TRIANGLES) {
                    if let Item::Custom(c) = *item {
                        ids[n] = w.custom_order.len() as u32;
                        w.custom_order.push(c);
                        n += 1;
                    }
                }
            } else {
                // Distinct vertices in first-use order, and each triangle's corners.
                while n < TABLE_TRIANGLES && n < items.len() {
                    let Item::Tri(tri, p, id) = items[n] else {
                        break;
                    };
                    // Each corner's place among the table's vertices, the new ones
                    // numbered after the old, found in one search per corner.
                    let mut new = [0u64; 3];
                    let mut new_pos = [[0f32; 3]; 3];
                    let mut corners = [0u32; 3];
                    let mut k = 0;
                    for ((&v, &q), corner) in tri.iter().zip(&p).zip(&mut corners) {
                        let old = verts[..nv].iter().position(|&w| w == v);
                        let seen = || new[..k].iter().position(|&w| w == v).map(|i| nv + i);
                        *corner = match old.or_else(seen) {
                            Some(i) => i as u32,
                            None => {
                                new[k] = v;
                                new_pos[k] = q;
                                k += 1;
                                (nv + k - 1) as u32
                            }
                        };
                    }
                    if nv + k > TABLE_VERTICES {
                        break;
                    }
                    verts[nv..nv + k].copy_from_slice(&new[..k]);
                    pos[nv..nv + k].copy_from_slice(&new_pos[..k]);
                    nv += k;
                    local[n] = corners;
                    ids[n] = id;
                    n += 1;
                }
            }
            let last = n == items.len();
            for q in 0..n.div_ceil(QUAD_LANES) {
                let lanes = q * QUAD_LANES..n.min((q + 1) * QUAD_LANES);
                let mut corners = [0u32; 3];
                for (k, l) in local[lanes.clone()].iter().enumerate() {
                    for (c, &v) in corners.iter_mut().zip(l) {
                        *c |= v << (8 * k);
                    }
                }
                if q == 0 {
                    let last = u32::from(last);
                    corners[0] |= ((n as u32 - 1) << 3) | ((nv as u32 - 1) << 11) | (last << 19);
                    if first_shape.is_none() {
                        let (n, nv) = (n as u8 - 1, nv as u8 - 1);
                        first_shape = Some(128 | (last as u8) << 6 | nv << 3 | n);
                    }
                }
                w.leaves.extend(corners);
                if nv == 1 {
                    w.custom_slots
                        .extend(w.leaves.len()..w.leaves.len() + lanes.len());
                }
                w.leaves.extend(&ids[lanes]);
            }
            for a in [0, 1, 2] {
                let row = pos[..nv].iter().map(|p| p[a]);
                w.leaves.extend(row.map(f32::to_bits));
            }
            items = &items[n..];
        }
        let offset = u32::try_from(offset).expect("leaf blocks beyond 2³² words");
        (offset, first_shape.expect("a leaf has a primitive"))
    }

    /// Whether binary node `i` becomes a leaf of the wide tree.
    fn is_leaf(&self, i: usize) -> bool {
        self.leaf[i]
    }

    /// Puts binary node `c` into slot `i` of `n`: a leaf child, or interior child
    /// `index`. The binary boxes are already rounded outward to `f32`.
    fn set_child(&self, n: &mut MeshNode, i: usize, c: usize, index: u32, w: &mut Written) {
        let b = &self.bin[c];
        for a in 0..3 {
            n.bounds[2 * a][i] = b.min[a];
            n.bounds[2 * a + 1][i] = b.max[a];
        }
        if self.is_leaf(c) {
            (n.child[i], n.count[i]) = self.write_leaf(c, w);
        } else {
            n.child[i] = index;
            n.count[i] = 0;
        }
    }

    /// Collapses the binary subtree under interior node `at` (not a wide leaf): returns
    /// its wide node, and appends to `w` the nodes and leaf tables under it. A node's
    /// interior children are placed next to each other (and its leaf blocks too), so
    /// the siblings a traversal visits after the nearest child share cache lines and
    /// pages with it (Embree lays BVH4 nodes out the same way).
    ///
    /// Large subtrees collapse their interior children in parallel, each into a
    /// [`Written`] of its own, joined in child order: the same arrays as one thread
    /// writes, for any number of threads.
    fn subtree(&self, at: usize, w: &mut Written) -> MeshNode {
        let bin = self.bin;
        let mut kids = [0; WIDTH];
        kids[..2].copy_from_slice(&[at + 1, bin[at].offset as usize]);
        let mut k = 2;
        while k < WIDTH {
            // The interior child with the largest box (ties: the first).
            let mut pick = None;
            let mut area = f32::NEG_INFINITY;
            for (j, &c) in kids[..k].iter().enumerate() {
                if !self.is_leaf(c) {
                    let a = half_area(&bin[c]);
                    if pick.is_none() || a > area {
                        pick = Some(j);
                        area = a;
                    }
                }
            }
            let Some(j) = pick else { break };
            let c = kids[j];
            kids[j] = c + 1;
            kids[k] = bin[c].offset as usize;
            k += 1;
        }
        let kids = &kids[..k];
        let mut node = MeshNode::EMPTY;
        let mut slots = [0usize; WIDTH];
        for (i, &c) in kids.iter().enumerate() {
            let child = if self.is_leaf(c) {
                0
            } else {
                slots[i] = w.nodes.len();
                w.nodes.push(MeshNode::EMPTY);
                u32::try_from(slots[i]).expect("fewer nodes than triangles")
            };
            self.set_child(&mut node, i, c, child, w);
        }
        let interior = (0..k).filter(|&i| !self.is_leaf(kids[i]));
        if self.count[at] < self.parallel_min {
            for i in interior {
                w.nodes[slots[i]] = self.subtree(kids[i], w);
            }
        } else {
            use rayon::prelude::*;
            let parts: Vec<(usize, MeshNode, Written)> = interior
                .collect::<Vec<_>>()
                .into_par_iter()
                .map(|i| {
                    // About what a part of this size writes, so that it grows seldom.
                    let count = self.count[kids[i]] as usize;
                    let mut part = Written {
                        nodes: Vec::with_capacity(count / 16),
                        leaves: Vec::with_capacity(count * LEAF_WORDS),
                        ..Written::default()
                    };
                    let n = self.subtree(kids[i], &mut part);
                    (i, n, part)
                })
                .collect();
            for (i, n, part) in parts {
                let nodes = u32::try_from(w.nodes.len()).expect("fewer nodes than triangles");
                let words = u32::try_from(w.leaves.len()).expect("leaf blocks beyond 2³² words");
                w.nodes[slots[i]] = shifted(n, nodes, words);
                w.append(part);
            }
        }
        node
    }
}

/// The surface area of a binary node's box (half of it: only the order matters).
fn half_area(n: &Node) -> f32 {
    let d = [
        n.max[0] - n.min[0],
        n.max[1] - n.min[1],
        n.max[2] - n.min[2],
    ];
    d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::icosphere::icosphere;

    /// Rays whose traversal needs more than [`SMALL_STACK`] entries (a soup of large
    /// triangles all across the same cube: every child of every node is entered, seven
    /// entries pushed per level) restart with the full stack and still find brute
    /// force's hit, on the AVX2 and the SSE2 traversal alike, bit for bit.
    #[test]
    fn rays_that_overflow_the_small_stack_restart_and_agree() {
        use std::sync::atomic::Ordering::Relaxed;
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut coord = || {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((x >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        let n = 20_000;
        let positions: Vec<[f32; 3]> = (0..3 * n).map(|_| [coord(), coord(), coord()]).collect();
        let indices = (0..n as u32)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect();
        let m = TriangleMesh::new(positions, None, None, indices).unwrap().0;
        let fast = MeshAccel::build(&m);
        let mut sse2 = fast.clone();
        sse2.set_avx2(false);
        let before = RESTARTS.load(Relaxed);
        for i in 0..100 {
            let o = Point3::new(3.0, f64::from(coord()) * 0.5, f64::from(coord()) * 0.5);
            let ray = Ray::new(o, Point3::new(-1.0, 0.01 * f64::from(i % 7), 0.02));
            let want = m.intersect_brute(&ray, 0.0, f64::INFINITY);
            for acc in [&fast, &sse2] {
                let got = acc.nearest(&ray, 0.0, f64::INFINITY);
                let (tri, h) = want.expect("the soup fills the cube");
                let (t, tri2, b) = got.expect("brute force hits");
                assert_eq!(t.to_bits(), h.t.to_bits(), "ray {ray:?}");
                // On a tie either triangle may be reported; at the same t, with its own
                // barycentrics.
                if tri2 != tri {
                    let [p, q, r] = m.vertices(tri2 as usize);
                    let own = RayTri::new(&ray)
                        .and_then(|rt| rt.intersect(p, q, r, 0.0, f64::INFINITY))
                        .expect("the reported triangle is hit");
                    assert_eq!((own.t, own.b), (t, b));
                }
                assert!(acc.any(&ray, 0.0, f64::INFINITY));
            }
            let bits =
                |h: Option<Hit>| h.map(|(t, tri, b)| (t.to_bits(), tri, b.map(f64::to_bits)));
            assert_eq!(
                bits(fast.nearest(&ray, 0.0, f64::INFINITY)),
                bits(sse2.nearest(&ray, 0.0, f64::INFINITY))
            );
        }
        assert!(
            RESTARTS.load(Relaxed) > before,
            "no ray overflowed the small stack"
        );
    }

    /// The AVX2 query's fused per-ray setup (`wide_avx::setup`) against the scalar
    /// constructors, bit for bit (checked inside the query in test builds): on rays
    /// whose components are zeros of both signs, subnormal, not `f32` values, at and
    /// beyond the fast path's bounds (2¹⁰⁰, 1/d overflowing `f32`), infinite and NaN,
    /// with `t_min` on both sides of zero.
    #[test]
    fn avx2_setup_equals_the_scalar_constructors() {
        let m = icosphere(1).unwrap();
        let acc = MeshAccel::build(&m);
        if !acc.uses_avx2() {
            return;
        }
        let values = [
            0.0,
            -0.0,
            0.1,
            -0.1,
            1.0 / 3.0,
            -2.5,
            3.0,
            1e-40,
            -1e-40,
            1e-300,
            -1e-310,
            7.9e-31,
            1.2e30,
            1.3e30,
            -1.3e30,
            1.31e30,
            1e39,
            f64::from(f32::MAX),
            f64::INFINITY,
            f64::NAN,
        ];
        let t_mins = [0.0, -0.0, 1e-3, -1.0, f64::NAN];
        // A 64-bit LCG (Knuth's MMIX constants) picks the components.
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut pick = |n: usize| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (x >> 33) as usize % n
        };
        let mut fast = 0;
        for _ in 0..200_000 {
            let mut c = [0.0; 6];
            for v in &mut c {
                // Half the components from the list, half ordinary (and usually hits).
                *v = if pick(2) == 0 {
                    values[pick(values.len())]
                } else {
                    (pick(2001) as f64 - 1000.0) / 317.0
                };
            }
            let ray = Ray::new(Point3::new(c[0], c[1], c[2]), Point3::new(c[3], c[4], c[5]));
            let t_min = t_mins[pick(t_mins.len())];
            let _ = acc.nearest(&ray, t_min, f64::INFINITY);
            let _ = acc.any(&ray, t_min, 10.0);
            fast += usize::from(ray.origin.is_finite() && t_min >= 0.0);
        }
        assert!(fast > 50_000);
    }

    /// The vertices and triangles of a quad.
    type QuadMesh = (Vec<[f32; 3]>, Vec<[u32; 3]>);

    /// The meshes of a room as the Cornell box has it: five walls of two triangles
    /// each (the floor 556 × 559, in millimetres) and two blocks of ten, sharing no
    /// vertex.
    fn room() -> Vec<TriangleMesh> {
        let quad = |o: [f32; 3], a: [f32; 3], b: [f32; 3]| -> QuadMesh {
            let p = |s: f32, t: f32| std::array::from_fn(|k| o[k] + s * a[k] + t * b[k]);
            (
                vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)],
                vec![[0, 1, 2], [0, 2, 3]],
            )
        };
        let mesh = |parts: Vec<QuadMesh>| {
            let (mut pos, mut idx) = (Vec::new(), Vec::new());
            for (p, i) in parts {
                let base = pos.len() as u32;
                idx.extend(i.iter().map(|t| t.map(|v| v + base)));
                pos.extend(p);
            }
            TriangleMesh::new(pos, None, None, idx).unwrap().0
        };
        let (w, h, d) = (556.0, 548.8, 559.2);
        let block = |x: f32, z: f32, s: f32, top: f32| {
            mesh(vec![
                quad([x, top, z], [s, 0.0, 0.0], [0.0, 0.0, s]),
                quad([x, 0.0, z], [s, 0.0, 0.0], [0.0, top, 0.0]),
                quad([x, 0.0, z + s], [s, 0.0, 0.0], [0.0, top, 0.0]),
                quad([x, 0.0, z], [0.0, 0.0, s], [0.0, top, 0.0]),
                quad([x + s, 0.0, z], [0.0, 0.0, s], [0.0, top, 0.0]),
            ])
        };
        vec![
            mesh(vec![quad([0.0; 3], [w, 0.0, 0.0], [0.0, 0.0, d])]),
            mesh(vec![quad([0.0, h, 0.0], [w, 0.0, 0.0], [0.0, 0.0, d])]),
            mesh(vec![quad([0.0, 0.0, d], [w, 0.0, 0.0], [0.0, h, 0.0])]),
            mesh(vec![quad([0.0; 3], [0.0, 0.0, d], [0.0, h, 0.0])]),
            mesh(vec![quad([w, 0.0, 0.0], [0.0, 0.0, d], [0.0, h, 0.0])]),
            block(130.0, 65.0, 160.0, 165.0),
            block(265.0, 296.0, 160.0, 330.0),
        ]
    }

    /// The key ranges of the room's meshes in a scene accelerator, and the leaves.
    fn leaves_of(acc: &MeshAccel) -> Vec<Vec<u32>> {
        let mut out = Vec::new();
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let n = &acc.nodes[i];
            for c in 0..WIDTH {
                if n.child[c] == EMPTY {
                    continue;
                }
                if n.count[c] == 0 {
                    stack.push(n.child[c] as usize);
                } else {
                    out.push(acc.leaf_triangles(n.child[c], n.count[c]).collect());
                }
            }
        }
        out
    }

    /// The parallel collapse joins its parts into the arrays one thread writes: node
    /// links, leaf offsets and the custom primitives' numbers (inside the leaf tables
    /// and in the returned order) all moved by what came before, whatever the
    /// threshold and the number of threads.
    #[test]
    fn the_parallel_collapse_writes_what_one_thread_writes() {
        let sphere = icosphere(5).unwrap();
        let small = icosphere(2).unwrap();
        let parts = [
            MeshPart {
                mesh: &sphere,
                key: 0,
            },
            MeshPart {
                mesh: &small,
                key: sphere.triangle_count() as u32,
            },
        ];
        // Custom primitives spread among the triangles, so that many parts hold some.
        let customs: Vec<Aabb> = (0..300)
            .map(|i| {
                let a = f64::from(i) * 0.7;
                let c = Point3::new(a.cos(), a.sin(), (a * 0.3).sin()) * 1.05;
                Aabb::new(c, c + Point3::new(0.02, 0.02, 0.02))
            })
            .collect();
        let pool = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
        };
        let serial = pool(1).install(|| MeshAccel::build_collapsing(&parts, &customs, u32::MAX));
        let mut parallel_parts = 0;
        for (threads, min) in [(1, 2), (2, 64), (3, 500), (2, COLLAPSE_PARALLEL_MIN)] {
            let got = pool(threads).install(|| MeshAccel::build_collapsing(&parts, &customs, min));
            assert!(got == serial, "{threads} threads, parallel from {min}");
            parallel_parts += usize::from(min < 500);
        }
        assert!(parallel_parts > 0);
        // Every custom primitive's table entry names it through the returned order.
        let (acc, order) = &serial;
        let mut named: Vec<u32> = order.clone();
        named.sort_unstable();
        assert_eq!(named, (0..300).collect::<Vec<_>>());
        assert_eq!(acc.customs(), 300);
    }

    #[test]
    fn a_room_s_walls_get_leaves_apart_from_each_other_and_from_the_blocks() {
        let room = room();
        let mut key = 0;
        let parts: Vec<MeshPart> = room
            .iter()
            .map(|m| {
                let part = MeshPart { mesh: m, key };
                key += m.triangle_count() as u32;
                part
            })
            .collect();
        let (acc, _) = MeshAccel::build_scene(&parts, &[]);
        // Keys 0–9 are the walls (two each, the floor first), 10–29 the blocks.
        let wall = |t: u32| (t < 10).then_some(t / 2);
        for leaf in leaves_of(&acc) {
            let mut walls: Vec<u32> = leaf.iter().filter_map(|&t| wall(t)).collect();
            walls.dedup();
            assert!(walls.len() <= 1, "walls {walls:?} share a leaf: {leaf:?}");
            if walls == [0] {
                assert_eq!(leaf.len(), 2, "the floor shares a leaf: {leaf:?}");
            }
        }
        // Before the collapse asked the SAH (and the build binned every axis) the
        // floor shared a leaf with block faces, and the left wall with the back wall.
        let mut all: Vec<u32> = leaves_of(&acc).concat();
        all.sort_unstable();
        assert_eq!(all, (0..30).collect::<Vec<_>>());
    }

    #[test]
    fn every_triangle_in_exactly_one_leaf_and_boxes_nest() {
        let m = icosphere(3).unwrap();
        let acc = MeshAccel::build(&m);
        let mut seen = vec![0u32; m.triangle_count()];
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let n = &acc.nodes[i];
            for c in 0..WIDTH {
                if n.child[c] == EMPTY {
                    continue;
                }
                let lo = [n.bounds[0][c], n.bounds[2][c], n.bounds[4][c]];
                let hi = [n.bounds[1][c], n.bounds[3][c], n.bounds[5][c]];
                if n.count[c] == 0 {
                    let ch = &acc.nodes[n.child[c] as usize];
                    for l in 0..WIDTH {
                        if ch.child[l] == EMPTY {
                            continue;
                        }
                        for a in 0..3 {
                            assert!(ch.bounds[2 * a][l] >= lo[a]);
                            assert!(ch.bounds[2 * a + 1][l] <= hi[a]);
                        }
                    }
                    stack.push(n.child[c] as usize);
                } else {
                    for t in acc.leaf_triangles(n.child[c], n.count[c]) {
                        let t = t as usize;
                        seen[t] += 1;
                        let b = m.triangle_bounds(t);
                        let (bl, bh) = (b.min.to_array(), b.max.to_array());
                        for a in 0..3 {
                            assert!(f64::from(lo[a]) <= bl[a] && bh[a] <= f64::from(hi[a]));
                        }
                    }
                }
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
    }
}
