//! Lights and integrators (RTFGU ch. 17–18) against analytic truths computed here: the
//! white furnace, a disk light's irradiance, a light-tight box, ambient occlusion on an
//! open plane and in a corner, and the soft-shadow penumbra.

use raggio::film::Film;
use raggio::render::{render, Flow, RenderOptions};
use raggio::scene::{Scene, Syntax};
use std::f64::consts::PI;

fn render_text(text: &str) -> Film {
    let scene = Scene::parse(text, Syntax::Toml, "test.toml").unwrap();
    render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film
}

/// A camera at height `y` looking straight down (image x = world x, image up = −z).
fn camera_down(y: f64) -> String {
    format!("[camera]\neye = [0.0, {y:?}, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, -1.0]\n")
}

#[test]
fn white_furnace_is_one_everywhere() {
    // A white kd = 1 sphere inside a uniform environment of radiance 1 reflects exactly
    // what arrives: radiance 1 on the sphere, 1 off it. Cosine sampling makes every
    // sample 1 up to rounding (a convex object never shadows itself).
    for (integrator, samples) in [("raycast", 1), ("area_lighting", 3)] {
        let film = render_text(&format!(
            r#"
            [image]
            width = 24
            height = 24
            pixel_size = 0.1
            samples = 2
            [integrator]
            type = "{integrator}"
            [[lights]]
            type = "environment"
            color = [1.0, 1.0, 1.0]
            samples = {samples}
            [[objects]]
            type = "sphere"
            center = [0.0, 0.0, 0.0]
            radius = 1.0
            material = {{ type = "matte", color = [1.0, 1.0, 1.0], kd = 1.0 }}
            "#
        ));
        for px in film.pixels() {
            for ch in px {
                assert!((f64::from(*ch) - 1.0).abs() < 1e-6, "{integrator}: {px:?}");
            }
        }
    }
}

#[test]
fn furnace_with_a_coloured_map_sees_the_map_on_misses() {
    // A 2×1 map (left half red, right half blue) seen by rays along −z: u = ½ is the
    // boundary, so pixels see a mix; with no object every pixel is that lookup exactly.
    let dir = std::env::temp_dir().join(format!("raggio-env-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut film = Film::new(2, 1).unwrap();
    film.pixels_mut()[0] = [2.0, 0.0, 0.0];
    film.pixels_mut()[1] = [0.0, 0.0, 4.0];
    std::fs::write(
        dir.join("env.exr"),
        film.encode(raggio::film::ImageFormat::Exr, &Default::default())
            .unwrap(),
    )
    .unwrap();
    let text = r#"
        [image]
        width = 2
        height = 2
        [[lights]]
        type = "environment"
        image = "env.exr"
        intensity = 0.5
        [[objects]]
        type = "sphere"
        center = [100.0, 0.0, 0.0]
        radius = 1.0
        material = { type = "matte", color = [1.0, 1.0, 1.0] }
        "#;
    let source = raggio::scene::Source::new("env.toml", dir.clone());
    let scene = Scene::parse_source(text, Syntax::Toml, &source).unwrap();
    let out = render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film;
    // Direction (0, 0, −1): u = ½, halfway between the texel centres: (1, 0, 2) · 0.5.
    for px in out.pixels() {
        assert_eq!(*px, [0.5, 0.0, 1.0]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn disk_light_irradiance_matches_the_analytic_form() {
    // A white kd = 1 floor under a downward disk of radius R at height h: the point
    // below the centre receives E = L π R² / (h² + R²), and reflects E / π.
    let (h, r, l) = (2.0, 1.5, 3.0);
    let film = render_text(&format!(
        r#"
        [image]
        width = 1
        height = 1
        pixel_size = 1e-4
        samples = 64
        {camera}
        [integrator]
        type = "area_lighting"
        [[lights]]
        type = "area"
        intensity = {l:?}
        samples = 1024
        shape = {{ type = "disk", center = [0.0, {h:?}, 0.0], normal = [0.0, -1.0, 0.0], radius = {r:?} }}
        [[objects]]
        type = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 0.0]
        material = {{ type = "matte", color = [1.0, 1.0, 1.0] }}
        "#,
        camera = camera_down(1.0)
    ));
    let want = l * PI * r * r / (h * h + r * r) / PI;
    let got = f64::from(film.pixels()[0][0]);
    // 65 536 samples of a bounded estimator: well under 1 % standard error.
    assert!((got - want).abs() < 0.01 * want, "{got} vs {want}");
}

/// Six rectangles enclosing [−1, 1]³, outward normals, with `skip` left out.
fn box_walls(skip: Option<usize>) -> String {
    let walls = [
        ("[-1.0, -1.0, -1.0]", "[0.0, 0.0, 2.0]", "[2.0, 0.0, 0.0]"), // floor, −y
        ("[-1.0, 1.0, -1.0]", "[2.0, 0.0, 0.0]", "[0.0, 0.0, 2.0]"),  // ceiling, +y
        ("[-1.0, -1.0, -1.0]", "[0.0, 2.0, 0.0]", "[0.0, 0.0, 2.0]"), // −x
        ("[1.0, -1.0, -1.0]", "[0.0, 0.0, 2.0]", "[0.0, 2.0, 0.0]"),  // +x
        ("[-1.0, -1.0, -1.0]", "[2.0, 0.0, 0.0]", "[0.0, 2.0, 0.0]"), // −z
        ("[-1.0, -1.0, 1.0]", "[0.0, 2.0, 0.0]", "[2.0, 0.0, 0.0]"),  // +z
    ];
    let mut s = String::new();
    for (i, (p0, a, b)) in walls.iter().enumerate() {
        if Some(i) == skip {
            continue;
        }
        s += &format!(
            "[[objects]]\ntype = \"rectangle\"\np0 = {p0}\na = {a}\nb = {b}\nmaterial = \"wall\"\n"
        );
    }
    s
}

fn box_scene(skip: Option<usize>) -> Film {
    render_text(&format!(
        r#"
        [image]
        width = 16
        height = 16
        pixel_size = 0.1
        samples = 4
        {camera}
        [integrator]
        type = "area_lighting"
        [materials.wall]
        type = "matte"
        color = [0.5, 0.5, 0.5]
        ka = 0.5
        [[lights]]
        type = "ambient"
        intensity = 0.25
        [[lights]]
        type = "point"
        position = [0.3, 3.0, 0.2]
        intensity = 100.0
        [[lights]]
        type = "area"
        intensity = 10.0
        samples = 8
        shape = {{ type = "rectangle", p0 = [-2.0, 4.0, -2.0], a = [4.0, 0.0, 0.0], b = [0.0, 0.0, 4.0] }}
        {walls}
        "#,
        camera = camera_down(0.5),
        walls = box_walls(skip)
    ))
}

#[test]
fn no_light_leaks_into_a_closed_box() {
    // Inside the box only the ambient term remains: cd · La · ka, exactly.
    let want = (0.5f64 * 0.25 * 0.5) as f32;
    for px in box_scene(None).pixels() {
        assert_eq!(*px, [want; 3]);
    }
    // Without the ceiling the same floor is lit: the test can see light.
    let open = box_scene(Some(1));
    assert!(open.pixels().iter().all(|p| p[0] > 2.0 * want));
}

fn ao_scene(wall: bool, samples: u32, distance: &str) -> Film {
    let wall = if wall {
        "[[objects]]\ntype = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\nmaterial = \"m\"\n"
    } else {
        ""
    };
    render_text(&format!(
        r#"
        [image]
        width = 8
        height = 1
        pixel_size = 0.25
        samples = {samples}
        {camera}
        [materials.m]
        type = "matte"
        color = [1.0, 1.0, 1.0]
        ka = 1.0
        kd = 0.0
        [[lights]]
        type = "ambient_occlusion"
        intensity = 0.8
        min_amount = 0.25
        samples = 16
        {distance}
        [[objects]]
        type = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 0.0]
        material = "m"
        {wall}
        "#,
        camera = camera_down(1.0)
    ))
}

#[test]
fn ambient_occlusion_open_plane_gets_full_ambient() {
    // Nothing above the plane: every occlusion ray escapes, La exactly.
    for px in ao_scene(false, 4, "").pixels() {
        assert_eq!(*px, [0.8f32; 3]);
    }
}

#[test]
fn ambient_occlusion_darkens_a_corner() {
    // An infinite wall x = 0 on the floor: from any floor point every direction with
    // d_x < 0 rises into the wall, so exactly half of the cosine-weighted hemisphere is
    // blocked, and La (½ + ½ min_amount) = 0.8 · 0.625 = 0.5 on both sides.
    // 4096 rays per pixel: σ = 0.8 · 0.75 · 0.5 / 64 ≈ 0.005.
    let film = ao_scene(true, 256, "");
    for c in 0..8 {
        let v = film.get(c, 0).r;
        assert!((v - 0.5).abs() < 0.025, "pixel {c}: {v}");
    }
}

#[test]
fn ambient_occlusion_distance_limits_the_corner() {
    // Blockers count only within 0.5: a point at x ≥ 0.5 from the wall meets it no
    // nearer than x, so it gets full ambient exactly; nearer points get less.
    let film = ao_scene(true, 64, "distance = 0.5");
    let row: Vec<f64> = (4..8).map(|c| film.get(c, 0).r).collect();
    assert_eq!(row[2..], [0.8f32 as f64; 2], "{row:?}");
    assert!(row[0] < row[1] && row[1] < 0.8 && row[0] > 0.5, "{row:?}");
}

fn penumbra_row(integrator: &str, blocker: bool) -> Vec<f64> {
    let blocker = if blocker {
        r#"
        [[objects]]
        type = "rectangle"
        p0 = [-10.0, 2.0, -10.0]
        a = [10.0, 0.0, 0.0]
        b = [0.0, 0.0, 20.0]
        material = { type = "matte", color = [1.0, 1.0, 1.0] }
        "#
    } else {
        ""
    };
    // A square light of width 2 at height 4 over x ∈ [−1, 1]; a blocker at height 2
    // covering x < 0. A floor point at x sees the light points lx > −x: umbra for x < −1,
    // full light for x > 1, a penumbra between whose brightness grows with x.
    let film = render_text(&format!(
        r#"
        [image]
        width = 16
        height = 1
        pixel_size = 0.25
        samples = 16
        sampler = "regular"
        {camera}
        [integrator]
        type = "{integrator}"
        [[lights]]
        type = "area"
        intensity = 5.0
        samples = 256
        shape = {{ type = "rectangle", p0 = [-1.0, 4.0, -1.0], a = [2.0, 0.0, 0.0], b = [0.0, 0.0, 2.0] }}
        {blocker}
        [[objects]]
        type = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 0.0]
        material = {{ type = "matte", color = [1.0, 1.0, 1.0] }}
        "#,
        camera = camera_down(1.0)
    ));
    (0..16).map(|c| film.get(c, 0).r).collect()
}

#[test]
fn soft_shadow_penumbra_is_monotonic() {
    // Pixel c covers floor x ∈ [−2 + c/4, −2 + (c+1)/4]. Dividing by the same render
    // without the blocker (the same samples: every pixel's stream is seeded by its index)
    // leaves the visible fraction of the light's irradiance, which must be 0 in the
    // umbra, 1 in full light and rise through the penumbra.
    let soft = penumbra_row("area_lighting", true);
    let open = penumbra_row("area_lighting", false);
    let frac: Vec<f64> = soft.iter().zip(&open).map(|(s, o)| s / o).collect();
    for &v in &frac[..4] {
        assert_eq!(v, 0.0, "{frac:?}");
    }
    for &v in &frac[4..12] {
        assert!(v > 0.0 && v < 1.0, "{frac:?}");
    }
    for &v in &frac[12..] {
        assert_eq!(v, 1.0, "{frac:?}");
    }
    for w in frac[3..13].windows(2) {
        assert!(w[1] > w[0], "{frac:?}");
    }
    // Ray casting lights from the light's centre only: a hard shadow, no penumbra.
    let hard = penumbra_row("raycast", true);
    assert!(hard[..8].iter().all(|&v| v == 0.0), "{hard:?}");
    assert!(hard[8..].iter().all(|&v| v > 0.0), "{hard:?}");
}

#[test]
fn book_scenes_load_with_their_lights() {
    use raggio::light::Light;
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book");
    let area = Scene::load(&dir.join("lights-area.toml")).unwrap();
    let areas = area
        .world
        .lights
        .iter()
        .filter(|l| matches!(l, Light::Area(_)));
    assert_eq!(areas.count(), 3);
    // Each area light adds its visible, emissive shape as an object.
    assert_eq!(area.world.objects().len(), 4 + 3);
    let env = Scene::load(&dir.join("lights-environment.toml")).unwrap();
    assert!(env.world.environment.as_ref().unwrap().image.is_some());
    let ao = Scene::load(&dir.join("lights-ambient-occlusion.toml")).unwrap();
    assert_eq!(ao.world.ambient_occlusion.unwrap().samples, 8);
}

/// The radiance a white-matte floor point at (1, 0, 0) reflects from a sphere of radius
/// `r` at (0, 1, 0) emitting `L`, declared as `light` (a `[[lights]]` or `[[objects]]`
/// entry), under `integrator`.
fn floor_under_a_sphere(integrator: &str, light: &str) -> f64 {
    let film = render_text(&format!(
        r#"
        [image]
        width = 1
        height = 1
        pixel_size = 1e-4
        samples = 1024
        [camera]
        eye = [1.0, 0.5, 0.0]
        look_at = [1.0, 0.0, 0.0]
        up = [0.0, 0.0, -1.0]
        [integrator]
        type = "{integrator}"
        {light}
        [[objects]]
        type = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 0.0]
        material = {{ type = "matte", color = [1.0, 1.0, 1.0] }}
        "#
    ));
    f64::from(film.pixels()[0][0])
}

#[test]
fn an_emitting_sphere_lights_the_floor_as_an_area_light_does() {
    // A sphere wholly above the horizon lights a point as a point source of equal
    // power at its centre: E = L π r² cos α / D², here D² = 2 and cos α = 1/√2; the
    // white floor reflects E / π.
    let (r, l) = (0.25, 4.0);
    let want = l * r * r * std::f64::consts::FRAC_1_SQRT_2 / 2.0;
    let object = format!(
        r#"
        [[objects]]
        type = "sphere"
        center = [0.0, 1.0, 0.0]
        radius = {r:?}
        emission = [{l:?}, {l:?}, {l:?}]
        material = {{ type = "matte", color = [0.0, 0.0, 0.0] }}
        "#
    );
    let area = format!(
        r#"
        [[lights]]
        type = "area"
        intensity = {l:?}
        shape = {{ type = "sphere", center = [0.0, 1.0, 0.0], radius = {r:?} }}
        "#
    );
    for integrator in ["raycast", "whitted", "area_lighting"] {
        let got = floor_under_a_sphere(integrator, &object);
        // 1024 samples of an estimator whose relative spread is about 10 %: 0.3 %
        // standard error, so 2 % is over 5 of them.
        assert!(
            (got - want).abs() < 0.02 * want,
            "{integrator}: {got} vs {want}"
        );
    }
    // The book's sphere area light, sampled the same way, agrees.
    let got = floor_under_a_sphere("area_lighting", &area);
    assert!(
        (got - want).abs() < 0.02 * want,
        "area light: {got} vs {want}"
    );
}

#[test]
fn emission_is_seen_from_the_front_only_on_top_of_the_material() {
    // Looking down at a rectangle: facing up (a × b = +y) it shows its emission plus
    // its flat material's colour; facing down only the colour.
    for (z0, b, want) in [
        (1.0, "[0.0, 0.0, -2.0]", [2.5, 1.5, 0.5]),
        (-1.0, "[0.0, 0.0, 2.0]", [0.5, 0.5, 0.5]),
    ] {
        let film = render_text(&format!(
            r#"
            [image]
            width = 2
            height = 2
            pixel_size = 0.1
            {camera}
            [[objects]]
            type = "rectangle"
            p0 = [-1.0, 0.0, {z0:?}]
            a = [2.0, 0.0, 0.0]
            b = {b}
            emission = [2.0, 1.0, 0.0]
            material = {{ type = "flat", color = [0.5, 0.5, 0.5] }}
            "#,
            camera = camera_down(1.0)
        ));
        for px in film.pixels() {
            for (c, w) in px.iter().zip(want) {
                assert!((f64::from(*c) - w).abs() < 1e-6, "b = {b}: {px:?}");
            }
        }
    }
}

#[test]
fn emission_makes_lights_of_objects_and_compound_members() {
    let scene = Scene::parse(
        r#"
        [image]
        width = 1
        height = 1
        [[lights]]
        type = "area"
        shape = { type = "disk", center = [0.0, 3.0, 0.0], normal = [0.0, -1.0, 0.0], radius = 1.0 }
        [[objects]]
        type = "sphere"
        center = [0.0, 0.0, 0.0]
        radius = 1.0
        material = { type = "matte", color = [1.0, 1.0, 1.0] }
        [[objects]]
        type = "compound"
        emission = [1.0, 1.0, 1.0]
        material = { type = "matte", color = [1.0, 1.0, 1.0] }
        transform = [{ translate = [0.0, 2.0, 0.0] }]
        objects = [
            { type = "box", min = [0.0, 0.0, 0.0], max = [1.0, 1.0, 1.0] },
            { type = "torus", swept_radius = 1.0, tube_radius = 0.2, emission = [0.0, 0.0, 0.0] },
            { type = "triangle", v0 = [0.0, 0.0, 0.0], v1 = [1.0, 0.0, 0.0], v2 = [0.0, 1.0, 0.0], emission = [3.0, 0.0, 0.0] },
        ]
        "#,
        Syntax::Toml,
        "test.toml",
    )
    .unwrap();
    let w = &scene.world;
    // The area light's disk (object 0), the box (2) and the triangle (4) are lights;
    // the plain sphere and the torus, whose black emission overrides the group's, are
    // not.
    assert_eq!(w.lights.len(), 3);
    let lights: Vec<Option<usize>> = (0..w.objects().len())
        .map(|o| w.light_of_object(o))
        .collect();
    assert_eq!(lights, [Some(0), None, Some(1), None, Some(2)]);
    assert!(w.light_sampler().pmf(2) > 0.0);
}

#[test]
fn bad_emission_and_spot_keys_are_loader_errors() {
    let cases = [
        (
            r#"[[objects]]
            type = "plane"
            point = [0.0, 0.0, 0.0]
            normal = [0.0, 1.0, 0.0]
            emission = [1.0, 1.0, 1.0]
            material = { type = "matte", color = [1.0, 1.0, 1.0] }"#,
            "objects[0].emission",
        ),
        (
            r#"[[objects]]
            type = "sphere"
            center = [0.0, 0.0, 0.0]
            radius = 1.0
            emission = [1.0, -1.0, 1.0]
            material = { type = "matte", color = [1.0, 1.0, 1.0] }"#,
            "objects[0].emission",
        ),
        (
            r#"[[lights]]
            type = "spot"
            position = [0.0, 1.0, 0.0]
            direction = [0.0, -1.0, 0.0]
            cutoff_angle = 10.0
            beam_width = 20.0"#,
            "lights[0].beam_width",
        ),
        (
            r#"[[lights]]
            type = "spot"
            position = [0.0, 1.0, 0.0]
            look_at = [0.0, 1.0, 0.0]"#,
            "lights[0].look_at",
        ),
        (
            r#"[[lights]]
            type = "spot"
            position = [0.0, 1.0, 0.0]"#,
            "lights[0].look_at",
        ),
    ];
    for (text, key) in cases {
        let text = format!(
            "[image]\nwidth = 1\nheight = 1\n{text}\n{}",
            if text.contains("[[objects]]") {
                ""
            } else {
                "[[objects]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = { type = \"matte\", color = [1.0, 1.0, 1.0] }"
            }
        );
        let e = Scene::parse(&text, Syntax::Toml, "test.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && e.contains("test.toml"), "{key}: {e}");
    }
}

#[test]
fn a_spot_light_lights_inside_its_cone_only() {
    // A spot 2 above the floor, pointing down: on the axis E = I / 4, so the white
    // floor reflects I / 4π; 30° off the axis, outside a 20° cutoff, nothing.
    let render_at = |x: f64| {
        let film = render_text(&format!(
            r#"
            [image]
            width = 1
            height = 1
            pixel_size = 1e-4
            [camera]
            eye = [{x:?}, 1.0, 0.0]
            look_at = [{x:?}, 0.0, 0.0]
            up = [0.0, 0.0, -1.0]
            [[lights]]
            type = "spot"
            position = [0.0, 2.0, 0.0]
            look_at = [0.0, 0.0, 0.0]
            intensity = 8.0
            [[objects]]
            type = "plane"
            point = [0.0, 0.0, 0.0]
            normal = [0.0, 1.0, 0.0]
            material = {{ type = "matte", color = [1.0, 1.0, 1.0] }}
            "#
        ));
        f64::from(film.pixels()[0][0])
    };
    let on_axis = render_at(0.0);
    assert!((on_axis - 8.0 / 4.0 / PI).abs() < 1e-5, "{on_axis}");
    assert_eq!(render_at(2.0 * 30f64.to_radians().tan()), 0.0);
    // Halfway between beam_width (15°) and cutoff (20°): half the intensity, and
    // the cosine and distance of that point.
    let t = 17.5f64.to_radians();
    let got = render_at(2.0 * t.tan());
    let want = 8.0 * 0.5 * t.cos() / (4.0 / (t.cos() * t.cos())) / PI;
    assert!((got - want).abs() < 1e-4 * want, "{got} vs {want}");
}

#[test]
fn hdr_maps_light_environments_and_texture_surfaces() {
    // A 2 × 1 RGBE file: (2, 0, 0) and (0, 0, 4) (mantissa 128 with exponents 130, 131).
    // As the environment, rays along −z see the mix at u = ½ as with the EXR above; as a
    // flat image texture on a sphere the map's colours are seen.
    let dir = std::env::temp_dir().join(format!("raggio-hdr-env-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n".to_vec();
    bytes.extend_from_slice(&[128, 0, 0, 130, 0, 0, 128, 131]);
    std::fs::write(dir.join("env.hdr"), &bytes).unwrap();
    let text = r#"
        [image]
        width = 2
        height = 2
        [[lights]]
        type = "environment"
        image = "env.hdr"
        intensity = 0.5
        [[objects]]
        type = "sphere"
        center = [100.0, 0.0, 0.0]
        radius = 1.0
        material = { type = "flat", color = { type = "image", file = "env.hdr" } }
        "#;
    let source = raggio::scene::Source::new("env.toml", dir.clone());
    let scene = Scene::parse_source(text, Syntax::Toml, &source).unwrap();
    let out = render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film;
    for px in out.pixels() {
        assert_eq!(*px, [0.5, 0.0, 1.0]);
    }
    // The sphere in view, its front (normal +z, u = v = ½) reads the same mix, (1, 0, 2).
    let text = text
        .replace("center = [100.0, 0.0, 0.0]", "center = [0.0, 0.0, 0.0]")
        .replace("height = 2", "height = 2\n        pixel_size = 1e-4");
    let scene = Scene::parse_source(&text, Syntax::Toml, &source).unwrap();
    let out = render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
        .unwrap()
        .film;
    for px in out.pixels() {
        for (c, want) in px.iter().zip([1.0, 0.0, 2.0]) {
            assert!((f64::from(*c) - want).abs() < 1e-3, "{px:?}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// FNV-1a over the bits of every pixel of the book's scene `name`, rendered at 80 × 60
/// (the middle of its view) with 4 samples per pixel, under the integrator of the scene
/// and under `raycast`.
fn book_scene_hash(name: &str) -> [u64; 2] {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/book");
    let mut scene = Scene::load(&dir.join(name)).unwrap();
    scene.image.width = 80;
    scene.image.height = 60;
    scene.image.samples = 4;
    let mut out = [0; 2];
    for (k, slot) in out.iter_mut().enumerate() {
        if k == 1 {
            scene.integrator = raggio::integrator::Integrator::RayCast;
        }
        let film = render(&scene, &RenderOptions::default(), &|_| Flow::Continue)
            .unwrap()
            .film;
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for px in film.pixels() {
            for c in px {
                for b in c.to_bits().to_le_bytes() {
                    h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
                }
            }
        }
        *slot = h;
    }
    out
}

// The hashes depend on the platform's libm (sin, cos, powf), so they are checked where
// they were recorded.
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
#[test]
fn book_light_scenes_render_bit_for_bit_as_before_emission_and_spot_lights() {
    // The hashes of these renders at the commit before emitting objects, spot lights
    // and environment importance sampling (e666e26), recorded by running this test on
    // that commit's library: the book's area lights and environment light keep their
    // images exactly.
    let got = ["lights-area.toml", "lights-environment.toml"].map(book_scene_hash);
    let want = [
        [0xe988_56e1_caaa_d802, 0xc170_0917_0555_e574],
        [0x354d_a392_8da1_2783, 0x3b99_d46c_eab4_d5f3],
    ];
    assert_eq!(got, want, "{got:#x?}");
}
