//! From linear radiance to display values: exposure, tone mapping, out-of-gamut
//! handling, transfer curves and quantisation.

use crate::color::Color;

/// The tone-mapping operator of display outputs (PNG, JPEG), applied per channel to the
/// exposed radiance `x = L · 2^exposure` (`docs/scene-format.md`, `[image]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tonemap {
    /// `x` as it is; channels above 1 are then clamped or scaled ([`OutOfGamut`]). The
    /// default, and what raggio always did.
    Clamp,
    /// Reinhard et al. 2002, "Photographic Tone Reproduction for Digital Images", eq. 3
    /// (the simple global operator), per channel: `x / (1 + x)`.
    Reinhard,
    /// Krzysztof Narkowicz, "ACES Filmic Tone Mapping Curve" (blog post, 2016-01-06):
    /// the fit `x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)` of ACES's
    /// `ODT(RRT(x))` (Rec. 709 output without its 2.4 gamma), pre-exposed so that 1
    /// maps to about 0.8, per channel and clamped to `[0, 1]` (HLSL's `saturate`) as
    /// in the post.
    Aces,
}

impl Tonemap {
    /// The names the scene format uses, in the order of the variants.
    pub const NAMES: [&'static str; 3] = ["clamp", "reinhard", "aces"];

    /// The operator's scene-format name.
    pub fn name(self) -> &'static str {
        match self {
            Tonemap::Clamp => "clamp",
            Tonemap::Reinhard => "reinhard",
            Tonemap::Aces => "aces",
        }
    }

    /// The operator named `name` in the scene format.
    pub fn from_name(name: &str) -> Option<Tonemap> {
        match name {
            "clamp" => Some(Tonemap::Clamp),
            "reinhard" => Some(Tonemap::Reinhard),
            "aces" => Some(Tonemap::Aces),
            _ => None,
        }
    }

    /// Maps one exposed channel. NaN and negative values become 0 first (both curves
    /// would otherwise turn a large negative value bright); `Clamp` leaves the value
    /// as it is, so that the default path is exactly the old one.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        if self == Tonemap::Clamp {
            return x;
        }
        let x = if x > 0.0 { x } else { 0.0 };
        if x.is_infinite() {
            // The limits of the curves as x → ∞ (ACES's 2.51/2.43 is then clamped).
            return 1.0;
        }
        match self {
            Tonemap::Clamp => x,
            Tonemap::Reinhard => x / (1.0 + x),
            Tonemap::Aces => {
                let y = x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14);
                y.min(1.0)
            }
        }
    }
}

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

/// Quantises an encoded value in `[0, 1]` to 16 bits, rounding to nearest.
#[inline]
pub fn quantize16(v: f64) -> u16 {
    (v * 65535.0 + 0.5).clamp(0.0, 65535.0) as u16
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
    fn tone_curves() {
        // Clamp is the identity (the default path is bit-identical to the old one).
        for x in [-1.0, 0.0, 0.25, 1.0, 7.5] {
            assert_eq!(Tonemap::Clamp.apply(x).to_bits(), f64::to_bits(x));
        }
        assert_eq!(Tonemap::Reinhard.apply(1.0), 0.5);
        assert_eq!(Tonemap::Reinhard.apply(3.0), 0.75);
        assert_eq!(Tonemap::Reinhard.apply(-5.0), 0.0);
        assert_eq!(Tonemap::Reinhard.apply(f64::INFINITY), 1.0);
        assert_eq!(Tonemap::Reinhard.apply(f64::NAN), 0.0);
        // ACES at 1: 2.54 / 3.16.
        assert!((Tonemap::Aces.apply(1.0) - 2.54 / 3.16).abs() < 1e-15);
        assert_eq!(Tonemap::Aces.apply(0.0), 0.0);
        assert_eq!(Tonemap::Aces.apply(1e6), 1.0);
        assert_eq!(Tonemap::Aces.apply(-3.0), 0.0);
        for t in [Tonemap::Clamp, Tonemap::Reinhard, Tonemap::Aces] {
            assert_eq!(Tonemap::from_name(t.name()), Some(t));
        }
        assert_eq!(quantize16(1.0), 65535);
        assert_eq!(quantize16(0.5), 32768);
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
