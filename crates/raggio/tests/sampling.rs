//! Sampling and reconstruction end to end (RTFGU ch. 4–5; pbrt-v4 §8.8): every sampler
//! and filter through `render`, against coverage integrals computed here from the
//! geometry alone.

use raggio::film::Film;
use raggio::filter::{Filter, Gaussian, Mitchell, Reconstruct, Tent};
use raggio::render::{render, Flow, RenderOptions};
use raggio::sampling::SamplerKind;
use raggio::scene::{Scene, Syntax};

const SAMPLERS: [&str; 6] = [
    "jittered",
    "regular",
    "random",
    "n_rooks",
    "multi_jittered",
    "hammersley",
];

fn parse(text: &str) -> Scene {
    Scene::parse(text, Syntax::Toml, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn render_with(scene: &Scene, threads: usize, tile_size: u32) -> Film {
    let opts = RenderOptions {
        threads,
        tile_size,
        ..RenderOptions::default()
    };
    render(scene, &opts, &|_| Flow::Continue).unwrap().film
}

/// A white flat disk of radius `r` at the origin on black, seen along −z.
fn disk_scene(w: u32, h: u32, r: f64, image_extra: &str) -> Scene {
    parse(&format!(
        r#"
        [image]
        width = {w}
        height = {h}
        {image_extra}
        [[objects]]
        type = "sphere"
        center = [0.0, 0.0, 0.0]
        radius = {r}
        material = {{ type = "flat", color = [1.0, 1.0, 1.0] }}
        "#
    ))
}

/// A straight vertical edge at x = `edge`: the left side of a sphere of radius 10⁶ whose
/// silhouette bends by y²/2R < 10⁻⁵ pixels over this window, far below the tolerances.
fn edge_scene(w: u32, edge: f64, image_extra: &str) -> Scene {
    let r = 1.0e6;
    parse(&format!(
        r#"
        [image]
        width = {w}
        height = 2
        {image_extra}
        [[objects]]
        type = "sphere"
        center = [{cx:?}, 0.0, -2000000.0]
        radius = {r:?}
        material = {{ type = "flat", color = [1.0, 1.0, 1.0] }}
        "#,
        cx = edge - r,
    ))
}

#[test]
fn box_filter_at_one_sample_is_the_pixel_centre_exactly() {
    // The disk of radius 3.3 on a 10×10 window: pixel (c, row) is white exactly when its
    // centre (c − 4.5, 4.5 − row) lies in the disk; in half-pixel integers
    // (2c − 9)² + (9 − 2 row)² ≤ 6.6² = 43.56, i.e. ≤ 43.
    for sampler in SAMPLERS {
        for filter in [
            "",
            "filter = \"box\"",
            "filter = \"mitchell\"",
            "filter = \"tent\"",
        ] {
            let s = disk_scene(10, 10, 3.3, &format!("sampler = \"{sampler}\"\n{filter}"));
            let film = render_with(&s, 1, 32);
            for row in 0..10i64 {
                for col in 0..10i64 {
                    let inside = (2 * col - 9).pow(2) + (9 - 2 * row).pow(2) <= 43;
                    let want = if inside { [1.0; 3] } else { [0.0; 3] };
                    let got = film.pixels()[(row * 10 + col) as usize];
                    assert_eq!(got, want, "{sampler} {filter} ({col}, {row})");
                }
            }
        }
    }
}

#[test]
fn box_filter_with_a_regular_grid_gives_the_exact_coverage() {
    // 4×4 regular samples at offsets (k + ½)/4: in units of an eighth of a pixel the
    // sample positions are the odd integers 8c − 8·w/2 + 2k + 1, so the count inside the
    // disk x² + y² ≤ r² is decided exactly with r = 2.7 → (8r)² = 466.56.
    let (w, h) = (8i64, 8i64);
    let s = disk_scene(8, 8, 2.7, "samples = 16\nsampler = \"regular\"");
    let film = render_with(&s, 2, 3);
    let mut partial = 0;
    for row in 0..h {
        for col in 0..w {
            let mut count = 0;
            for ky in 0..4 {
                for kx in 0..4 {
                    let x = 8 * col - 4 * w + 2 * kx + 1;
                    // Row 0 is the top; sample y grows downwards within the pixel.
                    let y = 4 * h - 8 * row - 2 * ky - 1;
                    count += i32::from(x * x + y * y <= 466);
                }
            }
            partial += i32::from(count > 0 && count < 16);
            let want = count as f32 / 16.0;
            assert_eq!(
                film.pixels()[(row * w + col) as usize],
                [want; 3],
                "({col}, {row})"
            );
        }
    }
    assert!(partial > 8, "the edge must cross some pixels: {partial}");
}

#[test]
fn explicit_box_of_half_a_pixel_is_the_default_bit_for_bit() {
    for sampler in SAMPLERS {
        let base = format!("samples = 9\nsampler = \"{sampler}\"");
        let a = render_with(&disk_scene(12, 9, 3.7, &base), 2, 5);
        let b = render_with(
            &disk_scene(
                12,
                9,
                3.7,
                &format!("{base}\nfilter = \"box\"\nfilter_radius = 0.5"),
            ),
            1,
            32,
        );
        assert_eq!(a, b, "{sampler}");
    }
}

/// `∫_{−r}^{d} f₁`: the fraction of the filter's weight left of `d`, by a fine midpoint
/// rule on the filter's own 1D factor.
fn cdf(f: &Filter, d: f64) -> f64 {
    let r = f.radius();
    let hi = d.clamp(-r, r);
    let n = 20_000;
    let h = (hi + r) / n as f64;
    (0..n)
        .map(|i| f.eval_1d(-r + (i as f64 + 0.5) * h))
        .sum::<f64>()
        * h
}

#[test]
fn filters_reconstruct_a_straight_edge_as_their_integral() {
    // White left of x = 0.3, black right of it. Separability makes a pixel's expected
    // value the filter's 1D integral over the white part: F(0.3 − x_c) with x_c the
    // pixel centre (c − w/2 + ½). With 4096 stratified samples the estimate is within a
    // few thousandths (Mitchell's weights of both signs are the noisiest: about ±0.003
    // over seeds); 0.01 is still far below the differences between the filters.
    let edge = 0.3;
    let cases: [(&str, Filter); 6] = [
        (
            "filter = \"box\"\nfilter_radius = 1.5",
            Filter::Box(raggio::filter::BoxFilter::new(1.5)),
        ),
        ("filter = \"tent\"", Filter::Tent(Tent::new(1.0))),
        (
            "filter = \"tent\"\nfilter_radius = 2.5",
            Filter::Tent(Tent::new(2.5)),
        ),
        (
            "filter = \"gaussian\"",
            Filter::Gaussian(Gaussian::new(1.5, 0.5)),
        ),
        (
            "filter = \"gaussian\"\nfilter_radius = 2.0\nfilter_sigma = 1.0",
            Filter::Gaussian(Gaussian::new(2.0, 1.0)),
        ),
        (
            "filter = \"mitchell\"",
            Filter::Mitchell(Mitchell::new(2.0, 1.0 / 3.0, 1.0 / 3.0)),
        ),
    ];
    let w = 8u32;
    for sampler in ["jittered", "multi_jittered", "hammersley"] {
        for (keys, filter) in &cases {
            let s = edge_scene(
                w,
                edge,
                &format!("samples = 4096\nsampler = \"{sampler}\"\n{keys}"),
            );
            assert_eq!(&s.image.filter, filter, "{keys}");
            let film = render_with(&s, 2, 32);
            for row in 0..2 {
                for col in 0..w {
                    let xc = f64::from(col) - f64::from(w) / 2.0 + 0.5;
                    let want = cdf(filter, edge - xc);
                    let got = f64::from(film.pixels()[(row * w + col) as usize][0]);
                    assert!(
                        (got - want).abs() < 0.01,
                        "{sampler} {keys}: pixel {col}: {got} vs {want}"
                    );
                }
            }
        }
    }
    // Mitchell's negative lobe shows: a black pixel 1.2 pixels right of the edge comes
    // out below zero, and a white one 1.2 left of it above one.
    let m = Filter::Mitchell(Mitchell::new(2.0, 1.0 / 3.0, 1.0 / 3.0));
    assert!(cdf(&m, -1.2) < -0.005 && cdf(&m, 1.2) > 1.005);
}

#[test]
fn every_sampler_and_filter_is_deterministic_across_threads_and_tiles() {
    for sampler in SAMPLERS {
        for filter in ["box", "tent", "gaussian", "mitchell"] {
            let s = disk_scene(
                23,
                17,
                6.2,
                &format!("samples = 6\nsampler = \"{sampler}\"\nfilter = \"{filter}\""),
            );
            let a = render_with(&s, 1, 32);
            let b = render_with(&s, 3, 4);
            let c = render_with(&s, 2, 7);
            assert!(a == b && b == c, "{sampler} {filter}");
        }
    }
}

#[test]
fn samplers_differ_from_each_other_but_agree_on_coverage() {
    // Different patterns give different images at 16 spp, yet all estimate the disk's
    // area: Σ pixels ≈ π r² (each sampler's error is a fraction of the edge's length).
    let r = 9.3;
    let area = std::f64::consts::PI * r * r;
    let mut films = Vec::new();
    for sampler in SAMPLERS {
        let s = disk_scene(24, 24, r, &format!("samples = 16\nsampler = \"{sampler}\""));
        assert_eq!(s.image.sampler.name(), sampler);
        let film = render_with(&s, 2, 32);
        let sum: f64 = film.pixels().iter().map(|p| f64::from(p[0])).sum();
        assert!((sum - area).abs() < 1.5, "{sampler}: {sum} vs {area}");
        films.push(film);
    }
    for i in 0..films.len() {
        for j in i + 1..films.len() {
            assert_ne!(films[i], films[j], "{} = {}", SAMPLERS[i], SAMPLERS[j]);
        }
    }
    assert_eq!(SamplerKind::ALL.len(), SAMPLERS.len());
}

#[test]
fn filter_keys_are_read() {
    let s = disk_scene(
        4,
        4,
        1.0,
        "filter = \"mitchell\"\nfilter_radius = 1.5\nfilter_b = 0.0\nfilter_c = 0.5",
    );
    assert_eq!(
        s.image.filter,
        Filter::Mitchell(Mitchell::new(1.5, 0.0, 0.5))
    );
    assert_eq!(disk_scene(4, 4, 1.0, "").image.filter, Filter::default());
    for (extra, msg) in [
        (
            "filter_sigma = 1.0",
            "only applies to filter = \"gaussian\"",
        ),
        (
            "filter = \"tent\"\nfilter_b = 0.1",
            "only applies to filter = \"mitchell\"",
        ),
        (
            "filter = \"mitchell\"\nfilter_c = 1.5",
            "must be between 0 and 1",
        ),
        ("filter_radius = 0.0", "must be positive"),
        (
            "filter_radius = 100.0",
            "must be between 0.001 and 64 pixels",
        ),
        (
            "filter = \"gaussian\"\nfilter_sigma = 1e-9",
            "must be between 0.001 and 64",
        ),
        ("filter = \"lanczos\"", "unknown value"),
    ] {
        let text = format!(
            "[image]\nwidth = 4\nheight = 4\n{extra}\n[[objects]]\ntype = \"sphere\"\n\
             center = [0.0, 0.0, 0.0]\nradius = 1.0\n\
             material = {{ type = \"flat\", color = [1.0, 0.0, 0.0] }}\n"
        );
        let e = Scene::parse(&text, Syntax::Toml, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(msg), "{extra}: {e}");
    }
}

mod patterns {
    use proptest::prelude::*;
    use raggio::sampling::{grid, Pcg32, Sampler, SamplerKind};

    /// How many samples fall in each of `cols × rows` equal cells of the unit square.
    fn counts(out: &[[f64; 2]], cols: usize, rows: usize) -> Vec<usize> {
        let mut c = vec![0; cols * rows];
        for s in out {
            let (x, y) = ((s[0] * cols as f64) as usize, (s[1] * rows as f64) as usize);
            c[y * cols + x] += 1;
        }
        c
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Every sampler at every sample count: inside the unit square, one sample is the
        /// centre, and each pattern keeps its stratification (RTFGU §5.2).
        #[test]
        fn every_pattern_keeps_its_strata(n in 1usize..300, seed: u64, stream: u64) {
            let (cols, rows) = grid(n);
            for kind in SamplerKind::ALL {
                let mut out = vec![[f64::NAN; 2]; n];
                kind.pixel_samples(&mut Pcg32::new(seed, stream), &mut out);
                prop_assert!(out.iter().flatten().all(|v| (0.0..1.0).contains(v)), "{kind:?}");
                if n == 1 {
                    prop_assert_eq!(&out, &vec![[0.5, 0.5]]);
                    continue;
                }
                let one_each = |c: Vec<usize>| c.iter().all(|&k| k == 1);
                match kind {
                    SamplerKind::Jittered | SamplerKind::Regular => {
                        prop_assert!(one_each(counts(&out, cols, rows)), "{kind:?}");
                    }
                    SamplerKind::NRooks => {
                        prop_assert!(one_each(counts(&out, n, 1)), "columns");
                        prop_assert!(one_each(counts(&out, 1, n)), "rows");
                    }
                    SamplerKind::MultiJittered => {
                        prop_assert!(one_each(counts(&out, cols, rows)), "cells");
                        prop_assert!(one_each(counts(&out, n, 1)), "columns");
                        prop_assert!(one_each(counts(&out, 1, n)), "rows");
                    }
                    SamplerKind::Hammersley => {
                        // x = i/n exactly; y's first ⌊log₂ n⌋ bits are a permutation, so
                        // each of the 2^m rows with 2^m ≤ n holds ⌊n/2^m⌋ or one more.
                        for (i, s) in out.iter().enumerate() {
                            prop_assert_eq!(s[0], i as f64 / n as f64);
                        }
                        let m = usize::BITS - 1 - n.leading_zeros();
                        let rows_m = 1usize << m;
                        let c = counts(&out, 1, rows_m);
                        prop_assert!(c.iter().all(|&k| k == n / rows_m || k == n / rows_m + 1), "{c:?}");
                    }
                    SamplerKind::Random => {}
                }
            }
        }
    }
}

#[test]
fn example_scenes_load_and_render() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book");
    let mut p = Scene::load(&dir.join("sampling-patterns.toml")).unwrap();
    assert_eq!(p.image.sampler, SamplerKind::MultiJittered);
    assert_eq!((p.image.samples, p.image.filter), (16, Filter::default()));
    assert!(p.image.width <= 400 && p.image.height <= 300);
    // At a quarter of the resolution the rings are far below a pixel: grey, between the
    // exact white and black of the disk's inner rings and the background.
    p.set_resolution(Some(50), None).unwrap();
    p.set_samples(4).unwrap();
    let film = render_with(&p, 2, 32);
    let values: Vec<f32> = film.pixels().iter().map(|c| c[0]).collect();
    assert!(values.contains(&0.0));
    assert!(values.iter().any(|&v| v > 0.2 && v < 0.8));

    let mut f = Scene::load(&dir.join("sampling-filters.toml")).unwrap();
    assert_eq!(
        f.image.filter,
        Filter::Mitchell(Mitchell::new(2.0, 1.0 / 3.0, 1.0 / 3.0))
    );
    assert!(f.image.width <= 400 && f.image.height <= 300);
    f.set_samples(4).unwrap();
    let film = render_with(&f, 2, 32);
    // Deep inside the disk (centre x = −30 → column 18) the weighted mean of white is
    // white exactly; far from everything, black exactly.
    assert_eq!(film.pixels()[(24 * f.image.width + 18) as usize], [1.0; 3]);
    assert_eq!(film.pixels()[0], [0.0; 3]);
}
