//! The view plane: a window of `width × height` square pixels (seed §4; RTFGU ch. 2).

/// The window through which the scene is seen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewPlane {
    /// Pixels per row, `hres`.
    pub width: u32,
    /// Rows, `vres`.
    pub height: u32,
    /// The side of one pixel in world units, `s`.
    pub pixel_size: f64,
}

impl ViewPlane {
    /// The view-plane point of a sample at offset `(sx, sy) ∈ [0, 1)²` inside the pixel
    /// in column `col` and image row `row` (row 0 at the **top** of the image, `sy`
    /// growing downwards, as images are stored).
    ///
    /// The seed's formula `x = s (c − hres/2 + 0.5)`, `y = s (r − vres/2 + 0.5)` counts
    /// rows `r` from the bottom; here `r = vres − 1 − row` and the 0.5 becomes the offset
    /// inside the pixel, so that `(0.5, 0.5)` is the seed's pixel centre to the last bit.
    #[inline]
    pub fn point(&self, col: u32, row: u32, sx: f64, sy: f64) -> (f64, f64) {
        let s = self.pixel_size;
        let c = f64::from(col);
        let r = f64::from(self.height - 1 - row);
        let x = s * (c - 0.5 * f64::from(self.width) + sx);
        let y = s * (r - 0.5 * f64::from(self.height) + (1.0 - sy));
        (x, y)
    }

    /// The window's width in world units, `hres · s`.
    pub fn window_width(&self) -> f64 {
        f64::from(self.width) * self.pixel_size
    }

    /// The window's height in world units, `vres · s`.
    pub fn window_height(&self) -> f64 {
        f64::from(self.height) * self.pixel_size
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centres_follow_the_seed_formula_bottom_row_first() {
        let vp = ViewPlane {
            width: 200,
            height: 200,
            pixel_size: 1.0,
        };
        // Image row 0 is the seed's row vres − 1: the top of the window.
        assert_eq!(vp.point(0, 0, 0.5, 0.5), (-99.5, 99.5));
        assert_eq!(vp.point(199, 199, 0.5, 0.5), (99.5, -99.5));
        let vp = ViewPlane {
            width: 6,
            height: 4,
            pixel_size: 50.0,
        };
        for col in 0..6 {
            for row in 0..4 {
                let r = 3 - row;
                let want = (
                    50.0 * (f64::from(col) - 3.0 + 0.5),
                    50.0 * (f64::from(r) - 2.0 + 0.5),
                );
                assert_eq!(vp.point(col, row, 0.5, 0.5), want);
            }
        }
    }

    #[test]
    fn samples_cover_the_pixel() {
        let vp = ViewPlane {
            width: 2,
            height: 2,
            pixel_size: 1.0,
        };
        assert_eq!(vp.point(0, 0, 0.0, 0.0), (-1.0, 1.0));
        assert_eq!(vp.point(1, 1, 1.0, 1.0), (1.0, -1.0));
    }
}
