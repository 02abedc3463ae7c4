//! Issue 15: the perspective cameras' default field of view, and the warnings the
//! loader collects (settings the integrator ignores, scenes that render black, a
//! missing MTL library) instead of printing.

use raggio::camera::{AnyCamera, Eye, Projection};
use raggio::scene::{Scene, Syntax, Warning};
use std::path::Path;

fn parse(text: &str) -> Scene {
    Scene::parse(text, Syntax::Toml, "t.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The scene's warnings as `key: message` lines (`-` for none).
fn warnings(text: &str) -> Vec<String> {
    parse(text)
        .warnings
        .iter()
        .map(|w| format!("{}: {}", w.key.as_deref().unwrap_or("-"), w.message))
        .collect()
}

const IMAGE: &str = "[image]\nwidth = 48\nheight = 32\n";
const SPHERE: &str = "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n\
                      material = { type = \"matte\", color = [0.8, 0.8, 0.8] }\n";

fn projection(camera: &AnyCamera) -> Projection {
    match camera {
        AnyCamera::Pinhole(p) => *p.projection(),
        AnyCamera::ThinLens(t) => *t.pinhole().projection(),
        AnyCamera::Stereo(s) => match s.eyes().0 {
            Eye::Pinhole(p) => *p.projection(),
            Eye::ThinLens(t) => *t.pinhole().projection(),
        },
        other => panic!("not perspective: {other:?}"),
    }
}

#[test]
fn perspective_cameras_default_to_a_50_degree_horizontal_fov() {
    let light = "[[lights]]\ntype = \"point\"\nposition = [0, 5, 5]\n";
    for camera in [
        "type = \"pinhole\"\neye = [0, 0, 10]",
        "type = \"thin_lens\"\neye = [0, 0, 10]\nlens_radius = 0.1\nfocal_distance = 10",
        "type = \"stereo\"\nstereo_angle = 2\n[camera.base]\ntype = \"pinhole\"\neye = [0, 0, 10]",
    ] {
        let s = parse(&format!("{IMAGE}[camera]\n{camera}\n{light}{SPHERE}"));
        let Projection::Fov { degrees, tan_half } = projection(&s.camera) else {
            panic!("{camera}: {:?}", s.camera);
        };
        assert_eq!(degrees, 50.0, "{camera}");
        assert!((tan_half - 25f64.to_radians().tan()).abs() < 1e-15);
    }
    // `distance` keeps its meaning (the view plane in world units), and `zoom` alone
    // narrows the default view: tan(fov/2) / zoom.
    let s = parse(&format!(
        "{IMAGE}[camera]\ntype = \"pinhole\"\neye = [0, 0, 10]\ndistance = 100\n{light}{SPHERE}"
    ));
    assert_eq!(
        projection(&s.camera),
        Projection::Distance {
            d: 100.0,
            zoom: 1.0
        }
    );
    let s = parse(&format!(
        "{IMAGE}[camera]\ntype = \"pinhole\"\neye = [0, 0, 10]\nzoom = 2\n{light}{SPHERE}"
    ));
    let Projection::Fov { degrees, tan_half } = projection(&s.camera) else {
        panic!("{:?}", s.camera);
    };
    assert!((tan_half - 25f64.to_radians().tan() / 2.0).abs() < 1e-15);
    assert!((degrees - 2.0 * tan_half.atan().to_degrees()).abs() < 1e-12);
}

#[test]
fn area_light_samples_that_the_integrator_ignores_are_warned_of() {
    let area = "[[lights]]\ntype = \"area\"\nsamples = 16\n\
                shape = { type = \"disk\", center = [0, 4, 0], normal = [0, -1, 0], radius = 1 }\n";
    for (integrator, warned) in [
        ("raycast", true),
        ("whitted", true),
        ("area_lighting", false),
        ("path", true),
        ("direct", true),
    ] {
        let text = format!("{IMAGE}[integrator]\ntype = \"{integrator}\"\n{area}{SPHERE}");
        let w = parse(&text).warnings;
        let on_samples: Vec<&Warning> = w
            .iter()
            .filter(|w| w.key.as_deref() == Some("lights[0].samples"))
            .collect();
        assert_eq!(on_samples.len(), usize::from(warned), "{integrator}: {w:?}");
        if let Some(w) = on_samples.first() {
            // The line of `samples = 16`, and the integrator by name.
            assert_eq!(w.pos.map(|p| p.line), Some(8), "{w:?}");
            assert!(w.message.contains(&format!("`{integrator}`")), "{w}");
            assert!(
                w.to_string()
                    .starts_with("t.toml:8:11: key `lights[0].samples`: "),
                "{w}"
            );
        }
    }
    // Not given, not warned of.
    let text = format!(
        "{IMAGE}[integrator]\ntype = \"whitted\"\n{}{SPHERE}",
        area.replace("samples = 16\n", "")
    );
    assert_eq!(warnings(&text), Vec::<String>::new());
    // The physically based integrators ignore an environment's samples and ambient light.
    let text = format!(
        "{IMAGE}[integrator]\ntype = \"path\"\n[[lights]]\ntype = \"environment\"\nsamples = 4\n\
         [[lights]]\ntype = \"ambient\"\ncolor = [0.1, 0.1, 0.1]\n{SPHERE}"
    );
    let w = warnings(&text);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w[0].starts_with("lights[0].samples: ignored by the `path`"),
        "{w:?}"
    );
    assert!(
        w[1].starts_with("lights[1].type: the `path` integrator ignores ambient"),
        "{w:?}"
    );
}

#[test]
fn a_scene_without_light_is_warned_of_unless_it_is_flat() {
    let w = warnings(&format!("{IMAGE}{SPHERE}"));
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("-: the scene has no lights"), "{w:?}");
    // Flat surfaces are unlit by design (the seed's first scenes).
    let flat = SPHERE.replace("matte", "flat");
    assert_eq!(warnings(&format!("{IMAGE}{flat}")), Vec::<String>::new());
    // Emission and ambient light are light.
    let emissive = "[[objects]]\ntype = \"sphere\"\ncenter = [3, 0, 0]\nradius = 1\n\
                    material = { type = \"emissive\", color = [1, 1, 1] }\n";
    assert_eq!(
        warnings(&format!("{IMAGE}{SPHERE}{emissive}")),
        Vec::<String>::new()
    );
    let ambient = "[[lights]]\ntype = \"ambient\"\ncolor = [0.2, 0.2, 0.2]\n";
    assert_eq!(
        warnings(&format!("{IMAGE}{ambient}{SPHERE}")),
        Vec::<String>::new()
    );
    // … but not to the path tracer.
    let w = warnings(&format!(
        "{IMAGE}[integrator]\ntype = \"path\"\n{ambient}{SPHERE}"
    ));
    assert!(
        w.iter()
            .any(|w| w.contains("no light the `path` integrator uses")),
        "{w:?}"
    );
}

#[test]
fn a_light_behind_the_ground_plane_is_warned_of() {
    let ground = "[[objects]]\ntype = \"plane\"\npoint = [0, -1, 0]\nnormal = [0, 1, 0]\n\
                  material = { type = \"matte\", color = [0.5, 0.5, 0.5] }\n";
    let camera = "[camera]\ntype = \"pinhole\"\neye = [0, 2, 10]\n";
    let scene = |light: &str| format!("{IMAGE}{camera}{light}{ground}{SPHERE}");
    let up = "[[lights]]\ntype = \"directional\"\ndirection = [1, 1, 0.5]\n";
    let w = parse(&scene(up)).warnings;
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].key.as_deref(), Some("lights[0].direction"));
    assert!(w[0].message.contains("lights nothing"), "{}", w[0]);
    let below = "[[lights]]\ntype = \"point\"\nposition = [0, -3, 0]\n";
    assert_eq!(parse(&scene(below)).warnings.len(), 1);
    // Lit from above, or without shadows (the sphere's underside is lit), or seen from
    // below: no warning.
    for light in [
        "[[lights]]\ntype = \"directional\"\ndirection = [-1, -1, -0.5]\n",
        "[[lights]]\ntype = \"directional\"\ndirection = [1, 1, 0.5]\nshadows = false\n",
        "[[lights]]\ntype = \"point\"\nposition = [0, 5, 0]\n",
    ] {
        assert_eq!(warnings(&scene(light)), Vec::<String>::new(), "{light}");
    }
    let under = scene(up).replace("eye = [0, 2, 10]", "eye = [0, -2, 10]");
    assert_eq!(warnings(&under), Vec::<String>::new());
}

#[test]
fn the_mesh_files_example_is_lit_by_both_its_lights() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/mesh/files.toml");
    let s = Scene::load(&path).expect("the example loads");
    assert_eq!(s.warnings, Vec::<Warning>::new());
    // Its directional light pointed upwards until issue 15, and lit nothing.
    let text = std::fs::read_to_string(&path).unwrap();
    let old = text.replace(
        "direction = [-1.0, -1.0, -0.5]",
        "direction = [1.0, 1.0, 0.5]",
    );
    assert_ne!(old, text);
    let base = path.parent().unwrap().to_path_buf();
    let source = raggio::scene::Source::new("files.toml", base);
    let s = Scene::parse_source(&old, Syntax::Toml, &source).unwrap();
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert_eq!(s.warnings[0].key.as_deref(), Some("lights[1].direction"));
}

#[test]
fn a_missing_mtl_library_is_warned_of() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("tri.obj"),
        "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n",
    )
    .unwrap();
    let scene = format!(
        "{IMAGE}[[lights]]\ntype = \"point\"\nposition = [0, 0, 5]\n\
         [[objects]]\ntype = \"mesh\"\nfile = \"tri.obj\"\n\
         material = {{ type = \"matte\", color = [1, 1, 1] }}\n"
    );
    std::fs::write(dir.path().join("s.toml"), &scene).unwrap();
    let s = Scene::load(&dir.path().join("s.toml")).expect("loads without its MTL");
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    let w = &s.warnings[0];
    assert_eq!(w.key.as_deref(), Some("objects[0].file"));
    assert_eq!(w.pos.map(|p| p.line), Some(9));
    assert!(w.message.contains("gone.mtl"), "{w}");
    // With the library there, no warning.
    std::fs::write(dir.path().join("gone.mtl"), "newmtl red\nKd 1 0 0\n").unwrap();
    let s = Scene::load(&dir.path().join("s.toml")).unwrap();
    assert_eq!(s.warnings, Vec::<Warning>::new());
}
