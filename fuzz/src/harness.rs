//! What each fuzz target does with one input, shared by the fuzz targets
//! (`fuzz/fuzz_targets/`) and the normal suite's replay of the saved reproducers
//! (`crates/raggio/tests/fuzz_regressions.rs`, which includes this file by path), so
//! that a reproducer is replayed through exactly the code that found it.
//!
//! Every input goes through the scene loader, as `raggio render` would take it: scene
//! text through [`Scene::parse_source`] (the loader behind [`Scene::load`], without the
//! file read), and mesh and image files written into a directory that a fixed scene's
//! relative `file` names resolve against. The only property checked is the issue's: the
//! loader returns `Ok` or `Err` and never panics, aborts or hangs; and an accepted scene,
//! rendered tiny, gives only finite pixels ≥ 0.

use raggio::render::{render_tile, Tile};
use raggio::scene::{Limits, Scene, Source, Syntax};
use std::path::Path;

/// What an input is, one per fuzz target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A TOML scene.
    SceneToml,
    /// A JSON scene.
    SceneJson,
    /// An NFF scene.
    SceneNff,
    /// A PLY mesh, ascii or binary as its header says, as a mesh object's `file`.
    MeshPly,
    /// An OBJ file and its MTL library, split at the first [`MTL_SEPARATOR`]; the OBJ is
    /// a mesh object's `file`, the MTL is the file `m.mtl` beside it.
    MeshObj,
    /// A PNG image, as an image texture and as an environment map.
    TexturePng,
    /// An OpenEXR image, as an image texture and as an environment map.
    TextureExr,
}

/// The budgets of every fuzzed load.
pub const FUZZ_LIMITS: Limits = Limits {
    texels: 1 << 20,
    triangles: 1 << 16,
};

/// Where a `mesh_obj` input ends its OBJ part and starts its MTL part.
pub const MTL_SEPARATOR: &[u8] = b"\n#--- m.mtl ---\n";

impl Target {
    /// Every target, in the order `fuzz/run.sh` runs them.
    pub const ALL: [Target; 7] = [
        Target::SceneToml,
        Target::SceneJson,
        Target::SceneNff,
        Target::MeshPly,
        Target::MeshObj,
        Target::TexturePng,
        Target::TextureExr,
    ];

    /// The fuzz target's name (its binary, its corpus and its regressions folder).
    pub fn name(self) -> &'static str {
        match self {
            Target::SceneToml => "scene_toml",
            Target::SceneJson => "scene_json",
            Target::SceneNff => "scene_nff",
            Target::MeshPly => "mesh_ply",
            Target::MeshObj => "mesh_obj",
            Target::TexturePng => "texture_png",
            Target::TextureExr => "texture_exr",
        }
    }

    /// The target called `name`.
    pub fn from_name(name: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == name)
    }
}

/// A fixed scene around a mesh file `m.EXT`: a pinhole camera on the unit-sized meshes
/// the corpus is seeded with, a point and an ambient light. The OBJ's mesh sits in a
/// compound whose material its groups without an MTL `Kd` take; its groups with one
/// become matte objects of that colour, so the MTL's values reach the film.
fn mesh_scene(file: &str) -> String {
    let material = if file.ends_with(".obj") {
        "[[objects]]\ntype = \"compound\"\nmaterial = { type = \"matte\", color = [0.5, 0.5, 0.5] }\nobjects = [{ type = \"mesh\", file = \"m.obj\" }]\n".to_owned()
    } else {
        format!(
            "[[objects]]\ntype = \"mesh\"\nfile = \"{file}\"\nmaterial = {{ type = \"phong\", color = [0.8, 0.6, 0.3], ks = 0.3, exp = 20 }}\n"
        )
    };
    format!(
        "[image]\nwidth = 4\nheight = 3\npixel_size = 1.0\n\
         [camera]\ntype = \"pinhole\"\neye = [0.0, 1.0, 6.0]\nlook_at = [0.0, 0.0, 0.0]\nfov = 40\n\
         [integrator]\ntype = \"whitted\"\n\
         [[lights]]\ntype = \"point\"\nposition = [2.0, 5.0, 5.0]\nintensity = 50.0\n\
         [[lights]]\ntype = \"ambient\"\nintensity = 0.3\n{material}"
    )
}

/// A fixed scene around an image file `t.EXT`: the image is the environment map that
/// rays missing the sphere see, and the sphere's image texture.
fn image_scene(file: &str) -> String {
    format!(
        "[image]\nwidth = 4\nheight = 3\npixel_size = 1.0\n\
         [camera]\ntype = \"pinhole\"\neye = [0.0, 0.0, 5.0]\nlook_at = [0.0, 0.0, 0.0]\nfov = 60\n\
         [[lights]]\ntype = \"environment\"\nimage = \"{file}\"\n\
         [[objects]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\n\
         material = {{ type = \"matte\", color = {{ type = \"image\", file = \"{file}\" }} }}\n"
    )
}

/// Feeds `data` to the loader as `target` says, with `dir` as the directory of the
/// scene (where input files are written; one directory per process or per test, as the
/// names are fixed). Panics, as a fuzz target must, only on a broken property. Returns
/// whether the loader accepted the scene (and it was rendered).
pub fn run(target: Target, dir: &Path, data: &[u8]) -> bool {
    let write = |name: &str, bytes: &[u8]| {
        std::fs::write(dir.join(name), bytes).expect("the fuzz directory is writable")
    };
    let (text, syntax) = match target {
        Target::SceneToml | Target::SceneJson | Target::SceneNff => {
            // `Scene::load` refuses text that is not UTF-8 before parsing it.
            let Ok(text) = std::str::from_utf8(data) else {
                return false;
            };
            let syntax = match target {
                Target::SceneToml => Syntax::Toml,
                Target::SceneJson => Syntax::Json,
                _ => Syntax::Nff,
            };
            (text.to_owned(), syntax)
        }
        Target::MeshPly => {
            write("m.ply", data);
            (mesh_scene("m.ply"), Syntax::Toml)
        }
        Target::MeshObj => {
            let (obj, mtl) = match find(data, MTL_SEPARATOR) {
                Some(i) => (&data[..i], &data[i + MTL_SEPARATOR.len()..]),
                None => (data, &[][..]),
            };
            write("m.obj", obj);
            write("m.mtl", mtl);
            (mesh_scene("m.obj"), Syntax::Toml)
        }
        Target::TexturePng => {
            write("t.png", data);
            (image_scene("t.png"), Syntax::Toml)
        }
        Target::TextureExr => {
            write("t.exr", data);
            (image_scene("t.exr"), Syntax::Toml)
        }
    };
    // Budgets far below the defaults, as a caller may set them: a valid scene of a
    // million triangles is no finding, but its build under the fuzzer's
    // instrumentation outlasts the time-out; the budget checks are exercised the same.
    let source = Source::new(format!("{}.scene", target.name()), dir).with_limits(FUZZ_LIMITS);
    match Scene::parse_source(&text, syntax, &source) {
        Ok(scene) => {
            render_tiny(scene);
            true
        }
        Err(_) => false,
    }
}

/// The first index of `needle` in `hay`.
fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// Renders an accepted scene at 4×3 pixels (one eye's, for a stereo camera), one
/// sample each, through the renderer's own tile loop, and checks every pixel (issue 12,
/// family 5: no input the loader accepts may give a NaN, infinite or negative pixel).
fn render_tiny(mut scene: Scene) {
    // The overrides `raggio render --width --height --samples` apply; a scene whose
    // window cannot be rescaled so is refused by them, and not rendered here.
    if scene.set_resolution(Some(4), Some(3)).is_err() || scene.set_samples(1).is_err() {
        return;
    }
    let (width, height) = scene.film_size();
    if u64::from(width) * u64::from(height) > 4096 {
        // A stereo pixel gap can widen the film far beyond 4×3; the rest is the same.
        return;
    }
    let tile = Tile {
        x0: 0,
        y0: 0,
        x1: width,
        y1: height,
    };
    let mut out = vec![[0.0f32; 3]; tile.pixel_count()];
    render_tile(&scene, 0, tile, &mut out, &mut Vec::new());
    for (i, p) in out.iter().enumerate() {
        assert!(
            p.iter().all(|c| c.is_finite() && *c >= 0.0),
            "pixel ({}, {}) is {p:?}",
            i as u32 % width,
            i as u32 / width
        );
    }
}
