//! Beer–Lambert attenuation inside a coloured medium (RTFGU §28.6).

use crate::color::Color;

/// The fraction of radiance left after a path of length `t` through a medium whose
/// filter colour is `cf` (the fraction left after unit length): `cf^t` per channel.
///
/// This is the Beer–Lambert law `exp(−σ t)` with `σ = −ln cf`, as the book states it
/// (eq. 28.7). A white filter (1) never attenuates, even over an infinite path; any
/// channel below 1 removes everything at infinity.
#[inline]
pub fn beer_lambert(cf: Color, t: f64) -> Color {
    Color::new(cf.r.powf(t), cf.g.powf(t), cf.b.powf(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attenuation_over_known_lengths() {
        let cf = Color::new(0.5, 1.0, 0.25);
        assert_eq!(beer_lambert(cf, 3.0), Color::new(0.125, 1.0, 1.0 / 64.0));
        assert_eq!(beer_lambert(cf, 0.0), Color::WHITE);
        assert_eq!(beer_lambert(cf, 0.5), Color::new(0.5f64.sqrt(), 1.0, 0.5));
        assert_eq!(beer_lambert(cf, f64::INFINITY), Color::new(0.0, 1.0, 0.0));
        // exp(−σ t) with σ = −ln cf, over an arbitrary length.
        let t = 2.7;
        let want = (-(-(0.5f64.ln())) * t).exp();
        assert!((beer_lambert(cf, t).r - want).abs() < 1e-15);
        // Two stretches attenuate as their sum.
        let (a, b) = (beer_lambert(cf, 1.3), beer_lambert(cf, 0.4));
        assert!((a.b * b.b - beer_lambert(cf, 1.7).b).abs() < 1e-15);
    }
}
