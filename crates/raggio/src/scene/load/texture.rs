//! Textures: a colour key may hold a colour `[r, g, b]` or a texture table.

use super::Result;
use crate::scene::reader::Fields;
use crate::texture::Texture;

/// The texture at `key`: a constant colour given as `[r, g, b]`.
pub(super) fn texture(f: &Fields<'_>, key: &str) -> Result<Option<Texture>> {
    Ok(f.color(key)?.map(Texture::Constant))
}
