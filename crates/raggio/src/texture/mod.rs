//! Textures: colours that vary over a surface (RTFGU ch. 29–31).
//!
//! Solid textures (checkers, noise, marble, wood) and the image mappings other than `uv`
//! are evaluated at [`SurfacePoint::local`], the object-space hit point, moved into the
//! texture's own frame by a [`TextureSpace`], so they move with instanced objects.

mod checker3d;
mod checker_plane;
mod fractal;
mod image;
mod image_texture;
pub mod mapping;
mod marble;
mod noise;
mod noise_texture;
mod space;
mod wood;

pub use checker3d::{Checker3d, BOUNDARY_OFFSET};
pub use checker_plane::CheckerPlane;
pub use fractal::Fractal;
pub use image::{ImageError, ImageMap};
pub use image_texture::ImageTexture;
pub use mapping::Mapping;
pub use marble::Marble;
pub use noise::LatticeNoise;
pub use noise_texture::{NoisePattern, NoiseTexture};
pub use space::TextureSpace;
pub use wood::Wood;

use crate::color::Color;
use crate::hit::SurfacePoint;

/// A colour as a function of the surface point.
pub trait Evaluate: Send + Sync {
    /// The colour at `surface`.
    fn eval(&self, surface: &SurfacePoint) -> Color;
}

/// The textures raggio knows, dispatched statically.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// The same colour everywhere.
    Constant(Color),
    /// Cubes of alternating colour (RTFGU §31.2).
    Checker3d(Checker3d),
    /// Squares in the xz plane, with optional lines (RTFGU §31.2).
    CheckerPlane(CheckerPlane),
    /// An image through a mapping (RTFGU ch. 29).
    Image(ImageTexture),
    /// Noise, fBm or turbulence blending two colours (RTFGU §31.3–31.5).
    Noise(NoiseTexture),
    /// Turbulent stripes (RTFGU §31.7).
    Marble(Marble),
    /// Noisy rings (RTFGU §31.8).
    Wood(Wood),
}

impl Texture {
    /// Whether evaluating the texture reads the surface's (u, v) parameters (only an
    /// image with the `uv` mapping does; the others work from the point).
    #[inline]
    pub fn uses_uv(&self) -> bool {
        matches!(self, Texture::Image(i) if i.mapping == mapping::Mapping::Uv)
    }

    /// The colour when it is the same everywhere, so callers can skip the evaluation.
    #[inline]
    pub fn constant(&self) -> Option<Color> {
        match self {
            Texture::Constant(c) => Some(*c),
            _ => None,
        }
    }
}

impl Evaluate for Texture {
    /// A constant is answered inline (it is most materials' colour); the rest out of
    /// line, so that their code stays out of the shading loops.
    #[inline(always)]
    fn eval(&self, surface: &SurfacePoint) -> Color {
        match self {
            Texture::Constant(c) => *c,
            varying => varying.eval_varying(surface),
        }
    }
}

impl Texture {
    #[inline(never)]
    fn eval_varying(&self, surface: &SurfacePoint) -> Color {
        match self {
            Texture::Constant(c) => *c,
            Texture::Checker3d(t) => t.eval(surface),
            Texture::CheckerPlane(t) => t.eval(surface),
            Texture::Image(t) => t.eval(surface),
            Texture::Noise(t) => t.eval(surface),
            Texture::Marble(t) => t.eval(surface),
            Texture::Wood(t) => t.eval(surface),
        }
    }
}

impl From<Color> for Texture {
    fn from(c: Color) -> Texture {
        Texture::Constant(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::sampling::Pcg32;

    fn fractal(noise: LatticeNoise) -> Fractal {
        Fractal {
            noise,
            octaves: 5,
            lacunarity: 2.0,
            gain: 0.5,
        }
    }

    fn at(p: Vec3) -> SurfacePoint {
        SurfacePoint {
            point: p,
            normal: Vec3::Y,
            shading_normal: Vec3::Y,
            error: Vec3::ZERO,
            uv: [0.0, 0.0],
            local: p,
        }
    }

    #[test]
    fn only_constants_are_constant() {
        assert_eq!(
            Texture::Constant(Color::WHITE).constant(),
            Some(Color::WHITE)
        );
        let c = Texture::Checker3d(Checker3d {
            size: 1.0,
            color1: Color::WHITE,
            color2: Color::WHITE,
            space: TextureSpace::default(),
        });
        assert_eq!(c.constant(), None);
    }

    #[test]
    fn marble_wood_and_noise_stay_between_their_colours_and_vary() {
        let (a, b) = (Color::new(0.1, 0.2, 0.3), Color::new(0.9, 0.6, 0.3));
        let space = TextureSpace {
            center: Vec3::new(1.0, 0.0, -2.0),
            scale: Vec3::splat(0.7),
        };
        let mut textures = Vec::new();
        for noise in [LatticeNoise::Perlin, LatticeNoise::Value] {
            let f = fractal(noise);
            textures.push(Texture::Marble(Marble {
                fractal: f,
                amplitude: 2.0,
                color1: a,
                color2: b,
                space,
            }));
            textures.push(Texture::Wood(Wood {
                fractal: f,
                rings: 3.0,
                amplitude: 0.3,
                color1: a,
                color2: b,
                space,
            }));
            for pattern in [NoisePattern::Fbm, NoisePattern::Turbulence] {
                textures.push(Texture::Noise(NoiseTexture {
                    pattern,
                    fractal: f,
                    color1: a,
                    color2: b,
                    space,
                }));
            }
        }
        let mut rng = Pcg32::new(5, 5);
        for t in &textures {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for _ in 0..5_000 {
                let p = Vec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 20.0
                    - Vec3::splat(10.0);
                let c = t.eval(&at(p));
                // Each channel lies between the two colours' channels (blue is 0.3 in both).
                assert!(
                    (0.1..=0.9).contains(&c.r) && (0.2..=0.6).contains(&c.g),
                    "{t:?} {c:?}"
                );
                assert!((c.b - 0.3).abs() < 1e-15);
                // r and g move together: it is a blend of the two colours.
                let s = (c.r - 0.1) / 0.8;
                assert!((c.g - (0.2 + 0.4 * s)).abs() < 1e-12);
                lo = lo.min(s);
                hi = hi.max(s);
            }
            assert!(hi - lo > 0.5, "{t:?} spans only [{lo}, {hi}]");
            assert!(t.eval(&at(Vec3::new(f64::NAN, 0.0, 0.0))).r.is_finite());
        }
    }

    #[test]
    fn solid_textures_follow_the_local_point_not_the_world_point() {
        let c = Texture::Checker3d(Checker3d {
            size: 1.0,
            color1: Color::WHITE,
            color2: Color::BLACK,
            space: TextureSpace::default(),
        });
        let mut s = at(Vec3::new(0.5, 0.5, 0.5));
        s.point = Vec3::new(1.5, 0.5, 0.5);
        assert_eq!(c.eval(&s), Color::WHITE);
    }

    #[test]
    fn wood_rings_are_concentric_without_noise() {
        let w = Wood {
            fractal: Fractal {
                gain: 0.0,
                octaves: 1,
                ..fractal(LatticeNoise::Perlin)
            },
            rings: 2.0,
            amplitude: 0.0,
            color1: Color::BLACK,
            color2: Color::WHITE,
            space: TextureSpace::default(),
        };
        // r = 1.1 → 2.2 rings → t = 0.2, whatever the direction and height.
        for p in [
            Vec3::new(1.1, 0.0, 0.0),
            Vec3::new(0.0, 5.0, -1.1),
            Vec3::new(0.66, -3.0, 0.88),
        ] {
            assert!((w.value(p) - 0.2).abs() < 1e-12, "{p:?}");
        }
    }

    #[test]
    fn marble_without_turbulence_is_a_sine_of_x() {
        let m = Marble {
            fractal: fractal(LatticeNoise::Perlin),
            amplitude: 0.0,
            color1: Color::BLACK,
            color2: Color::WHITE,
            space: TextureSpace::default(),
        };
        assert!((m.value(Vec3::new(0.25, 3.0, 1.0)) - 1.0).abs() < 1e-15);
        assert!(m.value(Vec3::new(0.75, -2.0, 7.0)).abs() < 1e-15);
        assert!((m.value(Vec3::new(2.0, 0.3, 0.1)) - 0.5).abs() < 1e-12);
    }
}
