//! Display outputs (issue 15, point 6): `[image] exposure`, `tonemap` and `bit_depth`,
//! JPEG output, and the loader's errors for bad values; and the load's progress steps
//! (point 5).

use raggio::film::{Encoding, Film, ImageFormat, OutOfGamut, Tonemap, Transfer};
use raggio::scene::{LoadProgress, LoadStep, Scene, Syntax};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

const SCENE: &str = "[image]\nwidth = 2\nheight = 1\n{KEYS}\n[[objects]]\ntype = \"plane\"\n\
                     point = [0, 0, -10]\nnormal = [0, 0, 1]\n\
                     material = { type = \"flat\", color = [1, 1, 1] }\n";

fn encoding(keys: &str) -> Result<Encoding, String> {
    Scene::parse(&SCENE.replace("{KEYS}", keys), Syntax::Toml, "t.toml")
        .map(|s| s.encoding)
        .map_err(|e| e.to_string())
}

/// A 2×1 film of the two radiances, as 8-bit RGB decoded from the PNG.
fn png8(a: f32, b: f32, enc: &Encoding) -> Vec<u8> {
    let mut film = Film::new(2, 1).unwrap();
    film.pixels_mut()[0] = [a; 3];
    film.pixels_mut()[1] = [b; 3];
    let bytes = film.encode(ImageFormat::Png, enc).unwrap();
    image::load_from_memory(&bytes)
        .unwrap()
        .to_rgb8()
        .into_raw()
}

#[test]
fn the_defaults_are_the_old_encoding() {
    let e = encoding("").unwrap();
    assert_eq!(e, Encoding::default());
    assert_eq!(e.exposure, 0.0);
    assert_eq!(e.tonemap, Tonemap::Clamp);
    assert_eq!(e.bit_depth, 8);
    // Exposure 0 and `clamp` given explicitly change nothing either.
    assert_eq!(
        encoding("exposure = 0\ntonemap = \"clamp\"\nbit_depth = 8").unwrap(),
        Encoding::default()
    );
}

#[test]
fn exposure_and_operators_follow_their_formulas() {
    let lin = |keys: &str| Encoding {
        transfer: Transfer::Gamma(1.0),
        ..encoding(keys).unwrap()
    };
    // One stop doubles: 0.25 → 0.5 (128); clamp keeps 0.75 → 1.5 → 1.
    assert_eq!(
        png8(0.25, 0.75, &lin("exposure = 1")),
        [128, 128, 128, 255, 255, 255]
    );
    assert_eq!(
        png8(0.5, 2.0, &lin("exposure = -1")),
        [64, 64, 64, 255, 255, 255]
    );
    // Reinhard: 1 → 1/2, 3 → 3/4.
    assert_eq!(
        png8(1.0, 3.0, &lin("tonemap = \"reinhard\"")),
        [128, 128, 128, 191, 191, 191]
    );
    // ACES (Narkowicz): 1 → 2.54/3.16 = 0.8038 (205); 0.18 → 0.2666 (68).
    let aces = png8(1.0, 0.18, &lin("tonemap = \"aces\""));
    assert_eq!(aces, [205, 205, 205, 68, 68, 68]);
    // The operator follows the exposure: 0.5 exposed by one stop is Reinhard's 1 → 1/2.
    assert_eq!(
        png8(0.5, 0.5, &lin("tonemap = \"reinhard\"\nexposure = 1"))[0],
        128
    );
}

#[test]
fn float_outputs_stay_linear_radiance() {
    let mut film = Film::new(1, 1).unwrap();
    film.pixels_mut()[0] = [3.0, 0.5, 0.0];
    let plain = Encoding::default();
    let toned = Encoding {
        exposure: 2.0,
        tonemap: Tonemap::Aces,
        bit_depth: 16,
        out_of_gamut: OutOfGamut::Scale,
        ..plain
    };
    for f in [ImageFormat::Pfm, ImageFormat::Exr] {
        assert_eq!(
            film.encode(f, &plain).unwrap(),
            film.encode(f, &toned).unwrap(),
            "{f:?}"
        );
    }
}

#[test]
fn sixteen_bit_png_and_jpeg() {
    let mut film = Film::new(3, 2).unwrap();
    for (i, p) in film.pixels_mut().iter_mut().enumerate() {
        *p = [i as f32 / 5.0, 0.5, 1.0];
    }
    let enc = Encoding {
        transfer: Transfer::Gamma(1.0),
        bit_depth: 16,
        ..Encoding::default()
    };
    let png = film.encode(ImageFormat::Png, &enc).unwrap();
    let img = image::load_from_memory(&png).unwrap();
    assert_eq!(img.color(), image::ColorType::Rgb16);
    let px = img.to_rgb16();
    assert_eq!(px.get_pixel(1, 0).0, [13107, 32768, 65535]);
    assert_eq!(px.get_pixel(2, 1).0, [65535, 32768, 65535]);

    let jpg = film
        .encode(ImageFormat::Jpeg, &Encoding::default())
        .unwrap();
    assert_eq!(&jpg[..3], b"\xff\xd8\xff");
    let img = image::load_from_memory(&jpg).unwrap();
    assert_eq!((img.width(), img.height()), (3, 2));
    assert_eq!(
        ImageFormat::from_path(Path::new("a.JPG")),
        Some(ImageFormat::Jpeg)
    );
    assert_eq!(
        ImageFormat::from_path(Path::new("a.jpeg")),
        Some(ImageFormat::Jpeg)
    );
}

#[test]
fn bad_values_name_their_key() {
    let cases = [
        (
            "exposure = 65",
            "key `image.exposure`: must be between -64 and 64 stops, found 65",
        ),
        ("exposure = \"one\"", "key `image.exposure`"),
        (
            "tonemap = \"acse\"",
            "key `image.tonemap`: unknown value \"acse\" (did you mean \"aces\"?)",
        ),
        ("tonemap = 1", "key `image.tonemap`: expected a string"),
        (
            "bit_depth = 12",
            "key `image.bit_depth`: must be 8 or 16, found 12",
        ),
        (
            "bit_depth = 16.0",
            "key `image.bit_depth`: expected an integer",
        ),
    ];
    for (keys, want) in cases {
        let e = encoding(keys).expect_err(keys);
        assert!(e.contains(want), "{keys}: {e}");
        assert!(e.starts_with("t.toml:4:"), "{keys}: {e}");
    }
}

#[test]
fn a_load_reports_the_files_it_reads() {
    let steps: Arc<Mutex<Vec<String>>> = Arc::default();
    let seen = Arc::clone(&steps);
    let progress: LoadProgress = Arc::new(move |s: LoadStep<'_>| {
        let shown = match s {
            LoadStep::Reading(p) => format!("reading {}", p.file_name().unwrap().to_string_lossy()),
            LoadStep::Indexing { objects } => format!("indexing {objects}"),
        };
        seen.lock().unwrap().push(shown);
    });
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/mesh/files.toml");
    let scene = Scene::load_reporting(&path, &Default::default(), Some(&progress)).unwrap();
    let steps = steps.lock().unwrap().clone();
    assert_eq!(steps[0], "reading files.toml");
    assert!(steps.len() >= 3, "{steps:?}");
    // Every input is reported once, in the order read; the index comes last.
    let names: Vec<String> = scene
        .inputs
        .iter()
        .map(|p| format!("reading {}", p.file_name().unwrap().to_string_lossy()))
        .collect();
    assert_eq!(steps[..steps.len() - 1], names[..]);
    assert!(steps.last().unwrap().starts_with("indexing "), "{steps:?}");
}

#[test]
fn a_scene_is_read_from_a_stream_within_the_cap() {
    let text = SCENE.replace("{KEYS}", "");
    let s = Scene::read_reporting(text.as_bytes(), "<stdin>", &Default::default(), None).unwrap();
    assert_eq!(s.image.width, 2);
    let e = Scene::read_reporting(
        &b"[image]\nwidth = x\n"[..],
        "<stdin>",
        &Default::default(),
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("<stdin>:2:"), "{e}");
    let big = std::io::repeat(b' ').take(17 << 20);
    let e = Scene::read_reporting(big, "<stdin>", &Default::default(), None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("larger than the 16 MiB limit for scene files"),
        "{e}"
    );
}

use std::io::Read as _;
