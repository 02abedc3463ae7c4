//! `--max-texels` and `--max-triangles`: the memory budgets of a scene load
//! (`raggio::scene::Limits`, documented in docs/scene-format.md, *Limits*).

use clap::Args;
use raggio::scene::{Limits, DEFAULT_TEXELS, DEFAULT_TRIANGLES};

#[derive(Args, Debug, Clone, Copy)]
pub struct LimitArgs {
    /// The most texels of all the scene's images together (image textures and
    /// environment maps); larger images are refused before they are decoded.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_TEXELS, value_parser = clap::value_parser!(u64).range(1..))]
    max_texels: u64,
    /// The most triangles of all the scene's meshes together (files and generated);
    /// larger meshes are refused before they are read or built.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_TRIANGLES, value_parser = clap::value_parser!(u64).range(1..))]
    max_triangles: u64,
}

impl LimitArgs {
    /// The budgets the flags give.
    pub fn limits(&self) -> Limits {
        Limits {
            texels: self.max_texels,
            triangles: self.max_triangles,
        }
    }
}
