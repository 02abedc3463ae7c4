//! The watertight triangle test of [`crate::mesh::watertight`] on one triangle and four
//! rays at once, in AVX2 registers, for the ray packets of [`super::MeshAccel`]
//! (`accel/mesh_accel/packet.rs`).
//!
//! [`super::tri_avx`] puts four triangles of one ray in the lanes; here the lanes are
//! four rays with the same axes `kx, ky, kz`, so a leaf table's vertices are projected
//! into the rays' frames once each (eight at most) and every triangle then only
//! gathers its three projected corners and computes its three edge functions: about a
//! third of the work per ray and triangle of the four-triangle test, which projects
//! every corner of every triangle.
//!
//! # Why the results are bit for bit those of the scalar test
//!
//! Lane `r` does the operations of [`RayTri::project`] and
//! [`RayTri::intersect_projected`] for ray `r`, in the same order and with the same
//! roundings: `(p − o)` per axis, `x − sx·z`, `y − sy·z`, `p·q − r·s` (packed
//! `vsubpd`/`vmulpd` are their scalar forms per lane, and Rust never fuses a multiply
//! and an add on its own); the vertex is the mesh's `f32` widened exactly. As in
//! [`super::tri_avx`], a lane with an edge function of exactly zero is reported for the
//! caller to redo with the scalar test (its exact fallback), the sign test runs on the
//! sign bits (no valid lane has a zero then, and none is NaN on the fast path), and a
//! lane that passes it is finished by [`RayTri::solve`], the scalar test's own tail.
//!
//! Like [`super::tri_avx`], every function here is a safe `#[target_feature]` function
//! whose intrinsics take no pointers.

use crate::mesh::RayTri;
use std::arch::x86_64::{
    __m256d, _mm256_cmp_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_or_pd, _mm256_set1_pd,
    _mm256_setr_pd, _mm256_setzero_pd, _mm256_sub_pd, _CMP_EQ_OQ,
};

/// Four rays' [`RayTri`] values, one ray per lane: the origins on the axes
/// `kx, ky, kz` and the shears `sx`, `sy`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayTriLanes {
    /// The origins' components on the axes `kx, ky, kz`.
    o: [__m256d; 3],
    /// The shears `sx`, `sy`.
    s: [__m256d; 2],
}

/// A vertex in four rays' frames: `x`, `y` and the unscaled `z` per lane.
pub(crate) type Projected = [__m256d; 3];

/// What [`RayTriLanes::test`] finds for one triangle.
pub(crate) struct Lanes4 {
    /// The lanes with an edge function of exactly zero (for the scalar test).
    pub zero: u32,
    /// The lanes that pass the sign test (none of `zero`).
    pub pass: u32,
    /// `u`, `v`, `w`.
    pub e: [__m256d; 3],
}

impl RayTriLanes {
    /// The rays `rts`, which must all have the same axes `kx, ky, kz`.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn new(rts: [RayTri; 4]) -> RayTriLanes {
        let k = [rts[0].kx, rts[0].ky, rts[0].kz];
        let v = |f: &dyn Fn(&RayTri) -> f64| {
            _mm256_setr_pd(f(&rts[0]), f(&rts[1]), f(&rts[2]), f(&rts[3]))
        };
        RayTriLanes {
            o: k.map(|a| v(&|r| r.origin.to_array()[a])),
            s: [v(&|r| r.sx), v(&|r| r.sy)],
        }
    }

    /// The vertex `p` (its coordinates on the axes `kx, ky, kz`) in the four rays'
    /// frames: [`RayTri::project`] per lane.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn project(&self, p: [f32; 3]) -> Projected {
        let get = |a: usize| _mm256_sub_pd(_mm256_set1_pd(f64::from(p[a])), self.o[a]);
        let z = get(2);
        [
            _mm256_sub_pd(get(0), _mm256_mul_pd(self.s[0], z)),
            _mm256_sub_pd(get(1), _mm256_mul_pd(self.s[1], z)),
            z,
        ]
    }

    /// The triangle of projected corners `a`, `b`, `c` against the lanes `valid`: the
    /// edge functions and the sign test of [`RayTri::intersect_projected`].
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn test(a: &Projected, b: &Projected, c: &Projected, valid: u32) -> Lanes4 {
        // edge(p, q) = p.x·q.y − p.y·q.x; u = edge(c, b), v = edge(a, c), w = edge(b, a).
        let edge = |p: &Projected, q: &Projected| {
            _mm256_sub_pd(_mm256_mul_pd(p[0], q[1]), _mm256_mul_pd(p[1], q[0]))
        };
        let (u, v, w) = (edge(c, b), edge(a, c), edge(b, a));
        let zero = _mm256_setzero_pd();
        let eq = |e| _mm256_cmp_pd::<_CMP_EQ_OQ>(e, zero);
        let zeros = _mm256_movemask_pd(_mm256_or_pd(_mm256_or_pd(eq(u), eq(v)), eq(w))) as u32;
        let sign = |e| _mm256_movemask_pd(e) as u32;
        let (su, sv, sw) = (sign(u), sign(v), sign(w));
        let out = (su ^ sv) | (su ^ sw);
        let zero = zeros & valid;
        Lanes4 {
            zero,
            pass: valid & !out & !zero,
            e: [u, v, w],
        }
    }
}
