//! `raggio::explain` against the seed's formulas computed here independently (seed §3,
//! §4): the view-plane point, the primary ray, the quadratic's and the plane's roots;
//! and against the renderer: the explained radiance is the rendered one, bit for bit.

use raggio::explain::{explain, LightOutcome, RootClass, Roots, Shading, TraceKind};
use raggio::math::Vec3;
use raggio::scene::{Scene, Syntax};
use std::path::PathBuf;

fn seed(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/seed")
        .join(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The textbook roots `(−b ∓ √(b² − 4ac)) / 2a` of the ray `o + t d` on the sphere
/// `(c, r)`, or `None` for a negative discriminant.
fn quadratic(o: Vec3, d: Vec3, c: Vec3, r: f64) -> Option<(f64, f64)> {
    let f = o - c;
    let a = d.dot(d);
    let b = 2.0 * f.dot(d);
    let cc = f.dot(f) - r * r;
    let disc = b * b - 4.0 * a * cc;
    (disc >= 0.0).then(|| {
        let e = disc.sqrt();
        ((-b - e) / (2.0 * a), (-b + e) / (2.0 * a))
    })
}

/// `t = (a − o)·n / (d·n)` for the plane through `a` with normal `n`.
fn plane_t(o: Vec3, d: Vec3, a: Vec3, n: Vec3) -> f64 {
    (a - o).dot(n) / d.dot(n)
}

fn close(x: f64, y: f64) -> bool {
    (x - y).abs() <= 1e-9 * x.abs().max(1.0)
}

#[test]
fn a_seed_pixel_has_the_analytic_roots_and_the_rendered_colour() {
    let scene = seed("multiple-objects-lit.toml");
    // Column 100, row 50 from the top: x = 100 − 100 + 0.5, y = (199 − 50) − 100 + 0.5.
    let e = explain(&scene, 100, 50).unwrap();
    assert_eq!(e.view_point, Some((0.5, 49.5)));
    // The window's column: from y = 100 down to y = −100 at x = 0.5, on z = 100.
    assert_eq!(
        e.view_plane_column,
        Some((Vec3::new(0.5, 100.0, 100.0), Vec3::new(0.5, -100.0, 100.0)))
    );
    let t = e
        .primary
        .as_ref()
        .expect("an orthographic camera always sees");
    assert_eq!(t.kind, TraceKind::Primary);
    let (o, d) = (Vec3::new(0.5, 49.5, 100.0), Vec3::new(0.0, 0.0, -1.0));
    assert_eq!((t.ray.origin, t.ray.direction), (o, d));
    assert_eq!(t.tests.len(), 3);
    let red = quadratic(o, d, Vec3::new(0.0, -25.0, 0.0), 80.0).unwrap();
    let yellow = quadratic(o, d, Vec3::new(0.0, 30.0, 0.0), 60.0).unwrap();
    let n = Vec3::new(0.0, 1.0, 1.0).normalize();
    let green = plane_t(o, d, Vec3::ZERO, n);
    for (test, want) in t.tests.iter().zip([red, yellow]) {
        let Roots::Quadratic(Some((t0, t1))) = test.roots else {
            panic!("{test:?}");
        };
        assert!(
            close(t0, want.0) && close(t1, want.1),
            "{test:?} vs {want:?}"
        );
        assert_eq!(test.t, Some(t0));
        assert_eq!(RootClass::of(t0, e.epsilon), RootClass::Valid);
    }
    let Roots::Linear(Some(tp)) = t.tests[2].roots else {
        panic!("{:?}", t.tests[2]);
    };
    assert!(close(tp, green) && close(green, 149.5), "{tp} vs {green}");
    // The yellow sphere is nearest: 100 − √(60² − 19.5² − 0.25) against the red one's
    // 100 − √(80² − 74.5² − 0.25).
    let h = t.nearest.as_ref().unwrap();
    assert_eq!(h.object, 1);
    assert_eq!(Some(h.t), t.tests[1].t);
    assert!(close(h.t, 100.0 - (3600.0f64 - 380.25 - 0.25).sqrt()));
    let want_point = o + d * h.t;
    assert!((h.point - want_point).length() < 1e-9);
    let want_normal = (want_point - Vec3::new(0.0, 30.0, 0.0)) / 60.0;
    assert!((h.normal - want_normal).length() < 1e-12);
    let Shading::Lit {
        ambient, lights, ..
    } = &h.shading
    else {
        panic!("{:?}", h.shading);
    };
    // ka·cd·La = 0.25 · (1, 1, 0) · 0.2.
    assert!(close(ambient.r, 0.05) && close(ambient.g, 0.05) && ambient.b == 0.0);
    let LightOutcome::Lit {
        wi,
        distance,
        irradiance,
        cos,
        diffuse,
        shadow,
        ..
    } = &lights[0].outcome
    else {
        panic!("{:?}", lights[0]);
    };
    let to_light = Vec3::new(100.0, 100.0, 200.0) - want_point;
    assert!(close(*distance, to_light.length()));
    assert!((*wi - to_light.normalize()).length() < 1e-12);
    assert!(close(irradiance.r, 150000.0 / to_light.dot(to_light)));
    assert!(close(*cos, want_normal.dot(to_light.normalize())));
    // kd·cd/π · E · cos θ.
    assert!(close(
        diffuse.r,
        0.75 / std::f64::consts::PI * irradiance.r * cos
    ));
    let shadow = shadow.as_ref().expect("the point light casts shadows");
    assert!(!shadow.blocked && shadow.blockers.is_empty());
    assert_eq!(shadow.skipped, Some(1));
    assert_eq!(t.radiance, Some(e.rendered));
}

#[test]
fn every_tenth_seed_pixel_is_explained_as_rendered_and_shadows_name_their_blocker() {
    let mut shadowed = 0;
    for name in [
        "multiple-objects.toml",
        "multiple-objects-lit.toml",
        "single-sphere.toml",
    ] {
        let scene = seed(name);
        for row in (0..200).step_by(10) {
            for col in (0..200).step_by(10) {
                let e = explain(&scene, col, row).unwrap();
                let t = e.primary.as_ref().unwrap();
                assert_eq!(t.radiance, Some(e.rendered), "{name} {col},{row}");
                // The nearest hit is the smallest t of the objects' own.
                let best = t.tests.iter().filter_map(|x| x.t).reduce(f64::min);
                assert_eq!(t.nearest.as_ref().map(|h| h.t), best);
                let Some(Shading::Lit { lights, .. }) = t.nearest.as_ref().map(|h| &h.shading)
                else {
                    continue;
                };
                for l in lights {
                    if let LightOutcome::Shadowed { shadow, .. } = &l.outcome {
                        shadowed += 1;
                        let &(k, tb) = shadow.blockers.first().expect("a blocker");
                        let r = &scene.world.objects()[k];
                        assert_eq!(r.geometry.name(), "sphere");
                        assert!(tb >= e.epsilon && tb <= shadow.t_max);
                    }
                }
            }
        }
    }
    assert!(shadowed > 0, "the lit scene's spheres shadow the plane");
}

const INSIDE: &str = r#"
[image]
width = 3
height = 3
pixel_size = 1.0
[camera]
type = "orthographic"
eye = [0.0, 0.0, 1.0]
look_at = [0.0, 0.0, 0.0]
[[objects]]
type = "sphere"
center = [0.0, 0.0, 0.0]
radius = 5.0
material = { type = "flat", color = [1.0, 0.0, 0.0] }
[[objects]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
material = { type = "flat", color = [0.0, 1.0, 0.0] }
[[objects]]
type = "sphere"
center = [0.0, 0.0, 20.0]
radius = 1.0
material = { type = "flat", color = [0.0, 0.0, 1.0] }
"#;

#[test]
fn roots_behind_the_ray_and_a_parallel_plane_are_told_apart() {
    let scene = Scene::parse(INSIDE, Syntax::Toml, "inside.toml").unwrap();
    let e = explain(&scene, 1, 1).unwrap();
    let t = e.primary.unwrap();
    // From (0, 0, 1) along −z inside the sphere of radius 5: t = 1 ∓ 5.
    assert_eq!(t.tests[0].roots, Roots::Quadratic(Some((-4.0, 6.0))));
    assert_eq!(RootClass::of(-4.0, e.epsilon), RootClass::Behind);
    assert_eq!(t.tests[0].t, Some(6.0));
    // The plane x = 0 contains the ray's direction: parallel.
    assert_eq!(t.tests[1].roots, Roots::Linear(None));
    assert_eq!(t.tests[1].t, None);
    // The small sphere behind the eye: both roots negative, t = −18, −20 reversed.
    assert_eq!(t.tests[2].roots, Roots::Quadratic(Some((-20.0, -18.0))));
    assert_eq!(t.tests[2].t, None);
    assert_eq!(RootClass::of(0.5e-6, e.epsilon), RootClass::BelowEpsilon);
    assert!(explain(&scene, 3, 0).is_err());
    assert!(explain(&scene, 0, 3).is_err());
}

const MIRRORS: &str = r#"
background = [0.1, 0.2, 0.3]
[image]
width = 20
height = 20
pixel_size = 0.2
[camera]
type = "orthographic"
eye = [0.0, 0.0, 10.0]
look_at = [0.0, 0.0, 0.0]
[integrator]
type = "whitted"
max_depth = 2
[[lights]]
type = "ambient"
intensity = 0.5
[[lights]]
type = "point"
position = [0.0, 5.0, 5.0]
intensity = 30.0
[[objects]]
type = "plane"
point = [0.0, 0.0, -2.0]
normal = [0.0, 0.0, 1.0]
material = { type = "reflective", color = [0.2, 0.2, 0.2], kr = 0.8 }
[[objects]]
type = "plane"
point = [0.0, 0.0, 12.0]
normal = [0.0, 0.0, -1.0]
material = { type = "reflective", color = [0.2, 0.2, 0.2], kr = 0.5 }
"#;

#[test]
fn whitted_mirrors_give_a_tree_as_deep_as_max_depth() {
    let scene = Scene::parse(MIRRORS, Syntax::Toml, "mirrors.toml").unwrap();
    let e = explain(&scene, 7, 9).unwrap();
    let t = e.primary.unwrap();
    assert_eq!(t.radiance, Some(e.rendered));
    // Primary → depth 1 → depth 2, and no further: the two mirrors face each other.
    let mut depth = 0;
    let mut node = &t;
    loop {
        let Some(Shading::Lit { secondary, .. }) = node.nearest.as_ref().map(|h| &h.shading) else {
            panic!("{node:?}");
        };
        assert_eq!(secondary.len(), 1);
        match secondary[0].trace.as_deref() {
            Some(child) => {
                assert_eq!(child.kind, TraceKind::Reflected);
                assert_eq!(child.depth, depth + 1);
                depth += 1;
                node = child;
            }
            None => break,
        }
    }
    assert_eq!(depth, 2);
}

#[test]
fn book_scenes_with_highlights_and_mirrors_are_explained_as_rendered() {
    let mut highlights = 0;
    let mut reflected = 0;
    for name in [
        "materials-phong.toml",
        "materials-reflective.toml",
        "materials-transparent.toml",
    ] {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenes/book")
            .join(name);
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let (w, h) = scene.film_size();
        for row in (0..h).step_by(15) {
            for col in (0..w).step_by(15) {
                let e = explain(&scene, col, row).unwrap();
                let t = e.primary.as_ref().unwrap();
                assert_eq!(t.radiance, Some(e.rendered), "{name} {col},{row}");
                let Some(Shading::Lit {
                    lights, secondary, ..
                }) = t.nearest.as_ref().map(|h| &h.shading)
                else {
                    continue;
                };
                for l in lights {
                    if let LightOutcome::Lit {
                        specular: Some(s),
                        diffuse,
                        term,
                        ..
                    } = &l.outcome
                    {
                        if s.r > 1e-3 {
                            highlights += 1;
                        }
                        // The parts add up to the term (to rounding).
                        assert!(close(diffuse.r + s.r, term.r), "{diffuse:?} {s:?} {term:?}");
                    }
                }
                if secondary.iter().any(|m| m.trace.is_some()) {
                    reflected += 1;
                }
            }
        }
    }
    assert!(highlights > 0 && reflected > 0, "{highlights} {reflected}");
}
