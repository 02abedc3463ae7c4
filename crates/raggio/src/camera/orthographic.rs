//! The orthographic camera: parallel rays from the view plane (seed §4; RTFGU ch. 3).

use super::{Camera, CameraSample, Frame, ViewPlane};
use crate::math::lanes::Lanes;
use crate::math::{Point3, Vec3};
use crate::ray::{Ray, RayLanes};

/// Parallel projection. The view plane lies through `eye`, perpendicular to the viewing
/// direction `look_at − eye`; every ray leaves it along that direction.
///
/// The defaults `eye = (0, 0, 100)`, `look_at = 0`, `up = +y` give the seed's set-up:
/// rays from `(x, y, 100)` with direction `(0, 0, −1)`, exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orthographic {
    eye: Point3,
    u: Vec3,
    v: Vec3,
    direction: Vec3,
}

impl Orthographic {
    /// The camera at `eye` looking at `look_at` with `up` pointing up in the image.
    /// Returns `None` when the frame is degenerate: `eye == look_at`, or `up` parallel
    /// to the viewing direction, or anything non-finite.
    pub fn new(eye: Point3, look_at: Point3, up: Vec3) -> Option<Orthographic> {
        // The orthonormal basis of RTFGU §9.3: w points back towards the viewer.
        let w = (eye - look_at).try_normalize()?;
        let u = up.cross(w).try_normalize()?;
        let v = w.cross(u);
        Some(Orthographic {
            eye,
            u,
            v,
            direction: -w,
        })
    }

    /// The direction every ray travels in.
    pub fn direction(&self) -> Vec3 {
        self.direction
    }

    /// The centre of the view window, where the central ray starts.
    pub fn eye(&self) -> Point3 {
        self.eye
    }

    /// The camera's frame: the view plane's centre `eye`, `u` right and `v` up in the
    /// image, `w` opposite to the rays.
    pub fn frame(&self) -> Frame {
        Frame {
            eye: self.eye,
            u: self.u,
            v: self.v,
            w: -self.direction,
        }
    }
}

impl Orthographic {
    /// The ray through the view-plane point `(x, y)` (world units from the window's
    /// centre, +x right, +y up): it starts there and travels along the view direction.
    #[inline]
    pub fn ray_through(&self, x: f64, y: f64) -> Ray {
        Ray::new(self.eye + self.u * x + self.v * y, self.direction)
    }
}

impl Camera for Orthographic {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, s: &CameraSample) -> Option<Ray> {
        let (x, y) = vp.point(s.col, s.row, s.offset[0], s.offset[1]);
        Some(self.ray_through(x, y))
    }

    /// `ViewPlane::point` and [`Orthographic::ray_through`] in lanes, operation for
    /// operation: a fraction of the instructions of one call per ray.
    #[inline(always)]
    fn generate_lanes<V: Lanes>(
        &self,
        vp: &ViewPlane,
        col: u32,
        row: u32,
        offsets: &[[f64; 2]],
    ) -> Option<RayLanes<V>> {
        let splat = V::splat;
        let s = vp.pixel_size;
        let c = f64::from(col) - 0.5 * f64::from(vp.width);
        let r = f64::from(vp.height - 1 - row) - 0.5 * f64::from(vp.height);
        let sx = V::from_fn(|k| offsets[k][0]);
        let sy = V::from_fn(|k| offsets[k][1]);
        let x = splat(s) * (splat(c) + sx);
        let y = splat(s) * (splat(r) + (splat(1.0) - sy));
        // eye + u x + v y, coordinate by coordinate.
        // Not a closure: see the note in `math/lanes.rs`.
        #[inline(always)]
        fn along<V: Lanes>(e: f64, u: f64, v: f64, x: V, y: V) -> V {
            V::splat(e) + V::splat(u) * x + V::splat(v) * y
        }
        let (e, u, v, d) = (self.eye, self.u, self.v, self.direction);
        Some(RayLanes {
            origin: [
                along(e.x, u.x, v.x, x, y),
                along(e.y, u.y, v.y, x, y),
                along(e.z, u.z, v.z, x, y),
            ],
            direction: [splat(d.x), splat(d.y), splat(d.z)],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_reproduce_the_seed_exactly() {
        let cam = Orthographic::new(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y).unwrap();
        let r = cam.ray_through(-99.5, 37.5);
        assert_eq!(r.origin, Vec3::new(-99.5, 37.5, 100.0));
        assert_eq!(r.direction, Vec3::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn four_rays_at_once_are_the_rays_one_by_one() {
        let vp = ViewPlane {
            width: 37,
            height: 21,
            pixel_size: 0.37,
        };
        let offsets = [[0.0, 0.0], [0.999, 0.25], [0.5, 0.5], [0.123, 0.987]];
        for cam in [
            Orthographic::new(Vec3::new(0.0, 0.0, 100.0), Vec3::ZERO, Vec3::Y).unwrap(),
            Orthographic::new(
                Vec3::new(3.0, -7.0, 2.5),
                Vec3::new(0.1, 0.2, -0.3),
                Vec3::Y,
            )
            .unwrap(),
        ] {
            for (col, row) in [(0, 0), (36, 20), (17, 3)] {
                let four: RayLanes<wide::f64x4> =
                    cam.generate_lanes(&vp, col, row, &offsets).unwrap();
                let one: RayLanes<f64> = cam.generate_lanes(&vp, col, row, &offsets).unwrap();
                assert_eq!(Some(one.get(0)), Some(four.get(0)));
                for (k, &offset) in offsets.iter().enumerate() {
                    let s = CameraSample {
                        col,
                        row,
                        offset,
                        lens: [0.5; 2],
                    };
                    assert_eq!(Some(four.get(k)), cam.generate_ray(&vp, &s));
                }
            }
        }
    }

    #[test]
    fn degenerate_frames_are_rejected() {
        assert_eq!(Orthographic::new(Vec3::Z, Vec3::Z, Vec3::Y), None);
        assert_eq!(Orthographic::new(Vec3::Z, Vec3::ZERO, Vec3::Z), None);
        assert_eq!(Orthographic::new(Vec3::Z, Vec3::ZERO, Vec3::ZERO), None);
    }

    #[test]
    fn looking_down_the_x_axis() {
        let cam = Orthographic::new(Vec3::new(10.0, 0.0, 0.0), Vec3::ZERO, Vec3::Y).unwrap();
        let r = cam.ray_through(1.0, 2.0);
        assert_eq!(r.direction, Vec3::new(-1.0, 0.0, 0.0));
        // +x of the image is to the viewer's right: here world −z.
        assert_eq!(r.origin, Vec3::new(10.0, 2.0, -1.0));
    }
}
