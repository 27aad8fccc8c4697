//! PNG encoding of the renderer's RGB buffer.
//!
//! plotters' bitmap backend saves PNGs only to a path, but the suite renders to memory
//! first (the viewer exports bytes; files go through `write_atomic`), so the buffer is
//! encoded here with the `image` crate's PNG encoder — the same crate, version and
//! feature plotters already builds, so it costs no extra compilation.

use image::ImageEncoder;
use image::codecs::png::PngEncoder;

/// The eight bytes every PNG file starts with.
pub const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Encodes an 8-bit RGB image (`rgb.len() == 3·width·height`) as PNG. Returns `None`
/// when the buffer size does not match or a dimension is zero.
pub fn encode_rgb(width: u32, height: u32, rgb: &[u8]) -> Option<Vec<u8>> {
    let expected = (width as usize)
        .checked_mul(3)?
        .checked_mul(height as usize)?;
    if width == 0 || height == 0 || rgb.len() != expected {
        return None;
    }
    let mut png = Vec::with_capacity(expected / 16);
    PngEncoder::new(&mut png)
        .write_image(rgb, width, height, image::ColorType::Rgb8)
        .ok()?;
    Some(png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_through_the_decoder() {
        let (w, h) = (7u32, 5u32);
        let rgb: Vec<u8> = (0..w * h * 3).map(|i| (i * 37 % 251) as u8).collect();
        let png = encode_rgb(w, h, &rgb).unwrap();
        assert_eq!(png[..8], PNG_SIGNATURE);
        let img = image::load_from_memory_with_format(&png, image::ImageFormat::Png)
            .unwrap()
            .to_rgb8();
        assert_eq!((img.width(), img.height()), (w, h));
        assert_eq!(img.into_raw(), rgb);
    }

    #[test]
    fn rejects_mismatched_buffers() {
        assert!(encode_rgb(2, 2, &[0; 11]).is_none());
        assert!(encode_rgb(0, 2, &[]).is_none());
    }
}
