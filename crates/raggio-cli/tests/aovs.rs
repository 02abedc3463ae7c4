//! `[image] aovs` and progressive rendering end to end: the AOV files beside a PNG or
//! PFM and the layers of an EXR, with analytic values; `--passes` and `--time-limit`.

use std::path::Path;
use std::process::Stdio;
use std::time::Instant;
use support::{assert_failure, command, exec, listing, tmp, Run};

mod support;

/// 21×21 pixels of size 10 (the centre pixel's centre is on the axis), looking down
/// −z from z = 100 at a sphere of radius 85 at the origin (object 1) before a plane at
/// z = −50 (object 2), with `image` added to `[image]`.
fn scene(image: &str) -> String {
    format!(
        r#"[image]
width = 21
height = 21
pixel_size = 10.0
{image}

[camera]
type = "orthographic"

[[lights]]
type = "point"
position = [0.0, 0.0, 300.0]
intensity = 2.0

[[objects]]
type = "sphere"
center = [0.0, 0.0, 0.0]
radius = 85.0
material = {{ type = "matte", color = [0.8, 0.4, 0.2], kd = 0.5 }}

[[objects]]
type = "plane"
point = [0.0, 0.0, -50.0]
normal = [0.0, 0.0, 1.0]
material = {{ type = "flat", color = [0.25, 0.5, 1.0] }}
"#
    )
}

const ALL: &str = r#"aovs = ["albedo", "normal", "depth", "position", "uv", "object_id"]"#;
const NAMES: [&str; 6] = ["albedo", "normal", "depth", "position", "uv", "object_id"];

fn raggio(args: &[&str]) -> Run {
    let mut c = command(args);
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    exec(c)
}

fn ok(run: &Run) {
    assert_eq!(run.code(), Some(0), "{}", run.describe());
}

/// A PFM's pixels, row 0 at the top, and its width.
fn read_pfm(path: &Path) -> (Vec<[f32; 3]>, usize) {
    let bytes = std::fs::read(path).unwrap();
    let text = String::from_utf8_lossy(&bytes[..32]).into_owned();
    let mut lines = text.split('\n');
    assert_eq!(lines.next(), Some("PF"));
    let size: Vec<usize> = lines
        .next()
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let header = format!("PF\n{} {}\n-1.0\n", size[0], size[1]).len();
    let floats: Vec<f32> = bytes[header..]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let mut rows: Vec<Vec<[f32; 3]>> = floats
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect::<Vec<_>>()
        .chunks_exact(size[0])
        .map(<[_]>::to_vec)
        .collect();
    rows.reverse();
    (rows.concat(), size[0])
}

/// The pixel centre's (x, y) in world units, row 0 at the top.
fn centre(col: usize, row: usize) -> (f64, f64) {
    (10.0 * (col as f64 - 10.0), 10.0 * (10.0 - row as f64))
}

#[test]
fn pfm_aov_files_hold_the_analytic_first_hit() {
    let dir = tmp();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, scene(ALL)).unwrap();
    let out = dir.path().join("out.pfm");
    ok(&raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]));
    let mut want: Vec<String> = NAMES.iter().map(|n| format!("out.{n}.pfm")).collect();
    want.extend(["out.pfm".to_owned(), "s.toml".to_owned()]);
    want.sort();
    assert_eq!(listing(dir.path()), want);
    let layer = |name: &str| read_pfm(&dir.path().join(format!("out.{name}.pfm"))).0;
    let (depth, normal, id, pos) = (
        layer("depth"),
        layer("normal"),
        layer("object_id"),
        layer("position"),
    );
    let (albedo, uv) = (layer("albedo"), layer("uv"));
    // The centre: the sphere's pole, 15 from the eye, normal +z, object 1.
    let c = 10 * 21 + 10;
    assert_eq!(depth[c], [15.0; 3]);
    assert_eq!(normal[c], [0.0, 0.0, 1.0]);
    assert_eq!(id[c], [1.0; 3]);
    assert_eq!(albedo[c], [0.4, 0.2, 0.1]);
    // Every pixel against the formulas: sphere or plane.
    for row in 0..21 {
        for col in 0..21 {
            let i = row * 21 + col;
            let (x, y) = centre(col, row);
            let r2 = x * x + y * y;
            if r2 < 85.0 * 85.0 {
                let z = (85.0 * 85.0 - r2).sqrt();
                let n = [x / 85.0, y / 85.0, z / 85.0];
                for k in 0..3 {
                    assert!(
                        (f64::from(normal[i][k]) - n[k]).abs() < 1e-6,
                        "normal ({col}, {row})"
                    );
                }
                assert!(
                    (f64::from(depth[i][0]) - (100.0 - z)).abs() < 1e-4,
                    "depth ({col}, {row})"
                );
                assert!((f64::from(pos[i][2]) - z).abs() < 1e-4);
                assert_eq!(id[i], [1.0; 3]);
                assert!(uv[i][0] > 0.0 && uv[i][1] > 0.0 && uv[i][2] == 0.0);
            } else {
                assert_eq!(depth[i], [150.0; 3], "({col}, {row})");
                assert_eq!(normal[i], [0.0, 0.0, 1.0]);
                assert_eq!(id[i], [2.0; 3]);
                assert_eq!(pos[i], [x as f32, y as f32, -50.0]);
            }
        }
    }
}

#[test]
fn png_aov_files_are_mapped_to_the_unit_interval() {
    let dir = tmp();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, scene(r#"aovs = ["normal", "depth", "object_id"]"#)).unwrap();
    let out = dir.path().join("img.png");
    ok(&raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]));
    assert_eq!(
        listing(dir.path()),
        [
            "img.depth.png",
            "img.normal.png",
            "img.object_id.png",
            "img.png",
            "s.toml"
        ]
    );
    let png = |name: &str| {
        image::open(dir.path().join(format!("img.{name}.png")))
            .unwrap()
            .to_rgb8()
    };
    // n·0.5 + 0.5 of +z: (0.5, 0.5, 1), quantised linearly.
    assert_eq!(png("normal").get_pixel(10, 10).0, [128, 128, 255]);
    // Depth over the largest depth (150, the plane): 15/150 at the centre.
    assert_eq!(png("depth").get_pixel(10, 10).0, [26; 3]);
    assert_eq!(png("depth").get_pixel(0, 0).0, [255; 3]);
    // The id over the highest id (2).
    assert_eq!(png("object_id").get_pixel(10, 10).0, [128; 3]);
    assert_eq!(png("object_id").get_pixel(0, 0).0, [255; 3]);
}

#[test]
fn an_exr_has_the_aovs_as_layers_with_the_pfm_s_values() {
    let dir = tmp();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, scene(&format!("samples = 4\n{ALL}"))).unwrap();
    let exr = dir.path().join("out.exr");
    let pfm = dir.path().join("out.pfm");
    for out in [&exr, &pfm] {
        ok(&raggio(&[
            "render",
            file.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]));
    }
    // No files beside an EXR: its layers are inside (the others are the PFM's).
    assert!(listing(dir.path())
        .iter()
        .all(|n| !n.ends_with(".exr") || n == "out.exr"));
    let image = exr::prelude::read_all_flat_layers_from_file(&exr).unwrap();
    let layer = &image.layer_data[0];
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    let mut want: Vec<&str> = vec![
        "B",
        "G",
        "R",
        "albedo.B",
        "albedo.G",
        "albedo.R",
        "depth.T",
        "normal.X",
        "normal.Y",
        "normal.Z",
        "object_id.I",
        "position.X",
        "position.Y",
        "position.Z",
        "uv.U",
        "uv.V",
    ];
    want.sort();
    assert_eq!(names, want);
    let channel = |name: &str| -> Vec<f32> {
        let c = layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .unwrap();
        c.sample_data.values_as_f32().collect()
    };
    for (name, channels) in [
        ("", ["R", "G", "B"].as_slice()),
        ("albedo", &["albedo.R", "albedo.G", "albedo.B"]),
        ("normal", &["normal.X", "normal.Y", "normal.Z"]),
        ("depth", &["depth.T"]),
        ("position", &["position.X", "position.Y", "position.Z"]),
        ("uv", &["uv.U", "uv.V"]),
        ("object_id", &["object_id.I"]),
    ] {
        let path = if name.is_empty() {
            pfm.clone()
        } else {
            dir.path().join(format!("out.{name}.pfm"))
        };
        let (px, _) = read_pfm(&path);
        for (k, ch) in channels.iter().enumerate() {
            let got = channel(ch);
            let want: Vec<f32> = px.iter().map(|p| p[k]).collect();
            assert_eq!(got, want, "{ch}");
        }
    }
}

#[test]
fn an_aov_file_that_is_an_input_is_refused_before_anything_is_written() {
    let dir = tmp();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, scene(r#"aovs = ["depth"]"#)).unwrap();
    // out.depth.pfm is the scene under another name.
    std::fs::hard_link(&file, dir.path().join("out.depth.pfm")).unwrap();
    let out = dir.path().join("out.pfm");
    let run = raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_failure(
        "an AOV file that is the scene",
        &run,
        &["out.depth.pfm", "which this render reads"],
    );
    assert_eq!(listing(dir.path()), ["out.depth.pfm", "s.toml"]);
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        scene(r#"aovs = ["depth"]"#)
    );
}

/// The number of passes of a summary line (`…, P passes × S spp = T spp, …`).
fn passes_of(stderr: &str) -> u32 {
    let rest = stderr.split(": 21×21, ").nth(1).expect(stderr);
    rest.split(" pass").next().unwrap().parse().expect(stderr)
}

#[test]
fn a_time_limited_render_is_the_render_of_as_many_passes() {
    let dir = tmp();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, scene("samples = 4")).unwrap();
    let timed = dir.path().join("timed.pfm");
    let start = Instant::now();
    let run = raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        timed.to_str().unwrap(),
        "--time-limit",
        "1",
    ]);
    let took = start.elapsed().as_secs_f64();
    ok(&run);
    let n = passes_of(&run.stderr());
    // A pass of this scene takes milliseconds: many passes, ending before the limit
    // (none is started that would end after it) plus the start and the write.
    assert!(n >= 2, "{}", run.stderr());
    assert!(
        (0.9..2.5).contains(&took),
        "took {took} s: {}",
        run.stderr()
    );
    assert!(
        run.stderr()
            .contains(&format!("{n} passes × 4 spp = {} spp", 4 * n)),
        "{}",
        run.stderr()
    );
    let fixed = dir.path().join("fixed.pfm");
    let count = n.to_string();
    let run = raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        fixed.to_str().unwrap(),
        "--passes",
        &count,
        "--threads",
        "1",
    ]);
    ok(&run);
    assert_eq!(passes_of(&run.stderr()), n);
    assert_eq!(
        std::fs::read(&timed).unwrap(),
        std::fs::read(&fixed).unwrap()
    );
    // One pass asked for is the plain render, byte for byte; two are another image.
    let plain = dir.path().join("plain.pfm");
    let one = dir.path().join("one.pfm");
    let two = dir.path().join("two.pfm");
    ok(&raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        plain.to_str().unwrap(),
    ]));
    ok(&raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        one.to_str().unwrap(),
        "--passes",
        "1",
    ]));
    ok(&raggio(&[
        "render",
        file.to_str().unwrap(),
        "-o",
        two.to_str().unwrap(),
        "--passes",
        "2",
    ]));
    assert_eq!(std::fs::read(&plain).unwrap(), std::fs::read(&one).unwrap());
    assert_ne!(std::fs::read(&plain).unwrap(), std::fs::read(&two).unwrap());
}

#[test]
fn bad_time_limits_and_passes_are_refused() {
    let scene = support::seed_scene("single-sphere.toml");
    let dir = tmp();
    let out = dir.path().join("o.png");
    for (flag, value) in [
        ("--time-limit", "0"),
        ("--time-limit", "-1"),
        ("--time-limit", "nan"),
        ("--time-limit", "inf"),
        ("--time-limit", "x"),
        ("--passes", "0"),
    ] {
        let arg = format!("{flag}={value}");
        let run = raggio(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            &arg,
        ]);
        assert_eq!(run.code(), Some(2), "{flag} {value}: {}", run.describe());
        assert!(run.stderr().contains(flag), "{}", run.describe());
        assert!(listing(dir.path()).is_empty());
    }
}
