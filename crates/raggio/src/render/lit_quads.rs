//! The lit path: matte (and flat) spheres and planes under point and directional
//! lights, four camera rays at a time.
//!
//! The general path shades each camera ray on its own, through the material's dispatch,
//! a `Hit` and one shadow-ray query per light. For the scenes the seed's lit examples
//! are made of, this path runs the same arithmetic in four lanes ([`Lanes4`]): the
//! nearest hit ([`World::nearest_t4`]), the hit point and normal (`Sphere::surface_point`,
//! `Plane::surface_at`), each light's sample (`PointLight::sample_li`), the shadow rays
//! ([`World::occluded4`]) and the Lambertian sum (`Matte::shade`, `direct_lighting`),
//! each operation in the same order as there, so that the image is the same, bit for
//! bit (`the_lit_path_gives_the_general_path_s_image`, in `render.rs`). Where the
//! general path branches per ray, the lanes compute both sides and select.
//!
//! A shadow ray from inside a sphere must start off its surface (`offset_ray_origin`);
//! this path does not do that, and hands the four rays back to the general path.

use crate::color::Color;
use crate::geometry::Geometry;
use crate::light::{Falloff, Light};
use crate::material::brdf::Lambertian;
use crate::material::Material;
use crate::math::lanes::Lanes4;
use crate::ray::{RayStats, Rays4};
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
enum QuadLight {
    /// A point light: where it is, `intensity·color`, and its falloff.
    Point {
        /// The light's position.
        position: [f64; 3],
        /// `color · intensity`, as `PointLight::sample_li` computes it.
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

/// The lit path's view of a world ([`LitQuads::new`]), built once per tile.
pub(super) struct LitQuads {
    /// Entry `i` is object `i`; entry `len` a miss.
    surfaces: [Surface; LitQuads::MAX + 1],
    /// The number of objects.
    len: usize,
    /// The lights, in the world's order (the order of the sum).
    lights: Vec<QuadLight>,
}

/// The surfaces four camera rays hit, for reading their fields in lanes.
struct Hit4<'a> {
    /// Each lane's surface.
    lanes: [&'a Surface; 4],
    /// Whether all four are the same (most quads, inside an object's silhouette): their
    /// fields are then broadcast rather than gathered lane by lane.
    uniform: bool,
}

impl Hit4<'_> {
    /// Four lanes of one field.
    #[inline(always)]
    fn get<V: Lanes4>(&self, field: impl Fn(&Surface) -> f64) -> V {
        if self.uniform {
            V::splat(field(self.lanes[0]))
        } else {
            V::from(self.lanes.map(field))
        }
    }
}

/// A lane mask with whether it is uniform, found once: most quads lie inside one
/// object's silhouette, where a mask is all set or all clear and a selection by it is no
/// work at all (a blend is three operations per register pair on SSE2).
#[derive(Clone, Copy)]
struct Mask<V> {
    /// The mask.
    mask: V,
    /// Every lane set.
    all: bool,
    /// No lane set.
    none: bool,
}

impl<V: Lanes4> Mask<V> {
    /// `mask`, with its uniformity.
    #[inline(always)]
    fn of(mask: V) -> Mask<V> {
        let bits = mask.move_mask();
        Mask {
            mask,
            all: bits == 0b1111,
            none: bits == 0,
        }
    }

    /// `t`'s lanes where the mask is set, `f`'s elsewhere.
    #[inline(always)]
    fn pick(self, t: V, f: V) -> V {
        if self.all {
            t
        } else if self.none {
            f
        } else {
            self.mask.blend(t, f)
        }
    }
}

impl LitQuads {
    /// The most objects the lit path takes (more go through the general path, whose
    /// nearest-hit search then dominates anyway).
    const MAX: usize = 16;

    /// The lit path for `world`, or `None` when it has anything the path does not do:
    /// a shape other than a sphere or a plane, a material other than matte or flat with
    /// constant colours, ambient occlusion, an environment, or a light other than point
    /// and directional ones.
    pub(super) fn new(world: &World) -> Option<LitQuads> {
        let objects = world.objects();
        if objects.len() > LitQuads::MAX
            || !world.only_spheres_and_planes()
            || world.environment.is_some()
            || world.ambient_occlusion.is_some()
        {
            return None;
        }
        let rgb = |c: Color| [c.r, c.g, c.b];
        let mut surfaces = [Surface::default(); LitQuads::MAX + 1];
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
                Light::Point(l) => Some(QuadLight::Point {
                    position: [l.position.x, l.position.y, l.position.z],
                    radiance: rgb(l.color * l.intensity),
                    inverse_square: l.falloff == Falloff::InverseSquare,
                    shadows: l.shadows,
                }),
                Light::Directional(l) => {
                    let wi = -l.direction;
                    Some(QuadLight::Directional {
                        wi: [wi.x, wi.y, wi.z],
                        irradiance: rgb(l.color * l.intensity),
                        shadows: l.shadows,
                    })
                }
                _ => None,
            })
            .collect::<Option<Vec<_>>>()?;
        Some(LitQuads {
            surfaces,
            len: objects.len(),
            lights,
        })
    }

    /// The radiance along four camera rays, one `[r, g, b, 0]` register per ray, with
    /// their primary and shadow rays counted in `stats`; or `None`, with nothing
    /// counted, when a shadow ray would start inside a sphere (see the module's
    /// comment), and the caller traces the four rays on the general path.
    #[inline(always)]
    pub(super) fn shade4<V: Lanes4>(
        &self,
        world: &World,
        rays: &Rays4<V>,
        stats: &mut RayStats,
    ) -> Option<[V; 4]> {
        let splat = V::splat;
        let zero = V::zero();
        let hits = world.nearest_t4(rays, f64::INFINITY);
        let o = hits.object;
        let s = Hit4 {
            lanes: o.map(|o| &self.surfaces[(o as usize).min(self.len)]),
            uniform: o[1] == o[0] && o[2] == o[0] && o[3] == o[0],
        };
        let t = V::from(hits.t);
        let [ox, oy, oz] = rays.origin;
        let [dx, dy, dz] = rays.direction;
        let (ax, ay, az): (V, V, V) = (s.get(|s| s.a[0]), s.get(|s| s.a[1]), s.get(|s| s.a[2]));
        let sphere = s.get::<V>(|s| s.sphere).cmp_eq(splat(1.0));
        let lit = s.get::<V>(|s| s.lit).cmp_eq(splat(1.0));
        // The hit point and the geometric normal: a plane's (Plane::surface_at: o + t d
        // and its normal) and, where a lane hit a sphere, a sphere's
        // (Sphere::surface_point: the normal (o − c + t d) / r, the point re-projected
        // onto the sphere).
        let (mut px, mut py, mut pz) = (ox + dx * t, oy + dy * t, oz + dz * t);
        let (mut gx, mut gy, mut gz) = (ax, ay, az);
        if (sphere & lit).any() {
            let r: V = s.get(|s| s.radius);
            let (fx, fy, fz) = ((ox - ax) + dx * t, (oy - ay) + dy * t, (oz - az) + dz * t);
            let len = (fx * fx + fy * fy + fz * fz).sqrt();
            let scale = r / len;
            let scaled = Mask::of(len.cmp_gt(zero));
            let sphere = Mask::of(sphere);
            gx = sphere.pick(fx / r, gx);
            gy = sphere.pick(fy / r, gy);
            gz = sphere.pick(fz / r, gz);
            px = sphere.pick(ax + scaled.pick(fx * scale, fx), px);
            py = sphere.pick(ay + scaled.pick(fy * scale, fy), py);
            pz = sphere.pick(az + scaled.pick(fz * scale, fz), pz);
        }
        // Hit::facing_normal: the normal turned to face the viewer.
        let flip = Mask::of((gx * dx + gy * dy + gz * dz).cmp_gt(zero));
        let neg = splat(-0.0);
        let (nx, ny, nz) = (
            flip.pick(gx ^ neg, gx),
            flip.pick(gy ^ neg, gy),
            flip.pick(gz ^ neg, gz),
        );
        let (fr, fg, fb): (V, V, V) = (s.get(|s| s.f[0]), s.get(|s| s.f[1]), s.get(|s| s.f[2]));
        let skip = if s.uniform {
            Skip::One(o[0])
        } else {
            Skip::Lanes(V::from(o.map(f64::from)))
        };
        let mut shadow_rays = 0;
        let (mut lr, mut lg, mut lb) = (zero, zero, zero);
        for light in &self.lights {
            // PointLight::sample_li and Directional::sample_li.
            let (wx, wy, wz, distance, ir, ig, ib, valid, shadows) = match *light {
                QuadLight::Point {
                    position,
                    radiance,
                    inverse_square,
                    shadows,
                } => {
                    let tx = splat(position[0]) - px;
                    let ty = splat(position[1]) - py;
                    let tz = splat(position[2]) - pz;
                    let d2 = tx * tx + ty * ty + tz * tz;
                    let distance = d2.sqrt();
                    let [rr, rg, rb] = splat3(radiance);
                    let (ir, ig, ib) = if inverse_square {
                        let k = splat(1.0) / d2;
                        (rr * k, rg * k, rb * k)
                    } else {
                        (rr, rg, rb)
                    };
                    let k = splat(1.0) / distance;
                    let valid = distance.cmp_gt(zero);
                    (tx * k, ty * k, tz * k, distance, ir, ig, ib, valid, shadows)
                }
                QuadLight::Directional {
                    wi,
                    irradiance,
                    shadows,
                } => {
                    let [wx, wy, wz] = splat3(wi);
                    let [ir, ig, ib] = splat3(irradiance);
                    let all = splat(0.0).cmp_eq(zero);
                    (wx, wy, wz, splat(f64::INFINITY), ir, ig, ib, all, shadows)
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
                    return None;
                }
                shadow_rays += on.move_mask().count_ones();
                // The segment shortened as in World::visible (∞ stays ∞).
                let t_max = distance * splat(1.0 - 1e-9);
                let blocked = world.occluded4([px, py, pz], [wx, wy, wz], t_max, skip, on);
                on &= !blocked;
            }
            // f · E · cos θ, summed over the lights in order.
            // A mask's lanes are all ones or all zeros: `on & c` is `c` or +0.
            lr += on & ((fr * ir) * cos);
            lg += on & ((fg * ig) * cos);
            lb += on & ((fb * ib) * cos);
        }
        let (br, bg, bb): (V, V, V) = (
            s.get(|s| s.base[0]),
            s.get(|s| s.base[1]),
            s.get(|s| s.base[2]),
        );
        let lit = Mask::of(lit);
        let r = lit.pick(br + lr, br).to_array();
        let g = lit.pick(bg + lg, bg).to_array();
        let b = lit.pick(bb + lb, bb).to_array();
        stats.primary += 4;
        stats.shadow += u64::from(shadow_rays);
        Some([
            V::from([r[0], g[0], b[0], 0.0]),
            V::from([r[1], g[1], b[1], 0.0]),
            V::from([r[2], g[2], b[2], 0.0]),
            V::from([r[3], g[3], b[3], 0.0]),
        ])
    }
}

/// Each coordinate of `a` in every lane. (Not `a.map(V::splat)`: no lane operation may
/// run in a closure or in a function that is not `#[inline(always)]`, or it is compiled
/// without the AVX2 of `math::lanes::dispatch`; see `math/lanes.rs`.)
#[inline(always)]
fn splat3<V: Lanes4>(a: [f64; 3]) -> [V; 3] {
    [V::splat(a[0]), V::splat(a[1]), V::splat(a[2])]
}
