//! Issue 15: what `raggio check` says (the effective field of view, short directions,
//! the scene keys' spelling, empty lists, a stereo film's size) and the warnings
//! `check` and `render` write to standard error.

use std::path::Path;
use std::process::Stdio;
use support::{command, exec, tmp, Run};

mod support;

fn run(args: &[&std::ffi::OsStr]) -> Run {
    let mut c = command(args);
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    exec(c)
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn check(scene: &Path) -> Run {
    let r = run(&["check".as_ref(), scene.as_os_str()]);
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    r
}

const WHITTED_AREA: &str = "[image]\nwidth = 8\nheight = 6\n\
    [integrator]\ntype = \"whitted\"\n\
    [[lights]]\ntype = \"area\"\nsamples = 16\n\
    shape = { type = \"disk\", center = [0, 4, 0], normal = [0, -1, 0], radius = 1 }\n\
    [[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n\
    material = { type = \"matte\", color = [0.8, 0.8, 0.8] }\n";

#[test]
fn check_warns_of_ignored_samples_and_no_longer_claims_them() {
    let dir = tmp();
    let scene = write(dir.path(), "area.toml", WHITTED_AREA);
    let r = check(&scene);
    assert!(!r.stdout().contains("16 shadow sample"), "{}", r.describe());
    assert!(
        r.stdout().contains("1 shadow ray to its centre"),
        "{}",
        r.describe()
    );
    let want = format!(
        "warning: {}:8:11: key `lights[0].samples`: ignored by the `whitted` integrator",
        scene.display()
    );
    assert!(r.stderr().starts_with(&want), "{}", r.describe());
    assert_eq!(r.stderr().lines().count(), 1, "{}", r.describe());
    // Under area_lighting the samples are taken, and said.
    let honoured = write(
        dir.path(),
        "honoured.toml",
        &WHITTED_AREA.replace("whitted", "area_lighting"),
    );
    let r = check(&honoured);
    assert_eq!(r.stderr(), "", "{}", r.describe());
    assert!(
        r.stdout().contains("16 shadow sample(s)"),
        "{}",
        r.describe()
    );
}

#[test]
fn render_warns_before_rendering_even_when_quiet() {
    let dir = tmp();
    let scene = write(dir.path(), "area.toml", WHITTED_AREA);
    let out = dir.path().join("out.png");
    for extra in [&[][..], &["--quiet"][..]] {
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "render".as_ref(),
            scene.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
        ];
        args.extend(extra.iter().map(std::ffi::OsStr::new));
        let r = run(&args);
        assert_eq!(r.code(), Some(0), "{}", r.describe());
        let first = r.stderr().lines().next().unwrap_or("").to_owned();
        assert!(
            first.starts_with("warning: ") && first.contains("lights[0].samples"),
            "{}",
            r.describe()
        );
        assert!(out.exists());
    }
}

#[test]
fn check_warns_of_a_scene_without_light() {
    let dir = tmp();
    let dark = write(
        dir.path(),
        "dark.toml",
        "[image]\nwidth = 8\nheight = 6\n[[objects]]\ntype = \"sphere\"\n\
         center = [0, 0, 0]\nradius = 1\nmaterial = { type = \"phong\", color = [1, 1, 1] }\n",
    );
    let r = check(&dark);
    assert!(
        r.stderr().starts_with(&format!(
            "warning: {}: the scene has no lights",
            dark.display()
        )),
        "{}",
        r.describe()
    );
    // A flat scene is unlit by design: the seed's scenes check silently.
    let flat = write(
        dir.path(),
        "flat.toml",
        &std::fs::read_to_string(&dark)
            .unwrap()
            .replace("phong", "flat"),
    );
    assert_eq!(check(&flat).stderr(), "");
}

#[test]
fn check_prints_the_field_of_view_short_directions_and_scene_spellings() {
    let dir = tmp();
    let scene = write(
        dir.path(),
        "pinhole.toml",
        "[image]\nwidth = 200\nheight = 100\n[camera]\ntype = \"pinhole\"\n\
         eye = [1, 2, 3]\n[[lights]]\ntype = \"directional\"\ndirection = [1, 1, 1]\n\
         [[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n\
         material = { type = \"matte\", color = [1, 1, 1] }\n",
    );
    let out = check(&scene).stdout();
    // The default field of view, and directions at 4 decimals.
    assert!(out.contains("horizontal fov 50°"), "{out}");
    assert!(
        out.contains("looking along (-0.2673, -0.5345, -0.8018)"),
        "{out}"
    );
    assert!(
        out.contains("directional towards (0.5774, 0.5774, 0.5774)"),
        "{out}"
    );
    assert!(out.contains("out-of-gamut colours clamp\n"), "{out}");
    // A view-plane distance is shown with the field of view it gives: 200 pixels at
    // 100 units is 2·atan(1) = 90°.
    let text = std::fs::read_to_string(&scene).unwrap();
    let d = write(
        dir.path(),
        "d.toml",
        &text.replace("eye = [1, 2, 3]", "eye = [1, 2, 3]\ndistance = 100"),
    );
    let out = check(&d).stdout();
    assert!(
        out.contains("view plane at 100, zoom 1 (horizontal fov 90°)"),
        "{out}"
    );
    // No objects: "none", not "0 ()".
    let empty = write(
        dir.path(),
        "empty.toml",
        "objects = []\n[image]\nwidth = 4\nheight = 4\n",
    );
    let out = check(&empty).stdout();
    assert!(out.contains("  objects     none\n"), "{out}");
    assert!(!out.contains("()"), "{out}");
}

#[test]
fn stereo_sizes_name_the_whole_film() {
    let dir = tmp();
    let scene = write(
        dir.path(),
        "stereo.toml",
        "[image]\nwidth = 10\nheight = 6\n[camera]\ntype = \"stereo\"\nstereo_angle = 2\n\
         pixel_gap = 3\n[camera.base]\ntype = \"pinhole\"\neye = [0, 0, 10]\n\
         [[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n\
         material = { type = \"flat\", color = [1, 1, 1] }\n",
    );
    let out = check(&scene).stdout();
    assert!(out.contains("10×6 pixels per eye"), "{out}");
    assert!(out.contains("film 23×6 (both eyes)"), "{out}");
    let png = dir.path().join("s.png");
    let r = run(&[
        "render".as_ref(),
        scene.as_os_str(),
        "-o".as_ref(),
        png.as_os_str(),
    ]);
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    assert!(r.stderr().contains(": 23×6, "), "{}", r.describe());
}
