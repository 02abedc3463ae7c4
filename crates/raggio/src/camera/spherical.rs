//! The spherical panoramic camera: longitude and latitude across the image (RTFGU §11.3).

use super::{Camera, CameraSample, Frame, ViewPlane};
use crate::ray::Ray;

/// A panorama: the normalised view-plane point `(xn, yn) ∈ [−1, 1]²` (`xn = 2x/W`,
/// `yn = 2y/H` for a window of `W × H` world units) sees azimuth `λ = xn λ_max/2` about
/// `v` and elevation `ψ = yn ψ_max/2` from the `u`–`w` plane; the direction is
/// `cos ψ sin λ u + sin ψ v − cos ψ cos λ w` (RTFGU §11.3, with `θ = π/2 − ψ`,
/// `φ = π − λ`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spherical {
    frame: Frame,
    /// `(λ_max, ψ_max)` in degrees, as given.
    degrees: (f64, f64),
    half_lambda_max: f64,
    half_psi_max: f64,
}

impl Spherical {
    /// The panorama at `frame` covering `lambda_max_degrees ∈ (0, 360]` horizontally and
    /// `psi_max_degrees ∈ (0, 180]` vertically; `None` outside those ranges.
    pub fn new(frame: Frame, lambda_max_degrees: f64, psi_max_degrees: f64) -> Option<Spherical> {
        let lambda_ok = lambda_max_degrees > 0.0 && lambda_max_degrees <= 360.0;
        let psi_ok = psi_max_degrees > 0.0 && psi_max_degrees <= 180.0;
        if !(lambda_ok && psi_ok) {
            return None;
        }
        Some(Spherical {
            frame,
            degrees: (lambda_max_degrees, psi_max_degrees),
            half_lambda_max: (0.5 * lambda_max_degrees).to_radians(),
            half_psi_max: (0.5 * psi_max_degrees).to_radians(),
        })
    }

    /// The camera's frame.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The horizontal and vertical fields of view `(λ_max, ψ_max)`, in degrees.
    pub fn fields_of_view(&self) -> (f64, f64) {
        self.degrees
    }

    /// The ray through the normalised view-plane point `(xn, yn)`.
    #[inline]
    pub fn ray_through_normalized(&self, xn: f64, yn: f64) -> Ray {
        let lambda = xn * self.half_lambda_max;
        let psi = yn * self.half_psi_max;
        let (sl, cl) = lambda.sin_cos();
        let (sp, cp) = psi.sin_cos();
        Ray::new(self.frame.eye, self.frame.to_world(cp * sl, sp, -cp * cl))
    }
}

impl Camera for Spherical {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, s: &CameraSample) -> Option<Ray> {
        let (x, y) = vp.point(s.col, s.row, s.offset[0], s.offset[1]);
        let xn = 2.0 * x / vp.window_width();
        let yn = 2.0 * y / vp.window_height();
        Some(self.ray_through_normalized(xn, yn))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn rays_cover_the_lambda_and_psi_ranges() {
        // Looking along −z with +y up: u = x, v = y, w = z.
        let frame = Frame::new(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), Vec3::Y).unwrap();
        let vp = ViewPlane {
            width: 36,
            height: 18,
            pixel_size: 2.0,
        };
        for (lmax, pmax) in [(360.0, 180.0), (120.0, 60.0), (200.0, 90.0)] {
            let cam = Spherical::new(frame, lmax, pmax).unwrap();
            let (mut lo_l, mut hi_l, mut lo_p, mut hi_p) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for row in 0..=18 {
                for col in 0..=36 {
                    // The pixel corners, so the window's edges are included.
                    let (c, sx) = if col == 36 { (35, 1.0) } else { (col, 0.0) };
                    let (r, sy) = if row == 18 { (17, 1.0) } else { (row, 0.0) };
                    let s = CameraSample {
                        col: c,
                        row: r,
                        offset: [sx, sy],
                        lens: [0.5; 2],
                    };
                    let d = cam.generate_ray(&vp, &s).unwrap().direction;
                    assert!((d.length() - 1.0).abs() < 1e-15);
                    let psi = d.y.clamp(-1.0, 1.0).asin().to_degrees();
                    // Azimuth from −z towards +x; undefined at the poles.
                    if psi.abs() < 89.999 {
                        let lambda = d.x.atan2(-d.z).to_degrees();
                        // λ_max = 360 makes ±180 the same direction.
                        let lambda = if lmax == 360.0 && col == 0 {
                            -lambda.abs()
                        } else {
                            lambda
                        };
                        let want = (f64::from(col) / 36.0 * 2.0 - 1.0) * lmax / 2.0;
                        assert!((lambda - want).abs() < 1e-9, "{lambda} {want}");
                        lo_l = lo_l.min(lambda);
                        hi_l = hi_l.max(lambda);
                    }
                    let want = (1.0 - f64::from(row) / 18.0 * 2.0) * pmax / 2.0;
                    assert!((psi - want).abs() < 1e-6, "{psi} {want}");
                    lo_p = lo_p.min(psi);
                    hi_p = hi_p.max(psi);
                }
            }
            assert!((lo_l + lmax / 2.0).abs() < 1e-9 && (hi_l - lmax / 2.0).abs() < 1e-9);
            assert!((lo_p + pmax / 2.0).abs() < 1e-6 && (hi_p - pmax / 2.0).abs() < 1e-6);
        }
    }

    #[test]
    fn the_centre_looks_along_the_axis() {
        let frame = Frame::new(Vec3::new(1.0, 1.0, 1.0), Vec3::ZERO, Vec3::Y).unwrap();
        let cam = Spherical::new(frame, 360.0, 180.0).unwrap();
        assert_eq!(cam.ray_through_normalized(0.0, 0.0).direction, -frame.w);
    }

    #[test]
    fn ranges_are_checked() {
        let frame = Frame::new(Vec3::Z, Vec3::ZERO, Vec3::Y).unwrap();
        assert!(Spherical::new(frame, 0.0, 90.0).is_none());
        assert!(Spherical::new(frame, 361.0, 90.0).is_none());
        assert!(Spherical::new(frame, 90.0, 180.5).is_none());
        assert!(Spherical::new(frame, 90.0, -1.0).is_none());
    }
}
