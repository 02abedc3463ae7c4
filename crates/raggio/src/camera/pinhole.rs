//! The pinhole camera: perspective viewing from a point (RTFGU ch. 9).

use super::{Camera, CameraSample, Frame, ViewPlane};
use crate::ray::Ray;

/// How far the view plane is from the eye: given directly, or by a field of view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// The view plane at distance `d` in front of the eye, magnified by `zoom`
    /// (RTFGU §9.6: zooming divides the pixel size by `zoom`).
    Distance {
        /// The view-plane distance `d > 0`.
        d: f64,
        /// The zoom factor `> 0`.
        zoom: f64,
    },
    /// The view plane at the distance where the window's **width** subtends the
    /// horizontal field of view `fov`: `d = (width · s / 2) / tan(fov / 2)`.
    Fov {
        /// The horizontal field of view in degrees, as given.
        degrees: f64,
        /// `tan(fov / 2)`, precomputed.
        tan_half: f64,
    },
}

impl Projection {
    /// A projection by field of view `fov_degrees ∈ (0, 180)`; `None` outside it.
    pub fn fov(fov_degrees: f64) -> Option<Projection> {
        if !(fov_degrees > 0.0 && fov_degrees < 180.0) {
            return None;
        }
        Some(Projection::Fov {
            degrees: fov_degrees,
            tan_half: (0.5 * fov_degrees).to_radians().tan(),
        })
    }

    /// The view-plane point `(x, y)` of sample `s` (after zoom) and the view-plane
    /// distance `d`, for view plane `vp`. With a field of view `d` follows the window,
    /// so `--width` overrides keep the field of view.
    #[inline]
    pub fn view_point(&self, vp: &ViewPlane, s: &CameraSample) -> (f64, f64, f64) {
        let (x, y) = vp.point(s.col, s.row, s.offset[0], s.offset[1]);
        match *self {
            Projection::Distance { d, zoom } => {
                let (xz, yz) = (x / zoom, y / zoom);
                if xz.is_finite() && yz.is_finite() {
                    (xz, yz, d)
                } else {
                    // A zoom of 5e-324 overflows `x/zoom`: the same point scaled by
                    // `zoom` (every direction of the pinhole and the lens is homogeneous
                    // in `(x, y, d)`).
                    (x, y, d * zoom)
                }
            }
            Projection::Fov { tan_half, .. } => (x, y, 0.5 * vp.window_width() / tan_half),
        }
    }
}

/// Perspective projection through a pinhole at the eye: the ray through view-plane
/// point `(x, y)` has direction `x u + y v − d w`, normalised (RTFGU §9.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pinhole {
    frame: Frame,
    projection: Projection,
}

impl Pinhole {
    /// The pinhole camera with frame `frame` and view-plane distance `projection`.
    pub fn new(frame: Frame, projection: Projection) -> Pinhole {
        Pinhole { frame, projection }
    }

    /// The camera's frame.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// How the view-plane distance is set.
    pub fn projection(&self) -> &Projection {
        &self.projection
    }

    /// The ray through the view-plane point `(x, y)` of a view plane at distance `d`.
    #[inline]
    pub fn ray_through(&self, x: f64, y: f64, d: f64) -> Ray {
        let dir = self.frame.to_world(x, y, -d).normalize();
        Ray::new(self.frame.eye, dir)
    }
}

impl Camera for Pinhole {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, s: &CameraSample) -> Option<Ray> {
        let (x, y, d) = self.projection.view_point(vp, s);
        Some(self.ray_through(x, y, d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    fn vp() -> ViewPlane {
        ViewPlane {
            width: 40,
            height: 30,
            pixel_size: 0.5,
        }
    }

    fn sample(col: u32, row: u32, offset: [f64; 2]) -> CameraSample {
        CameraSample {
            col,
            row,
            offset,
            lens: [0.5; 2],
        }
    }

    #[test]
    fn a_tiny_zoom_gives_the_direction_of_the_scaled_point() {
        // x/zoom overflowed for zoom = 5e-324 (found by tests/random_scenes.rs): the
        // direction is that of (x, y, d·zoom), nearly along the window's point.
        let frame = Frame::new(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y).unwrap();
        let cam = Pinhole::new(
            frame,
            Projection::Distance {
                d: 1.0,
                zoom: 5e-324,
            },
        );
        let r = cam.generate_ray(&vp(), &sample(3, 4, [0.5, 0.5])).unwrap();
        let (x, y) = vp().point(3, 4, 0.5, 0.5);
        let want = Vec3::new(x, y, 0.0).normalize();
        assert!((r.direction - want).length() < 1e-12, "{r:?} vs {want:?}");
    }

    #[test]
    fn the_centre_ray_points_at_look_at() {
        let eye = Vec3::new(3.0, -2.0, 7.0);
        let look_at = Vec3::new(-1.0, 4.0, 0.5);
        let frame = Frame::new(eye, look_at, Vec3::Y).unwrap();
        let want = (look_at - eye).normalize();
        for p in [
            Projection::Distance { d: 20.0, zoom: 1.0 },
            Projection::Distance { d: 3.0, zoom: 2.5 },
            Projection::fov(60.0).unwrap(),
        ] {
            let cam = Pinhole::new(frame, p);
            // The window's centre is the corner shared by pixels (19, 14) … (20, 15).
            let r = cam
                .generate_ray(&vp(), &sample(20, 15, [0.0, 0.0]))
                .unwrap();
            assert_eq!(r.origin, eye);
            assert!((r.direction - want).length() < 1e-15, "{p:?}");
        }
    }

    #[test]
    fn edge_of_window_makes_half_the_fov_with_the_axis() {
        let frame = Frame::new(Vec3::new(0.0, 1.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
        for fov in [1.0, 30.0, 90.0, 120.0, 179.0] {
            let cam = Pinhole::new(frame, Projection::fov(fov).unwrap());
            let axis = -frame.w;
            // Right edge at mid-height: column 40 offset 0 is x = width/2, y = 0 at row 15.
            let vp = vp();
            let s = CameraSample {
                col: 39,
                row: 15,
                offset: [1.0, 0.0],
                lens: [0.5; 2],
            };
            let r = cam.generate_ray(&vp, &s).unwrap();
            let angle = r.direction.dot(axis).clamp(-1.0, 1.0).acos().to_degrees();
            assert!((angle - fov / 2.0).abs() < 1e-9, "{fov}: {angle}");
            // The distance is the one the relation d = (W/2)/tan(fov/2) gives.
            let (_, _, d) = cam.projection().view_point(&vp, &s);
            assert!((d - 10.0 / (fov / 2.0).to_radians().tan()).abs() < 1e-9 * d);
        }
    }

    #[test]
    fn zoom_divides_the_window() {
        let frame = Frame::new(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y).unwrap();
        let one = Pinhole::new(frame, Projection::Distance { d: 8.0, zoom: 1.0 });
        let two = Pinhole::new(frame, Projection::Distance { d: 8.0, zoom: 2.0 });
        // Pixel corner (0, 0) at zoom 2 sees what (10, 7.5) window units sees at zoom 1,
        // i.e. half-way to the centre.
        let a = two.generate_ray(&vp(), &sample(0, 0, [0.0, 0.0])).unwrap();
        let b = one.ray_through(-5.0, 3.75, 8.0);
        assert_eq!(a, b);
    }

    #[test]
    fn fov_outside_its_range_is_rejected() {
        for bad in [0.0, -10.0, 180.0, 200.0, f64::NAN] {
            assert_eq!(Projection::fov(bad), None);
        }
    }
}
