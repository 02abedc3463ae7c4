//! Arbitrary output variables (`[image] aovs`) and progressive rendering
//! (`render_passes`): analytic values of the AOVs on a sphere and a plane, the loader's
//! errors, and the passes' determinism, cancellation and time limit.

use raggio::film::{Aov, Film};
use raggio::render::{render, render_passes, Ended, Flow, Passes, RenderError, RenderOptions};
use raggio::scene::{Scene, Syntax};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// A 21×21 image (an odd size: the centre pixel's centre is on the axis) of pixel size
/// 10 looking down −z from z = 100 at a sphere of radius 85 at the origin (object 0) in
/// front of a plane at z = −50 (object 1), with `image` added to `[image]`.
fn sphere_scene(image: &str) -> String {
    format!(
        r#"
[image]
width = 21
height = 21
pixel_size = 10.0
{image}

[camera]
type = "orthographic"

[materials.red]
type = "matte"
color = [0.8, 0.4, 0.2]
kd = 0.5

[[lights]]
type = "point"
position = [0.0, 0.0, 300.0]
intensity = 2.0

[[objects]]
type = "sphere"
center = [0.0, 0.0, 0.0]
radius = 85.0
material = "red"

[[objects]]
type = "plane"
point = [0.0, 0.0, -50.0]
normal = [0.0, 0.0, 1.0]
material = {{ type = "flat", color = [0.25, 0.5, 1.0] }}
"#
    )
}

fn parse(text: &str) -> Scene {
    Scene::parse(text, Syntax::Toml, "aovs.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn options(threads: usize) -> RenderOptions {
    RenderOptions {
        threads,
        ..RenderOptions::default()
    }
}

fn film(scene: &Scene, threads: usize) -> Film {
    render(scene, &options(threads), &|_| Flow::Continue)
        .unwrap()
        .film
}

/// The AOV channels of pixel (`col`, `row`).
fn at(film: &Film, aov: Aov, col: u32, row: u32) -> Vec<f64> {
    let i = (row * film.width() + col) as usize;
    film.layer(aov)
        .expect("the layer")
        .pixel(i)
        .iter()
        .map(|&v| f64::from(v))
        .collect()
}

/// The pixel centre's (x, y) on the view plane: `s (c − w/2 + 0.5)`, row 0 at the top.
fn centre(col: u32, row: u32) -> (f64, f64) {
    let s = 10.0;
    let x = s * (f64::from(col) - 10.5 + 0.5);
    let y = s * (f64::from(20 - row) - 10.5 + 0.5);
    (x, y)
}

#[test]
fn aovs_of_one_sample_are_the_analytic_first_hit() {
    let all = r#"aovs = ["albedo", "normal", "depth", "position", "uv", "object_id"]"#;
    let scene = parse(&sphere_scene(all));
    assert_eq!(scene.image.aovs, Aov::ALL.to_vec());
    let f = film(&scene, 2);
    let names: Vec<Aov> = f.layers().iter().map(|l| l.aov).collect();
    assert_eq!(names, Aov::ALL.to_vec());
    let (mut sphere, mut plane) = (0, 0);
    for row in 0..21 {
        for col in 0..21 {
            let (x, y) = centre(col, row);
            let r2 = x * x + y * y;
            if r2 < 85.0 * 85.0 {
                sphere += 1;
                let z = (85.0f64 * 85.0 - r2).sqrt();
                let close = |got: &[f64], want: [f64; 3], what: &str| {
                    for (g, w) in got.iter().zip(want) {
                        // The film stores f32: a relative error of 2⁻²⁴, plus the
                        // intersection's rounding.
                        assert!(
                            (g - w).abs() <= 1e-5 * w.abs().max(1.0),
                            "{what} at ({col}, {row}): {got:?} against {want:?}"
                        );
                    }
                };
                close(
                    &at(&f, Aov::Depth, col, row),
                    [100.0 - z, 0.0, 0.0],
                    "depth",
                );
                close(
                    &at(&f, Aov::Normal, col, row),
                    [x / 85.0, y / 85.0, z / 85.0],
                    "normal",
                );
                close(&at(&f, Aov::Position, col, row), [x, y, z], "position");
                close(&at(&f, Aov::Albedo, col, row), [0.4, 0.2, 0.1], "albedo");
                assert_eq!(at(&f, Aov::ObjectId, col, row), [1.0]);
                let uv = at(&f, Aov::Uv, col, row);
                assert!(
                    uv[0] > 0.0 && uv[0] < 1.0 && uv[1] > 0.0 && uv[1] < 1.0,
                    "{uv:?}"
                );
                assert_eq!(uv[2], 0.0);
            } else {
                plane += 1;
                assert_eq!(at(&f, Aov::Depth, col, row), [150.0]);
                assert_eq!(at(&f, Aov::Normal, col, row), [0.0, 0.0, 1.0]);
                assert_eq!(at(&f, Aov::Position, col, row), [x, y, -50.0]);
                assert_eq!(at(&f, Aov::Albedo, col, row), [0.25, 0.5, 1.0]);
                assert_eq!(at(&f, Aov::ObjectId, col, row), [2.0]);
            }
        }
    }
    assert!(sphere > 100 && plane > 50, "{sphere} {plane}");
    // The centre pixel exactly: the distance from the eye to the sphere's pole.
    assert_eq!(at(&f, Aov::Depth, 10, 10), [15.0]);
    assert_eq!(at(&f, Aov::Normal, 10, 10), [0.0, 0.0, 1.0]);
}

#[test]
fn a_miss_is_zero_in_every_aov() {
    let text = sphere_scene(r#"aovs = ["object_id", "depth", "normal", "albedo"]"#);
    // Without the plane, the corners see nothing.
    let text = &text[..text.find("[[objects]]\ntype = \"plane\"").unwrap()];
    let f = film(&parse(text), 1);
    for aov in [Aov::ObjectId, Aov::Depth, Aov::Normal, Aov::Albedo] {
        assert!(at(&f, aov, 0, 0).iter().all(|&v| v == 0.0), "{aov:?}");
    }
    assert_eq!(at(&f, Aov::ObjectId, 10, 10), [1.0]);
    assert!(f.layer(Aov::Position).is_none());
}

#[test]
fn aovs_are_filtered_as_the_colour_and_the_same_for_any_threads() {
    let text = sphere_scene(
        "samples = 9\nfilter = \"gaussian\"\naovs = [\"depth\", \"object_id\", \"normal\"]",
    );
    let scene = parse(&text);
    let one = film(&scene, 1);
    let two = film(&scene, 2);
    assert_eq!(one, two);
    // At the sphere's edge a pixel mixes both objects: an id strictly between 1 and 2.
    let mixed = one
        .layer(Aov::ObjectId)
        .unwrap()
        .data
        .iter()
        .filter(|&&v| v > 1.0 && v < 2.0)
        .count();
    assert!(mixed > 0);
    // The colour is the render's without AOVs, bit for bit: they draw no random number.
    let plain = film(
        &parse(&sphere_scene("samples = 9\nfilter = \"gaussian\"")),
        2,
    );
    assert_eq!(plain.pixels(), one.pixels());
    assert!(plain.layers().is_empty());
}

#[test]
fn a_lens_camera_s_aovs_use_the_colour_s_lens_samples() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book/cameras-thin-lens.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let with = text.replacen("[image]", "[image]\naovs = [\"depth\"]", 1);
    let mut a = parse(&with);
    let mut b = parse(&text);
    a.set_samples(4).unwrap();
    b.set_samples(4).unwrap();
    let fa = film(&a, 2);
    assert_eq!(fa.pixels(), film(&b, 2).pixels());
    assert_eq!(fa, film(&a, 1));
    assert!(fa.layer(Aov::Depth).unwrap().data.iter().any(|&d| d > 0.0));
}

#[test]
fn bad_aovs_are_loader_errors_naming_the_key() {
    for (value, needle) in [
        (r#"["albedo", "colour"]"#, "unknown AOV \"colour\""),
        (r#"["normals"]"#, "did you mean \"normal\""),
        (r#"["depth", "depth"]"#, "\"depth\" is listed twice"),
        (
            r#""depth""#,
            "expected an array of AOV names, found a string",
        ),
        ("[1]", "expected an AOV name, found an integer"),
    ] {
        let text = sphere_scene(&format!("aovs = {value}"));
        let e = Scene::parse(&text, Syntax::Toml, "bad.toml").expect_err(value);
        let s = e.to_string();
        assert_eq!(e.key.as_deref(), Some("image.aovs"), "{s}");
        assert!(s.contains(needle), "{value}: {s}");
        assert!(s.contains("bad.toml:6:"), "{s}");
    }
}

/// A small scene whose pixels depend on the random streams: jittered sample positions
/// over the sphere's edge.
fn noisy_scene() -> Scene {
    let mut s = parse(&sphere_scene(
        "samples = 4\naovs = [\"depth\"]\nsampler = \"jittered\"",
    ));
    s.set_samples(4).unwrap();
    s
}

#[test]
fn one_pass_is_the_plain_render_and_passes_are_deterministic() {
    let scene = noisy_scene();
    let plain = render(&scene, &options(2), &|_| Flow::Continue).unwrap();
    let one = render_passes(
        &scene,
        &options(2),
        &Passes::fixed(1),
        &|_| Flow::Continue,
        &mut |_| Flow::Continue,
    )
    .unwrap();
    assert_eq!(plain, one);
    assert_eq!((one.passes, one.ended), (1, Ended::Done));
    let mut seen = vec![];
    let three = render_passes(
        &scene,
        &options(2),
        &Passes::fixed(3),
        &|_| Flow::Continue,
        &mut |r| {
            seen.push((r.passes, r.film.clone()));
            Flow::Continue
        },
    )
    .unwrap();
    assert_eq!((three.passes, three.ended), (3, Ended::Done));
    assert_eq!(three.stats.primary, 3 * plain.stats.primary);
    // The image after each pass is the image of that many passes.
    assert_eq!(seen.len(), 3);
    assert_eq!(seen[0].1, plain.film);
    assert_eq!(seen[2].1, three.film);
    let two = render_passes(
        &scene,
        &options(1),
        &Passes::fixed(2),
        &|_| Flow::Continue,
        &mut |_| Flow::Continue,
    )
    .unwrap();
    assert_eq!(seen[1].1, two.film);
    // Later passes draw other streams: other sample positions, another image.
    assert_ne!(two.film.pixels(), plain.film.pixels());
    // And the same for any number of threads.
    let three_1 = render_passes(
        &scene,
        &options(1),
        &Passes::fixed(3),
        &|_| Flow::Continue,
        &mut |_| Flow::Continue,
    )
    .unwrap();
    assert_eq!(three_1.film, three.film);
}

#[test]
fn a_time_limited_render_is_the_render_of_as_many_passes() {
    let scene = noisy_scene();
    let start = Instant::now();
    let timed = render_passes(
        &scene,
        &options(2),
        &Passes::timed(Duration::from_millis(300)),
        &|_| Flow::Continue,
        &mut |_| Flow::Continue,
    )
    .unwrap();
    let took = start.elapsed();
    assert_eq!(timed.ended, Ended::TimeLimit);
    assert!(timed.passes >= 1);
    // No pass starts that would end after the limit at the mean pace, and one running
    // at it is dropped: the render ends within the limit and a tile or so.
    assert!(took < Duration::from_millis(300 + 200), "{took:?}");
    let fixed = render_passes(
        &scene,
        &options(1),
        &Passes::fixed(timed.passes),
        &|_| Flow::Continue,
        &mut |_| Flow::Continue,
    )
    .unwrap();
    assert_eq!(fixed.film, timed.film);
}

#[test]
fn cancelling_after_the_first_pass_returns_the_passes_completed() {
    let scene = noisy_scene();
    let two = render_passes(
        &scene,
        &options(1),
        &Passes::fixed(2),
        &|_| Flow::Continue,
        &mut |_| Flow::Continue,
    )
    .unwrap();
    // Cancelled from the tile callback in the third pass.
    let tiles = AtomicUsize::new(0);
    let r = render_passes(
        &scene,
        &options(1),
        &Passes::fixed(5),
        &|p| {
            tiles.fetch_add(1, Ordering::Relaxed);
            if p.pass == 3 {
                Flow::Cancel
            } else {
                Flow::Continue
            }
        },
        &mut |_| Flow::Continue,
    )
    .unwrap();
    assert_eq!((r.passes, r.ended), (2, Ended::Cancelled));
    assert_eq!(r.film, two.film);
    // Cancelled from the pass callback.
    let r = render_passes(
        &scene,
        &options(1),
        &Passes::fixed(5),
        &|_| Flow::Continue,
        &mut |r| {
            if r.passes == 2 {
                Flow::Cancel
            } else {
                Flow::Continue
            }
        },
    )
    .unwrap();
    assert_eq!((r.passes, r.ended), (2, Ended::Cancelled));
    assert_eq!(r.film, two.film);
    // Cancelled in the first pass: nothing to return.
    let r = render_passes(
        &scene,
        &options(1),
        &Passes::fixed(5),
        &|_| Flow::Cancel,
        &mut |_| Flow::Continue,
    );
    assert!(matches!(r, Err(RenderError::Cancelled)));
}
