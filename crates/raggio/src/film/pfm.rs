//! The PFM writer: `PF`, the size, a negative scale for little-endian data, then float
//! RGB rows from the bottom of the image to the top (the format's definition, as in
//! Paul Debevec's HDRShop and netpbm's `pfm`).

use super::FilmError;

/// Encodes `pixels` (`width` per row, from the top) as a colour PFM.
pub(super) fn encode_pixels(
    pixels: &[[f32; 3]],
    width: u32,
    height: u32,
) -> Result<Vec<u8>, FilmError> {
    let header = format!("PF\n{width} {height}\n-1.0\n");
    let w = width as usize;
    let n = header.len() + pixels.len() * 12;
    let mut out = Vec::new();
    out.try_reserve_exact(n)
        .map_err(|_| FilmError::OutOfMemory {
            width,
            height,
            bytes: n as u64,
        })?;
    out.resize(n, 0);
    out[..header.len()].copy_from_slice(header.as_bytes());
    // Pixel by pixel into a buffer sized once: a push per float took 16 ms for a
    // 1920×1080 film, more than writing the file.
    let body = out[header.len()..].chunks_exact_mut(12);
    let pixels = pixels.chunks_exact(w.max(1)).rev().flatten();
    for (bytes, p) in body.zip(pixels) {
        for (b, c) in bytes.chunks_exact_mut(4).zip(p) {
            b.copy_from_slice(&c.to_le_bytes());
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::Film;

    #[test]
    fn layout_is_bottom_up_little_endian() {
        let mut film = Film::new(2, 2).unwrap();
        film.pixels_mut()[0] = [1.0, 2.0, 3.0]; // top-left
        film.pixels_mut()[2] = [4.0, 5.0, 6.0]; // bottom-left
        let bytes = encode_pixels(film.pixels(), 2, 2).unwrap();
        let header = b"PF\n2 2\n-1.0\n";
        assert_eq!(&bytes[..header.len()], header);
        let floats: Vec<f32> = bytes[header.len()..]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        assert_eq!(floats.len(), 12);
        assert_eq!(&floats[0..3], &[4.0, 5.0, 6.0]);
        assert_eq!(&floats[6..9], &[1.0, 2.0, 3.0]);
    }
}
