//! Axis-aligned bounding boxes.

use super::{Point3, Vec3};

/// An axis-aligned box `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The corner with the smallest coordinates.
    pub min: Point3,
    /// The corner with the largest coordinates.
    pub max: Point3,
}

impl Aabb {
    /// The box with corners `min` and `max`.
    pub fn new(min: Point3, max: Point3) -> Aabb {
        Aabb { min, max }
    }

    /// The smallest box containing both.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: Vec3::new(
                self.min.x.min(o.min.x),
                self.min.y.min(o.min.y),
                self.min.z.min(o.min.z),
            ),
            max: Vec3::new(
                self.max.x.max(o.max.x),
                self.max.y.max(o.max.y),
                self.max.z.max(o.max.z),
            ),
        }
    }

    /// The smallest box containing the box and `p`.
    pub fn include(&self, p: Point3) -> Aabb {
        self.union(&Aabb { min: p, max: p })
    }

    /// Whether `p` lies inside or on the box.
    pub fn contains(&self, p: Point3) -> bool {
        (self.min.x..=self.max.x).contains(&p.x)
            && (self.min.y..=self.max.y).contains(&p.y)
            && (self.min.z..=self.max.z).contains(&p.z)
    }

    /// The centre.
    pub fn center(&self) -> Point3 {
        (self.min + self.max) * 0.5
    }

    /// The extent along each axis.
    pub fn diagonal(&self) -> Vec3 {
        self.max - self.min
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_and_contains() {
        let a = Aabb::new(Vec3::ZERO, Vec3::splat(1.0));
        let b = Aabb::new(Vec3::splat(-1.0), Vec3::new(0.5, 0.5, 2.0));
        let u = a.union(&b);
        assert_eq!(u, Aabb::new(Vec3::splat(-1.0), Vec3::new(1.0, 1.0, 2.0)));
        assert!(u.contains(Vec3::new(0.9, -0.9, 1.9)));
        assert!(!a.contains(Vec3::new(1.1, 0.0, 0.0)));
        assert_eq!(a.center(), Vec3::splat(0.5));
    }
}
