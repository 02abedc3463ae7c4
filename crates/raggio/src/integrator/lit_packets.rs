//! The lit packets: matte (and flat) spheres and planes under point and directional
//! lights, a packet of camera rays at a time.
//!
//! The general path shades each camera ray on its own, through the material's dispatch,
//! a `Hit` and one shadow-ray query per light. For the scenes the seed's lit examples
//! are made of, this path runs the same kernels in lanes ([`Lanes`]): the nearest hit
//! ([`World::nearest_lanes`]), the hit point and normal ([`SphereLanes::surface`],
//! [`PlaneLanes::surface`]), each light's sample ([`PointLight::sample_lanes`]), the
//! shadow rays ([`World::occluded_lanes`]) and the Lambertian sum (`Matte::shade`,
//! `direct_lighting`, restated here: see the note at [`LitPackets::shade`]), so that the
//! image is the same, bit for bit (`the_lit_path_gives_the_general_path_s_image`, in
//! `render.rs`). Where the general path branches per ray, the lanes compute both sides
//! and select.
//!
//! A shadow ray from inside a sphere must start off its surface (`offset_ray_origin`);
//! this path does not do that, and hands the rays back to the general path.

use crate::color::Color;
use crate::geometry::{Geometry, PlaneLanes, SphereLanes};
use crate::light::{Falloff, Light, PointLight};
use crate::material::brdf::Lambertian;
use crate::material::Material;
use crate::math::lanes::{Lanes, Mask, MAX_LANES};
use crate::ray::{RayLanes, RayStats};
use crate::world::{Skip, World};

/// What the lit path needs of one object, or of a miss: its shape and its shading.
#[derive(Clone, Copy, Debug, Default)]
struct Surface {
    /// 1 for a sphere, 0 for a plane or a miss.
    sphere: f64,
    /// A sphere's centre, or a plane's unit normal.
    a: [f64; 3],
    /// A sphere's radius.
    radius: f64,
    /// 1 when the lights shade it (matte), 0 when they do not (flat, a miss).
    lit: f64,
    /// The Lambertian BRDF `kd·cd/π`, as `Matte::shade` computes it.
    f: [f64; 3],
    /// What is added to the light: the ambient term `ka·cd·La` of a matte material, the
    /// colour of a flat one, the background for a miss.
    base: [f64; 3],
}

/// One light, as the lit path samples it.
#[derive(Clone, Copy, Debug)]
enum PacketLight {
    /// A point light: where it is, `intensity·color`, and its falloff.
    Point {
        /// The light's position.
        position: [f64; 3],
        /// `color · intensity`, as `PointLight::sample_irradiance` computes it.
        radiance: [f64; 3],
        /// Inverse-square falloff, else none.
        inverse_square: bool,
        /// Whether it casts shadows.
        shadows: bool,
    },
    /// A directional light: the direction to it and its irradiance.
    Directional {
        /// `−direction`.
        wi: [f64; 3],
        /// `color · intensity`.
        irradiance: [f64; 3],
        /// Whether it casts shadows.
        shadows: bool,
    },
}

/// The lit packets' view of a world ([`LitPackets::new`]), built once per tile.
pub(super) struct LitPackets {
    /// Entry `i` is object `i`; entry `len` a miss.
    surfaces: [Surface; LitPackets::MAX + 1],
    /// The number of objects.
    len: usize,
    /// The lights, in the world's order (the order of the sum).
    lights: Vec<PacketLight>,
}

/// The surfaces the camera rays of a packet hit, for reading their fields in lanes.
struct Gathered<'a> {
    /// Each lane's surface.
    lanes: [&'a Surface; MAX_LANES],
    /// Whether all are the same (most packets, inside an object's silhouette): their
    /// fields are then broadcast rather than gathered lane by lane.
    uniform: bool,
}

impl Gathered<'_> {
    /// The lanes of one field.
    #[inline(always)]
    fn get<V: Lanes>(&self, field: impl Fn(&Surface) -> f64) -> V {
        if self.uniform {
            V::splat(field(self.lanes[0]))
        } else {
            V::from_fn(|k| field(self.lanes[k]))
        }
    }
}

/// A lane mask with whether it is uniform, found once: most packets lie inside one
/// object's silhouette, where a mask is all set or all clear and a selection by it is no
/// work at all.
#[derive(Clone, Copy)]
struct Picked<M> {
    /// The mask.
    mask: M,
    /// Every lane set.
    all: bool,
    /// No lane set.
    none: bool,
}

impl<M: Mask> Picked<M> {
    /// `mask`, with its uniformity.
    #[inline(always)]
    fn of(mask: M) -> Picked<M> {
        Picked {
            mask,
            all: mask.all(),
            none: !mask.any(),
        }
    }

    /// `t`'s lanes where the mask is set, `f`'s elsewhere.
    #[inline(always)]
    fn pick<V: Lanes<Mask = M>>(self, t: V, f: V) -> V {
        if self.all {
            t
        } else if self.none {
            f
        } else {
            V::select(self.mask, t, f)
        }
    }
}

impl LitPackets {
    /// The most objects the lit packets take (more go through the general path, whose
    /// nearest-hit search then dominates anyway).
    const MAX: usize = 16;

    /// The lit packets for `world`, or `None` when it has anything the path does not do:
    /// a shape other than a sphere or a plane, a material other than matte or flat with
    /// constant colours, ambient occlusion, an environment, or a light other than point
    /// and directional ones.
    pub(super) fn new(world: &World) -> Option<LitPackets> {
        let objects = world.objects();
        if objects.len() > LitPackets::MAX
            || !world.only_spheres_and_planes()
            || world.environment.is_some()
            || world.ambient_occlusion.is_some()
        {
            return None;
        }
        let rgb = |c: Color| [c.r, c.g, c.b];
        let mut surfaces = [Surface::default(); LitPackets::MAX + 1];
        for (slot, o) in surfaces.iter_mut().zip(objects) {
            *slot = match &o.geometry {
                Geometry::Sphere(s) => Surface {
                    sphere: 1.0,
                    a: [s.center.x, s.center.y, s.center.z],
                    radius: s.radius,
                    ..Surface::default()
                },
                Geometry::Plane(p) => Surface {
                    a: [p.normal.x, p.normal.y, p.normal.z],
                    ..Surface::default()
                },
                _ => return None,
            };
            match world.materials.get(o.material)? {
                Material::Flat(m) => slot.base = rgb(m.color.constant()?),
                Material::Matte(m) => {
                    let cd = m.color.constant()?;
                    // Matte::shade's terms, by the same functions.
                    let ambient = if m.ka > 0.0 {
                        Lambertian { kd: m.ka }.rho(cd) * world.ambient
                    } else {
                        Color::BLACK
                    };
                    slot.lit = 1.0;
                    slot.f = rgb(Lambertian { kd: m.kd }.f(cd));
                    slot.base = rgb(ambient);
                }
                _ => return None,
            }
        }
        surfaces[objects.len()] = Surface {
            base: rgb(world.background),
            ..Surface::default()
        };
        let lights = world
            .lights
            .iter()
            .map(|light| match light {
                Light::Point(l) => Some(PacketLight::Point {
                    position: [l.position.x, l.position.y, l.position.z],
                    radiance: rgb(l.color * l.intensity),
                    inverse_square: l.falloff == Falloff::InverseSquare,
                    shadows: l.shadows,
                }),
                Light::Directional(l) => {
                    let wi = -l.direction;
                    Some(PacketLight::Directional {
                        wi: [wi.x, wi.y, wi.z],
                        irradiance: rgb(l.color * l.intensity),
                        shadows: l.shadows,
                    })
                }
                _ => None,
            })
            .collect::<Option<Vec<_>>>()?;
        Some(LitPackets {
            surfaces,
            len: objects.len(),
            lights,
        })
    }

    /// The radiance along the [`Lanes::N`] camera rays of `rays`, into `out[..N]`, with
    /// their primary and shadow rays counted in `stats`; or `false`, with nothing
    /// counted, when a shadow ray would start inside a sphere (see the module's
    /// comment), and the caller traces the rays on the general path.
    ///
    /// The Lambertian sum restates `Matte::shade` and `direct_lighting`: they evaluate a
    /// texture, an occlusion-weighted ambient term and any light (area lights and
    /// environments draw random numbers per sample) through one `Tracer`, which lanes of
    /// different pixels' states cannot share; the restated part is the three products
    /// and sums of `f · E · cos θ`, in their order.
    #[inline(always)]
    pub(super) fn shade<V: Lanes>(
        &self,
        world: &World,
        rays: &RayLanes<V>,
        stats: &mut RayStats,
        out: &mut [Color],
    ) -> bool {
        let splat = V::splat;
        let zero = V::zero();
        let hits = world.nearest_lanes(rays, f64::INFINITY);
        let o = hits.object;
        let mut lanes = [&self.surfaces[self.len]; MAX_LANES];
        for (lane, &o) in lanes.iter_mut().zip(&o[..V::N]) {
            *lane = &self.surfaces[(o as usize).min(self.len)];
        }
        let s = Gathered {
            lanes,
            uniform: o[..V::N].iter().all(|&i| i == o[0]),
        };
        let t = V::from_fn(|k| hits.t[k]);
        let [dx, dy, dz] = rays.direction;
        let (ax, ay, az): (V, V, V) = (s.get(|s| s.a[0]), s.get(|s| s.a[1]), s.get(|s| s.a[2]));
        let sphere = s.get::<V>(|s| s.sphere).cmp_eq(splat(1.0));
        let lit = s.get::<V>(|s| s.lit).cmp_eq(splat(1.0));
        // The hit point and the geometric normal: a plane's (its kernel: o + t d and its
        // normal) and, where a lane hit a sphere, a sphere's (its kernel: the normal
        // (o − c + t d) / r, the point re-projected onto the sphere).
        let plane = PlaneLanes {
            point: [ax, ay, az],
            normal: [ax, ay, az],
        };
        let ([mut px, mut py, mut pz], [mut gx, mut gy, mut gz]) = plane.surface(rays, t);
        if (sphere & lit).any() {
            let balls = SphereLanes {
                center: [ax, ay, az],
                radius: s.get(|s| s.radius),
            };
            let ([sx, sy, sz], [nx, ny, nz], _) = balls.surface(rays, t);
            let sphere = Picked::of(sphere);
            gx = sphere.pick(nx, gx);
            gy = sphere.pick(ny, gy);
            gz = sphere.pick(nz, gz);
            px = sphere.pick(sx, px);
            py = sphere.pick(sy, py);
            pz = sphere.pick(sz, pz);
        }
        // Hit::facing_normal: the normal turned to face the viewer.
        let flip = Picked::of((gx * dx + gy * dy + gz * dz).cmp_gt(zero));
        let (nx, ny, nz) = (
            flip.pick(gx.negate(), gx),
            flip.pick(gy.negate(), gy),
            flip.pick(gz.negate(), gz),
        );
        let (fr, fg, fb): (V, V, V) = (s.get(|s| s.f[0]), s.get(|s| s.f[1]), s.get(|s| s.f[2]));
        let skip = if s.uniform {
            Skip::One(o[0])
        } else {
            Skip::Lanes(V::from_fn(|k| f64::from(o[k])))
        };
        let mut shadow_rays = 0;
        let (mut lr, mut lg, mut lb) = (zero, zero, zero);
        for light in &self.lights {
            // PointLight::sample_irradiance's kernel, and Directional::sample_irradiance.
            let ([wx, wy, wz], distance, [ir, ig, ib], valid, shadows) = match *light {
                PacketLight::Point {
                    position,
                    radiance,
                    inverse_square,
                    shadows,
                } => {
                    let (wi, distance, e, valid) = PointLight::sample_lanes(
                        splat3(position),
                        splat3(radiance),
                        inverse_square,
                        [px, py, pz],
                    );
                    (wi, distance, e, valid, shadows)
                }
                PacketLight::Directional {
                    wi,
                    irradiance,
                    shadows,
                } => {
                    let all = zero.cmp_eq(zero);
                    let infinity = splat(f64::INFINITY);
                    (splat3(wi), infinity, splat3(irradiance), all, shadows)
                }
            };
            // direct_lighting's `contribution`: lit only from in front, and if visible.
            let cos = nx * wx + ny * wy + nz * wz;
            let mut on = lit & valid & cos.cmp_gt(zero);
            if !on.any() {
                continue;
            }
            if shadows {
                // World::visible: a shadow ray skips the plane it starts on, and the
                // sphere it leaves outwards; one that enters its own sphere is the
                // general path's.
                let outwards = (gx * wx + gy * wy + gz * wz).cmp_gt(zero);
                if (on & sphere & !outwards).any() {
                    return false;
                }
                shadow_rays += on.bits().count_ones();
                // The segment shortened as in World::visible (∞ stays ∞).
                let t_max = distance * splat(1.0 - 1e-9);
                let shadow = RayLanes {
                    origin: [px, py, pz],
                    direction: [wx, wy, wz],
                };
                let blocked = world.occluded_lanes(&shadow, t_max, skip, on);
                on &= !blocked;
            }
            // f · E · cos θ, summed over the lights in order (+0 where a lane is off).
            lr += V::keep(on, (fr * ir) * cos);
            lg += V::keep(on, (fg * ig) * cos);
            lb += V::keep(on, (fb * ib) * cos);
        }
        let (br, bg, bb): (V, V, V) = (
            s.get(|s| s.base[0]),
            s.get(|s| s.base[1]),
            s.get(|s| s.base[2]),
        );
        let lit = Picked::of(lit);
        let r = lit.pick(br + lr, br).to_array();
        let g = lit.pick(bg + lg, bg).to_array();
        let b = lit.pick(bb + lb, bb).to_array();
        for (k, out) in out[..V::N].iter_mut().enumerate() {
            *out = Color::new(r.as_ref()[k], g.as_ref()[k], b.as_ref()[k]);
        }
        stats.primary += V::N as u64;
        stats.shadow += u64::from(shadow_rays);
        true
    }
}

/// Each coordinate of `a` in every lane. (Not `a.map(V::splat)`: no lane operation may
/// run in a closure or in a function that is not `#[inline(always)]`, or it is compiled
/// without the AVX of `math::lanes::dispatch`; see `math/lanes.rs`.)
#[inline(always)]
fn splat3<V: Lanes>(a: [f64; 3]) -> [V; 3] {
    [V::splat(a[0]), V::splat(a[1]), V::splat(a[2])]
}
