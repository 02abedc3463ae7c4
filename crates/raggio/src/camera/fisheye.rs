//! The fisheye camera: an equidistant (angle ∝ radius) projection (RTFGU §11.2).

use super::{Camera, CameraSample, Frame, ViewPlane};
use crate::ray::Ray;

/// A fisheye lens with the field of view `ψ_max` across the image circle: a view-plane
/// point at normalised radius `r ∈ [0, 1]` from the centre sees the direction at angle
/// `ψ = r ψ_max / 2` from the viewing axis. Points outside the circle see nothing.
///
/// The circle is inscribed in the window: `r = 2 |(x, y)| / min(width, height)` (in
/// world units). For a square image this is the book's normalisation; for other aspect
/// ratios it keeps the circle round instead of stretching it to an ellipse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fisheye {
    frame: Frame,
    psi_max_degrees: f64,
    half_psi_max: f64,
}

impl Fisheye {
    /// The fisheye at `frame` with field of view `psi_max_degrees ∈ (0, 360]`; `None`
    /// outside that range (360° sees all around, the rim looking backwards).
    pub fn new(frame: Frame, psi_max_degrees: f64) -> Option<Fisheye> {
        if !(psi_max_degrees > 0.0 && psi_max_degrees <= 360.0) {
            return None;
        }
        Some(Fisheye {
            frame,
            psi_max_degrees,
            half_psi_max: (0.5 * psi_max_degrees).to_radians(),
        })
    }

    /// The camera's frame.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The field of view `ψ_max` across the image circle, in degrees.
    pub fn psi_max(&self) -> f64 {
        self.psi_max_degrees
    }

    /// The ray through normalised view-plane point `(xn, yn)`, or `None` outside the
    /// unit circle.
    #[inline]
    pub fn ray_through_normalized(&self, xn: f64, yn: f64) -> Option<Ray> {
        let r2 = xn * xn + yn * yn;
        if r2 > 1.0 {
            return None;
        }
        let r = r2.sqrt();
        let psi = r * self.half_psi_max;
        // Direction sin ψ (cos α u + sin α v) − cos ψ w with cos α = xn/r, sin α = yn/r
        // (RTFGU §11.2); at the centre α is undefined and the ray is the axis.
        let dir = if r == 0.0 {
            -self.frame.w
        } else {
            let k = psi.sin() / r;
            self.frame.to_world(k * xn, k * yn, -psi.cos())
        };
        Some(Ray::new(self.frame.eye, dir))
    }
}

impl Camera for Fisheye {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, s: &CameraSample) -> Option<Ray> {
        let (x, y) = vp.point(s.col, s.row, s.offset[0], s.offset[1]);
        let scale = 2.0 / vp.window_width().min(vp.window_height());
        self.ray_through_normalized(x * scale, y * scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    fn frame() -> Frame {
        Frame::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(5.0, 1.0, 0.0), Vec3::Y).unwrap()
    }

    #[test]
    fn angle_from_the_axis_is_r_times_half_psi_max() {
        for psi_max in [10.0, 90.0, 180.0, 270.0, 360.0] {
            let cam = Fisheye::new(frame(), psi_max).unwrap();
            for (xn, yn) in [(0.0, 0.0), (0.3, 0.0), (0.0, -0.5), (0.6, 0.8), (-0.1, 0.2)] {
                let r = f64::hypot(xn, yn);
                let ray = cam.ray_through_normalized(xn, yn).unwrap();
                assert!((ray.direction.length() - 1.0).abs() < 1e-15);
                let cos = ray.direction.dot(Vec3::X).clamp(-1.0, 1.0);
                let angle = cos.acos().to_degrees();
                assert!((angle - r * psi_max / 2.0).abs() < 1e-6, "{psi_max} {r}");
                // And it lies in the half-plane of the image point's direction α.
                if r > 0.0 {
                    let side =
                        ray.direction.dot(frame().u) * yn - ray.direction.dot(frame().v) * xn;
                    assert!(side.abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn points_outside_the_circle_see_the_background() {
        let vp = ViewPlane {
            width: 40,
            height: 20,
            pixel_size: 1.0,
        };
        let cam = Fisheye::new(frame(), 180.0).unwrap();
        let s = |col, row| CameraSample {
            col,
            row,
            offset: [0.5; 2],
            lens: [0.5; 2],
        };
        // The circle has radius 10 (half the height): column 5 is at x = −14.5.
        assert_eq!(cam.generate_ray(&vp, &s(5, 10)), None);
        assert_eq!(cam.generate_ray(&vp, &s(0, 0)), None);
        assert!(cam.generate_ray(&vp, &s(20, 10)).is_some());
        // Every pixel: background exactly when the centre lies outside the circle.
        for row in 0..20 {
            for col in 0..40 {
                let (x, y) = vp.point(col, row, 0.5, 0.5);
                let inside = x * x + y * y <= 100.0;
                assert_eq!(cam.generate_ray(&vp, &s(col, row)).is_some(), inside);
            }
        }
    }

    #[test]
    fn psi_max_outside_its_range_is_rejected() {
        for bad in [0.0, -5.0, 360.5, f64::NAN] {
            assert!(Fisheye::new(frame(), bad).is_none());
        }
    }
}
