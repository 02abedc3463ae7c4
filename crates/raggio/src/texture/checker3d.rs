//! The 3D checker: space filled with cubes of alternating colour (RTFGU §31.2).

use super::space::TextureSpace;
use crate::color::Color;
use crate::hit::SurfacePoint;
use crate::math::Point3;

/// How far past a cell boundary (in cells) a point may lie and still count as being in
/// the cell above it. Surfaces that lie exactly on a boundary (the plane `y = 0` with a
/// checker of any size) have hit points a few ulps either side of it; without the
/// offset they would flicker between the two cells (RTFGU §31.2 notes the same acne).
/// With it, a point on a boundary deterministically takes the cell with the larger
/// index, and every boundary moves by 1e-6 of a cell, which no image can show.
pub const BOUNDARY_OFFSET: f64 = 1e-6;

/// The integer cell index `⌊x + offset⌋` of a texture-space coordinate.
#[inline]
pub(crate) fn cell(x: f64) -> i64 {
    // `as` saturates (and maps NaN to 0), so huge or invalid coordinates cannot panic.
    (x + BOUNDARY_OFFSET).floor() as i64
}

/// Cubes of side `size` (texture-space units), `color1` in the cube containing the
/// origin's positive corner `[0, size)³` and every cube an even number of steps from it,
/// `color2` in the others.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker3d {
    /// The side of a cube, `> 0`.
    pub size: f64,
    /// The colour of cells whose index sum `i + j + k` is even.
    pub color1: Color,
    /// The colour of cells whose index sum is odd.
    pub color2: Color,
    /// Where the pattern sits on the object.
    pub space: TextureSpace,
}

impl Checker3d {
    /// The colour at texture-space point `p`.
    #[inline]
    pub fn at(&self, p: Point3) -> Color {
        let s = cell(p.x / self.size)
            .wrapping_add(cell(p.y / self.size))
            .wrapping_add(cell(p.z / self.size));
        if s.rem_euclid(2) == 0 {
            self.color1
        } else {
            self.color2
        }
    }

    /// The colour at a surface point.
    #[inline]
    pub fn eval(&self, surface: &SurfacePoint) -> Color {
        self.at(self.space.point(surface))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    fn checker(size: f64) -> Checker3d {
        Checker3d {
            size,
            color1: Color::WHITE,
            color2: Color::BLACK,
            space: TextureSpace::default(),
        }
    }

    #[test]
    fn parity_at_cell_centres() {
        let c = checker(2.0);
        for i in -3i64..3 {
            for j in -3i64..3 {
                for k in -3i64..3 {
                    let p = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * 2.0;
                    let even = (i + j + k).rem_euclid(2) == 0;
                    assert_eq!(
                        c.at(p),
                        if even { Color::WHITE } else { Color::BLACK },
                        "{p:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn negative_coordinates_are_not_mirrored() {
        // A naive `(x as i64)` truncates towards zero and makes the cells at −0.5 and
        // +0.5 the same colour; floor gives −1 and 0.
        let c = checker(1.0);
        assert_ne!(
            c.at(Vec3::new(-0.5, 0.5, 0.5)),
            c.at(Vec3::new(0.5, 0.5, 0.5))
        );
        assert_eq!(
            c.at(Vec3::new(-1.5, 0.5, 0.5)),
            c.at(Vec3::new(0.5, 0.5, 0.5))
        );
    }

    #[test]
    fn exact_boundaries_take_the_upper_cell() {
        let c = checker(1.0);
        let upper = c.at(Vec3::new(0.5, 0.5, 0.5));
        // On the plane y = 0, and a few ulps either side of it: always the upper cell.
        for y in [0.0, -0.0, 1e-15, -1e-15, -1e-9] {
            assert_eq!(c.at(Vec3::new(0.5, y, 0.5)), upper, "y = {y}");
        }
        // Clearly below it: the lower cell.
        assert_ne!(c.at(Vec3::new(0.5, -1e-3, 0.5)), upper);
        assert_eq!(cell(f64::NAN), 0);
        assert_eq!(cell(1e300), i64::MAX);
    }
}
