//! One pixel's computation, step by step: the seed's algorithm (seed §1–§4) as data,
//! for `raggio explain`.
//!
//! [`explain`] follows the pixel centre's primary ray as the renderer does and records
//! what it computes: the view-plane point and the ray; every object tested, with the
//! roots of its surface equation and the `t` that counts (seed §3); the nearest hit
//! with its point, normal and material; each light's ambient, diffuse and specular
//! terms with the shadow ray and what blocks it; and, under Whitted tracing, the
//! reflected rays up to `max_depth`. Every number comes from the renderer's own code
//! (the shapes' kernels, [`World::nearest_t`], the shadow ray of [`World::visible`],
//! the lights' `sample_li`, the BRDFs), so the `t` values are the renderer's to the bit;
//! [`Explanation::rendered`] is the renderer's radiance along the same ray, to compare.
//!
//! What is not the seed's (meshes, area and environment lights, other integrators,
//! emission, ambient occlusion) is still tested and found, but its shading
//! is marked [`Shading::NotExplained`] rather than guessed.

use crate::bsdf::Interface;
use crate::camera::{AnyCamera, Camera, CameraSample, Frame};
use crate::color::Color;
use crate::geometry::Geometry;
use crate::hit::Hit;
use crate::integrator::{Integrator, Tracer};
use crate::light::{Illuminate, Light};
use crate::material::brdf::Lambertian;
use crate::material::Material;
use crate::math::{Point3, Vec3};
use crate::ray::{Ray, RayStats};
use crate::sampling::Pcg32;
use crate::scene::Scene;
use crate::texture::Evaluate;
use crate::world::{offset_ray_origin, World};

/// The explanation of one pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation {
    /// The pixel's column, counted from the left.
    pub col: u32,
    /// The pixel's row, counted from the top.
    pub row: u32,
    /// The view-plane point of the pixel centre, `(x, y)` in world units from the
    /// window's centre (+y up): the seed's `x = s (c − hres/2 + 0.5)`,
    /// `y = s (r − vres/2 + 0.5)` with `r` counted from the bottom. `None` for a
    /// stereo pair, whose film holds two view planes.
    pub view_point: Option<(f64, f64)>,
    /// The view plane's window along the pixel's column: the world points of its top
    /// and bottom edges there, for the cameras that have a planar window in the world
    /// (orthographic and pinhole).
    pub view_plane_column: Option<(Point3, Point3)>,
    /// The view-plane distance `d` of a pinhole camera (`None` for the others).
    pub view_distance: Option<f64>,
    /// The camera's frame, when it has one that the cross-section can draw
    /// (orthographic and pinhole cameras).
    pub frame: Option<Frame>,
    /// Whether the camera is orthographic (the frame's eye is then the view plane's
    /// centre, not a centre of projection).
    pub orthographic: bool,
    /// The smallest valid `t` (the scene's `epsilon`, seed §2).
    pub epsilon: f64,
    /// The integrator's scene-file name.
    pub integrator: &'static str,
    /// The most secondary bounces followed.
    pub max_depth: u32,
    /// The primary ray's trace, or `None` when the camera sees nothing at this pixel
    /// (outside a fisheye's circle, the gap of a stereo pair).
    pub primary: Option<Trace>,
    /// The renderer's radiance along the primary ray, one sample at the pixel centre
    /// (the background when the camera sees nothing).
    pub rendered: Color,
}

/// Why a ray was cast.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceKind {
    /// From the camera through the pixel centre.
    Primary,
    /// The mirror reflection at the parent's hit (RTFGU ch. 24).
    Reflected,
    /// The refracted ray through the parent's surface (RTFGU ch. 27–28).
    Transmitted,
}

/// One ray of the tree: what it tested, what it hit and the light it brings back.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Why it was cast.
    pub kind: TraceKind,
    /// 0 for the primary ray, one more per bounce.
    pub depth: u32,
    /// The ray.
    pub ray: Ray,
    /// Every object, in scene order, with its roots.
    pub tests: Vec<Test>,
    /// The nearest hit, or `None` for a miss (the background or the environment).
    pub nearest: Option<Nearest>,
    /// The radiance along the ray as explained here; `None` when some part of it is
    /// not explained in detail.
    pub radiance: Option<Color>,
}

/// One object tested against a ray.
#[derive(Clone, Debug, PartialEq)]
pub struct Test {
    /// The object's index in the scene's `objects`.
    pub object: usize,
    /// The shape's scene-file name.
    pub shape: &'static str,
    /// The roots of the surface equation along the whole line.
    pub roots: Roots,
    /// The object's hit: the smallest root in `[ε, ∞)` (the shape's own `hit_t`).
    pub t: Option<f64>,
}

/// The roots of an object's surface equation along a ray's line, `t ∈ (−∞, ∞)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Roots {
    /// A sphere's quadratic: `None` when the discriminant is negative (no real root),
    /// else both roots in ascending order.
    Quadratic(Option<(f64, f64)>),
    /// A plane's linear equation: `None` when the ray is parallel to the plane.
    Linear(Option<f64>),
    /// Another shape: its roots are not listed, only its hit.
    NotExplained,
}

/// Where a root lies relative to the valid interval `[ε, ∞)` (seed §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootClass {
    /// `t < 0`: behind the ray's origin.
    Behind,
    /// `0 ≤ t < ε`: too close to the origin (the surface the ray starts on).
    BelowEpsilon,
    /// `t ≥ ε`: a valid hit.
    Valid,
}

impl RootClass {
    /// The class of root `t` for the smallest valid parameter `epsilon`.
    pub fn of(t: f64, epsilon: f64) -> RootClass {
        if t < 0.0 {
            RootClass::Behind
        } else if t < epsilon {
            RootClass::BelowEpsilon
        } else {
            RootClass::Valid
        }
    }
}

/// The nearest hit of a ray and its shading.
#[derive(Clone, Debug, PartialEq)]
pub struct Nearest {
    /// The ray parameter.
    pub t: f64,
    /// The object hit.
    pub object: usize,
    /// The hit point.
    pub point: Point3,
    /// The outward normal (the shading normal, seed §3's `(o − c + t d) / r` on a
    /// sphere).
    pub normal: Vec3,
    /// The normal turned towards the ray, which shading uses.
    pub facing: Vec3,
    /// The index of the object's material in the world's materials.
    pub material: usize,
    /// How the material's colour came about.
    pub shading: Shading,
}

/// A material's shading at a hit.
#[derive(Clone, Debug, PartialEq)]
pub enum Shading {
    /// The seed's flat colour: the pixel is `color`, no light is consulted.
    Flat {
        /// The colour.
        color: Color,
    },
    /// Ambient plus direct lighting (matte, and the phong part of phong, reflective,
    /// transparent and dielectric), plus the secondary rays of the last three.
    Lit {
        /// The diffuse colour `cd` at the point.
        cd: Color,
        /// `ka`.
        ka: f64,
        /// The ambient radiance `La`.
        la: Color,
        /// The ambient term `ka·cd·La`.
        ambient: Color,
        /// One entry per light other than ambient ones, in scene order.
        lights: Vec<LightTerm>,
        /// The reflected and transmitted rays, in the order the renderer traces them.
        secondary: Vec<Secondary>,
    },
    /// Not explained in detail: the material (or the integrator, or an emission)
    /// is beyond the seed; the reason says which.
    NotExplained {
        /// What is not explained.
        reason: String,
    },
}

/// A secondary ray's term: `weight · Li` (reflective `kr·cr·Li(r)`, transparent
/// `kr·cr·Li(r) + kt/η²·Li(t)`, dielectric `F·Li(r) + (1 − F)/η²·Li(t)`, each with its
/// Beer–Lambert attenuation along the ray).
#[derive(Clone, Debug, PartialEq)]
pub struct Secondary {
    /// Reflected or transmitted.
    pub kind: TraceKind,
    /// The lobe's weight.
    pub weight: Color,
    /// The dielectric's Beer–Lambert attenuation `cf^d` over the ray's length `d`.
    pub attenuation: Option<Color>,
    /// The ray, or `None` when it is not traced (beyond `max_depth`, or beyond the
    /// sample's budget of secondary rays): black.
    pub trace: Option<Box<Trace>>,
}

/// One light's contribution at a hit.
#[derive(Clone, Debug, PartialEq)]
pub struct LightTerm {
    /// The light's index among the scene's non-ambient lights.
    pub light: usize,
    /// The light's kind (`point`, `directional`, …).
    pub kind: &'static str,
    /// What came of it.
    pub outcome: LightOutcome,
}

/// What a light gives at a hit.
#[derive(Clone, Debug, PartialEq)]
pub enum LightOutcome {
    /// The light reaches the point.
    Lit {
        /// The unit direction towards the light.
        wi: Vec3,
        /// The distance to it (infinite for a directional light).
        distance: f64,
        /// The irradiance `E` at normal incidence (`I/d²` for a point light with
        /// inverse-square falloff).
        irradiance: Color,
        /// `cos θ = n·wi`.
        cos: f64,
        /// The diffuse part `kd·cd/π · E · cos θ`.
        diffuse: Color,
        /// The specular part (the term less the diffuse part), for a material with a
        /// highlight.
        specular: Option<Color>,
        /// The whole term `f · E · cos θ` that is added.
        term: Color,
        /// The shadow ray, for a light that casts shadows.
        shadow: Option<Shadow>,
    },
    /// The light is behind the surface (`n·wi ≤ 0`): nothing, and no shadow ray.
    Behind {
        /// `n·wi`.
        cos: f64,
    },
    /// Something blocks the shadow ray: nothing is added.
    Shadowed {
        /// The unit direction towards the light.
        wi: Vec3,
        /// The distance to it.
        distance: f64,
        /// `n·wi`.
        cos: f64,
        /// The shadow ray and its blockers.
        shadow: Shadow,
    },
    /// The light gives no sample here (a point light at the point itself).
    NoSample,
    /// Not explained in detail (an area or environment light, sampled at random).
    NotExplained,
}

/// A shadow ray (seed §2) towards a light.
#[derive(Clone, Debug, PartialEq)]
pub struct Shadow {
    /// The ray, from the hit point (moved off the surface where needed) towards the
    /// light.
    pub ray: Ray,
    /// The end of the segment tested, `[ε, t_max]` (just short of the light).
    pub t_max: f64,
    /// The object not tested because the ray provably cannot hit it (the plane it
    /// starts on, or the sphere it leaves).
    pub skipped: Option<usize>,
    /// Every object hit within the segment, with its `t`.
    pub blockers: Vec<(usize, f64)>,
    /// The renderer's verdict: whether the light is blocked.
    pub blocked: bool,
}

/// Why [`explain`] cannot explain a pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExplainError {
    /// The pixel is outside the image `width × height`.
    OutsideImage {
        /// The image's width.
        width: u32,
        /// The image's height.
        height: u32,
    },
}

impl std::fmt::Display for ExplainError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExplainError::OutsideImage { width, height } => write!(
                f,
                "the pixel is outside the {width}×{height} image (x in 0..{width}, y in 0..{height})"
            ),
        }
    }
}

impl std::error::Error for ExplainError {}

/// Explains pixel `(col, row)` of `scene` (column from the left, row from the top):
/// the pixel centre's primary ray, one sample.
pub fn explain(scene: &Scene, col: u32, row: u32) -> Result<Explanation, ExplainError> {
    let (width, height) = scene.film_size();
    if col >= width || row >= height {
        return Err(ExplainError::OutsideImage { width, height });
    }
    let vp = scene.view_plane();
    let sample = CameraSample {
        col,
        row,
        offset: [0.5, 0.5],
        lens: [0.5, 0.5],
    };
    // The window's top and bottom edges in the pixel's column.
    let edge = |row, sy| CameraSample {
        row,
        offset: [0.5, sy],
        ..sample
    };
    let (top, bottom) = (edge(0, 0.0), edge(vp.height - 1, 1.0));
    let (frame, orthographic, view_distance, column) = match &scene.camera {
        AnyCamera::Orthographic(c) => {
            let at = |s: &CameraSample| {
                let (x, y) = vp.point(s.col, s.row, s.offset[0], s.offset[1]);
                c.ray_through(x, y).origin
            };
            (Some(c.frame()), true, None, Some((at(&top), at(&bottom))))
        }
        AnyCamera::Pinhole(c) => {
            let f = c.frame();
            let at = |s: &CameraSample| {
                let (x, y, d) = c.projection().view_point(&vp, s);
                f.eye + f.to_world(x, y, -d)
            };
            let (_, _, d) = c.projection().view_point(&vp, &sample);
            (Some(*f), false, Some(d), Some((at(&top), at(&bottom))))
        }
        _ => (None, false, None, None),
    };
    let world = &scene.world;
    let ray = scene.camera.generate_ray(&vp, &sample);
    let (primary, rendered) = match ray {
        None => (None, world.background),
        Some(ray) => {
            let ctx = Context {
                world,
                integrator: scene.integrator,
                left: std::cell::Cell::new(crate::integrator::MAX_SECONDARY_RAYS),
            };
            let trace = ctx.trace(&ray, TraceKind::Primary, 0);
            // The renderer's own answer for the same ray (the seed and stream of a
            // fixed sample: delta lights and the seed's materials draw no random number).
            let mut rng = Pcg32::new(0, 0);
            let mut stats = RayStats::default();
            let rendered =
                Tracer::new(world, scene.integrator, &mut rng, &mut stats).trace_primary(&ray);
            (Some(trace), rendered)
        }
    };
    Ok(Explanation {
        col,
        row,
        view_point: (!matches!(scene.camera, AnyCamera::Stereo(_)))
            .then(|| vp.point(col, row, 0.5, 0.5)),
        view_plane_column: column,
        view_distance,
        frame,
        orthographic,
        epsilon: world.epsilon,
        integrator: scene.integrator.name(),
        max_depth: scene.integrator.max_depth(),
        primary,
        rendered,
    })
}

/// What every trace needs.
struct Context<'a> {
    world: &'a World,
    integrator: Integrator,
    /// The secondary rays the sample may still cast, as the tracer counts them.
    left: std::cell::Cell<u32>,
}

impl Context<'_> {
    fn trace(&self, ray: &Ray, kind: TraceKind, depth: u32) -> Trace {
        let world = self.world;
        let eps = world.epsilon;
        let tests = world
            .objects()
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let roots = match &o.geometry {
                    Geometry::Sphere(s) => Roots::Quadratic(s.roots(ray)),
                    Geometry::Plane(p) => Roots::Linear(p.root(ray)),
                    _ => Roots::NotExplained,
                };
                Test {
                    object: i,
                    shape: o.geometry.name(),
                    roots,
                    t: o.geometry.hit_part(ray, eps, f64::INFINITY).map(|(t, _)| t),
                }
            })
            .collect();
        let Some((t, object, part)) = world.nearest_t(ray, f64::INFINITY) else {
            let radiance = world.environment.is_none().then_some(world.background);
            return Trace {
                kind,
                depth,
                ray: *ray,
                tests,
                nearest: None,
                radiance,
            };
        };
        let hit = world.hit_at(ray, t, object, part);
        let (shading, radiance) = self.shade(&hit, ray, depth);
        Trace {
            kind,
            depth,
            ray: *ray,
            tests,
            nearest: Some(Nearest {
                t,
                object,
                point: hit.point(),
                normal: hit.normal(),
                facing: hit.facing_normal(ray.direction),
                material: hit.material,
                shading,
            }),
            radiance,
        }
    }

    /// The shading at `hit` as `Tracer::shade_nearest` and the materials compute it
    /// (material/matte.rs, phong.rs, reflective.rs), term by term.
    fn shade(&self, hit: &Hit, ray: &Ray, depth: u32) -> (Shading, Option<Color>) {
        let world = self.world;
        let not = |reason: String| (Shading::NotExplained { reason }, None);
        if !matches!(
            self.integrator,
            Integrator::RayCast | Integrator::Whitted { .. } | Integrator::AreaLighting { .. }
        ) {
            return not(format!(
                "the {} integrator's shading is not explained in detail",
                self.integrator.name()
            ));
        }
        if world.has_emission(hit.object) {
            return not("an emitting object's shading is not explained in detail".into());
        }
        let material = &world.materials[hit.material];
        let (phong, bounce) = match material {
            Material::Flat(m) => {
                let color = m.color.eval(&hit.surface);
                return (Shading::Flat { color }, Some(color));
            }
            Material::Matte(m) => (
                Lit {
                    color: &m.color,
                    ka: m.ka,
                    specular: None,
                    kd: m.kd,
                },
                Bounce::None,
            ),
            Material::Phong(p) => (Lit::phong(p), Bounce::None),
            Material::Reflective(r) => (Lit::phong(&r.phong), Bounce::Mirror(r)),
            Material::Transparent(t) => (Lit::phong(&t.phong), Bounce::Transparent(t)),
            Material::Dielectric(d) => (Lit::phong(&d.phong), Bounce::Dielectric(d)),
            other => {
                return not(format!(
                    "the {} material is not explained in detail",
                    other.name()
                ))
            }
        };
        let n = hit.facing_normal(ray.direction);
        let wo = -ray.direction.normalize();
        let cd = phong.color.eval(&hit.surface);
        let la = world.ambient;
        let ambient = if phong.ka > 0.0 {
            if world.ambient_occlusion.is_some() {
                return not("ambient occlusion is not explained in detail".into());
            }
            Lambertian { kd: phong.ka }.rho(cd) * la
        } else {
            Color::BLACK
        };
        // The BRDF `f(wi)` of the material, as it passes it to `direct_lighting`.
        let diffuse_f = Lambertian { kd: phong.kd }.f(cd);
        let bxdf = phong
            .specular
            .map(|p| p.bxdf(hit, crate::bsdf::GlossyLobe::NONE));
        let f = |wi: Vec3| match &bxdf {
            Some(b) if !b.is_diffuse() => b.eval_about(n, wo, wi),
            Some(b) => b.diffuse.f(cd),
            None => diffuse_f,
        };
        let specular = bxdf.as_ref().is_some_and(|b| !b.is_diffuse());
        let mut direct = Color::BLACK;
        let mut explained = true;
        let mut lights = Vec::new();
        let p = hit.point();
        for (i, light) in world.lights.iter().enumerate() {
            let outcome = if !light.is_delta() {
                explained = false;
                LightOutcome::NotExplained
            } else {
                // `direct_lighting`'s delta-light path: one sample, `Li / pdf`.
                match light.sample_li(p, n, [0.5; 2]) {
                    None => LightOutcome::NoSample,
                    Some(s) => {
                        let (wi, distance) = (s.wi, s.distance);
                        let irradiance = s.radiance / s.pdf;
                        let cos = n.dot(wi);
                        if !(cos > 0.0) {
                            LightOutcome::Behind { cos }
                        } else {
                            let shadow = light
                                .casts_shadows()
                                .then(|| self.shadow(hit, wi, distance));
                            match shadow {
                                Some(shadow) if shadow.blocked => LightOutcome::Shadowed {
                                    wi,
                                    distance,
                                    cos,
                                    shadow,
                                },
                                shadow => {
                                    let term = f(wi) * irradiance * cos;
                                    direct += term;
                                    let diffuse = diffuse_f * irradiance * cos;
                                    LightOutcome::Lit {
                                        wi,
                                        distance,
                                        irradiance,
                                        cos,
                                        diffuse,
                                        specular: specular.then(|| term - diffuse),
                                        term,
                                        shadow,
                                    }
                                }
                            }
                        }
                    }
                }
            };
            lights.push(LightTerm {
                light: i,
                kind: light_kind(light),
                outcome,
            });
        }
        let mut radiance = ambient + direct;
        let mut secondary = Vec::new();
        let mut li_of = |s: &Secondary| match s.trace.as_deref() {
            None => Color::BLACK,
            Some(t) => t.radiance.unwrap_or_else(|| {
                explained = false;
                Color::BLACK
            }),
        };
        match bounce {
            Bounce::None => {}
            // reflective.rs: the mirror lobe `kr·cr` along `r`, about the facing normal.
            Bounce::Mirror(r) if r.kr > 0.0 => {
                let weight = r.cr.eval(&hit.surface) * r.kr;
                if let (Some(m), _) = (Interface::Mirror { r: weight }).deltas_at(n, wo) {
                    let s = self.follow(hit, m.wi, TraceKind::Reflected, depth, m.weight, None);
                    radiance += m.weight * li_of(&s);
                    secondary.push(s);
                }
            }
            Bounce::Mirror(_) => {}
            // transparent.rs: the fixed lobes about the outward normal; nothing is built
            // beyond the last bounce.
            Bounce::Transparent(tr) if depth < self.integrator.max_depth() => {
                let interface = Interface::Fixed {
                    r: Color::BLACK,
                    kt: tr.kt,
                    ior: tr.ior,
                };
                if let (Some(m), transmitted) = interface.deltas_at(hit.normal(), wo) {
                    let reflected = TraceKind::Reflected;
                    match transmitted {
                        // Total internal reflection: the mirror's weight is 1.
                        None => {
                            let s = self.follow(hit, m.wi, reflected, depth, Color::WHITE, None);
                            radiance += li_of(&s);
                            secondary.push(s);
                        }
                        Some(t) => {
                            if tr.kr > 0.0 {
                                let cr = tr.cr.eval(&hit.surface);
                                let w = cr * tr.kr;
                                let s = self.follow(hit, m.wi, reflected, depth, w, None);
                                radiance += cr * tr.kr * li_of(&s);
                                secondary.push(s);
                            }
                            if t.weight.r > 0.0 {
                                let kind = TraceKind::Transmitted;
                                let s = self.follow(hit, t.wi, kind, depth, t.weight, None);
                                radiance += li_of(&s) * t.weight;
                                secondary.push(s);
                            }
                        }
                    }
                }
            }
            Bounce::Transparent(_) => {}
            // dielectric.rs: Fresnel's lobes, each attenuated by Beer–Lambert over the
            // length of its ray in the medium it travels in.
            Bounce::Dielectric(di) if depth < self.integrator.max_depth() => {
                let outward = hit.normal();
                let (cf_here, cf_there) = if outward.dot(wo) >= 0.0 {
                    (di.cf_out, di.cf_in)
                } else {
                    (di.cf_in, di.cf_out)
                };
                let interface = Interface::Fresnel {
                    ior: di.ior,
                    ior_out: di.ior_out,
                };
                if let (Some(m), transmitted) = interface.deltas_at(outward, wo) {
                    let kind = TraceKind::Reflected;
                    let s = self.follow(hit, m.wi, kind, depth, m.weight, Some(cf_here));
                    radiance += s.attenuation.unwrap_or(Color::WHITE) * li_of(&s) * m.weight;
                    secondary.push(s);
                    if let Some(t) = transmitted {
                        let kind = TraceKind::Transmitted;
                        let s = self.follow(hit, t.wi, kind, depth, t.weight, Some(cf_there));
                        radiance += s.attenuation.unwrap_or(Color::WHITE) * li_of(&s) * t.weight;
                        secondary.push(s);
                    }
                }
            }
            Bounce::Dielectric(_) => {}
        }
        (
            Shading::Lit {
                cd,
                ka: phong.ka,
                la,
                ambient,
                lights,
                secondary,
            },
            explained.then_some(radiance),
        )
    }

    /// The secondary ray from `hit` along `wi` at `depth`, traced as
    /// `Tracer::trace_secondary` does (offset off the surface; not beyond `max_depth`
    /// nor the sample's budget), with the Beer–Lambert attenuation `cf^d` over its
    /// length `d` (infinite on a miss or when not traced) for a medium `cf`.
    fn follow(
        &self,
        hit: &Hit,
        wi: Vec3,
        kind: TraceKind,
        depth: u32,
        weight: Color,
        cf: Option<Color>,
    ) -> Secondary {
        let left = self.left.get();
        let trace = (depth < self.integrator.max_depth() && left > 0).then(|| {
            self.left.set(left - 1);
            let ray = Ray::new(offset_ray_origin(&hit.surface, wi), wi);
            Box::new(self.trace(&ray, kind, depth + 1))
        });
        let distance = trace
            .as_ref()
            .and_then(|t| t.nearest.as_ref())
            .map_or(f64::INFINITY, |h| h.t);
        Secondary {
            kind,
            weight,
            attenuation: cf.map(|cf| crate::material::beer_lambert(cf, distance)),
            trace,
        }
    }

    /// The shadow ray of [`World::visible`] and every object hit on its segment.
    fn shadow(&self, hit: &Hit, wi: Vec3, distance: f64) -> Shadow {
        let world = self.world;
        let (ray, t_max, skip) = world.shadow_ray(&hit.surface, hit.object, wi, distance);
        let skipped = (skip != u32::MAX).then_some(skip as usize);
        let blockers = world
            .objects()
            .iter()
            .enumerate()
            .filter(|&(i, _)| Some(i) != skipped)
            .filter_map(|(i, o)| {
                o.geometry
                    .hit_part(&ray, world.epsilon, t_max)
                    .map(|(t, _)| (i, t))
            })
            .collect();
        let blocked = !world.visible(
            &hit.surface,
            hit.object,
            wi,
            distance,
            &mut RayStats::default(),
        );
        Shadow {
            ray,
            t_max,
            skipped,
            blockers,
            blocked,
        }
    }
}

/// The secondary rays a lit material casts.
enum Bounce<'a> {
    None,
    Mirror(&'a crate::material::Reflective),
    Transparent(&'a crate::material::Transparent),
    Dielectric(&'a crate::material::Dielectric),
}

/// The parts of the lit materials that shading reads.
struct Lit<'a> {
    color: &'a crate::texture::Texture,
    ka: f64,
    kd: f64,
    /// The Phong material, for its BSDF (the highlight).
    specular: Option<&'a crate::material::Phong>,
}

impl Lit<'_> {
    fn phong(p: &crate::material::Phong) -> Lit<'_> {
        Lit {
            color: &p.color,
            ka: p.ka,
            kd: p.kd,
            specular: Some(p),
        }
    }
}

/// A light's scene-file type name.
fn light_kind(light: &Light) -> &'static str {
    match light {
        Light::Point(_) => "point",
        Light::Directional(_) => "directional",
        Light::Area(_) => "area",
        Light::Environment(_) => "environment",
        Light::Shape(_) => "emission",
        Light::Spot(_) => "spot",
    }
}
