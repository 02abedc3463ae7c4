//! Textures end to end: image files written by raggio's own film writers, loaded through
//! the scene format, looked up at texel centres through every mapping at points whose
//! `(u, v)` is worked out here from the mapping formulas; and a rendered checker plane
//! checked pixel by pixel against the cell parity computed independently.

use raggio::color::Color;
use raggio::film::{Film, ImageFormat};
use raggio::material::Material;
use raggio::math::Vec3;
use raggio::ray::Ray;
use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::{Scene, Source, Syntax};
use raggio::texture::{Evaluate, Texture};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// A temporary directory removed on drop.
struct TempDir(PathBuf);
impl TempDir {
    fn new(tag: &str) -> TempDir {
        let d = std::env::temp_dir().join(format!("raggio-tex-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }
}
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const W: u32 = 4;
const H: u32 = 2;

/// Texel (x, y), row 0 at the top: distinct values, exact in f32 and in 8 bits.
fn texel(x: u32, y: u32) -> [f32; 3] {
    [x as f32 * 0.25, y as f32 * 0.5, 1.0 - x as f32 * 0.125]
}

fn write_image(dir: &Path, name: &str) -> PathBuf {
    let mut film = Film::new(W, H).unwrap();
    for y in 0..H {
        for x in 0..W {
            film.pixels_mut()[(y * W + x) as usize] = texel(x, y);
        }
    }
    let path = dir.join(name);
    let format = ImageFormat::from_path(&path).unwrap();
    std::fs::write(&path, film.encode(format, &Default::default()).unwrap()).unwrap();
    path
}

fn load(dir: &Path, text: &str) -> Result<Scene, String> {
    let source = Source::new("t.toml", dir.to_path_buf());
    Scene::parse_source(text, Syntax::Toml, &source).map_err(|e| e.to_string())
}

/// A scene with one sphere at `center` (radius 1) whose matte colour is `tex`.
fn sphere_scene(center: [f64; 3], tex: &str) -> String {
    format!(
        "[image]\nwidth = 1\nheight = 1\n[[objects]]\ntype = \"sphere\"\ncenter = {center:?}\n\
         radius = 1.0\nmaterial = {{ type = \"matte\", color = {tex} }}\n"
    )
}

fn texture(scene: &Scene) -> &Texture {
    match &scene.world.materials[scene.world.objects()[0].material] {
        Material::Matte(m) => &m.color,
        Material::Flat(m) => &m.color,
        #[allow(unreachable_patterns)]
        _ => panic!("unexpected material"),
    }
}

/// The colour of the first object of `scene` where a ray from `p + n` along `−n` hits it.
/// Through the world's nearest-hit search, which computes (u, v) only for materials
/// that read them.
fn colour_at(scene: &Scene, p: Vec3, n: Vec3) -> Color {
    let ray = Ray::new(p + n * 0.5, -n);
    let hit = scene.world.nearest_hit(&ray, 10.0).expect("hit");
    texture(scene).eval(&hit.surface)
}

fn close(a: Color, b: [f32; 3], tol: f64) -> bool {
    (a.r - f64::from(b[0])).abs() <= tol
        && (a.g - f64::from(b[1])).abs() <= tol
        && (a.b - f64::from(b[2])).abs() <= tol
}

/// The point of the unit sphere about `c` with longitude/latitude coordinates `(u, v)`:
/// `u = ½ + atan2(x, z)/2π`, `v = 1 − θ/π` (docs/scene-format.md, "Mappings").
fn sphere_point(c: Vec3, u: f64, v: f64) -> (Vec3, Vec3) {
    let phi = (u - 0.5) * 2.0 * PI;
    let theta = (1.0 - v) * PI;
    let n = Vec3::new(
        phi.sin() * theta.sin(),
        theta.cos(),
        phi.cos() * theta.sin(),
    );
    (c + n, n)
}

/// Texel centres: column x at u = (x + ½)/W, row y at v = 1 − (y + ½)/H.
fn centres() -> impl Iterator<Item = (u32, u32, f64, f64)> {
    (0..H).flat_map(|y| {
        (0..W).map(move |x| {
            (
                x,
                y,
                (f64::from(x) + 0.5) / f64::from(W),
                1.0 - (f64::from(y) + 0.5) / f64::from(H),
            )
        })
    })
}

#[test]
fn exr_texels_through_uv_and_spherical_mappings_on_a_sphere() {
    let dir = TempDir::new("sph");
    write_image(&dir.0, "map.exr");
    let c = Vec3::new(3.0, -1.0, 2.0);
    let uv = load(
        &dir.0,
        &sphere_scene(c.to_array(), "{ type = \"image\", file = \"map.exr\" }"),
    )
    .unwrap();
    let sph = load(
        &dir.0,
        &sphere_scene(c.to_array(), "{ type = \"image\", file = \"map.exr\", mapping = \"spherical\", center = [3.0, -1.0, 2.0] }"),
    )
    .unwrap();
    for (x, y, u, v) in centres() {
        let (p, n) = sphere_point(c, u, v);
        for s in [&uv, &sph] {
            let got = colour_at(s, p, n);
            assert!(close(got, texel(x, y), 1e-9), "texel ({x}, {y}): {got:?}");
        }
    }
    // The poles take the top and bottom rows (v clamps): at the north pole u is ½, half
    // way between columns 1 and 2 of row 0.
    let north = colour_at(&uv, c + Vec3::Y, Vec3::Y);
    let mid = |a: [f32; 3], b: [f32; 3]| {
        [
            (a[0] + b[0]) / 2.0,
            (a[1] + b[1]) / 2.0,
            (a[2] + b[2]) / 2.0,
        ]
    };
    assert!(
        close(north, mid(texel(1, 0), texel(2, 0)), 1e-9),
        "{north:?}"
    );
    let south = colour_at(&uv, c - Vec3::Y, -Vec3::Y);
    assert!(
        close(south, mid(texel(1, 1), texel(2, 1)), 1e-9),
        "{south:?}"
    );
    // The equator facing +z is u = ½, v = ½: the mean of the four middle texels.
    let front = colour_at(&uv, c + Vec3::Z, Vec3::Z);
    let m = mid(mid(texel(1, 0), texel(2, 0)), mid(texel(1, 1), texel(2, 1)));
    assert!(close(front, m, 1e-9), "{front:?}");
}

#[test]
fn cylindrical_mapping_and_its_seam() {
    let dir = TempDir::new("cyl");
    write_image(&dir.0, "map.exr");
    // Texture space: centred at (1, 0, 0), y halved (scale 0.5), so on the sphere of
    // radius 1 about (1, 0, 0) the height y maps to v = (2y + 1)/2; u is the longitude
    // about the vertical axis, whatever the radius.
    let s = load(
        &dir.0,
        &sphere_scene([1.0, 0.0, 0.0], "{ type = \"image\", file = \"map.exr\", mapping = \"cylindrical\", center = [1.0, 0.0, 0.0], scale = [1.0, 0.5, 1.0] }"),
    )
    .unwrap();
    let c = Vec3::new(1.0, 0.0, 0.0);
    for (x, y, u, v) in centres() {
        let hy = (2.0 * v - 1.0) / 2.0;
        let phi = (u - 0.5) * 2.0 * PI;
        let r = (1.0 - hy * hy).sqrt();
        let n = Vec3::new(phi.sin() * r, hy, phi.cos() * r);
        let got = colour_at(&s, c + n, n);
        assert!(close(got, texel(x, y), 1e-9), "({x}, {y}) {got:?}");
    }
    // Either side of the seam on −z (u → 1 and u → 0): the same colour, the mean of
    // columns 3 and 0 (the lookup wraps in u).
    let n = |x: f64| Vec3::new(x, 0.0, -1.0).normalize();
    let east = colour_at(&s, c + n(1e-9), n(1e-9));
    let west = colour_at(&s, c + n(-1e-9), n(-1e-9));
    for (a, b) in [(east.r, west.r), (east.g, west.g), (east.b, west.b)] {
        assert!((a - b).abs() < 1e-6, "{east:?} {west:?}");
    }
    // v = ½ on the equator: between rows 0 and 1, halfway.
    let want = [0, 1, 2]
        .map(|i| (texel(3, 0)[i] + texel(0, 0)[i] + texel(3, 1)[i] + texel(0, 1)[i]) / 4.0);
    assert!(close(east, want, 1e-6), "{east:?} {want:?}");
}

#[test]
fn png_texels_through_the_planar_mapping() {
    let dir = TempDir::new("png");
    write_image(&dir.0, "map.png");
    let text = "[image]\nwidth = 1\nheight = 1\n[[objects]]\ntype = \"plane\"\npoint = [0.0, 0.5, 0.0]\n\
                normal = [0.0, 1.0, 0.0]\nmaterial = { type = \"flat\", color = { type = \"image\", \
                file = \"map.png\", mapping = \"planar\", scale = [3.0, 1.0, 3.0] } }\n";
    let s = load(&dir.0, text).unwrap();
    for (x, y, u, v) in centres() {
        // u = (x/3 + 1)/2, v = (1 − z/3)/2, and the pattern repeats every 6 units.
        for k in [-1.0, 0.0, 2.0] {
            let p = Vec3::new(
                3.0 * (2.0 * u - 1.0) + 6.0 * k,
                0.5,
                3.0 * (1.0 - 2.0 * v) - 6.0 * k,
            );
            let got = colour_at(&s, p, Vec3::Y);
            // 8-bit sRGB quantisation: within one step of 255 in the encoding.
            assert!(close(got, texel(x, y), 0.01), "({x}, {y}) k = {k}: {got:?}");
        }
    }
}

#[test]
fn constant_colours_keep_the_fast_path_and_textures_do_not() {
    let dir = TempDir::new("const");
    let flat = |c: &str| {
        format!("[image]\nwidth = 1\nheight = 1\n[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = {{ type = \"flat\", color = {c} }}\n")
    };
    let s = load(&dir.0, &flat("[0.5, 0.25, 1.0]")).unwrap();
    assert_eq!(
        s.world.materials[0].unlit(),
        Some(Color::new(0.5, 0.25, 1.0))
    );
    let s = load(
        &dir.0,
        &flat("{ type = \"constant\", color = [0.5, 0.25, 1.0] }"),
    )
    .unwrap();
    assert_eq!(
        s.world.materials[0].unlit(),
        Some(Color::new(0.5, 0.25, 1.0))
    );
    let s = load(&dir.0, &flat("{ type = \"checker3d\" }")).unwrap();
    assert_eq!(s.world.materials[0].unlit(), None);
    // `checker` is another name for `checker3d`.
    let s = load(&dir.0, &flat("{ type = \"checker\", size = 2.0 }")).unwrap();
    assert!(matches!(texture(&s), Texture::Checker3d(c) if c.size == 2.0));
}

#[test]
fn bad_texture_tables_are_reported_at_their_keys() {
    let dir = TempDir::new("bad");
    let cases = [
        (
            "{ type = \"checker3d\", size = -1 }",
            "color.size`: must be positive",
        ),
        (
            "{ type = \"image\", file = \"nope.png\" }",
            "color.file`: cannot read",
        ),
        (
            "{ type = \"image\" }",
            "missing key: this table needs `file`",
        ),
        (
            "{ type = \"image\", file = \"x.png\", mapping = \"spherica\" }",
            "did you mean \"spherical\"",
        ),
        ("{ type = \"chequer3d\" }", "did you mean \"checker3d\""),
        (
            "{ type = \"fbm\", octaves = 0 }",
            "must be between 1 and 16",
        ),
        ("{ type = \"noise\", octaves = 2 }", "unknown key"),
        (
            "{ type = \"marble\", scale = [1, 0, 1] }",
            "every component must be positive",
        ),
        ("\"red\"", "expected a colour [r, g, b] or a texture table"),
    ];
    for (tex, want) in cases {
        let e = load(&dir.0, &sphere_scene([0.0; 3], tex)).unwrap_err();
        assert!(e.contains(want), "{tex}: {e}");
    }
}

#[test]
fn rendered_checker_matches_the_cell_parity_of_every_pixel_centre() {
    // A flat 3D checker of cell 7 on the plane z = 0 seen by the default camera: pixel
    // centre x = c − w/2 + ½ (pixel size 1), y likewise from the bottom, and z = 0 lies
    // on a cell boundary, which must take the cell k = 0 everywhere.
    let (w, h) = (40u32, 30u32);
    let text = format!(
        "[image]\nwidth = {w}\nheight = {h}\n[[objects]]\ntype = \"plane\"\npoint = [0, 0, 0]\n\
         normal = [0, 0, 1]\nmaterial = {{ type = \"flat\", color = {{ type = \"checker3d\", size = 7.0, \
         color1 = [1, 0, 0], color2 = [0, 0, 1] }} }}\n"
    );
    let dir = TempDir::new("render");
    let s = load(&dir.0, &text).unwrap();
    let film = render(&s, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film;
    let mut seen = [0usize; 2];
    for row in 0..h {
        for col in 0..w {
            // In half-pixel units the centre is X = 2c − w + 1, an exact integer; the cell
            // index is ⌊X / 14⌋.
            let x2 = 2 * i64::from(col) - i64::from(w) + 1;
            let y2 = 2 * i64::from(h - 1 - row) - i64::from(h) + 1;
            let parity = (x2.div_euclid(14) + y2.div_euclid(14)).rem_euclid(2) as usize;
            seen[parity] += 1;
            let want = if parity == 0 {
                [1.0, 0.0, 0.0]
            } else {
                [0.0, 0.0, 1.0]
            };
            assert_eq!(
                film.pixels()[(row * w + col) as usize],
                want,
                "pixel ({col}, {row})"
            );
        }
    }
    assert!(seen[0] > 100 && seen[1] > 100);
}

#[test]
fn the_example_scenes_load_with_their_image_relative_to_the_scene() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book");
    for name in [
        "textures-checker.toml",
        "textures-image.toml",
        "textures-marble-wood.toml",
    ] {
        let s = Scene::load(&dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            s.world.materials.iter().all(|m| m.unlit().is_none()),
            "{name}"
        );
    }
}

mod properties {
    use proptest::prelude::*;
    use raggio::color::Color;
    use raggio::math::Vec3;
    use raggio::texture::{Checker3d, LatticeNoise, TextureSpace};

    fn coord() -> impl Strategy<Value = f64> {
        -1.0e3..1.0e3f64
    }

    proptest! {
        /// Both noises are bounded and Lipschitz: |∂n/∂x| ≤ 8.5 (the fade weights'
        /// derivatives sum to ≤ 3.75 over corner terms ≤ 2, plus the gradients ≤ 1).
        #[test]
        fn noise_is_bounded_and_lipschitz(
            x in coord(), y in coord(), z in coord(),
            dx in -1e-3..1e-3f64, dy in -1e-3..1e-3f64, dz in -1e-3..1e-3f64,
        ) {
            let p = Vec3::new(x, y, z);
            let d = Vec3::new(dx, dy, dz);
            for n in [LatticeNoise::Perlin, LatticeNoise::Value] {
                let (a, b) = (n.eval(p), n.eval(p + d));
                prop_assert!(a.abs() <= n.bound());
                prop_assert!((a - b).abs() <= 8.5 * (dx.abs() + dy.abs() + dz.abs()) + 1e-9);
            }
        }

        /// One cell along any axis flips the 3D checker's colour; two cells keep it.
        #[test]
        fn checker_flips_every_cell(
            x in coord(), y in coord(), z in coord(), axis in 0usize..3, size in 0.1..10.0f64,
        ) {
            let c = Checker3d {
                size,
                color1: Color::WHITE,
                color2: Color::BLACK,
                space: TextureSpace::default(),
            };
            // Keep clear of cell boundaries, where rounding decides.
            let f = |v: f64| { let t = v / size; t - t.floor() };
            prop_assume!([x, y, z].iter().all(|&v| f(v) > 1e-3 && f(v) < 1.0 - 1e-3));
            let p = Vec3::new(x, y, z);
            let mut step = [0.0; 3];
            step[axis] = size;
            let s = Vec3::from(step);
            prop_assert_ne!(c.at(p), c.at(p + s));
            prop_assert_eq!(c.at(p), c.at(p + s * 2.0));
            prop_assert_ne!(c.at(p), c.at(p - s));
        }
    }
}
