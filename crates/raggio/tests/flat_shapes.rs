//! Rectangles and disks under random inputs (proptest): a ray aimed at a known point of
//! the shape hits it there, with the `(u, v)` it was built from, and a point outside is
//! missed; uniform area samples lie on the shape.

use proptest::prelude::*;
use raggio::geometry::{Disk, Rectangle, Shape};
use raggio::math::Vec3;
use raggio::ray::{Ray, EPSILON};

fn vec3(range: f64) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Edges that span a parallelogram that is not too thin (|sin| of the angle ≥ 0.1).
fn edges() -> impl Strategy<Value = (Vec3, Vec3)> {
    (vec3(10.0), vec3(10.0)).prop_filter("well-shaped", |(a, b)| {
        a.length() > 0.1 && b.length() > 0.1 && a.cross(*b).length() > 0.1 * a.length() * b.length()
    })
}

proptest! {
    #[test]
    fn rectangle_is_hit_at_the_aimed_point(
        p0 in vec3(100.0),
        (a, b) in edges(),
        u in 0.01..0.99f64,
        v in 0.01..0.99f64,
        o in vec3(200.0),
    ) {
        let r = Rectangle::new(p0, a, b).unwrap();
        let target = p0 + a * u + b * v;
        let d = target - o;
        // Not too grazing, so t is well-conditioned.
        prop_assume!(d.normalize().dot(r.normal()).abs() > 0.05 && d.length() > 1.0);
        let ray = Ray::new(o, d);
        let t = r.hit_t(&ray, EPSILON, f64::INFINITY);
        prop_assert!(t.is_some());
        let t = t.unwrap();
        prop_assert!((t - 1.0).abs() < 1e-9, "t = {t}");
        let s = r.surface_at(&ray, t);
        prop_assert!((s.uv[0] - u).abs() < 1e-7 && (s.uv[1] - v).abs() < 1e-7, "{:?} vs {u}, {v}", s.uv);
        prop_assert!(r.bounds().unwrap().contains(target));
        // Aimed beyond the edge `u = 1` (by 10 % of the edge): a miss.
        let outside = p0 + a * 1.1 + b * v;
        let miss = Ray::new(o, outside - o);
        prop_assume!((outside - o).normalize().dot(r.normal()).abs() > 0.05);
        prop_assert!(r.hit_t(&miss, EPSILON, f64::INFINITY).is_none());
    }

    #[test]
    fn disk_is_hit_inside_and_missed_outside(
        c in vec3(100.0),
        n in vec3(1.0).prop_filter("non-zero", |n| n.length() > 1e-2),
        radius in 0.1..50.0f64,
        su in 0.0..1.0f64,
        sv in 0.0..1.0f64,
        o in vec3(200.0),
    ) {
        let disk = Disk::new(c, n, radius).unwrap();
        let (q, pdf) = disk.sample([su, sv]);
        prop_assert!((q - c).length() <= radius * (1.0 + 1e-12));
        prop_assert!((q - c).dot(disk.normal).abs() < 1e-9 * (1.0 + c.length()));
        prop_assert!((pdf * std::f64::consts::PI * radius * radius - 1.0).abs() < 1e-12);
        // Shrink towards the centre so the aimed point is safely inside.
        let inside = c + (q - c) * 0.99;
        let d = inside - o;
        prop_assume!(d.normalize().dot(disk.normal).abs() > 0.05 && d.length() > 1.0);
        let t = disk.hit_t(&Ray::new(o, d), EPSILON, f64::INFINITY);
        prop_assert!(t.is_some_and(|t| (t - 1.0).abs() < 1e-9), "{t:?}");
        // A point in the plane at 1.01 r from the centre is outside.
        let w = (q - c).try_normalize().unwrap_or_else(|| disk.normal.cross(Vec3::X).try_normalize().unwrap_or(disk.normal.cross(Vec3::Y).normalize()));
        let outside = c + w * (radius * 1.01);
        let d = outside - o;
        prop_assume!(d.normalize().dot(disk.normal).abs() > 0.05);
        prop_assert!(disk.hit_t(&Ray::new(o, d), EPSILON, f64::INFINITY).is_none());
    }
}

proptest! {
    #[test]
    fn rays_through_a_shared_edge_hit_one_of_the_two_rectangles(
        p0 in vec3(100.0),
        (a, b) in edges(),
        c in vec3(10.0),
        s in 0.0..1.0f64,
        o in vec3(200.0),
    ) {
        // Two parallelograms sharing the edge p0 + a … p0 + a + b: (p0, a, b) and
        // (p0 + a, c, b), the second folded by any angle. A ray through a point of the
        // edge must not slip between them (a light leak in a closed box).
        let first = Rectangle::new(p0, a, b).unwrap();
        let second = Rectangle::new(p0 + a, c, b);
        prop_assume!(second.is_some());
        let second = second.unwrap();
        let target = p0 + a + b * s;
        let d = target - o;
        prop_assume!(d.length() > 1.0);
        prop_assume!(d.normalize().dot(first.normal()).abs() > 0.05);
        let ray = Ray::new(o, d);
        prop_assert!(
            first.hit_t(&ray, EPSILON, f64::INFINITY).is_some()
                || second.hit_t(&ray, EPSILON, f64::INFINITY).is_some()
        );
    }
}
