//! The camera's orthonormal frame `(u, v, w)` at the eye (RTFGU §9.3).

use crate::math::{Point3, Vec3};

/// Where a camera stands and how it is turned: `w` points from `look_at` back towards
/// the eye, `u` to the right of the image and `v` up in it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The eye (centre of projection), `e`.
    pub eye: Point3,
    /// Right in the image.
    pub u: Vec3,
    /// Up in the image.
    pub v: Vec3,
    /// Backwards: the camera looks along `−w`.
    pub w: Vec3,
}

impl Frame {
    /// The frame at `eye` looking at `look_at` with `up` up in the image:
    /// `w = (e − l)/|e − l|`, `u = up × w` normalised, `v = w × u` (RTFGU §9.3).
    /// `None` when `eye == look_at`, `up` is parallel to the viewing direction, or
    /// anything is non-finite.
    pub fn new(eye: Point3, look_at: Point3, up: Vec3) -> Option<Frame> {
        if !eye.is_finite() {
            return None;
        }
        let w = (eye - look_at).try_normalize()?;
        let u = up.cross(w).try_normalize()?;
        let v = w.cross(u);
        Some(Frame { eye, u, v, w })
    }

    /// The same frame moved to `eye` (same orientation): the eyes of a stereo pair.
    pub fn moved_to(&self, eye: Point3) -> Frame {
        Frame { eye, ..*self }
    }

    /// The world direction with camera coordinates `(a, b, c)`: `a u + b v + c w`.
    #[inline]
    pub fn to_world(&self, a: f64, b: f64, c: f64) -> Vec3 {
        self.u * a + self.v * b + self.w * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_frame_is_the_world_axes() {
        let f = Frame::new(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y).unwrap();
        assert_eq!((f.u, f.v, f.w), (Vec3::X, Vec3::Y, Vec3::Z));
    }

    #[test]
    fn degenerate_frames_are_rejected() {
        assert_eq!(Frame::new(Vec3::Z, Vec3::Z, Vec3::Y), None);
        assert_eq!(Frame::new(Vec3::Z, Vec3::ZERO, Vec3::Z), None);
        assert_eq!(Frame::new(Vec3::Z, Vec3::ZERO, Vec3::ZERO), None);
        assert_eq!(Frame::new(Vec3::splat(f64::NAN), Vec3::ZERO, Vec3::Y), None);
    }
}
