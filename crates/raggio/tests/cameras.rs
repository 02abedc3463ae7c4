//! Cameras end to end: scenes with each camera type load from the scene format and
//! render what the projection formulas, evaluated independently here, predict; the
//! stereo film's layout; and random-input invariants of the ray generators (proptest).

use proptest::prelude::*;
use raggio::camera::{
    AnyCamera, Camera, CameraSample, Frame, Pinhole, Projection, ThinLens, ViewPlane,
};
use raggio::math::Vec3;
use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::{Scene, Syntax};
use std::path::PathBuf;

const RED: [f32; 3] = [1.0, 0.0, 0.0];
const BACKGROUND: [f32; 3] = [0.0, 0.0, 1.0];

/// A flat red sphere of radius `r` at the origin on a blue background, seen by `camera`.
fn scene(image: &str, camera: &str, r: f64) -> Scene {
    let text = format!(
        "background = [0.0, 0.0, 1.0]\n[image]\n{image}\n[camera]\n{camera}\n\
         [[objects]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = {r}\n\
         material = {{ type = \"flat\", color = [1.0, 0.0, 0.0] }}\n"
    );
    Scene::parse(&text, Syntax::Toml, "test.toml").unwrap()
}

fn film(scene: &Scene, threads: usize) -> raggio::film::Film {
    let options = RenderOptions {
        threads,
        ..RenderOptions::default()
    };
    render(scene, &options, &|_| Flow::Continue).unwrap().film
}

fn pixel(f: &raggio::film::Film, x: u32, y: u32) -> [f32; 3] {
    f.pixels()[(y * f.width() + x) as usize]
}

/// The angle between two vectors, in radians.
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let la = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let lb = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    (dot / (la * lb)).clamp(-1.0, 1.0).acos()
}

#[test]
fn pinhole_sees_the_sphere_within_its_angular_radius() {
    // Eye on +z at distance 10 looking at the sphere: a pixel is red exactly when its
    // centre's direction is within asin(r/10) of the axis. With fov 90° over 40 pixels
    // the view plane is at d = 20 · s / tan 45° = 20 (s = 1).
    let r = 3.0;
    let s = scene(
        "width = 40\nheight = 30",
        "type = \"pinhole\"\neye = [0.0, 0.0, 10.0]\nfov = 90.0",
        r,
    );
    let f = film(&s, 1);
    let limit = (r / 10.0f64).asin();
    let mut reds = 0;
    for row in 0..30u32 {
        for col in 0..40u32 {
            let x = f64::from(col) - 20.0 + 0.5;
            let y = 15.0 - f64::from(row) - 0.5;
            let a = angle([x, y, -20.0], [0.0, 0.0, -1.0]);
            if (a - limit).abs() < 1e-3 {
                continue;
            }
            let want = if a < limit { RED } else { BACKGROUND };
            assert_eq!(pixel(&f, col, row), want, "pixel ({col}, {row})");
            reds += usize::from(a < limit);
        }
    }
    assert!(
        reds > 100,
        "the sphere should cover a good part of the image"
    );
}

#[test]
fn fov_and_distance_give_the_same_image() {
    // fov 90° over a 40-unit window is the view plane at distance 20.
    let a = scene(
        "width = 40\nheight = 30",
        "type = \"pinhole\"\neye = [0.0, 0.0, 10.0]\nfov = 90.0",
        3.0,
    );
    let b = scene(
        "width = 40\nheight = 30",
        "type = \"pinhole\"\neye = [0.0, 0.0, 10.0]\ndistance = 20.0",
        3.0,
    );
    assert_eq!(film(&a, 1).pixels(), film(&b, 1).pixels());
}

#[test]
fn fisheye_corners_are_background_and_the_circle_follows_psi() {
    // ψ_max = 180°: a pixel at normalised radius ρ sees the direction ρ · 90° off the
    // axis, so it is red when ρ · 90° < asin(r/10), background outside ρ = 1.
    let r = 5.0;
    let s = scene(
        "width = 32\nheight = 32\npixel_size = 0.5",
        "type = \"fisheye\"\neye = [0.0, 0.0, 10.0]\npsi_max = 180.0",
        r,
    );
    let f = film(&s, 1);
    let limit = (r / 10.0f64).asin().to_degrees();
    for row in 0..32u32 {
        for col in 0..32u32 {
            let x = (f64::from(col) - 16.0 + 0.5) / 16.0;
            let y = (16.0 - f64::from(row) - 0.5) / 16.0;
            let rho = (x * x + y * y).sqrt();
            if (rho * 90.0 - limit).abs() < 1e-3 {
                continue;
            }
            let want = if rho * 90.0 < limit { RED } else { BACKGROUND };
            assert_eq!(pixel(&f, col, row), want, "pixel ({col}, {row})");
        }
    }
    // The corners lie outside the image circle.
    assert_eq!(pixel(&f, 0, 0), BACKGROUND);
}

#[test]
fn spherical_panorama_sees_the_sphere_behind_the_viewer_too() {
    // λ_max = 360°, ψ_max = 180° (the defaults): the camera at z = −10 looks along −z,
    // away from the sphere, which it sees at λ = ±180° (the image's left and right
    // edges) and ψ = 0 (the boundary between rows 17 and 18), with angular radius
    // asin(2/10) ≈ 11.5°. A pixel spans 5° both ways.
    let s = scene(
        "width = 72\nheight = 36",
        "type = \"spherical\"\neye = [0.0, 0.0, -10.0]\nlook_at = [0.0, 0.0, -20.0]",
        2.0,
    );
    let f = film(&s, 1);
    assert_eq!(pixel(&f, 0, 17), RED);
    assert_eq!(pixel(&f, 71, 18), RED);
    assert_eq!(pixel(&f, 36, 18), BACKGROUND);
    // Row 14's centre is at ψ = 17.5°, outside the sphere; row 16's at 7.5°, inside.
    assert_eq!(pixel(&f, 0, 14), BACKGROUND);
    assert_eq!(pixel(&f, 0, 16), RED);
}

fn stereo(viewing: &str, gap: u32) -> Scene {
    scene(
        "width = 24\nheight = 16",
        &format!(
            "type = \"stereo\"\nviewing = \"{viewing}\"\npixel_gap = {gap}\nstereo_angle = 10.0\n\
             [camera.base]\ntype = \"pinhole\"\neye = [0.0, 0.0, 10.0]\nfov = 60.0"
        ),
        2.0,
    )
}

#[test]
fn stereo_film_layout() {
    let par = stereo("parallel", 6);
    assert_eq!(par.film_size(), (54, 16));
    let fp = film(&par, 1);
    assert_eq!((fp.width(), fp.height()), (54, 16));
    for row in 0..16 {
        for col in 24..30 {
            assert_eq!(pixel(&fp, col, row), BACKGROUND, "gap pixel ({col}, {row})");
        }
    }
    // The scene is symmetric under x → −x and the eyes sit at ∓x₀ u with mirrored
    // window shifts, so the right eye's image is the left eye's mirrored, bit for bit.
    for row in 0..16 {
        for col in 0..24 {
            assert_eq!(pixel(&fp, col, row), pixel(&fp, 30 + 23 - col, row));
        }
    }
    // look_at (the sphere's centre) has no parallax: it is at each half's centre.
    for (x, y) in [(11, 7), (12, 8), (41, 7), (42, 8)] {
        assert_eq!(pixel(&fp, x, y), RED);
    }
    // Transverse viewing swaps the halves.
    let ft = film(&stereo("transverse", 6), 1);
    for row in 0..16 {
        for col in 0..24 {
            assert_eq!(pixel(&fp, col, row), pixel(&ft, 30 + col, row));
            assert_eq!(pixel(&fp, 30 + col, row), pixel(&ft, col, row));
        }
    }
}

#[test]
fn a_stereo_thin_lens_film_does_not_depend_on_the_thread_count() {
    // The per-pixel random streams are indexed over the whole (widened) film.
    let s = scene(
        "width = 20\nheight = 10\nsamples = 4",
        "type = \"stereo\"\nstereo_angle = 4.0\npixel_gap = 3\n[camera.base]\n\
         type = \"thin_lens\"\neye = [0.0, 0.0, 10.0]\nfov = 50.0\nlens_radius = 0.5\n\
         focal_distance = 6.0",
        2.0,
    );
    let one = film(&s, 1);
    let mut opts = RenderOptions {
        threads: 2,
        tile_size: 3,
        ..RenderOptions::default()
    };
    let two = render(&s, &opts, &|_| Flow::Continue).unwrap().film;
    assert_eq!(one.pixels(), two.pixels());
    // The lens samples do come from the seeded streams: another seed, another blur.
    opts.seed = 1;
    let other = render(&s, &opts, &|_| Flow::Continue).unwrap().film;
    assert_ne!(one.pixels(), other.pixels());
}

#[test]
fn example_scenes_load_with_their_cameras() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book");
    let kinds = [
        ("cameras-pinhole.toml", "pinhole"),
        ("cameras-thin-lens.toml", "thin_lens"),
        ("cameras-fisheye.toml", "fisheye"),
        ("cameras-spherical.toml", "spherical"),
        ("cameras-stereo.toml", "stereo"),
    ];
    for (file, kind) in kinds {
        let s = Scene::load(&dir.join(file)).unwrap();
        let got = match s.camera {
            AnyCamera::Orthographic(_) => "orthographic",
            AnyCamera::Pinhole(_) => "pinhole",
            AnyCamera::ThinLens(_) => "thin_lens",
            AnyCamera::Fisheye(_) => "fisheye",
            AnyCamera::Spherical(_) => "spherical",
            AnyCamera::Stereo(_) => "stereo",
        };
        assert_eq!(got, kind, "{file}");
        let (w, h) = s.film_size();
        assert!(w <= 400 && h <= 300, "{file}: {w}×{h}");
    }
}

#[test]
fn example_scenes_render_small_and_show_their_spheres() {
    // At a tenth of the resolution, one sample: each view must see more than the sky
    // and the ground, i.e. at least one strongly coloured (sphere) pixel.
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book");
    for file in [
        "cameras-pinhole.toml",
        "cameras-thin-lens.toml",
        "cameras-fisheye.toml",
        "cameras-spherical.toml",
        "cameras-stereo.toml",
    ] {
        let mut s = Scene::load(&dir.join(file)).unwrap();
        let w = s.image.width / 10;
        s.set_resolution(Some(w), None).unwrap();
        s.set_samples(1).unwrap();
        let f = film(&s, 1);
        assert_eq!((f.width(), f.height()), s.film_size());
        let coloured = f
            .pixels()
            .iter()
            .filter(|p| {
                let max = p[0].max(p[1]).max(p[2]);
                let min = p[0].min(p[1]).min(p[2]);
                max > 0.2 && max - min > 0.5 * max
            })
            .count();
        assert!(coloured > 0, "{file}: no sphere in sight");
    }
}

fn vec3(range: f64) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

proptest! {
    /// Every lens sample of a pixel meets the others on the focal plane, wherever the
    /// camera stands and however the lens is set.
    #[test]
    fn thin_lens_rays_converge_on_the_focal_plane(
        eye in vec3(100.0),
        look in vec3(100.0),
        d in 0.1..100.0f64,
        zoom in 0.1..10.0f64,
        radius in 0.0..5.0f64,
        focal in 0.1..200.0f64,
        col in 0u32..16,
        row in 0u32..12,
        offset in (0.0..1.0f64, 0.0..1.0f64),
        a in (0.0..1.0f64, 0.0..1.0f64),
        b in (0.0..1.0f64, 0.0..1.0f64),
    ) {
        let Some(frame) = Frame::new(eye, look, Vec3::Y) else {
            return Ok(());
        };
        prop_assume!((eye - look).length() > 1e-3);
        let pin = Pinhole::new(frame, Projection::Distance { d, zoom });
        let cam = ThinLens::new(pin, radius, focal).unwrap();
        let vp = ViewPlane { width: 16, height: 12, pixel_size: 0.7 };
        let axis = -frame.w;
        let mut points = Vec::new();
        for lens in [[a.0, a.1], [b.0, b.1]] {
            let s = CameraSample { col, row, offset: [offset.0, offset.1], lens };
            let ray = cam.generate_ray(&vp, &s).unwrap();
            prop_assert!((ray.direction.length() - 1.0).abs() < 1e-12);
            let along = ray.direction.dot(axis);
            prop_assert!(along > 0.0);
            let t = (focal - (ray.origin - eye).dot(axis)) / along;
            points.push(ray.at(t));
        }
        let scale = 1.0 + (points[0] - eye).length();
        prop_assert!((points[0] - points[1]).length() < 1e-9 * scale);
    }
}

/// `set_resolution` checks the film, not only the view plane: a stereo pair at the
/// largest view plane allowed is twice too wide, and the scene stays as it was.
#[test]
fn set_resolution_refuses_a_film_beyond_the_limit_and_changes_nothing() {
    let mut s = stereo("parallel", 6);
    let before = (
        s.image.width,
        s.image.height,
        s.image.pixel_size,
        s.film_size(),
    );
    let e = s
        .set_resolution(Some(16384), Some(16384))
        .expect_err("a 16384-wide pair is too large");
    assert!(
        e.contains("too large") && e.contains("the film would be 32774×16384"),
        "{e}"
    );
    let after = (
        s.image.width,
        s.image.height,
        s.image.pixel_size,
        s.film_size(),
    );
    assert_eq!(after, before);
    // Within the limit it applies, film and all.
    s.set_resolution(Some(100), Some(50)).unwrap();
    assert_eq!(s.film_size(), (206, 50));
}
