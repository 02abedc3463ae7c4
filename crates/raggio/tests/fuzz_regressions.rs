//! The fuzz targets' reproducers in the normal suite: every file saved under
//! `fuzz/regressions/TARGET/` (a crash the fuzzer found, minimised, once fixed) is fed
//! through the very code of fuzz target TARGET (`fuzz/src/harness.rs`, included here),
//! and must end cleanly: the loader returns `Ok` or `Err`, and an accepted scene renders
//! finite pixels ≥ 0. And the harness is checked to reach the renderer for a valid input
//! of every target, so that the fuzz targets are not vacuous.

#[path = "../../../fuzz/src/harness.rs"]
mod harness;

use harness::{run, Target, MTL_SEPARATOR};
use raggio::film::{Film, ImageFormat};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn every_saved_fuzz_reproducer_ends_cleanly() {
    let root = repo().join("fuzz/regressions");
    let mut replayed = 0;
    for entry in std::fs::read_dir(&root).unwrap() {
        let entry = entry.unwrap();
        if !entry.file_type().unwrap().is_dir() {
            continue; // README.md
        }
        let name = entry.file_name().into_string().unwrap();
        let target = Target::from_name(&name)
            .unwrap_or_else(|| panic!("fuzz/regressions/{name}: not a fuzz target's name"));
        let mut files: Vec<PathBuf> = std::fs::read_dir(entry.path())
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for file in files {
            let data = std::fs::read(&file).unwrap();
            let dir = tempfile::tempdir().unwrap();
            eprintln!("replaying {}", file.display());
            run(target, dir.path(), &data);
            replayed += 1;
        }
    }
    eprintln!("{replayed} reproducers replayed");
}

/// An image of the renderer's own encoding, as the texture targets' valid input.
fn image(format: ImageFormat) -> Vec<u8> {
    let mut film = Film::new(4, 2).unwrap();
    for (i, p) in film.pixels_mut().iter_mut().enumerate() {
        *p = [i as f32 / 8.0, 0.5, 1.0 - i as f32 / 8.0];
    }
    film.encode(format, &Default::default()).unwrap()
}

#[test]
fn every_fuzz_target_renders_a_valid_input() {
    let read = |p: &str| std::fs::read(repo().join(p)).unwrap();
    let house = String::from_utf8(read("scenes/mesh/data/house.obj"))
        .unwrap()
        .replace("mtllib house.mtl", "mtllib m.mtl");
    assert!(house.contains("mtllib m.mtl"));
    let obj = [
        house.as_bytes(),
        MTL_SEPARATOR,
        &read("scenes/mesh/data/house.mtl"),
    ]
    .concat();
    let json = br#"{"image": {"width": 8, "height": 8},
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 3,
                     "material": {"type": "flat", "color": [1, 0, 0]}}]}"#;
    let inputs: [(Target, Vec<u8>); 7] = [
        (Target::SceneToml, read("scenes/seed/single-sphere.toml")),
        (Target::SceneJson, json.to_vec()),
        (Target::SceneNff, read("scenes/nff/tiny.nff")),
        (Target::MeshPly, read("scenes/mesh/data/knot.ply")),
        (Target::MeshObj, obj),
        (Target::TexturePng, image(ImageFormat::Png)),
        (Target::TextureExr, image(ImageFormat::Exr)),
    ];
    assert_eq!(inputs.each_ref().map(|(t, _)| *t), Target::ALL);
    for (target, data) in inputs {
        let dir = tempfile::tempdir().unwrap();
        assert!(
            run(target, dir.path(), &data),
            "{}: the fixed scene refused a valid input",
            target.name()
        );
        // And an input that is not one is refused, not rendered.
        assert!(!run(target, dir.path(), b"\xff not an input \x00"));
    }
}
