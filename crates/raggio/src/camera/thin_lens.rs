//! The thin-lens camera: depth of field (RTFGU ch. 10).

use super::{Camera, CameraSample, Pinhole, ViewPlane};
use crate::ray::Ray;
use crate::sampling::mapping::concentric_disk;

/// A lens of radius `lens_radius` at the eye, focused on the plane at distance
/// `focal_distance` in front of it. Points on that plane are sharp; elsewhere the
/// image blurs (RTFGU §10.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinLens {
    pinhole: Pinhole,
    lens_radius: f64,
    focal_distance: f64,
}

impl ThinLens {
    /// The camera seeing through `pinhole`'s view plane with a lens of radius
    /// `lens_radius ≥ 0` focused at `focal_distance > 0`; `None` for other values.
    pub fn new(pinhole: Pinhole, lens_radius: f64, focal_distance: f64) -> Option<ThinLens> {
        let radius_ok = lens_radius >= 0.0 && lens_radius.is_finite();
        let focal_ok = focal_distance > 0.0 && focal_distance.is_finite();
        if !(radius_ok && focal_ok) {
            return None;
        }
        Some(ThinLens {
            pinhole,
            lens_radius,
            focal_distance,
        })
    }

    /// The pinhole camera this lens replaces (its frame and view plane).
    pub fn pinhole(&self) -> &Pinhole {
        &self.pinhole
    }

    /// The same lens on another pinhole (a stereo eye moved sideways).
    pub fn with_pinhole(&self, pinhole: Pinhole) -> ThinLens {
        ThinLens { pinhole, ..*self }
    }

    /// The radius of the lens.
    pub fn lens_radius(&self) -> f64 {
        self.lens_radius
    }

    /// The distance of the plane in focus from the lens, along the axis.
    pub fn focal_distance(&self) -> f64 {
        self.focal_distance
    }

    /// The ray through view-plane point `(x, y)` (plane at distance `d`) from the lens
    /// point of `lens ∈ [0, 1)²`.
    ///
    /// The pixel point's image on the focal plane is `(x f/d, y f/d, −f)`; the ray from
    /// lens point `l = (lx, ly, 0)` goes there (RTFGU §10.3). Its direction is written
    /// scaled by `d/f`, `(x − lx d/f) u + (y − ly d/f) v − d w`, so that with `l = 0` it
    /// is the pinhole ray to the last bit.
    #[inline]
    pub fn ray_through(&self, x: f64, y: f64, d: f64, lens: [f64; 2]) -> Ray {
        let (dx, dy) = concentric_disk(lens);
        let (lx, ly) = (dx * self.lens_radius, dy * self.lens_radius);
        let k = d / self.focal_distance;
        let f = self.pinhole.frame();
        let origin = f.eye + f.to_world(lx, ly, 0.0);
        let (a, b) = (x - lx * k, y - ly * k);
        let dir = if a.is_finite() && b.is_finite() {
            f.to_world(a, b, -d)
        } else {
            // `k = d/f` overflowed (a focal distance of 1e-300): the same direction
            // scaled by `f/d`, `((x/d) f − lx, (y/d) f − ly, −f)`, which cannot.
            let fd = self.focal_distance;
            f.to_world((x / d) * fd - lx, (y / d) * fd - ly, -fd)
        }
        .normalize();
        Ray::new(origin, dir)
    }
}

impl Camera for ThinLens {
    #[inline]
    fn generate_ray(&self, vp: &ViewPlane, s: &CameraSample) -> Option<Ray> {
        let (x, y, d) = self.pinhole.projection().view_point(vp, s);
        Some(self.ray_through(x, y, d, s.lens))
    }

    fn uses_lens(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Frame, Projection};
    use super::*;
    use crate::math::Vec3;

    fn vp() -> ViewPlane {
        ViewPlane {
            width: 30,
            height: 20,
            pixel_size: 0.25,
        }
    }

    fn frame() -> Frame {
        Frame::new(Vec3::new(1.0, 2.0, 9.0), Vec3::new(0.0, -1.0, 0.0), Vec3::Y).unwrap()
    }

    #[test]
    fn extreme_focal_distances_give_unit_directions() {
        // Found by tests/random_scenes.rs: focal_distance = 1e-300 made d/f overflow
        // and every ray direction NaN.
        for (d, focal, radius) in [
            (1.0, 1e-300, 1.5),
            (1e30, 1e-300, 1e30),
            (1e-300, 1e30, 0.0),
        ] {
            let cam = ThinLens::new(
                Pinhole::new(frame(), Projection::Distance { d, zoom: 1.0 }),
                radius,
                focal,
            )
            .unwrap();
            for lens in [[0.5, 0.5], [0.1, 0.9], [0.0, 0.0]] {
                let r = cam.ray_through(0.25, -0.5, d, lens);
                assert!(
                    (r.direction.length() - 1.0).abs() < 1e-12,
                    "{d} {focal} {lens:?}: {r:?}"
                );
            }
        }
    }

    #[test]
    fn rays_of_one_pixel_meet_on_the_focal_plane() {
        let f = 7.5;
        for projection in [
            Projection::Distance { d: 4.0, zoom: 1.5 },
            Projection::fov(50.0).unwrap(),
        ] {
            let cam = ThinLens::new(Pinhole::new(frame(), projection), 0.8, f).unwrap();
            let axis = -frame().w;
            let s = |lens| CameraSample {
                col: 3,
                row: 17,
                offset: [0.3, 0.6],
                lens,
            };
            let mut meet = None;
            for lens in [[0.5, 0.5], [0.0, 0.0], [0.99, 0.2], [0.1, 0.9], [0.7, 0.4]] {
                let r = cam.generate_ray(&vp(), &s(lens)).unwrap();
                // Where the ray crosses the plane at distance f along the axis.
                let t = (f - (r.origin - frame().eye).dot(axis)) / r.direction.dot(axis);
                let p = r.at(t);
                let first = *meet.get_or_insert(p);
                assert!((p - first).length() < 1e-12, "{lens:?}: {p:?} vs {first:?}");
            }
            // And that point is where the pinhole ray through the pixel meets it.
            let pin = Pinhole::new(frame(), projection)
                .generate_ray(&vp(), &s([0.5; 2]))
                .unwrap();
            let t = f / pin.direction.dot(axis);
            assert!((pin.at(t) - meet.unwrap()).length() < 1e-12);
        }
    }

    #[test]
    fn lens_points_lie_on_the_lens_disk() {
        let cam = ThinLens::new(
            Pinhole::new(frame(), Projection::Distance { d: 2.0, zoom: 1.0 }),
            0.5,
            3.0,
        )
        .unwrap();
        for lens in [[0.0, 0.0], [0.999, 0.999], [0.5, 0.0], [0.25, 0.75]] {
            let s = CameraSample {
                col: 0,
                row: 0,
                offset: [0.5; 2],
                lens,
            };
            let o = cam.generate_ray(&vp(), &s).unwrap().origin - frame().eye;
            assert!(o.length() <= 0.5 + 1e-15);
            assert!(o.dot(frame().w).abs() < 1e-15);
        }
    }

    #[test]
    fn zero_radius_is_the_pinhole_exactly() {
        let pin = Pinhole::new(frame(), Projection::fov(70.0).unwrap());
        let lens = ThinLens::new(pin, 0.0, 3.0).unwrap();
        for (col, row, offset, l) in [
            (0, 0, [0.0, 0.0], [0.1, 0.2]),
            (29, 19, [0.99, 0.5], [0.9, 0.7]),
            (14, 3, [0.5, 0.5], [0.5, 0.5]),
        ] {
            let s = CameraSample {
                col,
                row,
                offset,
                lens: l,
            };
            assert_eq!(lens.generate_ray(&vp(), &s), pin.generate_ray(&vp(), &s));
        }
    }

    #[test]
    fn invalid_lenses_are_rejected() {
        let pin = Pinhole::new(frame(), Projection::fov(70.0).unwrap());
        assert!(ThinLens::new(pin, -1.0, 3.0).is_none());
        assert!(ThinLens::new(pin, 1.0, 0.0).is_none());
        assert!(ThinLens::new(pin, f64::INFINITY, 1.0).is_none());
    }
}
