//! Stereoscopic pairs: two eyes side by side on one film (RTFGU ch. 12).

use super::{Camera, CameraSample, Pinhole, ThinLens, ViewPlane};
use crate::math::Point3;
use crate::ray::Ray;

/// How the two images are arranged for free viewing (RTFGU §12.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Viewing {
    /// Left eye's image on the left: view with parallel (relaxed) eyes.
    Parallel,
    /// Left eye's image on the right: view cross-eyed.
    Transverse,
}

/// The camera each eye uses: a perspective camera with a view plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eye {
    /// A pinhole at the eye.
    Pinhole(Pinhole),
    /// A thin lens at the eye.
    ThinLens(ThinLens),
}

impl Eye {
    /// The pinhole camera of the eye (for a thin lens, the one it replaces).
    pub fn pinhole(&self) -> &Pinhole {
        match self {
            Eye::Pinhole(p) => p,
            Eye::ThinLens(t) => t.pinhole(),
        }
    }

    /// The same camera moved to `eye`, keeping its orientation (parallel viewing axes).
    fn moved_to(&self, eye: Point3) -> Eye {
        let p = self.pinhole();
        let moved = Pinhole::new(p.frame().moved_to(eye), *p.projection());
        match self {
            Eye::Pinhole(_) => Eye::Pinhole(moved),
            Eye::ThinLens(t) => Eye::ThinLens(t.with_pinhole(moved)),
        }
    }

    #[inline]
    fn ray_through(&self, x: f64, y: f64, d: f64, lens: [f64; 2]) -> Ray {
        match self {
            Eye::Pinhole(p) => p.ray_through(x, y, d),
            Eye::ThinLens(t) => t.ray_through(x, y, d, lens),
        }
    }
}

/// Two copies of a perspective camera, `2 r tan(β/2)` apart along `u` (`r` the distance
/// from the eye to `look_at`, `β` the stereo angle), with parallel viewing axes and
/// view windows shifted towards each other so that the plane through `look_at` has
/// no parallax: both eyes see `look_at` at their image centre, and the lines of sight
/// to it meet at the angle `β` (RTFGU §12.2, off-axis projection).
///
/// The film holds both images side by side with `gap` background pixels between them:
/// `2 width + gap` by `height`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stereo {
    left: Eye,
    right: Eye,
    /// Half the baseline over the distance to `look_at`: `tan(β/2)`. The window shift
    /// at view-plane distance `d` is `d tan(β/2)`.
    tan_half_beta: f64,
    viewing: Viewing,
    gap: u32,
}

impl Stereo {
    /// The pair built from `base` (its eye is the midpoint between the eyes) converging
    /// on `look_at` at the stereo angle `beta_degrees ∈ [0, 180)`, with `gap` pixels
    /// between the images. `None` when the angle is out of range or `look_at` lies at
    /// the eye.
    pub fn new(
        base: Eye,
        look_at: Point3,
        beta_degrees: f64,
        viewing: Viewing,
        gap: u32,
    ) -> Option<Stereo> {
        if !(0.0..180.0).contains(&beta_degrees) {
            return None;
        }
        let frame = *base.pinhole().frame();
        let r = (look_at - frame.eye).length();
        if !(r > 0.0 && r.is_finite()) {
            return None;
        }
        let tan_half_beta = (0.5 * beta_degrees).to_radians().tan();
        let x = r * tan_half_beta;
        Some(Stereo {
            left: base.moved_to(frame.eye - frame.u * x),
            right: base.moved_to(frame.eye + frame.u * x),
            tan_half_beta,
            viewing,
            gap,
        })
    }

    /// The eye seeing the left-hand image of the film (the left eye for parallel
    /// viewing), with the sign of its window shift along `u`.
    fn halves(&self) -> [(&Eye, f64); 2] {
        match self.viewing {
            Viewing::Parallel => [(&self.left, 1.0), (&self.right, -1.0)],
            Viewing::Transverse => [(&self.right, -1.0), (&self.left, 1.0)],
        }
    }

    /// How the halves are arranged.
    pub fn viewing(&self) -> Viewing {
        self.viewing
    }

    /// The eye cameras, left then right.
    pub fn eyes(&self) -> (&Eye, &Eye) {
        (&self.left, &self.right)
    }
}

impl Camera for Stereo {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, s: &CameraSample) -> Option<Ray> {
        let w = vp.width;
        let (half, col) = if s.col < w {
            (0, s.col)
        } else if s.col - w < self.gap {
            return None;
        } else {
            (1, s.col - w - self.gap)
        };
        let (eye, sign) = self.halves()[half];
        let local = CameraSample { col, ..*s };
        let (x, y, d) = eye.pinhole().projection().view_point(vp, &local);
        // The left eye sits at −x_e u: `look_at` is at +x_e along u from it and appears
        // at view-plane x = d tan(β/2); shifting the window there centres it.
        Some(eye.ray_through(x + sign * d * self.tan_half_beta, y, d, s.lens))
    }

    fn film_size(&self, vp: &ViewPlane) -> (u32, u32) {
        // Saturating: a film too wide is refused when it is allocated, not wrapped.
        let width = vp.width.saturating_mul(2).saturating_add(self.gap);
        (width, vp.height)
    }

    fn uses_lens(&self) -> bool {
        matches!(self.left, Eye::ThinLens(_))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Frame, Projection};
    use super::*;
    use crate::math::Vec3;

    fn vp() -> ViewPlane {
        ViewPlane {
            width: 20,
            height: 10,
            pixel_size: 1.0,
        }
    }

    fn s(col: u32, row: u32) -> CameraSample {
        CameraSample {
            col,
            row,
            offset: [0.5; 2],
            lens: [0.5; 2],
        }
    }

    fn corner(col: u32, row: u32) -> CameraSample {
        CameraSample {
            offset: [0.0; 2],
            ..s(col, row)
        }
    }

    const EYE: Vec3 = Vec3::new(1.0, 2.0, 30.0);
    const LOOK_AT: Vec3 = Vec3::new(0.0, 0.0, 0.0);

    fn pair(viewing: Viewing, beta: f64, gap: u32) -> Stereo {
        let frame = Frame::new(EYE, LOOK_AT, Vec3::Y).unwrap();
        let base = Eye::Pinhole(Pinhole::new(
            frame,
            Projection::Distance { d: 15.0, zoom: 1.0 },
        ));
        Stereo::new(base, LOOK_AT, beta, viewing, gap).unwrap()
    }

    #[test]
    fn film_is_two_images_and_a_gap() {
        assert_eq!(pair(Viewing::Parallel, 5.0, 7).film_size(&vp()), (47, 10));
        assert_eq!(pair(Viewing::Parallel, 5.0, 0).film_size(&vp()), (40, 10));
        let huge = ViewPlane {
            width: u32::MAX / 2 + 1,
            ..vp()
        };
        assert_eq!(pair(Viewing::Parallel, 5.0, 3).film_size(&huge).0, u32::MAX);
    }

    #[test]
    fn gap_pixels_are_background() {
        let cam = pair(Viewing::Transverse, 5.0, 4);
        for row in 0..10 {
            for col in 0..44 {
                let gap = (20..24).contains(&col);
                assert_eq!(cam.generate_ray(&vp(), &s(col, row)).is_none(), gap);
            }
        }
    }

    #[test]
    fn eyes_are_a_baseline_apart_and_converge_on_look_at() {
        for beta in [0.0, 2.0, 10.0, 60.0] {
            let cam = pair(Viewing::Parallel, beta, 3);
            // The window centres: corner of pixels (10, 5) in each half.
            let l = cam.generate_ray(&vp(), &corner(10, 5)).unwrap();
            let r = cam.generate_ray(&vp(), &corner(33, 5)).unwrap();
            let dist = (EYE - LOOK_AT).length();
            let baseline = 2.0 * dist * (beta / 2.0f64).to_radians().tan();
            assert!(((r.origin - l.origin).length() - baseline).abs() < 1e-12);
            // The midpoint of the eyes is the base eye; the baseline is along u.
            assert!(((l.origin + r.origin) * 0.5 - EYE).length() < 1e-12);
            let frame = Frame::new(EYE, LOOK_AT, Vec3::Y).unwrap();
            assert!((r.origin - l.origin - frame.u * baseline).length() < 1e-12);
            // Both centre rays point at look_at; they meet there at the angle β.
            for ray in [l, r] {
                let to = (LOOK_AT - ray.origin).normalize();
                assert!((ray.direction - to).length() < 1e-12, "{beta}");
            }
            let angle = l.direction.dot(r.direction).clamp(-1.0, 1.0).acos();
            assert!((angle.to_degrees() - beta).abs() < 1e-6);
        }
    }

    #[test]
    fn transverse_swaps_the_halves() {
        let par = pair(Viewing::Parallel, 8.0, 2);
        let tra = pair(Viewing::Transverse, 8.0, 2);
        for row in 0..10 {
            for col in 0..20 {
                let right_half = col + 22;
                assert_eq!(
                    par.generate_ray(&vp(), &s(col, row)),
                    tra.generate_ray(&vp(), &s(right_half, row))
                );
                assert_eq!(
                    par.generate_ray(&vp(), &s(right_half, row)),
                    tra.generate_ray(&vp(), &s(col, row))
                );
            }
        }
        // And in parallel viewing the left half comes from the eye on the left (−u).
        let l = par.generate_ray(&vp(), &s(3, 3)).unwrap().origin;
        let frame = Frame::new(EYE, LOOK_AT, Vec3::Y).unwrap();
        assert!((l - EYE).dot(frame.u) < 0.0);
    }

    #[test]
    fn bad_angles_are_rejected() {
        let frame = Frame::new(EYE, LOOK_AT, Vec3::Y).unwrap();
        let base = Eye::Pinhole(Pinhole::new(frame, Projection::fov(40.0).unwrap()));
        for beta in [-1.0, 180.0, f64::NAN] {
            assert!(Stereo::new(base, LOOK_AT, beta, Viewing::Parallel, 0).is_none());
        }
        assert!(Stereo::new(base, EYE, 5.0, Viewing::Parallel, 0).is_none());
    }
}
