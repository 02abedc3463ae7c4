//! The binary [`Bvh`]'s own traversals, nearest hit and any hit, over the tree the
//! builder makes (before `MeshAccel` collapses it into the renderer's wide tree): what
//! `tests/bvh.rs` checks the builder's boxes with, and what `benches/bvh.rs` and
//! `examples/bvh_scaling.rs` time against the `obvhs` and `bvh` crates. The renderer
//! never walks the binary tree, so this lives beside the tests and benchmarks, not in the
//! library.

#![allow(dead_code)]
// `!(entry <= t_max)` on purpose: a miss's entry is NaN, and must count as beyond.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use raggio::accel::{Bvh, RayBox, MAX_DEPTH};
use raggio::ray::Ray;

/// The nearest hit along `ray` in `[t_min, t_max]`: `hit(prim, ray, t_max)` tests
/// primitive `prim` (an index into the slice the BVH was built from) and returns
/// its hit distance if it is below the current `t_max` (and at least `t_min`, which
/// the callback applies). Returns the winner's index and distance.
///
/// Traversal is ordered: of the two children the one the ray enters first is
/// visited first, so `t_max` shrinks early and the far child is often culled
/// (pbrt-v4 §7.3.5 orders by the split axis's sign; ordering by the boxes' entry
/// distances costs the same two box tests and orders random rays better). The stack
/// is a fixed array; nothing is allocated.
#[inline]
pub fn nearest<F>(bvh: &Bvh, ray: &Ray, t_min: f64, t_max: f64, mut hit: F) -> Option<(u32, f64)>
where
    F: FnMut(u32, &Ray, f64) -> Option<f64>,
{
    if bvh.nodes().is_empty() {
        return None;
    }
    let rb = RayBox::new(ray);
    let mut t_max = t_max;
    let mut best = None;
    if !(rb.entry(&bvh.nodes()[0], t_min, t_max) <= t_max) {
        return None;
    }
    // Entries are (node, entry distance): a popped node whose box the ray enters
    // beyond the current nearest hit is skipped without being read.
    let mut stack = [(0u32, 0.0f64); MAX_DEPTH + 1];
    let mut sp = 0;
    let mut at = 0usize;
    loop {
        let node = &bvh.nodes()[at];
        if node.is_leaf() {
            let first = node.offset as usize;
            for &prim in &bvh.indices()[first..first + node.meta as usize] {
                if let Some(t) = hit(prim, ray, t_max) {
                    if t <= t_max {
                        t_max = t;
                        best = Some((prim, t));
                    }
                }
            }
        } else {
            // Both children's boxes are tested here, and the nearer entered first
            // (ordered by entry distance, which also serves random rays whose
            // direction says little about which child is nearer).
            let (a, b) = (at + 1, node.offset as usize);
            let ta = rb.entry(&bvh.nodes()[a], t_min, t_max);
            let tb = rb.entry(&bvh.nodes()[b], t_min, t_max);
            // A miss (NaN) sorts last.
            let (near, tn, far, tf) = if ta <= tb || tb.is_nan() {
                (a, ta, b, tb)
            } else {
                (b, tb, a, ta)
            };
            if tn <= t_max {
                if tf <= t_max {
                    stack[sp] = (far as u32, tf);
                    sp += 1;
                }
                at = near;
                continue;
            }
        }
        loop {
            if sp == 0 {
                return best;
            }
            sp -= 1;
            let (next, t) = stack[sp];
            if t <= t_max {
                at = next as usize;
                break;
            }
        }
    }
}

/// Whether anything is hit in `[t_min, t_max]` (the shadow-ray query): stops at the
/// first primitive for which `hit(prim, ray, t_max)` is true.
#[inline]
pub fn any<F>(bvh: &Bvh, ray: &Ray, t_min: f64, t_max: f64, mut hit: F) -> bool
where
    F: FnMut(u32, &Ray, f64) -> bool,
{
    if bvh.nodes().is_empty() {
        return false;
    }
    let rb = RayBox::new(ray);
    let mut stack = [0u32; MAX_DEPTH + 1];
    let mut sp = 0;
    let mut at = 0usize;
    loop {
        let node = &bvh.nodes()[at];
        if rb.hits(node, t_min, t_max) {
            if node.is_leaf() {
                let first = node.offset as usize;
                for &prim in &bvh.indices()[first..first + node.meta as usize] {
                    if hit(prim, ray, t_max) {
                        return true;
                    }
                }
            } else {
                stack[sp] = node.offset;
                sp += 1;
                at += 1;
                continue;
            }
        }
        if sp == 0 {
            return false;
        }
        sp -= 1;
        at = stack[sp] as usize;
    }
}
