//! Area lights: emitting rectangles, disks and spheres (RTFGU ch. 18; pbrt-v4 §12.2).

use super::{Illuminate, LiSample, LightSample};
use crate::color::Color;
use crate::geometry::{Disk, Rectangle, Sphere};
use crate::math::{Onb, Point3, Vec3};
use crate::ray::Ray;
use crate::sampling::mapping::concentric_disk;
use std::f64::consts::PI;

/// The shape of an area light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Emitter {
    /// A parallelogram emitting from its front side (along `a × b`).
    Rectangle(Rectangle),
    /// A disk emitting from its front side (along its normal).
    Disk(Disk),
    /// A sphere emitting outwards.
    Sphere(Sphere),
}

/// A surface of constant emitted radiance `L = intensity · color` (RTFGU §18.2's
/// `Emissive` with `ls · ce`), sampled for soft shadows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLight {
    /// The emitting surface.
    pub shape: Emitter,
    /// The emitted colour.
    pub color: Color,
    /// Its scale.
    pub intensity: f64,
    /// Shadow samples per shading point (≥ 1).
    pub samples: u32,
}

impl AreaLight {
    /// The emitted radiance `L`.
    #[inline]
    pub fn radiance(&self) -> Color {
        self.color * self.intensity
    }
}

impl Illuminate for AreaLight {
    /// Flat emitters are sampled uniformly by area, with the solid-angle pdf
    /// `pdf_area · d² / cos θ_light` (pbrt-v4 §6.1.3); the sphere uniformly over the cone
    /// it subtends (pbrt-v4 §6.2.4), pdf `1 / (2π (1 − cos θ_max))`.
    fn sample_li(&self, p: Point3, n: Vec3, u: [f64; 2]) -> Option<LiSample> {
        let (q, nq) = match self.shape {
            Emitter::Rectangle(r) => (r.sample(u).0, r.normal()),
            Emitter::Disk(d) => (d.sample(u).0, d.normal),
            Emitter::Sphere(s) => {
                let e = sample_sphere_cone(&s, self.radiance(), p, u)?;
                return Some(LiSample {
                    radiance: self.radiance(),
                    wi: e.wi,
                    distance: e.distance,
                    pdf: sphere_cone_pdf(&s, p),
                    delta: false,
                });
            }
        };
        let _ = n;
        let to = q - p;
        let distance = to.length();
        if !(distance > 0.0) {
            return None;
        }
        let wi = to / distance;
        let pdf = self.pdf_li(p, wi, q, nq);
        (pdf > 0.0 && pdf.is_finite()).then_some(LiSample {
            radiance: self.radiance(),
            wi,
            distance,
            pdf,
            delta: false,
        })
    }

    fn pdf_li(&self, p: Point3, wi: Vec3, q: Point3, nq: Vec3) -> f64 {
        let area = match self.shape {
            Emitter::Rectangle(r) => r.area(),
            Emitter::Disk(d) => d.area(),
            Emitter::Sphere(s) => return sphere_cone_pdf(&s, p),
        };
        // One-sided: seen from behind the emitter has no pdf.
        let cos_l = -nq.dot(wi);
        if !(cos_l > 0.0) {
            return 0.0;
        }
        (q - p).length_squared() / (cos_l * area)
    }

    /// `Φ = π A L` for a one-sided Lambertian emitter of area `A` (pbrt-v4
    /// `DiffuseAreaLight::Phi`).
    fn power(&self, _: f64) -> f64 {
        let area = match self.shape {
            Emitter::Rectangle(r) => r.area(),
            Emitter::Disk(d) => d.area(),
            Emitter::Sphere(s) => 4.0 * PI * s.radius * s.radius,
        };
        PI * area * self.radiance().average()
    }

    /// Flat emitters are sampled uniformly by area, and the estimate is
    /// `L · cos θ_light / (d² · pdf_area)` (RTFGU eq. 18.4; pbrt-v4 §4.2.3's change of
    /// variables from area to solid angle). The sphere is sampled uniformly over the
    /// cone of directions it subtends (pbrt-v4 §6.2.4), so that no sample falls on its
    /// hidden half, and the estimate is `L / pdf_ω` with `pdf_ω = 1 / (2π (1 − cos θ_max))`.
    /// `u = (½, ½)` is the centre of the emitter (rectangle, disk) or the direction to
    /// the sphere's centre: integrators that do not sample area lights use it.
    fn sample_irradiance(&self, p: Point3, _n: Vec3, u: [f64; 2]) -> Option<LightSample> {
        let l = self.radiance();
        let (q, nq, pdf_area) = match self.shape {
            Emitter::Rectangle(r) => {
                let (q, pdf) = r.sample(u);
                (q, r.normal(), pdf)
            }
            Emitter::Disk(d) => {
                let (q, pdf) = d.sample(u);
                (q, d.normal, pdf)
            }
            Emitter::Sphere(s) => return sample_sphere_cone(&s, l, p, u),
        };
        let to = q - p;
        let d2 = to.length_squared();
        let distance = d2.sqrt();
        if !(distance > 0.0) {
            return None;
        }
        let wi = to / distance;
        // One-sided: the light's front faces the point only when cos θ_light > 0.
        let cos_l = -nq.dot(wi);
        if !(cos_l > 0.0) {
            return None;
        }
        Some(LightSample {
            wi,
            distance,
            irradiance: l * (cos_l / (d2 * pdf_area)),
        })
    }

    #[inline]
    fn casts_shadows(&self) -> bool {
        true
    }

    #[inline]
    fn is_delta(&self) -> bool {
        false
    }

    #[inline]
    fn samples(&self) -> u32 {
        self.samples
    }
}

/// The solid-angle pdf of [`sample_sphere_cone`] from `p`: `1 / (2π (1 − cos θ_max))`,
/// 0 inside the sphere.
pub(super) fn sphere_cone_pdf(s: &Sphere, p: Point3) -> f64 {
    let dc2 = (s.center - p).length_squared();
    let r2 = s.radius * s.radius;
    if !(dc2 > r2) {
        return 0.0;
    }
    let sin2_max = r2 / dc2;
    let one_minus_cos_max = sin2_max / (1.0 + (1.0 - sin2_max).max(0.0).sqrt());
    1.0 / (2.0 * PI * one_minus_cos_max)
}

/// A direction uniform over the cone from `p` subtended by the sphere. The unit disk
/// (concentric map) is taken onto the cap with `cos θ = 1 − r² (1 − cos θ_max)`, which
/// preserves area (uniform `r²` ↔ uniform `cos θ`), so the centre of the square maps to
/// the axis.
pub(super) fn sample_sphere_cone(
    s: &Sphere,
    l: Color,
    p: Point3,
    u: [f64; 2],
) -> Option<LightSample> {
    let axis = s.center - p;
    let dc2 = axis.length_squared();
    let r2 = s.radius * s.radius;
    // Inside (or on) an outward-emitting sphere no light arrives.
    if !(dc2 > r2) {
        return None;
    }
    let dc = dc2.sqrt();
    let sin2_max = r2 / dc2;
    // 1 − cos θ_max, computed without cancellation for small spheres:
    // 1 − √(1 − s²) = s² / (1 + √(1 − s²)).
    let one_minus_cos_max = sin2_max / (1.0 + (1.0 - sin2_max).max(0.0).sqrt());
    let (x, y) = concentric_disk(u);
    let rho2 = x * x + y * y;
    let one_minus_cos = rho2 * one_minus_cos_max;
    let cos_theta = 1.0 - one_minus_cos;
    let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let frame = Onb::from_w(axis / dc);
    let (cp, sp) = if rho2 > 0.0 {
        let rho = rho2.sqrt();
        (x / rho, y / rho)
    } else {
        (1.0, 0.0)
    };
    let wi = frame
        .to_world(Vec3::new(sin_theta * cp, sin_theta * sp, cos_theta))
        .normalize();
    // The distance to the near side, from the robust ray-sphere roots; at the very
    // silhouette rounding may report a miss, then the tangent distance is used.
    let distance = match s.roots(&Ray::new(p, wi)) {
        Some((t0, _)) if t0 > 0.0 => t0,
        _ => (dc2 - r2).sqrt(),
    };
    let pdf = 1.0 / (2.0 * PI * one_minus_cos_max);
    Some(LightSample {
        wi,
        distance,
        irradiance: l / pdf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    /// The mean and standard error of the irradiance E = ∫ L cos θ dω at `p` with
    /// normal `n` (unoccluded).
    fn irradiance(light: &AreaLight, p: Point3, n: Vec3, count: u32) -> (f64, f64) {
        let mut rng = Pcg32::new(7, 11);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..count {
            let u = [rng.next_f64(), rng.next_f64()];
            let e = light
                .sample_irradiance(p, n, u)
                .map_or(0.0, |s| s.irradiance.r * s.wi.dot(n).max(0.0));
            sum += e;
            sum2 += e * e;
        }
        let m = sum / f64::from(count);
        let var = (sum2 / f64::from(count) - m * m).max(0.0);
        (m, (var / f64::from(count)).sqrt())
    }

    fn light(shape: Emitter, intensity: f64) -> AreaLight {
        AreaLight {
            shape,
            color: Color::WHITE,
            intensity,
            samples: 1,
        }
    }

    #[test]
    fn disk_irradiance_matches_the_analytic_form() {
        // A disk of radius R facing a point on its axis at height h:
        // E = L π R² / (h² + R²) (e.g. Howell's configuration factor catalogue, B-13).
        for (h, r) in [(1.0, 1.0), (3.0, 0.5), (0.2, 2.0)] {
            let d = Disk::new(Vec3::new(0.0, h, 0.0), -Vec3::Y, r).unwrap();
            let l = light(Emitter::Disk(d), 2.0);
            let (m, se) = irradiance(&l, Vec3::ZERO, Vec3::Y, 200_000);
            let exact = 2.0 * PI * r * r / (h * h + r * r);
            assert!(
                (m - exact).abs() < 5.0 * se + 1e-12,
                "h={h} r={r}: {m} vs {exact} ± {se}"
            );
        }
    }

    #[test]
    fn disk_light_is_one_sided() {
        let d = Disk::new(Vec3::new(0.0, 1.0, 0.0), Vec3::Y, 1.0).unwrap();
        let l = light(Emitter::Disk(d), 1.0);
        assert_eq!(irradiance(&l, Vec3::ZERO, Vec3::Y, 1000).0, 0.0);
    }

    #[test]
    fn square_irradiance_matches_the_analytic_form() {
        // A 2a × 2a square centred above the point at height h, parallel to it: four
        // quadrants, each a rectangle with a corner above the point, whose view factor
        // is F = 1/2π [X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))] with
        // X = Y = a/h (Howell's catalogue, B-3), and E = π L F.
        let (a, h) = (1.0, 1.5);
        let r = Rectangle::new(
            Vec3::new(-a, h, -a),
            Vec3::new(2.0 * a, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 2.0 * a),
        )
        .unwrap();
        assert_eq!(r.normal(), -Vec3::Y);
        let l = light(Emitter::Rectangle(r), 1.0);
        let (m, se) = irradiance(&l, Vec3::ZERO, Vec3::Y, 200_000);
        let x = a / h;
        let s = (1.0 + x * x).sqrt();
        let quadrant = 0.5 * 2.0 * (x / s) * (x / s).atan();
        let exact = 4.0 * quadrant;
        assert!((m - exact).abs() < 5.0 * se, "{m} vs {exact} ± {se}");
    }

    #[test]
    fn sphere_irradiance_is_that_of_a_point_of_equal_power() {
        // A sphere of radius r at distance d on the normal: E = L π r² / d² (it subtends
        // sin² θ_max = r²/d², and a uniform sphere's E is L π sin² θ_max facing it).
        let (r, d) = (0.5, 2.0);
        let s = Sphere::new(Vec3::new(0.0, 0.0, d), r);
        let l = light(Emitter::Sphere(s), 1.0);
        let (m, se) = irradiance(&l, Vec3::ZERO, Vec3::Z, 200_000);
        let exact = PI * r * r / (d * d);
        assert!(
            (m - exact).abs() < 5.0 * se + 1e-12,
            "{m} vs {exact} ± {se}"
        );
        // Inside: nothing.
        assert!(l.sample_irradiance(s.center, Vec3::Z, [0.3, 0.3]).is_none());
        // The centre of the square points at the centre, at the near distance.
        let c = l
            .sample_irradiance(Vec3::ZERO, Vec3::Z, [0.5, 0.5])
            .unwrap();
        assert_eq!(c.wi, Vec3::Z);
        assert!((c.distance - (d - r)).abs() < 1e-12);
    }

    #[test]
    fn sampled_sphere_directions_hit_the_sphere_at_the_reported_distance() {
        let s = Sphere::new(Vec3::new(1.0, 2.0, -3.0), 0.7);
        let l = light(Emitter::Sphere(s), 1.0);
        let mut rng = Pcg32::new(1, 2);
        for _ in 0..10_000 {
            let smp = l
                .sample_irradiance(Vec3::ZERO, Vec3::Z, [rng.next_f64(), rng.next_f64()])
                .unwrap();
            let q = smp.wi * smp.distance;
            assert!(((q - s.center).length() - 0.7).abs() < 1e-9);
        }
    }
}
