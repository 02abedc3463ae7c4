//! Vectors, points and the floating-point helpers that robust intersection needs.

mod aabb;
pub mod lanes;
#[cfg(target_arch = "x86_64")]
mod lanes_avx;
mod onb;
pub mod poly;
mod transform;
mod vec3;

pub use aabb::Aabb;
pub use onb::Onb;
pub use transform::{Conditioning, Matrix4, Transform};
pub use vec3::{Point3, Vec3};

/// γ(n) = nε/(1 − nε), the bound on the relative error of n chained floating-point
/// operations (pbrt-v4 §6.8.1, after Higham).
#[inline]
pub fn gamma(n: u32) -> f64 {
    let e = f64::EPSILON * 0.5 * f64::from(n);
    e / (1.0 - e)
}
