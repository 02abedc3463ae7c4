//! The shapes of RTFGU ch. 19–21 against independent analytic truths: bounds contain
//! every hit, a transformed sphere is the closed-form ellipsoid, normals under
//! non-uniform scale are perpendicular to the surface, the torus agrees with a dense
//! numerical root search, and shadow rays leave transformed surfaces cleanly.

use proptest::prelude::*;
use raggio::geometry::{
    AaBox, Annulus, Cylinder, Geometry, Instance, Shape, Sphere, Torus, Triangle,
};
use raggio::math::{Transform, Vec3};
use raggio::ray::{Ray, EPSILON};
use raggio::world::offset_ray_origin;
use std::sync::Arc;

fn vec3(range: f64) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn direction() -> impl Strategy<Value = Vec3> {
    vec3(1.0).prop_filter("non-zero", |d| d.length() > 1e-2)
}

/// A random affine transform: non-uniform scale, rotation about a random axis, translation.
fn transform() -> impl Strategy<Value = Transform> {
    (
        (0.2..3.0f64, 0.2..3.0f64, 0.2..3.0f64),
        direction(),
        -180.0..180.0f64,
        vec3(5.0),
    )
        .prop_map(|((sx, sy, sz), axis, angle, t)| {
            Transform::scale(Vec3::new(sx, sy, sz))
                .unwrap()
                .then(&Transform::rotate(axis, angle).unwrap())
                .then(&Transform::translate(t))
        })
}

fn shape() -> impl Strategy<Value = Geometry> {
    prop_oneof![
        (vec3(3.0), vec3(3.0), vec3(3.0))
            .prop_filter_map("area", |(a, b, c)| Triangle::new(a, b, c)
                .map(Geometry::Triangle)),
        (vec3(3.0), (0.1..3.0f64, 0.1..3.0f64, 0.1..3.0f64)).prop_map(|(m, (x, y, z))| {
            Geometry::AaBox(AaBox::new(m, m + Vec3::new(x, y, z)).unwrap())
        }),
        (vec3(3.0), direction(), 0.0..1.0f64, 1.0..3.0f64)
            .prop_map(|(c, n, i, o)| Geometry::Annulus(Annulus::new(c, n, i, o).unwrap())),
        (-2.0..0.0f64, 0.1..2.0f64, 0.1..2.0f64, any::<bool>())
            .prop_map(|(y0, h, r, c)| Geometry::Cylinder(Cylinder::new(y0, y0 + h, r, c).unwrap())),
        (0.5..3.0f64, 0.05..0.95f64)
            .prop_map(|(a, k)| Geometry::Torus(Torus::new(a, a * k).unwrap())),
    ]
}

fn any_shape() -> impl Strategy<Value = Geometry> {
    prop_oneof![
        shape(),
        (shape(), transform())
            .prop_map(|(g, t)| Geometry::Instance(Box::new(Instance::new(Arc::new(g), t)))),
    ]
}

/// Rotation of `v` about the unit `k` by `deg` (Rodrigues' vector form), written out
/// here independently of `Transform`.
fn rodrigues(v: Vec3, k: Vec3, deg: f64) -> Vec3 {
    let (s, c) = deg.to_radians().sin_cos();
    v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c))
}

/// The ellipsoid with centre `c`, orthonormal axes `e` and semi-axes `s`: the smallest
/// root ≥ t_min of Σ ((o + t d − c)·eᵢ / sᵢ)² = 1, and the normal ∇ there.
fn ellipsoid(c: Vec3, e: [Vec3; 3], s: [f64; 3], r: &Ray, t_min: f64) -> Option<(f64, Vec3)> {
    let q = r.origin - c;
    let (mut a, mut b, mut cc) = (0.0, 0.0, -1.0);
    for i in 0..3 {
        let (qi, di) = (q.dot(e[i]) / s[i], r.direction.dot(e[i]) / s[i]);
        a += di * di;
        b += 2.0 * qi * di;
        cc += qi * qi;
    }
    let disc = b * b - 4.0 * a * cc;
    if disc < 0.0 {
        return None;
    }
    let t = [
        (-b - disc.sqrt()) / (2.0 * a),
        (-b + disc.sqrt()) / (2.0 * a),
    ]
    .into_iter()
    .find(|&t| t >= t_min)?;
    let p = r.at(t) - c;
    let n = (0..3).fold(Vec3::ZERO, |n, i| n + e[i] * (p.dot(e[i]) / (s[i] * s[i])));
    Some((t, n.normalize()))
}

/// Signed distance to the torus (a, b) about y: positive outside the tube.
fn torus_distance(a: f64, b: f64, p: Vec3) -> f64 {
    let rho = (p.x * p.x + p.z * p.z).sqrt();
    ((rho - a).powi(2) + p.y * p.y).sqrt() - b
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn bounds_contain_every_hit(g in any_shape(), o in vec3(10.0), target in vec3(3.0)) {
        let ray = Ray::new(o, target - o);
        prop_assume!(ray.direction.length() > 1e-3);
        let b = g.bounds().expect("bounded");
        if let Some((t, s)) = g.intersect(&ray, EPSILON, f64::INFINITY) {
            let slack = Vec3::splat(1e-9 * (1.0 + b.diagonal().max_component()));
            let grown = raggio::math::Aabb::new(b.min - slack, b.max + slack);
            prop_assert!(grown.contains(s.point), "{:?} outside {:?}", s.point, b);
            prop_assert!(grown.contains(ray.at(t)));
            prop_assert!((s.normal.length() - 1.0).abs() < 1e-9);
            prop_assert!(s.error.is_finite() && s.error.x >= 0.0);
        }
    }

    #[test]
    fn transformed_sphere_is_the_closed_form_ellipsoid(
        (sx, sy, sz) in (0.2..3.0f64, 0.2..3.0f64, 0.2..3.0f64),
        axis in direction(), angle in -180.0..180.0f64, shift in vec3(5.0),
        o in vec3(12.0), target in vec3(3.0),
    ) {
        let t = Transform::scale(Vec3::new(sx, sy, sz)).unwrap()
            .then(&Transform::rotate(axis, angle).unwrap())
            .then(&Transform::translate(shift));
        let inst = Instance::new(Arc::new(Geometry::Sphere(Sphere::new(Vec3::ZERO, 1.0))), t);
        let k = axis.normalize();
        let e = [rodrigues(Vec3::X, k, angle), rodrigues(Vec3::Y, k, angle), rodrigues(Vec3::Z, k, angle)];
        let ray = Ray::new(o, target - o);
        prop_assume!(ray.direction.length() > 1e-3);
        let want = ellipsoid(shift, e, [sx, sy, sz], &ray, EPSILON);
        let got = inst.intersect(&ray, EPSILON, f64::INFINITY);
        match (want, got) {
            (Some((tw, nw)), Some((tg, s))) => {
                prop_assert!((tw - tg).abs() <= 1e-9 * (1.0 + tw), "t {tw} vs {tg}");
                prop_assert!((nw - s.normal).length() < 1e-7, "n {nw:?} vs {:?}", s.normal);
                // `local` is the point on the unit sphere.
                prop_assert!((s.local.length() - 1.0).abs() < 1e-12);
            }
            (None, None) => {}
            // Only a ray grazing within rounding may disagree.
            (w, g) => {
                let near = |t: f64| {
                    let p = ray.at(t);
                    t.is_finite() && p.is_finite()
                };
                let t = w.map(|x| x.0).or(g.map(|x| x.0)).unwrap();
                let q = ray.at(t) - shift;
                let f: f64 = (0..3).map(|i| (q.dot(e[i]) / [sx, sy, sz][i]).powi(2)).sum();
                prop_assert!(near(t) && (f - 1.0).abs() < 1e-6, "disagree {w:?} {g:?}");
            }
        }
    }

    #[test]
    fn normals_under_non_uniform_scale_are_perpendicular(
        g in shape(), t in transform(), o in vec3(12.0), target in vec3(2.0),
        (u, v) in (direction(), direction()),
    ) {
        let inst = Geometry::Instance(Box::new(Instance::new(Arc::new(g), t)));
        let ray = Ray::new(o, target - o);
        prop_assume!(ray.direction.length() > 1e-2);
        let Some((t0, s)) = inst.intersect(&ray, EPSILON, f64::INFINITY) else { return Ok(()) };
        // Parallel rays offset by δ hit nearby surface points p': the chord p' − p is
        // perpendicular to the normal up to O(δ) (smooth surface) — unless it crosses an
        // edge or jumps to another part, which the distance filter rejects.
        let dn = ray.direction.normalize();
        let delta = 1e-6;
        for w in [u, v] {
            let w = (w - dn * w.dot(dn)).try_normalize();
            let Some(w) = w else { continue };
            let r2 = Ray::new(ray.origin + w * delta, ray.direction);
            if let Some((t1, s1)) = inst.intersect(&r2, EPSILON, f64::INFINITY) {
                let chord = s1.point - s.point;
                let same_face = (s1.normal - s.normal).length() < 1e-3 && (t1 - t0).abs() < 1e-3;
                if same_face && chord.length() > 1e-9 {
                    let cos = chord.normalize().dot(s.normal).abs();
                    prop_assert!(cos < 1e-3, "chord·n = {cos}");
                }
            }
        }
    }

    #[test]
    fn torus_matches_a_dense_root_search(
        a in 0.5..3.0f64, k in 0.05..0.95f64, o in vec3(8.0), target in vec3(2.0),
    ) {
        let b = a * k;
        let torus = Torus::new(a, b).unwrap();
        let ray = Ray::new(o, target - o);
        prop_assume!(ray.direction.length() > 1e-2);
        // Sample the signed distance along the ray densely; bisect the first sign change.
        let t_end = 2.0 * (o.length() + a + b) / ray.direction.length();
        let n = 20_000;
        let f = |t: f64| torus_distance(a, b, ray.at(t));
        let mut dense = None;
        let mut prev = (EPSILON, f(EPSILON));
        for i in 1..=n {
            let t = EPSILON + t_end * i as f64 / n as f64;
            let ft = f(t);
            if (ft < 0.0) != (prev.1 < 0.0) {
                let (mut lo, mut hi) = (prev.0, t);
                for _ in 0..100 {
                    let m = 0.5 * (lo + hi);
                    if (f(m) < 0.0) == (prev.1 < 0.0) { lo = m } else { hi = m }
                }
                dense = Some(0.5 * (lo + hi));
                break;
            }
            prev = (t, ft);
        }
        let got = torus.hit_t(&ray, EPSILON, f64::INFINITY);
        let scale = 1.0 + t_end;
        match (dense, got) {
            (Some(d), Some(g)) => {
                // The solver may find a tangent pair the sampling stepped over, never a
                // later root.
                prop_assert!(g <= d + 1e-9 * scale, "solver {g} after dense {d}");
                prop_assert!(f(g).abs() < 1e-7 * scale, "solver root off the surface: {}", f(g));
            }
            (Some(d), None) => prop_assert!(false, "solver missed the root at {d}"),
            (None, Some(g)) => prop_assert!(f(g).abs() < 1e-7 * scale, "spurious root {g}: {}", f(g)),
            (None, None) => {}
        }
    }

    #[test]
    fn shadow_rays_leave_transformed_surfaces_cleanly(
        t in transform(), far in vec3(1e4), o in vec3(20.0), target in vec3(2.0), w in direction(),
    ) {
        // A non-uniformly scaled sphere far from the origin: the world point carries the
        // rounding of the transform, and the offset origin must still clear the surface.
        let t = t.then(&Transform::translate(far));
        let inst = Geometry::Instance(Box::new(Instance::new(
            Arc::new(Geometry::Sphere(Sphere::new(Vec3::ZERO, 1.0))), t)));
        let centre = t.point(Vec3::ZERO);
        let ray = Ray::new(centre + o, target - o);
        prop_assume!(ray.direction.length() > 1e-3);
        let Some((_, s)) = inst.intersect(&ray, EPSILON, f64::INFINITY) else { return Ok(()) };
        // An outgoing direction on the outer side of the surface.
        let w = w.normalize();
        let w = if w.dot(s.normal) > 0.0 { w } else { -w };
        prop_assume!(w.dot(s.normal) > 1e-3);
        let origin = offset_ray_origin(&s, w);
        // The origin moved to the outer side of the surface, by more than the point's
        // error bound along the normal.
        let moved = origin - s.point;
        prop_assert!(moved.dot(s.normal) > 0.0);
        prop_assert!(moved.abs().dot(s.normal.abs()) >= s.error.dot(s.normal.abs()) * 0.999);
        // And a shadow ray from it does not hit the surface it left (t tiny = acne).
        let shadow = Ray::new(origin, w);
        if let Some(h) = inst.hit_t(&shadow, 0.0, f64::INFINITY) {
            prop_assert!(h > 1e-6, "self-hit at t = {h:e}");
        }
    }
}

#[test]
fn instances_share_one_shape() {
    let shared = Arc::new(Geometry::Torus(Torus::new(1.0, 0.25).unwrap()));
    let a = Instance::new(shared.clone(), Transform::translate(Vec3::X));
    let b = Instance::new(shared.clone(), Transform::rotate(Vec3::X, 90.0).unwrap());
    assert!(Arc::ptr_eq(&a.shape, &b.shape));
    // An instance of an instance composes: first the inner transform, then the outer.
    let outer = Instance::new(
        Arc::new(Geometry::Instance(Box::new(a.clone()))),
        Transform::scale(Vec3::splat(2.0)).unwrap(),
    );
    assert!(Arc::ptr_eq(&outer.shape, &shared));
    assert_eq!(outer.transform.point(Vec3::ZERO), Vec3::new(2.0, 0.0, 0.0));
    // rotate_x = 90 turns the torus's axis from y to z: a ray down z through the hole
    // misses, one down y at x = 1 hits.
    let hole = Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
    assert!(b.hit_t(&hole, EPSILON, f64::INFINITY).is_none());
    let tube = Ray::new(Vec3::new(1.0, 0.0, 5.0), -Vec3::Z);
    let t = b.hit_t(&tube, EPSILON, f64::INFINITY).unwrap();
    assert!((t - 4.75).abs() < 1e-12, "{t}");
}
