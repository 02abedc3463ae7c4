//! The seed's scenes, pixel-exact against references computed from the formulas alone
//! (seed §4–5): every pixel's colour is decided here with exact integer arithmetic on
//! the pixel centres, not by rendering twice.

use raggio::film::{Film, ImageFormat};
use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::Scene;
use std::path::PathBuf;

fn scene(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/seed")
        .join(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn render_with(scene: &Scene, threads: usize) -> Film {
    let opts = RenderOptions {
        threads,
        ..RenderOptions::default()
    };
    render(scene, &opts, &|_| Flow::Continue).unwrap().film
}

const RED: [f32; 3] = [1.0, 0.0, 0.0];
const YELLOW: [f32; 3] = [1.0, 1.0, 0.0];
const GREEN: [f32; 3] = [0.0, 0.3, 0.0];
const BLACK: [f32; 3] = [0.0, 0.0, 0.0];

/// Twice the seed's pixel centre, `2 (c − hres/2 + 0.5) = 2c − hres + 1`, an exact integer
/// in units of half a pixel; row 0 of the image is the seed's row `vres − 1`.
fn centre2(col: u32, row: u32, w: u32, h: u32) -> (i128, i128) {
    let r = h - 1 - row;
    (
        2 * i128::from(col) - i128::from(w) + 1,
        2 * i128::from(r) - i128::from(h) + 1,
    )
}

#[test]
fn single_sphere_is_pixel_exact() {
    let s = scene("single-sphere.toml");
    let film = render_with(&s, 2);
    assert_eq!((film.width(), film.height()), (200, 200));
    let mut hits = 0;
    for row in 0..200 {
        for col in 0..200 {
            // Orthographic rays along −z hit the sphere where x² + y² ≤ r²; in half-pixel
            // units (X = 2x): X² + Y² ≤ (2r)².
            let (x2, y2) = centre2(col, row, 200, 200);
            let want = if x2 * x2 + y2 * y2 <= 170 * 170 {
                RED
            } else {
                BLACK
            };
            hits += usize::from(want == RED);
            assert_eq!(
                film.pixels()[(row * 200 + col) as usize],
                want,
                "pixel ({col}, {row})"
            );
        }
    }
    // The silhouette's area is π r² ≈ 22698 pixels.
    assert!(
        (hits as f64 - std::f64::consts::PI * 85.0 * 85.0).abs() < 200.0,
        "{hits}"
    );
}

/// The multiple-objects scene in exact arithmetic: with every length multiplied by
/// `d` (so pixel centres are integers), a ray at (x, y) along −z from z = 100 meets
/// sphere i at t = 100 − √Aᵢ with Aᵢ = rᵢ² − x² − (y − cyᵢ)² (when Aᵢ ≥ 0), and the
/// plane y + z = 0 at t = 100 + y. Comparing ts is comparing these integers.
/// Returns the expected colour, and panics on an exact tie (the reference would be
/// ambiguous there).
fn multiple_objects_reference(x: i128, y: i128, d: i128) -> [f32; 3] {
    let a_red = (80 * d).pow(2) - x * x - (y + 25 * d).pow(2);
    let a_yellow = (60 * d).pow(2) - x * x - (y - 30 * d).pow(2);
    // The plane is hit by every ray with t = 100 + y > 0 (y > −100 on these windows).
    assert!(y > -100 * d);
    let sphere_beats_plane = |a: i128| {
        assert_ne!(a, y * y, "tie with the plane at ({x}, {y})/{d}");
        // 100 − √a < 100 + y  ⇔  √a > −y.
        a >= 0 && (y > 0 || a > y * y)
    };
    let red = sphere_beats_plane(a_red);
    let yellow = sphere_beats_plane(a_yellow);
    match (red, yellow) {
        (false, false) => GREEN,
        (true, false) => RED,
        (false, true) => YELLOW,
        (true, true) => {
            assert_ne!(a_red, a_yellow, "tie between the spheres");
            if a_red > a_yellow {
                RED
            } else {
                YELLOW
            }
        }
    }
}

#[test]
fn multiple_objects_is_pixel_exact() {
    let s = scene("multiple-objects.toml");
    let film = render_with(&s, 2);
    let mut counts = [0usize; 3];
    for row in 0..200 {
        for col in 0..200 {
            let (x2, y2) = centre2(col, row, 200, 200);
            let want = multiple_objects_reference(x2, y2, 2);
            counts[[RED, YELLOW, GREEN]
                .iter()
                .position(|&c| c == want)
                .unwrap()] += 1;
            assert_eq!(
                film.pixels()[(row * 200 + col) as usize],
                want,
                "pixel ({col}, {row})"
            );
        }
    }
    // All three objects are visible.
    assert!(counts.iter().all(|&c| c > 1000), "{counts:?}");
}

#[test]
fn resolution_series_is_pixel_exact_over_one_window() {
    let base = scene("resolution.toml");
    assert_eq!(base.view_plane().window_width(), 300.0);
    for (w, h) in [(6, 4), (12, 8), (24, 16), (60, 40), (120, 80), (150, 100)] {
        let mut s = base.clone();
        s.set_resolution(Some(w), Some(h)).unwrap();
        assert_eq!(s.image.pixel_size, 300.0 / f64::from(w));
        let film = render_with(&s, 1);
        for row in 0..h {
            for col in 0..w {
                // x = s (2c − w + 1)/2 with s = 300/w: scale by d = 2w.
                let (x2, y2) = centre2(col, row, w, h);
                let want = multiple_objects_reference(300 * x2, 300 * y2, 2 * i128::from(w));
                assert_eq!(
                    film.pixels()[(row * w + col) as usize],
                    want,
                    "{w}×{h} pixel ({col}, {row})"
                );
            }
        }
    }
}

#[test]
fn seed_png_has_the_expected_8_bit_colours() {
    let s = scene("multiple-objects.toml");
    let film = render_with(&s, 1);
    let png = film.encode(ImageFormat::Png, &s.encoding).unwrap();
    let img = image::load_from_memory(&png).unwrap().to_rgb8();
    // The sRGB curve, written out independently: 0.3 → 1.055·0.3^(1/2.4) − 0.055.
    let g = ((1.055 * 0.3f64.powf(1.0 / 2.4) - 0.055) * 255.0).round() as u8;
    assert_eq!(g, 149);
    for (p, q) in img.pixels().zip(film.pixels()) {
        let want = match *q {
            RED => [255, 0, 0],
            YELLOW => [255, 255, 0],
            GREEN => [0, g, 0],
            other => panic!("unexpected colour {other:?}"),
        };
        assert_eq!(p.0, want);
    }
}

#[test]
fn thread_count_and_tile_size_do_not_change_a_bit() {
    let mut s = scene("multiple-objects-lit.toml");
    s.set_resolution(Some(97), Some(61)).unwrap();
    let one = render(
        &s,
        &RenderOptions {
            threads: 1,
            ..Default::default()
        },
        &|_| Flow::Continue,
    )
    .unwrap();
    for (threads, tile_size) in [(2, 32), (3, 7), (2, 1000)] {
        let other = render(
            &s,
            &RenderOptions {
                threads,
                tile_size,
                seed: 0,
            },
            &|_| Flow::Continue,
        )
        .unwrap();
        assert_eq!(one.film, other.film, "threads {threads}, tile {tile_size}");
        assert_eq!(one.stats, other.stats);
    }
    let reseeded = render(
        &s,
        &RenderOptions {
            seed: 1,
            ..Default::default()
        },
        &|_| Flow::Continue,
    )
    .unwrap();
    assert_ne!(one.film, reseeded.film, "the seed must change the jitter");
}

#[test]
fn cancelling_stops_the_render() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let s = scene("multiple-objects.toml");
    let calls = AtomicUsize::new(0);
    let opts = RenderOptions {
        threads: 1,
        tile_size: 8,
        seed: 0,
    };
    let r = render(&s, &opts, &|p| {
        assert_eq!(p.tiles_total, 625);
        calls.fetch_add(1, Ordering::Relaxed);
        if p.tiles_done >= 3 {
            Flow::Cancel
        } else {
            Flow::Continue
        }
    });
    assert!(matches!(r, Err(raggio::render::RenderError::Cancelled)));
    // One thread: the tile that asked to stop is the last one rendered.
    assert_eq!(calls.load(Ordering::Relaxed), 3);
}
