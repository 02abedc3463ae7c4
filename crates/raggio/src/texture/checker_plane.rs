//! The planar checker: squares in the xz plane of texture space, with optional grout
//! lines along their edges (RTFGU §31.2's plane checker).

use super::checker3d::cell;
use super::space::TextureSpace;
use crate::color::Color;
use crate::hit::SurfacePoint;
use crate::math::Point3;

/// Squares of side `size` in the xz plane (the `y` coordinate is ignored, so the pattern
/// extends through space in prisms), alternating `color1` (even `i + k`) and `color2`,
/// with lines of width `line_width` in `line_color` centred on the square edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckerPlane {
    /// The side of a square, `> 0`.
    pub size: f64,
    /// The colour of squares whose index sum `i + k` is even.
    pub color1: Color,
    /// The colour of squares whose index sum is odd.
    pub color2: Color,
    /// The full width of the lines, `≥ 0` (0: no lines).
    pub line_width: f64,
    /// The colour of the lines.
    pub line_color: Color,
    /// Where the pattern sits on the object.
    pub space: TextureSpace,
}

impl CheckerPlane {
    /// The colour at texture-space point `p`.
    #[inline]
    pub fn at(&self, p: Point3) -> Color {
        let (x, z) = (p.x / self.size, p.z / self.size);
        let (i, k) = (cell(x), cell(z));
        if self.line_width > 0.0 {
            // Distance to the nearest edge, in texture units: a point is on a line when it
            // lies within half the line width of an edge in x or in z.
            let half = 0.5 * self.line_width / self.size;
            let near = |t: f64, c: i64| {
                let f = t - c as f64;
                f.min(1.0 - f) < half
            };
            if near(x, i) || near(z, k) {
                return self.line_color;
            }
        }
        if i.wrapping_add(k).rem_euclid(2) == 0 {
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

    const RED: Color = Color::new(1.0, 0.0, 0.0);

    fn plane(line_width: f64) -> CheckerPlane {
        CheckerPlane {
            size: 2.0,
            color1: Color::WHITE,
            color2: Color::BLACK,
            line_width,
            line_color: RED,
            space: TextureSpace::default(),
        }
    }

    #[test]
    fn squares_alternate_in_x_and_z_and_ignore_y() {
        let c = plane(0.0);
        assert_eq!(c.at(Vec3::new(1.0, 0.0, 1.0)), Color::WHITE);
        assert_eq!(c.at(Vec3::new(3.0, 0.0, 1.0)), Color::BLACK);
        assert_eq!(c.at(Vec3::new(1.0, 0.0, -1.0)), Color::BLACK);
        assert_eq!(c.at(Vec3::new(-1.0, 0.0, -1.0)), Color::WHITE);
        assert_eq!(c.at(Vec3::new(1.0, 123.4, 1.0)), Color::WHITE);
        assert_eq!(c.at(Vec3::new(1.0, -5.0, 1.0)), Color::WHITE);
    }

    #[test]
    fn lines_are_centred_on_the_edges_with_the_given_width() {
        // Width 0.2 over squares of side 2: a point is on a line within 0.1 of an edge.
        let c = plane(0.2);
        assert_eq!(c.at(Vec3::new(1.0, 0.0, 1.0)), Color::WHITE);
        for x in [2.0, 2.09, 1.91, 0.05, -0.05, -1.95] {
            assert_eq!(c.at(Vec3::new(x, 0.0, 1.0)), RED, "x = {x}");
            assert_eq!(c.at(Vec3::new(1.0, 0.0, x)), RED, "z = {x}");
        }
        for x in [2.11, 1.89, 0.15, -0.15] {
            assert_ne!(c.at(Vec3::new(x, 0.0, 1.0)), RED, "x = {x}");
        }
        // No lines when the width is zero, even exactly on an edge.
        assert_ne!(plane(0.0).at(Vec3::new(2.0, 0.0, 1.0)), RED);
    }
}
