//! The BVH against brute force: the nearest hit it finds is the minimum over all
//! primitives, any-hit agrees with it, the build is deterministic and its depth bounded.
//! The builder's binary tree is walked by `benches/support/bvh_walk.rs` (the renderer
//! walks the wide tree `MeshAccel` makes of it, which `tests/mesh_accel.rs` checks).

#[path = "../benches/support/bvh_walk.rs"]
mod bvh_walk;

use proptest::prelude::*;
use raggio::accel::{Bvh, Primitive, MAX_DEPTH, MAX_LEAF_SIZE};
use raggio::geometry::{Shape, Sphere};
use raggio::math::{Aabb, Vec3};
use raggio::ray::{Ray, EPSILON};

/// A sphere as a BVH primitive, through the shape's own `bounds()`.
struct Ball(Sphere);

impl Primitive for Ball {
    fn bounds(&self) -> Aabb {
        self.0.bounds().expect("spheres are bounded")
    }
}

fn balls(spheres: &[Sphere]) -> Vec<Ball> {
    spheres.iter().copied().map(Ball).collect()
}

/// The nearest hit by testing every sphere: (index, t).
fn brute_nearest(spheres: &[Sphere], ray: &Ray, t_max: f64) -> Option<(u32, f64)> {
    let mut best: Option<(u32, f64)> = None;
    for (i, s) in spheres.iter().enumerate() {
        if let Some(t) = s.hit_t(ray, EPSILON, t_max) {
            if best.is_none_or(|(_, b)| t < b) {
                best = Some((i as u32, t));
            }
        }
    }
    best
}

fn bvh_nearest(bvh: &Bvh, spheres: &[Sphere], ray: &Ray, t_max: f64) -> Option<(u32, f64)> {
    bvh_walk::nearest(bvh, ray, EPSILON, t_max, |i, r, tm| {
        spheres[i as usize].hit_t(r, EPSILON, tm)
    })
}

fn bvh_any(bvh: &Bvh, spheres: &[Sphere], ray: &Ray, t_max: f64) -> bool {
    bvh_walk::any(bvh, ray, EPSILON, t_max, |i, r, tm| {
        spheres[i as usize].hit_t(r, EPSILON, tm).is_some()
    })
}

/// Checks nearest (the same distance as brute force, and a primitive that really hits
/// there) and any-hit (exists iff nearest does).
fn agree(bvh: &Bvh, spheres: &[Sphere], ray: &Ray, t_max: f64) -> Result<(), String> {
    let want = brute_nearest(spheres, ray, t_max);
    let got = bvh_nearest(bvh, spheres, ray, t_max);
    match (want, got) {
        (None, None) => {}
        (Some((_, tw)), Some((i, tg))) => {
            if tw != tg {
                return Err(format!("t: brute {tw} bvh {tg} ray {ray:?}"));
            }
            // Ties between primitives may pick either; the one picked must hit there.
            if spheres[i as usize].hit_t(ray, EPSILON, t_max) != Some(tg) {
                return Err(format!("primitive {i} does not hit at {tg}"));
            }
        }
        _ => return Err(format!("brute {want:?} bvh {got:?} ray {ray:?}")),
    }
    let any = bvh_any(bvh, spheres, ray, t_max);
    if any != want.is_some() {
        return Err(format!("any-hit {any} but nearest {want:?}"));
    }
    Ok(())
}

/// Structural invariants: every primitive in exactly one leaf, leaves small, every box
/// encloses its children and its primitives, depth within the stack.
fn check_structure(bvh: &Bvh, prims: &[Aabb]) {
    let mut seen = vec![false; prims.len()];
    for &i in bvh.indices() {
        assert!(!seen[i as usize], "primitive {i} twice");
        seen[i as usize] = true;
    }
    assert!(seen.iter().all(|&s| s), "a primitive is missing");
    let nodes = bvh.nodes();
    let inside = |outer: &Aabb, inner: &Aabb| {
        (0..3).all(|a| outer.min[a] <= inner.min[a] && inner.max[a] <= outer.max[a])
    };
    for (k, n) in nodes.iter().enumerate() {
        let b = n.bounds();
        if n.is_leaf() {
            let count = n.meta as usize;
            assert!((1..=MAX_LEAF_SIZE).contains(&count), "leaf of {count}");
            let first = n.offset as usize;
            for &p in &bvh.indices()[first..first + count] {
                assert!(
                    inside(&b, &prims[p as usize]),
                    "leaf box misses primitive {p}"
                );
            }
        } else {
            assert!(inside(&b, &nodes[k + 1].bounds()));
            assert!(n.offset as usize > k + 1);
            assert!(inside(&b, &nodes[n.offset as usize].bounds()));
        }
    }
    assert!(bvh.depth() <= MAX_DEPTH);
}

fn vec3(range: f64) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn sphere() -> impl Strategy<Value = Sphere> {
    (vec3(100.0), 0.1..20.0f64).prop_map(|(c, r)| Sphere::new(c, r))
}

/// Rays from anywhere in and around the spheres' region (often inside boxes), towards
/// anywhere, with an occasional direction component set to zero (axis-parallel rays).
fn ray() -> impl Strategy<Value = Ray> {
    (vec3(150.0), vec3(150.0), 0u8..8).prop_filter_map("non-zero", |(o, to, zero)| {
        let mut d = to - o;
        for a in 0..3 {
            if zero & (1 << a) != 0 {
                d = match a {
                    0 => Vec3::new(0.0, d.y, d.z),
                    1 => Vec3::new(d.x, 0.0, d.z),
                    _ => Vec3::new(d.x, d.y, 0.0),
                };
            }
        }
        (d.length() > 1e-6).then(|| Ray::new(o, d))
    })
}

fn t_max() -> impl Strategy<Value = f64> {
    prop_oneof![Just(f64::INFINITY), 0.0..3.0f64]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn nearest_and_any_equal_brute_force(
        spheres in prop::collection::vec(sphere(), 0..300),
        rays in prop::collection::vec((ray(), t_max()), 40),
    ) {
        let bvh = Bvh::build(&balls(&spheres));
        let boxes: Vec<Aabb> = spheres.iter().map(|s| s.bounds().unwrap()).collect();
        check_structure(&bvh, &boxes);
        for (ray, t_max) in &rays {
            agree(&bvh, &spheres, ray, *t_max).map_err(TestCaseError::fail)?;
        }
    }

    /// Spheres whose boxes have integer faces and rays starting on those face planes,
    /// parallel to them: the slab test meets 0 · ∞ = NaN and must not cull.
    #[test]
    fn axis_parallel_rays_on_box_faces(
        cells in prop::collection::vec(((-5i32..5, -5i32..5, -5i32..5), 1u8..3), 1..60),
        origin in (-8i32..8, -8i32..8, -8i32..8),
        axis in 0usize..3,
        sign in prop::bool::ANY,
    ) {
        let spheres: Vec<Sphere> = cells
            .iter()
            .map(|&((x, y, z), r)| {
                Sphere::new(Vec3::new(x.into(), y.into(), z.into()), f64::from(r))
            })
            .collect();
        let bvh = Bvh::build(&balls(&spheres));
        let o = Vec3::new(origin.0.into(), origin.1.into(), origin.2.into());
        let mut d = [0.0; 3];
        d[axis] = if sign { 1.0 } else { -1.0 };
        let ray = Ray::new(o, d.into());
        agree(&bvh, &spheres, &ray, f64::INFINITY).map_err(TestCaseError::fail)?;
    }
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

fn random_spheres(n: usize, seed: u64) -> Vec<Sphere> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            let c = Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 200.0 - Vec3::splat(100.0);
            Sphere::new(c, 0.05 + 2.0 * lcg(&mut s))
        })
        .collect()
}

fn random_rays(n: usize, seed: u64) -> Vec<Ray> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            let o = Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 300.0 - Vec3::splat(150.0);
            let to = Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 200.0 - Vec3::splat(100.0);
            Ray::new(o, to - o)
        })
        .collect()
}

#[test]
fn empty_and_single() {
    let ray = Ray::new(Vec3::new(0.0, 0.0, 10.0), Vec3::new(0.0, 0.0, -1.0));
    let bvh = Bvh::build(&balls(&[]));
    assert!(bvh.is_empty() && bvh.nodes().is_empty());
    assert_eq!(bvh_nearest(&bvh, &[], &ray, f64::INFINITY), None);
    assert!(!bvh_any(&bvh, &[], &ray, f64::INFINITY));

    let one = [Sphere::new(Vec3::ZERO, 1.0)];
    let bvh = Bvh::build(&balls(&one));
    assert_eq!(bvh.nodes().len(), 1);
    assert_eq!(bvh_nearest(&bvh, &one, &ray, f64::INFINITY), Some((0, 9.0)));
    assert!(bvh_any(&bvh, &one, &ray, f64::INFINITY));
    assert!(!bvh_any(&bvh, &one, &ray, 8.0));
}

#[test]
fn identical_centroids_split_by_count() {
    // 1000 concentric spheres: no plane separates the centroids.
    let spheres: Vec<Sphere> = (1..=1000)
        .map(|k| Sphere::new(Vec3::new(3.0, -2.0, 1.0), f64::from(k) * 0.01))
        .collect();
    let bvh = Bvh::build(&balls(&spheres));
    let boxes: Vec<Aabb> = spheres.iter().map(|s| s.bounds().unwrap()).collect();
    check_structure(&bvh, &boxes);
    // Halving by count: depth ⌈log₂(1000 / 4)⌉ = 8, not 250.
    assert!(bvh.depth() <= 9, "depth {}", bvh.depth());
    for ray in random_rays(2000, 7) {
        agree(&bvh, &spheres, &ray, f64::INFINITY).unwrap();
    }
    // From the common centre outwards, the smallest sphere is the nearest: t = r/|d|.
    let ray = Ray::new(Vec3::new(3.0, -2.0, 1.0), Vec3::new(0.0, 0.0, 1.0));
    assert_eq!(
        bvh_nearest(&bvh, &spheres, &ray, f64::INFINITY),
        Some((0, 0.01))
    );
}

#[test]
fn huge_and_tiny_boxes() {
    let mut spheres = random_spheres(500, 3);
    // Radii beyond f32's range (the box rounds out to ±∞), and far below its precision.
    spheres.push(Sphere::new(Vec3::new(0.0, 0.0, -1e300), 1e300 * 0.999));
    spheres.push(Sphere::new(Vec3::new(5.0, 5.0, 5.0), 1e39));
    spheres.push(Sphere::new(Vec3::new(1e-3, 2e-3, 3e-3), 1e-30));
    spheres.push(Sphere::new(Vec3::new(1e20, 1e20, 1e20), 1e-10));
    let bvh = Bvh::build(&balls(&spheres));
    let boxes: Vec<Aabb> = spheres.iter().map(|s| s.bounds().unwrap()).collect();
    check_structure(&bvh, &boxes);
    for ray in random_rays(3000, 11) {
        agree(&bvh, &spheres, &ray, f64::INFINITY).unwrap();
        agree(&bvh, &spheres, &ray, 1.0).unwrap();
    }
    // Aimed exactly at the tiny and the far tiny sphere.
    for target in [Vec3::new(1e-3, 2e-3, 3e-3), Vec3::new(1e20, 1e20, 1e20)] {
        let ray = Ray::new(
            Vec3::new(-1.0, 0.5, 0.25),
            target - Vec3::new(-1.0, 0.5, 0.25),
        );
        agree(&bvh, &spheres, &ray, f64::INFINITY).unwrap();
    }
}

#[test]
fn deterministic_for_any_thread_count() {
    // Large enough for the parallel build and parallel binning to kick in.
    let spheres = random_spheres(60_000, 5);
    let prims = balls(&spheres);
    let build = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| Bvh::build(&prims))
    };
    let one = build(1);
    let two = build(2);
    let three = build(3);
    assert_eq!(one.indices(), two.indices());
    assert_eq!(one.nodes(), two.nodes());
    assert_eq!(one, three);
    let boxes: Vec<Aabb> = spheres.iter().map(|s| s.bounds().unwrap()).collect();
    check_structure(&one, &boxes);
    for ray in random_rays(500, 13) {
        agree(&one, &spheres, &ray, f64::INFINITY).unwrap();
    }
}

#[test]
fn depth_bounded_for_pathological_input() {
    // Centroids in geometric progression: each binned split can peel off only the
    // largest few, so an unchecked SAH build would be about as deep as the input is long.
    let spheres: Vec<Sphere> = (0..2000)
        .map(|k| {
            let x = 1.04f64.powi(k);
            Sphere::new(Vec3::new(x, 0.0, 0.0), x * 1e-3)
        })
        .collect();
    let bvh = Bvh::build(&balls(&spheres));
    let boxes: Vec<Aabb> = spheres.iter().map(|s| s.bounds().unwrap()).collect();
    check_structure(&bvh, &boxes);
    assert!(bvh.depth() <= MAX_DEPTH, "depth {}", bvh.depth());
    // Rays along the axis through all of them, from both ends and from within.
    for (o, d) in [
        (-1.0, 1.0),
        (1e35, -1.0),
        (1.04f64.powi(1000), 1.0),
        (1.04f64.powi(1000), -1.0),
    ] {
        let ray = Ray::new(Vec3::new(o, 0.0, 0.0), Vec3::new(d, 0.0, 0.0));
        agree(&bvh, &spheres, &ray, f64::INFINITY).unwrap();
    }
}

#[test]
fn memory_is_small() {
    let spheres = random_spheres(100_000, 17);
    let bvh = Bvh::build(&balls(&spheres));
    let per_prim = bvh.memory_bytes() as f64 / spheres.len() as f64;
    // 32-byte nodes and 4-byte indices. Singleton leaves would give 2N − 1 nodes, 68
    // bytes per primitive; leaves of at least two (MIN_LEAF_SIZE) keep it near 1.2N.
    assert!(per_prim < 48.0, "{per_prim} bytes per primitive");
    assert!(bvh.nodes().len() < spheres.len() * 3 / 2);
}
