//! The materials of RTFGU ch. 15–28 rendered in small scenes, against the formulas
//! evaluated independently here: the Phong highlight, mirrors under ray casting and
//! Whitted tracing, glossy reflection converging to the mirror, transmission whose
//! radiance scalings cancel, Fresnel and Beer–Lambert through a glass sphere, emission.

use raggio::film::Film;
use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::{Scene, Syntax};

fn render_text(text: &str) -> Film {
    let scene = Scene::parse(text, Syntax::Toml, "test.toml").unwrap();
    render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film
}

/// The view-plane point of the centre of pixel (`col`, `row` from the top) for the
/// default orthographic camera (seed §4): `s (c − w/2 + 0.5)`, `s (r − h/2 + 0.5)`.
fn pixel_xy(col: u32, row: u32, w: u32, h: u32, s: f64) -> (f64, f64) {
    let r = h - 1 - row;
    (
        s * (f64::from(col) - f64::from(w) / 2.0 + 0.5),
        s * (f64::from(r) - f64::from(h) / 2.0 + 0.5),
    )
}

fn norm(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / l, v[1] / l, v[2] / l]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn phong_highlight_matches_the_formula_and_peaks_at_the_mirror_pixel() {
    // A unit sphere lit by a directional light, kd = 0: only the highlight
    // ks·cs·E·cos θ·(r·wo)^e with wo = +z (RTFGU eq. 15.8). The sphere is placed so the
    // pixel centre (32, 31) sees the point whose normal bisects wo and wi exactly.
    let (w, s) = (64u32, 2.5 / 64.0);
    let wi = norm([1.0, 0.5, 2.0]);
    let h = norm([wi[0], wi[1], wi[2] + 1.0]);
    let (x0, y0) = pixel_xy(32, 31, w, w, s);
    let c = [x0 - h[0], y0 - h[1], 0.0];
    let (ks, e, cs, irradiance) = (0.5, 10.0, [1.0, 0.5, 0.25], 2.0);
    let film = render_text(&format!(
        r#"
        [image]
        width = {w}
        height = {w}
        pixel_size = {s:e}
        [[lights]]
        type = "directional"
        direction = [-1.0, -0.5, -2.0]
        intensity = {irradiance:e}
        [[objects]]
        type = "sphere"
        center = [{:e}, {:e}, 0.0]
        radius = 1.0
        material = {{ type = "phong", color = [1.0, 1.0, 1.0], kd = 0.0, ks = {ks:e}, exp = {e:e}, cs = [1.0, 0.5, 0.25] }}
        "#,
        c[0], c[1]
    ));
    let mut brightest = (0.0f32, 0, 0);
    let mut lit = 0;
    for row in 0..w {
        for col in 0..w {
            let (x, y) = pixel_xy(col, row, w, w, s);
            let (dx, dy) = (x - c[0], y - c[1]);
            let got = film.get(col, row).to_array();
            if got[0] > brightest.0 as f64 {
                brightest = (got[0] as f32, col, row);
            }
            let a = 1.0 - dx * dx - dy * dy;
            if a < 1e-3 {
                continue; // background or too near the silhouette to be unambiguous
            }
            let n = [dx, dy, a.sqrt()];
            let cos = dot(n, wi);
            let r_z = 2.0 * cos * n[2] - wi[2];
            let lobe = if cos > 0.0 && r_z > 0.0 {
                ks * irradiance * cos * r_z.powf(e)
            } else {
                0.0
            };
            lit += usize::from(lobe > 1e-3);
            for ch in 0..3 {
                let want = lobe * cs[ch];
                assert!(
                    (got[ch] - want).abs() <= 1e-6 * want.max(1e-1),
                    "({col}, {row}) channel {ch}: {} vs {want}",
                    got[ch]
                );
            }
        }
    }
    assert!(lit > 100, "the highlight must cover pixels ({lit})");
    // The peak: (r·wo)^e = 1, so exactly ks·cs·E·cos θ with cos θ = h·wi.
    assert_eq!((brightest.1, brightest.2), (32, 31));
    let peak = film.get(32, 31).to_array();
    let cos = dot(h, wi);
    for ch in 0..3 {
        let want = ks * cs[ch] * irradiance * cos;
        assert!((peak[ch] - want).abs() <= 1e-7 * want, "{peak:?} vs {want}");
    }
}

/// A mirror plane through the origin facing (0, 1, 1), viewed along −z: the rays reflect
/// straight up (+y), where a flat sphere of radius 20 at (0, 60, 0) is seen for view
/// points within 20 of the z axis' mirror image (x² + y² < 400), the background
/// elsewhere.
fn mirror_scene(integrator: &str, material: &str, samples: u32) -> String {
    format!(
        r#"
        background = [0.0, 0.0, 0.25]
        [image]
        width = 40
        height = 40
        pixel_size = 1.5
        samples = {samples}
        {integrator}
        [[objects]]
        type = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 1.0]
        material = {material}
        [[objects]]
        type = "sphere"
        center = [0.0, 60.0, 0.0]
        radius = 20.0
        material = {{ type = "flat", color = [0.8, 0.4, 0.2] }}
        "#
    )
}

const FLAT: [f64; 3] = [0.8, 0.4, 0.2];
const BACKGROUND: [f64; 3] = [0.0, 0.0, 0.25];

/// Checks every unambiguous pixel of the mirror scene against `kr·cr·(sphere or
/// background)`; returns how many showed the sphere.
fn check_mirror(film: &Film, kr: f64, cr: [f64; 3]) -> usize {
    let mut inside = 0;
    for row in 0..40 {
        for col in 0..40 {
            let (x, y) = pixel_xy(col, row, 40, 40, 1.5);
            let r2 = x * x + y * y;
            let seen = if r2 < 18.0 * 18.0 {
                inside += 1;
                FLAT
            } else if r2 > 22.0 * 22.0 {
                BACKGROUND
            } else {
                continue;
            };
            let got = film.get(col, row).to_array();
            for ch in 0..3 {
                assert_eq!(
                    got[ch] as f32,
                    ((cr[ch] * kr) * seen[ch]) as f32,
                    "({col}, {row}) channel {ch}"
                );
            }
        }
    }
    inside
}

const MIRROR: &str = "{ type = \"reflective\", color = [1.0, 1.0, 1.0], kd = 0.0, ks = 0.0, kr = 0.75, cr = [1.0, 0.5, 1.0] }";

#[test]
fn a_mirror_under_whitted_shows_the_flat_colour_times_kr_cr() {
    let film = render_text(&mirror_scene("[integrator]\ntype = \"whitted\"", MIRROR, 1));
    assert!(check_mirror(&film, 0.75, [1.0, 0.5, 1.0]) > 300);
}

#[test]
fn a_mirror_under_ray_casting_is_black() {
    let film = render_text(&mirror_scene("", MIRROR, 1));
    assert!(film.pixels().iter().all(|p| *p == [0.0; 3]));
}

#[test]
fn whitted_depth_zero_is_ray_casting() {
    let film = render_text(&mirror_scene(
        "[integrator]\ntype = \"whitted\"\nmax_depth = 0",
        MIRROR,
        1,
    ));
    assert!(film.pixels().iter().all(|p| *p == [0.0; 3]));
}

#[test]
fn a_glossy_reflector_with_a_huge_exponent_is_a_mirror() {
    let glossy = |e: &str| {
        format!("{{ type = \"glossy_reflector\", color = [1.0, 1.0, 1.0], kd = 0.0, ks = 0.0, kr = 0.75, cr = [1.0, 0.5, 1.0], exp_r = {e} }}")
    };
    let whitted = "[integrator]\ntype = \"whitted\"";
    let film = render_text(&mirror_scene(whitted, &glossy("1e9"), 4));
    assert!(check_mirror(&film, 0.75, [1.0, 0.5, 1.0]) > 300);
    // A broad lobe blurs: the centre pixel then mixes sphere and background.
    let film = render_text(&mirror_scene(whitted, &glossy("1.0"), 16));
    let c = film.get(20, 20).to_array();
    let mirror = 0.75 * FLAT[0];
    assert!(
        c[0] < 0.95 * mirror && c[2] > 0.0,
        "a broad lobe must blur: {c:?}"
    );
}

/// A unit sphere of `material` at the origin in front of a flat plane at z = −5,
/// viewed along −z through a 9×9 window 0.9 wide (pixel centres on a 0.1 grid, the
/// centre pixel exactly on the axis).
fn glass_scene(material: &str, max_depth: u32) -> String {
    format!(
        r#"
        [image]
        width = 9
        height = 9
        pixel_size = 0.1
        [integrator]
        type = "whitted"
        max_depth = {max_depth}
        [[objects]]
        type = "sphere"
        center = [0.0, 0.0, 0.0]
        radius = 1.0
        material = {material}
        [[objects]]
        type = "plane"
        point = [0.0, 0.0, -5.0]
        normal = [0.0, 0.0, 1.0]
        material = {{ type = "flat", color = [0.8, 0.4, 0.2] }}
        "#
    )
}

#[test]
fn transmission_in_and_out_of_glass_keeps_the_radiance() {
    // kr = 0, kt = 1: the radiance is scaled by 1/η² going in and η² coming out
    // (RTFGU eq. 27.9), so every ray through the sphere brings back the plane's colour.
    let film = render_text(&glass_scene(
        "{ type = \"transparent\", kr = 0.0, kt = 1.0, ior = 1.5 }",
        5,
    ));
    for p in film.pixels() {
        for ch in 0..3 {
            assert!((f64::from(p[ch]) - FLAT[ch]).abs() < 1e-6, "{p:?}");
        }
    }
    // Without enough depth to leave the sphere again, it is black.
    let film = render_text(&glass_scene(
        "{ type = \"transparent\", kr = 0.0, kt = 1.0, ior = 1.5 }",
        1,
    ));
    assert!(film.pixels().iter().all(|p| *p == [0.0; 3]));
}

#[test]
fn a_dielectric_sphere_transmits_fresnel_and_beer_lambert_exactly_on_axis() {
    // On the axis: normal incidence at both faces, R = ((1 − η)/(1 + η))², T = 1 − R
    // each, a path of length 2 inside with filter cf_in, so cf_in² (RTFGU §28.6).
    let eta: f64 = 1.5;
    let r = ((1.0 - eta) / (1.0 + eta)).powi(2);
    let t = 1.0 - r;
    let cf = [0.5, 0.25, 1.0];
    let material =
        "{ type = \"dielectric\", ior = 1.5, cf_in = [0.5, 0.25, 1.0], cf_out = [1.0, 1.0, 1.0] }";
    // Depth 2: in, out, to the plane.
    let film = render_text(&glass_scene(material, 2));
    let got = film.get(4, 4).to_array();
    for ch in 0..3 {
        let want = FLAT[ch] * t * t * cf[ch] * cf[ch];
        assert!(
            (got[ch] - want).abs() < 1e-7 * want,
            "{got:?} channel {ch}: {want}"
        );
    }
    // Depth 4 adds the path reflected once at the back and once at the front: two more
    // crossings (R² cf⁴). The reflections back towards the camera miss (black).
    let film = render_text(&glass_scene(material, 4));
    let got = film.get(4, 4).to_array();
    for ch in 0..3 {
        let cf2 = cf[ch] * cf[ch];
        let want = FLAT[ch] * t * t * cf2 * (1.0 + r * r * cf2 * cf2);
        assert!(
            (got[ch] - want).abs() < 1e-7 * want,
            "{got:?} channel {ch}: {want}"
        );
    }
    // The second term is visible at f32 precision: the test can tell the depths apart.
    assert!(r * r * 0.25 > 1e-5);
}

#[test]
fn a_dielectric_outside_medium_filters_too() {
    // cf_out tints the ray from the sphere to the plane: distance 4 on the axis.
    let material = "{ type = \"dielectric\", ior = 1.5, cf_out = [0.5, 1.0, 1.0] }";
    let film = render_text(&glass_scene(material, 2));
    let t = 1.0 - 0.04f64;
    let got = film.get(4, 4).to_array();
    let want = FLAT[0] * t * t * 0.5f64.powi(4);
    assert!((got[0] - want).abs() < 1e-7 * want, "{got:?} vs {want}");
}

#[test]
fn emission_leaves_the_front_side_only() {
    let scene = |normal: &str| {
        format!(
            r#"
            background = [0.1, 0.1, 0.1]
            [image]
            width = 2
            height = 2
            [[objects]]
            type = "plane"
            point = [0.0, 0.0, 0.0]
            normal = {normal}
            material = {{ type = "emissive", color = [0.5, 1.0, 2.0], intensity = 3.0 }}
            "#
        )
    };
    let front = render_text(&scene("[0.0, 0.0, 1.0]"));
    assert!(front.pixels().iter().all(|p| *p == [1.5, 3.0, 6.0]));
    let back = render_text(&scene("[0.0, 0.0, -1.0]"));
    assert!(back.pixels().iter().all(|p| *p == [0.0; 3]));
}

#[test]
fn radiance_inside_glass_is_compressed_by_eta_squared() {
    // A flat sphere of radius 0.5 inside the unit glass sphere: on the axis the camera
    // ray enters (T/η², RTFGU eq. 27.9) and meets it after 0.5 through cf_in, so the
    // pixel is c·T/η²·cf_in^0.5. The 1/η² is what makes this differ from c·T.
    let eta: f64 = 1.5;
    let t = 1.0 - ((1.0 - eta) / (1.0 + eta)).powi(2);
    let text = glass_scene(
        "{ type = \"dielectric\", ior = 1.5, cf_in = [0.25, 1.0, 1.0] }",
        1,
    )
    .replace(
        "[[objects]]\n        type = \"plane\"",
        "[[objects]]\n        type = \"sphere\"\n        center = [0.0, 0.0, 0.0]\n        radius = 0.5\n        material = { type = \"flat\", color = [0.8, 0.4, 0.2] }\n        [[objects]]\n        type = \"plane\"",
    );
    assert!(text.contains("radius = 0.5"));
    let got = render_text(&text).get(4, 4).to_array();
    let want = [
        FLAT[0] * t / (eta * eta) * 0.5,
        FLAT[1] * t / (eta * eta),
        FLAT[2] * t / (eta * eta),
    ];
    for ch in 0..3 {
        assert!(
            (got[ch] - want[ch]).abs() < 1e-7 * want[ch],
            "{got:?} vs {want:?}"
        );
    }
}

#[test]
fn total_internal_reflection_starts_at_the_critical_angle() {
    // The camera inside a unit sphere of glass (ior 1.5), at its centre plane, looking
    // along −z: a ray at distance ρ from the axis meets the surface at sin θ = ρ, so it
    // leaves (scaled by η² = 2.25, RTFGU eq. 27.9) when ρ < 1/1.5 and is totally
    // reflected back inside (black, at max_depth 1) beyond. Rays starting outside the
    // sphere see the plane directly.
    let text = glass_scene(
        "{ type = \"transparent\", kr = 0.0, kt = 1.0, ior = 1.5 }",
        1,
    )
    .replace("width = 9\n        height = 9", "width = 24\n        height = 24")
    .replace(
        "pixel_size = 0.1",
        "pixel_size = 0.1\n        [camera]\n        eye = [0.0, 0.0, 0.0]\n        look_at = [0.0, 0.0, -1.0]",
    );
    assert!(text.contains("width = 24"));
    let film = render_text(&text);
    let (mut out, mut tir) = (0, 0);
    for row in 0..24 {
        for col in 0..24 {
            let (x, y) = pixel_xy(col, row, 24, 24, 0.1);
            let rho = (x * x + y * y).sqrt();
            let got = film.get(col, row).to_array();
            let scale = if rho < 2.0 / 3.0 - 0.01 {
                out += 1;
                2.25
            } else if (2.0 / 3.0 + 0.01..1.0 - 0.01).contains(&rho) {
                tir += 1;
                0.0
            } else if rho > 1.01 {
                1.0
            } else {
                continue;
            };
            for ch in 0..3 {
                let want = FLAT[ch] * scale;
                assert!(
                    (got[ch] - want).abs() < 1e-6,
                    "({col}, {row}) ρ = {rho}: {got:?}"
                );
            }
        }
    }
    assert!(out > 50 && tir > 50, "{out} {tir}");
}

#[test]
fn the_example_scenes_load_and_render_finite_non_black_images() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book");
    for name in ["phong", "reflective", "glossy", "transparent"] {
        let path = dir.join(format!("materials-{name}.toml"));
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        scene.set_resolution(Some(40), None).unwrap();
        scene.set_samples(1).unwrap();
        let film = render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
            .unwrap()
            .film;
        assert!(film
            .pixels()
            .iter()
            .flatten()
            .all(|c| c.is_finite() && *c >= 0.0));
        let lit = film
            .pixels()
            .iter()
            .filter(|p| p.iter().any(|&c| c > 0.05))
            .count();
        assert!(lit > film.pixels().len() / 2, "{name}: {lit} lit pixels");
    }
}

#[test]
fn whitted_recursion_multiplies_the_mirrors_and_stops_at_max_depth() {
    // Camera rays (−z) meet a mirror facing (0, 1, 1) and go up (+y), meet a second
    // mirror facing (0, −1, 1) and go back towards +z, to a flat plane behind the camera
    // (rays start on the view plane, so the camera does not block them): two bounces,
    // radiance (kr·cr)²·c. With max_depth = 1 the second mirror's reflection is black.
    let scene = |depth: u32| {
        format!(
            r#"
            [image]
            width = 8
            height = 8
            pixel_size = 1.0
            [integrator]
            type = "whitted"
            max_depth = {depth}
            [materials.mirror]
            type = "reflective"
            color = [1.0, 1.0, 1.0]
            kd = 0.0
            ks = 0.0
            kr = 0.75
            cr = [1.0, 0.5, 1.0]
            [[objects]]
            type = "plane"
            point = [0.0, 0.0, 0.0]
            normal = [0.0, 1.0, 1.0]
            material = "mirror"
            [[objects]]
            type = "plane"
            point = [0.0, 50.0, 0.0]
            normal = [0.0, -1.0, 1.0]
            material = "mirror"
            [[objects]]
            type = "plane"
            point = [0.0, 0.0, 300.0]
            normal = [0.0, 0.0, -1.0]
            material = {{ type = "flat", color = [0.8, 0.4, 0.2] }}
            "#
        )
    };
    let cr = [1.0, 0.5, 1.0];
    for depth in [2, 5] {
        let film = render_text(&scene(depth));
        for p in film.pixels() {
            for ch in 0..3 {
                let k = 0.75 * cr[ch];
                let want = k * (k * FLAT[ch]);
                assert!(
                    (f64::from(p[ch]) - want).abs() < 1e-7,
                    "depth {depth}: {p:?}"
                );
            }
        }
    }
    let film = render_text(&scene(1));
    assert!(film.pixels().iter().all(|p| *p == [0.0; 3]));
}

#[test]
fn a_sample_casts_at_most_the_secondary_ray_budget_however_deep_the_glass() {
    // Two glass spheres inside a mirror sphere: every ray hits something for ever, and
    // every glass hit splits into a reflected and a refracted ray, so the tree of one
    // camera sample at max_depth = 64 would hold ~2^64 rays. The budget bounds it, and
    // the deep render is the same image for any thread count.
    let text = |depth: u32| {
        format!(
            r#"
[image]
width = 2
height = 2
pixel_size = 0.2
[camera]
type = "orthographic"
eye = [0, 0, 0.5]
[integrator]
type = "whitted"
max_depth = {depth}
[[lights]]
type = "point"
position = [0, 0.5, 0]
intensity = 1
[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 10
material = {{ type = "reflective", color = [0.5, 0.5, 0.5], kr = 0.9 }}
[[objects]]
type = "sphere"
center = [0, 0, -2]
radius = 1
material = {{ type = "dielectric", ior = 1.5 }}
[[objects]]
type = "sphere"
center = [0, 0, -4.5]
radius = 1
material = {{ type = "dielectric", ior = 1.5 }}
"#
        )
    };
    let budget = u64::from(raggio::integrator::MAX_SECONDARY_RAYS);
    let run = |depth: u32, threads: usize| {
        let scene = Scene::parse(&text(depth), Syntax::Toml, "deep.toml").unwrap();
        let options = RenderOptions {
            threads,
            ..RenderOptions::default()
        };
        render(&scene, &options, &|_| Flow::Continue).unwrap()
    };
    let deep = run(64, 1);
    assert!(deep.stats.secondary <= 4 * budget, "{:?}", deep.stats);
    // The budget is spent: far more than a shallow tree casts.
    assert!(deep.stats.secondary > 4 * budget / 2, "{:?}", deep.stats);
    assert_eq!(deep.film, run(64, 2).film);
    // A tree that fits the budget is traced whole: depth 6 casts more than depth 5.
    assert!(run(6, 1).stats.secondary > run(5, 1).stats.secondary);
}
