//! `raggio explain`: its text for a seed pixel, its errors, and the cross-section SVG.

use support::{assert_failure, command, exec, listing, seed_scene, tmp, Run};

mod support;

fn run(args: &[&str]) -> Run {
    let mut c = command(args);
    c.stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    exec(c)
}

#[test]
fn a_seed_pixel_is_explained_step_by_step() {
    let scene = seed_scene("multiple-objects-lit.toml");
    let r = run(&["explain", scene.to_str().unwrap(), "--pixel", "100,50"]);
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    let out = r.stdout();
    // The yellow sphere's roots 100 ∓ √(60² − 19.5² − 0.5²) and the red one's
    // 100 ∓ √(80² − 74.5² − 0.5²), by the quadratic formula; the plane's t = y + 100.
    let yellow = (3600.0f64 - 19.5 * 19.5 - 0.25).sqrt();
    let red = (6400.0f64 - 74.5 * 74.5 - 0.25).sqrt();
    let t = |x: f64| format!("{x:.6}");
    for needle in [
        "one sample, at the pixel centre".to_owned(),
        "view plane: (x, y) = (0.5, 49.5)".to_owned(),
        "primary ray: origin (0.5, 49.5, 100), direction (0, 0, -1)".to_owned(),
        format!(
            "object 0 (sphere): roots t = {}, {}: hit at t = {} (farther than the nearest)",
            t(100.0 - red),
            t(100.0 + red),
            t(100.0 - red)
        ),
        format!(
            "object 1 (sphere): roots t = {}, {}: hit at t = {} (the nearest)",
            t(100.0 - yellow),
            t(100.0 + yellow),
            t(100.0 - yellow)
        ),
        "object 2 (plane): root t = 149.5: hit at t = 149.5 (farther than the nearest)".to_owned(),
        format!(
            "nearest hit: object 1 (sphere) at t = {}",
            t(100.0 - yellow)
        ),
        "material 2: matte, color cd = (1, 1, 0), ka = 0.25, kd = 0.75".to_owned(),
        "ambient: ka·cd·La = 0.25·(1, 1, 0)·(0.2, 0.2, 0.2) = (0.05, 0.05, 0)".to_owned(),
        "light 0 (point): wi = ".to_owned(),
        "shadow ray: origin (0.5, 49.5, ".to_owned(),
        "nothing blocks it".to_owned(),
        "diffuse: kd·cd/π·E·cos θ = ".to_owned(),
    ] {
        assert!(out.contains(&needle), "no {needle:?} in\n{out}");
    }
    // The explained radiance is the renderer's.
    let explained = out
        .lines()
        .find_map(|l| l.strip_prefix("  radiance: "))
        .expect("a radiance line");
    let rendered = out
        .lines()
        .find_map(|l| l.strip_prefix("pixel radiance (the renderer's, this one sample): "))
        .expect("the renderer's line");
    assert_eq!(explained, rendered);
}

#[test]
fn misses_and_shadows_are_explained() {
    let flat = seed_scene("multiple-objects.toml");
    // The top-left corner: above the spheres, the plane's t = y + 100 = 199.5.
    let r = run(&["explain", flat.to_str().unwrap(), "--pixel", "0,0"]);
    let out = r.stdout();
    assert!(
        out.contains("object 0 (sphere): no real root (discriminant < 0): miss"),
        "{out}"
    );
    assert!(out.contains("flat: the colour itself"), "{out}");
    // Left of the red sphere, its shadow from the light at (100, 100, 200) falls on the
    // plane.
    let lit = seed_scene("multiple-objects-lit.toml");
    let r = run(&["explain", lit.to_str().unwrap(), "--pixel", "40,150"]);
    let out = r.stdout();
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    assert!(out.contains("nearest hit: object 2 (plane)"), "{out}");
    assert!(out.contains("blocked by object 0 at t = "), "{out}");
    assert!(out.contains("in shadow: nothing"), "{out}");
}

#[test]
fn bad_pixels_are_one_line_errors() {
    let scene = seed_scene("single-sphere.toml");
    let s = scene.to_str().unwrap();
    for (pixel, needles) in [
        ("200,0", &["--pixel 200,0", "outside the 200×200 image"][..]),
        ("0,200", &["--pixel 0,200", "outside"][..]),
        ("2x3", &["--pixel 2x3", "expected X,Y"][..]),
        ("-1,3", &["--pixel -1,3", "expected X,Y"][..]),
        ("1,2,3", &["--pixel 1,2,3", "expected X,Y"][..]),
        ("", &["expected X,Y"][..]),
    ] {
        let arg = format!("--pixel={pixel}");
        let r = run(&["explain", s, &arg]);
        assert_failure(pixel, &r, needles);
        assert!(r.stdout.is_empty());
    }
    let d = tmp();
    let svg = d.path().join("missing/x.svg");
    let r = run(&[
        "explain",
        s,
        "--pixel",
        "1,1",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_failure("svg dir", &r, &["--svg", "does not exist"]);
}

/// An element's name and attributes.
type Element = (String, Vec<(String, String)>);

/// The elements of a well-formed XML document, as `(name, attributes)`, or an error:
/// tags must nest and close, attributes be quoted; comments and the declaration are
/// skipped. Enough XML for what `explain` writes.
fn elements(text: &str) -> Result<Vec<Element>, String> {
    let mut out = Vec::new();
    let mut open: Vec<String> = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find('<') {
        if !open.is_empty() || !rest[..i].trim().is_empty() {
            // Text is allowed inside elements only.
            if open.is_empty() {
                return Err(format!("text outside the root: {:?}", &rest[..i]));
            }
        }
        rest = &rest[i..];
        if let Some(r) = rest.strip_prefix("<!--") {
            let end = r.find("-->").ok_or("an unclosed comment")?;
            rest = &r[end + 3..];
            continue;
        }
        if let Some(r) = rest.strip_prefix("<?") {
            let end = r.find("?>").ok_or("an unclosed declaration")?;
            rest = &r[end + 2..];
            continue;
        }
        let end = rest.find('>').ok_or("an unclosed tag")?;
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            match open.pop() {
                Some(o) if o == name.trim() => {}
                o => return Err(format!("</{name}> closes {o:?}")),
            }
            continue;
        }
        let empty = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let (name, mut attrs) = tag.split_once(' ').unwrap_or((tag, ""));
        let mut parsed = Vec::new();
        loop {
            attrs = attrs.trim_start();
            if attrs.is_empty() {
                break;
            }
            let (key, after) = attrs
                .split_once("=\"")
                .ok_or(format!("attribute in {tag}"))?;
            let (value, after) = after.split_once('"').ok_or(format!("quote in {tag}"))?;
            if value.contains('<') {
                return Err(format!("`<` in an attribute of {tag}"));
            }
            parsed.push((key.trim().to_owned(), value.to_owned()));
            attrs = after;
        }
        if !empty {
            open.push(name.to_owned());
        }
        out.push((name.to_owned(), parsed));
    }
    if !open.is_empty() {
        return Err(format!("unclosed {open:?}"));
    }
    Ok(out)
}

fn attr<'a>(e: &'a Element, key: &str) -> Option<&'a str> {
    e.1.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

#[test]
fn the_cross_section_is_well_formed_svg_with_the_seed_objects() {
    let d = tmp();
    let svg = d.path().join("section.svg");
    let scene = seed_scene("multiple-objects-lit.toml");
    let r = run(&[
        "explain",
        scene.to_str().unwrap(),
        "--pixel",
        "100,50",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    assert!(r.stdout().contains("cross-section written to"));
    // Only the SVG: no temporary file left beside it.
    assert_eq!(listing(d.path()), ["section.svg"]);
    let text = std::fs::read_to_string(&svg).unwrap();
    let els = elements(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(els[0].0, "svg");
    assert_eq!(attr(&els[0], "xmlns"), Some("http://www.w3.org/2000/svg"));
    let view: Vec<f64> = attr(&els[0], "viewBox")
        .unwrap()
        .split(' ')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        view.len() == 4 && view[2] > 0.0 && view[3] > 0.0,
        "{view:?}"
    );
    let class = |c: &str| {
        els.iter()
            .filter(|e| attr(e, "class") == Some(c))
            .collect::<Vec<_>>()
    };
    // The plane x = 0.5 cuts both spheres: circles of radius √(r² − 0.5²) about
    // their centres, drawn at depth 100 (the distance from the view plane) and at
    // heights −25 − 49.5 and 30 − 49.5 from the ray (y down in SVG).
    let circles = class("object");
    let spheres: Vec<_> = circles.iter().filter(|e| e.0 == "circle").collect();
    assert_eq!(spheres.len(), 2, "{text}");
    for (e, (cy, r)) in spheres.iter().zip([(74.5, 80.0f64), (19.5, 60.0f64)]) {
        let num = |k| attr(e, k).unwrap().parse::<f64>().unwrap();
        assert!((num("cx") - 100.0).abs() < 1e-9, "{e:?}");
        assert!((num("cy") - cy).abs() < 1e-9, "{e:?}");
        assert!((num("r") - (r * r - 0.25).sqrt()).abs() < 1e-9, "{e:?}");
    }
    // The plane (y + z = 0) is a line of slope 1 in (depth, height): through the
    // point at depth 149.5 on the ray.
    let planes: Vec<_> = circles.iter().filter(|e| e.0 == "line").collect();
    assert_eq!(planes.len(), 1, "{text}");
    let p = |k| attr(planes[0], k).unwrap().parse::<f64>().unwrap();
    let (x1, y1, x2, y2) = (p("x1"), p("y1"), p("x2"), p("y2"));
    let at = y1 + (149.5 - x1) * (y2 - y1) / (x2 - x1);
    assert!(
        at.abs() < 1e-6,
        "the plane's line misses the hit at depth 149.5: {at}"
    );
    assert_eq!(class("view-plane").len(), 1);
    assert_eq!(class("ray primary").len(), 1);
    assert_eq!(class("hit").len(), 1);
    assert_eq!(attr(class("hit")[0], "data-object"), Some("1"));
    assert_eq!(class("ray shadow").len(), 1);
}

#[test]
fn scenes_beyond_the_seed_degrade_to_notes() {
    let d = tmp();
    let svg = d.path().join("shapes.svg");
    let scene = support::repo().join("scenes/book/geometry-shapes.toml");
    let r = run(&[
        "explain",
        scene.to_str().unwrap(),
        "--pixel",
        "200,150",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    assert!(
        r.stdout().contains("roots not explained in detail"),
        "{}",
        r.stdout()
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    elements(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert!(text.contains("only spheres and planes are cut"), "{text}");
    // A pinhole camera: its eye and view plane are drawn.
    let scene = support::repo().join("scenes/book/cameras-pinhole.toml");
    let r = run(&[
        "explain",
        scene.to_str().unwrap(),
        "--pixel",
        "200,150",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    assert!(r.stdout().contains("camera: pinhole at"), "{}", r.stdout());
    let text = std::fs::read_to_string(&svg).unwrap();
    let els = elements(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    for class in ["eye", "view-plane", "ray primary", "hit"] {
        assert!(
            els.iter().any(|e| attr(e, "class") == Some(class)),
            "no {class} in\n{text}"
        );
    }
    // Glass under Whitted tracing: the tree of reflected and transmitted rays.
    let scene = support::repo().join("scenes/book/materials-transparent.toml");
    let r = run(&[
        "explain",
        scene.to_str().unwrap(),
        "--pixel",
        "200,150",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(r.code(), Some(0), "{}", r.describe());
    let out = r.stdout();
    assert!(
        out.contains("    transmitted ray (depth 1): origin"),
        "{out}"
    );
    assert!(
        out.contains("      reflected ray (depth 2): origin"),
        "{out}"
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    let els = elements(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    for class in ["ray reflected", "ray transmitted"] {
        assert!(
            els.iter().any(|e| attr(e, "class") == Some(class)),
            "no {class} in\n{text}"
        );
    }
}
