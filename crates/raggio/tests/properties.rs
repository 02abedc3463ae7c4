//! Invariants under random inputs (proptest): hit points lie on the surface, the nearest
//! hit is the minimum over objects, and the shadow query agrees with the nearest hit.

use proptest::prelude::*;
use raggio::color::Color;
use raggio::geometry::{AaBox, Geometry, Plane, Shape, Sphere, Triangle};
use raggio::material::{Flat, Material};
use raggio::math::Vec3;
use raggio::ray::{Ray, RayLanes, RayStats, EPSILON};
use raggio::world::{NearestHit, Object, World};

fn vec3(range: f64) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn direction() -> impl Strategy<Value = Vec3> {
    vec3(1.0).prop_filter("non-zero", |d| d.length() > 1e-3)
}

fn sphere() -> impl Strategy<Value = Sphere> {
    (vec3(1e3), 1e-2..1e3f64).prop_map(|(c, r)| Sphere::new(c, r))
}

fn plane() -> impl Strategy<Value = Plane> {
    (vec3(1e3), direction()).prop_map(|(p, n)| Plane::new(p, n).unwrap())
}

fn geometry() -> impl Strategy<Value = Geometry> {
    prop_oneof![
        sphere().prop_map(Geometry::Sphere),
        plane().prop_map(Geometry::Plane)
    ]
}

/// Any shape the world indexes differently: spheres and planes (arrays of their own),
/// boxes and triangles (the out-of-line path, or the BVH beyond `LINEAR_MAX`).
fn mixed_geometry() -> impl Strategy<Value = Geometry> {
    prop_oneof![
        4 => sphere().prop_map(Geometry::Sphere),
        1 => plane().prop_map(Geometry::Plane),
        2 => (vec3(1e3), vec3(3e2)).prop_filter_map("non-degenerate box", |(a, e)| {
            AaBox::new(a, a + e.abs()).map(Geometry::AaBox)
        }),
        2 => (vec3(1e3), vec3(3e2), vec3(3e2)).prop_filter_map("non-degenerate triangle", |(a, e1, e2)| {
            Triangle::new(a, a + e1, a + e2).map(Geometry::Triangle)
        }),
    ]
}

/// A ray aimed at a random point near `target`, so that a good share of rays hit.
fn ray_towards(target: Vec3, spread: f64) -> impl Strategy<Value = Ray> {
    (vec3(2e3), vec3(spread)).prop_filter_map("distinct", move |(o, jitter)| {
        let d = target + jitter - o;
        (d.length() > 1e-6).then(|| Ray::new(o, d))
    })
}

/// The world's nearest hit and shadow query against an independent search: each
/// object's own nearest root, then the first smallest.
fn check_nearest(geoms: &[Geometry], ray: &Ray, t_max: f64) -> Result<(), TestCaseError> {
    let world = World::new(
        geoms
            .iter()
            .cloned()
            .map(|geometry| Object {
                geometry,
                material: 0,
            })
            .collect(),
        vec![Material::Flat(Flat {
            color: Color::WHITE.into(),
        })],
    );
    let mut best: Option<(f64, usize)> = None;
    for (i, g) in geoms.iter().enumerate() {
        if let Some(t) = g.hit_t(ray, EPSILON, t_max) {
            if best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, i));
            }
        }
    }
    let got = world.nearest_hit(ray, t_max).map(|h| (h.t, h.object));
    prop_assert_eq!(got, best);
    prop_assert_eq!(world.occluded(ray, t_max), best.is_some());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn sphere_hits_lie_on_the_sphere(
        (s, ray) in sphere().prop_flat_map(|s| (Just(s), ray_towards(s.center, s.radius * 1.5)))
    ) {
        if let Some((t, hit)) = s.intersect(&ray, EPSILON, f64::INFINITY) {
            prop_assert!(t >= EPSILON);
            // |p − c| = r up to rounding of the coordinates involved.
            let scale = s.center.abs().max_component() + s.radius;
            let err = ((hit.point - s.center).length() - s.radius).abs();
            prop_assert!(err <= 1e-12 * scale, "off the sphere by {err:e}");
            prop_assert!(hit.error.x >= 0.0 && hit.error.is_finite());
            prop_assert!((hit.normal.length() - 1.0).abs() < 1e-9);
            // The seed's normal (o − c + t d) / r points outward from the centre.
            prop_assert!(hit.normal.dot(hit.point - s.center) > 0.0);
        }
    }

    #[test]
    fn sphere_roots_solve_the_quadratic(s in sphere(), o in vec3(2e3), d in direction()) {
        let ray = Ray::new(o, d);
        if let Some((t0, t1)) = s.roots(&ray) {
            prop_assert!(t0 <= t1);
            for t in [t0, t1] {
                let p = ray.at(t) - s.center;
                // f(p) = |p − c|² − r² ≈ 0, relative to the magnitudes summed.
                let f = p.dot(p) - s.radius * s.radius;
                let mag = (o - s.center).length_squared() + (t * d).length_squared() + s.radius * s.radius;
                prop_assert!(f.abs() <= 1e-9 * mag, "f = {f:e} at t = {t}");
            }
        } else {
            // A miss: the line's distance to the centre exceeds the radius.
            let f = o - s.center;
            let perp = f - d * (f.dot(d) / d.dot(d));
            prop_assert!(perp.length() >= s.radius * (1.0 - 1e-12));
        }
    }

    /// The shadow-ray sphere test multiplies where `hit_t` divides, so the two may differ
    /// only where rounding decides: a ray grazing the sphere, or a root within rounding
    /// of an end of the segment.
    #[test]
    fn the_shadow_ray_sphere_test_agrees_with_the_nearest_hit_one(
        s in sphere(),
        ray in ray_towards(Vec3::ZERO, 1e3),
        t_min in prop_oneof![Just(EPSILON), Just(0.0), 1e-3..10.0f64],
        t_max in prop_oneof![Just(f64::INFINITY), 1.0..5e3f64],
    ) {
        let a = ray.direction.dot(ray.direction);
        let fast = s.occludes_segment(&ray, a, 1.0 / a, t_min, t_max);
        let exact = s.hit_t(&ray, t_min, t_max).is_some();
        if fast != exact {
            let f = ray.origin - s.center;
            let d = ray.direction;
            let perp = f - d * (f.dot(d) / a);
            let grazing = (perp.length() - s.radius).abs() <= 1e-9 * (s.radius + f.length());
            let near_end = s.roots(&ray).is_some_and(|(t0, t1)| {
                [t0, t1].iter().any(|&t| {
                    [t_min, t_max].iter().any(|&e| (t - e).abs() <= 1e-12 * t.abs().max(1.0))
                })
            });
            prop_assert!(grazing || near_end, "fast {fast}, exact {exact}");
        }
    }

    #[test]
    fn plane_hits_lie_on_the_plane(p in plane(), ray in ray_towards(Vec3::ZERO, 1e3)) {
        if let Some((t, hit)) = p.intersect(&ray, EPSILON, f64::INFINITY) {
            prop_assert!(t >= EPSILON && t.is_finite());
            let dist = (hit.point - p.point).dot(p.normal);
            let scale = p.point.abs().max_component() + hit.point.abs().max_component();
            prop_assert!(dist.abs() <= 1e-12 * scale.max(1.0), "off the plane by {dist:e}");
        } else {
            // A miss means parallel, or the plane is behind (or within ε of) the origin.
            let denom = ray.direction.dot(p.normal);
            let t = (p.point - ray.origin).dot(p.normal) / denom;
            prop_assert!(denom == 0.0 || t.is_nan() || t < EPSILON || !t.is_finite());
        }
    }

    #[test]
    fn nearest_hit_is_the_minimum_over_objects(
        geoms in prop::collection::vec(geometry(), 1..8),
        ray in ray_towards(Vec3::ZERO, 500.0),
        t_max in prop_oneof![Just(f64::INFINITY), 1.0..5e3f64],
    ) {
        check_nearest(&geoms, &ray, t_max)?;
    }

    /// Across the linear and the BVH index (up to 40 objects, `LINEAR_MAX` is 8), with
    /// copies of earlier objects to force exact ties, which the earlier object wins.
    #[test]
    fn nearest_hit_is_the_minimum_over_any_number_of_objects(
        mut geoms in prop::collection::vec(mixed_geometry(), 0..40),
        copies in prop::collection::vec(any::<prop::sample::Index>(), 0..4),
        ray in ray_towards(Vec3::ZERO, 800.0),
        t_max in prop_oneof![Just(f64::INFINITY), 1.0..5e3f64],
    ) {
        if !geoms.is_empty() {
            for c in &copies {
                let g = geoms[c.index(geoms.len())].clone();
                geoms.push(g);
            }
        }
        check_nearest(&geoms, &ray, t_max)?;
    }

    /// A batch of rays gets exactly what each ray gets alone ([`World::nearest_many`]
    /// runs the sphere and plane kernels in the widest SIMD lanes, the rest ray by ray),
    /// for any length of batch (full packets and a remainder), also when the rays share
    /// a direction of unit length (its shortcut past the divisions by |d|²) or an
    /// origin (a pinhole's camera rays).
    #[test]
    fn nearest_many_gets_what_each_ray_gets_alone(
        geoms in prop::collection::vec(mixed_geometry(), 0..14),
        rays in prop::collection::vec(ray_towards(Vec3::ZERO, 800.0), 0..19),
        shared in 0..3u8,
        t_max in prop_oneof![Just(f64::INFINITY), 1.0..5e3f64],
    ) {
        let world = World::new(
            geoms.into_iter().map(|geometry| Object { geometry, material: 0 }).collect(),
            vec![Material::Flat(Flat { color: Color::WHITE.into() })],
        );
        let d = Vec3::new(0.0, 0.0, -1.0);
        let rays: Vec<Ray> = rays.iter().map(|r| match shared {
            1 => Ray::new(r.origin, d),
            2 => Ray::new(rays[0].origin, r.direction),
            _ => *r,
        }).collect();
        let mut many = vec![None; rays.len()];
        world.nearest_many(&rays, t_max, &mut many);
        // The portable lanes; the AVX ones are checked against them in `math::lanes`
        // and on whole images in `render`.
        let bits = |h: Option<NearestHit>| h.map(|(t, i, p)| (t.to_bits(), i, p.index, p.barycentrics));
        for (k, ray) in rays.iter().enumerate() {
            let alone = bits(world.nearest_t(ray, t_max));
            prop_assert_eq!(bits(many[k]), alone, "ray {}", k);
            if k + 4 <= rays.len() && k % 4 == 0 {
                let four: RayLanes<wide::f64x4> = RayLanes::new(&rays[k..]);
                let hits = world.nearest_lanes(&four, t_max);
                for j in 0..4 {
                    prop_assert_eq!(bits(hits.get(j)), bits(world.nearest_t(&rays[k + j], t_max)));
                }
            }
        }
    }

    /// A shadow ray does not test the sphere it leaves outwards, nor the plane it starts
    /// on (they are convex: it cannot meet them again), and then starts at the hit point
    /// itself, without the offset off the surface: the answer is still that of the full
    /// query, which offsets the origin and tests every object.
    #[test]
    fn skipping_the_shadow_ray_s_own_sphere_or_plane_changes_nothing(
        geoms in prop::collection::vec(geometry(), 1..6),
        ray in ray_towards(Vec3::ZERO, 500.0),
        wi in direction(),
        far in prop_oneof![Just(f64::INFINITY), 1.0..5e3f64],
    ) {
        let world = World::new(
            geoms.into_iter().map(|geometry| Object { geometry, material: 0 }).collect(),
            vec![Material::Flat(Flat { color: Color::WHITE.into() })],
        );
        let Some(hit) = world.nearest_hit(&ray, f64::INFINITY) else { return Ok(()); };
        let wi = wi.normalize();
        let mut stats = RayStats::default();
        let skipping = world.visible(&hit.surface, hit.object, wi, far, &mut stats);
        let full = world.visible(&hit.surface, usize::MAX, wi, far, &mut stats);
        prop_assert_eq!(skipping, full);
    }
}
