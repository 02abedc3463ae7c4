//! Packets of eight rays through [`MeshAccel`]: the batch query
//! [`MeshAccel::nearest_many`], which traces eight coherent rays (camera rays through
//! neighbouring pixels) through the tree together, one ray per lane of an AVX2
//! register.
//!
//! A single ray tests a node's eight children in the eight lanes; a packet tests one
//! child at a time against its eight rays ("ray packets", Wald, Slusallek, Benthin and
//! Wagner, "Interactive Rendering with Coherent Ray Tracing", *Eurographics* 2001; on
//! wide trees as Embree's hybrid traversal does, Benthin, Wald, Woop, Ernst and Mark,
//! "Combining Single and Packet-Ray Tracing for Arbitrary Ray Distributions on the
//! Intel MIC Architecture", *IEEE TVCG* 2012). The box arithmetic per ray and node is
//! about the same either way; what the packet shares is the rest: the node's loads,
//! the ordering of the children, the stack and its branches. The large gain is in the
//! leaves: a leaf table's vertices are projected into the four rays of a half-packet
//! once each, and every triangle then only computes its edge functions
//! (`accel/tri_packet.rs`), where one ray's four-triangle test projects every corner
//! of every triangle. On the benchmark's 2 M coherent rays this is 1.4× the single-ray
//! rate (6.6 against 4.6 Mrays/s per core, `bench/README.md`).
//!
//! # Why every ray gets its single-ray hit
//!
//! Lane `r` of the packet's box test is [`RayBox8::test`](super::RayBox8::test) of ray
//! `r`, operation for operation (the same `f32` values, the same order of operands in
//! `max`/`min`, the same widened far distance), so a ray is in a child's mask exactly
//! when its own test enters that child at its current `t_max`. A ray leaves the packet's
//! traversal of a subtree only when its own test rejects the subtree's box, or when
//! the entry distance its own test computed is beyond its limit (`fast_limit` of its
//! nearest hit so far): the two rules by which the single-ray traversal skips a
//! subtree, which never skip the leaf of the nearest triangle (the conservative test
//! of [`super::super::wide`]). Its leaves are tested with its own values and `t_max`,
//! by the same operations as its own test (`accel/tri_packet.rs`), in table order.
//! So each ray's `t`, and barycentrics, are those of [`MeshAccel::nearest`] bit for
//! bit; only the order in which leaves are visited differs, so on a tie (a ray through
//! a shared edge, two triangles at the same `t`) the triangle reported may be the
//! other one, which `nearest` allows too.
//!
//! A packet is traced for four or more rays on the `f32` fast path whose directions
//! have the same signs and the same dominant axis (so the near and far rows of every
//! box, and the axes of the triangle test, are the same in all lanes); other rays,
//! eight rays of which fewer than four share their signs (random rays), and the rest
//! of a batch that is not a multiple of eight, go one by one.

use super::{
    leaf_shape, table_header, table_words, Customs, Hit, MeshAccel, MeshNode, Overflow, QUAD_LANES,
    TABLE_SPAN, TABLE_VERTICES, WIDTH,
};
use crate::accel::bvh::round_up;
use crate::accel::tri_avx::lanes as tri_lanes;
use crate::accel::tri_packet::{Projected, RayTriLanes};
use crate::accel::wide::{fast_limit, EMPTY};
use crate::accel::wide_avx::{entered, prepare, slab, RayParts, Setup};
use crate::mesh::RayTri;
use crate::ray::Ray;
use std::arch::x86_64::{
    __m128, __m256, _mm256_and_si256, _mm256_blendv_ps, _mm256_castsi256_ps, _mm256_cmp_ps,
    _mm256_cmpeq_epi32, _mm256_cvtss_f32, _mm256_min_ps, _mm256_movemask_ps,
    _mm256_permute2f128_ps, _mm256_permute_ps, _mm256_set1_epi32, _mm256_set1_ps,
    _mm256_setr_epi32, _mm256_setr_ps, _mm256_setzero_ps, _mm_extract_ps, _CMP_LE_OQ,
};

/// The rays of a packet (the eight `f32` lanes of an AVX2 register).
pub(super) const PACKET: usize = 8;

/// What the packet code did, counted in test builds so that the tests can show that
/// each of its paths ran: packets traversed, leaf tables tested a packet at a time,
/// rays redone with the scalar test for an edge function of zero.
#[cfg(test)]
pub(super) static COUNTS: [std::sync::atomic::AtomicUsize; 3] =
    [const { std::sync::atomic::AtomicUsize::new(0) }; 3];

/// Adds one to `COUNTS[i]` in test builds.
#[inline(always)]
fn count(_i: usize) {
    #[cfg(test)]
    COUNTS[_i].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
}

/// The packet traversal's stack: up to `WIDTH − 1` entries pushed per level. A packet
/// that needs more is traced again ray by ray (never seen on the benchmark's rays).
const PACKET_STACK: usize = 48;

/// Eight rays' box-test values, one ray per lane: the lanes of eight [`RayParts`].
struct PacketBox {
    /// Per axis the row of the near planes (`2a` or `2a + 1`, the same for all rays).
    near: [usize; 3],
    /// The origins rounded for the near planes, per axis.
    o_near: [__m256; 3],
    /// The origins rounded for the far planes, per axis.
    o_far: [__m256; 3],
    /// `1/d`, per axis.
    inv: [__m256; 3],
    /// `t_min` rounded down.
    t_min: __m256,
}

/// A subtree the packet still has to visit: a node (`count` 0) or a leaf, the rays
/// that entered it and their entry distances.
#[derive(Clone, Copy, Debug)]
struct Entry {
    /// Each ray's entry distance into the subtree's box.
    tn: __m256,
    /// The node, or the leaf's first table.
    at: u32,
    /// 0 for a node, else the leaf's shape byte.
    count: u32,
    /// The rays (bit `r`: lane `r`) whose test entered the box.
    rays: u32,
}

/// The packet traversal's stack, reused by the packets of a batch (zeroing it per
/// packet took 3 kB of stores).
type Stack = [Entry; PACKET_STACK];

/// Eight values as the lanes of a register.
#[target_feature(enable = "avx2")]
#[inline]
fn row(r: &[f32; 8]) -> __m256 {
    _mm256_setr_ps(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7])
}

/// Lanes 0–2 of `v`.
#[target_feature(enable = "avx2")]
#[inline]
fn xyz(v: __m128) -> [f32; 3] {
    let f = |b: i32| f32::from_bits(b as u32);
    [
        f(_mm_extract_ps::<0>(v)),
        f(_mm_extract_ps::<1>(v)),
        f(_mm_extract_ps::<2>(v)),
    ]
}

/// The axes `kx, ky, kz` of the rays `rays` of a packet (all the same).
#[inline]
fn lanes_axes(lanes: &[Option<Lane>; PACKET], rays: u32) -> [usize; 3] {
    match &lanes[(rays.trailing_zeros() as usize) % PACKET] {
        Some(l) => [l.rt.kx, l.rt.ky, l.rt.kz],
        None => [0, 1, 2],
    }
}

/// The slots of `node` that hold a child (bit `c`: slot `c`).
#[target_feature(enable = "avx2")]
#[inline]
fn occupied(node: &MeshNode) -> u32 {
    let c = &node.child;
    let i = |j: usize| c[j] as i32;
    let row = _mm256_setr_epi32(i(0), i(1), i(2), i(3), i(4), i(5), i(6), i(7));
    let empty = _mm256_cmpeq_epi32(row, _mm256_set1_epi32(EMPTY as i32));
    !(_mm256_movemask_ps(_mm256_castsi256_ps(empty)) as u32) & 0xff
}

/// The lanes of the bits of `m` as a full-lane mask.
#[target_feature(enable = "avx2")]
#[inline]
fn lane_mask(m: u32) -> __m256 {
    let bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    let sel = _mm256_and_si256(_mm256_set1_epi32(m as i32), bits);
    _mm256_castsi256_ps(_mm256_cmpeq_epi32(sel, bits))
}

/// The least of the lanes of `v` in `m` (+∞ for none).
#[target_feature(enable = "avx2")]
#[inline]
fn min_of(v: __m256, m: u32) -> f32 {
    let v = _mm256_blendv_ps(_mm256_set1_ps(f32::INFINITY), v, lane_mask(m));
    let v = _mm256_min_ps(v, _mm256_permute2f128_ps::<1>(v, v));
    let v = _mm256_min_ps(v, _mm256_permute_ps::<0b0100_1110>(v));
    let v = _mm256_min_ps(v, _mm256_permute_ps::<0b1011_0001>(v));
    _mm256_cvtss_f32(v)
}

impl PacketBox {
    /// The packet of `parts`, with the near rows of the direction signs `negs` (the
    /// lanes of rays with other signs are garbage, and must be kept inactive).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn new(parts: &[RayParts; PACKET], negs: i32) -> PacketBox {
        let n = parts.map(|p| xyz(p.o_near));
        let f = parts.map(|p| xyz(p.o_far));
        let i = parts.map(|p| xyz(p.inv));
        let axis = |v: &[[f32; 3]; PACKET], a: usize| row(&std::array::from_fn(|r| v[r][a]));
        PacketBox {
            near: std::array::from_fn(|a| 2 * a + usize::from(negs & (1 << a) != 0)),
            o_near: std::array::from_fn(|a| axis(&n, a)),
            o_far: std::array::from_fn(|a| axis(&f, a)),
            inv: std::array::from_fn(|a| axis(&i, a)),
            t_min: row(&parts.map(|p| p.t_min)),
        }
    }

    /// Child `c` of `node` against the eight rays, each over `[t_min, t_max32]` (per
    /// lane): the entry distances and the mask of the rays that enter it. Lane `r` is
    /// ray `r`'s [`RayBox8::test`](super::RayBox8::test), step for step.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn test(&self, node: &MeshNode, c: usize, t_max32: __m256) -> (__m256, u32) {
        let b = &node.bounds;
        let mut span = (self.t_min, t_max32);
        for a in 0..3 {
            let near = self.near[a];
            // The far row is the other row of the axis.
            let far = near ^ 1;
            let planes = (_mm256_set1_ps(b[near][c]), _mm256_set1_ps(b[far][c]));
            span = slab(planes, (self.o_near[a], self.o_far[a], self.inv[a]), span);
        }
        (span.0, entered(span))
    }
}

/// A ray's part of a packet: its triangle-test values and its nearest hit so far.
#[derive(Clone, Copy)]
struct Lane {
    /// The triangle test's values.
    rt: RayTri,
    /// The box test's, before they go into the packet's lanes.
    parts: RayParts,
    /// The nearest hit's `t` so far (`t_max` before any).
    t_max: f64,
    /// The key a hit at `t_max` must be below (the nearest hit's, once there is one).
    key0: u32,
    /// The nearest hit so far.
    best: Option<Hit>,
}

/// The fewest rays of the same direction signs and dominant axis traced as a packet;
/// fewer go one by one (a packet tests every child for all eight lanes, so a packet of
/// two costs more than two single rays).
const PACKET_MIN: u32 = 4;

impl MeshAccel {
    /// [`MeshAccel::nearest_many_with`] of `rays`, a whole number of packets, or with
    /// `ANY` [`MeshAccel::any_many_with`] (a hit for each ray that is blocked).
    #[target_feature(enable = "avx2,fma,popcnt")]
    pub(super) fn many_avx2<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        rays: &[Ray],
        t_min: f64,
        init: &[(f64, u32)],
        out: &mut [Option<Hit>],
    ) {
        let empty = Entry {
            tn: _mm256_setzero_ps(),
            at: 0,
            count: 0,
            rays: 0,
        };
        let mut stack = [empty; PACKET_STACK];
        let chunks = rays
            .chunks_exact(PACKET)
            .zip(init.chunks_exact(PACKET))
            .zip(out.chunks_exact_mut(PACKET));
        for ((chunk, init), out) in chunks {
            let packet = chunk.try_into().expect("a chunk of PACKET rays");
            let init = init.try_into().expect("a chunk of PACKET rays");
            let hits = self.packet_avx2::<C, ANY>(cust, packet, t_min, init, &mut stack);
            out.copy_from_slice(&hits);
        }
    }

    /// One packet: the eight rays' nearest hits in `[t_min, t_max]` with `(t_max,
    /// key)` from `init`, with `stack` as scratch.
    #[target_feature(enable = "avx2,fma,popcnt")]
    fn packet_avx2<C: Customs, const ANY: bool>(
        &self,
        cust: &C,
        rays: &[Ray; PACKET],
        t_min: f64,
        init: &[(f64, u32); PACKET],
        stack: &mut Stack,
    ) -> [Option<Hit>; PACKET] {
        let mut out = [None; PACKET];
        // Incoherent rays (random ones: eight sign patterns among eight rays) go one by
        // one at once, before any packet setup.
        let signs = |r: &Ray| {
            let d = r.direction;
            [d.x, d.y, d.z].map(f64::is_sign_negative)
        };
        let alike = |k: usize| rays.iter().filter(|r| signs(r) == signs(&rays[k])).count();
        if alike(0) < PACKET_MIN as usize && alike(PACKET - 1) < PACKET_MIN as usize {
            for ((o, ray), &(t_max, key)) in out.iter_mut().zip(rays).zip(init) {
                *o = self.query_avx2::<C, ANY>(cust, ray, t_min, t_max, key);
            }
            return out;
        }
        let mut lanes = [None; PACKET];
        for (r, ray) in rays.iter().enumerate() {
            let (t_max, key0) = init[r];
            match prepare(ray, t_min) {
                Setup::Miss => {
                    out[r] = Self::customs_alone::<C, ANY>(cust, ray, t_min, t_max, key0)
                }
                Setup::Slow => out[r] = self.query_slow::<C, ANY>(cust, ray, t_min, t_max, key0),
                Setup::Fast(rt, parts) => {
                    lanes[r] = Some(Lane {
                        rt,
                        parts,
                        t_max,
                        key0,
                        best: None,
                    })
                }
            }
        }
        let mut left = 0u32;
        for (r, l) in lanes.iter().enumerate() {
            left |= u32::from(l.is_some()) << r;
        }
        let Some(any) = lanes.iter().flatten().next().copied() else {
            return out;
        };
        // The lanes of misses and slow rays are never active: any values do.
        let parts = lanes.map(|l| l.map_or(any.parts, |l| l.parts));
        // One packet per set of direction signs and dominant axis `kz` (which with the
        // signs fixes `kx` and `ky`): a coherent packet has one, or two where its rays
        // cross a plane where one of them changes.
        while left != 0 {
            let first = lanes[left.trailing_zeros() as usize].unwrap_or(any);
            let key = |l: &Lane| (l.parts.negs, l.rt.kz);
            let mut group = 0u32;
            for (r, l) in lanes.iter().enumerate() {
                let same = l.is_some_and(|l| key(&l) == key(&first));
                group |= u32::from(left & (1 << r) != 0 && same) << r;
            }
            let coherent = group.count_ones() >= PACKET_MIN;
            if !coherent {
                // Incoherent rays (random ones: eight sign patterns among eight rays):
                // the rest go one by one, without looking for more groups.
                group = left;
            }
            left &= !group;
            let packed = coherent && {
                let rt = |r: usize| match &lanes[r] {
                    Some(l) if group & (1 << r) != 0 => l.rt,
                    _ => first.rt,
                };
                let tri = [0, 4].map(|h| RayTriLanes::new([0, 1, 2, 3].map(|i| rt(h + i))));
                let pb = PacketBox::new(&parts, first.parts.negs);
                self.traverse_packet::<C, ANY>(
                    &pb,
                    &tri,
                    (cust, rays),
                    &mut lanes,
                    group,
                    t_min,
                    stack,
                )
                .is_ok()
            };
            let mut m = group;
            while m != 0 {
                let r = m.trailing_zeros() as usize;
                m &= m - 1;
                let (t_max, key0) = init[r];
                out[r] = match &lanes[r] {
                    Some(l) if packed => l.best,
                    // Alone (also after a stack overflow: again from the root).
                    Some(_) => self.query_avx2::<C, ANY>(cust, &rays[r], t_min, t_max, key0),
                    None => None,
                };
            }
        }
        out
    }

    /// The leaf `(at, count)` against the packet's rays `active` (whose values `tri`
    /// holds, four to a half): the rays whose nearest hit it shrank. A table of custom
    /// primitives is tested ray by ray.
    #[target_feature(enable = "avx2,fma,popcnt")]
    #[inline]
    fn leaf_packet<C: Customs, const ANY: bool>(
        &self,
        tri: &[RayTriLanes; 2],
        (cust, rays): (&C, &[Ray; PACKET]),
        lanes: &mut [Option<Lane>; PACKET],
        active: u32,
        (at, count): (u32, u32),
        t_min: f64,
    ) -> u32 {
        let mut found = 0;
        let mut g = at as usize;
        let (mut n, mut nv, mut last) = leaf_shape(count as u8);
        loop {
            if C::SOME && nv == 1 {
                let mut m = active;
                while m != 0 {
                    let r = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if let Some(l) = &mut lanes[r] {
                        let (t_max, best) = (&mut l.t_max, &mut l.best);
                        let hit = self.table_custom::<C, ANY>(
                            cust,
                            &rays[r],
                            (g, n, nv),
                            t_min,
                            t_max,
                            best,
                            l.key0,
                        );
                        found |= u32::from(hit) << r;
                    }
                }
            } else {
                // Blocked rays need no further table (with `ANY`).
                let todo = if ANY { active & !found } else { active };
                found |= self.table_packet::<ANY>(tri, lanes, todo, (g, n, nv), t_min);
            }
            if last {
                return found;
            }
            g += table_words(n, nv);
            (n, nv, last) = table_header(self.leaves[g]);
        }
    }

    /// The `n` triangles over `nv` vertices of the leaf table at `g` against the rays
    /// `rays`, each over `[t_min, its nearest hit so far]`, in order: the same hits as
    /// [`MeshAccel::table_avx2`] per ray. The rays whose nearest hit shrank.
    #[target_feature(enable = "avx2,fma,popcnt")]
    #[inline]
    fn table_packet<const ANY: bool>(
        &self,
        tri: &[RayTriLanes; 2],
        lanes: &mut [Option<Lane>; PACKET],
        rays: u32,
        (g, n, nv): (usize, usize, usize),
        t_min: f64,
    ) -> u32 {
        let tab = self.table_span(g);
        let word = |i: usize| tab[i % TABLE_SPAN];
        let rows = table_words(n, 0);
        let [kx, ky, kz] = lanes_axes(lanes, rays);
        count(1);
        let mut found = 0u32;
        // Rays with an edge function of zero: the whole table again, alone (what
        // `table_avx2` does for them too).
        let mut scalar = 0u32;
        for (h, t) in tri.iter().enumerate() {
            let half = (rays >> (4 * h)) & 15;
            if half == 0 {
                continue;
            }
            // Every slot projected, without a branch (those beyond `nv` read other
            // words of the table, and are never used).
            let vertex = |i: usize| {
                let w = |a: usize| f32::from_bits(word(rows + a * nv + i));
                [w(kx), w(ky), w(kz)]
            };
            let p: [Projected; TABLE_VERTICES] = std::array::from_fn(|i| t.project(vertex(i)));
            let mut valid = half;
            for k in 0..n {
                let quad = 7 * (k / QUAD_LANES);
                let shift = 8 * (k % QUAD_LANES);
                let corner = |j: usize| &p[((word(quad + j) >> shift) & 7) as usize];
                let (a, b, c) = (corner(0), corner(1), corner(2));
                let res = RayTriLanes::test(a, b, c, valid);
                if res.zero != 0 {
                    valid &= !res.zero;
                    scalar |= res.zero << (4 * h);
                }
                let mut pass = res.pass;
                if pass == 0 {
                    continue;
                }
                let e = res.e.map(|v| tri_lanes(v));
                let z = [a[2], b[2], c[2]].map(|v| tri_lanes(v));
                while pass != 0 {
                    let l = pass.trailing_zeros() as usize;
                    pass &= pass - 1;
                    let r = 4 * h + l;
                    let Some(lane) = &mut lanes[r] else { continue };
                    let pick = |v: &[[f64; 4]; 3]| [v[0][l], v[1][l], v[2][l]];
                    if let Some(hit) = lane.rt.solve(pick(&e), pick(&z), t_min, lane.t_max) {
                        let id = word(quad + 3 + k % QUAD_LANES);
                        // The single-ray rule: nearer, or as near with a smaller key.
                        if ANY || hit.t < lane.t_max || id < lane.best.map_or(lane.key0, |h| h.1) {
                            lane.t_max = hit.t;
                            lane.best = Some((hit.t, id, hit.b));
                            found |= 1 << r;
                        }
                    }
                }
            }
        }
        while scalar != 0 {
            let r = scalar.trailing_zeros() as usize;
            scalar &= scalar - 1;
            count(2);
            if let Some(lane) = &mut lanes[r] {
                let hit = self.table_scalar::<ANY>(
                    &lane.rt,
                    (g, n, nv),
                    t_min,
                    &mut lane.t_max,
                    &mut lane.best,
                    lane.key0,
                );
                found |= u32::from(hit) << r;
            }
        }
        found
    }

    /// The traversal of the packet's rays `active`: near-first by the least entry
    /// distance of the rays that enter a child, each leaf tested against the rays that
    /// enter it with [`MeshAccel::leaf_packet`]. `Err(Overflow)` if `stack` ran out.
    #[target_feature(enable = "avx2,fma,popcnt")]
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn traverse_packet<C: Customs, const ANY: bool>(
        &self,
        pb: &PacketBox,
        tri: &[RayTriLanes; 2],
        custom: (&C, &[Ray; PACKET]),
        lanes: &mut [Option<Lane>; PACKET],
        active: u32,
        t_min: f64,
        stack: &mut Stack,
    ) -> Result<(), Overflow> {
        count(0);
        let t_max = lanes.map(|l| l.map_or(0.0, |l| l.t_max));
        let mut t_max32 = t_max.map(round_up);
        let mut limit = t_max.map(fast_limit);
        let mut sp = 0usize;
        // With `ANY`, the rays not yet blocked.
        let mut live = active;
        let (mut at, mut count, mut active) = (0u32, 0u32, active);
        // The children of a node entered by some active ray: entries, rays, slot.
        let mut hit = [(_mm256_setzero_ps(), 0u32, 0usize); WIDTH];
        loop {
            if count == 0 {
                let node = &self.nodes[at as usize];
                let tmax = row(&t_max32);
                let mut k = 0;
                // Without a branch per child (which ones are entered is what a
                // predictor cannot guess): every child's result is written, and kept
                // when some ray entered it.
                let mut valid = occupied(node);
                while valid != 0 {
                    let c = valid.trailing_zeros() as usize;
                    valid &= valid - 1;
                    let (tn, m) = pb.test(node, c, tmax);
                    let m = m & active;
                    hit[k] = (tn, m, c);
                    k += usize::from(m != 0);
                }
                let go = |(tn, m, c): (__m256, u32, usize)| Entry {
                    tn,
                    at: node.child[c],
                    count: u32::from(node.count[c]),
                    rays: m,
                };
                if k == 1 {
                    let e = go(hit[0]);
                    (at, count, active) = (e.at, e.count, e.rays);
                    continue;
                }
                if k > 1 {
                    if sp + k - 1 > PACKET_STACK {
                        return Err(Overflow);
                    }
                    // Nearest first by each child's least entry among its rays: an
                    // insertion sort of two to eight.
                    let mut order = [(0f32, 0usize); WIDTH];
                    for (j, h) in hit[..k].iter().enumerate() {
                        let key = min_of(h.0, h.1);
                        let mut i = j;
                        while i > 0 && order[i - 1].0 > key {
                            order[i] = order[i - 1];
                            i -= 1;
                        }
                        order[i] = (key, j);
                    }
                    for &(_, j) in order[1..k].iter().rev() {
                        stack[sp] = go(hit[j]);
                        sp += 1;
                    }
                    let e = go(hit[order[0].1]);
                    (at, count, active) = (e.at, e.count, e.rays);
                    continue;
                }
            } else {
                let mut m =
                    self.leaf_packet::<C, ANY>(tri, custom, lanes, active, (at, count), t_min);
                if ANY {
                    live &= !m;
                    if live == 0 {
                        return Ok(());
                    }
                }
                while m != 0 {
                    let r = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if let Some(lane) = &lanes[r] {
                        t_max32[r] = round_up(lane.t_max);
                        limit[r] = fast_limit(lane.t_max);
                    }
                }
            }
            // The next subtree some ray still has to visit: those whose entry is
            // within their limit.
            loop {
                if sp == 0 {
                    return Ok(());
                }
                sp -= 1;
                let e = &stack[sp];
                let within =
                    _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(e.tn, row(&limit))) as u32;
                let rays = e.rays & within & live;
                if rays != 0 {
                    (at, count, active) = (e.at, e.count, rays);
                    break;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::COUNTS;
    use crate::accel::MeshAccel;
    use crate::math::{Point3, Vec3};
    use crate::mesh::grid::grid;
    use crate::mesh::icosphere::icosphere;
    use crate::mesh::{RayTri, TriangleMesh};
    use crate::ray::Ray;
    use std::sync::atomic::Ordering::Relaxed;

    /// The counters now.
    fn counts() -> [usize; 3] {
        COUNTS.each_ref().map(|c| c.load(Relaxed))
    }

    /// `nearest_many` of `rays` against `nearest` per ray: the same `t` and
    /// barycentrics bit for bit, and the same triangle or one that `m` says is hit at
    /// that `t` with those barycentrics (a tie).
    fn agree(acc: &MeshAccel, m: &TriangleMesh, rays: &[Ray], t_min: f64, t_max: f64) {
        let mut got = Vec::new();
        acc.nearest_many(rays, t_min, t_max, &mut got);
        assert_eq!(got.len(), rays.len());
        for (ray, &g) in rays.iter().zip(&got) {
            let want = acc.nearest(ray, t_min, t_max);
            let bits = |h: Option<(f64, u32, [f64; 3])>| {
                h.map(|(t, _, b)| (t.to_bits(), b.map(f64::to_bits)))
            };
            if let (Some((_, a, _)), Some((t, b, bary))) = (want, g) {
                if a != b {
                    let [p, q, r] = m.vertices(b as usize);
                    let own = RayTri::new(ray)
                        .and_then(|rt| rt.intersect(p, q, r, t_min, t_max))
                        .expect("the reported triangle is hit");
                    assert_eq!((own.t, own.b), (t, bary));
                    continue;
                }
            }
            assert_eq!(bits(g), bits(want), "{ray:?}");
        }
    }

    /// A pinhole's `n × n` rays (row by row, as a camera makes them) from `eye` towards
    /// the origin through a square of half-width `half`.
    fn pinhole(eye: Vec3, n: usize, half: f64) -> Vec<Ray> {
        let fwd = (-eye).normalize();
        let right = fwd.cross(Vec3::new(0.0, 1.0, 0.0)).normalize();
        let up = right.cross(fwd);
        let mut rays = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                let s = |k: usize| ((k as f64 + 0.5) / n as f64 * 2.0 - 1.0) * half;
                rays.push(Ray::new(eye, fwd + right * s(i) - up * s(j)));
            }
        }
        rays
    }

    /// Camera rays at an icosphere, in packets: every ray's hit is its single-ray hit,
    /// and the packets did run (packet traversals and packet leaf tests counted), with
    /// `t_max` both infinite and
    /// cutting the sphere, and a batch that is not a whole number of packets.
    #[test]
    fn coherent_packets_find_the_single_ray_hits() {
        if !MeshAccel::build(&icosphere(0).unwrap()).uses_avx2() {
            return;
        }
        let m = icosphere(5).unwrap();
        let acc = MeshAccel::build(&m);
        let before = counts();
        let rays = pinhole(Vec3::new(0.9, 1.5, 3.0), 61, 0.45);
        for t_max in [f64::INFINITY, 2.6] {
            agree(&acc, &m, &rays, 0.0, t_max);
            // Shadow rays in packets: the single-ray answers, each with its own t_max.
            let t: Vec<f64> = (0..rays.len())
                .map(|k| t_max - (k % 5) as f64 * 0.3)
                .collect();
            let mut blocked = vec![false; rays.len()];
            acc.any_many_with(&crate::accel::NoCustoms, &rays, 0.0, &t, &mut blocked);
            let want: Vec<bool> = rays
                .iter()
                .zip(&t)
                .map(|(r, &t)| acc.any(r, 0.0, t))
                .collect();
            assert_eq!(blocked, want);
            assert!(want.iter().any(|&b| b) && want.iter().any(|&b| !b));
        }
        // From inside: every ray hits, in every direction.
        let inside = pinhole(Vec3::new(0.1, 0.2, 0.3), 40, 2.0);
        agree(&acc, &m, &inside, 0.0, f64::INFINITY);
        let after = counts();
        for (i, what) in ["packets", "packet leaf tables"].iter().enumerate() {
            assert!(after[i] > before[i], "no {what}");
        }
    }

    /// Rays straight down through the vertices and edges of a grid, eight to a packet:
    /// their edge functions are exactly zero, so the packet leaf test hands them to the
    /// scalar test (counted), and every hit is brute force's.
    #[test]
    fn zero_edge_functions_in_packets_take_the_exact_test() {
        if !MeshAccel::build(&icosphere(0).unwrap()).uses_avx2() {
            return;
        }
        let m = grid(16, 16).unwrap();
        let acc = MeshAccel::build(&m);
        let before = counts();
        let mut rays = Vec::new();
        for j in 0..=32 {
            for i in 0..32 {
                let p = Point3::new(f64::from(i) / 32.0, f64::from(j) / 32.0, 1.0);
                rays.push(Ray::new(p, Vec3::new(0.0, 0.0, -1.0)));
            }
        }
        agree(&acc, &m, &rays, 0.0, f64::INFINITY);
        let mut got = Vec::new();
        acc.nearest_many(&rays, 0.0, f64::INFINITY, &mut got);
        for (ray, g) in rays.iter().zip(got) {
            let want = m.intersect_brute(ray, 0.0, f64::INFINITY);
            assert_eq!(g.map(|h| h.0), want.map(|w| w.1.t), "{ray:?}");
        }
        let after = counts();
        assert!(after[2] > before[2], "no ray took the exact test");
    }

    /// Misses, rays off the `f32` fast path and rays of mixed signs mixed into packets,
    /// and intervals with NaN ends or empty: each ray still gets its single-ray answer.
    #[test]
    fn packets_with_odd_rays_find_the_single_ray_hits() {
        let m = icosphere(3).unwrap();
        let acc = MeshAccel::build(&m);
        let mut rays = pinhole(Vec3::new(0.9, 1.5, 3.0), 24, 0.45);
        for (k, r) in rays.iter_mut().enumerate() {
            match k % 11 {
                // A zero direction: no hit.
                3 => *r = Ray::new(r.origin, Vec3::new(0.0, 0.0, 0.0)),
                // A huge origin far out along the ray (off the fast path).
                5 => *r = Ray::new(r.origin - r.direction * 1e31, r.direction),
                // The other way: a sign change inside the packet.
                7 => *r = Ray::new(r.origin, -r.direction),
                _ => {}
            }
        }
        agree(&acc, &m, &rays, 0.0, f64::INFINITY);
        // t_min < 0 puts every ray off the fast path.
        agree(&acc, &m, &rays, -1.0, f64::INFINITY);
        // Hostile intervals: NaN ends, an empty one.
        for (t_min, t_max) in [(0.0, f64::NAN), (f64::NAN, 5.0), (3.0, 2.0)] {
            agree(&acc, &m, &rays, t_min, t_max);
        }
    }
}
