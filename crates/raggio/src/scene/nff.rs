//! Whole-scene import of NFF files (Eric Haines' Standard Procedural Databases, SPD):
//! the parsed [`NffScene`] mapped onto raggio's camera, image, lights, materials and
//! shapes. The mapping is documented, rule by rule, in `docs/scene-format.md` (*NFF
//! import*); the rules are repeated at the functions that apply them.

use super::error::{Pos, SceneError};
use super::{check_resolution, ImageSettings, Scene, Source};
use crate::camera::{AnyCamera, Frame, Pinhole, Projection};
use crate::color::Color;
use crate::film::Encoding;
use crate::filter::Filter;
use crate::geometry::{Cone, Cylinder, Geometry, Instance, Mesh, Sphere};
use crate::integrator::Integrator;
use crate::light::{Falloff, Light, PointLight};
use crate::material::btdf::{IOR_MAX, IOR_MIN};
use crate::material::{Material, Matte, Phong, Reflective, Transparent};
use crate::math::{Transform, Vec3};
use crate::mesh::nff::{parse_nff, NffFill, NffObject, NffScene, NffShape};
use crate::mesh::TriangleMesh;
use crate::sampling::SamplerKind;
use crate::world::{Object, World};
use std::sync::Arc;

/// The Whitted recursion depth of imported scenes: the `[integrator]` default
/// (`max_depth = 5`, RTFGU's value in its examples). NFF does not say; an SPD scene renders as a TOML scene would with
/// `type = "whitted"` and no `max_depth`.
pub const NFF_MAX_DEPTH: u32 = 5;

type Result<T> = std::result::Result<T, SceneError>;

fn error(file: &Source, (line, column): (usize, usize), msg: impl Into<String>) -> SceneError {
    SceneError::new(file, Some(Pos { line, column }), None, msg)
}

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// Parses NFF text and maps it onto a raggio [`Scene`].
pub(super) fn scene(text: &str, file: &Source) -> Result<Scene> {
    let nff = parse_nff(text).map_err(|e| error(file, (e.line, e.column), e.message))?;
    map(&nff, file)
}

/// The mapping itself (see the module docs).
pub(super) fn map(nff: &NffScene, file: &Source) -> Result<Scene> {
    let view = nff.view.ok_or_else(|| {
        // Where the file's first entity is (where SPD files give the viewpoint).
        let first = [
            nff.objects.first().map(|o| (o.line, o.column)),
            nff.lights.first().map(|l| l.at_keyword),
            nff.fills.first().map(|f| f.at_keyword),
            nff.background.map(|_| nff.background_at),
        ]
        .into_iter()
        .flatten()
        .min()
        .unwrap_or((1, 1));
        error(file, first, "the NFF file has no viewpoint (`v`)")
    })?;
    let [width, height] = view.resolution;
    check_resolution(width, height).map_err(|m| error(file, view.at_keyword, m))?;
    // Square pixels of size 1: the view-plane distance makes the image's height
    // subtend `angle` (NFF's aspect ratio is always 1, so the width subtends it too on
    // the square images SPD makes): d = (vres / 2) / tan(angle / 2).
    let d = 0.5 * f64::from(height) / (0.5 * view.angle).to_radians().tan();
    let frame = Frame::new(v3(view.from), v3(view.at), v3(view.up)).ok_or_else(|| {
        error(
            file,
            view.at_keyword,
            "degenerate view: `from` equals `at`, or `up` is parallel to the viewing direction",
        )
    })?;
    let camera = AnyCamera::Pinhole(Pinhole::new(frame, Projection::Distance { d, zoom: 1.0 }));
    let image = ImageSettings {
        width,
        height,
        pixel_size: 1.0,
        samples: 1,
        sampler: SamplerKind::Jittered,
        filter: Filter::default(),
        aovs: Vec::new(),
    };

    let mut world = World::default();
    world.background = nff.background.map_or(Color::BLACK, |b| b.into());
    if let Some(bad) = nff.background.filter(|b| b.iter().any(|&c| c < 0.0)) {
        return Err(error(
            file,
            nff.background_at,
            format!("the background colour {bad:?} has a negative channel"),
        ));
    }
    // NFF lights are all of one unspecified intensity. SPD's generators write them
    // unscaled into NFF and scale each by 1/√n for renderers that do not (`balls.c`:
    // "For raytracers that don't scale the light intensity, we will do it for them",
    // `lscale = 1/sqrt(NUM_LIGHTS)`); raggio does that scaling, times π to cancel the
    // Lambertian 1/π, so a light gives `Kd·cd·cos θ/√n` as in those renderers, with no
    // falloff (as SPD's POV-Ray and Rayshade outputs).
    let n = nff.lights.len().max(1) as f64;
    for l in &nff.lights {
        let color = l.color.map_or(Color::WHITE, Color::from);
        if l.color.is_some_and(|c| c.iter().any(|&x| x < 0.0)) {
            return Err(error(
                file,
                l.at_keyword,
                "the light colour has a negative channel",
            ));
        }
        world.lights.push(Light::Point(PointLight {
            position: v3(l.position),
            color,
            intensity: std::f64::consts::PI / n.sqrt(),
            falloff: Falloff::None,
            shadows: true,
        }));
    }

    // Material 0 is for objects before the first fill: white matte.
    world.materials.push(Material::Matte(Matte {
        color: Color::WHITE.into(),
        ka: 0.0,
        kd: 1.0,
    }));
    for f in &nff.fills {
        world.materials.push(material(f, file)?);
    }
    let material_of = |o: &NffObject| o.fill.map_or(0, |i| i + 1);

    for o in &nff.objects {
        let material = material_of(o);
        let at = (o.line, o.column);
        let geometry = match &o.shape {
            NffShape::Sphere { center, radius } => {
                // A negative radius only says the inside is what is seen: same sphere.
                Geometry::Sphere(Sphere::new(v3(*center), radius.abs()))
            }
            NffShape::Cone {
                base,
                base_radius,
                apex,
                apex_radius,
            } => cone(v3(*base), base_radius.abs(), v3(*apex), apex_radius.abs()).ok_or_else(
                || {
                    error(
                        file,
                        at,
                        "degenerate cone: both radii are 0, or the axis is too short",
                    )
                },
            )?,
            // Polygons and patches are gathered per fill below.
            NffShape::Polygon { .. } | NffShape::Patch { .. } => continue,
        };
        world.objects.push(Object { geometry, material });
    }
    polygons(nff, file, &mut world)?;
    world.reindex();

    let mut scene = Scene {
        image,
        camera,
        world,
        encoding: Encoding::default(),
        integrator: Integrator::Whitted {
            max_depth: NFF_MAX_DEPTH,
        },
        inputs: Vec::new(),
        warnings: Vec::new(),
    };
    scene.warnings = super::lint::lint(file, &scene, &[]);
    Ok(scene)
}

/// A fill as a material (the table in `docs/scene-format.md`). NFF's `Ks` is both the
/// highlight and the mirror reflection (`nff.txt`: "Ks the specular"; SPD's POV-Ray
/// output writes it as `reflection`), so:
/// * `T > 0`: `transparent` (RTFGU ch. 27) — NFF gives fixed reflected and transmitted
///   fractions, which is what that material has (`dielectric` would replace them with
///   Fresnel's): Phong(cd, kd = Kd, ks = Ks, exp = Shine), kr = Ks, kt = T, ior;
/// * `Ks > 0`: `reflective` (RTFGU ch. 24): the same Phong part, kr = Ks, white cr;
/// * otherwise `matte` with kd = Kd.
///
/// NFF has no ambient term: ka = 0.
fn material(f: &NffFill, file: &Source) -> Result<Material> {
    let bad = |what: &str| error(file, f.at_keyword, format!("invalid fill: {what}"));
    if f.color.iter().any(|&c| c < 0.0) {
        return Err(bad("the colour has a negative channel"));
    }
    for (name, x) in [("Kd", f.kd), ("Ks", f.ks), ("Shine", f.shine), ("T", f.t)] {
        if x < 0.0 {
            return Err(bad(&format!("{name} must not be negative, found {x}")));
        }
    }
    let color = Color::from(f.color);
    let phong = Phong {
        color: color.into(),
        ka: 0.0,
        kd: f.kd,
        ks: f.ks,
        exp: f.shine,
        cs: Color::WHITE.into(),
    };
    Ok(if f.t > 0.0 {
        if !(f.ior > 0.0) {
            return Err(bad(&format!(
                "the index of refraction must be positive, found {}",
                f.ior
            )));
        }
        if !(IOR_MIN..=IOR_MAX).contains(&f.ior) {
            return Err(bad(&format!(
                "the index of refraction must be between {IOR_MIN} and {IOR_MAX}, found {}",
                f.ior
            )));
        }
        Material::Transparent(Transparent {
            phong,
            kr: f.ks,
            cr: Color::WHITE.into(),
            kt: f.t,
            ior: f.ior,
        })
    } else if f.ks > 0.0 {
        Material::Reflective(Reflective {
            phong,
            kr: f.ks,
            cr: Color::WHITE.into(),
        })
    } else {
        Material::Matte(Matte {
            color: color.into(),
            ka: 0.0,
            kd: f.kd,
        })
    })
}

/// NFF's open cone (or cylinder, for equal radii) from `base` (radius `rb`) to `apex`
/// (radius `ra`): the shape about y from 0 to the axis length, rotated onto the axis
/// and moved to the base. `None` if degenerate.
fn cone(base: Vec3, rb: f64, apex: Vec3, ra: f64) -> Option<Geometry> {
    let axis = apex - base;
    let h = axis.length();
    let shape = if rb == ra {
        Geometry::Cylinder(Cylinder::new(0.0, h, rb, false)?)
    } else {
        Geometry::Cone(Cone::new(0.0, h, rb, ra)?)
    };
    let dir = axis / h;
    // The rotation taking +y onto the axis: about y × dir by the angle between them;
    // antiparallel, half a turn about x; parallel, none.
    let rot = match Vec3::Y.cross(dir).try_normalize() {
        Some(about) => Transform::rotate(about, dir.y.clamp(-1.0, 1.0).acos().to_degrees())?,
        None if dir.y < 0.0 => Transform::rotate(Vec3::X, 180.0)?,
        None => Transform::translate(Vec3::ZERO),
    };
    let t = rot.then(&Transform::translate(base));
    Some(Geometry::Instance(Box::new(Instance::new(
        Arc::new(shape),
        t,
    ))))
}

/// The polygons (`p`, flat) and patches (`pp`, smooth: their vertex normals are
/// interpolated) of each fill, each set one triangle mesh: polygons are split into
/// triangle fans from their first vertex, which is exact for the convex polygons SPD
/// writes (a concave polygon would need ear clipping: not done). Triangles of zero area
/// are dropped; a polygon with none left is an error.
fn polygons(nff: &NffScene, file: &Source, world: &mut World) -> Result<()> {
    let fills = nff.fills.len() + 1;
    for fill in 0..fills {
        let wanted = fill.checked_sub(1);
        for patches in [false, true] {
            let mut positions: Vec<[f32; 3]> = Vec::new();
            let mut normals: Vec<[f32; 3]> = Vec::new();
            let mut indices: Vec<[u32; 3]> = Vec::new();
            let mut first: Option<&NffObject> = None;
            for o in nff.objects.iter().filter(|o| o.fill == wanted) {
                let (verts, ns) = match (&o.shape, patches) {
                    (NffShape::Polygon { vertices }, false) => (vertices, None),
                    (NffShape::Patch { vertices, normals }, true) => (vertices, Some(normals)),
                    _ => continue,
                };
                first.get_or_insert(o);
                let Ok(base) = u32::try_from(positions.len() + verts.len()) else {
                    return Err(error(file, (o.line, o.column), "too many polygon vertices"));
                };
                let base = base - verts.len() as u32;
                // Meshes are stored in f32; NFF numbers are within the scene range
                // (at most 1e30 in magnitude, `mesh/nff.rs`), so every coordinate fits.
                positions.extend(verts.iter().map(|v| v.map(|c| c as f32)));
                if let Some(ns) = ns {
                    // Only the direction matters: scaled first, so a long normal fits.
                    normals.extend(ns.iter().map(|v| {
                        let big = v.iter().map(|c| c.abs()).fold(0.0, f64::max);
                        let s = if big > 0.0 { big } else { 1.0 };
                        v.map(|c| (c / s) as f32)
                    }));
                }
                let ring: Vec<u32> = (0..verts.len() as u32).map(|k| base + k).collect();
                let before = indices.len();
                for k in 1..ring.len() - 1 {
                    let tri = [ring[0], ring[k], ring[k + 1]];
                    let [a, b, c] = tri.map(|i| {
                        let p = positions[i as usize];
                        Vec3::new(p[0].into(), p[1].into(), p[2].into())
                    });
                    if (b - a).cross(c - a).length_squared() > 0.0 {
                        indices.push(tri);
                    }
                }
                if indices.len() == before {
                    return Err(error(
                        file,
                        (o.line, o.column),
                        "degenerate polygon: its vertices are collinear (zero area)",
                    ));
                }
            }
            let Some(first) = first else { continue };
            // NFF polygons count against the triangle budget like any mesh.
            let budget = file.budget();
            let n = indices.len() as u64;
            if n > budget.triangles_left() {
                return Err(error(
                    file,
                    (first.line, first.column),
                    format!(
                        "the {} of this fill make {n} triangle(s), over the triangle budget ({}); {}",
                        if patches { "patches" } else { "polygons" },
                        budget.limits.triangles,
                        budget.triangle_advice()
                    ),
                ));
            }
            budget.use_triangles(n);
            let (mesh, _) = TriangleMesh::new(positions, patches.then_some(normals), None, indices)
                .map_err(|e| error(file, (first.line, first.column), e.to_string()))?;
            world.objects.push(Object {
                geometry: Geometry::Mesh(Arc::new(Mesh::new(Arc::new(mesh), true))),
                material: fill,
            });
        }
    }
    Ok(())
}
