//! `accel::MeshAccel` against brute force over the mesh's own watertight test: the same
//! `t` bit for bit, a reported triangle that really hits there with the reported
//! barycentrics, any-hit ⇔ nearest; watertightness (a million rays from inside an
//! icosphere all hit); the conservative `f32` box test (four- and eight-wide nodes);
//! the AVX2 and SSE2 traversals bit for bit the same; the batch query (packets) too;
//! determinism; memory.

use proptest::prelude::*;
use raggio::accel::wide::{Node4, Node8, RayBox4};
use raggio::accel::MeshAccel;
use raggio::math::{Aabb, Vec3};
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::{RayTri, TriangleMesh};
use raggio::ray::Ray;
use raggio::sampling::mapping::uniform_sphere;
use raggio::sampling::Pcg32;

mod support;
use support::{rays_from_inside, vertex};

/// Checks one query against brute force.
fn agree(
    acc: &MeshAccel,
    m: &TriangleMesh,
    ray: &Ray,
    t_min: f64,
    t_max: f64,
) -> Result<(), String> {
    matches_brute(m, ray, t_min, t_max, acc.nearest(ray, t_min, t_max))?;
    let any = acc.any(ray, t_min, t_max);
    if any != m.intersect_brute(ray, t_min, t_max).is_some() {
        return Err(format!(
            "any {any} but nearest {:?}",
            acc.nearest(ray, t_min, t_max)
        ));
    }
    Ok(())
}

/// Checks a nearest hit `got` of `ray` against brute force: the same `t` bit for bit,
/// and a triangle that is hit there with the reported barycentrics.
fn matches_brute(
    m: &TriangleMesh,
    ray: &Ray,
    t_min: f64,
    t_max: f64,
    got: Option<(f64, u32, [f64; 3])>,
) -> Result<(), String> {
    let want = m.intersect_brute(ray, t_min, t_max);
    match (want, got) {
        (None, None) => {}
        (Some((_, h)), Some((t, tri, b))) => {
            if h.t.to_bits() != t.to_bits() {
                return Err(format!("t: brute {} accel {t} ray {ray:?}", h.t));
            }
            // On a tie either triangle may win; the one reported must hit at t.
            let [p, q, r] = m.vertices(tri as usize);
            let own = RayTri::new(ray)
                .and_then(|rt| rt.intersect(p, q, r, t_min, t_max))
                .ok_or_else(|| format!("reported triangle {tri} does not hit"))?;
            if own.t != t || own.b.map(f64::to_bits) != b.map(f64::to_bits) {
                return Err(format!("triangle {tri}: own {own:?}, reported {t} {b:?}"));
            }
        }
        (w, g) => return Err(format!("brute {w:?} accel {g:?} ray {ray:?}")),
    }
    Ok(())
}

/// A random triangle soup in [−2, 2]³ (f32 vertices) plus a small icosphere.
fn soup(coords: &[f32], level: u32) -> TriangleMesh {
    let ico = icosphere(level).unwrap();
    let mut positions: Vec<[f32; 3]> = ico.positions().to_vec();
    let mut indices: Vec<[u32; 3]> = ico.indices().to_vec();
    for t in coords.chunks_exact(9) {
        let base = positions.len() as u32;
        positions.extend([[t[0], t[1], t[2]], [t[3], t[4], t[5]], [t[6], t[7], t[8]]]);
        indices.push([base, base + 1, base + 2]);
    }
    TriangleMesh::new(positions, None, None, indices).unwrap().0
}

fn component() -> impl Strategy<Value = f64> {
    prop_oneof![4 => -1.0f64..1.0, 1 => Just(0.0), 1 => Just(-0.0)]
}

/// Forty rays as (origin, direction, t_max, t_min): directions with exact zero
/// components, infinite and finite ends, mostly t_min = 0.
fn rays() -> impl Strategy<Value = Vec<([f64; 3], [f64; 3], f64, f64)>> {
    proptest::collection::vec(
        (
            proptest::array::uniform3(-3.0f64..3.0),
            proptest::array::uniform3(component()),
            prop_oneof![Just(f64::INFINITY), 0.0f64..4.0],
            prop_oneof![3 => Just(0.0), 1 => 0.0f64..2.0],
        ),
        40,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn nearest_and_any_equal_brute_force(
        coords in proptest::collection::vec(-2.0f32..2.0, 0..9 * 150),
        level in 0u32..3,
        rays in rays(),
    ) {
        let m = soup(&coords, level);
        let acc = MeshAccel::build(&m);
        prop_assert_eq!(acc.len(), m.triangle_count());
        for (o, d, t_max, t_min) in rays {
            let ray = Ray::new(o.into(), d.into());
            agree(&acc, &m, &ray, t_min, t_max).map_err(TestCaseError::fail)?;
        }
    }

    /// The AVX2 traversal (where the CPU has it) and the SSE2 one return the same
    /// hits, bit for bit (`t`, triangle, barycentrics; `any` too): their box tests do
    /// the same `f32` operations per lane, so they even visit the same nodes.
    #[test]
    fn avx2_and_sse2_traversals_agree_bit_for_bit(
        coords in proptest::collection::vec(-2.0f32..2.0, 0..9 * 150),
        level in 0u32..3,
        rays in rays(),
    ) {
        let m = soup(&coords, level);
        let fast = MeshAccel::build(&m);
        let mut sse2 = fast.clone();
        prop_assert!(!sse2.set_avx2(false));
        let bits = |h: Option<(f64, u32, [f64; 3])>| {
            h.map(|(t, tri, b)| (t.to_bits(), tri, b.map(f64::to_bits)))
        };
        for (o, d, t_max, t_min) in rays {
            let ray = Ray::new(o.into(), d.into());
            prop_assert_eq!(
                bits(fast.nearest(&ray, t_min, t_max)),
                bits(sse2.nearest(&ray, t_min, t_max))
            );
            prop_assert_eq!(fast.any(&ray, t_min, t_max), sse2.any(&ray, t_min, t_max));
            agree(&sse2, &m, &ray, t_min, t_max).map_err(TestCaseError::fail)?;
        }
    }

    /// The batch query (packets of eight coherent rays on AVX2) finds brute force's
    /// hits: bundles of rays from one origin towards nearby points, some whole packets
    /// and some not, mixed with the odd rays of `rays()` (zero components, finite ends,
    /// `t_min > 0`), rays aimed exactly at vertices, and a packet straight down through
    /// vertices (whose edge functions are exactly zero); with and without AVX2, into an
    /// output vector that is not empty at first.
    #[test]
    fn nearest_many_equals_brute_force(
        coords in proptest::collection::vec(-2.0f32..2.0, 0..9 * 150),
        level in 0u32..4,
        seed in any::<u64>(),
        odd in rays(),
        spread in prop_oneof![Just(1e-3), Just(0.05), Just(0.5)],
    ) {
        let m = soup(&coords, level);
        let acc = MeshAccel::build(&m);
        let mut rng = Pcg32::new(seed, 7);
        let mut batch = Vec::new();
        for (b, (o, d, _, _)) in odd.iter().enumerate().take(12) {
            // A bundle of 8 or 13 rays from `o` towards points around `o + d`.
            let o = Vec3::from(*o);
            let aim = o + Vec3::from(*d) + Vec3::new(0.1, 0.2, -0.3);
            for _ in 0..[8, 13][b % 2] {
                let jitter = Vec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64());
                batch.push(Ray::new(o, aim + (jitter - Vec3::splat(0.5)) * spread - o));
            }
            if b % 3 == 0 {
                let [v, ..] = m.indices()[rng.next_u32() as usize % m.triangle_count()];
                batch.push(Ray::new(o, vertex(&m, v) - o));
            }
        }
        // A packet straight down through vertices: edge functions of exactly zero.
        for _ in 0..8 {
            let v = vertex(&m, rng.next_u32() % m.positions().len() as u32);
            batch.push(Ray::new(Vec3::new(v.x, v.y, 3.0), Vec3::new(0.0, 0.0, -1.0)));
        }
        batch.extend(odd.iter().map(|(o, d, _, _)| Ray::new((*o).into(), (*d).into())));
        // And without AVX2 (one by one through the SSE2 traversal).
        let mut sse2 = acc.clone();
        sse2.set_avx2(false);
        for (t_min, t_max) in [(0.0, f64::INFINITY), (0.25, 2.5)] {
            for a in [&acc, &sse2] {
                let mut got = vec![None; 3];
                a.nearest_many(&batch, t_min, t_max, &mut got);
                prop_assert_eq!(got.len(), batch.len());
                for (ray, g) in batch.iter().zip(got) {
                    matches_brute(&m, ray, t_min, t_max, g).map_err(TestCaseError::fail)?;
                }
            }
        }
    }

    /// Rays aimed exactly at vertices and edge midpoints of a closed mesh from
    /// outside: the accelerator finds exactly brute force's hit.
    #[test]
    fn rays_at_vertices_and_edges_equal_brute_force(
        seed in any::<u64>(),
    ) {
        let m = icosphere(2).unwrap();
        let acc = MeshAccel::build(&m);
        let mut rng = Pcg32::new(seed, 3);
        for _ in 0..200 {
            let tri = m.indices()[rng.next_u32() as usize % m.triangle_count()];
            let (a, b) = (vertex(&m, tri[0]), vertex(&m, tri[1]));
            let target = if rng.next_u32() & 1 == 0 { a } else { (a + b) * 0.5 };
            let o = uniform_sphere([rng.next_f64(), rng.next_f64()]) * 3.0;
            let ray = Ray::new(o, target - o);
            agree(&acc, &m, &ray, 0.0, f64::INFINITY).map_err(TestCaseError::fail)?;
        }
    }

    /// The `f32` four-box test accepts every box that the (accurate, here unwidened)
    /// `f64` slab test says the ray crosses: it never loses a hit to rounding.
    #[test]
    fn f32_box_test_is_conservative(
        lo in proptest::array::uniform3(-4.0f32..4.0),
        ext in proptest::array::uniform3(prop_oneof![Just(0.0f32), 0.0f32..2.0]),
        o in proptest::array::uniform3(-5.0f64..5.0),
        d in proptest::array::uniform3(component()),
        on_face in 0usize..4,
        t_max in prop_oneof![Just(f64::INFINITY), 0.0f64..10.0],
    ) {
        let hi = [lo[0] + ext[0], lo[1] + ext[1], lo[2] + ext[2]];
        let mut o = o;
        // Put the origin exactly on a face plane sometimes (the NaN case).
        if on_face < 3 {
            o[on_face] = f64::from(lo[on_face]);
        }
        let b = Aabb::new(
            Vec3::new(lo[0].into(), lo[1].into(), lo[2].into()),
            Vec3::new(hi[0].into(), hi[1].into(), hi[2].into()),
        );
        let ray = Ray::new(o.into(), d.into());
        // The exact-as-possible reference: the f64 slab test without widening.
        let inv = [1.0 / d[0], 1.0 / d[1], 1.0 / d[2]];
        let (mut t0, mut t1) = (0.0f64, t_max);
        for a in 0..3 {
            let (bl, bh) = (b.min.to_array()[a], b.max.to_array()[a]);
            let (n, f) = if inv[a] < 0.0 { (bh, bl) } else { (bl, bh) };
            let tn = (n - o[a]) * inv[a];
            let tf = (f - o[a]) * inv[a];
            if tn > t0 { t0 = tn; }
            if tf < t1 { t1 = tf; }
        }
        let mut node = Node4::EMPTY;
        node.set_bounds(2, &b);
        node.child[2] = 0;
        node.count[2] = 1;
        let t_max32 = if t_max.is_finite() { (t_max as f32).next_up() } else { f32::INFINITY };
        let (_, mask) = RayBox4::new(&ray, 0.0).test(&node, t_max32, t_max);
        if t0 <= t1 {
            prop_assert_eq!(mask, 0b100, "lost a box: t0 {} t1 {}", t0, t1);
        }
        prop_assert_eq!(mask & !0b100, 0);
        // The eight-wide node the accelerator uses: the same decision in every lane (the
        // test runs in quads of four lanes), and empty slots never entered.
        for lane in [1, 6] {
            let mut node = Node8::EMPTY;
            node.set_bounds(lane, &b);
            node.child[lane] = 0;
            node.count[lane] = 1;
            let (_, mask8) = RayBox4::new(&ray, 0.0).test(&node, t_max32, t_max);
            prop_assert_eq!(mask8, (mask >> 2) << lane, "lane {}", lane);
        }
    }
}

/// The `tests/mesh.rs` watertightness test, through the accelerator: rays from inside
/// a closed icosphere aimed exactly at vertices, at edge midpoints and anywhere all hit
/// (`any` and `nearest`), on the AVX2 traversal where the CPU has it and on the SSE2 one.
#[test]
fn a_million_rays_from_inside_an_icosphere_all_hit() {
    for (level, n, avx2) in [
        (1u32, 1_000_000u32, true),
        (5, 300_000, true),
        (5, 300_000, false),
    ] {
        let m = icosphere(level).unwrap();
        let mut acc = MeshAccel::build(&m);
        acc.set_avx2(avx2);
        let misses = rays_from_inside(&m, n)
            .filter(|ray| {
                !acc.any(ray, 0.0, f64::INFINITY) || acc.nearest(ray, 0.0, f64::INFINITY).is_none()
            })
            .count();
        assert_eq!(
            misses, 0,
            "level {level} (avx2 {avx2}): rays escaped the closed mesh"
        );
    }
}

#[test]
fn empty_and_tiny_meshes() {
    let empty = TriangleMesh::new(vec![], None, None, vec![]).unwrap().0;
    let acc = MeshAccel::build(&empty);
    let ray = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0));
    assert!(acc.is_empty());
    assert_eq!(acc.nearest(&ray, 0.0, f64::INFINITY), None);
    assert!(!acc.any(&ray, 0.0, f64::INFINITY));
    let one = TriangleMesh::new(
        vec![[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]],
        None,
        None,
        vec![[0, 1, 2]],
    )
    .unwrap()
    .0;
    let acc = MeshAccel::build(&one);
    let r = Ray::new(Vec3::new(0.25, 0.25, 0.0), Vec3::new(0.0, 0.0, 1.0));
    assert_eq!(
        acc.nearest(&r, 0.0, f64::INFINITY),
        Some((1.0, 0, [0.5, 0.25, 0.25]))
    );
    // A direction whose 1/d overflows f32 takes the f64 box test and still hits.
    let r = Ray::new(Vec3::new(0.25, 0.25, 0.0), Vec3::new(1e-45, 0.0, 1e-40));
    agree(&acc, &one, &r, 0.0, f64::INFINITY).unwrap();
    assert!(acc.nearest(&r, 0.0, f64::INFINITY).is_some());
}

#[test]
fn deterministic_for_any_thread_count() {
    let m = icosphere(6).unwrap();
    let build = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| MeshAccel::build(&m))
    };
    let one = build(1);
    assert_eq!(one, build(2));
    assert_eq!(one, build(3));
}

#[test]
fn memory_per_triangle_is_under_64_bytes_with_the_mesh() {
    let m = icosphere(6).unwrap();
    let acc = MeshAccel::build(&m);
    let per = (m.memory_bytes() + acc.memory_bytes()) as f64 / m.triangle_count() as f64;
    assert!(per < 64.0, "{per} bytes per triangle");
    assert!(acc.depth() <= 12, "depth {}", acc.depth());
}
