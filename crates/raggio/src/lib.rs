//! # raggio
//!
//! A ray tracer that is correct to the last ulp. This crate is the core: geometry,
//! cameras, sampling, materials, lights, film and the scene description. It prints
//! nothing and never exits the process; renders report progress through a callback and
//! can be cancelled ([`render::render`]).
//!
//! The starting point is the ray casting system of Suffern's *Ray Tracing from the
//! Ground Up* (chapters 1–3), as the project's seed specification states it: rays
//! ([`ray`]), ray/object intersection ([`geometry`]), the nearest hit ([`world`]), a view
//! plane of pixels and orthographic viewing ([`camera`]), materials and lights.
//!
//! ```
//! use raggio::scene::{Scene, Syntax};
//! use raggio::render::{render, Flow, RenderOptions};
//!
//! let scene = Scene::parse(r#"
//!     [image]
//!     width = 20
//!     height = 20
//!     pixel_size = 10.0
//!     [[objects]]
//!     type = "sphere"
//!     center = [0.0, 0.0, 0.0]
//!     radius = 85.0
//!     material = { type = "flat", color = [1.0, 0.0, 0.0] }
//! "#, Syntax::Toml, "example.toml").unwrap();
//! let out = render(&scene, &RenderOptions::default(), &|_| Flow::Continue).unwrap();
//! assert_eq!(out.film.get(10, 10).r, 1.0); // the centre is red
//! assert_eq!(out.film.get(0, 0).r, 0.0); // the corner is background
//! ```

// `deny`, not `forbid`: `unsafe` is allowed in two places only, each with its measured
// gain and safety argument there: the calls of the run-time-dispatched AVX2 traversal
// of `accel::MeshAccel` (calling a `#[target_feature]` function needs `unsafe`; in
// accel/mesh_accel.rs), and the AVX2 and AVX-512 lane types of `math::lanes`
// (math/lanes_avx.rs: their intrinsics and the dispatch to them).
#![deny(unsafe_code)]
#![warn(missing_docs)]
// `!(x > 0.0)` is how raggio rejects NaN together with the out-of-range values: the
// comparison is false for NaN, so the negation is true. That is the point, not a slip.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod accel;
pub mod bsdf;
pub mod camera;
pub mod color;
pub mod explain;
pub mod film;
pub mod filter;
pub mod geometry;
pub mod hit;
pub mod input;
pub mod integrator;
pub mod light;
pub mod material;
pub mod math;
pub mod mesh;
pub mod ray;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod texture;
pub mod world;
