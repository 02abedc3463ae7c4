//! The scene keys of the geometry family: every shape type loads, transforms apply in
//! the order written, compounds flatten with their transform and material, named shapes
//! are shared, and bad values are reported at their key.

use raggio::geometry::{Geometry, Shape};
use raggio::math::Vec3;
use raggio::ray::{Ray, EPSILON};
use raggio::scene::{Scene, Syntax};
use std::sync::Arc;

fn parse(objects: &str) -> Result<Scene, raggio::scene::SceneError> {
    let text = format!(
        "[image]\nwidth = 4\nheight = 4\n[materials.m]\ntype = \"matte\"\ncolor = [1, 1, 1]\n{objects}"
    );
    Scene::parse(&text, Syntax::Toml, "t.toml")
}

fn down_z(x: f64, y: f64) -> Ray {
    Ray::new(Vec3::new(x, y, 10.0), Vec3::new(0.0, 0.0, -1.0))
}

#[test]
fn every_shape_type_loads() {
    let s = parse(
        r#"
[[objects]]
type = "triangle"
v0 = [0, 0, 0]
v1 = [1, 0, 0]
v2 = [0, 1, 0]
material = "m"
[[objects]]
type = "box"
min = [0, 0, 0]
max = [1, 2, 3]
material = "m"
[[objects]]
type = "annulus"
center = [0, 0, 0]
normal = [0, 1, 0]
inner_radius = 0.5
outer_radius = 1
material = "m"
[[objects]]
type = "cylinder"
y0 = 0
y1 = 2
radius = 0.5
closed = true
material = "m"
[[objects]]
type = "torus"
swept_radius = 2
tube_radius = 0.5
material = "m"
"#,
    )
    .unwrap();
    let kinds: Vec<&str> = s
        .world
        .objects()
        .iter()
        .map(|o| match o.geometry {
            Geometry::Triangle(_) => "triangle",
            Geometry::AaBox(_) => "box",
            Geometry::Annulus(_) => "annulus",
            Geometry::Cylinder(c) if c.closed => "cylinder",
            Geometry::Torus(_) => "torus",
            _ => "other",
        })
        .collect();
    assert_eq!(kinds, ["triangle", "box", "annulus", "cylinder", "torus"]);
}

#[test]
fn transform_operations_apply_in_order() {
    // A unit sphere scaled ×2 in x, then moved +3 in x: it spans x ∈ [1, 5]. In the other
    // order it would span [2, 6].
    let s = parse(
        r#"
[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 1
material = "m"
transform = [{ scale = [2, 1, 1] }, { translate = [3, 0, 0] }]
"#,
    )
    .unwrap();
    let g = &s.world.objects()[0].geometry;
    let b = g.bounds().unwrap();
    assert!(
        (b.min.x - 1.0).abs() < 1e-12 && (b.max.x - 5.0).abs() < 1e-12,
        "{b:?}"
    );
    assert!(g.hit_t(&down_z(4.9, 0.0), EPSILON, f64::INFINITY).is_some());
    assert!(g.hit_t(&down_z(5.1, 0.0), EPSILON, f64::INFINITY).is_none());
    // rotate_z = 90 then translate: the +x pole goes to +y, then up by 1.
    let s = parse(
        r#"
[[objects]]
type = "box"
min = [0, -0.1, -0.1]
max = [2, 0.1, 0.1]
material = "m"
transform = [{ rotate_z = 90 }, { translate = [0, 1, 0] }, { rotate = { axis = [0, 0, 1], angle = 0 } }, { shear = { xz = 0 } }]
"#,
    )
    .unwrap();
    let b = s.world.objects()[0].geometry.bounds().unwrap();
    assert!(
        (b.max.y - 3.0).abs() < 1e-12 && (b.min.y - 1.0).abs() < 1e-12,
        "{b:?}"
    );
}

#[test]
fn compounds_flatten_with_their_transform_and_material() {
    let s = parse(
        r#"
[[objects]]
type = "compound"
material = { type = "flat", color = [1, 0, 0] }
transform = [{ translate = [10, 0, 0] }]
objects = [
  { type = "sphere", center = [0, 0, 0], radius = 1 },
  { type = "sphere", center = [0, 0, 0], radius = 1, material = "m", transform = [{ translate = [0, 5, 0] }] },
  { type = "compound", transform = [{ scale = 2 }], objects = [{ type = "sphere", center = [1, 0, 0], radius = 1 }] },
]
"#,
    )
    .unwrap();
    let w = &s.world;
    assert_eq!(w.objects().len(), 3);
    // The first and third inherit the group's inline material; the second has its own.
    assert_eq!(w.objects()[0].material, w.objects()[2].material);
    assert_eq!(w.objects()[1].material, 0);
    let centre = |i: usize| w.objects()[i].geometry.bounds().unwrap().center();
    assert!((centre(0) - Vec3::new(10.0, 0.0, 0.0)).length() < 1e-12);
    // Own transform first, then the group's: (0,0,0) → (0,5,0) → (10,5,0).
    assert!((centre(1) - Vec3::new(10.0, 5.0, 0.0)).length() < 1e-12);
    // Nested: centre (1,0,0) ×2 → (2,0,0), then +10 → (12,0,0), radius 2.
    assert!((centre(2) - Vec3::new(12.0, 0.0, 0.0)).length() < 1e-12);
    let d = w.objects()[2].geometry.bounds().unwrap().diagonal();
    assert!((d.x - 4.0).abs() < 1e-12);
}

#[test]
fn named_shapes_are_shared_between_instances() {
    let s = parse(
        r#"
[shapes.ring]
type = "torus"
swept_radius = 1
tube_radius = 0.2
[[objects]]
shape = "ring"
material = "m"
transform = [{ translate = [-2, 0, 0] }]
[[objects]]
shape = "ring"
material = "m"
transform = [{ rotate_x = 90 }, { translate = [2, 0, 0] }]
"#,
    )
    .unwrap();
    let (Geometry::Instance(a), Geometry::Instance(b)) = (
        &s.world.objects()[0].geometry,
        &s.world.objects()[1].geometry,
    ) else {
        panic!("instances expected");
    };
    assert!(Arc::ptr_eq(&a.shape, &b.shape));
    // The second ring faces the viewer (axis along z): its hole at x = 2 lets a ray pass,
    // its tube at x = 3 does not.
    let g = &s.world.objects()[1].geometry;
    assert!(g.hit_t(&down_z(2.0, 0.0), EPSILON, f64::INFINITY).is_none());
    assert!(g.hit_t(&down_z(3.0, 0.0), EPSILON, f64::INFINITY).is_some());
}

#[test]
fn bad_values_name_their_key() {
    let cases = [
        (
            "[[objects]]\ntype = \"triangle\"\nv0 = [0, 0, 0]\nv1 = [1, 1, 1]\nv2 = [2, 2, 2]\nmaterial = \"m\"",
            "objects[0].v2",
            "zero-area",
        ),
        (
            "[[objects]]\ntype = \"annulus\"\ncenter = [0, 0, 0]\nnormal = [0, 1, 0]\ninner_radius = 2\nouter_radius = 1\nmaterial = \"m\"",
            "objects[0].inner_radius",
            "less than",
        ),
        (
            "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"m\"\ntransform = [{ scale = [1, 0, 1] }]",
            "objects[0].transform[0].scale",
            "singular",
        ),
        (
            "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"m\"\ntransform = [{ rotate_w = 10 }]",
            "objects[0].transform[0].rotate_w",
            "unknown key",
        ),
        (
            "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"m\"\ntransform = [{ rotate_x = 10, translate = [1, 0, 0] }]",
            "objects[0].transform[0]",
            "one operation per table",
        ),
        (
            "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"m\"\ntransform = [{ shear = { xy = 1, yx = 1 } }]",
            "objects[0].transform[0].shear",
            "singular",
        ),
        (
            "[[objects]]\nshape = \"nope\"\nmaterial = \"m\"",
            "objects[0].shape",
            "unknown shape",
        ),
        (
            "[[objects]]\ntype = \"cylinder\"\ny0 = 1\ny1 = 1\nmaterial = \"m\"",
            "objects[0].y1",
            "greater than",
        ),
        (
            "[[objects]]\ntype = \"compound\"\nobjects = [{ type = \"sphere\", center = [0, 0, 0], radius = 1 }]",
            "objects[0].objects[0].material",
            "missing key",
        ),
    ];
    for (text, key, msg) in cases {
        let e = parse(text).expect_err(text);
        assert_eq!(e.key.as_deref(), Some(key), "{text}: {e}");
        assert!(e.message.contains(msg), "{text}: {e}");
    }
}

#[test]
fn every_loaded_shape_has_its_scene_type_name() {
    let s = parse(
        r#"
[[objects]]
type = "torus"
swept_radius = 2
tube_radius = 0.5
material = "m"
transform = [{ rotate_x = 45 }]
[[objects]]
type = "box"
min = [0, 0, 0]
max = [1, 1, 1]
material = "m"
"#,
    )
    .unwrap();
    let names: Vec<&str> = s
        .world
        .objects()
        .iter()
        .map(|o| o.geometry.name())
        .collect();
    assert_eq!(names, ["torus", "box"]);
    // Every name the summary reports is a `type` the loader knows.
    for (one, _) in Geometry::NAMES {
        let e = parse(&format!("[[objects]]\ntype = \"{one}\"\nmaterial = \"m\""));
        if let Err(e) = e {
            assert!(!e.message.contains("unknown type"), "{one}: {e}");
        }
    }
}
