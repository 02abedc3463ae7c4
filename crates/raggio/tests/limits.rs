//! Hostile files (issue 12, families 1 and 2): sizes claimed by headers are checked
//! against the texel and triangle budgets before anything is allocated, and files that
//! are not regular files are refused without blocking. Every hostile file is made here,
//! in a temporary directory.

use raggio::film::{Film, ImageFormat};
use raggio::scene::{Limits, Scene};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn film_bytes(w: u32, h: u32, format: ImageFormat) -> Vec<u8> {
    let film = Film::new(w, h).unwrap();
    film.encode(format, &Default::default()).unwrap()
}

/// A valid 4×4 EXR of one 4×4 tile whose header then claims 65536 × 65536 pixels in one
/// 65536 × 65536 tile: one chunk, as the offset table says, so the file passes the exr
/// crate's checks and only the size tells it is hostile (the old loader then asked for
/// 51 GB and aborted).
fn huge_exr() -> Vec<u8> {
    use exr::prelude::*;
    let channels = SpecificChannels::rgb(|_: Vec2<usize>| (0.0f32, 0.0f32, 0.0f32));
    let encoding = Encoding {
        compression: Compression::Uncompressed,
        blocks: Blocks::Tiles(Vec2(4, 4)),
        line_order: LineOrder::Increasing,
    };
    let image = Image::from_encoded_channels((4, 4), encoding, channels);
    let mut out = std::io::Cursor::new(Vec::new());
    image.write().to_buffered(&mut out).unwrap();
    let mut d = out.into_inner();
    let mut patch = |name: &[u8], values: &[i32]| {
        let at = d.windows(name.len()).position(|w| w == name).unwrap() + name.len() + 4;
        for (i, v) in values.iter().enumerate() {
            d[at + 4 * i..at + 4 * i + 4].copy_from_slice(&v.to_le_bytes());
        }
    };
    patch(b"dataWindow\0box2i\0", &[0, 0, 65535, 65535]);
    patch(b"displayWindow\0box2i\0", &[0, 0, 65535, 65535]);
    patch(b"tiles\0tiledesc\0", &[65536, 65536]);
    d
}

/// The CRC-32 of PNG chunks (ISO 3309, as the PNG specification's sample code).
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 == 1 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A valid 4×4 PNG whose IHDR then claims `w × h` pixels (with its CRC fixed).
fn png_claiming(w: u32, h: u32) -> Vec<u8> {
    let mut p = film_bytes(4, 4, ImageFormat::Png);
    assert_eq!(&p[12..16], b"IHDR");
    p[16..20].copy_from_slice(&w.to_be_bytes());
    p[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&p[12..29]);
    p[29..33].copy_from_slice(&crc.to_be_bytes());
    p
}

const SPHERE: &str = "[[objects]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\n";

fn textured(file: &str) -> String {
    format!(
        "[image]\nwidth = 4\nheight = 4\n{SPHERE}material = {{ type = \"matte\", color = {{ type = \"image\", file = \"{file}\" }} }}\n"
    )
}

fn environment(file: &str) -> String {
    format!(
        "[image]\nwidth = 4\nheight = 4\n[[lights]]\ntype = \"environment\"\nimage = \"{file}\"\n{SPHERE}material = {{ type = \"matte\" }}\n"
    )
}

fn mesh(source: &str) -> String {
    format!(
        "[image]\nwidth = 4\nheight = 4\n[[objects]]\ntype = \"mesh\"\n{source}\nmaterial = {{ type = \"flat\", color = [1.0, 1.0, 1.0] }}\n"
    )
}

/// Loads the scene `text` written as `name` in `dir`, within `limits`.
fn load(dir: &Path, name: &str, text: &str, limits: &Limits) -> Result<Scene, String> {
    let p = write(dir, name, text);
    Scene::load_with(&p, limits).map_err(|e| e.to_string())
}

fn load_err(dir: &Path, name: &str, text: &str, limits: &Limits) -> String {
    match load(dir, name, text, limits) {
        Ok(_) => panic!("{name} was accepted"),
        Err(e) => e,
    }
}

#[test]
fn an_exr_claiming_65536_squared_is_refused_before_decoding() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "huge.exr", huge_exr());
    let d = Limits::default();
    for (name, text, key) in [
        ("env.toml", environment("huge.exr"), "`lights[0].image`"),
        (
            "tex.toml",
            textured("huge.exr"),
            "`objects[0].material.color.file`",
        ),
    ] {
        let e = load_err(dir.path(), name, &text, &d);
        assert!(e.contains(key), "{e}");
        assert!(e.contains("65536×65536 = 4294967296 texels"), "{e}");
        assert!(e.contains("over the texel budget (33554432)"), "{e}");
        assert!(e.contains("--max-texels"), "{e}");
    }
}

#[test]
fn a_png_claiming_13000_squared_is_refused_before_decoding() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "big.png", png_claiming(13000, 13000));
    let e = load_err(
        dir.path(),
        "t.toml",
        &textured("big.png"),
        &Limits::default(),
    );
    assert!(
        e.contains("13000×13000 = 169000000 texels, over the texel budget"),
        "{e}"
    );
}

#[test]
fn the_texel_budget_counts_every_image_and_can_be_raised() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.png", film_bytes(4, 4, ImageFormat::Png));
    let limits = |texels| Limits {
        texels,
        ..Limits::default()
    };
    assert!(load(dir.path(), "t.toml", &textured("a.png"), &limits(16)).is_ok());
    let e = load_err(dir.path(), "t.toml", &textured("a.png"), &limits(15));
    assert!(
        e.contains("4×4 = 16 texels, over the texel budget (15)"),
        "{e}"
    );
    // An environment map and a texture of another file: 32 texels in all.
    write(dir.path(), "c.png", film_bytes(4, 4, ImageFormat::Png));
    let both = |texture: &str| {
        environment("a.png").replace(
            "material = { type = \"matte\" }",
            &format!("material = {{ type = \"matte\", color = {{ type = \"image\", file = \"{texture}\" }} }}"),
        )
    };
    assert!(load(dir.path(), "b.toml", &both("c.png"), &limits(32)).is_ok());
    let e = load_err(dir.path(), "b.toml", &both("c.png"), &limits(31));
    assert!(
        e.contains("16 of the 31 texels of the budget are used by earlier images"),
        "{e}"
    );
    // The same file twice, named two ways: decoded once, shared, counted once.
    let s = load(dir.path(), "b.toml", &both("./a.png"), &limits(16)).unwrap();
    let env = s.world.environment.as_ref().and_then(|e| e.image.clone());
    let tex = match &s.world.materials[s.world.objects()[0].material] {
        raggio::material::Material::Matte(m) => match &m.color {
            raggio::texture::Texture::Image(t) => Some(t.image.clone()),
            _ => None,
        },
        _ => None,
    };
    assert!(std::sync::Arc::ptr_eq(&env.unwrap(), &tex.unwrap()));
}

#[test]
fn generated_meshes_are_checked_against_the_triangle_budget() {
    let dir = tempfile::tempdir().unwrap();
    let d = Limits::default();
    // The old documented maximum, and just above the new one, are refused at once.
    for grid in ["[16777216, 1]", "[2097153, 1]", "[2049, 1024]"] {
        let e = load_err(dir.path(), "g.toml", &mesh(&format!("grid = {grid}")), &d);
        assert!(e.contains("nx·ny at most 2097152"), "{grid}: {e}");
    }
    let e = load_err(dir.path(), "i.toml", &mesh("icosphere = 10"), &d);
    assert!(
        e.contains("level 10 has 20971520 triangles, over the triangle budget (4194304)"),
        "{e}"
    );
    assert!(e.contains("--max-triangles"), "{e}");
    let tris = |triangles| Limits {
        triangles,
        ..Limits::default()
    };
    assert!(load(dir.path(), "g.toml", &mesh("grid = [4, 4]"), &tris(32)).is_ok());
    let e = load_err(dir.path(), "g.toml", &mesh("grid = [4, 4]"), &tris(31));
    assert!(e.contains("a grid of 4×4 cells has 32 triangles"), "{e}");
    assert!(load(dir.path(), "i.toml", &mesh("icosphere = 2"), &tris(320)).is_ok());
    assert!(load(dir.path(), "i.toml", &mesh("icosphere = 2"), &tris(319)).is_err());
}

#[test]
fn nff_polygons_count_against_the_triangle_budget() {
    // A quad (two fan triangles) and a triangle in one fill: three triangles; a second
    // fill's triangle counts on top of them.
    let dir = tempfile::tempdir().unwrap();
    let nff = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 1\nresolution 4 4\n\
               f 1 1 1 1 0 0 0 0\np 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\np 3\n0 0 1\n1 0 1\n0 1 1\n\
               f 1 0 0 1 0 0 0 0\np 3\n0 0 2\n1 0 2\n0 1 2\n";
    let tris = |triangles| Limits {
        triangles,
        ..Limits::default()
    };
    assert!(load(dir.path(), "p.nff", nff, &tris(4)).is_ok());
    let e = load_err(dir.path(), "p.nff", nff, &tris(3));
    assert!(e.contains("p.nff:19:1"), "{e}");
    assert!(
        e.contains("make 1 triangle(s), over the triangle budget (3)"),
        "{e}"
    );
    assert!(
        e.contains("3 of the 3 triangles of the budget are used by earlier meshes"),
        "{e}"
    );
    let e = load_err(dir.path(), "p.nff", nff, &tris(2));
    assert!(e.contains("p.nff:9:1"), "{e}");
    assert!(
        e.contains("the polygons of this fill make 3 triangle(s)"),
        "{e}"
    );
}

#[test]
fn mesh_files_are_checked_against_the_triangle_budget_as_they_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let d = Limits::default();
    write(
        dir.path(),
        "huge.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
    );
    let e = load_err(dir.path(), "p.toml", &mesh("file = \"huge.ply\""), &d);
    assert!(
        e.contains("4000000000 vertices, over the triangle budget (4194304)"),
        "{e}"
    );
    // A pentagon and a triangle: 4 triangles.
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\nf 1 2 3 4 5\nf 1 2 3\n";
    write(dir.path(), "m.obj", obj);
    let tris = |triangles| Limits {
        triangles,
        ..Limits::default()
    };
    assert!(load(dir.path(), "o.toml", &mesh("file = \"m.obj\""), &tris(4)).is_ok());
    let e = load_err(dir.path(), "o.toml", &mesh("file = \"m.obj\""), &tris(3));
    assert!(
        e.contains("more than 3 triangles, over the triangle budget"),
        "{e}"
    );
    let ply = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n\
property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
0 0 0\n1 0 0\n1 1 0\n0.5 1.5 0\n0 1 0\n5 0 1 2 3 4\n3 0 1 2\n";
    write(dir.path(), "m.ply", ply);
    assert!(load(dir.path(), "p.toml", &mesh("file = \"m.ply\""), &tris(5)).is_ok());
    let e = load_err(dir.path(), "p.toml", &mesh("file = \"m.ply\""), &tris(3));
    assert!(e.contains("over the triangle budget (3)"), "{e}");
}

/// `f` on a thread, failing the test (instead of hanging the suite) if it blocks.
fn within_seconds<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(20))
        .expect("the load blocked")
}

#[cfg(unix)]
fn mkfifo(p: &Path) -> bool {
    std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .is_ok_and(|s| s.success())
}

#[cfg(unix)]
#[test]
fn fifos_are_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_path_buf();
    for f in ["fifo.toml", "fifo.png", "fifo.exr", "fifo.ply", "fifo.mtl"] {
        if !mkfifo(&d.join(f)) {
            eprintln!("skipped: mkfifo is not available");
            return;
        }
    }
    write(
        &d,
        "m.obj",
        "mtllib fifo.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    let cases = [
        ("t.toml", textured("fifo.png")),
        ("e.toml", environment("fifo.exr")),
        ("p.toml", mesh("file = \"fifo.ply\"")),
        ("o.toml", mesh("file = \"m.obj\"")),
    ];
    for (name, text) in &cases {
        write(&d, name, text);
    }
    let e = within_seconds({
        let d = d.clone();
        move || Scene::load(&d.join("fifo.toml")).unwrap_err().to_string()
    });
    assert!(
        e.ends_with("fifo.toml: cannot read: not a regular file (a FIFO)"),
        "{e}"
    );
    for (name, _) in cases {
        let d = d.clone();
        let e = within_seconds(move || {
            Scene::load(&d.join(name))
                .map(|_| ())
                .map_err(|e| e.to_string())
        });
        let e = e.expect_err(name);
        assert!(e.contains("not a regular file (a FIFO)"), "{name}: {e}");
    }
}

#[cfg(unix)]
#[test]
fn devices_are_refused_without_reading_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_path_buf();
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.toml")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.mtl")).unwrap();
    write(
        &d,
        "m.obj",
        "mtllib zero.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    write(&d, "o.toml", mesh("file = \"m.obj\""));
    let e = within_seconds({
        let d = d.clone();
        move || Scene::load(&d.join("zero.toml")).unwrap_err().to_string()
    });
    assert!(
        e.ends_with("zero.toml: cannot read: not a regular file (a character device)"),
        "{e}"
    );
    let e = within_seconds(move || Scene::load(&d.join("o.toml")).unwrap_err().to_string());
    assert!(
        e.contains("mtllib") && e.contains("not a regular file (a character device)"),
        "{e}"
    );
}

#[test]
fn a_scene_file_over_its_cap_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.toml");
    // Sparse: 16 MiB and one byte of nothing, made without writing them.
    std::fs::File::create(&p)
        .unwrap()
        .set_len((16 << 20) + 1)
        .unwrap();
    let e = Scene::load(&p).unwrap_err().to_string();
    assert!(
        e.ends_with(
            "big.toml: cannot read: the file is 17 MiB, larger than the 16 MiB limit for scene files"
        ),
        "{e}"
    );
}

#[test]
fn a_scene_lists_every_file_it_read() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "m.obj",
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n",
    );
    write(d, "m.mtl", "newmtl red\nKd 1 0 0\n");
    write(d, "t.png", film_bytes(2, 2, ImageFormat::Png));
    write(d, "env.png", film_bytes(2, 2, ImageFormat::Png));
    let text = format!(
        "[image]\nwidth = 4\nheight = 4\n[[lights]]\ntype = \"environment\"\nimage = \"env.png\"\n\
[[objects]]\ntype = \"mesh\"\nfile = \"m.obj\"\n\
{SPHERE}material = {{ type = \"matte\", color = {{ type = \"image\", file = \"t.png\" }} }}\n"
    );
    let scene_path = write(d, "s.toml", text);
    let scene = Scene::load(&scene_path).unwrap();
    let canon = |p: &Path| std::fs::canonicalize(p).unwrap();
    let listed: Vec<PathBuf> = scene.inputs.iter().map(|p| canon(p)).collect();
    for f in ["s.toml", "env.png", "m.obj", "m.mtl", "t.png"] {
        assert!(
            listed.contains(&canon(&d.join(f))),
            "{f} missing from {:?}",
            scene.inputs
        );
    }
    assert_eq!(scene.inputs[0], scene_path);
    assert_eq!(listed.len(), 5, "{:?}", scene.inputs);
}
