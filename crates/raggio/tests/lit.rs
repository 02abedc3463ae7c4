//! Lit scenes against the shading formulas evaluated independently here: the matte
//! (Lambertian) seed scene, the white-surface identity, and shadow rays that must not
//! hit the surface they leave (no acne on a small sphere far from the origin).

use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::{Scene, Syntax};
use std::f64::consts::PI;
use std::path::PathBuf;

type V = [f64; 3];
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn scale(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Whether the segment from `p` along unit `w` up to `len` passes through the sphere;
/// `None` when it grazes it so closely (1e-6) that the answer is not well-defined.
fn segment_hits_sphere(p: V, w: V, len: f64, c: V, r: f64) -> Option<bool> {
    let f = sub(p, c);
    let b = dot(f, w);
    let closest = sub(f, scale(w, b));
    let d2 = dot(closest, closest);
    if (d2.sqrt() - r).abs() < 1e-6 {
        return None;
    }
    if d2 > r * r {
        return Some(false);
    }
    let h = (r * r - d2).sqrt();
    let (t0, t1) = (-b - h, -b + h);
    Some((t0 > 1e-6 && t0 < len) || (t1 > 1e-6 && t1 < len && t0 > 1e-6))
}

#[test]
fn matte_seed_scene_matches_the_shading_formula() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/seed/multiple-objects-lit.toml");
    let mut scene = Scene::load(&path).unwrap();
    scene.set_samples(1).unwrap();
    let film = render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film;

    let spheres: [(V, f64, V); 2] = [
        ([0.0, -25.0, 0.0], 80.0, [1.0, 0.0, 0.0]),
        ([0.0, 30.0, 0.0], 60.0, [1.0, 1.0, 0.0]),
    ];
    let green = [0.0, 0.3, 0.0];
    let light = [100.0, 100.0, 200.0];
    let (intensity, ambient, ka, kd) = (150_000.0, 0.2, 0.25, 0.75);
    let mut checked = 0;
    let mut shadowed = 0;
    'pixels: for row in 0..200u32 {
        for col in 0..200u32 {
            let x = f64::from(col) - 99.5;
            let y = 99.5 - f64::from(row);
            // Nearest of the two spheres (t = 100 − √A) and the plane y + z = 0 (t = 100 + y).
            let mut best = (
                100.0 + y,
                [x, y, -y],
                [0.0, 0.5f64.sqrt(), 0.5f64.sqrt()],
                green,
            );
            for (c, r, color) in spheres {
                let a = r * r - x * x - (y - c[1]).powi(2);
                if a >= 0.0 && 100.0 - a.sqrt() < best.0 {
                    let p = [x, y, a.sqrt()];
                    best = (100.0 - a.sqrt(), p, scale(sub(p, c), 1.0 / r), color);
                }
            }
            let (_, p, n, cd) = best;
            let to_light = sub(light, p);
            let dist = dot(to_light, to_light).sqrt();
            let wi = scale(to_light, 1.0 / dist);
            let cos = dot(n, wi);
            let mut visible = cos > 0.0;
            if visible {
                for (c, r, _) in spheres {
                    match segment_hits_sphere(p, wi, dist, c, r) {
                        None => continue 'pixels,
                        Some(true) => visible = false,
                        Some(false) => {}
                    }
                }
            }
            shadowed += usize::from(cos > 0.0 && !visible);
            let direct = if visible {
                kd * cos * intensity / (dist * dist) / PI
            } else {
                0.0
            };
            let got = film.get(col, row).to_array();
            for ch in 0..3 {
                let want = cd[ch] * (ambient * ka + direct);
                assert!(
                    (got[ch] - want).abs() <= 1e-6 * want.max(1.0),
                    "pixel ({col}, {row}) channel {ch}: {} vs {want}",
                    got[ch]
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 39_900, "only {checked} pixels were unambiguous");
    assert!(shadowed > 1000, "the scene must show shadows ({shadowed})");
}

fn sphere_scene(center: V, eye: V, look_at: V, window: f64, pixels: u32, light: &str) -> Scene {
    let text = format!(
        r#"
        [image]
        width = {pixels}
        height = {pixels}
        pixel_size = {ps:e}
        [camera]
        eye = [{:e}, {:e}, {:e}]
        look_at = [{:e}, {:e}, {:e}]
        [[lights]]
        {light}
        [[objects]]
        type = "sphere"
        center = [{:e}, {:e}, {:e}]
        radius = 1.0
        material = {{ type = "matte", color = [1.0, 1.0, 1.0], kd = 1.0 }}
        "#,
        eye[0],
        eye[1],
        eye[2],
        look_at[0],
        look_at[1],
        look_at[2],
        center[0],
        center[1],
        center[2],
        ps = window / f64::from(pixels),
    );
    Scene::parse(&text, Syntax::Toml, "sphere.toml").unwrap()
}

#[test]
fn white_lambertian_facing_a_light_of_intensity_pi_has_radiance_one() {
    // A directional light along the view direction: the centre pixel faces it exactly.
    let light =
        "type = \"directional\"\ndirection = [0.0, 0.0, -1.0]\nintensity = 3.141592653589793";
    let s = sphere_scene([0.0; 3], [0.0, 0.0, 100.0], [0.0; 3], 2.0, 1, light);
    let film = render(&s, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film;
    assert_eq!(film.get(0, 0).to_array(), [1.0, 1.0, 1.0]);
}

fn normalize(a: V) -> V {
    scale(a, 1.0 / dot(a, a).sqrt())
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// A unit sphere at (1e5, 0, 0), seen obliquely from `view` (relative to its centre) and
/// lit from the side by a directional light travelling along −y, in a 64×64 window
/// `window` wide centred on the terminator point `(tx, 0, tz)`. Where n_x is large, the
/// hit point's x coordinate (≈ 1e5) carries a rounding error of ≈ 1e-11 straight along
/// the normal: the hard case for shadow rays. Every pixel must have radiance
/// `1e6 · max(0, n_y)` (kd = 1, E = π·1e6): never black where the surface faces the
/// light. The expected normal is computed here relative to the centre, without the
/// 1e5 offset's rounding. Returns the number of lit pixels checked.
fn check_no_acne(window: f64, view: V, tx: f64, instanced: bool) -> usize {
    let center = [1e5, 0.0, 0.0];
    let terminator = [tx, 0.0, (1.0 - tx * tx).sqrt()];
    // The orthographic camera's frame (RTFGU §9.3), computed independently.
    let w = normalize(view);
    let u = normalize(cross([0.0, 1.0, 0.0], w));
    let v = cross(w, u);
    // Shift eye and look-at so the window is centred on the terminator point.
    let shift = add(scale(u, dot(terminator, u)), scale(v, dot(terminator, v)));
    let eye_rel = add(scale(view, 50.0), shift);
    let light =
        "type = \"directional\"\ndirection = [0.0, -1.0, 0.0]\nintensity = 3141592.653589793";
    let mut s = sphere_scene(
        center,
        add(center, eye_rel),
        add(center, shift),
        window,
        64,
        light,
    );
    if instanced {
        // The unit sphere at the origin moved by a transform: an instance, whose shadow
        // rays test the sphere again (only a plain sphere is skipped, being convex), so
        // the offset of the ray origin is what prevents acne.
        let text = format!(
            "[image]\nwidth = 64\nheight = 64\npixel_size = {:e}\n[camera]\neye = [{:e}, {:e}, {:e}]\nlook_at = [{:e}, {:e}, {:e}]\n[[lights]]\n{light}\n[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1.0\ntransform = [{{ translate = [{:e}, {:e}, {:e}] }}]\nmaterial = {{ type = \"matte\", color = [1.0, 1.0, 1.0], kd = 1.0 }}\n",
            window / 64.0,
            center[0] + eye_rel[0],
            center[1] + eye_rel[1],
            center[2] + eye_rel[2],
            center[0] + shift[0],
            center[1] + shift[1],
            center[2] + shift[2],
            center[0],
            center[1],
            center[2],
        );
        s = Scene::parse(&text, Syntax::Toml, "instanced.toml").unwrap();
    }
    let film = render(&s, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film;
    let vp = s.view_plane();
    let d = scale(w, -1.0);
    let mut lit = 0;
    for row in 0..64 {
        for col in 0..64 {
            let (x, y) = vp.point(col, row, 0.5, 0.5);
            let o = add(eye_rel, add(scale(u, x), scale(v, y)));
            let b = dot(o, d);
            let disc = b * b - (dot(o, o) - 1.0);
            assert!(disc > 0.0, "the window lies on the sphere");
            let n = add(o, scale(d, -b - disc.sqrt()));
            let got = film.get(col, row).r;
            let want = 1e6 * n[1].max(0.0);
            if n[1] > 1e-9 {
                assert!(
                    got > 0.0,
                    "acne at ({col}, {row}): n_y = {:e} but the pixel is black",
                    n[1]
                );
                lit += 1;
            }
            // The hit point carries an absolute error of a few ulps of 1e5 (≈ 1e-11):
            // ≈ 1e-5 in radiance.
            assert!(
                (got - want).abs() <= 1e-4 + 1e-6 * want,
                "({col}, {row}): {got} vs {want}"
            );
        }
    }
    lit
}

const VIEW: V = [0.7, 0.2, 0.6];
const TERMINATOR_X: [f64; 3] = [0.7, 0.95, 0.3];

#[test]
fn no_shadow_acne_on_a_far_small_sphere() {
    // Right at the terminator, where shadow rays leave almost tangentially: n_y within
    // ±5e-6, where a shadow ray relying on ε alone hits its own sphere (next test).
    for instanced in [false, true] {
        for tx in TERMINATOR_X {
            let lit = check_no_acne(1e-5, VIEW, tx, instanced);
            assert!(
                lit > 1000,
                "the window must straddle the terminator ({lit} lit pixels)"
            );
        }
    }
}

#[test]
fn the_acne_test_is_hard_an_epsilon_only_shadow_ray_fails_it() {
    use raggio::geometry::{Shape, Sphere};
    use raggio::math::Vec3;
    use raggio::ray::{Ray, EPSILON};
    // The same rays, with shadow rays started at the naive hit point o + t d and no
    // offset: some hit their own sphere beyond ε. The renderer must (and does) avoid this.
    let sphere = Sphere::new(Vec3::new(1e5, 0.0, 0.0), 1.0);
    let wi = Vec3::new(0.0, 1.0, 0.0);
    let mut self_hits = 0;
    for tx in TERMINATOR_X {
        let w = normalize(VIEW);
        let u = normalize(cross([0.0, 1.0, 0.0], w));
        let v = cross(w, u);
        let terminator = [tx, 0.0, (1.0 - tx * tx).sqrt()];
        let shift = add(scale(u, dot(terminator, u)), scale(v, dot(terminator, v)));
        let eye = Vec3::from(add([1e5, 0.0, 0.0], add(scale(VIEW, 50.0), shift)));
        let look = Vec3::from(add([1e5, 0.0, 0.0], shift));
        let cam = raggio::camera::Orthographic::new(eye, look, Vec3::Y).unwrap();
        for i in 0..64 {
            for j in 0..64 {
                let ray = cam.ray_through(
                    (f64::from(i) - 31.5) * 1.5625e-7,
                    (f64::from(j) - 31.5) * 1.5625e-7,
                );
                let Some((t, s)) = sphere.intersect(&ray, EPSILON, f64::INFINITY) else {
                    continue;
                };
                if s.normal.dot(wi) > 0.0
                    && sphere
                        .hit_t(&Ray::new(ray.at(t), wi), EPSILON, f64::INFINITY)
                        .is_some()
                {
                    self_hits += 1;
                }
            }
        }
    }
    assert!(
        self_hits > 100,
        "expected ε-only shadow rays to self-intersect ({self_hits})"
    );
}
