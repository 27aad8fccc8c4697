//! PNG encoding of the renderer's buffers, and decoding for the checks that read them back.
//!
//! plotters' bitmap backend saves PNGs only to a path, but the suite renders to memory
//! first (the viewer exports bytes; files go through `write_atomic`), so the buffer is
//! encoded here with the `png` crate directly — the version the rerun SDK already builds
//! (through its `image` 0.25), so a default build compiles one PNG stack instead of two
//! (plotters' `bitmap_encoder` pulled `image` 0.24 and `png` 0.17 for this alone).

use std::io::Cursor;

/// The eight bytes every PNG file starts with.
pub const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Encodes an 8-bit RGB image (`rgb.len() == 3·width·height`) as PNG. Returns `None`
/// when the buffer size does not match or a dimension is zero.
pub fn encode_rgb(width: u32, height: u32, rgb: &[u8]) -> Option<Vec<u8>> {
    encode(width, height, rgb, png::ColorType::Rgb, 3)
}

/// Encodes an 8-bit RGBA image (`rgba.len() == 4·width·height`), as the viewer's
/// screenshots are. `None` as for [`encode_rgb`].
pub fn encode_rgba(width: u32, height: u32, rgba: &[u8]) -> Option<Vec<u8>> {
    encode(width, height, rgba, png::ColorType::Rgba, 4)
}

fn encode(
    width: u32,
    height: u32,
    pixels: &[u8],
    color: png::ColorType,
    channels: usize,
) -> Option<Vec<u8>> {
    let expected = (width as usize)
        .checked_mul(channels)?
        .checked_mul(height as usize)?;
    if width == 0 || height == 0 || pixels.len() != expected {
        return None;
    }
    let mut out = Vec::with_capacity(expected / 16);
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(color);
    encoder.set_depth(png::BitDepth::Eight);
    // The figures are flat colours and thin lines: fdeflate's PNG-tuned fast mode keeps
    // them about as small as the balanced level at a fraction of its time (measured on
    // `reproduce`'s figures: see the README's speed section).
    encoder.set_compression(png::Compression::Fast);
    // One filter for every row instead of the adaptive choice among five: on the 40
    // figures of `reproduce`, Paeth alone makes files 3 % larger (8.58 vs 8.31 MB) and
    // encodes them 7× faster (80 vs 575 ms; Up and Sub are faster still but 2.6–2.8×
    // larger). The pixels are the same either way: PNG filters are lossless.
    encoder.set_filter(png::Filter::Paeth);
    let mut writer = encoder.write_header().ok()?;
    writer.write_image_data(pixels).ok()?;
    writer.finish().ok()?;
    Some(out)
}

/// A decoded 8-bit image: its size, channels per pixel (3 RGB, 4 RGBA, 1 or 2 grey) and
/// its pixels row by row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DecodedImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Bytes per pixel.
    pub channels: usize,
    /// The pixels, `channels` bytes each, row by row.
    pub pixels: Vec<u8>,
}

/// Decodes a PNG file's bytes (palette and 16-bit images expanded to 8-bit channels).
pub fn decode(bytes: &[u8]) -> Result<DecodedImage, String> {
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| "the image does not fit in memory".to_string())?;
    let mut pixels = vec![0u8; size];
    let info = reader.next_frame(&mut pixels).map_err(|e| e.to_string())?;
    pixels.truncate(info.buffer_size());
    Ok(DecodedImage {
        width: info.width,
        height: info.height,
        channels: info.color_type.samples(),
        pixels,
    })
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
        let img = decode(&png).unwrap();
        assert_eq!((img.width, img.height, img.channels), (w, h, 3));
        assert_eq!(img.pixels, rgb);
        let rgba: Vec<u8> = (0..w * h * 4).map(|i| (i * 53 % 241) as u8).collect();
        let img = decode(&encode_rgba(w, h, &rgba).unwrap()).unwrap();
        assert_eq!((img.channels, img.pixels), (4, rgba));
    }

    #[test]
    fn rejects_mismatched_buffers() {
        assert!(encode_rgb(2, 2, &[0; 11]).is_none());
        assert!(encode_rgb(0, 2, &[]).is_none());
        assert!(encode_rgba(2, 2, &[0; 12]).is_none());
    }

    #[test]
    fn refuses_bytes_that_are_not_a_png() {
        assert!(decode(b"not a png").is_err());
        let mut png = encode_rgb(3, 3, &[9; 27]).unwrap();
        png.truncate(png.len() / 2);
        assert!(decode(&png).is_err());
    }
}
