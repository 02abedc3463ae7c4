//! Mitsuba 3's materials in scene files (issue 14): `conductor`, `roughconductor`,
//! `roughdielectric`, `plastic` load with Mitsuba's parameter names, bad keys give the
//! loader's errors, and the book's tracers shade them by the formulas.

use raggio::film::Film;
use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::{Scene, Syntax};

const IMAGE: &str = "[image]\nwidth = 4\nheight = 4\npixel_size = 0.5\n\n";

fn scene_with(material: &str, normal: [f64; 3]) -> String {
    format!(
        "{IMAGE}[[lights]]\ntype = \"directional\"\ndirection = [0, 0, -1]\nintensity = 2\n\n\
         [[objects]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [{}, {}, {}]\nmaterial = {material}\n",
        normal[0], normal[1], normal[2]
    )
}

fn parse(text: &str) -> Result<Scene, String> {
    Scene::parse(text, Syntax::Toml, "t.toml").map_err(|e| e.to_string())
}

fn render_text(text: &str) -> Film {
    let scene = parse(text).unwrap();
    render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film
}

#[test]
fn every_material_loads_with_mitsuba_names() {
    for m in [
        r#"{ type = "conductor" }"#,
        r#"{ type = "conductor", material = "Au" }"#,
        r#"{ type = "conductor", eta = [0.2, 0.9, 1.1], k = 3.9, specular_reflectance = 0.8 }"#,
        r#"{ type = "roughconductor", material = "Cu", alpha = 0.3, distribution = "ggx" }"#,
        r#"{ type = "roughconductor", material = "Al", alpha_u = 0.05, alpha_v = 0.4 }"#,
        r#"{ type = "roughdielectric", int_ior = "bk7", ext_ior = "air", alpha = 0.2 }"#,
        r#"{ type = "roughdielectric", int_ior = 1.33, specular_transmittance = [1, 0.9, 0.8] }"#,
        r#"{ type = "roughdielectric", int_ior = "Water Ice" }"#,
        r#"{ type = "plastic", diffuse_reflectance = [0.1, 0.27, 0.36], int_ior = 1.9 }"#,
        r#"{ type = "plastic", nonlinear = true, int_ior = "polypropylene" }"#,
    ] {
        parse(&scene_with(m, [0.0, 0.0, 1.0])).unwrap_or_else(|e| panic!("{m}: {e}"));
    }
}

#[test]
fn bad_keys_name_the_key() {
    for (m, key, words) in [
        (
            r#"{ type = "conductor", material = "Gold" }"#,
            "material",
            "unknown value",
        ),
        (
            r#"{ type = "conductor", material = "au" }"#,
            "material",
            "did you mean \"Au\"",
        ),
        (
            r#"{ type = "conductor", material = "Au", eta = 0.2 }"#,
            "eta",
            "not both",
        ),
        (r#"{ type = "conductor", eta = 0.2 }"#, "k", "missing key"),
        (r#"{ type = "conductor", k = [1, -1, 1] }"#, "k", "negative"),
        (
            r#"{ type = "roughconductor", alpha = 0.1, alpha_u = 0.2 }"#,
            "alpha_u",
            "not both",
        ),
        (
            r#"{ type = "roughconductor", alpha_u = 0.2 }"#,
            "alpha_v",
            "missing key",
        ),
        (
            r#"{ type = "roughconductor", alpha = -0.1 }"#,
            "alpha",
            "negative",
        ),
        (
            r#"{ type = "roughconductor", distribution = "beckmann" }"#,
            "distribution",
            "ggx",
        ),
        (
            r#"{ type = "roughdielectric", int_ior = "glas" }"#,
            "int_ior",
            "unknown value",
        ),
        (
            r#"{ type = "roughdielectric", ext_ior = 0 }"#,
            "ext_ior",
            "positive",
        ),
        (
            r#"{ type = "roughdielectric", int_ior = 1e9 }"#,
            "int_ior",
            "between",
        ),
        (
            r#"{ type = "plastic", nonlinear = 1 }"#,
            "nonlinear",
            "true or false",
        ),
        (
            r#"{ type = "plastic", roughness = 1 }"#,
            "roughness",
            "unknown",
        ),
    ] {
        let e = parse(&scene_with(m, [0.0, 0.0, 1.0])).unwrap_err();
        assert!(e.contains(key) && e.contains(words), "{m}: {e}");
        assert!(e.contains("t.toml"), "{e}");
    }
}

/// A plastic plane facing the camera, lit along its normal by a directional light of
/// irradiance E = 2: `L = ρ/(1 − Fdr(1/η)) / π · (1 − F0)² / η² · E` (the coating's
/// delta reflection goes back to the camera's side and, under `raycast`, is not
/// traced). From behind the plane is black (one-sided, as in Mitsuba).
#[test]
fn plastic_shades_by_its_formula_and_is_one_sided() {
    let eta: f64 = 1.5;
    let f0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
    // Fdr(1/η) by Egan and Hilgeman's fit (η < 1).
    let e = 1.0 / eta;
    let fdr = -1.4399 * e * e + 0.7099 * e + 0.6681 + 0.0636 / e;
    let rho = [0.2, 0.5, 0.8];
    let m = r#"{ type = "plastic", diffuse_reflectance = [0.2, 0.5, 0.8], int_ior = 1.5, ext_ior = 1.0 }"#;
    let film = render_text(&scene_with(m, [0.0, 0.0, 1.0]));
    let got = film.get(1, 1).to_array();
    for ch in 0..3 {
        let want =
            rho[ch] / (1.0 - fdr) / std::f64::consts::PI * (1.0 - f0).powi(2) / (eta * eta) * 2.0;
        assert!((got[ch] - want).abs() < 1e-6 * want, "{got:?} vs {want}");
    }
    let film = render_text(&scene_with(m, [0.0, 0.0, -1.0]));
    assert_eq!(film.get(1, 1).to_array(), [0.0; 3]);
}

/// A perfect mirror (`conductor` with Mitsuba's default `"none"`) facing the camera
/// under `whitted` reflects the background; `specular_reflectance` scales it.
#[test]
fn a_conductor_reflects_the_background_under_whitted() {
    let m = r#"{ type = "conductor", specular_reflectance = [0.5, 1, 0.25] }"#;
    let text = format!(
        "background = [0.2, 0.4, 0.8]\n[integrator]\ntype = \"whitted\"\n\n{}",
        scene_with(m, [0.0, 0.0, 1.0])
    );
    let got = render_text(&text).get(2, 2).to_array();
    let want = [0.1, 0.4, 0.2];
    for ch in 0..3 {
        assert!((got[ch] - want[ch]).abs() < 1e-6, "{got:?}");
    }
}

/// Rough glass lit from behind transmits (the light reaches the camera through it);
/// a rough metal lit from the front reflects, and nothing comes through it from behind.
#[test]
fn rough_glass_transmits_and_rough_metal_reflects() {
    let behind = |m: &str| {
        format!(
            "{IMAGE}[[lights]]\ntype = \"directional\"\ndirection = [0.1, 0, 1]\nintensity = 2\n\n\
             [[objects]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nmaterial = {m}\n"
        )
    };
    let glass = r#"{ type = "roughdielectric", alpha = 0.5 }"#;
    assert!(render_text(&behind(glass)).get(1, 1).to_array()[0] > 1e-3);
    let metal = r#"{ type = "roughconductor", material = "Au", alpha = 0.5 }"#;
    assert_eq!(render_text(&behind(metal)).get(1, 1).to_array(), [0.0; 3]);
    let front = render_text(&scene_with(metal, [0.0, 0.0, 1.0]))
        .get(1, 1)
        .to_array();
    // Gold: red above blue.
    assert!(front[0] > front[2] && front[2] > 0.0, "{front:?}");
}
