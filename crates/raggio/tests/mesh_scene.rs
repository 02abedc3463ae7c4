//! Meshes in the scene file and NFF import, checked against analytic truths computed
//! here: where rays must hit the triangles of PLY and OBJ files, the smooth normal of
//! an icosphere against the true sphere's, uv as the barycentric blend, flat against
//! smooth shading, instances against pre-transformed meshes, and an NFF scene against
//! the documented mapping.

use raggio::camera::{AnyCamera, Camera, CameraSample, Projection};
use raggio::color::Color;
use raggio::geometry::{Geometry, Mesh, Part};
use raggio::integrator::Integrator;
use raggio::light::{Falloff, Light};
use raggio::material::Material;
use raggio::math::Vec3;
use raggio::mesh::icosphere::icosphere;
use raggio::mesh::TriangleMesh;
use raggio::ray::{Ray, EPSILON};
use raggio::sampling::mapping::uniform_sphere;
use raggio::sampling::Pcg32;
use raggio::scene::{Scene, Source, Syntax};
use raggio::texture::Texture;
use std::path::Path;
use std::sync::Arc;

/// Parses `text` as a TOML scene whose relative file names resolve in `dir`.
fn scene_in(dir: &Path, text: &str) -> Scene {
    let source = Source::new("test.toml", dir.to_path_buf());
    Scene::parse_source(text, Syntax::Toml, &source).unwrap_or_else(|e| panic!("{e}"))
}

fn scene(text: &str) -> Scene {
    scene_in(Path::new("."), text)
}

/// A scene of `objects` (TOML `[[objects]]` tables) with a 2×2 image.
fn with_objects(objects: &str) -> String {
    format!("[image]\nwidth = 2\nheight = 2\n[materials.m]\ntype = \"matte\"\ncolor = [1, 1, 1]\n{objects}")
}

fn down(x: f64, y: f64) -> Ray {
    Ray::new(Vec3::new(x, y, 5.0), Vec3::new(0.0, 0.0, -1.0))
}

/// The constant colour of a material's diffuse texture.
fn diffuse(m: &Material) -> Color {
    match m {
        Material::Matte(m) => match &m.color {
            Texture::Constant(c) => *c,
            other => panic!("{other:?}"),
        },
        other => panic!("{other:?}"),
    }
}

/// A quad over [-1, 1]² at z = 0.5 (two triangles) and a triangle at z = −1 over
/// x, y ∈ [2, 3] with x + y ≤ 5, with uv = (x², y + z) at each vertex.
const PLY_ASCII: &str = "ply
format ascii 1.0
element vertex 7
property float x
property float y
property float z
property float u
property float v
element face 2
property list uchar int vertex_indices
end_header
-1 -1 0.5 1 -0.5
1 -1 0.5 1 -0.5
1 1 0.5 1 1.5
-1 1 0.5 1 1.5
2 2 -1 4 1
3 2 -1 9 1
2 3 -1 4 2
4 0 1 2 3
3 4 5 6
";

#[test]
fn a_ply_mesh_is_hit_where_its_triangles_are_and_interpolates_uv() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.ply"), PLY_ASCII).unwrap();
    let s = scene_in(
        dir.path(),
        &with_objects("[[objects]]\ntype = \"mesh\"\nfile = \"m.ply\"\nmaterial = \"m\"\n"),
    );
    let w = &s.world;
    assert_eq!(w.objects().len(), 1);
    // Over the quad: t = 5 − 0.5; over the triangle: t = 5 + 1; elsewhere: nothing.
    let mut rng = Pcg32::new(7, 1);
    for _ in 0..500 {
        let x = -1.5 + 5.0 * rng.next_f64();
        let y = -1.5 + 5.0 * rng.next_f64();
        let in_quad = x.abs() <= 1.0 && y.abs() <= 1.0;
        let in_tri = x >= 2.0 && y >= 2.0 && x + y <= 5.0;
        // Stay off the boundaries, where either answer is right.
        let margin = |a: f64| a.abs() > 1e-6;
        let clear = [x.abs() - 1.0, y.abs() - 1.0, x - 2.0, y - 2.0, x + y - 5.0];
        if !clear.into_iter().all(margin) {
            continue;
        }
        let hit = w.nearest_hit(&down(x, y), f64::INFINITY);
        match hit {
            Some(h) if in_quad => {
                assert_eq!(h.t, 4.5);
                assert!((h.point() - Vec3::new(x, y, 0.5)).length() < 1e-14);
            }
            Some(h) if in_tri => {
                assert_eq!(h.t, 6.0);
                // Barycentrics of (x, y) in (2,2), (3,2), (2,3): b1 = x − 2, b2 = y − 2.
                let (b1, b2) = (x - 2.0, y - 2.0);
                let b0 = 1.0 - b1 - b2;
                let u = b0 * 4.0 + b1 * 9.0 + b2 * 4.0;
                let v = b0 * 1.0 + b1 * 1.0 + b2 * 2.0;
                assert!(
                    (h.surface.uv[0] - u).abs() < 1e-12,
                    "{:?} vs {u}",
                    h.surface.uv
                );
                assert!((h.surface.uv[1] - v).abs() < 1e-12);
            }
            None => assert!(!in_quad && !in_tri, "missed at {x}, {y}"),
            Some(h) => panic!("hit {h:?} at {x}, {y}, outside the triangles"),
        }
    }
    // The quad's uv is (1, y + 0.5): the blend of its vertices' (1, ±…) values.
    let h = w.nearest_hit(&down(0.25, 0.5), f64::INFINITY).unwrap();
    assert!((h.surface.uv[0] - 1.0).abs() < 1e-12 && (h.surface.uv[1] - 1.0).abs() < 1e-12);
}

#[test]
fn a_binary_ply_loads_like_the_ascii_one() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        .to_vec();
    for c in [0.0f32, 0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 4.0, 0.0] {
        b.extend_from_slice(&c.to_le_bytes());
    }
    b.push(3);
    for i in [0i32, 1, 2] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    std::fs::write(dir.path().join("t.ply"), b).unwrap();
    let s = scene_in(
        dir.path(),
        &with_objects("[[objects]]\ntype = \"mesh\"\nfile = \"t.ply\"\nmaterial = \"m\"\n"),
    );
    assert_eq!(
        s.world
            .nearest_hit(&down(1.0, 2.0), f64::INFINITY)
            .unwrap()
            .t,
        5.0
    );
    assert!(s
        .world
        .nearest_hit(&down(2.1, 2.0), f64::INFINITY)
        .is_none());
    // The same file twice, named two ways and once moved: loaded once, one mesh and hierarchy shared.
    let s = scene_in(
        dir.path(),
        &with_objects(
            "[[objects]]\ntype = \"mesh\"\nfile = \"t.ply\"\nmaterial = \"m\"\n\
             [[objects]]\ntype = \"mesh\"\nfile = \"./t.ply\"\nmaterial = \"m\"\n\
             transform = [{ translate = [10, 0, 0] }]\n",
        ),
    );
    let o = s.world.objects();
    assert!(Arc::ptr_eq(
        mesh_of(&o[0].geometry),
        mesh_of(&o[1].geometry)
    ));
    // The moved copy is hit where its triangle moved to.
    let h = s
        .world
        .nearest_hit(&down(11.0, 2.0), f64::INFINITY)
        .unwrap();
    assert_eq!((h.object, h.t), (1, 5.0));
}

#[cfg(unix)]
#[test]
fn a_mesh_behind_a_link_is_read_by_the_name_the_scene_gives() {
    // Content stores (git-annex, Nix, DVC) keep files under names without extensions
    // and link to them: the format is the linked name's.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("blob-0123"),
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
0 0 0\n4 0 0\n0 4 0\n3 0 1 2\n",
    )
    .unwrap();
    std::os::unix::fs::symlink("blob-0123", dir.path().join("t.ply")).unwrap();
    let s = scene_in(
        dir.path(),
        &with_objects("[[objects]]\ntype = \"mesh\"\nfile = \"t.ply\"\nmaterial = \"m\"\n"),
    );
    let h = s.world.nearest_hit(&down(1.0, 2.0), f64::INFINITY).unwrap();
    assert_eq!(h.t, 5.0);
}

#[test]
fn obj_groups_become_objects_with_their_mtl_colours() {
    let dir = tempfile::tempdir().unwrap();
    // Group "near": a square at z = 1 over [0, 1]²; group "far": at z = −1 over [2, 3]².
    let obj = "mtllib c.mtl\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nv 2 2 -1\nv 3 2 -1\nv 3 3 -1\nv 2 3 -1\n\
g near\nusemtl red\nf 1 2 3 4\ng far\nusemtl blue\nf 5 6 7 8\n";
    std::fs::write(dir.path().join("two.obj"), obj).unwrap();
    std::fs::write(
        dir.path().join("c.mtl"),
        "newmtl red\nKd 0.75 0.25 0.125\nnewmtl blue\nKd 0.125 0.25 0.5\n",
    )
    .unwrap();
    let s = scene_in(
        dir.path(),
        "[image]\nwidth = 2\nheight = 2\n[[objects]]\ntype = \"mesh\"\nfile = \"two.obj\"\n",
    );
    let w = &s.world;
    assert_eq!(w.objects().len(), 2);
    let h = w.nearest_hit(&down(0.5, 0.5), f64::INFINITY).unwrap();
    assert_eq!(h.t, 4.0);
    assert_eq!(
        diffuse(&w.materials[h.material]),
        Color::new(0.75, 0.25, 0.125)
    );
    let h = w.nearest_hit(&down(2.5, 2.5), f64::INFINITY).unwrap();
    assert_eq!(h.t, 6.0);
    assert_eq!(
        diffuse(&w.materials[h.material]),
        Color::new(0.125, 0.25, 0.5)
    );
    assert!(w.nearest_hit(&down(1.5, 1.5), f64::INFINITY).is_none());
    // With a material of its own, every group uses it.
    let s = scene_in(
        dir.path(),
        &with_objects("[[objects]]\ntype = \"mesh\"\nfile = \"two.obj\"\nmaterial = \"m\"\n"),
    );
    assert!(s.world.objects().iter().all(|o| o.material == 0));
}

fn mesh_of(g: &Geometry) -> &Arc<Mesh> {
    match g {
        Geometry::Mesh(m) => m,
        Geometry::Instance(i) => mesh_of(&i.shape),
        other => panic!("{other:?}"),
    }
}

/// Rays from random points outside the unit sphere towards random points inside a
/// smaller ball, so that they hit it at varied angles.
fn rays_at_the_unit_sphere(n: usize, seed: u64) -> Vec<Ray> {
    let mut rng = Pcg32::new(seed, 3);
    (0..n)
        .map(|_| {
            let o = uniform_sphere([rng.next_f64(), rng.next_f64()]) * 3.0;
            let t = uniform_sphere([rng.next_f64(), rng.next_f64()]) * 0.3;
            Ray::new(o, t - o)
        })
        .collect()
}

#[test]
fn the_smooth_normal_of_a_level_5_icosphere_is_within_the_chord_error_of_the_sphere() {
    let s = scene(&with_objects(
        "[[objects]]\ntype = \"mesh\"\nicosphere = 5\nmaterial = \"m\"\n",
    ));
    // The longest edge ℓ of the mesh, from its vertices: every triangle's circumradius
    // is at most ℓ/√3, so its plane is at least √(1 − ℓ²/3) from the centre, and the
    // mesh deviates from the sphere by at most the sagitta 1 − √(1 − ℓ²/3).
    let m = icosphere(5).unwrap();
    let l = (0..m.triangle_count())
        .flat_map(|t| {
            let [a, b, c] = m.vertices(t);
            [(a - b).length(), (b - c).length(), (c - a).length()]
        })
        .fold(0.0f64, f64::max);
    let sagitta = 1.0 - (1.0 - l * l / 3.0).sqrt();
    assert!(l < 0.05 && sagitta < 5e-4, "{l} {sagitta}");
    let mut worst = 0.0f64;
    for ray in rays_at_the_unit_sphere(2000, 11) {
        let h = s.world.nearest_hit(&ray, f64::INFINITY).unwrap();
        // The true sphere's hit q and normal q (|q| = 1), from the quadratic.
        let (o, d) = (ray.origin, ray.direction);
        let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
        let t = (-b - (b * b - a * c).sqrt()) / a;
        let q = o + d * t;
        let cos_i = -(d.normalize().dot(q));
        // The mesh point lies within the sagitta of the sphere along the ray; its
        // radial direction then within sagitta / (cos θᵢ (1 − sagitta)) of q's.
        let bound = sagitta / (cos_i * (1.0 - sagitta)) + 1e-12;
        let ns = h.surface.shading_normal;
        assert!((ns.length() - 1.0).abs() < 1e-14);
        let dev = (ns - q).length();
        worst = worst.max(dev / bound);
        assert!(dev <= bound, "smooth normal off by {dev} > {bound}");
        // The interpolated normal is the radial direction of the mesh point itself
        // (the vertex normals are the vertices).
        assert!((ns - h.point().normalize()).length() < 1e-12);
    }
    assert!(
        worst > 0.01,
        "the bound is far too loose to test anything: {worst}"
    );
}

#[test]
fn flat_and_smooth_differ_only_in_shading() {
    let text = |smooth: bool| {
        with_objects(&format!(
            "[[objects]]\ntype = \"mesh\"\nicosphere = 3\nsmooth = {smooth}\nmaterial = \"m\"\n"
        ))
    };
    let (smooth, flat) = (scene(&text(true)), scene(&text(false)));
    let mut differ = 0;
    for ray in rays_at_the_unit_sphere(500, 5) {
        let a = smooth.world.nearest_hit(&ray, f64::INFINITY).unwrap();
        let b = flat.world.nearest_hit(&ray, f64::INFINITY).unwrap();
        assert_eq!(a.t, b.t);
        assert_eq!(a.surface.point, b.surface.point);
        assert_eq!(a.surface.error, b.surface.error);
        assert_eq!(a.surface.uv, b.surface.uv);
        assert!((a.surface.normal - b.surface.normal).length() < 1e-15);
        // Flat shading uses the geometric normal; smooth does not.
        assert_eq!(b.surface.shading_normal, b.surface.normal);
        if (a.surface.shading_normal - a.surface.normal).length() > 1e-4 {
            differ += 1;
        }
    }
    assert!(differ > 400, "{differ}");
}

#[test]
fn an_instanced_mesh_equals_the_mesh_transformed_and_shares_its_blas() {
    // Scale (2, 1, 0.5), rotate 30° about z, translate (1, −2, 3), applied by hand to
    // the vertices and (by the inverse transpose) to the normals.
    let (sx, sy, sz) = (2.0, 1.0, 0.5);
    let (s30, c30) = (0.5f64, 3f64.sqrt() / 2.0);
    let place = |p: Vec3| {
        let q = Vec3::new(p.x * sx, p.y * sy, p.z * sz);
        Vec3::new(
            c30 * q.x - s30 * q.y + 1.0,
            s30 * q.x + c30 * q.y - 2.0,
            q.z + 3.0,
        )
    };
    let place_normal = |n: Vec3| {
        let q = Vec3::new(n.x / sx, n.y / sy, n.z / sz);
        Vec3::new(c30 * q.x - s30 * q.y, s30 * q.x + c30 * q.y, q.z)
    };
    let m = icosphere(2).unwrap();
    let f64v = |p: [f32; 3]| Vec3::new(p[0].into(), p[1].into(), p[2].into());
    let f32a = |v: Vec3| [v.x as f32, v.y as f32, v.z as f32];
    // Placed in f64 and stored in f32 (the error this adds is what the tolerance allows).
    // The normals are left unnormalised, as the instance's are before interpolation:
    // interpolation commutes with the linear map, not with renormalising.
    let positions: Vec<[f32; 3]> = m
        .positions()
        .iter()
        .map(|&p| f32a(place(f64v(p))))
        .collect();
    let normals: Vec<[f32; 3]> = m
        .normals()
        .unwrap()
        .iter()
        .map(|&n| f32a(place_normal(f64v(n))))
        .collect();
    let (moved, _) =
        TriangleMesh::new(positions, Some(normals), None, m.indices().to_vec()).unwrap();
    let direct = Mesh::new(Arc::new(moved), true);
    let s = scene(&with_objects(
        "[shapes.ball]\ntype = \"mesh\"\nicosphere = 2\n\
         [[objects]]\nshape = \"ball\"\nmaterial = \"m\"\n\
         transform = [{ scale = [2, 1, 0.5] }, { rotate_z = 30 }, { translate = [1, -2, 3] }]\n\
         [[objects]]\nshape = \"ball\"\nmaterial = \"m\"\ntransform = [{ translate = [50, 0, 0] }]\n\
         [[objects]]\ntype = \"mesh\"\nicosphere = 2\nmaterial = \"m\"\ntransform = [{ translate = [0, 50, 0] }]\n\
         [[objects]]\ntype = \"mesh\"\nicosphere = 2\nsmooth = false\nmaterial = \"m\"\ntransform = [{ translate = [0, -50, 0] }]\n",
    ));
    let objs = s.world.objects();
    // One mesh, one BLAS, for the two instances of the named shape, the two objects
    // naming the same source, and its flat variant.
    let first = mesh_of(&objs[0].geometry);
    assert!(Arc::ptr_eq(first, mesh_of(&objs[1].geometry)));
    assert!(Arc::ptr_eq(first, mesh_of(&objs[2].geometry)));
    assert!(!Arc::ptr_eq(first, mesh_of(&objs[3].geometry)));
    assert!(first.shares_blas_with(mesh_of(&objs[3].geometry)));
    assert!(Arc::ptr_eq(
        first.triangles(),
        mesh_of(&objs[3].geometry).triangles()
    ));
    let inst = &objs[0].geometry;
    let centre = Vec3::new(1.0, -2.0, 3.0);
    let mut hits = 0;
    for ray in rays_at_the_unit_sphere(500, 9) {
        let ray = Ray::new(ray.origin * 2.0 + centre, ray.direction);
        let a = inst.hit_part(&ray, EPSILON, f64::INFINITY);
        let b = direct.nearest(&ray, EPSILON, f64::INFINITY);
        let (Some((ta, pa)), Some((tb, pb))) = (a, b) else {
            // A graze may hit one and not the other by rounding; rare.
            continue;
        };
        hits += 1;
        assert!((ta - tb).abs() <= 1e-6 * tb, "{ta} {tb}");
        let sa = inst.surface_at_part(&ray, ta, Part::of(pa));
        let sb = direct.surface_on(&ray, tb, Part::of(pb));
        assert!((sa.point - sb.point).length() < 1e-5);
        assert!(
            (sa.normal - sb.normal).length() < 1e-5,
            "{:?} {:?}",
            sa.normal,
            sb.normal
        );
        assert!((sa.shading_normal - sb.shading_normal).length() < 1e-5);
    }
    assert!(hits > 450, "{hits}");
}

const NFF: &str = "# test scene
v
from 0 -10 0
at 0 0 0
up 0 0 1
angle 30
hither 1
resolution 64 48
b 0.1 0.2 0.3
l 10 -10 10
l -10 -10 10 0.5 0.25 1
l 0 -10 -10
l 0 10 0
f 1 0 0 0.7 0 0 0 1
s 0 0 0 1
f 0 1 0 0.6 0.4 20 0 1
s 3 0 0 0.5
f 1 1 1 0.1 0.2 50 0.7 1.33
s -3 0 0 -0.5
f 0.5 0.5 0.5 1 0 0 0 1
p 4
-5 5 -1
5 5 -1
5 -5 -1
-5 -5 -1
c
0 5 0 1
0 5 2 0.5
c
4 5 0 0.5
4 5 2 0.5
";

#[test]
fn an_nff_scene_maps_to_the_documented_camera_lights_and_materials() {
    let s = Scene::parse(NFF, Syntax::Nff, "t.nff").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (s.image.width, s.image.height, s.image.pixel_size),
        (64, 48, 1.0)
    );
    assert_eq!(s.integrator, Integrator::Whitted { max_depth: 5 });
    let AnyCamera::Pinhole(p) = &s.camera else {
        panic!("{:?}", s.camera)
    };
    assert_eq!(p.frame().eye, Vec3::new(0.0, -10.0, 0.0));
    assert_eq!(p.frame().w, Vec3::new(0.0, -1.0, 0.0));
    // d = (vres / 2) / tan(angle / 2) = 24 / tan 15°.
    let Projection::Distance { d, zoom } = *p.projection() else {
        panic!()
    };
    assert!((d - 24.0 / 15f64.to_radians().tan()).abs() < 1e-12 && zoom == 1.0);
    let w = &s.world;
    assert_eq!(w.background, Color::new(0.1, 0.2, 0.3));
    assert_eq!(w.ambient, Color::BLACK);
    // Four equal lights of π/√4, no falloff; the second coloured.
    assert_eq!(w.lights.len(), 4);
    for (i, l) in w.lights.iter().enumerate() {
        let Light::Point(l) = l else { panic!() };
        assert_eq!(l.intensity, std::f64::consts::PI / 2.0);
        assert_eq!(l.falloff, Falloff::None);
        assert!(l.shadows);
        let want = if i == 1 {
            Color::new(0.5, 0.25, 1.0)
        } else {
            Color::WHITE
        };
        assert_eq!(l.color, want);
    }
    // Materials: 0 the default white matte, then one per fill.
    assert_eq!(w.materials.len(), 5);
    match &w.materials[1] {
        Material::Matte(m) => assert_eq!((m.ka, m.kd), (0.0, 0.7)),
        other => panic!("{other:?}"),
    }
    match &w.materials[2] {
        Material::Reflective(r) => {
            assert_eq!(
                (r.kr, r.phong.kd, r.phong.ks, r.phong.exp),
                (0.4, 0.6, 0.4, 20.0)
            );
            assert_eq!(r.phong.ka, 0.0);
        }
        other => panic!("{other:?}"),
    }
    match &w.materials[3] {
        Material::Transparent(t) => {
            assert_eq!((t.kt, t.ior, t.kr, t.phong.kd), (0.7, 1.33, 0.2, 0.1));
        }
        other => panic!("{other:?}"),
    }
    // Objects: three spheres, two cones (one a cylinder), the polygon as a mesh.
    let names: Vec<&str> = w.objects().iter().map(|o| o.geometry.name()).collect();
    assert_eq!(
        names,
        ["sphere", "sphere", "sphere", "cone", "cylinder", "mesh"]
    );
    match &w.objects()[2].geometry {
        Geometry::Sphere(sp) => assert_eq!(sp.radius, 0.5),
        other => panic!("{other:?}"),
    }
    // The polygon at z = −1: a ray straight down at (−4, 4) hits it at t = 11.
    let h = w
        .nearest_hit(
            &Ray::new(Vec3::new(-4.0, 4.0, 10.0), -Vec3::Z),
            f64::INFINITY,
        )
        .unwrap();
    assert_eq!((h.t, h.object, h.material), (11.0, 5, 4));
    // The cone from (0, 5, 0) radius 1 to (0, 5, 2) radius 0.5: at z = 1 the radius is
    // 0.75, so a ray along +y at z = 1 from y = 0 (past the sphere) hits at y = 4.25.
    let r = Ray::new(Vec3::new(0.0, 1.5, 1.0), Vec3::Y);
    let h = w.nearest_hit(&r, f64::INFINITY).unwrap();
    assert_eq!(h.object, 3);
    assert!((h.t - (4.25 - 1.5)).abs() < 1e-12, "{}", h.t);
    // The cylinder at (4, 5), radius 0.5, z ∈ [0, 2]: along +x at y = 5, z = 1 from
    // x = 1 (beyond the cone, whose radius there is 0.75), it is hit at x = 3.5.
    let r = Ray::new(Vec3::new(1.0, 5.0, 1.0), Vec3::X);
    let h = w.nearest_hit(&r, f64::INFINITY).unwrap();
    assert_eq!(h.object, 4);
    assert!((h.t - 2.5).abs() < 1e-12, "{}", h.t);
}

#[test]
fn an_nff_sphere_is_rendered_where_the_view_puts_it() {
    let s = Scene::parse(NFF, Syntax::Nff, "t.nff").unwrap();
    let vp = s.view_plane();
    let ray = |col: u32, row: u32| {
        s.camera
            .generate_ray(
                &vp,
                &CameraSample {
                    col,
                    row,
                    offset: [0.5; 2],
                    lens: [0.5; 2],
                },
            )
            .unwrap()
    };
    // The unit sphere at `at`, 10 away: its angular radius is asin(1/10); in pixels
    // (d / pixel) that is d·tan(asin 0.1) from the centre of the 64×48 image.
    let d = 24.0 / 15f64.to_radians().tan();
    let radius_px = d * (0.1f64.asin()).tan();
    assert!(radius_px > 8.0 && radius_px < 9.5, "{radius_px}");
    let mut inside = 0;
    for row in 0..48u32 {
        for col in 0..64u32 {
            // The pixel centre's distance from the image centre, in pixels.
            let (x, y) = (f64::from(col) + 0.5 - 32.0, 24.0 - (f64::from(row) + 0.5));
            let r = (x * x + y * y).sqrt();
            if (r - radius_px).abs() < 0.05 {
                continue;
            }
            let h = s.world.nearest_hit(&ray(col, row), f64::INFINITY);
            let on_sphere = h.is_some_and(|h| h.object == 0);
            assert_eq!(on_sphere, r < radius_px, "pixel {col}, {row} at {r} px");
            inside += usize::from(on_sphere);
        }
    }
    assert!(inside > 200);
}

#[test]
fn a_cone_from_the_scene_file_is_hit_at_the_radius_of_its_height() {
    let s = scene(&with_objects(
        "[[objects]]\ntype = \"cone\"\ny0 = 0\ny1 = 2\nbottom_radius = 1\ntop_radius = 0\n\
         material = \"m\"\n",
    ));
    // r(y) = 1 − y/2: at y = 1 the radius is ½, so from z = 5 along −z, t = 4.5.
    let h = s
        .world
        .nearest_hit(&Ray::new(Vec3::new(0.0, 1.0, 5.0), -Vec3::Z), f64::INFINITY)
        .unwrap();
    assert!((h.t - 4.5).abs() < 1e-15, "{}", h.t);
    // The slope is −½: the normal (0, ½·½, ½)/|…| = (0, 1, 2)/√5 on the +z side.
    assert!((h.normal() - Vec3::new(0.0, 1.0, 2.0).normalize()).length() < 1e-15);
    // Above the apex: nothing.
    assert!(s
        .world
        .nearest_hit(&Ray::new(Vec3::new(0.0, 2.5, 5.0), -Vec3::Z), f64::INFINITY)
        .is_none());
}
