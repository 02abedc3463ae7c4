//! Linear RGB radiance.

use std::ops::{Add, AddAssign, Div, Mul, Sub};

/// A linear RGB triple: radiance, reflectance or a light's colour.
///
/// Colours are linear throughout raggio; the transfer curve (sRGB or gamma) is applied
/// only when an 8-bit image is written.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
}

impl Color {
    /// Black: no radiance.
    pub const BLACK: Color = Color::new(0.0, 0.0, 0.0);
    /// White: unit radiance in every channel.
    pub const WHITE: Color = Color::new(1.0, 1.0, 1.0);

    /// Builds a colour from its channels.
    #[inline]
    pub const fn new(r: f64, g: f64, b: f64) -> Color {
        Color { r, g, b }
    }

    /// A grey with all three channels equal to `v`.
    #[inline]
    pub const fn splat(v: f64) -> Color {
        Color { r: v, g: v, b: v }
    }

    /// The largest channel.
    #[inline]
    pub fn max_channel(self) -> f64 {
        self.r.max(self.g).max(self.b)
    }

    /// The mean of the three channels.
    #[inline]
    pub fn average(self) -> f64 {
        (self.r + self.g + self.b) / 3.0
    }

    /// Whether every channel is zero.
    #[inline]
    pub fn is_black(self) -> bool {
        self.r == 0.0 && self.g == 0.0 && self.b == 0.0
    }

    /// The channels as an array.
    #[inline]
    pub fn to_array(self) -> [f64; 3] {
        [self.r, self.g, self.b]
    }
}

impl From<[f64; 3]> for Color {
    #[inline]
    fn from(a: [f64; 3]) -> Color {
        Color::new(a[0], a[1], a[2])
    }
}

impl Add for Color {
    type Output = Color;
    #[inline]
    fn add(self, o: Color) -> Color {
        Color::new(self.r + o.r, self.g + o.g, self.b + o.b)
    }
}

impl AddAssign for Color {
    #[inline]
    fn add_assign(&mut self, o: Color) {
        *self = *self + o;
    }
}

impl Sub for Color {
    type Output = Color;
    #[inline]
    fn sub(self, o: Color) -> Color {
        Color::new(self.r - o.r, self.g - o.g, self.b - o.b)
    }
}

impl Mul for Color {
    type Output = Color;
    #[inline]
    fn mul(self, o: Color) -> Color {
        Color::new(self.r * o.r, self.g * o.g, self.b * o.b)
    }
}

impl Mul<f64> for Color {
    type Output = Color;
    #[inline]
    fn mul(self, s: f64) -> Color {
        Color::new(self.r * s, self.g * s, self.b * s)
    }
}

impl Div<f64> for Color {
    type Output = Color;
    #[inline]
    fn div(self, s: f64) -> Color {
        Color::new(self.r / s, self.g / s, self.b / s)
    }
}
