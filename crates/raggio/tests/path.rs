//! The path tracer and the MIS direct-lighting integrator (`integrator/path.rs`,
//! `integrator/direct.rs`) against analytic truths: the white furnace, the inside of a
//! sphere lit from its centre by a point light (exact: every path of a Lambertian
//! enclosure lit by a delta light has the same value) and by a spherical area light
//! (statistical), the truncated series of bounces and its Russian-roulette limit, the
//! agreement of the sampling strategies, and determinism.
//!
//! Statistical checks compare a mean of `n` independent samples with the truth within
//! `Z` standard errors (`Z = 5`: a two-sided chance of 6·10⁻⁷ that a correct estimator
//! fails) and assert that this band is narrow enough to tell the neighbouring answers
//! apart, so that the test can fail. Seeds are fixed: the tests are deterministic.

use raggio::color::Color;
use raggio::film::Film;
use raggio::integrator::{Integrator, Tracer};
use raggio::math::Vec3;
use raggio::ray::{Ray, RayStats};
use raggio::render::{render, Flow, RenderOptions};
use raggio::sampling::mapping::uniform_sphere;
use raggio::sampling::Pcg32;
use raggio::scene::{Scene, Syntax};
use std::f64::consts::PI;

/// Standard errors a correct estimate may be off by.
const Z: f64 = 5.0;

fn parse(text: &str) -> Scene {
    Scene::parse(text, Syntax::Toml, "path.toml").unwrap()
}

fn path(max_depth: u32, rr_depth: u32) -> Integrator {
    Integrator::Path {
        max_depth,
        rr_depth,
    }
}

/// Russian roulette never starts: the truncated series exactly.
const NO_RR: u32 = 1024;

/// The mean and standard error, per channel, of `n` radiance samples of `integrator`
/// along rays drawn by `ray` from the same stream as the integrator's numbers.
fn estimate(
    scene: &Scene,
    integrator: Integrator,
    n: u32,
    seed: u64,
    mut ray: impl FnMut(&mut Pcg32) -> Ray,
) -> ([f64; 3], [f64; 3]) {
    let mut rng = Pcg32::new(seed, 1);
    let mut stats = RayStats::default();
    let (mut sum, mut sum2) = ([0.0; 3], [0.0; 3]);
    for _ in 0..n {
        let r = ray(&mut rng);
        let l = Tracer::new(&scene.world, integrator, &mut rng, &mut stats).trace_primary(&r);
        for (k, c) in [l.r, l.g, l.b].into_iter().enumerate() {
            assert!(c.is_finite() && c >= 0.0, "{integrator:?}: sample {l:?}");
            sum[k] += c;
            sum2[k] += c * c;
        }
    }
    let n = f64::from(n);
    let mean = sum.map(|s| s / n);
    let se = [0, 1, 2].map(|k| ((sum2[k] / n - mean[k] * mean[k]).max(0.0) / n).sqrt());
    (mean, se)
}

/// Asserts `mean` is within `Z` standard errors of `want` in every channel, and that
/// the band is narrower than the fraction `resolution` of `want` (so that an answer off
/// by that much fails).
fn assert_agrees(what: &str, (mean, se): ([f64; 3], [f64; 3]), want: [f64; 3], resolution: f64) {
    for k in 0..3 {
        let band = Z * se[k] + 1e-12 * want[k].abs();
        assert!(
            (mean[k] - want[k]).abs() <= band,
            "{what}: channel {k}: {} vs {} (± {band})",
            mean[k],
            want[k]
        );
        assert!(
            band < resolution * want[k],
            "{what}: channel {k}: the band ± {band} cannot resolve {resolution} of {}",
            want[k]
        );
    }
}

/// A direction uniform over the hemisphere about `axis`.
fn away_from(rng: &mut Pcg32, axis: Vec3) -> Vec3 {
    let d = uniform_sphere([rng.next_f64(), rng.next_f64()]);
    if d.dot(axis) < 0.0 {
        -d
    } else {
        d
    }
}

// ------------------------------------------------------------------ white furnace

/// A matte sphere of albedo ρ (radius 1, at the origin) in a constant environment `L`.
fn furnace(rho: [f64; 3], l: [f64; 3]) -> Scene {
    parse(&format!(
        r#"
        [image]
        width = 16
        height = 16
        pixel_size = 0.2
        samples = 4
        [camera]
        eye = [0.0, 0.0, 5.0]
        look_at = [0.0, 0.0, 0.0]
        [[lights]]
        type = "environment"
        color = {l:?}
        [[objects]]
        type = "sphere"
        center = [0.0, 0.0, 0.0]
        radius = 1.0
        material = {{ type = "matte", color = {rho:?} }}
        "#
    ))
}

/// Rays from the furnace's camera position to random points of the sphere's disk.
fn at_furnace_sphere(rng: &mut Pcg32) -> Ray {
    let (x, y) = (rng.next_f64() * 1.2 - 0.6, rng.next_f64() * 1.2 - 0.6);
    let o = Vec3::new(0.0, 0.0, 5.0);
    Ray::new(o, (Vec3::new(x, y, 0.0) - o).normalize())
}

#[test]
fn white_furnace_reflects_rho_times_the_environment_at_every_depth() {
    // A convex object sees the environment in every direction of its hemisphere, so
    // the radiance it reflects is ∫ ρ/π L cos θ dω = ρ L after one bounce, and nothing
    // more follows: the same at every depth ≥ 1; at depth 0 it is black. Both the light
    // samples (uniform over the sphere of directions) and the BSDF samples (cosine)
    // see the environment, so this checks their MIS weights sum to one.
    let (rho, l) = ([0.8, 0.5, 0.2], [1.0, 2.0, 0.5]);
    let scene = furnace(rho, l);
    let want = [rho[0] * l[0], rho[1] * l[1], rho[2] * l[2]];
    for depth in [1, 2, 5] {
        let e = estimate(&scene, path(depth, 2), 20_000, 3, at_furnace_sphere);
        assert_agrees(&format!("depth {depth}"), e, want, 0.05);
    }
    for (em, bs) in [(1, 1), (1, 0), (0, 1), (2, 3)] {
        let direct = Integrator::Direct {
            emitter_samples: em,
            bsdf_samples: bs,
        };
        let e = estimate(&scene, direct, 40_000, 4, at_furnace_sphere);
        assert_agrees(&format!("{direct:?}"), e, want, 0.05);
    }
    let (mean, _) = estimate(&scene, path(0, NO_RR), 100, 5, at_furnace_sphere);
    assert_eq!(mean, [0.0; 3], "depth 0 shows emission only");
}

#[test]
fn camera_rays_that_miss_see_the_environment_exactly() {
    for integrator in [
        path(5, 5),
        Integrator::Direct {
            emitter_samples: 1,
            bsdf_samples: 1,
        },
    ] {
        let mut s = furnace([0.5; 3], [0.25, 0.5, 1.0]);
        s.integrator = integrator;
        let film = render_film(&s, 1, 0);
        // The corners miss the sphere (the image spans ±1.6, the sphere ±1.02 there).
        for (x, y) in [(0, 0), (15, 0), (0, 15), (15, 15)] {
            assert_eq!(
                film.pixels()[y * 16 + x],
                [0.25, 0.5, 1.0],
                "{integrator:?}"
            );
        }
    }
}

// ------------------------------------------- the inside of a sphere lit from its centre

/// The inside of a matte sphere of radius `R` = 1 and albedo `rho`, and what lights it
/// from its centre (TOML for `[[lights]]` / `[[objects]]`).
fn enclosure(rho: f64, light: &str) -> Scene {
    parse(&format!(
        r#"
        [image]
        width = 12
        height = 12
        samples = 4
        [camera]
        type = "pinhole"
        eye = [0.3, 0.4, -0.2]
        look_at = [0.3, 0.4, -5.0]
        fov = 80.0
        {light}
        [[objects]]
        type = "sphere"
        center = [0.0, 0.0, 0.0]
        radius = 1.0
        material = {{ type = "matte", color = [{rho:?}, {rho:?}, {rho:?}] }}
        "#
    ))
}

/// Rays from a point inside the enclosure, outward (away from the centre, so they never
/// meet a light about the centre), in random directions.
fn outward(rng: &mut Pcg32) -> Ray {
    let o = Vec3::new(0.3, 0.4, -0.2);
    Ray::new(o, away_from(rng, o))
}

#[test]
fn a_point_light_in_a_sphere_gives_the_truncated_series_exactly() {
    // A point light of intensity I at the centre gives every wall point the irradiance
    // E = I / R² at normal incidence: uniform, so by symmetry the wall's radiance is
    // uniform after every bounce, and each bounce multiplies it by ρ (a uniform
    // radiance L arriving over the hemisphere leaves as ρ L). After d bounces:
    //   L_d = ρ E / π · (1 + ρ + … + ρ^(d−1)) = ρ E / π · (1 − ρ^d) / (1 − ρ).
    // Every path has exactly this value: the light sample is the whole direct light of
    // a vertex (a delta light, no MIS), and a cosine-sampled Lambertian bounce has the
    // throughput ρ whatever its direction. So the estimate is exact, not statistical.
    let (rho, i) = (0.6, 3.0);
    let scene = enclosure(
        rho,
        &format!("[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 0.0]\nintensity = {i:?}"),
    );
    let direct = rho * i / PI;
    for d in 0..6u32 {
        let want = direct * (1.0 - rho.powi(d as i32)) / (1.0 - rho);
        let mut rng = Pcg32::new(7, u64::from(d));
        let mut stats = RayStats::default();
        for _ in 0..500 {
            let ray = outward(&mut rng);
            let l =
                Tracer::new(&scene.world, path(d, NO_RR), &mut rng, &mut stats).trace_primary(&ray);
            for c in [l.r, l.g, l.b] {
                assert!(
                    (c - want).abs() <= 1e-12 + 1e-9 * want,
                    "depth {d}: {l:?} vs {want}"
                );
            }
        }
    }
    // Direct lighting by MIS: a delta light takes its light samples only.
    let direct_only = Integrator::Direct {
        emitter_samples: 2,
        bsdf_samples: 1,
    };
    let (mean, _) = estimate(&scene, direct_only, 100, 8, outward);
    assert!((mean[0] - direct).abs() < 1e-9, "{mean:?} vs {direct}");
}

#[test]
fn russian_roulette_gives_the_infinite_series_in_expectation() {
    // The limit of the series above, L = ρ E / π / (1 − ρ), estimated with paths that
    // Russian roulette ends (max_depth 1024 is infinite here: ρ^1024 < 1e-200).
    let (rho, i) = (0.6, 3.0);
    let scene = enclosure(
        rho,
        &format!("[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 0.0]\nintensity = {i:?}"),
    );
    let want = rho * i / PI / (1.0 - rho);
    let five = rho * i / PI * (1.0 - rho.powi(5)) / (1.0 - rho);
    for rr_depth in [1, 2, 5] {
        let e = estimate(&scene, path(1024, rr_depth), 20_000, 9, outward);
        // The band must tell the limit from the five-bounce sum (6% below it).
        assert_agrees(
            &format!("rr_depth {rr_depth}"),
            e,
            [want; 3],
            (want - five) / want,
        );
    }
}

/// The enclosure lit by a spherical area light of radius `r` and radiance `le` at
/// its centre.
fn sphere_light_enclosure(rho: f64, r: f64, le: f64) -> Scene {
    enclosure(
        rho,
        &format!(
            r#"[[lights]]
            type = "area"
            intensity = {le:?}
            shape = {{ type = "sphere", center = [0.0, 0.0, 0.0], radius = {r:?} }}"#
        ),
    )
}

/// The wall's radiance in [`sphere_light_enclosure`] after `d` bounces (`None`: all).
///
/// A wall point sees the light (radiance `Le`) in the cone of half-angle θ with
/// sin θ = r / R about its normal, which holds the cosine-weighted fraction
/// s² = sin² θ of the hemisphere, and the wall (radiance L, uniform by symmetry) in the
/// rest; the light reflects nothing. So L = ρ Le s² + ρ (1 − s²) L, and with
/// q = ρ (1 − s²) the series after d bounces is ρ Le s² (1 − q^d) / (1 − q).
fn sphere_light_truth(rho: f64, r: f64, le: f64, d: Option<u32>) -> f64 {
    let s2 = r * r;
    let q = rho * (1.0 - s2);
    let tail = d.map_or(0.0, |d| q.powi(d as i32));
    rho * le * s2 * (1.0 - tail) / (1.0 - q)
}

#[test]
fn an_area_light_in_a_sphere_gives_the_series_by_mis() {
    // The emitter is found both by light samples and by BSDF samples that hit it: the
    // MIS weights (light_of_object, pdf_li, the light's pmf) must sum to one.
    let (rho, r, le) = (0.5, 0.25, 16.0);
    let scene = sphere_light_enclosure(rho, r, le);
    for d in [1, 2, 3] {
        let want = sphere_light_truth(rho, r, le, Some(d));
        let next = sphere_light_truth(rho, r, le, Some(d + 1));
        let e = estimate(&scene, path(d, NO_RR), 40_000, 11 + u64::from(d), outward);
        assert_agrees(&format!("depth {d}"), e, [want; 3], (next - want) / want);
    }
    let want = sphere_light_truth(rho, r, le, None);
    let six = sphere_light_truth(rho, r, le, Some(6));
    let e = estimate(&scene, path(1024, 3), 40_000, 17, outward);
    assert_agrees("Russian roulette", e, [want; 3], (want - six) / want);
}

#[test]
fn direct_and_path_at_depth_one_agree_with_every_strategy() {
    // Direct light only: ρ Le s². Light samples only, BSDF samples only, and their MIS
    // combinations (the direct integrator's counts, the path tracer's one of each) are
    // all unbiased estimators of it; the band resolves 5% of it.
    let (rho, r, le) = (0.5, 0.25, 16.0);
    let scene = sphere_light_enclosure(rho, r, le);
    let want = sphere_light_truth(rho, r, le, Some(1));
    let mut strategies = vec![("path, max_depth 1".to_string(), path(1, NO_RR))];
    for (em, bs) in [(1, 1), (1, 0), (0, 1), (3, 1), (1, 4)] {
        strategies.push((
            format!("direct {em} + {bs}"),
            Integrator::Direct {
                emitter_samples: em,
                bsdf_samples: bs,
            },
        ));
    }
    let mut errors = vec![];
    for (k, (name, integrator)) in strategies.iter().enumerate() {
        let e = estimate(&scene, *integrator, 200_000, 30 + k as u64, outward);
        assert_agrees(name, e, [want; 3], 0.05);
        errors.push((name, e.1[0]));
    }
    // MIS is no worse than the worse of its two strategies here, and light sampling
    // beats BSDF sampling for a small light.
    let se = |n: &str| errors.iter().find(|(m, _)| *m == n).unwrap().1;
    assert!(se("direct 1 + 0") < se("direct 0 + 1"), "{errors:?}");
    assert!(se("direct 1 + 1") < se("direct 0 + 1"), "{errors:?}");
}

// ------------------------------------------------------------------ the image

fn render_film(scene: &Scene, threads: usize, seed: u64) -> Film {
    let options = RenderOptions {
        threads,
        seed,
        ..RenderOptions::default()
    };
    render(scene, &options, &|_| Flow::Continue).unwrap().film
}

fn bits(film: &Film) -> Vec<[u32; 3]> {
    film.pixels().iter().map(|p| p.map(f32::to_bits)).collect()
}

#[test]
fn path_traced_images_do_not_depend_on_the_thread_count_or_tiles() {
    let mut scene = sphere_light_enclosure(0.5, 0.25, 16.0);
    scene.integrator = path(5, 2);
    let one = bits(&render_film(&scene, 1, 21));
    assert_eq!(one, bits(&render_film(&scene, 2, 21)));
    assert_eq!(one, bits(&render_film(&scene, 3, 21)));
    let options = RenderOptions {
        threads: 2,
        seed: 21,
        tile_size: 5,
    };
    let tiled = render(&scene, &options, &|_| Flow::Continue).unwrap().film;
    assert_eq!(one, bits(&tiled));
    // And the seed matters (the comparison above can fail).
    assert_ne!(one, bits(&render_film(&scene, 1, 22)));
}

#[test]
fn flat_scenes_path_trace_to_their_ray_cast_image() {
    // Flat surfaces are unlit colours: under `path` they show that colour and reflect
    // nothing, which is ray casting's image, bit for bit.
    let text = std::fs::read_to_string(format!(
        "{}/../../scenes/seed/multiple-objects.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let mut scene = parse(&text);
    scene.set_samples(2).unwrap();
    let want = bits(&render_film(&scene, 2, 0));
    for integrator in [
        path(5, 5),
        Integrator::Direct {
            emitter_samples: 1,
            bsdf_samples: 1,
        },
    ] {
        scene.integrator = integrator;
        assert_eq!(bits(&render_film(&scene, 2, 0)), want, "{integrator:?}");
    }
}

#[test]
fn ambient_light_and_the_background_light_nothing_under_path() {
    // Ambient light has no direction and no pdf: the path tracer ignores it. The
    // background shows where camera rays miss, and lights nothing.
    let mut scene = parse(
        r#"
        background = [0.5, 0.25, 0.125]
        [image]
        width = 16
        height = 16
        pixel_size = 0.2
        [camera]
        eye = [0.0, 0.0, 5.0]
        look_at = [0.0, 0.0, 0.0]
        [[lights]]
        type = "ambient"
        intensity = 1.0
        [[objects]]
        type = "sphere"
        center = [0.0, 0.0, 0.0]
        radius = 1.0
        material = { type = "matte", color = [1.0, 1.0, 1.0], ka = 1.0 }
        "#,
    );
    let lit = render_film(&scene, 1, 0);
    assert!(
        lit.pixels()[8 * 16 + 8][0] > 0.5,
        "ray casting sees the ambient"
    );
    scene.integrator = path(5, 5);
    let film = render_film(&scene, 1, 0);
    assert_eq!(film.pixels()[8 * 16 + 8], [0.0; 3], "the sphere");
    assert_eq!(film.pixels()[0], [0.5, 0.25, 0.125], "the background");
}

#[test]
fn a_sphere_light_seen_by_the_camera_shows_its_radiance() {
    // Emission on a camera ray is added whole (no other strategy finds it).
    let scene = sphere_light_enclosure(0.5, 0.25, 16.0);
    for integrator in [
        path(3, 3),
        Integrator::Direct {
            emitter_samples: 1,
            bsdf_samples: 1,
        },
    ] {
        let o = Vec3::new(0.3, 0.4, -0.2);
        let ray = Ray::new(o, -o.normalize());
        let mut rng = Pcg32::new(1, 1);
        let mut stats = RayStats::default();
        let l = Tracer::new(&scene.world, integrator, &mut rng, &mut stats).trace_primary(&ray);
        assert_eq!(l, Color::new(16.0, 16.0, 16.0), "{integrator:?}");
    }
}

// ------------------------------------------------------------------ scene files

#[test]
fn integrator_keys_are_read_and_checked() {
    let scene = |integrator: &str| {
        Scene::parse(
            &format!(
                "[image]\nwidth = 4\nheight = 4\n[integrator]\n{integrator}\n[[objects]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, -5.0]\nradius = 1.0\nmaterial = {{ type = \"matte\", color = [1.0, 1.0, 1.0] }}\n"
            ),
            Syntax::Toml,
            "keys.toml",
        )
    };
    assert_eq!(scene("type = \"path\"").unwrap().integrator, path(5, 5));
    assert_eq!(
        scene("type = \"path\"\nmax_depth = 1\nrr_depth = 3")
            .unwrap()
            .integrator,
        path(1, 3)
    );
    assert_eq!(
        scene("type = \"direct\"").unwrap().integrator,
        Integrator::Direct {
            emitter_samples: 1,
            bsdf_samples: 1
        }
    );
    assert_eq!(
        scene("type = \"direct\"\nemitter_samples = 0\nbsdf_samples = 4")
            .unwrap()
            .integrator,
        Integrator::Direct {
            emitter_samples: 0,
            bsdf_samples: 4
        }
    );
    for (text, key, says) in [
        (
            "type = \"path\"\nmax_depth = -1",
            "integrator.max_depth",
            "between 0 and 1024",
        ),
        (
            "type = \"path\"\nrr_depth = 0",
            "integrator.rr_depth",
            "between 1 and 1024",
        ),
        (
            "type = \"path\"\nbsdf_samples = 2",
            "integrator.bsdf_samples",
            "unknown key",
        ),
        (
            "type = \"direct\"\nmax_depth = 2",
            "integrator.max_depth",
            "unknown key",
        ),
        (
            "type = \"direct\"\nemitter_samples = 0\nbsdf_samples = 0",
            "integrator.emitter_samples",
            "at least one",
        ),
        (
            "type = \"whitted\"\nrr_depth = 2",
            "integrator.rr_depth",
            "unknown key",
        ),
        (
            "type = \"pathh\"",
            "integrator.type",
            "did you mean \"path\"",
        ),
    ] {
        let e = scene(text).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(says), "{text}: {e}");
        assert!(e.contains("keys.toml:"), "{text}: {e}");
    }
}

/// The closed sphere of the issue: a matte enclosure of albedo ρ whose inner side
/// emits `Le` sees `Le / (1 − ρ)` everywhere, and after `d` bounces the truncated
/// series `Le (1 − ρ^(d+1)) / (1 − ρ)` (the emission seen, then d bounces of it).
/// Any closed enclosure will do (the uniform solution satisfies L = Le + ρ L at every
/// point); here a cube whose triangles face inwards, so that its front side, the one
/// `emission` lights, is the inside.
#[test]
#[ignore = "needs `emission = [..]` on objects (issue 14, the lights branch)"]
fn a_closed_emitting_enclosure_sees_le_over_one_minus_rho() {
    let dir = std::env::temp_dir().join(format!("raggio-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The unit cube about the origin, each face wound clockwise seen from outside.
    let mut obj = String::new();
    for z in [-1.0, 1.0] {
        for y in [-1.0, 1.0] {
            for x in [-1.0, 1.0] {
                obj += &format!("v {x} {y} {z}\n");
            }
        }
    }
    // Vertex (x, y, z) ↦ 1 + (x > 0) + 2 (y > 0) + 4 (z > 0); faces as quads, wound so
    // that the normal (p1 − p0) × (p2 − p0) points to the centre.
    for [a, b, c, d] in [
        [1, 2, 4, 3], // z = −1, normal +z
        [5, 7, 8, 6], // z = +1, normal −z
        [1, 5, 6, 2], // y = −1, normal +y
        [3, 4, 8, 7], // y = +1, normal −y
        [1, 3, 7, 5], // x = −1, normal +x
        [2, 6, 8, 4], // x = +1, normal −x
    ] {
        obj += &format!("f {a} {b} {c}\nf {a} {c} {d}\n");
    }
    let file = dir.join("cube.obj");
    std::fs::write(&file, obj).unwrap();
    let (rho, le): (f64, f64) = (0.5, 2.0);
    let scene = parse(&format!(
        r#"
        [image]
        width = 4
        height = 4
        [[objects]]
        type = "mesh"
        file = {file:?}
        emission = [{le:?}, {le:?}, {le:?}]
        material = {{ type = "matte", color = [{rho:?}, {rho:?}, {rho:?}] }}
        "#,
        file = file.to_str().unwrap()
    ));
    let inside = |rng: &mut Pcg32| {
        let o = Vec3::new(0.2, -0.3, 0.1);
        Ray::new(o, uniform_sphere([rng.next_f64(), rng.next_f64()]))
    };
    for d in [0u32, 1, 2, 3] {
        let want = le * (1.0 - rho.powi(d as i32 + 1)) / (1.0 - rho);
        let step = le * rho.powi(d as i32 + 1);
        let e = estimate(&scene, path(d, NO_RR), 20_000, 40 + u64::from(d), inside);
        assert_agrees(&format!("depth {d}"), e, [want; 3], step / want);
    }
    let want = le / (1.0 - rho);
    let e = estimate(&scene, path(1024, 2), 20_000, 50, inside);
    assert_agrees("Russian roulette", e, [want; 3], rho.powi(5));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Stratification over a pixel's samples ([`Tracer::stratified`]) keeps the estimate
/// unbiased and takes variance out of it. A "pixel" here is 256 samples of the direct
/// light (max_depth 1) at one point of the sphere-light enclosure's wall, along one
/// ray; over 400 pixels (streams), the mean of the pixel values agrees with the truth
/// within `Z` standard errors, stratified or not, and the stratified pixels' variance
/// is less than a tenth of the unstratified (their ratio is about 1/80 here: the light
/// sample's two dimensions fill a 16 × 16 grid).
#[test]
fn stratified_samples_are_unbiased_and_less_noisy() {
    let (rho, r, le) = (0.5, 0.25, 16.0);
    let scene = sphere_light_enclosure(rho, r, le);
    let want = sphere_light_truth(rho, r, le, Some(1));
    // From outside the light, away from it, to the wall.
    let o = Vec3::new(0.3, 0.4, -0.2);
    let ray = Ray::new(o, (o + Vec3::new(0.1, -0.2, 0.0)).normalize());
    let (pixels, spp) = (400u64, 256usize);
    let pixel_values = |stratify: bool| -> Vec<f64> {
        (0..pixels)
            .map(|k| {
                let mut rng = Pcg32::new(900 + k, 4);
                let mut stats = RayStats::default();
                let mut tracer = Tracer::new(&scene.world, path(1, NO_RR), &mut rng, &mut stats);
                if stratify {
                    tracer = tracer.stratified(spp);
                }
                (0..spp).map(|_| tracer.trace_primary(&ray).r).sum::<f64>() / spp as f64
            })
            .collect()
    };
    let stats = |v: &[f64]| {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
        (m, var)
    };
    let (m_plain, v_plain) = stats(&pixel_values(false));
    let (m_strat, v_strat) = stats(&pixel_values(true));
    for (what, m, v) in [
        ("plain", m_plain, v_plain),
        ("stratified", m_strat, v_strat),
    ] {
        let se = (v / pixels as f64).sqrt();
        assert!((m - want).abs() < Z * se, "{what}: {m} ± {se} vs {want}");
        assert!(Z * se < 0.05 * want, "{what}: the band {se} resolves 5 %");
    }
    assert!(
        v_strat < 0.1 * v_plain,
        "stratified variance {v_strat} vs plain {v_plain}"
    );
}
