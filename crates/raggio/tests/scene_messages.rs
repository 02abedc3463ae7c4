//! Messages about hostile scenes say what is wrong, where, and on one line (issue 12,
//! family 4): user text is escaped and cut short, numbers TOML cannot hold name their
//! key, a transform beyond the range of floats says so, and NFF errors name their line.

use raggio::scene::{Pos, Scene, SceneError, Syntax};

const IMAGE: &str = "[image]\nwidth = 4\nheight = 4\n\n";
const SPHERE: &str = "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n";
const FLAT: &str = "material = { type = \"flat\", color = [1, 1, 1] }\n";

fn toml_error(text: &str) -> SceneError {
    Scene::parse(text, Syntax::Toml, "t.toml").unwrap_err()
}

/// The message as printed, checked to be one line of printable text.
fn one_line(e: &SceneError) -> String {
    let s = e.to_string();
    assert!(
        !s.chars().any(char::is_control),
        "control character in {s:?}"
    );
    s
}

#[test]
fn a_material_name_cannot_forge_a_second_error_line() {
    let e = toml_error(&format!(
        "{IMAGE}[materials.\"red\\nerror: x.toml:1:1: forged\"]\ntype = \"flat\"\ncolor = [1, 0, 0]\n\
         {SPHERE}material = \"blue\\nerror: forged\\u001b[2J\\u0007\"\n"
    ));
    let s = one_line(&e);
    assert!(
        s.contains(r#"unknown material "blue\nerror: forged\u{1b}[2J\u{7}""#),
        "{s}"
    );
    assert!(
        s.contains(r#"defined: "red\nerror: x.toml:1:1: forged""#),
        "{s}"
    );
}

#[test]
fn keys_and_values_with_control_characters_are_escaped() {
    let e = toml_error(&format!(
        "{IMAGE}\"a\\u001b]0;title\\u0007\" = 1\n{SPHERE}{FLAT}"
    ));
    let s = one_line(&e);
    assert!(s.contains(r"key `image.a\u{1b}]0;title\u{7}`"), "{s}");
    let e = toml_error(&format!(
        "[image]\nwidth = 4\nheight = 4\nsampler = \"x\\r\\nerror: y\"\n{SPHERE}{FLAT}"
    ));
    let s = one_line(&e);
    assert!(s.contains(r#"unknown value "x\r\nerror: y""#), "{s}");
    // The same in JSON, whose keys may hold any character.
    let e = Scene::parse(
        "{\"image\": {\"width\": 4, \"height\": 4}, \"objects\": [], \"\\n\\u001b\": 1}",
        Syntax::Json,
        "t.json",
    )
    .unwrap_err();
    assert!(one_line(&e).contains(r"key `\n\u{1b}`"), "{e}");
}

#[test]
fn long_values_are_cut_with_their_length() {
    let typo = "q".repeat(1000);
    let e = toml_error(&format!(
        "{IMAGE}[materials.red]\ntype = \"flat\"\ncolor = [1, 0, 0]\n{SPHERE}material = \"{typo}\"\n"
    ));
    let s = one_line(&e);
    assert!(
        s.contains(&format!("\"{}…\" (1000 characters)", "q".repeat(100))),
        "{s}"
    );
    assert!(s.len() < 400, "{} bytes: {s}", s.len());
    // A long unknown key, a long unknown value, and many names defined.
    let e = toml_error(&format!("{IMAGE}{} = 1\n", "k".repeat(100_000)));
    let s = one_line(&e);
    assert!(s.contains("… (100006 characters)`"), "{s}");
    assert!(s.len() < 400, "{} bytes", s.len());
    let e = toml_error(&format!(
        "[image]\nwidth = 4\nheight = 4\nsampler = \"{}\"\n",
        "s".repeat(100_000)
    ));
    assert!(one_line(&e).len() < 600, "{e}");
    let mut text = IMAGE.to_owned();
    for i in 0..5000 {
        text += &format!("[materials.m{i}]\ntype = \"flat\"\ncolor = [1, 0, 0]\n");
    }
    let e = toml_error(&format!("{text}{SPHERE}material = \"blue\"\n"));
    let s = one_line(&e);
    assert!(s.ends_with(", … (5000 in all)"), "{s}");
    assert!(s.len() < 400, "{} bytes", s.len());
}

#[test]
fn numbers_toml_cannot_hold_name_their_key() {
    let cases = [
        (
            "radius = 1e309",
            "objects[0].radius",
            10,
            "number out of range for a 64-bit float",
        ),
        (
            "radius = -1.5e400",
            "objects[0].radius",
            10,
            "number out of range for a 64-bit float",
        ),
        (
            "radius = 1180591620717411303424",
            "objects[0].radius",
            10,
            "integer beyond the 64-bit range",
        ),
        (
            "radius = 0x1_0000_0000_0000_0000",
            "objects[0].radius",
            10,
            "integer beyond the 64-bit range",
        ),
        (
            "radius = 1979-05-27",
            "objects[0].radius",
            10,
            "a date-time, expected a number",
        ),
        (
            "radius = 1979-05-27 07:32:00",
            "objects[0].radius",
            10,
            "a date-time, expected a number",
        ),
        (
            "radius = 07:32:00",
            "objects[0].radius",
            10,
            "a date-time, expected a number",
        ),
        (
            "center = [0, 0, 1e999]",
            "objects[0].center[2]",
            17,
            "number out of range for a 64-bit float",
        ),
        (
            "material = { type = \"matte\", color = [1, 1, 1], kd = 9e999 }",
            "objects[0].material.kd",
            54,
            "number out of range",
        ),
        // Not out of range: malformed, still "invalid number".
        ("radius = 1__0", "objects[0].radius", 10, "invalid number"),
    ];
    for (line, key, column, what) in cases {
        let text =
            format!("{IMAGE}[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\n{line}\n{FLAT}");
        // `center` is given twice when the case sets it: drop the default.
        let text = if line.starts_with("center") {
            text.replacen("center = [0, 0, 0]\n", "", 1)
        } else if line.starts_with("material") {
            text.replace(FLAT, "radius = 1\n")
        } else {
            text
        };
        let e = toml_error(&text);
        let s = one_line(&e);
        assert_eq!(e.key.as_deref(), Some(key), "{line}: {s}");
        assert!(e.message.contains(what), "{line}: {s}");
        assert_eq!(e.pos.map(|p| p.column), Some(column), "{line}: {s}");
    }
    // Found even when the file is wrong again further on.
    let e = toml_error(&format!(
        "{IMAGE}{SPHERE}{FLAT}[[objects]]\nradius = 1e400\n[[objects]]\nradius = = 2\n"
    ));
    assert_eq!(e.key.as_deref(), Some("objects[1].radius"), "{e}");
}

#[test]
fn json_numbers_beyond_floats_name_their_key() {
    let e = Scene::parse(
        "{\"image\": {\"width\": 4, \"height\": 4},\n \"objects\": [{\"radius\": -2E+400}]}",
        Syntax::Json,
        "t.json",
    )
    .unwrap_err();
    assert_eq!(e.key.as_deref(), Some("objects[0].radius"), "{e}");
    assert_eq!(
        e.pos,
        Some(Pos {
            line: 2,
            column: 25
        }),
        "{e}"
    );
    assert!(
        e.message.contains("number out of range for a 64-bit float"),
        "{e}"
    );
    let e = Scene::parse(
        "{\"image\": {\"width\": 4, \"height\": 1180591620717411303424}, \"objects\": []}",
        Syntax::Json,
        "t.json",
    )
    .unwrap_err();
    assert_eq!(e.key.as_deref(), Some("image.height"), "{e}");
    assert!(e.message.contains("must be between 1 and"), "{e}");
}

#[test]
fn transforms_beyond_the_range_of_floats_say_so() {
    let transform = |ops: &str| toml_error(&format!("{IMAGE}{SPHERE}{FLAT}transform = [{ops}]\n"));
    // Every number is within the scene range (at most 1e30 in magnitude), so a
    // transform overflows only as a composite: eleven scales of 1e30 are 1e330.
    let e = transform("{ scale = 1e300 }");
    assert_eq!(
        e.key.as_deref(),
        Some("objects[0].transform[0].scale"),
        "{e}"
    );
    assert!(e.message.contains("at most 1e30"), "{e}");
    let e = transform(&["{ scale = 1e30 }"; 11].join(", "));
    assert!(e.message.contains("the transform overflows"), "{e}");
    assert!(!e.message.contains("determinant ≈ 0"), "{e}");
    // Five scales of 1e-30: the matrix (1e-150) and its inverse are fine, the
    // determinant (1e-450) is not; eleven make the inverse overflow.
    let e = transform(&["{ scale = 1e-30 }"; 5].join(", "));
    assert!(e.message.contains("the transform underflows"), "{e}");
    let e = transform(&["{ scale = 1e-30 }"; 11].join(", "));
    assert!(e.message.contains("the transform overflows"), "{e}");
    // The operation where a value becomes infinite is named.
    let e = transform(&format!(
        "{{ translate = [1e30, 0, 0] }}, {}, {{ rotate_x = 10 }}",
        ["{ scale = 1e30 }"; 10].join(", ")
    ));
    assert!(
        e.key
            .as_deref()
            .is_some_and(|k| k.starts_with("objects[0].transform[")),
        "{e}"
    );
    assert!(e.message.contains("overflows"), "{e}");
    // A huge but fine scale, and a really singular transform, as before.
    assert!(Scene::parse(
        &format!("{IMAGE}{SPHERE}{FLAT}transform = [{{ scale = 1e30 }}]\n"),
        Syntax::Toml,
        "t"
    )
    .is_ok());
    let e = transform("{ shear = { xy = 1, yx = 1 } }");
    assert!(e.message.contains("singular"), "{e}");
}

#[test]
fn nff_errors_name_their_line() {
    let nff = |text: &str| Scene::parse(text, Syntax::Nff, "t.nff").unwrap_err();
    let at = |e: &SceneError| e.pos.map(|p| (p.line, p.column));
    // No viewpoint: at the first entity, not at 1:1.
    let e = nff("# comment\n\n  s 0 0 0 1\n");
    assert_eq!(at(&e), Some((3, 3)), "{e}");
    // Lines ended by a lone CR, as on classic Mac OS.
    let e = nff(
        "# c\rv\rfrom 0 0 0\rat 0 0 1\rup 0 1 0\rangle 45\rhither 1\rresolution 4 4\rs 0 0 x 1\r",
    );
    assert_eq!(at(&e), Some((9, 7)), "{e}");
    // A column far along a long line.
    let view = "v from 0 -5 0 at 0 0 0 up 0 0 1 angle 40 hither 1 resolution 4 4 ";
    let e = nff(&format!("{view}{}q", "s 0 0 0 1 ".repeat(1000)));
    assert_eq!(at(&e), Some((1, view.len() + 10_001)), "{e}");
    // A polygon vertex beyond the range of scene numbers: its line, and not "collinear".
    let e = nff(&format!(
        "{}\np 3\n0 0 0\n1e39 0 0\n0 1 0\n",
        view.trim_end()
    ));
    assert_eq!(at(&e).map(|p| p.0), Some(4), "{e}");
    assert!(e.message.contains("1e30"), "{e}");
    assert!(!e.message.contains("collinear"), "{e}");
}
