//! From linear radiance to 8-bit values: out-of-gamut handling and transfer curves.

use crate::color::Color;

/// The transfer curve applied before quantising to 8 bits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transfer {
    /// The sRGB curve (IEC 61966-2-1), what every image viewer expects. The default.
    Srgb,
    /// A pure power law `v^(1/γ)`; `Gamma(1.0)` writes linear values, as the book does.
    Gamma(f64),
}

/// What to do with colours whose channels exceed 1 (RTFGU §14.9).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutOfGamut {
    /// Clamp each channel to 1 on its own. The default.
    Clamp,
    /// Divide the colour by its largest channel, keeping its hue (the book's
    /// `max_to_one`).
    Scale,
}

impl Transfer {
    /// Encodes one linear value in `[0, 1]`.
    #[inline]
    pub fn encode(self, v: f64) -> f64 {
        match self {
            Transfer::Srgb => {
                if v <= 0.003_130_8 {
                    12.92 * v
                } else {
                    1.055 * v.powf(1.0 / 2.4) - 0.055
                }
            }
            Transfer::Gamma(g) => {
                if g == 1.0 {
                    v
                } else {
                    v.powf(1.0 / g)
                }
            }
        }
    }
}

/// Maps a linear colour into `[0, 1]³`: NaN and negative channels become 0, channels above
/// 1 are clamped or scaled as `mode` says.
#[inline]
pub fn to_gamut(c: Color, mode: OutOfGamut) -> Color {
    let fix = |v: f64| if v > 0.0 { v } else { 0.0 };
    let c = Color::new(fix(c.r), fix(c.g), fix(c.b));
    match mode {
        OutOfGamut::Clamp => Color::new(c.r.min(1.0), c.g.min(1.0), c.b.min(1.0)),
        OutOfGamut::Scale => {
            let m = c.max_channel();
            if m > 1.0 {
                if m.is_finite() {
                    c / m
                } else {
                    // An infinite channel dominates: it becomes 1, the finite ones 0.
                    let one = |v: f64| if v.is_infinite() { 1.0 } else { 0.0 };
                    Color::new(one(c.r), one(c.g), one(c.b))
                }
            } else {
                c
            }
        }
    }
}

/// Quantises an encoded value in `[0, 1]` to 8 bits, rounding to nearest.
#[inline]
pub fn quantize(v: f64) -> u8 {
    (v * 255.0 + 0.5).clamp(0.0, 255.0) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_curve_endpoints_and_knee() {
        assert_eq!(Transfer::Srgb.encode(0.0), 0.0);
        assert!((Transfer::Srgb.encode(1.0) - 1.0).abs() < 1e-15);
        // The two pieces meet at the knee.
        let k = 0.003_130_8;
        assert!((12.92 * k - (1.055 * f64::powf(k, 1.0 / 2.4) - 0.055)).abs() < 1e-7);
        // Mid grey 0.5 → 0.7354 (188 in 8 bits).
        assert_eq!(quantize(Transfer::Srgb.encode(0.5)), 188);
        assert_eq!(quantize(Transfer::Gamma(1.0).encode(0.3)), 77);
        assert_eq!(quantize(Transfer::Gamma(2.2).encode(0.5)), 186);
    }

    #[test]
    fn gamut_modes() {
        let c = Color::new(2.0, 1.0, -1.0);
        assert_eq!(to_gamut(c, OutOfGamut::Clamp), Color::new(1.0, 1.0, 0.0));
        assert_eq!(to_gamut(c, OutOfGamut::Scale), Color::new(1.0, 0.5, 0.0));
        let nan = Color::new(f64::NAN, 0.5, f64::INFINITY);
        assert_eq!(to_gamut(nan, OutOfGamut::Clamp), Color::new(0.0, 0.5, 1.0));
        assert_eq!(to_gamut(nan, OutOfGamut::Scale), Color::new(0.0, 0.0, 1.0));
    }
}
